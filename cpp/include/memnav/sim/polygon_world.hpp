#pragma once
// The static ground truth of a simulated world: polygon footprints extruded between their
// z_min and z_max (walls, furniture, a table by its top outline), with a uniform grid of
// their edges so that rays and clearance queries touch only nearby geometry.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "memnav/core/raster.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

/// One obstacle: a simple polygon (world xy [m], either orientation, not closed by a
/// repeated point) extruded over [z_min, z_max] [m].
struct Prism {
  std::vector<Vec2> ring;
  double z_min = 0.0;
  double z_max = 1.0;
};

struct Edge {
  Vec2 a, b;
  int prism = -1;
};

class PolygonWorld {
 public:
  /// `cell` is the edge-grid spacing [m]. Throws std::invalid_argument for a prism with
  /// fewer than three points, z_max < z_min (equal: a flat top) or non-finite coordinates.
  explicit PolygonWorld(std::vector<Prism> prisms, double cell = 0.5);

  const std::vector<Prism>& prisms() const { return prisms_; }
  const std::vector<Edge>& edges() const { return edges_; }

  /// Signed distance [m] from p to the nearest prism that overlaps the height band
  /// [z_lo, z_hi]: negative inside one. Searches within `max_distance` and returns it when
  /// nothing is nearer.
  double clearance(const Vec2& p, double z_lo, double z_hi, double max_distance) const;

  /// Calls visit(edge_index, t) for every edge crossed by the segment origin + t dir,
  /// t in [0, t_max] (dir a unit vector), in increasing t, each crossing once; visit
  /// returns false to stop the walk.
  template <class Visit>
  void trace(const Vec2& origin, const Vec2& dir, double t_max, Visit&& visit) const;

 private:
  bool inside(std::size_t prism, const Vec2& p) const;
  /// The index of the grid cell (ix, iy), which is in the grid.
  std::size_t cell_index(int ix, int iy) const { return raster_offset(ix, iy, nx_); }

  std::vector<Prism> prisms_;
  std::vector<Edge> edges_;
  std::vector<Eigen::AlignedBox2d> boxes_;
  double cell_;
  Vec2 origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> cell_start_;  // CSR: edges of cell k are cell_edges_[cell_start_[k] .. cell_start_[k+1])
  std::vector<int> cell_edges_;
};

/// Ray parameter t where origin + t dir crosses segment [a, b], or a negative value.
double segment_crossing(const Vec2& origin, const Vec2& dir, const Vec2& a, const Vec2& b);

template <class Visit>
void PolygonWorld::trace(const Vec2& origin, const Vec2& dir, double t_max, Visit&& visit) const {
  // Amanatides-Woo walk over the edge grid. Crossings are reported in the cell that holds
  // the crossing point, so sorting within each cell orders them globally and an edge
  // stored in several cells is reported once.
  const Vec2 start = (origin - origin_) / cell_;
  int ix = static_cast<int>(std::floor(start.x()));
  int iy = static_cast<int>(std::floor(start.y()));
  const int step_x = dir.x() >= 0.0 ? 1 : -1;
  const int step_y = dir.y() >= 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_x = dir.x() != 0.0 ? cell_ / std::abs(dir.x()) : inf;
  const double dt_y = dir.y() != 0.0 ? cell_ / std::abs(dir.y()) : inf;
  double next_x = dir.x() != 0.0 ? ((ix + (step_x > 0 ? 1 : 0)) * cell_ + origin_.x() - origin.x()) / dir.x() : inf;
  double next_y = dir.y() != 0.0 ? ((iy + (step_y > 0 ? 1 : 0)) * cell_ + origin_.y() - origin.y()) / dir.y() : inf;
  thread_local std::vector<std::pair<double, int>> scratch_;
  double t_in = 0.0;
  while (t_in <= t_max) {
    const double t_out = std::min({next_x, next_y, t_max});
    if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) {
      scratch_.clear();
      const std::size_t k = cell_index(ix, iy);
      for (std::size_t e = cell_start_[k]; e < cell_start_[k + 1]; ++e) {
        const int edge = cell_edges_[e];
        const Edge& segment = edges_[static_cast<std::size_t>(edge)];
        const double t = segment_crossing(origin, dir, segment.a, segment.b);
        if (t >= t_in && t < t_out) scratch_.emplace_back(t, edge);
      }
      std::sort(scratch_.begin(), scratch_.end());
      for (const auto& [t, edge] : scratch_) {
        if (!visit(edge, t)) return;
      }
    } else if ((ix < 0 && step_x < 0) || (iy < 0 && step_y < 0) || (ix >= nx_ && step_x > 0) ||
               (iy >= ny_ && step_y > 0)) {
      return;  // outside the grid and moving away from it
    }
    if (t_out >= t_max) return;
    t_in = t_out;
    if (next_x < next_y) {
      ix += step_x;
      next_x += dt_x;
    } else {
      iy += step_y;
      next_y += dt_y;
    }
  }
}

}  // namespace memnav
