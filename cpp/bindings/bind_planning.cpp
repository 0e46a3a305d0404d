#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/planning/route_planner.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_planning(py::module_& m) {
  py::class_<RouteConfig>(m, "RouteConfig")
      .def(py::init<>())
      .def_readwrite("resolution", &RouteConfig::resolution)
      .def_readwrite("robot_radius", &RouteConfig::robot_radius)
      .def_readwrite("tolerance", &RouteConfig::tolerance)
      .def_readwrite("comfort", &RouteConfig::comfort)
      .def_readwrite("comfort_weight", &RouteConfig::comfort_weight)
      .def_readwrite("tight_cost", &RouteConfig::tight_cost)
      .def_readwrite("unknown_cost", &RouteConfig::unknown_cost)
      .def_readwrite("margin", &RouteConfig::margin)
      .def_readwrite("lookahead", &RouteConfig::lookahead)
      .def_readwrite("person_clearance", &RouteConfig::person_clearance)
      .def_readwrite("probe_radius", &RouteConfig::probe_radius)
      .def("validate", &RouteConfig::validate);

  py::class_<Route>(m, "Route")
      .def_readonly("found", &Route::found)
      .def_property_readonly("path",
                             [](const Route& r) {
                               PointsXY out(static_cast<Eigen::Index>(r.path.size()), 2);
                               for (std::size_t i = 0; i < r.path.size(); ++i) out.row(i) = r.path[i].transpose();
                               return out;
                             })
      .def_readonly("length", &Route::length)
      .def_readonly("cost", &Route::cost)
      .def_readonly("expanded", &Route::expanded)
      .def_readonly("plan_ms", &Route::plan_ms);

  py::class_<RoutePlanner>(m, "RoutePlanner")
      .def(py::init<const RouteConfig&>(), py::arg("config") = RouteConfig{})
      .def("plan", &RoutePlanner::plan, py::arg("grid"), py::arg("start"), py::arg("goal"), py::arg("tracks"),
           py::return_value_policy::copy)
      .def("waypoint", &RoutePlanner::waypoint, py::arg("position"), py::arg("goal"))
      .def("clearance", &RoutePlanner::clearance, py::arg("xy"))
      .def_property_readonly("route", &RoutePlanner::route, py::return_value_policy::copy)
      .def_property_readonly("config", &RoutePlanner::config, py::return_value_policy::copy);
}

}  // namespace memnav::bindings
