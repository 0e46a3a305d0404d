#pragma once
// Test scenes in 3-D: axis-aligned boxes and the floor, cast by a multi-ring LiDAR, returned
// as sensor-frame points (sensor axes aligned with the world).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "memnav/core/types.hpp"

namespace memnav::test {

struct Box {
  Vec3 lo, hi;  ///< opposite corners, world frame [m]
};

// Distance along the unit ray o + t d to its entry into `box`; +inf when it misses.
inline double ray_box(const Vec3& o, const Vec3& d, const Box& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < box.lo[a] || o[a] > box.hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (box.lo[a] - o[a]) / d[a], tb = (box.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 && t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

/// One return per ray from `sensor` (world frame) for `bearings` bearings on each ring of
/// `elevations` [rad]: the nearest box or the floor (z = 0), within `max_range` along the ray.
/// With `no_returns` a ray that meets nothing comes as a point at max_range along it, as
/// drivers report their range_max; otherwise it is left out.
inline PointsXYZ box_scan(const Vec3& sensor, const std::vector<Box>& boxes, const std::vector<double>& elevations,
                          int bearings = 1440, double max_range = 30.0, bool no_returns = false) {
  std::vector<Vec3> hits;
  for (const double e : elevations) {
    for (int k = 0; k < bearings; ++k) {
      const double a = -M_PI + (k + 0.5) * 2.0 * M_PI / bearings;
      const Vec3 d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      double t = d.z() < 0.0 ? -sensor.z() / d.z() : std::numeric_limits<double>::infinity();
      for (const Box& b : boxes) t = std::min(t, ray_box(sensor, d, b));
      if (t <= max_range) {
        hits.push_back(t * d);
      } else if (no_returns) {
        hits.push_back(max_range * d);
      }
    }
  }
  PointsXYZ points(static_cast<Eigen::Index>(hits.size()), 3);
  for (std::size_t i = 0; i < hits.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = hits[i];
  return points;
}

/// Ring elevations of a LiDAR: `rings` evenly from `lowest` to `highest` [rad].
inline std::vector<double> ring_elevations(int rings, double lowest, double highest) {
  std::vector<double> e;
  for (int i = 0; i < rings; ++i) e.push_back(lowest + (highest - lowest) * i / std::max(1, rings - 1));
  return e;
}

// Floor returns of a LiDAR 0.5 m up: rings at -15, -13, ... -1 degrees over the bearings
// [from, to), `per_ring` points each. Their rays cross the band's lower slabs to ranges far
// beyond 2 m (the -1 degree ring meets the floor at 28.6 m).
inline PointsXYZ floor_rings(double from, double to, int per_ring) {
  PointsXYZ p(8 * per_ring, 3);
  for (int ring = 0; ring < 8; ++ring) {
    const double range = 0.5 / std::tan((15.0 - 2.0 * ring) * M_PI / 180.0);
    for (int i = 0; i < per_ring; ++i) {
      const double b = from + (to - from) * (i + 0.5) / per_ring;
      p.row(ring * per_ring + i) << range * std::cos(b), range * std::sin(b), -0.5;
    }
  }
  return p;
}

}  // namespace memnav::test
