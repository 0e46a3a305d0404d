#pragma once
// Test scenes for the people perception, made with the simulator's LiDAR and cameras: a
// robot at the origin looking along +x, its scan, its four cameras as PinholeCameras, and
// the true person masks of each camera.

#include <cmath>
#include <vector>

#include "memnav/perception/instance_mask.hpp"
#include "memnav/perception/pinhole_camera.hpp"
#include "memnav/sim/camera.hpp"
#include "memnav/sim/lidar.hpp"

namespace memnav::test {

constexpr double kPi = 3.14159265358979323846;

/// A closed regular polygon standing in for a round static pillar.
inline Prism pillar(const Vec2& centre, double radius, double height = 2.5) {
  Prism p;
  for (int k = 0; k < 32; ++k) {
    const double a = 2.0 * kPi * k / 32;
    p.ring.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
  }
  p.z_max = height;
  return p;
}

inline Prism wall(const Vec2& a, const Vec2& b, double thickness = 0.1, double height = 2.5) {
  const Vec2 d = (b - a).normalized();
  const Vec2 n(-d.y(), d.x());
  Prism p;
  p.ring = {a - 0.5 * thickness * n, b - 0.5 * thickness * n, b + 0.5 * thickness * n, a + 0.5 * thickness * n};
  p.z_max = height;
  return p;
}

struct PerceptionScene {
  Vec2 robot = Vec2::Zero();
  double yaw = 0.0;
  double lidar_height = 0.5;
  LidarConfig lidar;
  std::vector<CameraConfig> camera_configs;

  PerceptionScene() {
    lidar.dropout_near = lidar.dropout_far = 0.0;  // every ray returns: the cross-check's geometry alone
    for (int k = 0; k < 4; ++k) {
      CameraConfig c;
      c.yaw_offset = 2.0 * kPi * k / 4;
      camera_configs.push_back(c);
    }
  }

  Eigen::Matrix4d sensor_to_world() const {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    T.topRightCorner<3, 1>() = Vec3(robot.x(), robot.y(), lidar_height);
    return T;
  }

  LidarScan scan(const PolygonWorld& world, const std::vector<Cylinder>& people, Rng& rng) const {
    LidarConfig cfg = lidar;
    cfg.mount_height = lidar_height;
    return Lidar(cfg).scan(world, people, robot, yaw, rng);
  }

  std::vector<PinholeCamera> cameras() const {
    std::vector<PinholeCamera> out;
    for (const CameraConfig& c : camera_configs) {
      const double f = c.focal();
      Eigen::Matrix3d K;
      K << f, 0, c.width / 2.0, 0, f, c.height / 2.0, 0, 0, 1;
      // Optical frame (x right, y down, z forward) in the sensor frame (x forward, y left).
      const double a = c.yaw_offset;
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      T.block<3, 1>(0, 0) = Vec3(std::sin(a), -std::cos(a), 0.0);
      T.block<3, 1>(0, 1) = Vec3(0.0, 0.0, -1.0);
      T.block<3, 1>(0, 2) = Vec3(std::cos(a), std::sin(a), 0.0);
      T.topRightCorner<3, 1>() = Vec3(0.0, 0.0, c.mount_height - lidar_height);
      out.emplace_back(K, c.width, c.height, T);
    }
    return out;
  }

  /// The true mask of every visible person in every camera, `ids` (if given) gets the
  /// person id of each.
  std::vector<InstanceMask> masks(const PolygonWorld& world, const std::vector<Cylinder>& people,
                                  std::vector<int>* ids = nullptr) const {
    std::vector<InstanceMask> out;
    for (std::size_t k = 0; k < camera_configs.size(); ++k) {
      const CameraImage img = Camera(camera_configs[k]).render(world, people, robot, yaw);
      for (const Cylinder& person : people) {
        InstanceMask::Pixels px = (img.kind.array() == static_cast<int>(HitKind::Person) &&
                                   img.object.array() == person.id);
        if (!px.any()) continue;
        out.emplace_back(static_cast<int>(k), px);
        if (ids) ids->push_back(person.id);
      }
    }
    return out;
  }
};

}  // namespace memnav::test
