#include "memnav/perception/hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace memnav {

namespace {

// Square-or-wide case (n <= m): every row gets a column. Index 0 of u, p, way is a
// sentinel, so rows and columns are 1-based inside.
std::vector<int> assign_rows(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0.0), v(static_cast<std::size_t>(m) + 1, 0.0);
  std::vector<int> p(static_cast<std::size_t>(m) + 1, 0), way(static_cast<std::size_t>(m) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(m) + 1, inf);
    std::vector<char> used(static_cast<std::size_t>(m) + 1, 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) continue;
        const double cur = a(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[static_cast<std::size_t>(j)];
        if (cur < minv[static_cast<std::size_t>(j)]) {
          minv[static_cast<std::size_t>(j)] = cur;
          way[static_cast<std::size_t>(j)] = j0;
        }
        if (minv[static_cast<std::size_t>(j)] < delta) {
          delta = minv[static_cast<std::size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) {
          u[static_cast<std::size_t>(p[static_cast<std::size_t>(j)])] += delta;
          v[static_cast<std::size_t>(j)] -= delta;
        } else {
          minv[static_cast<std::size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p[static_cast<std::size_t>(j)] > 0) out[static_cast<std::size_t>(p[static_cast<std::size_t>(j)] - 1)] = j - 1;
  return out;
}

}  // namespace

std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost, double forbidden) {
  const auto n = cost.rows(), m = cost.cols();
  std::vector<int> out(static_cast<std::size_t>(n), -1);
  if (n == 0 || m == 0) return out;
  // Forbidden pairs are clamped to one finite value above any sum of allowed costs, so an
  // assignment uses one only where no assignment of that size avoids it; those are dropped.
  double allowed_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      if (cost(i, j) < forbidden) allowed_sum += std::abs(cost(i, j));
  const double big = 2.0 * allowed_sum + 1.0;
  const Eigen::MatrixXd a = cost.unaryExpr([&](double x) { return x < forbidden ? x : big; });
  if (n <= m) {
    out = assign_rows(a);
  } else {
    const std::vector<int> cols = assign_rows(a.transpose());
    for (std::size_t j = 0; j < cols.size(); ++j)
      if (cols[j] >= 0) out[static_cast<std::size_t>(cols[j])] = static_cast<int>(j);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    int& j = out[static_cast<std::size_t>(i)];
    if (j >= 0 && !(cost(i, j) < forbidden)) j = -1;
  }
  return out;
}

}  // namespace memnav
