#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "memnav/core/random.hpp"
#include "memnav/field/circle_field.hpp"
#include "memnav/field/gpdf.hpp"

namespace memnav {
namespace {

PointsXY circle_points(int n, double radius, const Vec2& c = Vec2::Zero()) {
  PointsXY p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << c.x() + radius * std::cos(2 * M_PI * i / n), c.y() + radius * std::sin(2 * M_PI * i / n);
  return p;
}

PointsXY l_shape(int n) {
  PointsXY p(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    p.row(i) << 2.0 * i / n, 0.0;
    p.row(n + i) << 0.0, 0.05 + 2.0 * i / n;
  }
  return p;
}

// Central differences of the field's own distance and gradient.
void expect_derivatives_match_finite_differences(const DistanceField& f, const Vec2& q) {
  const double h = 1e-6;
  const FieldValue v = f.evaluate(q);
  for (int axis = 0; axis < 2; ++axis) {
    Vec2 e = Vec2::Zero();
    e[axis] = h;
    const double fd = (f.distance(q + e) - f.distance(q - e)) / (2 * h);
    EXPECT_NEAR(v.gradient[axis], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "gradient axis " << axis;
    const Vec2 fd_row = (f.evaluate(q + e).gradient - f.evaluate(q - e).gradient) / (2 * h);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(v.hessian(k, axis), fd_row[k], 1e-4 * std::max(1.0, std::abs(fd_row[k])))
          << "hessian (" << k << "," << axis << ") at " << q.transpose();
    }
  }
  EXPECT_NEAR(v.distance, f.distance(q), 1e-12);
  EXPECT_NEAR(v.hessian(0, 1), v.hessian(1, 0), 1e-9);
}

TEST(Gpdf, GradientAndHessianMatchFiniteDifferences) {
  const Gpdf circle(circle_points(80, 1.0));
  const Gpdf corner(l_shape(60));
  for (const Vec2& q : {Vec2(1.3, 0.2), Vec2(0.3, -0.1), Vec2(-2.0, 1.5), Vec2(4.0, 4.0), Vec2(1.01, 0.0)}) {
    expect_derivatives_match_finite_differences(circle, q);
  }
  for (const Vec2& q : {Vec2(1.0, 0.4), Vec2(0.5, 0.5), Vec2(-0.3, -0.3), Vec2(3.0, -1.0)}) {
    expect_derivatives_match_finite_differences(corner, q);
  }
}

TEST(Gpdf, DistanceIsFiniteAndSensibleFarAway) {
  const Gpdf wall(l_shape(50));
  for (const double far : {50.0, 1000.0, 1.0e5}) {
    const Vec2 q(far, 0.0);
    const FieldValue v = wall.evaluate(q);
    EXPECT_TRUE(std::isfinite(v.distance)) << far;
    EXPECT_TRUE(v.gradient.allFinite() && v.hessian.allFinite());
    // The log-GP distance is within a few L of the Euclidean distance (about 2 m here).
    EXPECT_NEAR(v.distance, far - 2.0 + 0.04, 1.0) << far;
    EXPECT_NEAR(v.gradient.x(), 1.0, 1e-3);
  }
}

TEST(Gpdf, SetsWiderThanTheShiftBoundStillEvaluateExactly) {
  // 200 m of wall with L = 0.2 m: wider than 600 L, so queries shift by r_min itself.
  PointsXY wall(400, 2);
  for (int i = 0; i < 400; ++i) wall.row(i) << 200.0 * i / 399.0, 0.0;
  const Gpdf f(wall);
  PointsXY q(3, 2);
  q << 100.0, 1.0, -500.0, 3.0, 250.0, -40.0;
  Eigen::VectorXd d;
  PointsXY g;
  f.distance_gradient(q, d, g);
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isfinite(d[k]));
    EXPECT_NEAR(d[k], f.distance(q.row(k).transpose()), 1e-9);
  }
  EXPECT_NEAR(d[1], 500.0, 1.0);
}

