#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "memnav/control/mcbf_controller.hpp"
#include "memnav/control/stopping.hpp"

namespace memnav {
namespace {

// Points every 0.05 m along the segment a -> b, b included.
void add_segment(PointsXY& pts, const Vec2& a, const Vec2& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.05));
  const Eigen::Index at = pts.rows();
  pts.conservativeResize(at + n + 1, 2);
  for (int i = 0; i <= n; ++i) pts.row(at + i) = (a + (b - a) * (static_cast<double>(i) / n)).transpose();
}

double segment_distance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (q - (a + t * (b - a))).norm();
}

// One cluster: a wall along the robot's left at y = 0.35 that turns across its way at
// x = 1.0, as a shelf's side meets the box at its end.
const Vec2 kCorner(1.0, 0.35);
const Vec2 kSideStart(-3.0, 0.35);
const Vec2 kAcrossEnd(1.0, -2.0);

FieldSet corner_ahead() {
  PointsXY pts(0, 2);
  add_segment(pts, kSideStart, kCorner);
  add_segment(pts, kCorner, kAcrossEnd);
  FieldSet fields;
  fields.add_gpdf(FieldKind::Environment, 0, pts, 7.35, Vec2::Zero(), GpdfConfig{});
  return fields;
}

TEST(Stopping, TheFreeRunEndsWhereTheDiscMeetsTheWallAhead) {
  const FieldSet fields = corner_ahead();
  // Ahead the disc of 0.25 m meets the wall across at x = 0.75; behind, nothing within 3 m.
  EXPECT_NEAR(free_run(fields, Vec2(0.0, 0.0), Vec2::UnitX(), 0.25, 3.0), 0.75, 0.011);
  EXPECT_DOUBLE_EQ(free_run(fields, Vec2(0.0, 0.0), -Vec2::UnitX(), 0.25, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(free_run(fields, Vec2(0.0, 0.2), Vec2::UnitX(), 0.25, 3.0), 0.0);  // already touching
}

TEST(Stopping, TheBoxKeepsASpeedThatStopsWithinTheRun) {
  const CommandBox box{-1.0, 1.0, -2.0, 2.0};
  const CommandBox held = held_to_stopping_distance(box, 0.5, 0.125, 1.0, 0.0);
  EXPECT_NEAR(held.v_hi, 1.0, 1e-12);   // sqrt(2 x 1 x 0.5)
  EXPECT_NEAR(held.v_lo, -0.5, 1e-12);  // sqrt(2 x 1 x 0.125)
  // Faster than that already: the slowest speed the acceleration bound allows.
  const CommandBox fast = held_to_stopping_distance({0.95, 1.0, -2.0, 2.0}, 0.2, 1.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(fast.v_hi, 0.95);
  EXPECT_DOUBLE_EQ(fast.v_lo, 0.95);
}

// The robot at full speed along the side wall toward the corner, goal beyond the wall.
double closest_approach(bool stop_within_free_run) {
  ControllerConfig config;
  config.barrier.distance = BarrierDistance::Clearance;
  config.stop_within_free_run = stop_within_free_run;
  McbfController controller(config);
  const FieldSet fields = corner_ahead();
  UnicycleState s{-0.9, 0.0, 0.0};
  Command last{1.0, 0.0};
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 60; ++k) {
    last = controller.step(s, last, Vec2(4.0, 0.0), fields).command;
    s = unicycle_step(s, last, config.dt);
    const Vec2 p = s.position();
    closest = std::min({closest, segment_distance(p, kSideStart, kCorner), segment_distance(p, kCorner, kAcrossEnd)});
  }
  return closest - config.barrier.robot_radius;
}

TEST(Stopping, AWallAheadInTheClusterBesideTheRobotIsBrakedFor) {
  // The field's nearest point is beside the robot: its barrier row does not slow it, and
  // when the wall ahead becomes the nearest point the robot is inside its braking distance.
  EXPECT_LT(closest_approach(false), 0.0);
  EXPECT_GE(closest_approach(true), 0.0);
}

}  // namespace
}  // namespace memnav
