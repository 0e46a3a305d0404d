#include "memnav/perception/lidar_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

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

LidarDetector::LidarDetector(const LidarDetectorConfig& config, double person_speed_max)
    : config_(config), person_speed_max_(person_speed_max) {
  config_.validate();
  if (!(person_speed_max > 0.0 && std::isfinite(person_speed_max))) {
    throw std::invalid_argument("LidarDetector: person_speed_max must be finite and > 0 [m/s]");
  }
}

const LidarDetections& LidarDetector::detect(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                            const Eigen::VectorXd& lags) {
  if (lags.size() != 0 && (lags.size() != points.rows() || !lags.allFinite() || (lags.array() < 0.0).any())) {
    throw std::invalid_argument("LidarDetector::detect: lags must be empty or one finite lag >= 0 [s] per point (" +
                                std::to_string(lags.size()) + " for " + std::to_string(points.rows()) + " points)");
  }
  out_.band_points.clear();
  out_.point_cluster.clear();
  out_.clusters.clear();
  out_.dropped_non_finite = 0;
  bin_band_points(points, sensor_to_world, lags);
  const std::vector<std::vector<std::size_t>> groups = paired_legs(cells_by_cluster(cluster_cells()));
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
void LidarDetector::bin_band_points(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                    const Eigen::VectorXd& lags) {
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
  cell_lag_min_.clear();
  cell_lag_max_.clear();
  band_xy_.clear();
  band_lag_.clear();
  point_cell_.clear();
  half_sweep_ = lags.size() > 0 ? 0.5 * lags.maxCoeff() : 0.0;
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
    add_to_cell(cx, cy, side, w.head<2>(), lags.size() > 0 ? lags[i] : 0.0);
    out_.band_points.push_back(static_cast<int>(i));
  }
  for (const Eigen::Vector2i& cell : cells_) cell_of_window_[raster_offset(cell.x(), cell.y(), side)] = -1;
}

inline void LidarDetector::add_to_cell(int cx, int cy, int side, const Vec2& xy, double lag) {
  int& slot = cell_of_window_[raster_offset(cx, cy, side)];
  if (slot < 0) {
    slot = static_cast<int>(cells_.size());
    cells_.emplace_back(cx, cy);
    cell_sum_.push_back(Vec2::Zero());
    cell_count_.push_back(0);
    cell_lag_min_.push_back(lag);
    cell_lag_max_.push_back(lag);
  }
  const auto cell = static_cast<std::size_t>(slot);
  cell_sum_[cell] += xy;
  ++cell_count_[cell];
  cell_lag_min_[cell] = std::min(cell_lag_min_[cell], lag);
  cell_lag_max_[cell] = std::max(cell_lag_max_[cell], lag);
  point_cell_.push_back(cell);
  if (half_sweep_ > 0.0) band_xy_.push_back(xy), band_lag_.push_back(lag);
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

// A leg seen alone is a group of its own whenever the other leg stands farther than the
// clustering distance from it: each group no wider than a leg joins its nearest such
// neighbour within leg_gap_max, nearest pairs first, into one group that fit_cluster then
// tries as a leg pair.
std::vector<std::vector<std::size_t>> LidarDetector::paired_legs(std::vector<std::vector<std::size_t>> groups) const {
  if (config_.leg_gap_max <= 0.0) return groups;
  std::vector<std::size_t> legs;
  std::vector<Vec2> centre;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<Vec2> means;
    for (const std::size_t cell : groups[g]) means.push_back(cell_sum_[cell] / cell_count_[cell]);
    const LineFit extent = fit_line(means);
    if (extent.length > config_.leg_width_max) continue;
    legs.push_back(g);
    centre.push_back(extent.centroid);
  }
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < legs.size(); ++a) {
    for (std::size_t b = a + 1; b < legs.size(); ++b) {
      const double d = (centre[a] - centre[b]).norm();
      if (d <= config_.leg_gap_max) pairs.emplace_back(d, a, b);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> taken(legs.size(), 0);
  for (const auto& [d, a, b] : pairs) {
    if (taken[a] || taken[b]) continue;
    taken[a] = taken[b] = 1;
    std::vector<std::size_t>& into = groups[legs[a]];
    std::vector<std::size_t>& from = groups[legs[b]];
    into.insert(into.end(), from.begin(), from.end());
    from.clear();
  }
  groups.erase(std::remove_if(groups.begin(), groups.end(), [](const auto& g) { return g.empty(); }), groups.end());
  return groups;
}

namespace {

constexpr double kLegDepth = 0.06;  // a leg's centre lies about its radius behind its arc [m]
constexpr double kWallPieceRms = 0.01;  // [m] cells of a wall's pieces lie this near one line
// The velocity search across the seam: a (2 kSeamGridHalf + 1)^2 grid over the walking
// speeds, then kSeamRounds - 1 finer ones around the best, each kSeamGridHalf times finer.
constexpr int kSeamGridHalf = 4;
constexpr int kSeamRounds = 3;

// The points nearest `sensor` at each bearing, in bins one `cell` wide at the group's range:
// a torso's front arc without the legs seen below it, behind that arc.
std::vector<Vec2> front_surface(const std::vector<Vec2>& points, const Vec2& sensor, double cell) {
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  const double bin = cell / std::max((mean - sensor).norm(), cell);
  std::vector<std::pair<long, std::size_t>> nearest;  // (bin, point), one per bin
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 d = points[i] - sensor;
    const long b = std::lround(std::atan2(d.y(), d.x()) / bin);
    auto it = std::find_if(nearest.begin(), nearest.end(), [b](const auto& e) { return e.first == b; });
    if (it == nearest.end()) {
      nearest.emplace_back(b, i);
    } else if (d.squaredNorm() < (points[it->second] - sensor).squaredNorm()) {
      it->second = i;
    }
  }
  std::vector<Vec2> out;
  for (const auto& e : nearest) out.push_back(points[e.second]);
  return out;
}

}  // namespace

