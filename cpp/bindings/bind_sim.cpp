#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/sim/camera.hpp"
#include "memnav/sim/lidar.hpp"
#include "memnav/sim/person_body.hpp"
#include "memnav/sim/person_walk.hpp"
#include "memnav/sim/polygon_world.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_sim(py::module_& m) {
  py::class_<Prism>(m, "Prism")
      .def(py::init([](const PointsXY& ring, double z_min, double z_max) {
             Prism p;
             for (Eigen::Index i = 0; i < ring.rows(); ++i) p.ring.push_back(ring.row(i).transpose());
             p.z_min = z_min;
             p.z_max = z_max;
             return p;
           }),
           py::arg("ring"), py::arg("z_min"), py::arg("z_max"))
      .def_readonly("z_min", &Prism::z_min)
      .def_readonly("z_max", &Prism::z_max);

  py::class_<PolygonWorld>(m, "PolygonWorld")
      .def(py::init<std::vector<Prism>, double>(), py::arg("prisms"), py::arg("cell") = 0.5)
      .def("clearance", &PolygonWorld::clearance, py::arg("point"), py::arg("z_lo"), py::arg("z_hi"),
           py::arg("max_distance"))
      .def_property_readonly("num_prisms", [](const PolygonWorld& w) { return w.prisms().size(); })
      .def_property_readonly("num_edges", [](const PolygonWorld& w) { return w.edges().size(); });

  bind_settings<LidarConfig>(m, "LidarConfig");

  py::class_<Cylinder>(m, "Cylinder")
      .def(py::init([](const Vec2& c, double r, double h, int id, double bottom) { return Cylinder{c, r, h, id, bottom}; }),
           py::arg("center"), py::arg("radius"), py::arg("height"), py::arg("id"), py::arg("bottom") = 0.0)
      .def_readwrite("center", &Cylinder::center)
      .def_readwrite("radius", &Cylinder::radius)
      .def_readwrite("height", &Cylinder::height)
      .def_readwrite("id", &Cylinder::id)
      .def_readwrite("bottom", &Cylinder::bottom);

  bind_settings<PersonBodyConfig>(m, "PersonBodyConfig");
  m.def("person_body", &person_body, py::arg("center"), py::arg("radius"), py::arg("height"), py::arg("velocity"),
        py::arg("phase"), py::arg("id"), py::arg("config"),
        "The torso and the two legs of a walking person (memnav/sim/person_body.hpp), as Cylinders.");
  m.def("gait_phase", &gait_phase, py::arg("distance"), py::arg("config"), "Gait phase [rad] after `distance` [m].");

  bind_settings<PersonWalkConfig>(m, "PersonWalkConfig");
  py::class_<WalkState>(m, "WalkState")
      .def_readonly("position", &WalkState::position)
      .def_readonly("velocity", &WalkState::velocity)
      .def_readonly("facing", &WalkState::facing)
      .def_readonly("distance", &WalkState::distance);
  py::class_<PersonWalk>(m, "PersonWalk")
      .def(py::init<const std::vector<Vec2>&, double, double, const PersonWalkConfig&, std::uint64_t>(),
           py::arg("waypoints"), py::arg("speed"), py::arg("start_fraction"), py::arg("config"), py::arg("seed"))
      .def("at", &PersonWalk::at, py::arg("t"), "Position, velocity, facing and distance walked at time t [s].")
      .def_property_readonly("length", &PersonWalk::length);

  py::enum_<HitKind>(m, "HitKind")
      .value("FLOOR", HitKind::Floor)
      .value("STATIC", HitKind::Static)
      .value("PERSON", HitKind::Person)
      .value("NOTHING", HitKind::Nothing);

  py::class_<LidarScan>(m, "LidarScan")
      .def_readonly("points", &LidarScan::points)
      .def_property_readonly("kind",
                             [](const LidarScan& s) {
                               Eigen::VectorXi k(static_cast<Eigen::Index>(s.kind.size()));
                               for (std::size_t i = 0; i < s.kind.size(); ++i) {
                                 k[static_cast<Eigen::Index>(i)] = static_cast<int>(s.kind[i]);
                               }
                               return k;
                             })
      .def_property_readonly("object",
                             [](const LidarScan& s) {
                               return Eigen::Map<const Eigen::VectorXi>(s.object.data(),
                                                                        static_cast<Eigen::Index>(s.object.size()))
                                   .eval();
                             })
      .def_property_readonly("time", [](const LidarScan& s) {
        return Eigen::Map<const Eigen::VectorXd>(s.time.data(), static_cast<Eigen::Index>(s.time.size())).eval();
      });

  bind_settings<CameraConfig>(m, "CameraConfig")
      .def_readwrite("yaw_offset", &CameraConfig::yaw_offset)
      .def_property_readonly("focal", &CameraConfig::focal);

  py::class_<PersonPixels>(m, "PersonPixels")
      .def_readonly("id", &PersonPixels::id)
      .def_readonly("top", &PersonPixels::top)
      .def_readonly("bottom", &PersonPixels::bottom)
      .def_readonly("left", &PersonPixels::left)
      .def_readonly("right", &PersonPixels::right)
      .def_readonly("count", &PersonPixels::count);

  py::enum_<CameraColumns>(m, "CameraColumns")
      .value("ALL", CameraColumns::All)
      .value("WITH_PEOPLE", CameraColumns::WithPeople);

  py::class_<CameraImage>(m, "CameraImage")
      .def_readonly("kind", &CameraImage::kind)
      .def_readonly("object", &CameraImage::object)
      .def_readonly("depth", &CameraImage::depth)
      .def_readonly("people", &CameraImage::people, "each person seen (PersonPixels), by increasing id");

  py::class_<Camera>(m, "Camera")
      .def(py::init<const CameraConfig&>(), py::arg("config") = CameraConfig{})
      .def_property_readonly("config", &Camera::config)
      .def("render", &Camera::render, py::arg("world"), py::arg("people"), py::arg("position"), py::arg("robot_yaw"),
           py::arg("columns") = CameraColumns::All,
           py::call_guard<py::gil_scoped_release>());

  py::class_<Rng>(m, "Rng").def(py::init<std::uint64_t>(), py::arg("seed"));

  py::class_<Lidar>(m, "Lidar")
      .def(py::init<const LidarConfig&>(), py::arg("config") = LidarConfig{})
      .def_property_readonly("config", &Lidar::config)
      .def("scan", &Lidar::scan, py::arg("world"), py::arg("people"), py::arg("position"), py::arg("yaw"),
           py::arg("rng"), py::call_guard<py::gil_scoped_release>())
      .def("sweep", &Lidar::sweep, py::arg("world"), py::arg("people"), py::arg("people_velocity"), py::arg("poses"),
           py::arg("duration"), py::arg("rng"), py::call_guard<py::gil_scoped_release>(),
           "One revolution taken over `duration` [s] while the sensor moves through `poses` (memnav/sim/lidar.hpp).");
}

}  // namespace memnav::bindings
