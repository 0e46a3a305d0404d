// The exact feasibility test of the CBF rows over the command box, against sampling.
#include <gtest/gtest.h>

#include <random>

#include "memnav/control/command_polygon.hpp"

namespace memnav {
namespace {

bool satisfies(const std::vector<CbfRow>& rows, const Eigen::Vector2d& u, double tol) {
  for (const CbfRow& r : rows) {
    if (r.a.dot(u) < r.b - tol) return false;
  }
  return true;
}

TEST(CommandPolygon, AgreesWithDenseSamplingOfTheBox) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const CommandBox box{-0.1, 0.6, -0.5, 0.5};
  int empty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<CbfRow> rows(1 + trial % 5);
    for (CbfRow& r : rows) {
      r.a << normal(rng), 0.2 * normal(rng);
      r.b = 0.3 * normal(rng);
    }
    const auto poly = feasible_commands(box, rows);
    // Every vertex is admissible and satisfies the rows.
    for (const Eigen::Vector2d& v : poly) {
      EXPECT_TRUE(satisfies(rows, v, 1e-7));
      EXPECT_GE(v.x(), box.v_lo - 1e-12);
      EXPECT_LE(v.x(), box.v_hi + 1e-12);
    }
    // Sampling finds a feasible command (with a clear margin) only if the polygon is not empty.
    bool sampled = false;
    for (int i = 0; i <= 60 && !sampled; ++i) {
      for (int j = 0; j <= 60 && !sampled; ++j) {
        const Eigen::Vector2d u(box.v_lo + (box.v_hi - box.v_lo) * i / 60.0,
                                box.omega_lo + (box.omega_hi - box.omega_lo) * j / 60.0);
        sampled = satisfies(rows, u, -1e-3);
      }
    }
    if (sampled) EXPECT_FALSE(poly.empty()) << "trial " << trial;
    empty += poly.empty();
  }
  EXPECT_GT(empty, 20);   // both outcomes occur
  EXPECT_LT(empty, 280);
}

TEST(CommandPolygon, APointOfContactIsFeasibleAndASlivervBeyondIsNot) {
  const CommandBox box{0.0, 1.0, -1.0, 1.0};
  CbfRow cap;  // v <= 0
  cap.a << -1.0, 0.0;
  cap.b = 0.0;
  EXPECT_FALSE(feasible_commands(box, {cap}).empty());
  cap.b = 1e-6;  // v <= -1e-6: outside the box
  EXPECT_TRUE(feasible_commands(box, {cap}).empty());
}

}  // namespace
}  // namespace memnav