bool LidarDetector::person_circle(const CircleFit& f, const LineFit& line, const Vec2& sensor_xy) const {
  const LidarDetectorConfig& c = config_;
  if (!f.valid || f.radius < c.radius_min || f.radius > c.radius_max || f.rms > c.circle_rms_max) return false;
  // A body is convex toward the sensor: its centre lies beyond the arc seen, where the
  // inside of a round wall would put it in front.
  const bool convex = (f.center - sensor_xy).norm() > (line.centroid - sensor_xy).norm();
  return convex && line.rms >= std::max(c.line_ratio * f.rms, c.arc_line_rms_min);
}

bool LidarDetector::leg_pair(const std::vector<std::size_t>& group, const Vec2& sensor_xy, CircleFit& out) const {
  // 8-connected parts of the group's cells, by repeated relabelling (groups are small).
  std::vector<int> part(group.size());
  for (std::size_t i = 0; i < group.size(); ++i) part[i] = static_cast<int>(i);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < group.size(); ++i) {
      for (std::size_t j = i + 1; j < group.size(); ++j) {
        const Eigen::Vector2i d = cells_[group[i]] - cells_[group[j]];
        if (std::abs(d.x()) > 1 || std::abs(d.y()) > 1 || part[i] == part[j]) continue;
        part[i] = part[j] = std::min(part[i], part[j]);
        changed = true;
      }
    }
  }
  std::vector<int> labels(part);
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  if (labels.size() != 2) return false;
  Vec2 leg[2];
  for (int k = 0; k < 2; ++k) {
    std::vector<Vec2> arc;
    for (std::size_t i = 0; i < group.size(); ++i) {
      if (part[i] == labels[static_cast<std::size_t>(k)]) arc.push_back(cell_sum_[group[i]] / cell_count_[group[i]]);
    }
    if (static_cast<int>(arc.size()) < config_.leg_cells_min) return false;
    const LineFit extent = fit_line(arc);
    if (extent.length > config_.leg_width_max) return false;
    leg[k] = extent.centroid + kLegDepth * (extent.centroid - sensor_xy).normalized();
  }
  if ((leg[0] - leg[1]).norm() > config_.leg_gap_max || continues_a_line(group)) return false;
  out.valid = true;
  out.center = 0.5 * (leg[0] + leg[1]);
  out.radius = config_.leg_pair_radius;
  out.rms = 0.0;
  return true;
}

bool LidarDetector::continues_a_line(const std::vector<std::size_t>& group) const {
  std::vector<Vec2> pts;
  for (const std::size_t c : group) pts.push_back(cell_sum_[c] / cell_count_[c]);
  const LineFit line = fit_line(pts);
  // Two legs are two arcs: their cells lie off any one line by more than a wall's do.
  if (line.rms > kWallPieceRms) return false;
  const Vec2 normal(-line.direction.y(), line.direction.x());
  const double half = 0.5 * line.length;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    if (std::find(group.begin(), group.end(), c) != group.end()) continue;
    const Vec2 d = cell_sum_[c] / cell_count_[c] - line.centroid;
    const double along = std::abs(d.dot(line.direction));
    if (std::abs(d.dot(normal)) < config_.cell && along > half && along < half + config_.leg_gap_max) return true;
  }
  return false;
}

