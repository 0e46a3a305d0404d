#pragma once
// The LiDAR branch of the people perception (paper Sec. III-B): keep the points in a
// height band (no floor, nothing well above the robot), project them to the floor plane,
// group them by Euclidean clustering and fit each group with a line and a circle.
// Circle-like groups of a person's size are the geometric candidates p_geo; line-like and
// other groups are static structure.
//
// Clustering runs on the band points binned into `cell`-sized floor cells (the mean of the
// points in each cell; rings hitting one surface collapse into one cell), with two cells
// in one cluster when a chain of cells at most `cluster_tolerance` apart joins them. That
// is PCL's EuclideanClusterExtraction over the cell means, up to the binning (tested
// against it), at a fraction of its cost: a 32k-point scan must leave time for the rest.

#include <vector>

#include "memnav/core/types.hpp"
#include "memnav/perception/shape_fit.hpp"
#include "memnav/scene/grid_dbscan.hpp"

namespace memnav {

struct LidarDetectorConfig {
  double z_min = 0.15;              ///< band bottom, above the floor (world z) [m]
  double z_max = 1.2;               ///< band top [m]
  double max_range = 12.0;          ///< farther points (horizontal distance to the sensor) are ignored [m]
  double cell = 0.05;               ///< floor binning [m]
  double cluster_tolerance = 0.2;   ///< Euclidean clustering distance [m]
  int min_cluster_cells = 3;        ///< smaller groups are noise
  double radius_min = 0.1;          ///< smallest circle that can be a person [m]
  double radius_max = 0.6;          ///< largest [m]
  double circle_rms_max = 0.04;     ///< a circle fits no worse than this [m]
  double line_ratio = 2.0;          ///< and the line's residual is at least this many times the circle's
  double line_rms_max = 0.04;       ///< a line-like group fits a line this well [m]
  void validate() const;
};

enum class ClusterShape { Circle, Line, Other };

struct LidarCluster {
  ClusterShape shape = ClusterShape::Other;
  LineFit line;
  CircleFit circle;          ///< fitted only to groups no longer than a person can be
  Vec2 centroid = Vec2::Zero();  ///< world xy [m]
  int cells = 0;
  int points = 0;            ///< band points in the group
};

struct LidarDetections {
  std::vector<int> band_points;   ///< indices of the input points inside the band and range
  std::vector<int> point_cluster; ///< per band point: its cluster, or -1 (noise)
  std::vector<LidarCluster> clusters;
  int dropped_non_finite = 0;
  /// Indices of the circle-like clusters: the geometric candidates.
  std::vector<int> candidates() const;
};

class LidarDetector {
 public:
  explicit LidarDetector(const LidarDetectorConfig& config = LidarDetectorConfig{});
  const LidarDetectorConfig& config() const { return config_; }

  /// `points` in the sensor frame [m]; `sensor_to_world` the sensor's pose (4 x 4).
  const LidarDetections& detect(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world);
  const LidarDetections& last() const { return out_; }

 private:
  void bin_band_points(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world);
  /// Adds a band point at `xy` to the window cell (cx, cy), numbering the cell on its first point.
  void add_to_cell(int cx, int cy, int side, const Vec2& xy);
  const GridDbscanResult& cluster_cells();
  std::vector<std::vector<int>> cells_by_cluster(const GridDbscanResult& db) const;
  LidarCluster fit_cluster(const std::vector<int>& group, const Vec2& sensor_xy);

  LidarDetectorConfig config_;
  LidarDetections out_;
  GridDbscan dbscan_;
  // Work buffers kept between scans.
  std::vector<int> cell_of_window_, point_cell_, cell_order_;
  std::vector<Eigen::Vector2i> cells_;
  std::vector<Vec2> cell_sum_, cluster_points_;
  std::vector<int> cell_count_;
};

}  // namespace memnav
