#pragma once
// The LiDAR branch of the people perception (paper Sec. III-B): keep the points in a
// height band (no floor, nothing well above the robot), project them to the floor plane,
// group them by Euclidean clustering and fit each group with a line and a circle.
// Circle-like groups of a person's size are the geometric candidates p_geo; line-like and
// other groups are static structure. A walking person is not one clean arc to a 3-D LiDAR:
// below the hips it sees two legs, behind the torso's front arc or, near the robot where
// the rings pass under the torso, alone. With leg_gap_max > 0 (the default), a group that fits no circle
// as a whole is tried again by its front surface (the cells nearest the sensor at each
// bearing), then as a leg pair: two small separate arcs at most leg_gap_max apart, in one
// group or in two.
//
// A swept scan (each point with its lag behind the scan's stamp, de-skewed for the
// sensor's motion) still shows a moving person where they were at each point's instant. A
// person walking through the sweep's seam is seen half at its start and half a period
// later, 0.16 m apart at 1.6 m/s, and the two half arcs fit no circle. A group whose lags
// span more than half the sweep and that fits no person as a whole is fitted again with
// every return moved on by a velocity times its lag: the walking velocity (up to
// person_speed_max) whose moved front surface fits a circle best, found coarse to fine,
// puts the person where they are at the stamp. Once the person is tracked,
// PeoplePerception moves their returns along the track first, and the halves fit as one.
//
// Clustering runs on the band points binned into `cell`-sized floor cells (the mean of the
// points in each cell; rings hitting one surface collapse into one cell), with two cells
// in one cluster when a chain of cells at most `cluster_tolerance` apart joins them. That
// is PCL's EuclideanClusterExtraction over the cell means, up to the binning (tested
// against it), at a fraction of its cost: a 32k-point scan must leave time for the rest.

#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"
#include "memnav/perception/shape_fit.hpp"
#include "memnav/scene/grid_dbscan.hpp"

