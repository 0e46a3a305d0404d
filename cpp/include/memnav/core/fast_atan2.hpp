#pragma once
// A cheap atan2 for binning bearings (LiDAR beams, confinement bins).

#include <cmath>

namespace memnav {

/// atan2 with an absolute error below 1e-5 rad, several times cheaper than std::atan2;
/// enough for binning.
inline float fast_atan2(float y, float x) {
  // Abramowitz and Stegun 4.4.49: atan(t) on [0, 1] as an odd polynomial, |error| <= 1e-5.
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  if (ax == 0.0f && ay == 0.0f) return 0.0f;
  const bool swap = ay > ax;
  const float t = swap ? ax / ay : ay / ax;
  const float t2 = t * t;
  float a = t * (0.9998660f +
                 t2 * (-0.3302995f + t2 * (0.1801410f + t2 * (-0.0851330f + t2 * 0.0208351f))));
  if (swap) a = static_cast<float>(M_PI_2) - a;
  if (x < 0.0f) a = static_cast<float>(M_PI) - a;
  return y < 0.0f ? -a : a;
}

}  // namespace memnav
