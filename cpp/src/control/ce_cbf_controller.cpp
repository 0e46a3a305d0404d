#include "memnav/control/ce_cbf_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace memnav {

namespace {

using Clock = std::chrono::steady_clock;

double micros_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// Row indices of the QP.
constexpr int kCbfRow = 0;
constexpr int kCirculationRow = 1;

}  // namespace

void CeCbfConfig::validate() const {
  settings().check(*this);
  limits.validate();
  gp.validate();
  circulation.validate();
  qp.validate();
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius)) {
    throw_bad_setting("robot.radius", robot_radius, "(0, inf) m");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) throw_bad_setting("control.dt", dt, "(0, inf) s");
}

CeCbfController::CeCbfController(const CeCbfConfig& config)
    : config_(config), gp_(config.gp), circulation_(config.circulation), solver_(config.qp) {
  config_.validate();
}

void CeCbfController::reset() {
  gp_ = SafetyGp(config_.gp);
  circulation_.reset();
  last_u_.reset();
}

CeCbfScan CeCbfController::observe(const Eigen::Ref<const PointsXY>& returns, const Vec2& sensor_xy) {
  const auto t0 = Clock::now();
  CeCbfScan scan;
  scan.returns = static_cast<std::size_t>(returns.rows());
  PointsXY near(returns.rows(), 2);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < returns.rows(); ++i) {
    if (!returns.row(i).allFinite()) {
      ++scan.dropped;
      continue;
    }
    // The authors' LiDAR reports a beam at its maximum range as no return: strictly closer.
    if ((returns.row(i).transpose() - sensor_xy).norm() < config_.sensing_range) near.row(n++) = returns.row(i);
  }
  scan.in_range = static_cast<std::size_t>(n);
  gp_ = SafetyGp(near.topRows(n), config_.gp);
  scan.points = gp_.size();
  scan.fit_us = micros_since(t0);
  return scan;
}

Vec2 CeCbfController::nominal(const Vec2& lookahead_point, const Vec2& goal) const {
  const Vec2 u = config_.gain * (goal - lookahead_point);
  const double u_m = config_.limits.v_max;
  return u.norm() > u_m ? Vec2(u_m * u.normalized()) : u;
}

QpProblem CeCbfController::build_qp(const Vec2& u_nom, const CeCbfOutput& out) const {
  QpProblem qp;
  // |u - u_nom|^2 = u^T u - 2 u_nom^T u + const: the authors' P = 2 I, q = -2 u_nom.
  qp.hessian = 2.0 * Eigen::Matrix2d::Identity();
  qp.linear = -2.0 * u_nom;
  const int rows = out.circulation ? 2 : 1;
  qp.rows.resize(rows, 2);
  qp.row_lower.resize(rows);
  qp.rows.row(kCbfRow) = out.grad_h.transpose();
  qp.row_lower[kCbfRow] = config_.h_margin - out.h;
  if (out.circulation) {
    qp.rows.row(kCirculationRow) = out.circulation->direction.transpose();
    qp.row_lower[kCirculationRow] = out.circulation->k_sts;
  }
  const double box = config_.limits.v_max / std::sqrt(2.0);
  qp.x_lower = Eigen::Vector2d::Constant(-box);
  qp.x_upper = Eigen::Vector2d::Constant(box);
  return qp;
}

void CeCbfController::act_on(const QpSolution& sol, CeCbfOutput& out) {
  out.solver_status = sol.status;
  const bool accepted = sol.status == QpStatus::Solved ||
                        (sol.status == QpStatus::SolvedInaccurate && sol.max_violation <= config_.qp.feasibility_tol);
  if (accepted) {
    out.u = sol.x;
    last_u_ = out.u;
    for (const int row : sol.active_rows) {
      out.cbf_active |= row == kCbfRow;
      out.circulation_active |= row == kCirculationRow && out.circulation.has_value();
    }
    out.outcome = out.cbf_active || out.circulation_active ? ControlOutcome::Constrained : ControlOutcome::Nominal;
  } else if (last_u_) {
    out.u = *last_u_;
    out.held_previous = true;
    out.outcome = ControlOutcome::LeastViolation;
  } else {
    out.u = Vec2::Zero();
    out.outcome = ControlOutcome::Braking;
  }
}

void CeCbfController::to_unicycle(double theta, const Command& last, CeCbfOutput& out) const {
  const Vec2 e(std::cos(theta), std::sin(theta));
  const Vec2 e_perp(-e.y(), e.x());
  const Command mapped{e.dot(out.u), e_perp.dot(out.u) / config_.lookahead};
  const CommandBox box = admissible_commands(config_.limits, last, config_.dt);
  out.command = {std::clamp(mapped.v, box.v_lo, box.v_hi), std::clamp(mapped.omega, box.omega_lo, box.omega_hi)};
  out.limited = out.command.v != mapped.v || out.command.omega != mapped.omega;
}

CeCbfOutput CeCbfController::step(const UnicycleState& s, const Command& last, const Vec2& goal) {
  const auto t0 = Clock::now();
  CeCbfOutput out;
  const Vec2 p_a = s.position() + config_.lookahead * Vec2(std::cos(s.theta), std::sin(s.theta));
  out.u_nominal = nominal(p_a, goal);
  out.points = gp_.size();
  if (gp_.empty()) {
    out.u = out.u_nominal;
    out.h = config_.gp.prior - config_.robot_radius;
  } else {
    const SafetyValue sv = gp_.evaluate(p_a);
    out.h = sv.value - config_.robot_radius;
    out.grad_h = sv.gradient;
    // The tangent needs a direction; a gradient of exactly zero (no return within reach
    // of the kernel's floating-point support) leaves the CBF row alone.
    if (config_.circulation.enabled && out.grad_h.squaredNorm() > 0.0) {
      out.circulation = circulation_.update(out.h, out.grad_h, out.u_nominal, config_.limits.v_max,
                                            (goal - s.position()).norm());
    }
    out.qp = build_qp(out.u_nominal, out);
    act_on(solver_.solve(out.qp), out);
  }
  to_unicycle(s.theta, last, out);
  out.step_us = micros_since(t0);
  return out;
}

}  // namespace memnav
