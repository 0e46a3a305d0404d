#pragma once
// Test scenes: a planar scan of line segments and discs, cast analytically, returned as
// sensor-frame points at the sensor's height (sensor axes aligned with the world).

#include <cmath>
#include <limits>
#include <vector>

#include "memnav/core/types.hpp"

namespace memnav::test {

struct Segment {
  Vec2 a, b;
};
struct Disc {
  Vec2 centre;
  double radius;
};

inline double ray_segment(const Vec2& o, const Vec2& d, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-12) return std::numeric_limits<double>::infinity();
  const Vec2 w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
  const double u = (w.x() * d.y() - w.y() * d.x()) / denom;
  return (t > 0 && u >= 0 && u <= 1) ? t : std::numeric_limits<double>::infinity();
}

inline double ray_disc(const Vec2& o, const Vec2& d, const Disc& c) {
  const Vec2 w = o - c.centre;
  const double b = w.dot(d);
  const double disc = b * b - (w.squaredNorm() - c.radius * c.radius);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

/// One return per ray for `rays` bearings; rays that hit nothing give no point.
inline PointsXYZ planar_scan(const Vec2& sensor, const std::vector<Segment>& walls,
                             const std::vector<Disc>& discs, int rays = 1440, double max_range = 30.0) {
  std::vector<Vec3> hits;
  for (int k = 0; k < rays; ++k) {
    const double a = -M_PI + (k + 0.5) * 2.0 * M_PI / rays;
    const Vec2 d(std::cos(a), std::sin(a));
    double t = std::numeric_limits<double>::infinity();
    for (const Segment& s : walls) t = std::min(t, ray_segment(sensor, d, s));
    for (const Disc& c : discs) t = std::min(t, ray_disc(sensor, d, c));
    if (t <= max_range) hits.emplace_back(t * d.x(), t * d.y(), 0.0);
  }
  PointsXYZ points(static_cast<Eigen::Index>(hits.size()), 3);
  for (std::size_t i = 0; i < hits.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = hits[i];
  return points;
}

inline Eigen::Isometry3d sensor_pose(const Vec2& xy, double z = 0.5) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vec3(xy.x(), xy.y(), z);
  return pose;
}

}  // namespace memnav::test
