#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/mapping/bresenham.hpp"
#include "memnav/mapping/deskew.hpp"
#include "memnav/mapping/occupancy_grid.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

namespace {

Eigen::Isometry3d to_isometry(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  return pose;
}

py::array_t<float> read_region(const OccupancyGrid& grid, const CellBox& box, float unknown) {
  py::array_t<float> out({box.height(), box.width()});
  grid.read_region(box, out.mutable_data(), unknown);
  return out;
}

}  // namespace

void bind_mapping(py::module_& m) {
  py::class_<Pose2>(m, "Pose2")
      .def(py::init([](const Vec2& position, double yaw) { return Pose2{position, yaw}; }), py::arg("position"),
           py::arg("yaw"))
      .def_readwrite("position", &Pose2::position)
      .def_readwrite("yaw", &Pose2::yaw);
  m.def("sweep_pose", &sweep_pose, py::arg("start"), py::arg("fraction"),
        "The sensor's pose at `fraction` of a sweep, in the frame of its end, moving at a constant twist from "
        "`start` (memnav/mapping/deskew.hpp).");
  m.def("deskew", &deskew, py::arg("points"), py::arg("fraction"), py::arg("start"),
        "The sweep's points (each in the sensor frame at its fraction of the sweep) in the sensor frame at its end.",
        py::call_guard<py::gil_scoped_release>());

  py::class_<Track>(m, "Track")
      .def(py::init<>())
      .def(py::init([](int id, const Vec2& position, const Vec2& velocity, double radius) {
             return Track{id, position, velocity, radius};
           }),
           py::arg("id"), py::arg("position"), py::arg("velocity") = Vec2::Zero(), py::arg("radius") = 0.3)
      .def_readwrite("id", &Track::id)
      .def_readwrite("position", &Track::position)
      .def_readwrite("velocity", &Track::velocity)
      .def_readwrite("radius", &Track::radius)
      .def("__repr__", [](const Track& t) {
        return "Track(id=" + std::to_string(t.id) + ", position=(" + std::to_string(t.position.x()) + ", " +
               std::to_string(t.position.y()) + "), radius=" + std::to_string(t.radius) + ")";
      });

  bind_settings<GridConfig>(m, "GridConfig");

  py::class_<ScanStats>(m, "ScanStats")
      .def_readonly("points_in", &ScanStats::points_in)
      .def_readonly("non_finite", &ScanStats::non_finite)
      .def_readonly("out_of_band", &ScanStats::out_of_band)
      .def_readonly("too_close", &ScanStats::too_close)
      .def_readonly("no_return", &ScanStats::no_return)
      .def_readonly("used", &ScanStats::used)
      .def_readonly("beams_hit", &ScanStats::beams_hit)
      .def_readonly("beams_clear", &ScanStats::beams_clear)
      .def_readonly("beams_blocked", &ScanStats::beams_blocked)
      .def_readonly("beams_unseen", &ScanStats::beams_unseen)
      .def_readonly("seeing", &ScanStats::seeing)
      .def_readonly("covering", &ScanStats::covering)
      .def_readonly("blinded", &ScanStats::blinded);

  py::class_<IntegrateStats>(m, "IntegrateStats")
      .def_readonly("scan", &IntegrateStats::scan)
      .def_readonly("cells_free", &IntegrateStats::cells_free)
      .def_readonly("cells_occupied", &IntegrateStats::cells_occupied)
      .def_readonly("cells_vacated", &IntegrateStats::cells_vacated)
      .def_readonly("tiles_allocated", &IntegrateStats::tiles_allocated);

  py::class_<CellBox>(m, "CellBox")
      .def(py::init([](int x_min, int y_min, int x_max, int y_max) { return CellBox{x_min, y_min, x_max, y_max}; }),
           py::arg("x_min"), py::arg("y_min"), py::arg("x_max"), py::arg("y_max"))
      .def_readwrite("x_min", &CellBox::x_min)
      .def_readwrite("y_min", &CellBox::y_min)
      .def_readwrite("x_max", &CellBox::x_max)
      .def_readwrite("y_max", &CellBox::y_max)
      .def_property_readonly("width", &CellBox::width)
      .def_property_readonly("height", &CellBox::height)
      .def_property_readonly("empty", &CellBox::empty);

  py::class_<OccupancyGrid>(m, "OccupancyGrid")
      .def(py::init<const GridConfig&>(), py::arg("config"))
      .def_property_readonly("config", &OccupancyGrid::config)
      .def_property_readonly("resolution", &OccupancyGrid::resolution)
      .def(
          "integrate",
          [](OccupancyGrid& g, const Eigen::Ref<const PointsXYZ>& points, const Eigen::Matrix4d& pose,
             const Tracks& tracks, bool empty_beams_clear) {
            return g.integrate(points, to_isometry(pose), tracks, empty_beams_clear);
          },
          py::arg("points"), py::arg("sensor_to_world"), py::arg("tracks"), py::arg("empty_beams_clear") = true,
          py::call_guard<py::gil_scoped_release>())
      .def("update_tracks", &OccupancyGrid::update_tracks, py::arg("tracks"))
      .def("cell_of", &OccupancyGrid::cell_of, py::arg("xy"))
      .def("cell_center", &OccupancyGrid::cell_center, py::arg("cx"), py::arg("cy"))
      .def("logodds", &OccupancyGrid::logodds, py::arg("cx"), py::arg("cy"))
      .def("occupied", &OccupancyGrid::occupied, py::arg("cx"), py::arg("cy"))
      .def("allocated", &OccupancyGrid::allocated, py::arg("cx"), py::arg("cy"))
      .def("set_logodds", &OccupancyGrid::set_logodds, py::arg("cx"), py::arg("cy"), py::arg("value"))
      .def("read_region", &read_region, py::arg("box"), py::arg("unknown"))
      .def(
          "write_region",
          [](OccupancyGrid& g, const CellBox& box,
             const py::array_t<float, py::array::c_style | py::array::forcecast>& values) {
            if (values.ndim() != 2 || values.shape(0) != box.height() || values.shape(1) != box.width()) {
              throw py::value_error("write_region: values must have shape (box.height, box.width)");
            }
            g.write_region(box, values.data());
          },
          py::arg("box"), py::arg("values"))
      .def("allocated_bounds", &OccupancyGrid::allocated_bounds)
      .def("nearest_proof", &OccupancyGrid::nearest_proof)
      .def("reach", &OccupancyGrid::reach)
      .def_property_readonly("num_tiles", &OccupancyGrid::num_tiles)
      .def_property_readonly("memory_bytes", &OccupancyGrid::memory_bytes)
      .def_property_readonly_static("tile_size", [](py::object) { return OccupancyGrid::kTileSize; })
      .def("clear", &OccupancyGrid::clear);

  m.def(
      "bresenham",
      [](int x0, int y0, int x1, int y1) {
        const auto cells = bresenham_cells(x0, y0, x1, y1);
        py::array_t<int> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
        auto view = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < cells.size(); ++i) {
          view(i, 0) = cells[i].x();
          view(i, 1) = cells[i].y();
        }
        return out;
      },
      py::arg("x0"), py::arg("y0"), py::arg("x1"), py::arg("y1"));
}

}  // namespace memnav::bindings
