#include "memnav/sim/lidar.hpp"

#include <cmath>


namespace memnav {

void LidarConfig::validate() const {
  settings().check(*this);
  if (!(elevation_min <= elevation_max)) settings().fail(&LidarConfig::elevation_min, *this);
  if (!(min_range < max_range)) settings().fail(&LidarConfig::min_range, *this);
}

Lidar::Lidar(const LidarConfig& config) : config_(config) {
  config_.validate();
  for (int c = 0; c < config_.channels; ++c) {
    const double e = config_.channels == 1 ? 0.5 * (config_.elevation_min + config_.elevation_max)
                                           : config_.elevation_min + (config_.elevation_max - config_.elevation_min) *
                                                                         c / (config_.channels - 1);
    tan_elevation_.push_back(std::tan(e));
    cos_elevation_.push_back(std::cos(e));
    sin_elevation_.push_back(std::sin(e));
  }
  for (int j = 0; j < config_.horizontal_rays; ++j) {
    const double b = -M_PI + (j + 0.5) * 2.0 * M_PI / config_.horizontal_rays;
    bearing_cos_.push_back(std::cos(b));
    bearing_sin_.push_back(std::sin(b));
  }
}

LidarScan Lidar::scan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position, double yaw,
                      Rng& rng) const {
  const std::size_t nc = tan_elevation_.size();
  std::vector<double> horizontal_max(nc);
  for (std::size_t c = 0; c < nc; ++c) horizontal_max[c] = config_.max_range * cos_elevation_[c];
  std::vector<FanHit> hits;
  std::vector<Vec3> points;
  points.reserve(nc * bearing_cos_.size());
  LidarScan out;
  const double ca = std::cos(yaw), sa = std::sin(yaw);
  for (std::size_t j = 0; j < bearing_cos_.size(); ++j) {
    const Vec2 dir(ca * bearing_cos_[j] - sa * bearing_sin_[j], sa * bearing_cos_[j] + ca * bearing_sin_[j]);
    cast_fan(world, people, position, config_.mount_height, dir, tan_elevation_, horizontal_max, hits);
    for (std::size_t c = 0; c < nc; ++c) {
      if (hits[c].kind == HitKind::Nothing) continue;
      double range = hits[c].horizontal / cos_elevation_[c];
      if (config_.range_noise > 0.0) range += config_.range_noise * rng.normal();
      if (range < config_.min_range || range > config_.max_range) continue;
      const double horizontal = range * cos_elevation_[c];
      points.emplace_back(horizontal * bearing_cos_[j], horizontal * bearing_sin_[j], range * sin_elevation_[c]);
      out.kind.push_back(hits[c].kind);
      out.object.push_back(hits[c].object);
    }
  }
  out.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

}  // namespace memnav
