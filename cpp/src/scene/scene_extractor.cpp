#include "memnav/scene/scene_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "memnav/core/random.hpp"
#include "memnav/scene/grid_dbscan.hpp"
#include "memnav/core/point_sets.hpp"
#include "memnav/scene/resample.hpp"

namespace memnav {

namespace {

// Contour points of one set, with the length of the segments whose both ends belong to it.
struct SetBuilder {
  std::vector<Vec2> points;
  double length = 0.0;
};

}  // namespace

SceneExtractor::SceneExtractor(const SceneConfig& config) : config_(config) { config_.validate(); }

Scene SceneExtractor::extract(const OccupancyGrid& grid, const Vec2& robot_xy, const Tracks& tracks) {
  if (!robot_xy.allFinite()) throw std::invalid_argument("extract: robot position is not finite");
  Scene scene;
  const double res = grid.resolution();
  const Eigen::Vector2i centre = grid.cell_of(robot_xy);
  const int reach = static_cast<int>(std::ceil(config_.r_proc / res)) + 1;
  const CellBox box{centre.x() - reach, centre.y() - reach, centre.x() + reach, centre.y() + reach};
  const int w = box.width();
  const int h = box.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;

  // 1. Occupied cells whose centre lies within r_proc of the robot, in window
  // coordinates, sorted by row then column as the clustering wants them.
  logodds_.resize(n);
  grid.read_region(box, logodds_.data(), static_cast<float>(grid.config().l_init));
  const float thr = static_cast<float>(grid.config().l_thr);
  const double r2 = config_.r_proc * config_.r_proc;
  cells_.clear();
  for (int y = 0; y < h; ++y) {
    const double dy = (box.y_min + y + 0.5) * res - robot_xy.y();
    const float* row = &logodds_[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      if (row[x] <= thr) continue;
      const double dx = (box.x_min + x + 0.5) * res - robot_xy.x();
      if (dx * dx + dy * dy <= r2) cells_.emplace_back(x, y);
    }
  }
  scene.stats.occupied_cells = cells_.size();

  // 2. DBSCAN; eps in cells is at least one cell so 4-neighbours always connect.
  const GridDbscanResult& clusters = dbscan_.run(cells_, std::max(1.0, config_.eps / res), config_.min_pts);
  scene.stats.clusters = static_cast<std::size_t>(clusters.num_clusters);
  std::vector<CellBox> bounds(static_cast<std::size_t>(clusters.num_clusters),
                              CellBox{INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN});
  std::vector<std::vector<int>> members(static_cast<std::size_t>(clusters.num_clusters));
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const int label = clusters.labels[i];
    if (label == GridDbscanResult::kNoise) {
      ++scene.stats.noise_cells;
      continue;
    }
    CellBox& b = bounds[static_cast<std::size_t>(label)];
    b.x_min = std::min(b.x_min, cells_[i].x());
    b.y_min = std::min(b.y_min, cells_[i].y());
    b.x_max = std::max(b.x_max, cells_[i].x());
    b.y_max = std::max(b.y_max, cells_[i].y());
    members[static_cast<std::size_t>(label)].push_back(static_cast<int>(i));
  }

  for (int label = 0; label < clusters.num_clusters; ++label) {
    // 3. Boundary loops of this cluster alone, on its bounding box.
    const CellBox& b = bounds[static_cast<std::size_t>(label)];
    const int bw = b.width();
    const int bh = b.height();
    cluster_mask_.assign(static_cast<std::size_t>(bw) * bh, 0);
    for (const int i : members[static_cast<std::size_t>(label)]) {
      cluster_mask_[static_cast<std::size_t>(cells_[i].y() - b.y_min) * bw + (cells_[i].x() - b.x_min)] = 1;
    }
    const std::vector<Contour> loops = marching_squares(cluster_mask_.data(), bw, bh);

    // 4. Dynamic split: each contour point goes to the environment set of its cluster or
    // to the dynamic set of its nearest track within r_dyn.
    SetBuilder environment;
    std::map<int, SetBuilder> dynamic;  // by track index, for a deterministic order
    const double r_dyn2 = config_.r_dyn * config_.r_dyn;
    for (const Contour& loop : loops) {
      Contour world(loop.size());
      std::vector<int> owner(loop.size(), -1);  // -1 environment, else track index
      for (std::size_t k = 0; k < loop.size(); ++k) {
        world[k] = Vec2((box.x_min + b.x_min + loop[k].x() + 0.5) * res,
                        (box.y_min + b.y_min + loop[k].y() + 0.5) * res);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < tracks.size(); ++t) {
          const double d2 = (world[k] - tracks[t].position).squaredNorm();
          if (d2 <= r_dyn2 && d2 < best) {
            best = d2;
            owner[k] = static_cast<int>(t);
          }
        }
        SetBuilder& set = owner[k] < 0 ? environment : dynamic[owner[k]];
        set.points.push_back(world[k]);
      }
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const std::size_t next = (k + 1) % loop.size();
        if (owner[k] != owner[next]) continue;
        SetBuilder& set = owner[k] < 0 ? environment : dynamic[owner[k]];
        set.length += (world[next] - world[k]).norm();
      }
      scene.contours.push_back(std::move(world));
      scene.contour_cluster.push_back(label);
    }
    scene.stats.contours += loops.size();

    // 5. Drop small sets, resample the rest to n_s with a seed tied to their content, so
    // an unchanged cluster gives the same points cycle after cycle.
    // No coincident points need removing first: marching squares gives one vertex per
    // crossed cell edge, and the loops of one cluster never share an edge.
    auto finish = [&](const SetBuilder& builder, int track_id, std::vector<ObstacleSet>& out) {
      if (builder.points.size() < static_cast<std::size_t>(config_.n_min)) {
        ++scene.stats.dropped_sets;
        return;
      }
      ObstacleSet set;
      set.boundary.resize(static_cast<Eigen::Index>(builder.points.size()), 2);
      for (std::size_t k = 0; k < builder.points.size(); ++k) {
        set.boundary.row(static_cast<Eigen::Index>(k)) = builder.points[k];
      }
      set.cluster = label;
      set.track_id = track_id;
      set.boundary_length = builder.length;
      set.boundary_hash = hash_points(set.boundary);
      set.points = resample_points(set.boundary, config_.n_s, config_.jitter_sigma,
                                   hash_mix(config_.seed, set.boundary_hash));
      out.push_back(std::move(set));
    };
    if (!environment.points.empty()) finish(environment, -1, scene.environment);
    for (auto& entry : dynamic) finish(entry.second, tracks[static_cast<std::size_t>(entry.first)].id, scene.dynamic);
  }
  return scene;
}

}  // namespace memnav
