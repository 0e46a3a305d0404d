#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/planning/route_planner.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_planning(py::module_& m) {
  bind_settings<RouteConfig>(m, "RouteConfig").def_readwrite("robot_radius", &RouteConfig::robot_radius);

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
