#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "memnav/control/ce_cbf_controller.hpp"
#include "memnav/control/circulation.hpp"

namespace memnav {
namespace {

// The authors' simulation: a 0.1 m robot at 0.2 sqrt(2) m/s, 20 ms steps, a 360-beam
// LiDAR of 0.5 m, and no turn-rate or acceleration limits worth the name.
CeCbfConfig their_sim() {
  CeCbfConfig c;
  c.limits.v_max = 0.2 * std::sqrt(2.0);
  c.limits.v_min = -c.limits.v_max;
  c.limits.omega_max = 20.0;
  c.limits.accel_max = 50.0;
  c.limits.alpha_max = 100.0;
  c.robot_radius = 0.1;
  c.dt = 0.02;
  return c;
}

// Returns of a 1-degree LiDAR at `sensor` (heading `theta`) off a disc, closer than `range`.
PointsXY disc_scan(const Vec2& sensor, double theta, const Vec2& center, double radius, double range) {
  PointsXY out(360, 2);
  Eigen::Index n = 0;
  const Vec2 m = sensor - center;
  for (int k = 0; k < 360; ++k) {
    const Vec2 d(std::cos(theta + k * M_PI / 180), std::sin(theta + k * M_PI / 180));
    const double b = m.dot(d), c = m.squaredNorm() - radius * radius;
    const double disc = b * b - c;
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0 && t < range) out.row(n++) = (sensor + t * d).transpose();
  }
  return out.topRows(n);
}

struct DiscRun {
  bool reached = false;
  double min_clearance = std::numeric_limits<double>::infinity();  // body to disc [m]
  UnicycleState final;
  double final_speed = 0.0;
};

DiscRun run_disc(const CeCbfConfig& config, double seconds) {
  const Vec2 center(0.0, 0.0), goal(1.2, 0.0);
  const double radius = 0.3;
  CeCbfController controller(config);
  UnicycleState s{-1.2, 0.0, 0.0};
  Command last;
  DiscRun run;
  for (int i = 0; i < static_cast<int>(seconds / config.dt); ++i) {
    controller.observe(disc_scan(s.position(), s.theta, center, radius, config.sensing_range), s.position());
    const CeCbfOutput out = controller.step(s, last, goal);
    last = out.command;
    s = unicycle_step(s, last, config.dt);
    run.min_clearance = std::min(run.min_clearance, (s.position() - center).norm() - radius - config.robot_radius);
    if ((s.position() - goal).norm() < 0.1) {  // the look-ahead point converges, the centre 0.06 m behind
      run.reached = true;
      break;
    }
  }
  run.final = s;
  run.final_speed = std::abs(last.v);
  return run;
}

TEST(CeCbf, CirculatesAroundADiscWhereThePlainCbfStalls) {
  const DiscRun ce = run_disc(their_sim(), 60.0);
  EXPECT_TRUE(ce.reached) << "stopped at " << ce.final.x << ", " << ce.final.y;
  EXPECT_GT(ce.min_clearance, 0.0);

  CeCbfConfig plain = their_sim();
  plain.circulation.enabled = false;
  const DiscRun cbf = run_disc(plain, 60.0);
  EXPECT_FALSE(cbf.reached);
  EXPECT_LT(cbf.final.x, -0.3);  // in front of the disc
  EXPECT_NEAR(cbf.final.y, 0.0, 0.01);  // on the line to the goal: the symmetric equilibrium
  EXPECT_LT(cbf.final_speed, 1e-3);
  EXPECT_GT(cbf.min_clearance, 0.0);
}

TEST(CeCbf, NoReturnsInRangeGivesTheNominalCommand) {
  CeCbfController controller(their_sim());
  PointsXY far(2, 2);
  far << 3.0, 0.0, 0.0, -2.0;  // beyond the 0.5 m sensing range
  const CeCbfScan scan = controller.observe(far, Vec2::Zero());
  EXPECT_EQ(scan.in_range, 0u);
  const UnicycleState s{0.0, 0.0, 0.3};
  const CeCbfOutput out = controller.step(s, Command{0.1, 0.0}, Vec2(2.0, 1.0));
  EXPECT_FALSE(out.solver_status.has_value());
  EXPECT_EQ(out.outcome, ControlOutcome::Nominal);
  const Vec2 p_a = s.position() + 0.06 * Vec2(std::cos(0.3), std::sin(0.3));
  const Vec2 u_nom = 0.2 * std::sqrt(2.0) * (Vec2(2.0, 1.0) - p_a).normalized();
  EXPECT_NEAR((out.u - u_nom).norm(), 0.0, 1e-12);
  EXPECT_NEAR(out.command.v, std::cos(0.3) * u_nom.x() + std::sin(0.3) * u_nom.y(), 1e-12);
  EXPECT_NEAR(out.command.omega, (-std::sin(0.3) * u_nom.x() + std::cos(0.3) * u_nom.y()) / 0.06, 1e-12);
}

// The QP's answer against a brute-force search over a fine grid of the command box.
TEST(CeCbf, QpAnswerMatchesABruteForceGrid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    CeCbfController controller(their_sim());
    PointsXY scan(12, 2);
    const Vec2 base(0.35 + 0.1 * unit(rng), 0.2 * unit(rng));
    for (int i = 0; i < 12; ++i) scan.row(i) = (base + Vec2(0.02 * i, 0.08 * unit(rng))).transpose();
    controller.observe(scan, Vec2::Zero());
    const UnicycleState s{0.05 * unit(rng), 0.05 * unit(rng), 0.5 * unit(rng)};
    const CeCbfOutput out = controller.step(s, Command{}, Vec2(2.0, 2.0 * unit(rng)));
    ASSERT_TRUE(out.solver_status.has_value());
    if (out.outcome != ControlOutcome::Nominal && out.outcome != ControlOutcome::Constrained) continue;
    const QpProblem& qp = out.qp;
    auto cost = [&](const Vec2& u) { return 0.5 * u.dot(qp.hessian * u) + qp.linear.dot(u); };
    auto feasible = [&](const Vec2& u, double tol) {
      return ((qp.rows * u - qp.row_lower).array() >= -tol).all() && (u.array() >= qp.x_lower.array() - tol).all() &&
             (u.array() <= qp.x_upper.array() + tol).all();
    };
    const int n = 801;
    double best = std::numeric_limits<double>::infinity();
    Vec2 best_u = Vec2::Zero();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const Vec2 u(qp.x_lower[0] + (qp.x_upper[0] - qp.x_lower[0]) * i / (n - 1),
                     qp.x_lower[1] + (qp.x_upper[1] - qp.x_lower[1]) * j / (n - 1));
        if (feasible(u, 0.0) && cost(u) < best) best = cost(u), best_u = u;
      }
    }
    ASSERT_TRUE(std::isfinite(best)) << "trial " << trial;
    EXPECT_TRUE(feasible(out.u, 1e-7)) << "trial " << trial;
    EXPECT_LE(cost(out.u), best + 1e-9) << "trial " << trial;
    EXPECT_LT((out.u - best_u).norm(), 5e-3) << "trial " << trial;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Circulation, SigmoidHoldAndRelease) {
  CirculationConfig c;
  CirculationGain gain(c);
  const double u_m = 0.2 * std::sqrt(2.0), k_abs = u_m / std::sqrt(2.0);
  const Vec2 grad(-2.0, 0.0);  // h grows toward -x: the obstacle lies at +x
  // Below the floor b = 0.673, h counts as b: heading straight in (cos psi = 1) at h = 0.5.
  CirculationGain floored(c);
  const double at_floor = 2.0 / (1.0 + std::exp(-30.0 * (1.0 / c.h_floor() - 1.0 / 0.8))) - 1.0;
  EXPECT_NEAR(floored.update(0.5, grad, Vec2(0.2, 0.0), u_m, 2.0).k_cir, at_floor, 1e-12);
  // At h = 0.7, straight in.
  CirculationTerm t = gain.update(0.7, grad, Vec2(0.2, 0.0), u_m, 2.0);
  const double expected = 2.0 / (1.0 + std::exp(-30.0 * (1.0 / 0.7 - 1.0 / 0.8))) - 1.0;
  EXPECT_NEAR(t.cos_psi, 1.0, 1e-12);
  EXPECT_NEAR(t.k_cir, expected, 1e-12);
  EXPECT_NEAR(t.direction.x(), 0.0, 1e-12);  // R(+90) of (-1, 0)
  EXPECT_NEAR(t.direction.y(), -1.0, 1e-12);
  EXPECT_TRUE(t.holding);  // expected > 0.99
  EXPECT_NEAR(t.k_sts, ((k_abs - u_m) + (k_abs + u_m) * expected) / 2.0, 1e-12);
  // Held at 1 while turned away, until 0.3 m closer to the goal than at the start of the hold.
  t = gain.update(0.7, grad, Vec2(-0.2, 0.0), u_m, 1.8);
  EXPECT_EQ(t.k_cir, 1.0);
  EXPECT_NEAR(t.k_sts, k_abs, 1e-12);
  t = gain.update(0.7, grad, Vec2(-0.2, 0.0), u_m, 1.69);
  EXPECT_FALSE(t.holding);
  EXPECT_LT(t.k_cir, -0.99);  // cos psi = -1
  EXPECT_NEAR(c.h_floor(), std::cos(M_PI / 8) / (1.25 + 3.66 / 30.0), 1e-12);
}

TEST(CeCbf, BadSettingsThrow) {
  CeCbfConfig c;
  c.sensing_range = -1.0;
  EXPECT_THROW(CeCbfController{c}, std::invalid_argument);
  c = CeCbfConfig{};
  c.circulation.speed_ratio = 2.0;
  EXPECT_THROW(CeCbfController{c}, std::invalid_argument);
  c = CeCbfConfig{};
  c.robot_radius = 0.0;
  EXPECT_THROW(CeCbfController{c}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
