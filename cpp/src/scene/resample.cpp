#include "memnav/scene/resample.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "memnav/core/random.hpp"

namespace memnav {

PointsXY resample_points(const Eigen::Ref<const PointsXY>& points, int n_s, double jitter_sigma,
                         std::uint64_t seed) {
  if (n_s < 1) throw std::invalid_argument("resample_points: n_s must be >= 1");
  if (!(jitter_sigma >= 0.0)) throw std::invalid_argument("resample_points: jitter_sigma must be >= 0");
  const Eigen::Index m = points.rows();
  if (m == 0 || m == n_s) return points;
  Rng rng(seed);
  PointsXY out(n_s, 2);
  if (m > n_s) {
    // Partial Fisher-Yates: the first n_s slots end up a uniform sample without replacement.
    std::vector<Eigen::Index> index(static_cast<std::size_t>(m));
    std::iota(index.begin(), index.end(), 0);
    const auto n = static_cast<std::size_t>(n_s);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t pick = k + rng.below(static_cast<std::uint64_t>(m) - k);
      std::swap(index[k], index[pick]);
    }
    std::sort(index.begin(), index.begin() + n_s);
    for (int k = 0; k < n_s; ++k) out.row(k) = points.row(index[static_cast<std::size_t>(k)]);
    return out;
  }
  out.topRows(m) = points;
  for (Eigen::Index k = m; k < n_s; ++k) {
    const auto source = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(m)));
    const double dx = jitter_sigma * rng.normal();
    const double dy = jitter_sigma * rng.normal();
    out(k, 0) = points(source, 0) + dx;
    out(k, 1) = points(source, 1) + dy;
  }
  return out;
}

}  // namespace memnav
