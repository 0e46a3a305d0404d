#include "memnav/core/point_sets.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include "memnav/core/random.hpp"

namespace memnav {

namespace {

struct PairHash {
  std::size_t operator()(const std::pair<long long, long long>& p) const {
    return static_cast<std::size_t>(hash_mix(static_cast<std::uint64_t>(p.first),
                                             static_cast<std::uint64_t>(p.second)));
  }
};

}  // namespace

PointsXY remove_coincident(const Eigen::Ref<const PointsXY>& points, double tolerance) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("remove_coincident: tolerance must be > 0");
  std::unordered_set<std::pair<long long, long long>, PairHash> seen;
  seen.reserve(static_cast<std::size_t>(points.rows()) * 2);
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const auto key = std::make_pair(std::llround(points(i, 0) / tolerance),
                                    std::llround(points(i, 1) / tolerance));
    if (seen.insert(key).second) kept.push_back(i);
  }
  PointsXY out(static_cast<Eigen::Index>(kept.size()), 2);
  for (std::size_t k = 0; k < kept.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = points.row(kept[k]);
  return out;
}

std::uint64_t hash_points(const Eigen::Ref<const PointsXY>& points) {
  std::uint64_t hash = static_cast<std::uint64_t>(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    hash = hash_mix(hash, points(i, 0));
    hash = hash_mix(hash, points(i, 1));
  }
  return hash;
}

}  // namespace memnav
