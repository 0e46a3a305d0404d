#include <gtest/gtest.h>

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

}  // namespace
}  // namespace memnav
