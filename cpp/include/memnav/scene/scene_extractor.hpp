#pragma once
// From the occupancy grid to obstacle boundary point sets (paper Sec. III-D, obstacle
// clustering and dynamic obstacle separation, then the resampling to n_s).

#include <cstdint>
#include <vector>

#include "memnav/core/types.hpp"
#include "memnav/mapping/occupancy_grid.hpp"
#include "memnav/scene/grid_dbscan.hpp"
#include "memnav/scene/marching_squares.hpp"

namespace memnav {

struct SceneConfig {
  double r_proc = 5.0;          ///< occupied cells farther than this from the robot are ignored [m]
  double eps = 0.5;             ///< DBSCAN radius [m]: gaps narrower than the robot join clusters
  int min_pts = 3;              ///< DBSCAN core threshold, cells, the cell itself included
  double r_dyn = 0.5;           ///< contour points this close to a track are dynamic [m]
  int n_min = 5;                ///< sets with fewer points after the split are dropped
  int n_s = 200;                ///< points per resampled set
  double jitter_sigma = 0.01;   ///< std. dev. of the jitter copies [m]
  std::uint64_t seed = 0;       ///< base seed of every random choice

  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const;
};

/// One obstacle point set in the world frame.
struct ObstacleSet {
  int cluster = -1;              ///< DBSCAN cluster of this extraction
  int track_id = -1;             ///< for dynamic sets, the nearest track; -1 for environment
  PointsXY boundary;             ///< contour points after the split and coincident removal [m]
  PointsXY points;               ///< `boundary` resampled to exactly n_s points [m]
  double boundary_length = 0.0;  ///< length of the contour segments inside this set [m]
  std::uint64_t boundary_hash = 0;  ///< hash of `boundary`: equal sets hash equal
};

struct SceneStats {
  std::size_t occupied_cells = 0;  ///< occupied cells within r_proc
  std::size_t noise_cells = 0;     ///< occupied cells DBSCAN left out
  std::size_t clusters = 0;
  std::size_t contours = 0;
  std::size_t dropped_sets = 0;    ///< sets below n_min after the split
};

struct Scene {
  std::vector<ObstacleSet> environment;
  std::vector<ObstacleSet> dynamic;
  std::vector<Contour> contours;  ///< every cluster's boundary loops [m], for display
  std::vector<int> contour_cluster;  ///< cluster of each contour
  SceneStats stats;
};

/// Holds the configuration and scratch buffers reused from one cycle to the next; one
/// extractor per robot.
class SceneExtractor {
 public:
  explicit SceneExtractor(const SceneConfig& config = SceneConfig{});
  const SceneConfig& config() const { return config_; }

  /// The scene around `robot_xy` [m, world] with the people in `tracks`.
  Scene extract(const OccupancyGrid& grid, const Vec2& robot_xy, const Tracks& tracks);

 private:
  CellBox gather_occupied_cells(const OccupancyGrid& grid, const Vec2& robot_xy);
  std::vector<Contour> boundary_loops(const CellBox& b, const std::vector<int>& members);

  SceneConfig config_;
  std::vector<float> logodds_;
  std::vector<Eigen::Vector2i> cells_;
  GridDbscan dbscan_;
  std::vector<std::uint8_t> cluster_mask_;
};

}  // namespace memnav
