#include "memnav/control/mcbf_controller.hpp"

#include <chrono>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>

#include "memnav/control/command_polygon.hpp"

namespace memnav {

namespace {

// A slack above this [m/s] counts as a relaxed row.
constexpr double kRelaxedSlack = 1e-3;
constexpr double kBrakeTieBreak = 1e-4;  // weight of |u - u_brake|^2 against the squared shortfalls
constexpr double kStaticPriority = 1e4;  // weight of a static row's squared shortfall against a person row's
constexpr double kRowTolerance = 1e-9;   // [m/s] rounding in a row's a u against its b
// Slacks are bounded only so that ProxQP sees a finite box.
constexpr double kSlackBound = 1e3;

// Bounds of a QP over (v, omega, slacks...): the admissible command box, slacks in [0, kSlackBound].
void set_command_bounds(QpProblem& q, Eigen::Index n, const CommandBox& box) {
  q.x_lower = Eigen::VectorXd::Zero(n);
  q.x_upper = Eigen::VectorXd::Constant(n, kSlackBound);
  q.x_lower.head<2>() << box.v_lo, box.omega_lo;
  q.x_upper.head<2>() << box.v_hi, box.omega_hi;
}

// Throws std::invalid_argument naming the first input of a step that is not finite, or a
// position beyond kMaxCoordinate.
void check_step_inputs(const UnicycleState& s, const Command& last, const Vec2& goal) {
  const auto refuse = [](const char* what, std::initializer_list<double> values) {
    std::ostringstream msg;
    msg << "McbfController::step: " << what << " must be finite (positions within 1e8 m of the origin), got (";
    for (const double* v = values.begin(); v != values.end(); ++v) msg << (v == values.begin() ? "" : ", ") << *v;
    throw std::invalid_argument(msg.str() + ")");
  };
  const auto placed = [](const Vec2& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; };
  if (!placed(s.position()) || !std::isfinite(s.theta)) {
    refuse("the state (x, y, theta)", {s.x, s.y, s.theta});
  }
  if (!std::isfinite(last.v) || !std::isfinite(last.omega)) refuse("the last command (v, omega)", {last.v, last.omega});
  if (!placed(goal)) refuse("the goal (x, y)", {goal.x(), goal.y()});
}

double micros_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(ControlOutcome outcome) {
  switch (outcome) {
    case ControlOutcome::Nominal: return "nominal";
    case ControlOutcome::Constrained: return "constrained";
    case ControlOutcome::LeastViolation: return "least_violation";
    case ControlOutcome::Evasive: return "evasive";
    case ControlOutcome::Braking: return "braking";
  }
  return "unknown";
}

void ControllerConfig::validate() const {
  limits.validate();
  barrier.validate();
  nominal.validate();
  guidance.validate();
  stages.validate();
  yielding.validate();
  preview.validate();
  qp.validate();
  settings().check(*this);
}

McbfController::McbfController(const ControllerConfig& config)
    : config_(config), guidance_(config.guidance), stages_(config.stages, config.barrier.robot_radius), solver_(config.qp) {
  config_.validate();
}

QpProblem McbfController::build_qp(const UnicycleState& s, const CommandBox& box, const ControlOutput& out,
                                   bool with_guidance) const {
  // Variables (v, omega), then one slack for the guidance row and one shared by the yield rows.
  const Eigen::Index n_cbf = static_cast<Eigen::Index>(out.rows.size());
  const Eigen::Index n_yield = static_cast<Eigen::Index>(out.yield_rows.size());
  const Eigen::Index n = 2 + (with_guidance ? 1 : 0) + (n_yield > 0 ? 1 : 0);
  const Eigen::Index m = n_cbf + (with_guidance ? 1 : 0) + n_yield;
  QpProblem q;
  q.hessian = Eigen::MatrixXd::Zero(n, n);
  q.hessian(0, 0) = 2.0 * config_.weight_v;
  q.hessian(1, 1) = 2.0 * config_.weight_omega;
  q.linear = Eigen::VectorXd::Zero(n);
  q.linear[0] = -2.0 * config_.weight_v * out.nominal.v;
  q.linear[1] = -2.0 * config_.weight_omega * out.nominal.omega;
  q.rows = Eigen::MatrixXd::Zero(m, n);
  q.row_lower = Eigen::VectorXd::Zero(m);
  set_command_bounds(q, n, box);
  Eigen::Index r = 0;
  for (const CbfRow& row : out.rows) {
    q.rows.row(r).head<2>() = row.a;
    q.row_lower[r++] = row.b;
  }
  Eigen::Index slack = 2;
  if (with_guidance) {
    // phi^T d/dt p_a with the look-ahead point, so turning counts towards phi too.
    const Vec2 e(std::cos(s.theta), std::sin(s.theta));
    const Vec2 e_perp(-e.y(), e.x());
    q.rows(r, 0) = out.guidance.phi.dot(e);
    q.rows(r, 1) = config_.barrier.lookahead * out.guidance.phi.dot(e_perp);
    q.rows(r, slack) = 1.0;
    q.row_lower[r++] = config_.guidance.nu_phi;
    q.hessian(slack, slack) = 2.0 * config_.slack_penalty;
    ++slack;
  }
  for (const CbfRow& row : out.yield_rows) {
    q.rows.row(r).head<2>() = row.a;
    q.rows(r, slack) = 1.0;
    q.row_lower[r++] = row.b;
  }
  if (n_yield > 0) q.hessian(slack, slack) = 2.0 * config_.slack_penalty;
  return q;
}

void McbfController::least_violation(const UnicycleState& s, const Vec2& target, const CommandBox& box,
                                     const Command& last, const FieldSet& fields, ControlOutput& out) {
  const Command stop = braking_command(config_.limits, last, config_.dt);
  // No admissible command satisfies every safety row. Take the admissible command that
  // violates them least (weighted sum of squared shortfalls), nearest the brake among
  // equals: it decelerates at the limit when that is what the rows ask (approaching a
  // wall), backs or turns away when a person closes in (braking there only waits for the
  // impact), and turns when a violated heading barrier can only be left by turning. The
  // static rows weigh kStaticPriority times more: squeezed between a person who walks on
  // and a wall, the robot gives way to the person only as far as the wall allows. It does
  // not itself drive into the static world (braking keeps every static row with h >= 0).
  //   min  sum w_i s_i^2 + eps |u - u_brake|^2   s.t.  a_i u + s_i >= b_i,  s_i >= 0,  u in box.
  const auto m = static_cast<Eigen::Index>(out.rows.size());
  QpProblem q;
  q.hessian = Eigen::MatrixXd::Identity(2 + m, 2 + m) * 2.0;
  q.hessian(0, 0) = q.hessian(1, 1) = 2.0 * kBrakeTieBreak;
  q.linear = Eigen::VectorXd::Zero(2 + m);
  q.linear[0] = -2.0 * kBrakeTieBreak * stop.v;
  q.linear[1] = -2.0 * kBrakeTieBreak * stop.omega;
  q.rows = Eigen::MatrixXd::Zero(m, 2 + m);
  q.row_lower = Eigen::VectorXd(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const CbfRow& row = out.rows[static_cast<std::size_t>(i)];
    q.rows.row(i).head<2>() = row.a;
    q.rows(i, 2 + i) = 1.0;
    q.row_lower[i] = row.b;
    if (fields.entries()[static_cast<std::size_t>(row.field_index)].kind == FieldKind::Environment) {
      q.hessian(2 + i, 2 + i) = 2.0 * kStaticPriority;
    }
  }
  set_command_bounds(q, 2 + m, box);
  const QpSolution least = solver_.solve(q);
  if (acceptable(least)) {
    fall_back({least.x[0], least.x[1]}, ControlOutcome::LeastViolation, out);
    evade_a_closing_person(s, target, box, last, fields, out);
  } else {
    fall_back(stop, ControlOutcome::Braking, out);
  }
}

void McbfController::evade_a_closing_person(const UnicycleState& s, const Vec2& target, const CommandBox& box,
                                            const Command& last, const FieldSet& fields, ControlOutput& out) {
  if (!config_.preview.enabled || !config_.preview.evasion) return;
  const auto is_person = [&](int r) {
    return fields.entries()[static_cast<std::size_t>(out.rows[static_cast<std::size_t>(r)].field_index)].kind ==
           FieldKind::Dynamic;
  };
  if (std::none_of(out.conflicting_rows.begin(), out.conflicting_rows.end(), is_person)) return;
  const std::optional<Command> evasive = evasive_command(s, last, target, fields, config_.limits, config_.nominal,
                                                         config_.barrier.robot_radius, config_.preview);
  if (!evasive) return;
  const Eigen::Vector2d u(std::clamp(evasive->v, box.v_lo, box.v_hi),
                          std::clamp(evasive->omega, box.omega_lo, box.omega_hi));
  if (const std::optional<Command> kept = keeping_the_static_rows(u, box, fields, out)) {
    fall_back(*kept, ControlOutcome::Evasive, out);
  }
}

std::optional<Command> McbfController::keeping_the_static_rows(const Eigen::Vector2d& evasive, const CommandBox& box,
                                                               const FieldSet& fields, const ControlOutput& out) {
  // The static rows hold for the evasion as far as they hold for the least-violation
  // command, which gives them priority: a person is never evaded into a wall. Where the
  // evasion itself would press into a wall more, the admissible command nearest to it that
  // does not is taken: the robot keeps evading along the wall, where refusing the evasion
  // outright would swap it for the least-violation command on such steps and back on the
  // next, and the robot would go neither way.
  const Eigen::Vector2d least(out.command.v, out.command.omega);
  std::vector<const CbfRow*> static_rows;
  bool evasion_keeps_them = true;
  for (const CbfRow& row : out.rows) {
    if (fields.entries()[static_cast<std::size_t>(row.field_index)].kind != FieldKind::Environment) continue;
    static_rows.push_back(&row);
    evasion_keeps_them = evasion_keeps_them && row.a.dot(evasive) >= std::min(row.b, row.a.dot(least)) - kRowTolerance;
  }
  if (evasion_keeps_them) return Command{evasive[0], evasive[1]};
  //   min |u - u_evasive|^2   s.t.   a_i u >= min(b_i, a_i u_least) over the static rows,  u in box.
  QpProblem q;
  q.hessian = Eigen::Matrix2d::Identity() * 2.0;
  q.linear = -2.0 * evasive;
  q.rows = Eigen::MatrixXd(static_cast<Eigen::Index>(static_rows.size()), 2);
  q.row_lower = Eigen::VectorXd(q.rows.rows());
  for (Eigen::Index i = 0; i < q.rows.rows(); ++i) {
    const CbfRow& row = *static_rows[static_cast<std::size_t>(i)];
    q.rows.row(i) = row.a.transpose();
    q.row_lower[i] = std::min(row.b, row.a.dot(least));
  }
  set_command_bounds(q, 2, box);
  const QpSolution nearest = solver_.solve(q);
  if (!acceptable(nearest)) return std::nullopt;
  return Command{nearest.x[0], nearest.x[1]};
}

bool McbfController::acceptable(const QpSolution& sol) const {
  return sol.status == QpStatus::Solved ||
         (sol.status == QpStatus::SolvedInaccurate && sol.max_violation <= config_.qp.feasibility_tol);
}

void McbfController::fall_back(const Command& command, ControlOutcome outcome, ControlOutput& out) const {
  out.outcome = outcome;
  out.command = command;
  const Eigen::Vector2d u(command.v, command.omega);
  out.conflicting_rows.clear();
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    if (out.rows[i].a.dot(u) < out.rows[i].b) out.conflicting_rows.push_back(static_cast<int>(i));
  }
}

void McbfController::act_on(const UnicycleState& s, const Vec2& target, const QpSolution& sol, const CommandBox& box,
                            const Command& last, const FieldSet& fields, bool with_guidance, ControlOutput& out) {
  out.solver_status = sol.status;
  if (!acceptable(sol)) {
    // Only a proof of infeasibility sends the step to the least-violation command; an
    // unconverged solve says nothing about the rows, and its iterate is no command.
    if (sol.status == QpStatus::PrimalInfeasible) {
      least_violation(s, target, box, last, fields, out);
    } else {
      fall_back(braking_command(config_.limits, last, config_.dt), ControlOutcome::Braking, out);
    }
    return;
  }
  out.command = {sol.x[0], sol.x[1]};
  out.outcome = sol.active_rows.empty() ? ControlOutcome::Nominal : ControlOutcome::Constrained;
  Eigen::Index slack = 2;
  if (with_guidance) out.guidance_relaxed = sol.x[slack++] > kRelaxedSlack;
  if (!out.yield_rows.empty()) out.yield_relaxed = sol.x[slack] > kRelaxedSlack;
  for (const int r : sol.active_rows) {
    if (r < static_cast<int>(out.rows.size())) out.active_rows.push_back(r);
  }
}

void McbfController::reset() {
  guidance_.reset();
  stages_.reset();
  last_phi_.reset();
  preview_side_ = 0;
}

ControlOutput McbfController::step(const UnicycleState& s, const Command& last, const Vec2& goal,
                                   const FieldSet& fields) {
  const auto t0 = std::chrono::steady_clock::now();
  check_step_inputs(s, last, goal);
  ControlOutput out;
  const Vec2 p = s.position();

  // Stage first with last cycle's phi (the paper orients the rectangle along phi), then
  // phi from the stage's isoline, toward the stage's goal.
  if (config_.use_stages) {
    out.decision = stages_.select(fields, s, goal, last_phi_);
  } else {
    out.decision.goal = goal;
  }
  out.stage = out.decision.stage;
  const Vec2 target = out.decision.goal;
  if (config_.use_modulation) {
    out.guidance = guidance_.compute(fields, p, target, out.stage == Stage::Narrow);
  }
  last_phi_ = out.guidance.defined ? std::optional<Vec2>(out.guidance.phi) : std::nullopt;
  out.nominal = nominal_command(s, target, config_.nominal, config_.limits);
  out.preview = preview_nominal(s, last, target, out.nominal, fields, config_.limits, config_.nominal,
                                config_.barrier.robot_radius, config_.preview, preview_side_);
  if (!out.preview.active) {
    preview_side_ = 0;
  } else if (out.preview.replaced) {
    preview_side_ = out.preview.side;
  }
  out.nominal = out.preview.command;

  // The rows take the active stage's class-K gain and margin (the environment's, those of
  // the stage it selects alone, with stages.dynamic_people_only).
  const RowParams params = out.decision.row_params(config_.stages);
  out.rows = cbf_rows(fields, s, config_.barrier, params);
  const std::vector<CbfRow> stopping = stopping_rows(fields, s, last, config_.barrier, params.environment,
                                                     config_.limits.accel_max, config_.dt);
  out.rows.insert(out.rows.end(), stopping.begin(), stopping.end());
  out.yield_rows = yield_rows(fields, s, last, config_.barrier, config_.yielding);

  const CommandBox box = admissible_commands(config_.limits, last, config_.dt);
  const bool with_guidance = config_.use_modulation && out.guidance.defined;
  // One QP: the soft rows carry slacks of large penalty, so they hold (to about
  // 1 / penalty) whenever the safety rows allow and give way when they do not; a failed
  // hard solve first would cost a whole second solve.
  out.qp = build_qp(s, box, out, with_guidance);
  const auto ts = std::chrono::steady_clock::now();
  // Decided exactly first: when no admissible command satisfies the safety rows, no
  // solution of the QP that holds them exists, and ProxQP would spend its iterations on it.
  const bool infeasible = feasible_commands(box, out.rows).empty();
  const QpSolution sol = infeasible ? QpSolution{} : solver_.solve(out.qp);
  out.solve_us = micros_since(ts);
  if (infeasible) {
    out.solver_status = QpStatus::PrimalInfeasible;
    least_violation(s, target, box, last, fields, out);
  } else {
    act_on(s, target, sol, box, last, fields, with_guidance, out);
  }
  out.total_us = micros_since(t0);
  return out;
}

}  // namespace memnav
