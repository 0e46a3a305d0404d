#include "memnav/baselines/dwa/local_costmap.hpp"

#include <algorithm>
#include <cmath>

#include "memnav/planning/distance_transform.hpp"

namespace memnav {

std::uint8_t LocalCostmap::inflation_cost(double distance, const CostmapParams& p) {
  if (distance <= 0.0) return kLethal;
  if (distance <= p.robot_radius) return kInscribed;
  if (distance > p.inflation_radius) return kFree;
  // costmap_2d truncates the decayed cost to its byte.
  const double factor = std::exp(-p.cost_scaling_factor * (distance - p.robot_radius));
  return static_cast<std::uint8_t>((kInscribed - 1) * factor);
}

void LocalCostmap::update(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy, const Vec2& center,
                          const CostmapParams& params) {
  resolution_ = grid.resolution();
  width_ = std::max(1, static_cast<int>(std::lround(params.size / resolution_)));
  origin_ = grid.cell_of(center) - Eigen::Vector2i::Constant(width_ / 2);
  mark_obstacles(grid, scan_xy);
  inflate(params);
}

void LocalCostmap::mark_obstacles(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy) {
  const CellBox box{origin_.x(), origin_.y(), origin_.x() + width_ - 1, origin_.y() + width_ - 1};
  logodds_.resize(box.area());
  // Never-observed cells read as l_init: free unless the grid's prior says occupied.
  grid.read_region(box, logodds_.data(), static_cast<float>(grid.config().l_init));
  obstacle_.assign(box.area(), 0);
  const float threshold = static_cast<float>(grid.config().l_thr);
  for (std::size_t k = 0; k < logodds_.size(); ++k) obstacle_[k] = logodds_[k] > threshold ? 1 : 0;
  // The obstacle layer: this scan's returns are obstacles whatever the memory says.
  for (Eigen::Index k = 0; k < scan_xy.rows(); ++k) {
    const Eigen::Vector2i c = grid.cell_of(scan_xy.row(k).transpose()) - origin_;
    if (c.x() >= 0 && c.y() >= 0 && c.x() < width_ && c.y() < width_) {
      obstacle_[static_cast<std::size_t>(c.y()) * width_ + c.x()] = 1;
    }
  }
}

void LocalCostmap::inflate(const CostmapParams& params) {
  const std::vector<float> d2 = squared_distance_transform(obstacle_, width_, width_);
  // Squared cell distances are integers: one cost per value out to the inflation radius.
  const double reach = params.inflation_radius / resolution_;
  const int max_d2 = static_cast<int>(std::floor(reach * reach));
  std::vector<std::uint8_t> by_d2(static_cast<std::size_t>(max_d2) + 1);
  for (int k = 0; k <= max_d2; ++k) by_d2[k] = inflation_cost(std::sqrt(static_cast<double>(k)) * resolution_, params);
  costs_.resize(d2.size());
  for (std::size_t k = 0; k < d2.size(); ++k) {
    const float v = d2[k];
    costs_[k] = v <= static_cast<float>(max_d2) ? by_d2[static_cast<std::size_t>(std::lround(v))] : kFree;
  }
}

bool LocalCostmap::cell_of(const Vec2& xy, int* i, int* j) const {
  const int ci = static_cast<int>(std::floor(xy.x() / resolution_)) - origin_.x();
  const int cj = static_cast<int>(std::floor(xy.y() / resolution_)) - origin_.y();
  if (ci < 0 || cj < 0 || ci >= width_ || cj >= width_) return false;
  *i = ci;
  *j = cj;
  return true;
}

Vec2 LocalCostmap::cell_center(int i, int j) const {
  return {(origin_.x() + i + 0.5) * resolution_, (origin_.y() + j + 0.5) * resolution_};
}

std::uint8_t LocalCostmap::cost_at(const Vec2& xy) const {
  int i = 0, j = 0;
  return cell_of(xy, &i, &j) ? cost(i, j) : kLethal;
}

}  // namespace memnav
