#pragma once
// From the occupancy grid to obstacle boundary point sets (paper Sec. III-D, obstacle
// clustering and dynamic obstacle separation, then the resampling to n_s).

#include <cstdint>
#include <vector>

#include "memnav/core/types.hpp"
#include "memnav/field/gpdf.hpp"
#include "memnav/mapping/occupancy_grid.hpp"
#include "memnav/scene/grid_dbscan.hpp"
#include "memnav/scene/marching_squares.hpp"

namespace memnav {

struct SceneConfig {
  double r_proc = 5.0;
  double eps = 0.5;
  int min_pts = 3;
  double r_dyn = 0.5;
  int n_min = 5;
  int n_s = 200;
  double jitter_sigma = 0.01;
  std::uint64_t seed = 0;
  bool fill_pockets = true;

  static const Settings<SceneConfig>& settings();
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const { settings().check(*this); }
};

inline const Settings<SceneConfig>& SceneConfig::settings() {
  static const auto table = Settings<SceneConfig>("scene", "SceneConfig")
      .real(MEMNAV_MEMBER(SceneConfig, r_proc), "m", Range().gt(0.0).le(50.0), "occupied cells farther from the robot are ignored")
      .real(MEMNAV_MEMBER(SceneConfig, eps), "m", Range().gt(0.0).le(20.0),
            "DBSCAN radius: gaps the robot cannot pass join clusters (memnav.config: null means 2 x robot.radius)")
      .integer(MEMNAV_MEMBER(SceneConfig, min_pts), "cells", Range().ge(1).le(10000),
               "DBSCAN core threshold, the cell itself included")
      .real(MEMNAV_MEMBER(SceneConfig, r_dyn), "m", Range().ge(0.0).le(5.0), "contour points this close to a track are dynamic")
      .integer(MEMNAV_MEMBER(SceneConfig, n_min), "points", Range().ge(1).le(100000),
               "sets with fewer points after the split are dropped as noise")
      .integer(MEMNAV_MEMBER(SceneConfig, n_s), "points", Range().ge(1).le(static_cast<double>(kGpdfMaxPoints)),
               "points per resampled set (the GPDF size)")
      .real(MEMNAV_MEMBER(SceneConfig, jitter_sigma), "m", Range().ge(0.0).le(0.5), "standard deviation of the jitter copies")
      .integer(MEMNAV_MEMBER(SceneConfig, seed), "", Range().ge(0).le(9007199254740991.0),
               "base seed of every random choice (below 2^53, exact as a double)")
      .flag(MEMNAV_MEMBER(SceneConfig, fill_pockets),
            "fill the enclosed pockets of a cluster narrower than eps (the never-observed inside of a shelf) before "
            "tracing its boundary, so that no inner boundary takes points from the outer one");
  return table;
}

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
  /// The cluster's boundary loops; with fill_pockets, pockets narrower than eps filled first.
  std::vector<Contour> boundary_loops(const CellBox& b, const std::vector<std::size_t>& members, double resolution);

  SceneConfig config_;
  std::vector<float> logodds_;
  std::vector<Eigen::Vector2i> cells_;
  GridDbscan dbscan_;
  std::vector<std::uint8_t> cluster_mask_;
};

}  // namespace memnav
