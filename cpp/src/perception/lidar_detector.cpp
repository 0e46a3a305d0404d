#include "memnav/perception/lidar_detector.hpp"

#include <algorithm>
#include <cmath>

#include "memnav/core/raster.hpp"

namespace memnav {

void LidarDetectorConfig::validate() const {
  const auto& table = settings();
  table.check(*this);
  if (!(z_min < z_max)) table.fail(&LidarDetectorConfig::z_min, *this);
  if (!(cluster_tolerance >= cell)) table.fail(&LidarDetectorConfig::cluster_tolerance, *this);
  if (!(radius_min < radius_max)) table.fail(&LidarDetectorConfig::radius_min, *this);
}

std::vector<int> LidarDetections::candidates() const {
  std::vector<int> out;
  for (std::size_t k = 0; k < clusters.size(); ++k)
    if (clusters[k].shape == ClusterShape::Circle) out.push_back(static_cast<int>(k));
  return out;
}

LidarDetector::LidarDetector(const LidarDetectorConfig& config) : config_(config) { config_.validate(); }

const LidarDetections& LidarDetector::detect(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world) {
  out_.band_points.clear();
  out_.point_cluster.clear();
  out_.clusters.clear();
  out_.dropped_non_finite = 0;
  bin_band_points(points, sensor_to_world);
  const std::vector<std::vector<std::size_t>> groups = cells_by_cluster(cluster_cells());
  // Fit each group big enough; number the kept groups 0..K-1.
  const Vec2 sensor_xy = sensor_to_world.topRightCorner<2, 1>();
  std::vector<int> label_of_cell(cells_.size(), -1);
  for (const std::vector<std::size_t>& group : groups) {
    if (static_cast<int>(group.size()) < config_.min_cluster_cells) continue;
    const int id = static_cast<int>(out_.clusters.size());
    for (const std::size_t cell : group) label_of_cell[cell] = id;
    out_.clusters.push_back(fit_cluster(group, sensor_xy));
  }
  out_.point_cluster.resize(point_cell_.size());
  for (std::size_t i = 0; i < point_cell_.size(); ++i)
    out_.point_cluster[i] = label_of_cell[point_cell_[i]];
  return out_;
}

// Band and binning. Cells are numbered in order of first hit; cells_ keeps window coords.
void LidarDetector::bin_band_points(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world) {
  const LidarDetectorConfig& c = config_;
  const Eigen::Matrix3d R = sensor_to_world.topLeftCorner<3, 3>();
  const Vec3 t = sensor_to_world.topRightCorner<3, 1>();
  const Vec2 origin = t.head<2>();
  const int half = static_cast<int>(std::ceil(c.max_range / c.cell)) + 1;
  const int side = 2 * half;
  if (cell_of_window_.size() != raster_size(side, side)) cell_of_window_.assign(raster_size(side, side), -1);
  cells_.clear();
  cell_sum_.clear();
  cell_count_.clear();
  point_cell_.clear();
  const double range2 = c.max_range * c.max_range;
  const double inv_cell = 1.0 / c.cell;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    if (!p.allFinite()) {
      ++out_.dropped_non_finite;
      continue;
    }
    const Vec3 w = R * p + t;
    if (w.z() < c.z_min || w.z() > c.z_max) continue;
    const Vec2 rel = w.head<2>() - origin;
    if (rel.squaredNorm() > range2) continue;
    const int cx = static_cast<int>(std::floor(rel.x() * inv_cell)) + half;
    const int cy = static_cast<int>(std::floor(rel.y() * inv_cell)) + half;
    if (cx < 0 || cy < 0 || cx >= side || cy >= side) continue;
    add_to_cell(cx, cy, side, w.head<2>());
    out_.band_points.push_back(static_cast<int>(i));
  }
  for (const Eigen::Vector2i& cell : cells_) cell_of_window_[raster_offset(cell.x(), cell.y(), side)] = -1;
}

inline void LidarDetector::add_to_cell(int cx, int cy, int side, const Vec2& xy) {
  int& slot = cell_of_window_[raster_offset(cx, cy, side)];
  if (slot < 0) {
    slot = static_cast<int>(cells_.size());
    cells_.emplace_back(cx, cy);
    cell_sum_.push_back(Vec2::Zero());
    cell_count_.push_back(0);
  }
  const auto cell = static_cast<std::size_t>(slot);
  cell_sum_[cell] += xy;
  ++cell_count_[cell];
  point_cell_.push_back(cell);
}

// GridDbscan wants the cells sorted by row, then column; min_pts = 1 makes it plain
// Euclidean (single-linkage) clustering.
const GridDbscanResult& LidarDetector::cluster_cells() {
  const std::size_t n_cells = cells_.size();
  cell_order_.resize(n_cells);
  for (std::size_t k = 0; k < n_cells; ++k) cell_order_[k] = k;
  std::sort(cell_order_.begin(), cell_order_.end(), [&](std::size_t a, std::size_t b) {
    const auto& A = cells_[a];
    const auto& B = cells_[b];
    return A.y() != B.y() ? A.y() < B.y() : A.x() < B.x();
  });
  std::vector<Eigen::Vector2i> sorted(n_cells);
  for (std::size_t k = 0; k < n_cells; ++k) sorted[k] = cells_[cell_order_[k]];
  const double inv_cell = 1.0 / config_.cell;
  return dbscan_.run(sorted, config_.cluster_tolerance * inv_cell, 1);
}

// The cells of each cluster (cells_ indices), in the clusters' order.
std::vector<std::vector<std::size_t>> LidarDetector::cells_by_cluster(const GridDbscanResult& db) const {
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(db.num_clusters));
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const int label = db.labels[k];
    if (label < 0) continue;
    members[static_cast<std::size_t>(label)].push_back(cell_order_[k]);
  }
  return members;
}

// A line and, for a group no longer than a person, a circle through the group's cell means.
LidarCluster LidarDetector::fit_cluster(const std::vector<std::size_t>& group, const Vec2& sensor_xy) {
  const LidarDetectorConfig& c = config_;
  cluster_points_.clear();
  LidarCluster cl;
  for (const std::size_t cell : group) {
    cluster_points_.push_back(cell_sum_[cell] / cell_count_[cell]);
    cl.points += cell_count_[cell];
  }
  cl.cells = static_cast<int>(group.size());
  cl.line = fit_line(cluster_points_);
  cl.centroid = cl.line.centroid;
  // No person is longer than a diameter; skip the circle fit for walls.
  if (cl.line.length <= 2.0 * c.radius_max + c.cluster_tolerance) {
    cl.circle = fit_circle(cluster_points_);
    const CircleFit& f = cl.circle;
    // A body is convex toward the sensor: its centre lies beyond the arc seen, where the
    // inside of a round wall would put it in front.
    const bool convex = (f.center - sensor_xy).norm() > (cl.centroid - sensor_xy).norm();
    if (f.valid && convex && f.radius >= c.radius_min && f.radius <= c.radius_max && f.rms <= c.circle_rms_max &&
        cl.line.rms >= c.line_ratio * f.rms)
      cl.shape = ClusterShape::Circle;
  }
  if (cl.shape != ClusterShape::Circle && cl.line.rms <= c.line_rms_max) cl.shape = ClusterShape::Line;
  return cl;
}

}  // namespace memnav
