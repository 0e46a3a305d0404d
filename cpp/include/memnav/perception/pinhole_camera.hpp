#pragma once
// A calibrated camera for projecting LiDAR points into its images: pinhole intrinsics K and
// the camera's pose in the LiDAR (sensor) frame. Optical frame: x right, y down, z forward;
// pixel (u, v) with u along image columns, v along rows, (0, 0) the corner of the first pixel.

#include <cstdint>
#include <optional>
#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

class PinholeCamera {
 public:
  /// `K` 3 x 3 intrinsics [px]; image `width` x `height` [px]; `camera_to_sensor` 4 x 4.
  /// Throws std::invalid_argument for a K that is not a pinhole matrix, an empty image or
  /// a transform that is not rigid.
  PinholeCamera(const Eigen::Matrix3d& K, int width, int height, const Eigen::Matrix4d& camera_to_sensor);

  const Eigen::Matrix3d& K() const { return K_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix4d& camera_to_sensor() const { return camera_to_sensor_; }

  /// The pixel (u, v) a sensor-frame point lands on, or nothing when it lies behind the
  /// camera (depth below `kNearClip`) or outside the image.
  std::optional<Vec2> project(const Vec3& point_sensor) const;
  /// The pixels of many sensor-frame points (rows) at once, transformed as one vectorised
  /// product; `inside[i]` says whether point i landed in the image (`uv` row i is then set).
  void project(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3>>& points_sensor,
               Eigen::Matrix<double, Eigen::Dynamic, 2>& uv, std::vector<std::uint8_t>& inside) const;
  /// Depth of a sensor-frame point along the optical axis [m] (negative behind).
  double depth(const Vec3& point_sensor) const {
    return sensor_to_camera_R_.row(2).dot(point_sensor) + sensor_to_camera_t_.z();
  }

  static constexpr double kNearClip = 0.05;  ///< [m]

 private:
  std::optional<Vec2> pixel(double x, double y, double z) const;  // camera-frame point to pixel

  Eigen::Matrix3d K_;
  int width_, height_;
  Eigen::Matrix4d camera_to_sensor_;
  Eigen::Matrix3d sensor_to_camera_R_;
  Vec3 sensor_to_camera_t_;
};

}  // namespace memnav
