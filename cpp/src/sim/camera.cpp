#include "memnav/sim/camera.hpp"

#include <algorithm>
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

namespace {

// Whether the horizontal ray from `origin` along `dir` meets a person's disc within `range` [m].
bool meets_a_person(const std::vector<Cylinder>& people, const Vec2& origin, const Vec2& dir, double range) {
  double in, out;
  return std::any_of(people.begin(), people.end(), [&](const Cylinder& p) {
    return disc_span(p, origin, dir, in, out) && in <= range;
  });
}

void add_person_pixel(std::vector<PersonPixels>& people, int id, int v, int u) {
  auto it = std::lower_bound(people.begin(), people.end(), id,
                             [](const PersonPixels& p, int key) { return p.id < key; });
  if (it == people.end() || it->id != id) it = people.insert(it, PersonPixels{id, v, v + 1, u, u + 1, 0});
  it->top = std::min(it->top, v);
  it->bottom = std::max(it->bottom, v + 1);
  it->left = std::min(it->left, u);
  it->right = std::max(it->right, u + 1);
  ++it->count;
}

}  // namespace

CameraImage Camera::render(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position,
                           double robot_yaw, CameraColumns columns) const {
  const int W = config_.width, H = config_.height;
  CameraImage img;
  img.kind.setConstant(H, W, static_cast<int>(HitKind::Nothing));
  img.object.setConstant(H, W, -1);
  img.depth.setConstant(H, W, std::numeric_limits<float>::infinity());
  const double axis = robot_yaw + config_.yaw_offset;
  std::vector<double> tan_e(row_y_.size()), horizontal_max(row_y_.size());  // per image row
  std::vector<FanHit> hits;
  for (int u = 0; u < W; ++u) {
    const double x = column_x_[static_cast<std::size_t>(u)];
    const double norm = std::sqrt(1.0 + x * x);  // horizontal length of the ray per unit depth
    // u grows to the right, which is clockwise seen from above.
    const double bearing = axis - std::atan(x);
    const Vec2 dir(std::cos(bearing), std::sin(bearing));
    if (columns == CameraColumns::WithPeople && !meets_a_person(people, position, dir, config_.max_range)) continue;
    for (std::size_t v = 0; v < row_y_.size(); ++v) {
      tan_e[v] = -row_y_[v] / norm;
      horizontal_max[v] = config_.max_range;
    }
    cast_fan(world, people, position, config_.mount_height, dir, tan_e, horizontal_max, hits);
    for (int v = 0; v < H; ++v) {
      const FanHit& h = hits[static_cast<std::size_t>(v)];
      img.kind(v, u) = static_cast<int>(h.kind);
      img.object(v, u) = h.object;
      if (h.kind != HitKind::Nothing) img.depth(v, u) = static_cast<float>(h.horizontal / norm);
      if (h.kind == HitKind::Person) add_person_pixel(img.people, h.object, v, u);
    }
  }
  return img;
}

}  // namespace memnav
