#pragma once
// A cheap atan2 for binning bearings (LiDAR beams, confinement bins).

#include <algorithm>
#include <cmath>
#include <limits>

namespace memnav {

/// atan2 with an absolute error below 1e-5 rad, several times cheaper than std::atan2;
/// enough for binning.
inline float fast_atan2(float y, float x) {
  // Abramowitz and Stegun 4.4.49: atan(t) on [0, 1] as an odd polynomial, |error| <= 1e-5.
  // Selects, not branches, so that loops over many points vectorise; at the origin t is
  // 0 / FLT_MIN = 0 and the angle 0.
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const bool swap = ay > ax;
  const float t = std::min(ax, ay) / std::max(std::max(ax, ay), std::numeric_limits<float>::min());
  const float t2 = t * t;
  float a = t * (0.9998660f +
                 t2 * (-0.3302995f + t2 * (0.1801410f + t2 * (-0.0851330f + t2 * 0.0208351f))));
  a = swap ? static_cast<float>(M_PI_2) - a : a;
  a = x < 0.0f ? static_cast<float>(M_PI) - a : a;
  return y < 0.0f ? -a : a;
}

}  // namespace memnav
