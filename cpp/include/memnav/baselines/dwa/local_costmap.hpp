#pragma once
// Nav2's local costmap for the DWA baseline: a square window of the remembered occupancy
// grid around the robot (a rolling window), the current scan's returns marked on top (the
// obstacle layer), and the inflation layer's costs, all in costmap_2d's cost values:
//   254 lethal (an obstacle cell), 253 inscribed (within the robot radius of one: the robot
//   would touch it), 252 * exp(-cost_scaling_factor (d - radius)) out to inflation_radius,
//   0 beyond. Unknown cells are free (costmap_2d's track_unknown_space: false).

#include <cstdint>
#include <vector>

#include "memnav/core/types.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

namespace memnav {

struct CostmapParams {
  double size = 5.0;                ///< [m] window side
  double robot_radius = 0.25;       ///< [m] inscribed radius
  double inflation_radius = 0.55;   ///< [m]
  double cost_scaling_factor = 3.0; ///< [1/m]
};

class LocalCostmap {
 public:
  static constexpr std::uint8_t kFree = 0;
  static constexpr std::uint8_t kInscribed = 253;
  static constexpr std::uint8_t kLethal = 254;

  /// The inflation layer's cost at `distance` [m] from the nearest obstacle cell.
  static std::uint8_t inflation_cost(double distance, const CostmapParams& params);

  /// Rebuilds the window centred on `center` (x, y) [m]: the grid's occupied cells and the
  /// cells of `scan_xy` (N x 2, world frame [m]) are lethal, the rest inflated around them.
  void update(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy, const Vec2& center,
              const CostmapParams& params);

  bool empty() const { return width_ == 0; }
  int width() const { return width_; }      ///< cells per side
  double resolution() const { return resolution_; }
  /// The window's cell (i, j) holding the world point; false when it lies outside.
  bool cell_of(const Vec2& xy, int* i, int* j) const;
  Vec2 cell_center(int i, int j) const;
  std::uint8_t cost(int i, int j) const { return costs_[static_cast<std::size_t>(j) * width_ + i]; }
  /// Cost at a world point; lethal outside the window.
  std::uint8_t cost_at(const Vec2& xy) const;
  /// The window's costs, row j = 0 (lowest y) first.
  const std::vector<std::uint8_t>& costs() const { return costs_; }
  /// Grid cell of the window's cell (0, 0).
  Eigen::Vector2i origin() const { return origin_; }

 private:
  void mark_obstacles(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy);
  void inflate(const CostmapParams& params);

  int width_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2i origin_ = Eigen::Vector2i::Zero();
  std::vector<float> logodds_;         ///< scratch: the grid's window
  std::vector<std::uint8_t> obstacle_; ///< scratch: 1 for a lethal cell
  std::vector<std::uint8_t> costs_;
};

}  // namespace memnav
