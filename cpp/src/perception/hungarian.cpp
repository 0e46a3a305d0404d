#include "memnav/perception/hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace memnav {

namespace {

// Square-or-wide case (n <= m): every row gets a column. Index 0 of u, p, way is a
// sentinel, so rows and columns are 1-based inside.
std::vector<int> assign_rows(const Eigen::MatrixXd& a) {
  using Index = std::size_t;
  const Index n = static_cast<Index>(a.rows()), m = static_cast<Index>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<Index> p(m + 1, 0), way(m + 1, 0);  // p[j]: the row of column j (0: none)
  std::vector<double> minv(m + 1);
  std::vector<char> used(m + 1);
  const auto cost = [&](Index i, Index j) {
    return a(static_cast<Eigen::Index>(i - 1), static_cast<Eigen::Index>(j - 1));
  };
  for (Index i = 1; i <= n; ++i) {
    p[0] = i;
    Index j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const Index i0 = p[j0];
      double delta = inf;
      Index j1 = 0;
      for (Index j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0, j) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (Index j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const Index j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(n, -1);
  for (Index j = 1; j <= m; ++j)
    if (p[j] > 0) out[p[j] - 1] = static_cast<int>(j - 1);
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
