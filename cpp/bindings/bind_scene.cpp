#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/scene/grid_dbscan.hpp"
#include "memnav/scene/marching_squares.hpp"
#include "memnav/core/point_sets.hpp"
#include "memnav/scene/resample.hpp"
#include "memnav/scene/scene_extractor.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

namespace {

using Mask = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

void require_2d(const Mask& mask, const char* what) {
  if (mask.ndim() != 2) throw py::value_error(std::string(what) + ": mask must be a 2-D array");
}

PointsXY contour_array(const Contour& loop) {
  PointsXY out(static_cast<Eigen::Index>(loop.size()), 2);
  for (std::size_t i = 0; i < loop.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = loop[i];
  return out;
}

}  // namespace

void bind_scene(py::module_& m) {
  bind_settings<SceneConfig>(m, "SceneConfig");

  py::class_<ObstacleSet>(m, "ObstacleSet")
      .def_readonly("cluster", &ObstacleSet::cluster)
      .def_readonly("track_id", &ObstacleSet::track_id)
      .def_readonly("boundary", &ObstacleSet::boundary)
      .def_readonly("points", &ObstacleSet::points)
      .def_readonly("boundary_length", &ObstacleSet::boundary_length)
      .def_readonly("boundary_hash", &ObstacleSet::boundary_hash);

  py::class_<SceneStats>(m, "SceneStats")
      .def_readonly("occupied_cells", &SceneStats::occupied_cells)
      .def_readonly("noise_cells", &SceneStats::noise_cells)
      .def_readonly("clusters", &SceneStats::clusters)
      .def_readonly("contours", &SceneStats::contours)
      .def_readonly("dropped_sets", &SceneStats::dropped_sets);

  py::class_<Scene>(m, "Scene")
      .def_readonly("environment", &Scene::environment)
      .def_readonly("dynamic", &Scene::dynamic)
      .def_property_readonly("contours",
                             [](const Scene& s) {
                               std::vector<PointsXY> out;
                               for (const Contour& c : s.contours) out.push_back(contour_array(c));
                               return out;
                             })
      .def_readonly("contour_cluster", &Scene::contour_cluster)
      .def_readonly("stats", &Scene::stats);

  py::class_<SceneExtractor>(m, "SceneExtractor")
      .def(py::init<const SceneConfig&>(), py::arg("config"))
      .def_property_readonly("config", &SceneExtractor::config)
      .def("extract", &SceneExtractor::extract, py::arg("grid"), py::arg("robot_xy"), py::arg("tracks"),
           py::call_guard<py::gil_scoped_release>());

  m.def(
      "grid_dbscan",
      [](const Mask& mask, double eps_cells, int min_pts) {
        require_2d(mask, "grid_dbscan");
        const int h = static_cast<int>(mask.shape(0));
        const int w = static_cast<int>(mask.shape(1));
        GridDbscanResult r = grid_dbscan(mask.data(), w, h, eps_cells, min_pts);
        py::array_t<int> labels({h, w});
        std::copy(r.labels.begin(), r.labels.end(), labels.mutable_data());
        py::array_t<bool> core({h, w});
        std::copy(r.core.begin(), r.core.end(), core.mutable_data());
        return py::make_tuple(labels, core, r.num_clusters);
      },
      py::arg("mask"), py::arg("eps_cells"), py::arg("min_pts"));

  m.def(
      "marching_squares",
      [](const Mask& mask) {
        require_2d(mask, "marching_squares");
        const auto loops = marching_squares(mask.data(), static_cast<int>(mask.shape(1)), static_cast<int>(mask.shape(0)));
        std::vector<PointsXY> out;
        for (const Contour& loop : loops) out.push_back(contour_array(loop));
        return out;
      },
      py::arg("mask"));

  m.def("remove_coincident", &remove_coincident, py::arg("points"), py::arg("tolerance") = 1e-9);
  m.def("resample_points", &resample_points, py::arg("points"), py::arg("n_s"), py::arg("jitter_sigma"),
        py::arg("seed"));
  m.def("hash_points", &hash_points, py::arg("points"));
}

}  // namespace memnav::bindings
