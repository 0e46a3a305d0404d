#include "memnav/sim/camera.hpp"

#include <cmath>
#include <limits>


namespace memnav {

void CameraConfig::validate() const {
  settings().check(*this);
  if (!std::isfinite(yaw_offset)) throw_bad_setting("camera yaw_offset", yaw_offset, "a finite angle [rad]");
}

double CameraConfig::focal() const { return 0.5 * width / std::tan(0.5 * hfov); }

Camera::Camera(const CameraConfig& config) : config_(config) {
  config_.validate();
  const double f = config_.focal();
  for (int u = 0; u < config_.width; ++u) column_x_.push_back((u + 0.5 - 0.5 * config_.width) / f);
  for (int v = 0; v < config_.height; ++v) row_y_.push_back((v + 0.5 - 0.5 * config_.height) / f);
}

CameraImage Camera::render(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position,
                           double robot_yaw) const {
  const int W = config_.width, H = config_.height;
  CameraImage img;
  img.kind.resize(H, W);
  img.object.resize(H, W);
  img.depth.resize(H, W);
  const double axis = robot_yaw + config_.yaw_offset;
  std::vector<double> tan_e(row_y_.size()), horizontal_max(row_y_.size());  // per image row
  std::vector<FanHit> hits;
  for (int u = 0; u < W; ++u) {
    const double x = column_x_[static_cast<std::size_t>(u)];
    const double norm = std::sqrt(1.0 + x * x);  // horizontal length of the ray per unit depth
    // u grows to the right, which is clockwise seen from above.
    const double bearing = axis - std::atan(x);
    const Vec2 dir(std::cos(bearing), std::sin(bearing));
    for (std::size_t v = 0; v < row_y_.size(); ++v) {
      tan_e[v] = -row_y_[v] / norm;
      horizontal_max[v] = config_.max_range;
    }
    cast_fan(world, people, position, config_.mount_height, dir, tan_e, horizontal_max, hits);
    for (int v = 0; v < H; ++v) {
      const FanHit& h = hits[static_cast<std::size_t>(v)];
      img.kind(v, u) = static_cast<int>(h.kind);
      img.object(v, u) = h.object;
      img.depth(v, u) = h.kind == HitKind::Nothing ? std::numeric_limits<float>::infinity()
                                                   : static_cast<float>(h.horizontal / norm);
    }
  }
  return img;
}

}  // namespace memnav
