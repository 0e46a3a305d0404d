#include <gtest/gtest.h>

#include <set>

#include "memnav/core/point_sets.hpp"
#include "memnav/scene/resample.hpp"

namespace memnav {
namespace {

PointsXY circle_points(int n, double radius = 1.0) {
  PointsXY p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << radius * std::cos(2 * M_PI * i / n), radius * std::sin(2 * M_PI * i / n);
  return p;
}

TEST(Resample, DownsamplesToExactSizeWithoutReplacementKeepingOrder) {
  const PointsXY p = circle_points(500);
  const PointsXY out = resample_points(p, 100, 0.01, 42);
  ASSERT_EQ(out.rows(), 100);
  std::set<std::pair<double, double>> unique;
  double previous_angle = -10;
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    unique.insert({out(i, 0), out(i, 1)});
    double angle = std::atan2(out(i, 1), out(i, 0));
    if (angle < -1e-12) angle += 2 * M_PI;
    EXPECT_GT(angle, previous_angle);  // input order kept
    previous_angle = angle;
    EXPECT_NEAR(out.row(i).norm(), 1.0, 1e-12);  // only input points
  }
  EXPECT_EQ(unique.size(), 100u);
}

TEST(Resample, UpsamplesWithJitterCopies) {
  const PointsXY p = circle_points(30);
  const PointsXY out = resample_points(p, 200, 0.01, 7);
  ASSERT_EQ(out.rows(), 200);
  EXPECT_TRUE(out.topRows(30).isApprox(p));
  double sum_sq = 0;
  for (Eigen::Index i = 30; i < 200; ++i) {
    double nearest = 1e9;
    for (Eigen::Index j = 0; j < 30; ++j) nearest = std::min(nearest, (out.row(i) - p.row(j)).norm());
    EXPECT_LT(nearest, 0.06);  // within 6 sigma (2-D) of an input point
    sum_sq += nearest * nearest;
  }
  // Mean squared offset of isotropic 2-D noise is 2 sigma^2 (loosely: nearest <= true offset).
  EXPECT_NEAR(sum_sq / 170.0, 2e-4, 1e-4);
}

TEST(Resample, DeterministicForASeedAndDifferentAcrossSeeds) {
  const PointsXY p = circle_points(300);
  EXPECT_TRUE(resample_points(p, 64, 0.01, 5) == resample_points(p, 64, 0.01, 5));
  EXPECT_FALSE(resample_points(p, 64, 0.01, 5) == resample_points(p, 64, 0.01, 6));
  const PointsXY small = circle_points(10);
  EXPECT_TRUE(resample_points(small, 64, 0.01, 5) == resample_points(small, 64, 0.01, 5));
  EXPECT_TRUE(resample_points(p, 300, 0.01, 5) == p);
  EXPECT_EQ(resample_points(PointsXY(0, 2), 10, 0.01, 5).rows(), 0);
  EXPECT_THROW(resample_points(p, 0, 0.01, 5), std::invalid_argument);
}

TEST(Resample, RemoveCoincidentKeepsFirstOccurrence) {
  PointsXY p(5, 2);
  p << 0, 0, 1, 1, 0, 0, 1, 1 + 1e-12, 2, 2;
  const PointsXY out = remove_coincident(p);
  ASSERT_EQ(out.rows(), 3);
  EXPECT_EQ(out.row(1), p.row(1));
  EXPECT_EQ(out.row(2), p.row(4));
  EXPECT_EQ(hash_points(p), hash_points(p));
  EXPECT_NE(hash_points(p), hash_points(out));
}

}  // namespace
}  // namespace memnav
