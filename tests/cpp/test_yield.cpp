// Yield rows: the swept distance of a moving disc is the capsule distance, and inside the
// swept region the row pushes across the obstacle's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "memnav/control/yield.hpp"
#include "memnav/field/circle_field.hpp"

namespace memnav {
namespace {

double capsule_distance(const Vec2& q, const Vec2& a, const Vec2& b, double r) {
  const Vec2 ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + t * ab)).norm() - r;
}

TEST(Yield, SweptDistanceOfADiscIsTheCapsuleDistance) {
  const Vec2 c(4.0, 0.5);
  const CircleField disc(c, 0.3);
  const Vec2 w(-1.5, 0.2);
  YieldConfig cfg;
  const Vec2 far_end = c + 2.0 * cfg.horizon * w;  // the search runs over [0, 2 T]
  for (double x = -2.0; x <= 8.0; x += 0.7) {
    for (double y = -2.0; y <= 2.0; y += 0.45) {
      const Vec2 q(x, y);
      const SweptDistance sd = swept_distance(disc, w, q, Vec2(0.0, -1.0), cfg);
      EXPECT_NEAR(sd.distance, capsule_distance(q, c, far_end, 0.3), 1e-4) << q.transpose();
    }
  }
}

TEST(Yield, RowPointsAcrossThePathAndTiesGoToTheRight) {
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(5.0, 0.0), Vec2(-1.2, 0.0), 0.3});
  const BarrierConfig barrier;
  const YieldConfig cfg;
  // Robot on the person's path, facing it, moving at 1 m/s: the closest approach is ahead
  // within the horizon, and the row asks for a right turn (omega < 0) and nothing of v.
  const UnicycleState on_path{0.0, 0.0, 0.0};
  const auto rows = yield_rows(fields, on_path, Command{1.0, 0.0}, barrier, cfg);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].a[0], 0.0, 1e-9);
  EXPECT_LT(rows[0].a[1], 0.0);
  EXPECT_LT(rows[0].h, 0.0);
  EXPECT_GT(rows[0].b, 0.0);
  // Slightly left of the path: step further left (omega > 0).
  const auto left = yield_rows(fields, UnicycleState{0.0, 0.2, 0.0}, Command{1.0, 0.0}, barrier, cfg);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_GT(left[0].a[1], 0.0);
  // Beside the path by more than the clearance: no row.
  EXPECT_TRUE(yield_rows(fields, UnicycleState{0.0, 2.5, 0.0}, Command{1.0, 0.0}, barrier, cfg).empty());
  // Behind the person (it walks away): no row.
  EXPECT_TRUE(yield_rows(fields, UnicycleState{7.0, 0.0, M_PI}, Command{0.0, 0.0}, barrier, cfg).empty());
  // Standing people are left to the hard rows.
  FieldSet standing;
  standing.add_circle(Track{2, Vec2(2.0, 0.0), Vec2(0.05, 0.0), 0.3});
  EXPECT_TRUE(yield_rows(standing, on_path, Command{1.0, 0.0}, barrier, cfg).empty());
}

TEST(Yield, RejectsBadConfig) {
  YieldConfig cfg;
  cfg.horizon = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = YieldConfig{};
  cfg.samples = 1;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
