#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/control/barrier.hpp"
#include "memnav/control/ce_cbf_controller.hpp"
#include "memnav/control/circulation.hpp"
#include "memnav/control/mcbf_controller.hpp"
#include "memnav/control/qp_solver.hpp"
#include "memnav/control/unicycle.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

static void bind_ce_cbf(py::module_& m) {
  bind_settings<CirculationConfig>(m, "CirculationConfig").def("h_floor", &CirculationConfig::h_floor);

  py::class_<CirculationTerm>(m, "CirculationTerm")
      .def_readonly("direction", &CirculationTerm::direction)
      .def_readonly("k_cir", &CirculationTerm::k_cir)
      .def_readonly("k_sts", &CirculationTerm::k_sts)
      .def_readonly("cos_psi", &CirculationTerm::cos_psi)
      .def_readonly("holding", &CirculationTerm::holding);

  py::class_<CirculationGain>(m, "CirculationGain")
      .def(py::init<const CirculationConfig&>(), py::arg("config"))
      .def("update", &CirculationGain::update, py::arg("h"), py::arg("grad_h"), py::arg("u_nom"),
           py::arg("speed_limit"), py::arg("goal_distance"))
      .def_property_readonly("holding", &CirculationGain::holding)
      .def("reset", &CirculationGain::reset);

  bind_settings<CeCbfConfig>(m, "CeCbfConfig")
      .def_readwrite("limits", &CeCbfConfig::limits)
      .def_readwrite("gp", &CeCbfConfig::gp)
      .def_readwrite("circulation", &CeCbfConfig::circulation)
      .def_readwrite("qp", &CeCbfConfig::qp)
      .def_readwrite("robot_radius", &CeCbfConfig::robot_radius)
      .def_readwrite("dt", &CeCbfConfig::dt);

  py::class_<CeCbfScan>(m, "CeCbfScan")
      .def_readonly("returns", &CeCbfScan::returns)
      .def_readonly("dropped", &CeCbfScan::dropped)
      .def_readonly("in_range", &CeCbfScan::in_range)
      .def_readonly("points", &CeCbfScan::points)
      .def_readonly("fit_us", &CeCbfScan::fit_us);

  py::class_<CeCbfOutput>(m, "CeCbfOutput")
      .def_readonly("command", &CeCbfOutput::command)
      .def_readonly("u_nominal", &CeCbfOutput::u_nominal)
      .def_readonly("u", &CeCbfOutput::u)
      .def_readonly("outcome", &CeCbfOutput::outcome)
      .def_readonly("solver_status", &CeCbfOutput::solver_status, "QpStatus, or None without returns in range")
      .def_readonly("h", &CeCbfOutput::h)
      .def_readonly("grad_h", &CeCbfOutput::grad_h)
      .def_readonly("circulation", &CeCbfOutput::circulation)
      .def_readonly("cbf_active", &CeCbfOutput::cbf_active)
      .def_readonly("circulation_active", &CeCbfOutput::circulation_active)
      .def_readonly("held_previous", &CeCbfOutput::held_previous)
      .def_readonly("limited", &CeCbfOutput::limited)
      .def_readonly("points", &CeCbfOutput::points)
      .def_readonly("qp", &CeCbfOutput::qp)
      .def_readonly("step_us", &CeCbfOutput::step_us);

  py::class_<CeCbfController>(m, "CeCbfController")
      .def(py::init<const CeCbfConfig&>(), py::arg("config"))
      .def("observe", &CeCbfController::observe, py::arg("returns"), py::arg("sensor_xy"),
           py::call_guard<py::gil_scoped_release>())
      .def("step", &CeCbfController::step, py::arg("state"), py::arg("last"), py::arg("goal"),
           py::call_guard<py::gil_scoped_release>())
      .def("reset", &CeCbfController::reset)
      .def_property_readonly("gp", &CeCbfController::gp)
      .def_property_readonly("config", &CeCbfController::config);
}

