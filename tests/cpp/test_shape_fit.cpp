// Line and circle fits against the shapes that made the points.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "memnav/perception/shape_fit.hpp"

namespace memnav {
namespace {

TEST(ShapeFit, LineRecoversDirectionAndResidual) {
  std::mt19937 gen(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Vec2> pts;
  const Vec2 d = Vec2(1.0, 2.0).normalized(), n(-d.y(), d.x());
  for (int i = 0; i < 200; ++i) pts.push_back(Vec2(1, 1) + (i * 0.01) * d + noise(gen) * n);
  const LineFit f = fit_line(pts);
  EXPECT_NEAR(std::abs(f.direction.dot(d)), 1.0, 1e-3);
  EXPECT_NEAR(f.rms, 0.01, 0.002);
  EXPECT_NEAR(f.length, 1.99, 0.05);
}

TEST(ShapeFit, CircleOnAHalfArcFindsTheCentreTheAlgebraicFitMisses) {
  std::mt19937 gen(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Vec2 c(4.0, -1.0);
  const double r = 0.3;
  std::vector<Vec2> pts;
  for (int i = 0; i <= 30; ++i) {  // the half facing the origin
    const double a = 3.14159265358979 * (0.5 + i / 30.0);
    pts.push_back(c + (r + noise(gen)) * Vec2(std::cos(a), std::sin(a)));
  }
  const CircleFit geometric = fit_circle(pts);
  ASSERT_TRUE(geometric.valid);
  EXPECT_LT((geometric.center - c).norm(), 0.02);
  EXPECT_NEAR(geometric.radius, r, 0.02);
  EXPECT_NEAR(geometric.rms, 0.01, 0.004);
  const CircleFit algebraic = fit_circle(pts, 0);
  ASSERT_TRUE(algebraic.valid);
  EXPECT_GE(algebraic.rms, geometric.rms);  // Gauss-Newton only improves the geometric error
}

TEST(ShapeFit, AShortArcOfAKnownRadiusGivesTheCentre) {
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Vec2 c(2.0, 1.0);
  std::vector<Vec2> pts;
  for (int i = 0; i <= 8; ++i) {  // 60 degrees of arc: too short for a free fit's radius
    const double a = 3.14159265358979 * (5.0 / 6.0 + i / 24.0);
    pts.push_back(c + (0.3 + noise(gen)) * Vec2(std::cos(a), std::sin(a)));
  }
  const CircleFit f = fit_circle_of_radius(pts, 0.3, Vec2(2.3, 0.9));
  ASSERT_TRUE(f.valid);
  EXPECT_LT((f.center - c).norm(), 0.03);
  EXPECT_EQ(f.radius, 0.3);
}

TEST(ShapeFit, DegenerateInputsAreInvalid) {
  EXPECT_FALSE(fit_circle({Vec2(0, 0), Vec2(1, 0)}).valid);
  EXPECT_FALSE(fit_circle({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)}).valid);
}

}  // namespace
}  // namespace memnav
