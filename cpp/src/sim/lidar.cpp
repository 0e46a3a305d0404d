#include "memnav/sim/lidar.hpp"

#include <cmath>
#include <stdexcept>
#include <string>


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
    horizontal_max_.push_back(config_.max_range * std::cos(e));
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
  return sweep(world, people, {}, {Pose2{position, yaw}}, 0.0, rng);
}

LidarScan Lidar::sweep(const PolygonWorld& world, const std::vector<Cylinder>& people,
                       const std::vector<Vec2>& people_velocity, const std::vector<Pose2>& poses, double duration,
                       Rng& rng) const {
  if (poses.empty()) throw std::invalid_argument("Lidar::sweep needs at least one sensor pose");
  if (!people_velocity.empty() && people_velocity.size() != people.size()) {
    throw std::invalid_argument("Lidar::sweep: " + std::to_string(people_velocity.size()) + " people velocities for " +
                                std::to_string(people.size()) + " cylinders");
  }
  if (!(duration >= 0.0)) throw std::invalid_argument("Lidar::sweep: the duration must not be negative");
  std::vector<FanHit> hits;
  std::vector<Vec3> points;
  points.reserve(tan_elevation_.size() * bearing_cos_.size());
  LidarScan out;
  const bool moving = poses.size() > 1;
  double cos_yaw = std::cos(poses.front().yaw), sin_yaw = std::sin(poses.front().yaw);
  std::vector<Cylinder> people_now = people;
  const std::size_t rays = bearing_cos_.size();
  for (std::size_t j = 0; j < rays; ++j) {
    const double fraction = static_cast<double>(j) / static_cast<double>(rays);
    const double time = duration * fraction;
    Pose2 pose = poses.front();
    if (moving) {
      const double at = fraction * static_cast<double>(poses.size() - 1);
      const std::size_t i = static_cast<std::size_t>(at);
      const double w = at - static_cast<double>(i);
      const Pose2& a = poses[i];
      const Pose2& b = poses[i + 1];
      pose.position = a.position + w * (b.position - a.position);
      pose.yaw = a.yaw + w * std::remainder(b.yaw - a.yaw, 2.0 * M_PI);
      cos_yaw = std::cos(pose.yaw);
      sin_yaw = std::sin(pose.yaw);
    }
    if (!people_velocity.empty()) {
      for (std::size_t p = 0; p < people.size(); ++p) {
        people_now[p].center = people[p].center + (time - duration) * people_velocity[p];
      }
    }
    cast_bearing(world, people_now, pose, cos_yaw, sin_yaw, j, time, rng, hits, points, out);
  }
  out.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

void Lidar::cast_bearing(const PolygonWorld& world, const std::vector<Cylinder>& people, const Pose2& pose,
                         double cos_yaw, double sin_yaw, std::size_t j, double time, Rng& rng,
                         std::vector<FanHit>& hits, std::vector<Vec3>& points, LidarScan& out) const {
  const Vec2 dir(cos_yaw * bearing_cos_[j] - sin_yaw * bearing_sin_[j],
                 sin_yaw * bearing_cos_[j] + cos_yaw * bearing_sin_[j]);
  cast_fan(world, people, pose.position, config_.mount_height, dir, tan_elevation_, horizontal_max_, hits);
  for (std::size_t c = 0; c < tan_elevation_.size(); ++c) {
    HitKind kind = hits[c].kind;
    double range = config_.max_range;
    if (kind != HitKind::Nothing) {
      range = hits[c].horizontal / cos_elevation_[c];
      const double sigma = config_.range_noise + config_.range_noise_per_m * range;
      if (sigma > 0.0) range += sigma * rng.normal();
      // Nearer than min_range the sensor sees nothing, not even that it saw nothing.
      if (range < config_.min_range) continue;
      if (range > config_.max_range || dropped(range, rng)) kind = HitKind::Nothing;
    }
    if (kind == HitKind::Nothing) {
      if (!config_.no_return_points) continue;
      range = config_.max_range;
    }
    const double horizontal = range * cos_elevation_[c];
    points.emplace_back(horizontal * bearing_cos_[j], horizontal * bearing_sin_[j], range * sin_elevation_[c]);
    out.kind.push_back(kind);
    out.object.push_back(kind == HitKind::Nothing ? -1 : hits[c].object);
    out.time.push_back(time);
  }
}

bool Lidar::dropped(double range, Rng& rng) const {
  if (config_.dropout_near <= 0.0 && config_.dropout_far <= 0.0) return false;
  const double x = range / config_.max_range;
  return rng.uniform() < config_.dropout_near + (config_.dropout_far - config_.dropout_near) * x * x;
}

}  // namespace memnav