TEST(Gpdf, NoNanAtOrNearTrainingPoints) {
  const PointsXY pts = circle_points(40, 1.0);
  const Gpdf f(pts);
  for (Eigen::Index i = 0; i < pts.rows(); i += 7) {
    for (const double offset : {0.0, 1e-15, 1e-10, 1e-6}) {
      const Vec2 q = pts.row(i).transpose() + Vec2(offset, -offset);
      const FieldValue v = f.evaluate(q);
      EXPECT_TRUE(std::isfinite(v.distance));
      EXPECT_TRUE(v.gradient.allFinite());
      EXPECT_TRUE(v.hessian.allFinite());
      const Vec2 n = f.normal(q);
      EXPECT_TRUE(n.allFinite());
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      EXPECT_NEAR(v.distance, 0.0, 0.02);  // interpolates the boundary
    }
  }
  const Gpdf single(PointsXY::Zero(1, 2));
  EXPECT_TRUE(single.normal(Vec2::Zero()).allFinite());
  EXPECT_TRUE(single.evaluate(Vec2::Zero()).hessian.allFinite());
}

TEST(Gpdf, DistanceIncreasesAlongRaysLeavingTheShape) {
  const Gpdf circle(circle_points(100, 1.0));
  const Gpdf corner(l_shape(80));
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    const Vec2 dir(std::cos(a), std::sin(a));
    double previous = -1e9;
    for (double s = 1.02; s < 40.0; s *= 1.1) {
      const double d = circle.distance(s * dir);
      EXPECT_GT(d, previous) << "circle, bearing " << a << " at " << s;
      previous = d;
    }
  }
  // The L's outside, leaving from its corner region away from both arms.
  const Vec2 dir = Vec2(-1.0, -1.0).normalized();
  double previous = -1e9;
  for (double s = 0.02; s < 40.0; s *= 1.1) {
    const double d = corner.distance(s * dir);
    EXPECT_GT(d, previous) << s;
    previous = d;
  }
}

TEST(Gpdf, CoincidentPointsRemovedAndNearDuplicatesNeedJitter) {
  PointsXY pts = circle_points(30, 1.0);
  PointsXY doubled(60, 2);
  doubled << pts, pts;
  const Gpdf f(doubled);
  EXPECT_EQ(f.report().points_in, 60u);
  EXPECT_EQ(f.report().points_used, 30u);
  EXPECT_EQ(f.report().attempts, 1);
}

TEST(Gpdf, IndefiniteKernelIsRescuedByGrowingJitterOrRejected) {
  // Eigenvalues 2 + 1e-7 and -1e-7: Cholesky fails until the diagonal grows past 1e-7.
  Eigen::MatrixXd k(2, 2);
  k << 1.0, 1.0 + 1e-7, 1.0 + 1e-7, 1.0;
  GpdfFitReport report;
  const Eigen::VectorXd w = solve_with_jitter(k, 0.0, report);
  EXPECT_GT(report.attempts, 1);
  EXPECT_GE(report.jitter, 1e-7);
  EXPECT_LE(report.jitter, 1e-5);
  Eigen::MatrixXd fixed = k;
  fixed.diagonal().array() += report.jitter;
  EXPECT_LT((fixed * w - Eigen::Vector2d::Ones()).cwiseAbs().maxCoeff(), 1e-8);
  // Far from positive definite: no jitter up to 1e-2 helps.
  Eigen::MatrixXd bad(2, 2);
  bad << 1.0, 2.0, 2.0, 1.0;
  EXPECT_THROW(solve_with_jitter(bad, 0.0, report), std::runtime_error);
}

TEST(Gpdf, BatchQueriesMatchSingleQueries) {
  const Gpdf f(l_shape(40));
  PointsXY q(5, 2);
  q << 1.0, 1.0, -1.0, 0.5, 0.0, 0.0, 3.0, 3.0, 0.5, -0.2;
  Eigen::VectorXd d;
  PointsXY g;
  f.distance_gradient(q, d, g);
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    const FieldValue v = f.evaluate(q.row(k).transpose());
    EXPECT_NEAR(d[k], v.distance, 1e-14);
    EXPECT_NEAR((g.row(k).transpose() - v.gradient).norm(), 0.0, 1e-14);
  }
}

