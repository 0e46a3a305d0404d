#include <gtest/gtest.h>

#include <vector>

#include "memnav/control/guidance.hpp"

namespace memnav {
namespace {

// A 6 m wall along y = 0 sampled every `spacing` [m]: the resampled points of a long
// boundary are this sparse.
FieldSet sampled_wall(double spacing) {
  const int n = static_cast<int>(6.0 / spacing) + 1;
  PointsXY points(n, 2);
  for (int i = 0; i < n; ++i) points.row(i) << i * spacing, 0.0;
  FieldSet fields;
  fields.add_gpdf(FieldKind::Environment, 0, points, 12.0, Vec2::Zero(), GpdfConfig{});
  return fields;
}

// How often phi turns by more than 90 degrees from one cycle to the next while the robot
// slides 1 m along the wall, 0.4 m off it, in 5 mm steps, in the narrow stage; the goal lies
// beyond the wall's far end on its other side.
int narrow_reversals(const FieldSet& fields, double narrow_level) {
  GuidanceConfig config;
  config.narrow_level = narrow_level;
  Guidance guidance(config);
  const Vec2 goal(7.0, -1.0);
  int reversals = 0;
  Vec2 previous = Vec2::Zero();
  for (int i = 0; i <= 200; ++i) {
    const GuidanceResult g = guidance.compute(fields, Vec2(1.0 + 0.005 * i, 0.4), goal, true);
    EXPECT_TRUE(g.defined);
    reversals += g.phi.dot(previous) < 0.0;
    previous = g.phi;
  }
  return reversals;
}

TEST(Guidance, NarrowStagePhiHoldsItsDirectionAlongAWallAboveTheZeroIsoline) {
  for (const double spacing : {0.05, 0.15, 0.25}) {
    const FieldSet fields = sampled_wall(spacing);
    EXPECT_EQ(narrow_reversals(fields, 0.1), 0) << "spacing " << spacing;
    // The GPDF is an unsigned distance: on its zero isoline, the wall itself, the gradient
    // takes either side's sign, so the tangent there, and phi with it, flips from cycle to
    // cycle (the paper's projection, the default).
    EXPECT_GT(narrow_reversals(fields, GuidanceConfig{}.narrow_level), 40) << "spacing " << spacing;
  }
}

// The outline of an axis-aligned box, sampled every 0.1 m.
PointsXY box_outline(const Vec2& lo, const Vec2& hi) {
  std::vector<Vec2> pts;
  for (double x = lo.x(); x < hi.x(); x += 0.1) pts.emplace_back(x, lo.y()), pts.emplace_back(x, hi.y());
  for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.1) pts.emplace_back(lo.x(), y), pts.emplace_back(hi.x(), y);
  PointsXY out(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return out;
}

TEST(Guidance, TheObstructingClusterIsTheNearestThatTheStraightWayPassesTooClose) {
  // A 6 x 6 m room (one cluster, its box holds the whole way) and a 2 x 0.4 m desk inside it.
  FieldSet fields;
  fields.add_gpdf(FieldKind::Environment, 0, box_outline({0.0, 0.0}, {6.0, 6.0}), 24.0, Vec2::Zero(), GpdfConfig{});
  fields.add_gpdf(FieldKind::Environment, 1, box_outline({3.0, 2.8}, {5.0, 3.2}), 4.8, Vec2::Zero(), GpdfConfig{});
  const Guidance guidance;
  // Across the middle of the room, clear of the desk: nothing obstructs.
  EXPECT_EQ(guidance.obstructing_field(fields, {1.5, 1.5}, {4.5, 1.5}), -1);
  // Into the desk: the desk, though the room's west wall is as near the robot.
  EXPECT_EQ(guidance.obstructing_field(fields, {1.5, 3.0}, {4.5, 3.0}), 1);
  // Along the room's wall at 0.2 m: the wall.
  EXPECT_EQ(guidance.obstructing_field(fields, {1.0, 0.2}, {5.0, 0.2}), 0);
  // Out through the wall to a goal outside: the wall, the nearer of the two to the robot.
  EXPECT_EQ(guidance.obstructing_field(fields, {5.5, 3.0}, {8.0, 3.0}), 0);
  // Beyond the activation range of both: nothing.
  EXPECT_EQ(guidance.obstructing_field(fields, {12.0, 3.0}, {-6.0, 3.0}), -1);
}

TEST(Guidance, TowardARoutesWaypointPhiTakesTheWaypointsSideAndNoRolloutRuns) {
  // Inside a 6 x 6 m room, 0.3 m off its south wall, waypoints along the wall either way.
  FieldSet fields;
  fields.add_gpdf(FieldKind::Environment, 0, box_outline({0.0, 0.0}, {6.0, 6.0}), 24.0, Vec2::Zero(), GpdfConfig{});
  const Vec2 robot(3.0, 0.3);
  GuidanceConfig route;
  route.toward_target = true;
  for (const Vec2& waypoint : {Vec2(0.8, 0.4), Vec2(5.2, 0.4), Vec2(1.5, 0.9)}) {
    Guidance guidance(route);
    const GuidanceResult g = guidance.compute(fields, robot, waypoint, false);
    ASSERT_TRUE(g.defined) << "the straight way passes the wall too close";
    EXPECT_GT(g.phi.dot(waypoint - robot), 0.0);
    EXPECT_NEAR(std::abs(g.phi.x()), 1.0, 0.05) << "along the wall";
    EXPECT_TRUE(g.rollout.empty());
  }
  // A waypoint straight through the wall (it never is one on a route): the rollouts decide.
  EXPECT_FALSE(Guidance(route).compute(fields, robot, Vec2(3.0, -2.0), false).rollout.empty());
  // The paper's guidance (the default) always rolls out.
  EXPECT_FALSE(Guidance().compute(fields, robot, Vec2(0.8, 0.4), false).rollout.empty());
}

}  // namespace
}  // namespace memnav
