#pragma once
// A simulated spinning 3-D LiDAR: `channels` rings at fixed elevations, `horizontal_rays`
// bearings each, one ray fan (ray_fan.hpp) per bearing. This is the simulator's hot loop.

#include <cstdint>
#include <vector>

#include "memnav/core/random.hpp"
#include "memnav/core/settings.hpp"
#include "memnav/sim/polygon_world.hpp"
#include "memnav/sim/ray_fan.hpp"

namespace memnav {

struct LidarConfig {
  int channels = 16;
  double elevation_min = -0.2618;  // -15 deg
  double elevation_max = 0.2618;
  int horizontal_rays = 1024;
  double max_range = 30.0;
  double min_range = 0.1;
  double range_noise = 0.01;
  double mount_height = 0.5;
  static const Settings<LidarConfig>& settings();
  void validate() const;
};

inline const Settings<LidarConfig>& LidarConfig::settings() {
  static const auto table = Settings<LidarConfig>("sim", "LidarConfig", "lidar_")
      .integer(MEMNAV_MEMBER(LidarConfig, channels), "", Range().ge(1).le(512), "LiDAR rings")
      .real(MEMNAV_MEMBER(LidarConfig, elevation_min), "rad", Range().ge(-1.5).le(1.5), "lowest ring",
            "<= sim.lidar_elevation_max")
      .real(MEMNAV_MEMBER(LidarConfig, elevation_max), "rad", Range().ge(-1.5).le(1.5), "highest ring")
      .integer(MEMNAV_MEMBER(LidarConfig, horizontal_rays), "", Range().ge(1).le(16384),
               "LiDAR bearings per ring over 360 degrees")
      .as("sim", "lidar_rays")
      .real(MEMNAV_MEMBER(LidarConfig, max_range), "m", Range().gt(0.0).le(300.0), "farthest LiDAR return, along the ray")
      .real(MEMNAV_MEMBER(LidarConfig, min_range), "m", Range().ge(0.0).le(300.0), "nearer LiDAR returns are dropped",
            "< sim.lidar_max_range")
      .real(MEMNAV_MEMBER(LidarConfig, range_noise), "m", Range().ge(0.0).le(1.0), "standard deviation of the LiDAR range")
      .real(MEMNAV_MEMBER(LidarConfig, mount_height), "m", Range().gt(0.0).le(10.0), "LiDAR mount height above the floor")
      .as("sim", "lidar_height");
  return table;
}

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