// A person that fits no circle as a whole, seen on its legs: the circle of the group's front
// surface, or the one between its two legs. False (and `circle` untouched) otherwise.
bool LidarDetector::refit_on_legs(const std::vector<std::size_t>& group, const Vec2& sensor_xy, CircleFit& circle) const {
  const std::vector<Vec2> front = front_surface(cluster_points_, sensor_xy, config_.cell);
  if (front.size() < cluster_points_.size()) {
    const CircleFit f = fit_circle(front);
    if (person_circle(f, fit_line(front), sensor_xy)) {
      circle = f;
      return true;
    }
  }
  CircleFit pair;
  if (!leg_pair(group, sensor_xy, pair)) return false;
  circle = pair;
  return true;
}

bool LidarDetector::across_seam(const std::vector<std::size_t>& group) const {
  if (half_sweep_ <= 0.0) return false;
  double earliest = 0.0, latest = std::numeric_limits<double>::infinity();
  for (const std::size_t cell : group) {
    earliest = std::max(earliest, cell_lag_max_[cell]);
    latest = std::min(latest, cell_lag_min_[cell]);
  }
  return earliest - latest > half_sweep_;
}

bool LidarDetector::refit_across_seam(const std::vector<std::size_t>& group, const Vec2& sensor_xy,
                                      CircleFit& circle) {
  if (!across_seam(group)) return false;
  in_group_.assign(cells_.size(), 0);
  for (const std::size_t cell : group) in_group_[cell] = 1;
  seam_xy_.clear();
  seam_lag_.clear();
  for (std::size_t i = 0; i < point_cell_.size(); ++i) {
    if (in_group_[point_cell_[i]]) seam_xy_.push_back(band_xy_[i]), seam_lag_.push_back(band_lag_[i]);
  }
  // The group's front surface with every return moved on by `velocity` for its lag.
  std::vector<Vec2> moved(seam_xy_.size());
  const auto front_at = [&](const Vec2& velocity) {
    for (std::size_t i = 0; i < moved.size(); ++i) moved[i] = seam_xy_[i] + seam_lag_[i] * velocity;
    return front_surface(moved, sensor_xy, config_.cell);
  };
  const auto misfit = [&](const Vec2& velocity) {
    const CircleFit f = fit_circle(front_at(velocity));
    return f.valid ? f.rms : std::numeric_limits<double>::infinity();
  };
  // Coarse to fine over the velocities a person can walk at: the one whose moved returns
  // fit a circle best brings the sweep's two halves together.
  Vec2 best = Vec2::Zero();
  double best_misfit = misfit(best);
  double step = person_speed_max_ / kSeamGridHalf;
  for (int round = 0; round < kSeamRounds; ++round, step /= kSeamGridHalf) {
    const Vec2 centre = best;
    for (int i = -kSeamGridHalf; i <= kSeamGridHalf; ++i) {
      for (int j = -kSeamGridHalf; j <= kSeamGridHalf; ++j) {
        const Vec2 velocity = centre + step * Vec2(i, j);
        if (velocity.norm() > person_speed_max_) continue;
        const double m = misfit(velocity);
        if (m < best_misfit) best_misfit = m, best = velocity;
      }
    }
  }
  const std::vector<Vec2> front = front_at(best);
  const CircleFit f = fit_circle(front);
  if (!person_circle(f, fit_line(front), sensor_xy)) return false;
  circle = f;
  return true;
}

// A line and, for a group no longer than a person, a circle through the group's cell
// means (or, with leg_gap_max > 0, of the group's front surface or between its legs; or,
// for a group across a swept scan's seam, of its returns moved to the stamp).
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
    if (person_circle(cl.circle, cl.line, sensor_xy)) {
      cl.shape = ClusterShape::Circle;
    } else if (c.leg_gap_max > 0.0 && refit_on_legs(group, sensor_xy, cl.circle)) {
      cl.shape = ClusterShape::Circle;
    } else if (refit_across_seam(group, sensor_xy, cl.circle)) {
      cl.shape = ClusterShape::Circle;
    }
  }
  if (cl.shape != ClusterShape::Circle && cl.line.rms <= c.line_rms_max) cl.shape = ClusterShape::Line;
  return cl;
}

}  // namespace memnav