TEST(Gpdf, FirstOrderGivesEvaluatesDistanceAndGradientExactly) {
  // The controller's rollouts and look-ahead rows read first_order() where the stage
  // tests and the heading barrier read evaluate(): both must see the same field, to the bit.
  const PointsXY pts = l_shape(40);
  const Gpdf f(pts);
  std::vector<Vec2> queries = {{1.0, 1.0}, {-1.0, 0.5}, {0.5, -0.2}, {3.0, 3.0}, {150.0, -80.0}, {0.3, 0.3}};
  for (Eigen::Index i = 0; i < pts.rows(); i += 9) queries.push_back(pts.row(i).transpose());
  for (const Vec2& q : queries) {
    const FieldValue full = f.evaluate(q);
    const FieldValue first = f.first_order(q);
    EXPECT_EQ(first.distance, full.distance) << q.transpose();
    EXPECT_EQ(first.gradient, full.gradient) << q.transpose();
    EXPECT_TRUE(first.hessian.isZero(0.0));
  }
  const CircleField circle(Vec2(1.0, 2.0), 0.3);
  const Vec2 q(2.0, 2.5);
  EXPECT_EQ(circle.first_order(q).gradient, circle.evaluate(q).gradient);
  EXPECT_EQ(circle.first_order(q).distance, circle.evaluate(q).distance);
}

TEST(Gpdf, RejectsBadInput) {
  EXPECT_THROW(Gpdf(PointsXY(0, 2)), std::invalid_argument);
  PointsXY bad = PointsXY::Zero(3, 2);
  bad(1, 0) = std::nan("");
  EXPECT_THROW(Gpdf{bad}, std::invalid_argument);
  GpdfConfig config;
  config.length_scale = 0.0;
  EXPECT_THROW(Gpdf(circle_points(5, 1.0), config), std::invalid_argument);
  // Found by fuzzing: a point at y = DBL_MAX, finite, made every distance inf.
  PointsXY far = circle_points(5, 1.0);
  far(2, 1) = std::numeric_limits<double>::max();
  EXPECT_THROW(Gpdf{far}, std::invalid_argument);
  far(2, 1) = 2e8;
  EXPECT_THROW(Gpdf{far}, std::invalid_argument);
  // A UTM frame's northings (about 5e6 m) are within reach, and the field is finite there.
  PointsXY utm = circle_points(5, 1.0);
  utm.col(1).array() += 5.3e6;
  EXPECT_TRUE(std::isfinite(Gpdf{utm}.distance(Vec2(2.0, 5.3e6))));
}

TEST(Gpdf, MorePointsThanAFitTakesAreRefusedBeforeAnyIsAllocated) {
  // 10^5 points once ended in std::bad_alloc (an 80 GB kernel matrix).
  const PointsXY many = circle_points(100000, 50.0);
  try {
    Gpdf field(many);
    FAIL() << "a fit of 100000 points was attempted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100000 points, more than the 10000"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Gpdf(circle_points(200, 1.0)).report().points_used, 200u);
}

// Distance from q to the closed polygon through `corners` [m].
double distance_to_polygon(const Vec2& q, const std::vector<Vec2>& corners) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i];
    const Vec2 b = corners[(i + 1) % corners.size()];
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (a + t * (b - a))).norm());
  }
  return best;
}

TEST(Gpdf, ClearanceIsALowerBoundOnTheDistanceToTheSampledOutline) {
  // A 2 x 1 m box sampled 0.1 m apart along its outline, corners included.
  const std::vector<Vec2> corners{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {0.0, 1.0}};
  PointsXY pts(60, 2);
  for (int i = 0; i < 60; ++i) {
    const double s = 0.1 * i;  // arc length from (0, 0), counter-clockwise
    if (s < 2.0) pts.row(i) << s, 0.0;
    else if (s < 3.0) pts.row(i) << 2.0, s - 2.0;
    else if (s < 5.0) pts.row(i) << 5.0 - s, 1.0;
    else pts.row(i) << 0.0, 6.0 - s;
  }
  const Gpdf f(pts);
  EXPECT_NEAR(f.largest_gap(), 0.1, 1e-12);
  Rng rng(7);
  double worst_slack = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 q(-1.5 + 5.0 * rng.uniform(), -1.5 + 4.0 * rng.uniform());
    const bool inside = q.x() > 0.0 && q.x() < 2.0 && q.y() > 0.0 && q.y() < 1.0;
    if (inside) continue;
    const double truth = distance_to_polygon(q, corners);
    const double c = f.clearance(q).distance;
    ASSERT_LE(c, truth + 1e-12) << "at " << q.transpose();
    if (truth > 0.2) worst_slack = std::max(worst_slack, truth - c);
  }
  // Beyond 0.2 m it is within the sampling's sag of the truth: sqrt(r^2 + 0.05^2) - r.
  EXPECT_LT(worst_slack, 0.0065);
  // Its gradient is the unit direction away from the nearest point once the gap is small.
  const FieldValue beside = f.clearance(Vec2(1.0, -0.5));
  EXPECT_NEAR(beside.gradient.x(), 0.0, 1e-12);
  EXPECT_LT(beside.gradient.y(), -1.0);  // (q - p) / c with c < r
  EXPECT_NEAR(beside.hessian.norm(), 0.0, 1e-15);
}

