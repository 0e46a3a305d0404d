#pragma once
// A simulated spinning 3-D LiDAR: `channels` rings at fixed elevations, `horizontal_rays`
// bearings each, one ray fan (ray_fan.hpp) per bearing. This is the simulator's hot loop.

#include <cstdint>
#include <vector>

#include "memnav/core/random.hpp"
#include "memnav/sim/polygon_world.hpp"
#include "memnav/sim/ray_fan.hpp"

namespace memnav {

struct LidarConfig {
  int channels = 16;
  double elevation_min = -0.2618;  ///< lowest ring [rad] (-15 deg)
  double elevation_max = 0.2618;   ///< highest ring [rad]
  int horizontal_rays = 1024;      ///< bearings over 360 degrees
  double max_range = 30.0;         ///< [m], along the ray
  double min_range = 0.1;          ///< nearer returns are dropped [m]
  double range_noise = 0.0;        ///< standard deviation of the range [m]
  double mount_height = 0.5;       ///< sensor above the floor [m]
  void validate() const;
};

struct LidarScan {
  PointsXYZ points;              ///< sensor frame (x forward, y left, z up) [m]
  std::vector<HitKind> kind;     ///< per point (never Nothing)
  std::vector<int> object;       ///< prism index (Static), person id (Person), -1 (Floor)
};

class Lidar {
 public:
  explicit Lidar(const LidarConfig& config = LidarConfig{});
  const LidarConfig& config() const { return config_; }

  /// One revolution from the sensor at (x, y, yaw) in the world, mounted config.mount_height
  /// above the floor. `rng` draws the range noise.
  LidarScan scan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position, double yaw,
                 Rng& rng) const;

 private:
  LidarConfig config_;
  std::vector<double> tan_elevation_, cos_elevation_, sin_elevation_;
  std::vector<double> bearing_cos_, bearing_sin_;
};

}  // namespace memnav
