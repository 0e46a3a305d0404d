// Optimal assignment against brute force over every injective assignment.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <random>

#include "memnav/perception/hungarian.hpp"

namespace memnav {
namespace {

constexpr double kForbidden = 1e9;

// Best (most pairs, then least cost) over all partial injective maps rows -> cols.
std::pair<int, double> brute_force(const Eigen::MatrixXd& c) {
  std::pair<int, double> best{0, 0.0};
  Eigen::ArrayXi used = Eigen::ArrayXi::Zero(c.cols());  // per column
  std::function<void(int, int, double)> rec = [&](int i, int pairs, double cost) {
    if (i == c.rows()) {
      if (pairs > best.first || (pairs == best.first && cost < best.second)) best = {pairs, cost};
      return;
    }
    rec(i + 1, pairs, cost);
    for (int j = 0; j < c.cols(); ++j) {
      if (used(j) || c(i, j) >= kForbidden) continue;
      used(j) = 1;
      rec(i + 1, pairs + 1, cost + c(i, j));
      used(j) = 0;
    }
  };
  rec(0, 0, 0.0);
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomRectangularMatricesWithForbiddenPairs) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 5, m = 1 + (trial / 5) % 5;
    Eigen::MatrixXd c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = u(gen) < 3.0 ? kForbidden : u(gen);
    const std::vector<int> a = optimal_assignment(c, kForbidden);
    int pairs = 0;
    double cost = 0.0;
    Eigen::ArrayXi used = Eigen::ArrayXi::Zero(m);  // per column
    for (int i = 0; i < n; ++i) {
      const int j = a[static_cast<std::size_t>(i)];
      if (j < 0) continue;
      ASSERT_LT(c(i, j), kForbidden);
      ASSERT_FALSE(used(j)) << "column used twice";
      used(j) = 1;
      ++pairs;
      cost += c(i, j);
    }
    const auto best = brute_force(c);
    ASSERT_EQ(pairs, best.first) << "trial " << trial;
    ASSERT_NEAR(cost, best.second, 1e-9) << "trial " << trial;
  }
}

TEST(Hungarian, EmptyInputs) {
  EXPECT_TRUE(optimal_assignment(Eigen::MatrixXd(0, 3), kForbidden).empty());
  EXPECT_EQ(optimal_assignment(Eigen::MatrixXd(2, 0), kForbidden), (std::vector<int>{-1, -1}));
}

}  // namespace
}  // namespace memnav