namespace memnav {

struct LidarDetectorConfig {
  double z_min = 0.15;
  double z_max = 1.2;
  double max_range = 12.0;
  double cell = 0.05;
  double cluster_tolerance = 0.2;
  int min_cluster_cells = 3;
  double radius_min = 0.1;
  double radius_max = 0.6;
  double circle_rms_max = 0.04;
  double line_ratio = 2.0;
  double arc_line_rms_min = 0.005;
  double line_rms_max = 0.04;
  double leg_width_max = 0.3;
  double leg_gap_max = 0.8;
  double leg_pair_radius = 0.3;
  int leg_cells_min = 2;
  static const Settings<LidarDetectorConfig>& settings();
  void validate() const;
};

inline const Settings<LidarDetectorConfig>& LidarDetectorConfig::settings() {
  static const auto table = Settings<LidarDetectorConfig>("perception", "LidarDetectorConfig")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, z_min), "m", Range().ge(-5.0).le(10.0),
            "height band bottom above the floor: removes the floor", "< perception.z_max")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, z_max), "m", Range().ge(-5.0).le(10.0),
            "height band top: removes structure above the robot")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, max_range), "m", Range().gt(0.0).le(100.0),
            "points farther from the sensor are not searched for people")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, cell), "m", Range().ge(0.01).le(0.5),
            "floor binning of the band points before clustering")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, cluster_tolerance), "m", Range().gt(0.0).le(2.0),
            "Euclidean clustering distance", ">= perception.cell")
      .integer(MEMNAV_MEMBER(LidarDetectorConfig, min_cluster_cells), "", Range().ge(1).le(10000), "smaller groups are noise")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, radius_min), "m", Range().gt(0.0).le(3.0),
            "smallest circle that can be a person", "< perception.radius_max")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, radius_max), "m", Range().gt(0.0).le(3.0), "largest circle that can be a person")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, circle_rms_max), "m", Range().gt(0.0).le(1.0),
            "a person's circle fits its points at least this well")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, line_ratio), "", Range().ge(1.0).le(100.0),
            "and a line fits them at least this many times worse")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, arc_line_rms_min), "m", Range().ge(0.0).le(1.0),
            "and at least this badly: a person's arc bends away from any straight line, where a piece of wall "
            "seen at a grazing angle (three or four cells, which fit a circle exactly) does not")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, line_rms_max), "m", Range().gt(0.0).le(1.0),
            "a group fitting a line this well is a wall")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, leg_width_max), "m", Range().gt(0.0).le(2.0),
            "widest arc that can be one leg")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, leg_gap_max), "m", Range().ge(0.0).le(3.0),
            "two leg arcs at most this far apart (centre to centre) are one person: a stride's reach between a "
            "walker's knees; 0: people are single arcs, and groups that fit no circle are not tried again")
      .real(MEMNAV_MEMBER(LidarDetectorConfig, leg_pair_radius), "m", Range().gt(0.0).le(3.0),
            "radius of a person seen as a leg pair: the torso above the legs is wider than they are")
      .integer(MEMNAV_MEMBER(LidarDetectorConfig, leg_cells_min), "", Range().ge(1).le(100),
            "a leg of a leg pair covers at least this many floor cells: a 0.14 m leg spans two 5 cm cells out to "
            "the search range, where single cells along a wall seen at a grazing angle made pairs");
  return table;
}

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
  /// `person_speed_max` [m/s]: the fastest a person walks (the tracker's max_speed), which
  /// bounds the velocity search across a sweep's seam. Throws std::invalid_argument for a
  /// bad config or a speed that is not finite and positive.
  explicit LidarDetector(const LidarDetectorConfig& config = LidarDetectorConfig{}, double person_speed_max = 2.5);
  const LidarDetectorConfig& config() const { return config_; }

  /// `points` in the sensor frame [m]; `sensor_to_world` the sensor's pose (4 x 4);
  /// `lags`: per point, how long before the scan's stamp it was taken [s] (a de-skewed
  /// sweep), or empty for a scan taken at one instant. Throws std::invalid_argument when
  /// `lags` is neither empty nor one finite, non-negative value per point.
  const LidarDetections& detect(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                const Eigen::VectorXd& lags = Eigen::VectorXd());
  const LidarDetections& last() const { return out_; }

 private:
  void bin_band_points(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world, const Eigen::VectorXd& lags);
  /// Adds a band point at `xy` taken `lag` [s] before the stamp to the window cell (cx, cy),
  /// numbering the cell on its first point.
  void add_to_cell(int cx, int cy, int side, const Vec2& xy, double lag);
  const GridDbscanResult& cluster_cells();
  std::vector<std::vector<std::size_t>> cells_by_cluster(const GridDbscanResult& db) const;
  std::vector<std::vector<std::size_t>> paired_legs(std::vector<std::vector<std::size_t>> groups) const;
  LidarCluster fit_cluster(const std::vector<std::size_t>& group, const Vec2& sensor_xy);
  /// Whether `f` is a person's circle seen from `sensor_xy`; `line` is the line fit of the
  /// same points.
  bool person_circle(const CircleFit& f, const LineFit& line, const Vec2& sensor_xy) const;
  /// A person seen as two legs: the group's cells in exactly two 8-connected parts, each
  /// of at least leg_cells_min cells and no wider than a leg, at most leg_gap_max apart,
  /// and no piece of a wall (continues_a_line); the circle between them.
  bool leg_pair(const std::vector<std::size_t>& group, const Vec2& sensor_xy, CircleFit& out) const;
  /// Whether the group's cells lie on one straight line that other cells of the scan
  /// continue beyond its ends, within leg_gap_max: a wall seen in pieces, not two legs.
  bool continues_a_line(const std::vector<std::size_t>& group) const;
  /// The front-surface circle, or else the leg pair's, of a group whose points are in
  /// cluster_points_; false when neither is a person.
  bool refit_on_legs(const std::vector<std::size_t>& group, const Vec2& sensor_xy, CircleFit& circle) const;
  /// Whether the group's points' lags span more than half the sweep: it lies across the seam.
  bool across_seam(const std::vector<std::size_t>& group) const;
  /// The circle of a group across the seam with its returns moved to the stamp (see the
  /// file comment); false when the group is not across it or is no person even so.
  bool refit_across_seam(const std::vector<std::size_t>& group, const Vec2& sensor_xy, CircleFit& circle);

  LidarDetectorConfig config_;
  double person_speed_max_;
  LidarDetections out_;
  GridDbscan dbscan_;
  // Work buffers kept between scans.
  std::vector<int> cell_of_window_;  // per window cell: its index in cells_, -1 none
  std::vector<std::size_t> point_cell_, cell_order_;
  std::vector<Eigen::Vector2i> cells_;
  std::vector<Vec2> cell_sum_, cluster_points_;
  std::vector<int> cell_count_;
  // With lags: half the scan's longest lag [s]; per cell its shortest and longest; per band
  // point (as point_cell_) its world xy and lag; and the seam search's buffers.
  double half_sweep_ = 0.0;
  std::vector<double> cell_lag_min_, cell_lag_max_, band_lag_, seam_lag_;
  std::vector<Vec2> band_xy_, seam_xy_;
  std::vector<char> in_group_;
};

}  // namespace memnav
