#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/control/barrier.hpp"
#include "memnav/control/qp_solver.hpp"
#include "memnav/control/unicycle.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_control(py::module_& m) {
  py::enum_<QpStatus>(m, "QpStatus")
      .value("SOLVED", QpStatus::Solved)
      .value("INFEASIBLE", QpStatus::Infeasible)
      .value("MAX_ITERATIONS", QpStatus::MaxIterations);

  py::class_<QpProblem>(m, "QpProblem")
      .def(py::init<>())
      .def_readwrite("hessian", &QpProblem::hessian)
      .def_readwrite("linear", &QpProblem::linear)
      .def_readwrite("rows", &QpProblem::rows)
      .def_readwrite("row_lower", &QpProblem::row_lower)
      .def_readwrite("x_lower", &QpProblem::x_lower)
      .def_readwrite("x_upper", &QpProblem::x_upper);

  py::class_<QpSolution>(m, "QpSolution")
      .def_readonly("status", &QpSolution::status)
      .def_readonly("x", &QpSolution::x)
      .def_readonly("active_rows", &QpSolution::active_rows)
      .def_readonly("max_violation", &QpSolution::max_violation)
      .def_readonly("iterations", &QpSolution::iterations);

  m.def("solve_qp", [](const QpProblem& p) { return solve_qp(p); }, py::arg("problem"));

  py::class_<UnicycleLimits>(m, "UnicycleLimits")
      .def(py::init<>())
      .def_readwrite("v_min", &UnicycleLimits::v_min)
      .def_readwrite("v_max", &UnicycleLimits::v_max)
      .def_readwrite("omega_max", &UnicycleLimits::omega_max)
      .def_readwrite("accel_max", &UnicycleLimits::accel_max)
      .def_readwrite("alpha_max", &UnicycleLimits::alpha_max)
      .def("validate", &UnicycleLimits::validate);

  py::class_<UnicycleState>(m, "UnicycleState")
      .def(py::init([](double x, double y, double theta) { return UnicycleState{x, y, theta}; }), py::arg("x"),
           py::arg("y"), py::arg("theta"))
      .def_readwrite("x", &UnicycleState::x)
      .def_readwrite("y", &UnicycleState::y)
      .def_readwrite("theta", &UnicycleState::theta);

  py::class_<Command>(m, "Command")
      .def(py::init([](double v, double omega) { return Command{v, omega}; }), py::arg("v"), py::arg("omega"))
      .def_readwrite("v", &Command::v)
      .def_readwrite("omega", &Command::omega);

  m.def("unicycle_step", &unicycle_step, py::arg("state"), py::arg("command"), py::arg("dt"));

  py::enum_<BarrierForm>(m, "BarrierForm")
      .value("LOOK_AHEAD", BarrierForm::LookAhead)
      .value("HEADING_AUGMENTED", BarrierForm::HeadingAugmented);

  py::class_<BarrierConfig>(m, "BarrierConfig")
      .def(py::init<>())
      .def_readwrite("form", &BarrierConfig::form)
      .def_readwrite("robot_radius", &BarrierConfig::robot_radius)
      .def_readwrite("lookahead", &BarrierConfig::lookahead)
      .def_readwrite("heading_weight", &BarrierConfig::heading_weight)
      .def_readwrite("sensing_range", &BarrierConfig::sensing_range);

  py::class_<BarrierParams>(m, "BarrierParams")
      .def(py::init([](double gain, double margin) { return BarrierParams{gain, margin}; }), py::arg("gain"),
           py::arg("margin"))
      .def_readwrite("gain", &BarrierParams::gain)
      .def_readwrite("margin", &BarrierParams::margin);

  py::class_<CbfRow>(m, "CbfRow")
      .def_readonly("a", &CbfRow::a)
      .def_readonly("b", &CbfRow::b)
      .def_readonly("field_index", &CbfRow::field_index)
      .def_readonly("h", &CbfRow::h);

  m.def("cbf_rows", &cbf_rows, py::arg("fields"), py::arg("state"), py::arg("config"), py::arg("environment"),
        py::arg("dynamic"));
}

}  // namespace memnav::bindings