void bind_control(py::module_& m) {
  py::enum_<QpStatus>(m, "QpStatus",
                      "What a QP solve achieved (qp_solver.hpp); the controller's decision is a ControlOutcome.")
      .value("SOLVED", QpStatus::Solved,
             "x is the optimum (exact KKT solution or ProxQP at eps_abs), within feasibility_tol of every row and "
             "bound")
      .value("SOLVED_INACCURATE", QpStatus::SolvedInaccurate,
             "x is optimal only to eps_coarse (ProxQP stopped short of eps_abs); max_violation says whether it is "
             "feasible within feasibility_tol")
      .value("PRIMAL_INFEASIBLE", QpStatus::PrimalInfeasible,
             "proven: no x in the box meets every row within feasibility_tol (empty box, or a Farkas certificate "
             "from the solver's iterate)")
      .value("MAX_ITERATIONS", QpStatus::MaxIterations,
             "ProxQP reached max_iterations, x neither accurate nor proven infeasible: x means nothing");

  py::enum_<ControlOutcome>(m, "ControlOutcome", "What the controller made of a step's QP (mcbf_controller.hpp).")
      .value("NOMINAL", ControlOutcome::Nominal,
             "accepted QP answer, no row tight: the nominal command held to the admissible box")
      .value("CONSTRAINED", ControlOutcome::Constrained,
             "accepted QP answer with a CBF, guidance or yield row tight")
      .value("LEAST_VIOLATION", ControlOutcome::LeastViolation,
             "safety rows infeasible over the admissible box: the admissible command of least violation")
      .value("EVASIVE", ControlOutcome::Evasive,
             "safety rows infeasible, a person's among those the least-violation command violates: the first "
             "command of the evasive motion (preview.evasion), which keeps the static rows as well")
      .value("BRAKING", ControlOutcome::Braking,
             "no acceptable command (a QP did not converge to one): the brake within the acceleration limits");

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
      .def_readonly("iterations", &QpSolution::iterations)
      .def_readonly("rows_to_solver", &QpSolution::rows_to_solver)
      .def_readonly("polished", &QpSolution::polished);

  bind_settings<QpSettings>(m, "QpSettings");

  py::class_<QpSolver>(m, "QpSolver")
      .def(py::init<const QpSettings&>(), py::arg("settings") = QpSettings{})
      .def("solve", &QpSolver::solve, py::arg("problem"));

  m.def("solve_qp", &solve_qp, py::arg("problem"), py::arg("settings") = QpSettings{});

  bind_settings<UnicycleLimits>(m, "UnicycleLimits");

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

  py::class_<CommandBox>(m, "CommandBox")
      .def_readonly("v_lo", &CommandBox::v_lo)
      .def_readonly("v_hi", &CommandBox::v_hi)
      .def_readonly("omega_lo", &CommandBox::omega_lo)
      .def_readonly("omega_hi", &CommandBox::omega_hi);
  m.def("admissible_commands", &admissible_commands, py::arg("limits"), py::arg("last"), py::arg("dt"));
  m.def("braking_command", &braking_command, py::arg("limits"), py::arg("last"), py::arg("dt"));

  py::enum_<BarrierForm>(m, "BarrierForm")
      .value("LOOK_AHEAD", BarrierForm::LookAhead)
      .value("HEADING_AUGMENTED", BarrierForm::HeadingAugmented)
      .value("HEADING_BOUNDED", BarrierForm::HeadingBounded);
  py::enum_<BarrierDistance>(m, "BarrierDistance")
      .value("FIELD", BarrierDistance::Field)
      .value("CLEARANCE", BarrierDistance::Clearance);

  bind_settings<BarrierConfig>(m, "BarrierConfig")
      .def_readwrite("form", &BarrierConfig::form)
      .def_readwrite("distance", &BarrierConfig::distance);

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

  py::class_<BarrierValue>(m, "BarrierValue")
      .def_readonly("h", &BarrierValue::h)
      .def_readonly("lg_h", &BarrierValue::lg_h)
      .def_readonly("drift", &BarrierValue::drift);

  m.def("evaluate_barrier", &evaluate_barrier, py::arg("field"), py::arg("obstacle_velocity"), py::arg("state"),
        py::arg("config"), py::arg("margin"));

  m.def("cbf_rows",
        py::overload_cast<const FieldSet&, const UnicycleState&, const BarrierConfig&, const BarrierParams&>(&cbf_rows), py::arg("fields"), py::arg("state"), py::arg("config"), py::arg("params"),
        "One row a u >= b per field within sensing range, every row with the gain and margin of params.");

  bind_settings<NominalConfig>(m, "NominalConfig");

  bind_settings<GuidanceConfig>(m, "GuidanceConfig").def_readwrite("toward_target", &GuidanceConfig::toward_target);

  py::enum_<Stage>(m, "Stage").value("NORMAL", Stage::Normal).value("NARROW", Stage::Narrow).value("DYNAMIC", Stage::Dynamic);

  bind_settings<StageConfig>(m, "StageConfig");

  bind_settings<YieldConfig>(m, "YieldConfig");

  bind_settings<PreviewConfig>(m, "PreviewConfig");

  py::class_<PreviewDecision>(m, "PreviewDecision")
      .def_readonly("active", &PreviewDecision::active, "a person was within preview.range")
      .def_readonly("replaced", &PreviewDecision::replaced, "a candidate replaced the nominal law's command")
      .def_readonly("command", &PreviewDecision::command)
      .def_readonly("heading_offset", &PreviewDecision::heading_offset,
                    "the chosen candidate's heading from the way to the target [rad]")
      .def_readonly("lane", &PreviewDecision::lane,
                    "the chosen lane candidate's offset to the left of the way [m]; 0: a heading candidate")
      .def_readonly("speed", &PreviewDecision::speed, "the chosen candidate's speed [m/s]; 0 for a lane waited in")
      .def_readonly("contact_time", &PreviewDecision::contact_time,
                    "the nominal motion's first predicted contact [s]; -1: none")
      .def_readonly("cost", &PreviewDecision::cost, "the chosen candidate's cost [s]")
      .def_readonly("side", &PreviewDecision::side,
                    "the side of the way the chosen candidate takes: +1 left, -1 right, 0 neither");

  m.def("preview_nominal", &preview_nominal, py::arg("state"), py::arg("last"), py::arg("target"),
        py::arg("nominal"), py::arg("fields"), py::arg("limits"), py::arg("law"), py::arg("robot_radius"),
        py::arg("config"), py::arg("last_side") = 0,
        "The people preview's nominal command (memnav/control/people_preview.hpp).");

  py::class_<SweptDistance>(m, "SweptDistance")
      .def_readonly("distance", &SweptDistance::distance)
      .def_readonly("tau", &SweptDistance::tau)
      .def_readonly("direction", &SweptDistance::direction)
      .def_readonly("interior", &SweptDistance::interior);

  m.def("swept_distance", &swept_distance, py::arg("field"), py::arg("sweep"), py::arg("query"), py::arg("right"),
        py::arg("config"));
  m.def("yield_rows", &yield_rows, py::arg("fields"), py::arg("state"), py::arg("last"), py::arg("barrier"),
        py::arg("config"));

  m.def("way_blocked", &way_blocked, py::arg("fields"), py::arg("from"), py::arg("to"), py::arg("clearance"));

  py::class_<Opening>(m, "Opening")
      .def_readonly("jamb", &Opening::jamb)
      .def_readonly("across", &Opening::across)
      .def_readonly("centre", &Opening::centre)
      .def_readonly("target", &Opening::target)
      .def_readonly("width", &Opening::width);

  py::class_<Confinement>(m, "Confinement")
      .def_readonly("confined", &Confinement::confined)
      .def_readonly("blocked_fraction", &Confinement::blocked_fraction)
      .def_readonly("enclosing", &Confinement::enclosing)
      .def_readonly("openings", &Confinement::openings)
      .def_readonly("d_bin", &Confinement::d_bin)
      .def_readonly("nearest", &Confinement::nearest)
      .def_readonly("owner", &Confinement::owner)
      .def("hides", &Confinement::hides, py::arg("at"), py::arg("target"));

  m.def(
      "confinement",
      [](const FieldSet& fields, const Vec2& at, const StageConfig& config, double robot_radius) {
        return confinement(fields, group_barriers(fields, impassable_gap(robot_radius, config.normal_margin)), at,
                           config);
      },
      py::arg("fields"), py::arg("at"), py::arg("config"), py::arg("robot_radius") = BarrierConfig{}.robot_radius,
      "The bearing-bin confinement test of `at` against the barriers a robot of radius `robot_radius` [m] "
      "cannot pass between and, when confined, its openings.");
  m.def(
      "barrier_of_entry",
      [](const FieldSet& fields, double gap) { return group_barriers(fields, gap).of_entry; }, py::arg("fields"),
      py::arg("gap"), "The barrier (its lowest entry index, -1: not environment) of each FieldSet entry.");

  bind_settings<ControllerConfig>(m, "ControllerConfig")
      .def_readwrite("limits", &ControllerConfig::limits)
      .def_readwrite("barrier", &ControllerConfig::barrier)
      .def_readwrite("nominal", &ControllerConfig::nominal)
      .def_readwrite("guidance", &ControllerConfig::guidance)
      .def_readwrite("stages", &ControllerConfig::stages)
      .def_readwrite("yielding", &ControllerConfig::yielding)
      .def_readwrite("preview", &ControllerConfig::preview)
      .def_readwrite("qp", &ControllerConfig::qp);

  py::class_<GuidanceResult>(m, "GuidanceResult")
      .def_readonly("defined", &GuidanceResult::defined)
      .def_readonly("phi", &GuidanceResult::phi)
      .def_readonly("field_index", &GuidanceResult::field_index)
      .def_readonly("start", &GuidanceResult::start)
      .def_readonly("beta", &GuidanceResult::beta)
      .def_readonly("rollout", &GuidanceResult::rollout)
      .def_property_readonly("cost", [](const GuidanceResult& g) { return std::vector<double>{g.cost[0], g.cost[1]}; },
                             "accumulated cost of the rollouts along +tangent and -tangent; the losing one stops once it has lost");

  py::class_<StageDecision>(m, "StageDecision")
      .def_readonly("stage", &StageDecision::stage)
      .def_readonly("goal", &StageDecision::goal)
      .def_readonly("temporary_goal", &StageDecision::temporary_goal)
      .def_readonly("passage", &StageDecision::passage)
      .def_readonly("robot_confined", &StageDecision::robot_confined)
      .def_readonly("goal_confined", &StageDecision::goal_confined)
      .def_readonly("dynamic_trigger", &StageDecision::dynamic_trigger)
      .def_readonly("environment_stage", &StageDecision::environment_stage,
                    "the stage the environment alone selects: NARROW or NORMAL");

  py::class_<ControlOutput>(m, "ControlOutput")
      .def_readonly("command", &ControlOutput::command)
      .def_readonly("nominal", &ControlOutput::nominal,
                    "the nominal command the QP was given (the preview's, when it replaced the law's)")
      .def_readonly("preview", &ControlOutput::preview)
      .def_readonly("outcome", &ControlOutput::outcome, "ControlOutcome: what the controller did with the QP")
      .def_readonly("solver_status", &ControlOutput::solver_status,
                    "QpStatus of the MCBF QP (PRIMAL_INFEASIBLE also when the command polygon was empty and "
                    "ProxQP did not run)")
      .def_readonly("stage", &ControlOutput::stage)
      .def_readonly("guidance_relaxed", &ControlOutput::guidance_relaxed)
      .def_readonly("yield_relaxed", &ControlOutput::yield_relaxed)
      .def_readonly("yield_rows", &ControlOutput::yield_rows)
      .def_readonly("guidance", &ControlOutput::guidance)
      .def_readonly("decision", &ControlOutput::decision)
      .def_readonly("rows", &ControlOutput::rows)
      .def_readonly("active_rows", &ControlOutput::active_rows)
      .def_readonly("conflicting_rows", &ControlOutput::conflicting_rows,
                    "LEAST_VIOLATION, EVASIVE, BRAKING: indices into rows that the command violates")
      .def_readonly("qp", &ControlOutput::qp)
      .def_readonly("solve_us", &ControlOutput::solve_us)
      .def_readonly("total_us", &ControlOutput::total_us);

  py::class_<McbfController>(m, "McbfController")
      .def(py::init<const ControllerConfig&>(), py::arg("config"))
      .def("step", &McbfController::step, py::arg("state"), py::arg("last"), py::arg("goal"), py::arg("fields"),
           py::call_guard<py::gil_scoped_release>())
      .def("reset", &McbfController::reset)
      .def_property_readonly("config", &McbfController::config);

  bind_ce_cbf(m);
}

}  // namespace memnav::bindings
