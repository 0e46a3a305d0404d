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
  double elevation_max = 0.7854;  // +45 deg
  int horizontal_rays = 1024;
  double max_range = 30.0;
  double min_range = 0.1;
  double range_noise = 0.01;
  double range_noise_per_m = 0.0;
  double dropout_near = 0.02;
  double dropout_far = 0.3;
  double mount_height = 0.5;
  bool no_return_points = true;
  static const Settings<LidarConfig>& settings();
  void validate() const;
};

inline const Settings<LidarConfig>& LidarConfig::settings() {
  static const auto table = Settings<LidarConfig>("sim", "LidarConfig", "lidar_")
      .integer(MEMNAV_MEMBER(LidarConfig, channels), "", Range().ge(1).le(512), "LiDAR rings")
      .real(MEMNAV_MEMBER(LidarConfig, elevation_min), "rad", Range().ge(-1.5).le(1.5), "lowest ring",
            "<= sim.lidar_elevation_max")
      .real(MEMNAV_MEMBER(LidarConfig, elevation_max), "rad", Range().ge(-1.5).le(1.5),
            "highest ring: +45 degrees, as robot LiDARs with a wide upward field have (Livox Mid-360: -7 to +52 "
            "degrees), so that a shelf body 0.735 m up is seen from 0.24 m, not from 0.88 m as at +15 degrees "
            "(a VLP-16's, bench/short_robot.yaml)")
      .integer(MEMNAV_MEMBER(LidarConfig, horizontal_rays), "", Range().ge(1).le(16384),
               "LiDAR bearings per ring over 360 degrees")
      .as("sim", "lidar_rays")
      .real(MEMNAV_MEMBER(LidarConfig, max_range), "m", Range().gt(0.0).le(300.0), "farthest LiDAR return, along the ray")
      .real(MEMNAV_MEMBER(LidarConfig, min_range), "m", Range().ge(0.0).le(300.0), "nearer LiDAR returns are dropped",
            "< sim.lidar_max_range")
      .real(MEMNAV_MEMBER(LidarConfig, range_noise), "m", Range().ge(0.0).le(1.0),
            "standard deviation of the LiDAR range, at zero range (a sensor's datasheet accuracy: a VLP-16 +-3 cm, "
            "an OS1 +-1.5 to 5 cm)")
      .real(MEMNAV_MEMBER(LidarConfig, range_noise_per_m), "", Range().ge(0.0).le(0.1),
            "growth of that standard deviation per metre of range")
      .real(MEMNAV_MEMBER(LidarConfig, dropout_near), "", Range().ge(0.0).le(1.0),
            "share of the returns lost near the sensor (dark or glancing surfaces; a VLP-16 indoors loses a few "
            "per cent)")
      .real(MEMNAV_MEMBER(LidarConfig, dropout_far), "", Range().ge(0.0).le(1.0),
            "share lost at max_range; in between the loss grows with the square of the range, as the returned "
            "power falls (a VLP-16 loses about half on dark surfaces past 20 m)")
      .real(MEMNAV_MEMBER(LidarConfig, mount_height), "m", Range().gt(0.0).le(10.0), "LiDAR mount height above the floor")
      .as("sim", "lidar_height")
      .flag(MEMNAV_MEMBER(LidarConfig, no_return_points),
            "a ray that returns nothing (nothing within max_range, or its return lost to dropout) comes as a point "
            "at max_range along the ray, as drivers report their range_max: the grid then knows the ray crossed "
            "the band, which under the column rule is what proves open space free above a person's legs (false: "
            "such rays are left out of the scan)");
  return table;
}

struct LidarScan {
  PointsXYZ points;              ///< sensor frame (x forward, y left, z up) [m]
  std::vector<HitKind> kind;     ///< per point; Nothing: a ray that returned nothing, at max_range
  std::vector<int> object;       ///< prism index (Static), person id (Person), -1 (Floor, Nothing)
  std::vector<double> time;      ///< when the point was taken, from the sweep's start [s]
};

class Lidar {
 public:
  explicit Lidar(const LidarConfig& config = LidarConfig{});
  const LidarConfig& config() const { return config_; }

  /// One revolution at one instant from the sensor at (x, y, yaw) in the world, mounted
  /// config.mount_height above the floor. `rng` draws the range noise and the dropouts.
  LidarScan scan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position, double yaw,
                 Rng& rng) const;

  /// One revolution taken over `duration` [s] while the sensor moves, as a spinning LiDAR
  /// takes it: bearing j of N fires at duration * j / N. `poses` are the sensor's poses at
  /// equal steps over the sweep, the first at its start and the last at its end (one pose: a
  /// sensor at rest); between them the pose is interpolated linearly. People move with
  /// `people_velocity` [m/s], one per cylinder (or none: they stand), and are where
  /// `people` says at the sweep's end. Each point is in the sensor frame at its own time,
  /// which `time` gives, as a driver delivers a sweep before de-skewing.
  LidarScan sweep(const PolygonWorld& world, const std::vector<Cylinder>& people,
                  const std::vector<Vec2>& people_velocity, const std::vector<Pose2>& poses, double duration,
                  Rng& rng) const;

 private:
  // The returns of bearing j from the sensor at `pose`, appended to `out`.
  void cast_bearing(const PolygonWorld& world, const std::vector<Cylinder>& people, const Pose2& pose, double cos_yaw,
                    double sin_yaw, std::size_t j, double time, Rng& rng, std::vector<FanHit>& hits,
                    std::vector<Vec3>& points, LidarScan& out) const;
  bool dropped(double range, Rng& rng) const;

  LidarConfig config_;
  std::vector<double> tan_elevation_, cos_elevation_, sin_elevation_, horizontal_max_;
  std::vector<double> bearing_cos_, bearing_sin_;
};

}  // namespace memnav
