#include "memnav/control/mcbf_controller.hpp"

#include <chrono>

#include "memnav/core/config_error.hpp"

namespace memnav {

namespace {

// Guidance-row slack above this [m/s] counts as a relaxed row.
constexpr double kRelaxedSlack = 1e-3;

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
  if (!(dt > 0.0 && dt <= 1.0)) throw_bad_config("control", "dt", dt, "(0, 1] s");
  if (!(weight_v > 0.0)) throw_bad_config("control", "weight_v", weight_v, "> 0");
  if (!(weight_omega > 0.0)) throw_bad_config("control", "weight_omega", weight_omega, "> 0");
  if (!(slack_penalty > 0.0)) throw_bad_config("control", "slack_penalty", slack_penalty, "> 0");
}

McbfController::McbfController(const ControllerConfig& config)
    : config_(config), guidance_(config.guidance), stages_(config.stages) {
  config_.validate();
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

  const CommandBox box = admissible_commands(config_.limits, last, config_.dt);
  // Variables (v, omega) and, with the guidance row, its slack.
  auto build = [&](bool guidance_row) {
    const int n = guidance_row ? 3 : 2;
    const int m = static_cast<int>(out.rows.size()) + (guidance_row ? 1 : 0);
    QpProblem q;
    q.hessian = Eigen::MatrixXd::Zero(n, n);
    q.hessian(0, 0) = 2.0 * config_.weight_v;
    q.hessian(1, 1) = 2.0 * config_.weight_omega;
    q.linear = Eigen::VectorXd::Zero(n);
    q.linear[0] = -2.0 * config_.weight_v * out.nominal.v;
    q.linear[1] = -2.0 * config_.weight_omega * out.nominal.omega;
    q.rows = Eigen::MatrixXd::Zero(m, n);
    q.row_lower = Eigen::VectorXd::Zero(m);
    for (std::size_t i = 0; i < out.rows.size(); ++i) {
      q.rows.row(static_cast<Eigen::Index>(i)).head<2>() = out.rows[i].a;
      q.row_lower[static_cast<Eigen::Index>(i)] = out.rows[i].b;
    }
    q.x_lower = Eigen::VectorXd::Zero(n);
    q.x_upper = Eigen::VectorXd::Zero(n);
    q.x_lower.head<2>() << box.v_lo, box.omega_lo;
    q.x_upper.head<2>() << box.v_hi, box.omega_hi;
    if (guidance_row) {
      // phi^T d/dt p_a with the look-ahead point, so turning counts towards phi too.
      const Vec2 e(std::cos(s.theta), std::sin(s.theta));
      const Vec2 e_perp(-std::sin(s.theta), std::cos(s.theta));
      const Eigen::Index r = m - 1;
      q.rows(r, 0) = out.guidance.phi.dot(e);
      q.rows(r, 1) = config_.barrier.lookahead * out.guidance.phi.dot(e_perp);
      q.row_lower[r] = config_.guidance.nu_phi;
      q.rows(r, 2) = 1.0;
      q.hessian(2, 2) = 2.0 * config_.slack_penalty;
      q.x_upper[2] = 1e3;
    }
    return q;
  };

  // One solve: the guidance row carries a slack of large penalty, so it holds (to about
  // 1 / penalty) whenever the safety rows allow, and gives way when they do not; a second,
  // failed hard solve first would cost the QP's whole iteration budget.
  const bool with_guidance = config_.use_modulation && out.guidance.defined;
  const auto ts = std::chrono::steady_clock::now();
  out.qp = build(with_guidance);
  const QpSolution sol = solve_qp(out.qp);
  out.guidance_relaxed = with_guidance && sol.status == QpStatus::Solved && sol.x[2] > kRelaxedSlack;
  out.solve_us = micros_since(ts);

  if (sol.status == QpStatus::Solved || sol.status == QpStatus::MaxIterations) {
    out.status = sol.status;
    out.command = {sol.x[0], sol.x[1]};
    for (const int r : sol.active_rows) {
      if (r < static_cast<int>(out.rows.size())) out.active_rows.push_back(r);
    }
  } else {
    out.status = QpStatus::Infeasible;
    out.command = braking_command(config_.limits, last, config_.dt);
    const Eigen::Vector2d u(out.command.v, out.command.omega);
    for (std::size_t i = 0; i < out.rows.size(); ++i) {
      if (out.rows[i].a.dot(u) < out.rows[i].b) out.conflicting_rows.push_back(static_cast<int>(i));
    }
  }
  out.total_us = micros_since(t0);
  return out;
}

}  // namespace memnav
