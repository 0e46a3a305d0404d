#pragma once
// Fixed-size point sets for the distance fields (paper Sec. III-D, resampling to n_s).

#include <cstdint>

#include "memnav/core/types.hpp"

namespace memnav {

/// Exactly `n_s` points from a set without coincident points:
///  - more than n_s: n_s of them, drawn uniformly without replacement, in their input order;
///  - fewer: all of them, followed by copies of randomly drawn points moved by isotropic
///    Gaussian noise of standard deviation `jitter_sigma` [m];
///  - exactly n_s: unchanged.
/// The same seed and input always give the same output. An empty input stays empty.
PointsXY resample_points(const Eigen::Ref<const PointsXY>& points, int n_s, double jitter_sigma,
                         std::uint64_t seed);

}  // namespace memnav
