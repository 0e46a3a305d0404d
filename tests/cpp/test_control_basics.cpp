#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "memnav/control/barrier.hpp"
#include "memnav/control/qp_solver.hpp"
#include "memnav/control/unicycle.hpp"
#include "memnav/field/gpdf.hpp"

namespace memnav {
namespace {

QpProblem two_var_problem(const Eigen::Vector2d& u_nom) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = -u_nom;
  p.rows = Eigen::MatrixXd(0, 2);
  p.row_lower = Eigen::VectorXd(0);
  p.x_lower = Eigen::Vector2d(-10, -10);
  p.x_upper = Eigen::Vector2d(10, 10);
  return p;
}

TEST(QpSolver, ProjectionOntoAHalfPlaneMatchesTheClosedForm) {
  const Eigen::Vector2d u_nom(1.0, 0.5);
  const Eigen::RowVector2d a(0.6, -0.8);
  const double b = 0.7;
  QpProblem p = two_var_problem(u_nom);
  p.rows = a;
  p.row_lower = Eigen::VectorXd::Constant(1, b);
  const QpSolution s = solve_qp(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  const Eigen::Vector2d expected = u_nom + std::max(0.0, b - a.dot(u_nom)) / a.squaredNorm() * a.transpose();
  EXPECT_NEAR((s.x - expected).norm(), 0.0, 1e-7);
  ASSERT_EQ(s.active_rows.size(), 1u);
  // Inactive row: the nominal command comes back.
  p.row_lower[0] = -5.0;
  const QpSolution free = solve_qp(p);
  EXPECT_NEAR((free.x - u_nom).norm(), 0.0, 1e-7);
  EXPECT_TRUE(free.active_rows.empty());
}

TEST(QpSolver, BoxBoundsClipAndConflictsArePrimalInfeasible) {
  QpProblem p = two_var_problem({3.0, -4.0});
  p.x_lower << -1.0, -2.0;
  p.x_upper << 1.0, 2.0;
  const QpSolution s = solve_qp(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_NEAR(s.x[0], 1.0, 1e-7);
  EXPECT_NEAR(s.x[1], -2.0, 1e-7);
  // v >= 1.5 against v <= 1: no solution, and it says so.
  p.rows = Eigen::RowVector2d(1.0, 0.0);
  p.row_lower = Eigen::VectorXd::Constant(1, 1.5);
  const QpSolution bad = solve_qp(p);
  EXPECT_EQ(bad.status, QpStatus::PrimalInfeasible);
  EXPECT_GT(bad.max_violation, 1e-3);
  EXPECT_STREQ(to_string(bad.status), "primal_infeasible");
}

TEST(Unicycle, ExactStepAndAdmissibleBox) {
  UnicycleState s{0.0, 0.0, 0.0};
  // A quarter circle of radius 1: v = 1, omega = 1 for pi/2 s.
  const UnicycleState q = unicycle_step(s, {1.0, 1.0}, M_PI / 2);
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
  EXPECT_NEAR(q.theta, M_PI / 2, 1e-12);
  const UnicycleState straight = unicycle_step({1.0, 2.0, M_PI}, {0.5, 0.0}, 2.0);
  EXPECT_NEAR(straight.x, 0.0, 1e-12);
  UnicycleLimits limits;
  const CommandBox box = admissible_commands(limits, {0.98, -1.9}, 0.05);
  EXPECT_NEAR(box.v_lo, 0.93, 1e-12);
  EXPECT_NEAR(box.v_hi, 1.0, 1e-12);
  EXPECT_NEAR(box.omega_lo, -2.0, 1e-12);
  EXPECT_NEAR(box.omega_hi, -1.75, 1e-12);
  const Command brake = braking_command(limits, {0.98, -1.9}, 0.05);
  EXPECT_NEAR(brake.v, 0.93, 1e-12);
  EXPECT_NEAR(brake.omega, -1.75, 1e-12);
  // Outside the limits (e.g. after they were lowered): the box is the nearest part.
  const CommandBox outside = admissible_commands(limits, {3.0, 0.0}, 0.05);
  EXPECT_NEAR(outside.v_lo, 1.0, 1e-12);
  EXPECT_NEAR(outside.v_hi, 1.0, 1e-12);
}

// dh/dt from the rows against a finite difference of h along the motion, for commands `us`.
void expect_barrier_derivative(const DistanceField& field, const Vec2& v_obs, const BarrierConfig& config,
                               std::initializer_list<Command> us = {{0.8, 0.0}, {0.0, 1.5}, {-0.5, -1.0}}) {
  const BarrierForm form = config.form;
  const UnicycleState s{0.4, -1.3, 0.7};
  for (const Command u : us) {
    const BarrierValue b = evaluate_barrier(field, v_obs, s, config, 0.05);
    const double dt = 1e-6;
    const UnicycleState next = unicycle_step(s, u, dt);
    // The obstacle moved by v_obs dt: equivalent to the robot moving by -v_obs dt.
    UnicycleState shifted = next;
    shifted.x -= v_obs.x() * dt;
    shifted.y -= v_obs.y() * dt;
    const double h1 = evaluate_barrier(field, v_obs, shifted, config, 0.05).h;
    const double fd = (h1 - b.h) / dt;
    EXPECT_NEAR(b.lg_h.dot(Eigen::Vector2d(u.v, u.omega)) + b.drift, fd, 1e-4)
        << "form " << static_cast<int>(form) << " u = (" << u.v << ", " << u.omega << ")";
  }
}

TEST(Barrier, RowsMatchFiniteDifferencesOfH) {
  PointsXY pts(80, 2);
  for (int i = 0; i < 80; ++i) pts.row(i) << 1.5 + 0.7 * std::cos(2 * M_PI * i / 80), 0.3 + 0.5 * std::sin(2 * M_PI * i / 80);
  const Gpdf gpdf(pts);
  const CircleField person({-0.8, 0.2}, 0.3);
  for (const BarrierDistance distance : {BarrierDistance::Field, BarrierDistance::Clearance}) {
    for (const BarrierForm form :
         {BarrierForm::LookAhead, BarrierForm::HeadingAugmented, BarrierForm::HeadingBounded}) {
      BarrierConfig config;
      config.form = form;
      config.distance = distance;
      config.heading_weight = 0.1;
      // The clearance's Hessian is zero by design (the boundary taken as flat, not as the
      // nearest sample point's circle), so with a heading term only turning is exact there.
      const bool curvature_ignored = distance == BarrierDistance::Clearance && form != BarrierForm::LookAhead;
      if (curvature_ignored) {
        expect_barrier_derivative(gpdf, Vec2::Zero(), config, {{0.0, 1.5}, {0.0, -1.0}});
        config.heading_weight = 0.0;
      }
      expect_barrier_derivative(gpdf, Vec2::Zero(), config);
      expect_barrier_derivative(person, Vec2(0.6, -0.4), config);
    }
  }
}

// The robot backs straight toward a disc it faces away from, as fast as its one CBF row
// allows (omega = 0): the distance from the disc's edge where it comes to rest.
double rest_distance_backing_toward(const BarrierConfig& config) {
  const CircleField disc({0.0, 0.0}, 0.5);
  const BarrierParams narrow{2.0, 0.0};
  UnicycleState s{1.5, 0.0, 0.0};  // facing +x, away from the disc
  for (int k = 0; k < 400; ++k) {
    const BarrierValue b = evaluate_barrier(disc, Vec2::Zero(), s, config, narrow.margin);
    // a0 v >= -gain h - drift with a0 = <grad d, e> = 1 here.
    const double v = std::max(-0.5, (-narrow.gain * b.h - b.drift) / b.lg_h[0]);
    s = unicycle_step(s, {v, 0.0}, 0.05);
  }
  return disc.distance(s.position());
}

TEST(Barrier, TheBoundedHeadingTermKeepsABackingRobotOffTheObstacle) {
  BarrierConfig config;
  config.heading_weight = 0.05;
  config.form = BarrierForm::HeadingAugmented;
  // The paper's term adds w facing away: backing in the narrow stage (margin 0), the disc
  // (r = 0.25) ends w inside.
  EXPECT_NEAR(rest_distance_backing_toward(config), config.robot_radius - config.heading_weight, 1e-3);
  config.form = BarrierForm::HeadingBounded;
  EXPECT_NEAR(rest_distance_backing_toward(config), config.robot_radius, 1e-3);
  // Facing the obstacle the two forms are one (to the smooth minimum's 1e-6 there).
  const CircleField disc({0.0, 0.0}, 0.5);
  const UnicycleState facing{1.5, 0.3, M_PI - 0.4};
  const BarrierValue bounded = evaluate_barrier(disc, Vec2::Zero(), facing, config, 0.05);
  config.form = BarrierForm::HeadingAugmented;
  const BarrierValue paper = evaluate_barrier(disc, Vec2::Zero(), facing, config, 0.05);
  EXPECT_NEAR(bounded.h, paper.h, 1e-6);
  EXPECT_NEAR(bounded.lg_h[1], paper.lg_h[1], 1e-6);
  EXPECT_LT(bounded.h, disc.distance(facing.position()) - config.robot_radius - 0.05);
  // Facing away with a margin above w (a person's 0.2 m) they are one too; with none
  // the bounded term is gone (to its smooth corner's 1e-4, and never above the distance).
  const UnicycleState away{1.5, 0.3, 0.2};
  config.form = BarrierForm::HeadingBounded;
  const double bounded_person = evaluate_barrier(disc, Vec2::Zero(), away, config, 0.2).h;
  const double bounded_narrow = evaluate_barrier(disc, Vec2::Zero(), away, config, 0.0).h;
  config.form = BarrierForm::HeadingAugmented;
  EXPECT_NEAR(bounded_person, evaluate_barrier(disc, Vec2::Zero(), away, config, 0.2).h, 1e-4);
  EXPECT_NEAR(bounded_narrow, disc.distance(away.position()) - config.robot_radius, 1e-4);
  EXPECT_LE(bounded_narrow, disc.distance(away.position()) - config.robot_radius);
}

// A robot driving at 1 m/s straight at a wall 3 m ahead, each period at the fastest speed
// its rows allow (or braking at the limit when none is admissible): the smallest true
// distance from the wall's line to the robot's centre on the way.
double closest_approach_to_a_wall(const BarrierConfig& config, const BarrierParams& params) {
  PointsXY wall(121, 2);
  for (int i = 0; i <= 120; ++i) wall.row(i) << 3.0, -3.0 + 0.05 * i;
  FieldSet fields;
  fields.add_gpdf(FieldKind::Environment, 1, wall, 6.0, Vec2::Zero(), GpdfConfig{});
  const UnicycleLimits limits;
  const double dt = 0.05;
  UnicycleState s{0.0, 0.0, 0.0};
  Command last{1.0, 0.0};
  double closest = 3.0;
  for (int k = 0; k < 200; ++k) {
    std::vector<CbfRow> rows = cbf_rows(fields, s, config, params);
    const std::vector<CbfRow> stopping = stopping_rows(fields, s, last, config, params, limits.accel_max, dt);
    rows.insert(rows.end(), stopping.begin(), stopping.end());
    const CommandBox box = admissible_commands(limits, last, dt);
    double v = box.v_hi;
    for (const CbfRow& row : rows) {
      if (row.a[0] < 0.0) v = std::min(v, row.b / row.a[0]);  // omega = 0
    }
    last = {std::clamp(v, box.v_lo, box.v_hi), 0.0};
    s = unicycle_step(s, last, dt);
    closest = std::min(closest, 3.0 - s.x);
  }
  return closest;
}

TEST(Barrier, StoppingRowsBrakeInTimeForAWallAhead) {
  BarrierConfig config;
  const BarrierParams brisk{4.0, 0.0};  // a class-K gain that closes faster than the robot can brake
  config.stopping_rows = false;
  const double first_order = closest_approach_to_a_wall(config, brisk);
  config.stopping_rows = true;
  const double with_stopping = closest_approach_to_a_wall(config, brisk);
  EXPECT_LT(first_order, config.robot_radius);  // the first-order rows alone: into the wall (0.21 m)
  EXPECT_GE(with_stopping, config.robot_radius);
  EXPECT_LT(with_stopping, config.robot_radius + 0.25);  // and it still drives up to the wall (0.44 m)
}

TEST(Barrier, TheClearanceSeesTheWholeAisleTheGpdfDistanceDoesNot) {
  // A 0.91 m aisle: two 4 m walls of one point set, 0.05 m apart along each, joined at one
  // end as shelves are by the wall behind them.
  PointsXY pts(0, 2);
  auto add = [&pts](double x, double y) {
    pts.conservativeResize(pts.rows() + 1, 2);
    pts.row(pts.rows() - 1) << x, y;
  };
  for (int i = 0; i <= 80; ++i) {
    add(0.05 * i, 0.455);
    add(0.05 * i, -0.455);
  }
  for (int i = 1; i < 18; ++i) add(4.0, -0.455 + 0.05 * i);
  const Gpdf gpdf(pts);
  BarrierConfig config;  // robot radius 0.25 m
  const UnicycleState centre{2.0, 0.0, 0.0};
  config.distance = BarrierDistance::Field;
  EXPECT_LT(evaluate_barrier(gpdf, Vec2::Zero(), centre, config, 0.0).h, -0.05);
  config.distance = BarrierDistance::Clearance;
  const double h = evaluate_barrier(gpdf, Vec2::Zero(), centre, config, 0.0).h;
  EXPECT_GT(h, 0.2);
  EXPECT_LE(h, 0.455 - 0.25);
}

}  // namespace
}  // namespace memnav
