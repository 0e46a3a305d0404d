#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "memnav/field/safety_gp.hpp"

namespace memnav {
namespace {

PointsXY wall_and_post() {
  PointsXY p(25, 2);
  for (int i = 0; i < 20; ++i) p.row(i) << -0.5 + 0.05 * i + 0.001 * i * i, 0.3;  // a wall, uneven spacing
  for (int i = 0; i < 5; ++i) p.row(20 + i) << 0.4 + 0.06 * std::cos(1.2 * i), -0.2 + 0.06 * std::sin(1.2 * i);
  return p;
}

TEST(SafetyGp, GradientMatchesFiniteDifferences) {
  const SafetyGp gp(wall_and_post(), SafetyGpConfig{});
  const double step = 1e-6;
  for (const Vec2& q : {Vec2(0.0, 0.1), Vec2(0.35, -0.05), Vec2(-0.6, 0.4), Vec2(0.2, 0.22), Vec2(0.9, 0.9)}) {
    const SafetyValue v = gp.evaluate(q);
    for (int axis = 0; axis < 2; ++axis) {
      Vec2 e = Vec2::Zero();
      e[axis] = step;
      const double fd = (gp.evaluate(q + e).value - gp.evaluate(q - e).value) / (2 * step);
      EXPECT_NEAR(v.gradient[axis], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "axis " << axis << " at " << q.transpose();
    }
  }
}

TEST(SafetyGp, ValueIsTheGpPosteriorMeanOfADenseReferenceSolve) {
  // Reference: the posterior mean with K built here and solved by LDLT (not Cholesky with jitter).
  const SafetyGpConfig c;
  const SafetyGp gp(wall_and_post(), c);
  const PointsXY& x = gp.points();
  const Eigen::Index n = x.rows();
  auto k = [&](const Vec2& a, const Vec2& b) {
    return c.signal_std * c.signal_std * std::exp(-(a - b).squaredNorm() / (2 * c.length_scale * c.length_scale));
  };
  Eigen::MatrixXd kxx(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) kxx(i, j) = k(x.row(i), x.row(j)) + (i == j ? c.noise_std * c.noise_std : 0.0);
  const Eigen::VectorXd alpha = kxx.ldlt().solve(Eigen::VectorXd::Constant(n, c.obstacle - c.prior));
  for (const Vec2& q : {Vec2(0.0, 0.1), Vec2(0.4, -0.2), Vec2(-0.3, 0.3), Vec2(2.0, 0.0)}) {
    double mean = c.prior;
    for (Eigen::Index i = 0; i < n; ++i) mean += alpha[i] * k(q, x.row(i));
    EXPECT_NEAR(gp.evaluate(q).value, mean, 1e-8) << q.transpose();
  }
}

TEST(SafetyGp, ObstacleValueOnReturnsPriorFarAway) {
  const SafetyGp gp(wall_and_post(), SafetyGpConfig{});
  EXPECT_NEAR(gp.evaluate(Vec2(0.0, 0.3)).value, -1.0, 0.05);  // on the wall: the observed -1 (noise 1e-4)
  EXPECT_NEAR(gp.evaluate(Vec2(5.0, 5.0)).value, 1.0, 1e-12);
  // Isolated return: s = 1 - 2 k(q, p) / (1 + sigma_y^2), zero about 1.18 l away.
  PointsXY one(1, 2);
  one << 0.0, 0.0;
  const SafetyGp single(one, SafetyGpConfig{});
  const double d0 = 0.14 * std::sqrt(2.0 * std::log(2.0 / 1.0001));
  EXPECT_NEAR(single.evaluate(Vec2(d0, 0.0)).value, 0.0, 1e-12);
}

TEST(SafetyGp, ThinningKeepsTheFirstOfCloseReturnsInOrder) {
  PointsXY p(5, 2);
  p << 0.0, 0.0, 0.03, 0.0, 0.06, 0.0, 0.09, 0.0, 0.0, 0.06;
  // (0.03, 0) is within 0.05 of (0, 0), (0.09, 0) within 0.05 of (0.06, 0).
  EXPECT_EQ(thin_in_order(p, 0.05), (std::vector<Eigen::Index>{0, 2, 4}));
  // A return exactly `spacing` from a kept one is dropped too (kept only when strictly farther).
  PointsXY q(2, 2);
  q << 0.0, 0.0, 0.0, 0.5;
  EXPECT_EQ(thin_in_order(q, 0.5), (std::vector<Eigen::Index>{0}));
}

TEST(SafetyGp, EmptyIsThePriorAndBadInputThrows) {
  const SafetyGp gp;
  EXPECT_TRUE(gp.empty());
  EXPECT_EQ(gp.evaluate(Vec2(1.0, 2.0)).value, 1.0);
  EXPECT_EQ(gp.evaluate(Vec2(1.0, 2.0)).gradient, Vec2::Zero());
  PointsXY bad(1, 2);
  bad << std::nan(""), 0.0;
  EXPECT_THROW(SafetyGp(bad, SafetyGpConfig{}), std::invalid_argument);
  SafetyGpConfig c;
  c.obstacle = 2.0;
  EXPECT_THROW(SafetyGp{c}, std::invalid_argument);
  c = SafetyGpConfig{};
  c.length_scale = 0.0;
  EXPECT_THROW(SafetyGp{c}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
