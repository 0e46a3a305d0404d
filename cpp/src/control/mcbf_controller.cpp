#include "memnav/control/mcbf_controller.hpp"

#include <chrono>

#include "memnav/control/command_polygon.hpp"
#include "memnav/core/config_error.hpp"

namespace memnav {

namespace {

// A slack above this [m/s] counts as a relaxed row.
constexpr double kRelaxedSlack = 1e-3;
constexpr int kTurnSearchIterations = 40;  // ternary search of the braking turn rate
// Slacks are bounded only so that ProxQP sees a finite box.
constexpr double kSlackBound = 1e3;

double micros_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void ControllerConfig::validate() const {
  limits.validate();
  barrier.validate();
  nominal.validate();
  guidance.validate();
  stages.validate();
  yielding.validate();
  qp.validate();
  if (!(dt > 0.0 && dt <= 1.0)) throw_bad_config("control", "dt", dt, "(0, 1] s");
  if (!(weight_v > 0.0)) throw_bad_config("control", "weight_v", weight_v, "> 0");
  if (!(weight_omega > 0.0)) throw_bad_config("control", "weight_omega", weight_omega, "> 0");
  if (!(slack_penalty > 0.0)) throw_bad_config("control", "slack_penalty", slack_penalty, "> 0");
}

McbfController::McbfController(const ControllerConfig& config)
    : config_(config), guidance_(config.guidance), stages_(config.stages), solver_(config.qp) {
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
  q.x_lower = Eigen::VectorXd::Zero(n);
  q.x_upper = Eigen::VectorXd::Constant(n, kSlackBound);
  q.x_lower.head<2>() << box.v_lo, box.omega_lo;
  q.x_upper.head<2>() << box.v_hi, box.omega_hi;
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

void McbfController::brake(const CommandBox& box, const Command& last, ControlOutput& out) const {
  out.status = QpStatus::Infeasible;
  const Command stop = braking_command(config_.limits, last, config_.dt);
  // v brakes at the deceleration limit. The turn rate is chosen within its box to shrink
  // the rows' violation (sum of squares, convex in omega): the disc-shaped body sweeps no
  // new space by turning, and a barrier that depends on the heading (a violated one, after
  // a refit of its field) is left only by turning. Braking omega to zero instead can hold
  // the robot in that state for ever.
  auto violation = [&](double omega) {
    double sum = 0.0;
    for (const CbfRow& r : out.rows) {
      const double gap = r.b - (r.a[0] * stop.v + r.a[1] * omega);
      if (gap > 0.0) sum += gap * gap;
    }
    return sum;
  };
  double lo = box.omega_lo, hi = box.omega_hi;
  for (int it = 0; it < kTurnSearchIterations; ++it) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    if (violation(a) <= violation(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  double omega = 0.5 * (lo + hi);
  // Keep the plain brake's turn rate unless turning does strictly better.
  if (!(violation(omega) < violation(stop.omega) - 1e-12)) omega = stop.omega;
  out.command = {stop.v, omega};
  const Eigen::Vector2d u(out.command.v, out.command.omega);
  out.conflicting_rows.clear();
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    if (out.rows[i].a.dot(u) < out.rows[i].b) out.conflicting_rows.push_back(static_cast<int>(i));
  }
}

void McbfController::reset() {
  guidance_.reset();
  stages_.reset();
  last_phi_.reset();
}

ControlOutput McbfController::step(const UnicycleState& s, const Command& last, const Vec2& goal,
                                   const FieldSet& fields) {
  const auto t0 = std::chrono::steady_clock::now();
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

  // Every row takes the active stage's class-K gain and margin.
  const BarrierParams& params = config_.stages.params(out.stage);
  out.rows = cbf_rows(fields, s, config_.barrier, params, params);
  out.yield_rows = yield_rows(fields, s, last, config_.barrier, config_.yielding);

  const CommandBox box = admissible_commands(config_.limits, last, config_.dt);
  const bool with_guidance = config_.use_modulation && out.guidance.defined;
  // One QP: the soft rows carry slacks of large penalty, so they hold (to about
  // 1 / penalty) whenever the safety rows allow and give way when they do not; a failed
  // hard solve first would cost a whole second solve.
  out.qp = build_qp(s, box, out, with_guidance);
  const auto ts = std::chrono::steady_clock::now();
  if (feasible_commands(box, out.rows).empty()) {
    out.solve_us = micros_since(ts);
    brake(box, last, out);
    out.total_us = micros_since(t0);
    return out;
  }
  const QpSolution sol = solver_.solve(out.qp);
  out.solve_us = micros_since(ts);

  if (sol.status == QpStatus::Solved || sol.status == QpStatus::MaxIterations) {
    out.status = sol.status;
    out.command = {sol.x[0], sol.x[1]};
    Eigen::Index slack = 2;
    if (with_guidance) out.guidance_relaxed = sol.x[slack++] > kRelaxedSlack;
    if (!out.yield_rows.empty()) out.yield_relaxed = sol.x[slack] > kRelaxedSlack;
    for (const int r : sol.active_rows) {
      if (r < static_cast<int>(out.rows.size())) out.active_rows.push_back(r);
    }
  } else {
    brake(box, last, out);
  }
  out.total_us = micros_since(t0);
  return out;
}

}  // namespace memnav