// The smallest distance() over `samples` points evenly along a -> b, ends included.
double sampled_minimum(const DistanceField& f, const Vec2& a, const Vec2& b, int samples) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) lowest = std::min(lowest, f.distance(a + (b - a) * k / (samples - 1.0)));
  return lowest;
}

TEST(Gpdf, DistanceBoundIsBelowTheDistanceAlongTheWholeSegment) {
  // An outline (positive weights) and a filled patch (interior points give negative
  // weights, and a latent mean that is not positive far away).
  PointsXY patch(49, 2);
  for (int i = 0; i < 49; ++i) patch.row(i) << 3.0 + 0.1 * (i % 7), 0.1 * (i / 7);
  const std::vector<Gpdf> fields{Gpdf(l_shape(20)), Gpdf(circle_points(40, 0.8, {1.0, 1.0})), Gpdf(patch)};
  ASSERT_LT(fields[2].weights().minCoeff(), 0.0);
  Rng rng(11);
  double short_worst_slack = 0.0;
  for (const Gpdf& f : fields) {
    for (int k = 0; k < 600; ++k) {
      const Vec2 a(-2.0 + 7.0 * rng.uniform(), -2.0 + 5.0 * rng.uniform());
      const double length = 0.02 + 3.0 * rng.uniform(), heading = 2.0 * M_PI * rng.uniform();
      const Vec2 b = a + length * Vec2(std::cos(heading), std::sin(heading));
      const double lowest = sampled_minimum(f, a, b, 400);
      const double bound = f.distance_bound(a, b);
      ASSERT_LE(bound, lowest + 1e-12) << a.transpose() << " -> " << b.transpose();
      if (length < 0.3 && lowest > 0.3) short_worst_slack = std::max(short_worst_slack, lowest - bound);
    }
    EXPECT_LE(f.distance_bound(Vec2(9.0, 9.0), Vec2(9.0, 9.0)), f.distance(Vec2(9.0, 9.0)) + 1e-12);
  }
  // On short pieces it is close enough to skip what lies well clear of the shape.
  EXPECT_LT(short_worst_slack, 0.3);
}

TEST(CircleField, DistanceBoundIsTheExactMinimumAlongTheSegment) {
  const CircleField c({1.0, 2.0}, 0.3);
  EXPECT_NEAR(c.distance_bound({0.0, 3.0}, {2.0, 3.0}), 0.7, 1e-15);   // passes above the centre
  EXPECT_NEAR(c.distance_bound({2.0, 2.0}, {3.0, 2.0}), 0.7, 1e-15);   // nearest at its end
  EXPECT_NEAR(c.distance_bound({4.0, 6.0}, {4.0, 6.0}), 4.7, 1e-15);   // a point
}

TEST(CircleField, DistanceGradientHessian) {
  const CircleField c({1.0, 2.0}, 0.3);
  EXPECT_NEAR(c.distance({2.0, 2.0}), 0.7, 1e-15);
  EXPECT_NEAR(c.distance({1.0, 2.1}), -0.2, 1e-15);
  expect_derivatives_match_finite_differences(c, {2.3, 1.1});
  expect_derivatives_match_finite_differences(c, {0.9, 2.05});
  const FieldValue centre = c.evaluate({1.0, 2.0});
  EXPECT_TRUE(centre.hessian.allFinite());
  EXPECT_EQ(c.normal({1.0, 2.0}), Vec2::UnitX());
  EXPECT_THROW(CircleField({0, 0}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
