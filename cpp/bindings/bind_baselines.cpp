// The baseline controllers of the paper's Table I that run in C++.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/baselines/dwa/dwa_planner.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_baselines(py::module_& m) {
  bind_settings<DwaConfig>(m, "DwaConfig")
      .def_readwrite("limits", &DwaConfig::limits)
      .def_readwrite("robot_radius", &DwaConfig::robot_radius)
      .def_readwrite("dt", &DwaConfig::dt);

  py::class_<CriticScores>(m, "CriticScores", "DWB's critics on one rollout: weighted scores, or the critic that "
                                               "ruled it out")
      .def_readonly("legal", &CriticScores::legal)
      .def_readonly("rejected_by", &CriticScores::rejected_by)
      .def_readonly("rotate_to_goal", &CriticScores::rotate_to_goal)
      .def_readonly("base_obstacle", &CriticScores::base_obstacle)
      .def_readonly("goal_align", &CriticScores::goal_align)
      .def_readonly("path_align", &CriticScores::path_align)
      .def_readonly("path_dist", &CriticScores::path_dist)
      .def_readonly("goal_dist", &CriticScores::goal_dist)
      .def_readonly("total", &CriticScores::total);

  py::class_<Trajectory>(m, "DwaTrajectory")
      .def_readonly("command", &Trajectory::command)
      .def_property_readonly("poses", [](const Trajectory& t) {
        Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(static_cast<Eigen::Index>(t.poses.size()), 3);
        for (std::size_t k = 0; k < t.poses.size(); ++k) out.row(k) << t.poses[k].x, t.poses[k].y, t.poses[k].theta;
        return out;
      }, "(K, 3): x [m], y [m], theta [rad] from t = 0 to sim_time");

  py::class_<DwaOutput>(m, "DwaOutput")
      .def_readonly("command", &DwaOutput::command)
      .def_readonly("outcome", &DwaOutput::outcome,
                    "NOMINAL: every rollout legal; CONSTRAINED: the best of the legal ones; BRAKING: none legal")
      .def_readonly("sampled", &DwaOutput::sampled)
      .def_readonly("legal", &DwaOutput::legal)
      .def_readonly("rejected", &DwaOutput::rejected, "critic name -> rollouts it ruled out")
      .def_readonly("best", &DwaOutput::best)
      .def_readonly("trajectory", &DwaOutput::trajectory)
      .def_readonly("total_us", &DwaOutput::total_us);

  py::class_<LocalCostmap>(m, "LocalCostmap")
      .def_property_readonly("width", &LocalCostmap::width)
      .def_property_readonly("resolution", &LocalCostmap::resolution)
      .def_property_readonly("origin", &LocalCostmap::origin, "grid cell of the window's cell (0, 0)")
      .def_property_readonly("costs", [](const LocalCostmap& c) {
        py::array_t<std::uint8_t> out({c.width(), c.width()});
        std::copy(c.costs().begin(), c.costs().end(), out.mutable_data());
        return out;
      }, "(width, width) costmap_2d costs, row 0 = lowest y")
      .def("cost_at", &LocalCostmap::cost_at, py::arg("xy"));

  py::class_<DwaPlanner>(m, "DwaPlanner")
      .def(py::init<const DwaConfig&>(), py::arg("config"))
      .def("update_costmap", &DwaPlanner::update_costmap, py::arg("grid"), py::arg("scan_xy"), py::arg("center"),
           py::call_guard<py::gil_scoped_release>())
      .def("step", &DwaPlanner::step, py::arg("state"), py::arg("last"), py::arg("target"), py::arg("stamp"),
           py::call_guard<py::gil_scoped_release>())
      .def("follow", &DwaPlanner::follow, py::arg("route"))
      .def("reset", &DwaPlanner::reset)
      .def_property_readonly("config", &DwaPlanner::config)
      .def_property_readonly("costmap", &DwaPlanner::costmap, py::return_value_policy::reference_internal);
}

}  // namespace memnav::bindings
