#pragma once
// Small utilities over 2-D point sets.

#include <cstdint>

#include "memnav/core/types.hpp"

namespace memnav {

/// Drops every point that coincides with an earlier one (on a grid of pitch `tolerance`
/// [m]); the order of the kept points is preserved.
PointsXY remove_coincident(const Eigen::Ref<const PointsXY>& points, double tolerance = 1e-9);

/// Order-sensitive hash of a point set's coordinates: equal sets hash equal.
std::uint64_t hash_points(const Eigen::Ref<const PointsXY>& points);

}  // namespace memnav
