#pragma once
// A simulated pinhole camera: per pixel, what its ray hits first (floor, a static prism, a
// person) and the depth along the optical axis. Instance masks of people, with occlusion
// by anything nearer, follow directly. One ray fan (ray_fan.hpp) per image column.
//
// Frames: the camera sits `mount_height` above the floor at the robot's position, looking
// horizontally along robot yaw + `yaw_offset`. Image axes: u right, v down; optical frame
// x right, y down, z forward. Intrinsics: fx = fy = (width / 2) / tan(hfov / 2), principal
// point at the image centre.

#include <cstdint>

#include "memnav/core/settings.hpp"
#include "memnav/sim/ray_fan.hpp"

namespace memnav {

struct CameraConfig {
  int width = 320;
  int height = 240;
  double hfov = 1.5707963267948966;  // 90 deg
  double mount_height = 1.0;
  double yaw_offset = 0.0;  ///< optical axis relative to the robot heading [rad]; set per camera of a rig
  double max_range = 20.0;
  static const Settings<CameraConfig>& settings();
  void validate() const;
  double focal() const;  ///< fx = fy [px]
};

inline const Settings<CameraConfig>& CameraConfig::settings() {
  static const auto table = Settings<CameraConfig>("sim", "CameraConfig", "camera_")
      .integer(MEMNAV_MEMBER(CameraConfig, width), "px", Range().ge(1).le(8192), "image width of each simulated camera")
      .integer(MEMNAV_MEMBER(CameraConfig, height), "px", Range().ge(1).le(8192), "image height")
      .real(MEMNAV_MEMBER(CameraConfig, hfov), "rad", Range().gt(0.0).lt(3.0), "horizontal field of view")
      .real(MEMNAV_MEMBER(CameraConfig, mount_height), "m", Range().gt(0.0).le(10.0), "camera height above the floor")
      .real(MEMNAV_MEMBER(CameraConfig, max_range), "m", Range().gt(0.0).le(1000.0), "farther hits count as nothing");
  return table;
}

/// The pixels one person covers in an image: their bounding rows and columns.
struct PersonPixels {
  int id = -1;
  int top = 0, bottom = 0;  ///< rows [px], end exclusive
  int left = 0, right = 0;  ///< columns [px], end exclusive
  int count = 0;            ///< pixels
};

struct CameraImage {
  using IntImage = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  IntImage kind;        ///< HitKind per pixel
  IntImage object;      ///< person id, prism index, or -1
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> depth;  ///< along z [m]; inf: nothing
  std::vector<PersonPixels> people;  ///< each person seen, by increasing id
};

/// Which columns a render casts.
enum class CameraColumns : std::uint8_t {
  All,         ///< every column: the whole picture
  WithPeople,  ///< only the columns whose rays can meet a person (the others hold Nothing): every person
               ///< pixel, and so every instance mask, is the same as in the whole picture, at a fraction
               ///< of the cost when people cover a small part of the view
};

class Camera {
 public:
  explicit Camera(const CameraConfig& config = CameraConfig{});
  const CameraConfig& config() const { return config_; }
  CameraImage render(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position,
                     double robot_yaw, CameraColumns columns = CameraColumns::All) const;

 private:
  CameraConfig config_;
  std::vector<double> column_x_;  // (u + 0.5 - cx) / fx
  std::vector<double> row_y_;     // (v + 0.5 - cy) / fy
};

}  // namespace memnav
