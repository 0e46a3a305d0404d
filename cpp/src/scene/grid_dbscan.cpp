#include "memnav/scene/grid_dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "memnav/core/raster.hpp"

namespace memnav {

namespace {

// The entry of `v` for `id`. The union-find ids are positions in core_cells_, ints because
// core_span and nearest_core_cell work them out in signed arithmetic; they are never negative.
int& at_id(std::vector<int>& v, int id) { return v[static_cast<std::size_t>(id)]; }

int find_root(std::vector<int>& parent, int a) {
  while (at_id(parent, a) != a) {
    at_id(parent, a) = at_id(parent, at_id(parent, a));
    a = at_id(parent, a);
  }
  return a;
}

void unite(std::vector<int>& parent, int a, int b) {
  // Cheap exit for the common case of two cells already hanging off the same node.
  if (at_id(parent, a) == at_id(parent, b)) return;
  a = find_root(parent, a);
  b = find_root(parent, b);
  // The smaller id becomes the root, so a set's root is its first member.
  if (a != b) at_id(parent, std::max(a, b)) = std::min(a, b);
}

}  // namespace

// The cells' bounding box, over which the dense state is laid out row-major and each row
// of prefix counts has one column more.
struct GridDbscan::Window {
  int x_min = 0, x_max = 0, y_min = 0, width = 0, height = 0;

  int prefix_width() const { return width + 1; }
  // The window row of y, which is at or above y_min.
  std::size_t row(int y) const { return static_cast<std::size_t>(y - y_min); }
  std::size_t at(int x, int y) const { return raster_offset(x - x_min, y - y_min, width); }
  std::size_t prefix_at(int x, int y) const { return raster_offset(x - x_min, y - y_min, prefix_width()); }
  bool has_row(int y) const { return y >= y_min && y < y_min + height; }
  bool contains(int x, int y) const { return x >= x_min && x <= x_max && has_row(y); }
  // Clips the columns [lo, hi] of row y to the window; false when nothing is left.
  bool clip(int y, int& lo, int& hi) const {
    if (!has_row(y)) return false;
    lo = std::max(lo, x_min);
    hi = std::min(hi, x_max);
    return lo <= hi;
  }
  // Count of `prefix` cells in row y with column in [lo, hi].
  int count(const std::vector<int>& prefix, int y, int lo, int hi) const {
    if (!clip(y, lo, hi)) return 0;
    return prefix[prefix_at(hi + 1, y)] - prefix[prefix_at(lo, y)];
  }
};

// The eps-disc row by row: row dy of a cell's disc spans the columns within
// half_width[|dy|] of the cell's, for |dy| up to reach.
struct GridDbscan::Disc {
  int reach = 0;
  const int* half_width = nullptr;
};

const GridDbscanResult& GridDbscan::run(const std::vector<Eigen::Vector2i>& cells, double eps_cells, int min_pts) {
  if (!(eps_cells >= 1.0)) throw std::invalid_argument("grid_dbscan: eps must be at least one cell");
  if (min_pts < 1) throw std::invalid_argument("grid_dbscan: min_pts must be >= 1");
  result_.num_clusters = 0;
  result_.labels.assign(cells.size(), GridDbscanResult::kNoise);
  result_.core.assign(cells.size(), 0);
  if (cells.empty()) return result_;
  const Window win = window_of(cells);
  const Disc disc = disc_of(eps_cells);
  rasterise(cells, win);
  find_core_cells(cells, win, disc, min_pts);
  if (core_cells_.empty()) return result_;
  index_core_cells(cells, win);
  join_core_cells(cells, win, disc);
  number_clusters();
  label_border_cells(cells, win, disc);
  return result_;
}

GridDbscan::Window GridDbscan::window_of(const std::vector<Eigen::Vector2i>& cells) {
  int x_min = cells[0].x(), x_max = cells[0].x();
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const bool ordered = cells[i - 1].y() < cells[i].y() ||
                         (cells[i - 1].y() == cells[i].y() && cells[i - 1].x() < cells[i].x());
    if (!ordered) throw std::invalid_argument("grid_dbscan: cells must be distinct and sorted by y, then x");
    x_min = std::min(x_min, cells[i].x());
    x_max = std::max(x_max, cells[i].x());
  }
  Window win;
  win.x_min = x_min;
  win.x_max = x_max;
  win.y_min = cells.front().y();
  win.width = x_max - x_min + 1;
  win.height = cells.back().y() - win.y_min + 1;
  return win;
}

GridDbscan::Disc GridDbscan::disc_of(double eps_cells) {
  const int reach = static_cast<int>(std::floor(eps_cells));
  disc_half_width_.clear();
  for (int dy = 0; dy <= reach; ++dy) {
    disc_half_width_.push_back(static_cast<int>(std::floor(std::sqrt(eps_cells * eps_cells - dy * dy) + 1e-9)));
  }
  return {reach, disc_half_width_.data()};
}

void GridDbscan::rasterise(const std::vector<Eigen::Vector2i>& cells, const Window& win) {
  state_.assign(raster_size(win.width, win.height), 0);
  for (const Eigen::Vector2i& c : cells) state_[win.at(c.x(), c.y())] = 1;
  build_prefix(win, 1, occupied_prefix_);
}

// Per-row prefix counts: prefix[row][k] = cells of that row in the first k columns whose
// state is at least `level`.
void GridDbscan::build_prefix(const Window& win, std::uint8_t level, std::vector<int>& prefix) const {
  const int pw = win.prefix_width();
  prefix.resize(raster_size(pw, win.height));
  for (int r = 0; r < win.height; ++r) {
    const std::uint8_t* s = &state_[raster_offset(0, r, win.width)];
    int* p = &prefix[raster_offset(0, r, pw)];
    p[0] = 0;
    for (int x = 0; x < win.width; ++x) p[x + 1] = p[x] + (s[x] >= level ? 1 : 0);
  }
}

// Visits the rows from the cell's own outwards, so that dense cells stop early.
void GridDbscan::find_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc,
                                 int min_pts) {
  core_cells_.clear();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int x = cells[i].x();
    const int y = cells[i].y();
    int found = 0;
    for (int k = 0; k <= 2 * disc.reach && found < min_pts; ++k) {
      const int dy = (k & 1) ? (k + 1) / 2 : -(k / 2);
      const int w = disc.half_width[std::abs(dy)];
      found += win.count(occupied_prefix_, y + dy, x - w, x + w);
    }
    if (found >= min_pts) {
      result_.core[i] = 1;
      state_[win.at(x, y)] = 2;
      core_cells_.push_back(i);
    }
  }
}

// core_cells_ is row-major, so row r's core cells start at row_core_begin_[r] and the
// k-th core cell of a row (by column) is core_cells_[row_core_begin_[r] + k].
void GridDbscan::index_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win) {
  build_prefix(win, 2, core_prefix_);
  row_core_begin_.assign(static_cast<std::size_t>(win.height) + 1, 0);
  for (const std::size_t i : core_cells_) ++row_core_begin_[win.row(cells[i].y()) + 1];
  std::partial_sum(row_core_begin_.begin(), row_core_begin_.end(), row_core_begin_.begin());
}

inline std::pair<int, int> GridDbscan::core_span(const Window& win, int y, int lo, int hi) const {
  if (!win.clip(y, lo, hi)) return {0, 0};
  const int base = row_core_begin_[win.row(y)];
  return {base + core_prefix_[win.prefix_at(lo, y)], base + core_prefix_[win.prefix_at(hi + 1, y)]};
}

inline int GridDbscan::core_position(const Window& win, int x, int y) const {
  return core_span(win, y, x, x).first;
}

inline bool GridDbscan::is_core(const Window& win, int x, int y) const {
  return win.contains(x, y) && state_[win.at(x, y)] == 2;
}

// Each pair of core cells within eps is joined once, from its lower cell c = (x, y):
//  - in c's row, the next core cell to the right if within eps (rows become runs);
//  - if (x, y+1) is core, that cell alone: every core cell in a higher row within eps
//    of c is nearer still to (x, y+1), so the pair is joined from there;
//  - else if (x-1, y) and (x+1, y) are core, the nearest core cell straight above:
//    cells above-left and above-right are nearer to those neighbours, and those
//    straight above are nearer to the nearest one;
//  - else, in each higher row within eps, the first and last core cell of c's segment:
//    a segment no wider than 2*eps+1 holds at most two runs (two gaps wider than eps
//    would not fit), already joined by their row.
// Each shortcut hands the pair to a pair with a smaller row gap, or the same row gap
// and a smaller column gap, so by induction every pair within eps ends up joined.
// Positions in core_cells_ serve as the union-find ids.
void GridDbscan::join_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc) {
  parent_.resize(core_cells_.size());
  std::iota(parent_.begin(), parent_.end(), 0);
  for (std::size_t c = 0; c < core_cells_.size(); ++c) {
    const Eigen::Vector2i& p = cells[core_cells_[c]];
    const int self = static_cast<int>(c);
    if (c + 1 < core_cells_.size()) {
      const Eigen::Vector2i& q = cells[core_cells_[c + 1]];
      if (q.y() == p.y() && q.x() - p.x() <= disc.reach) unite(parent_, self, self + 1);
    }
    if (is_core(win, p.x(), p.y() + 1)) {
      unite(parent_, self, core_position(win, p.x(), p.y() + 1));
      continue;
    }
    if (is_core(win, p.x() - 1, p.y()) && is_core(win, p.x() + 1, p.y())) {
      for (int dy = 2; dy <= disc.reach; ++dy) {
        if (is_core(win, p.x(), p.y() + dy)) {
          unite(parent_, self, core_position(win, p.x(), p.y() + dy));
          break;
        }
      }
      continue;
    }
    for (int dy = 1; dy <= disc.reach; ++dy) {
      const int w = disc.half_width[dy];
      const auto span = core_span(win, p.y() + dy, p.x() - w, p.x() + w);
      if (span.first == span.second) continue;
      unite(parent_, self, span.first);
      if (span.second - 1 != span.first) unite(parent_, self, span.second - 1);
    }
  }
}

// Cluster ids in the order of each cluster's first core cell, its union-find root.
void GridDbscan::number_clusters() {
  cluster_of_root_.assign(core_cells_.size(), -1);
  for (std::size_t c = 0; c < core_cells_.size(); ++c) {
    int& id = at_id(cluster_of_root_, find_root(parent_, static_cast<int>(c)));
    if (id < 0) id = result_.num_clusters++;
    result_.labels[core_cells_[c]] = id;
  }
}

void GridDbscan::label_border_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (result_.core[i]) continue;
    const int nearest = nearest_core_cell(cells, win, disc, cells[i].x(), cells[i].y());
    if (nearest >= 0) result_.labels[i] = result_.labels[static_cast<std::size_t>(nearest)];
  }
}

// In each row the nearest core cell is the last one left of x or the first at or right of x.
int GridDbscan::nearest_core_cell(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc,
                                  int x, int y) const {
  long best_d2 = std::numeric_limits<long>::max();
  int best = -1;
  for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
    const int w = disc.half_width[std::abs(dy)];
    const auto span = core_span(win, y + dy, x - w, x + w);
    if (span.first == span.second) continue;
    const int right = core_span(win, y + dy, x, x + w).first;
    for (const int pos : {right - 1, right}) {
      if (pos < span.first || pos >= span.second) continue;
      const std::size_t cell = core_cells_[static_cast<std::size_t>(pos)];
      const int cx = cells[cell].x();
      const long d2 = static_cast<long>(cx - x) * (cx - x) + static_cast<long>(dy) * dy;
      if (d2 < best_d2) {
        best_d2 = d2;
        best = static_cast<int>(cell);
      }
    }
  }
  return best;
}

GridDbscanResult grid_dbscan(const std::vector<Eigen::Vector2i>& cells, double eps_cells, int min_pts) {
  GridDbscan dbscan;
  return dbscan.run(cells, eps_cells, min_pts);
}

GridDbscanResult grid_dbscan(const std::uint8_t* occupied, int width, int height, double eps_cells,
                             int min_pts) {
  if (width < 0 || height < 0) throw std::invalid_argument("grid_dbscan: negative image size");
  std::vector<Eigen::Vector2i> cells;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (occupied[raster_offset(x, y, width)]) cells.emplace_back(x, y);
    }
  }
  const GridDbscanResult on_cells = grid_dbscan(cells, eps_cells, min_pts);
  GridDbscanResult image;
  image.num_clusters = on_cells.num_clusters;
  image.labels.assign(raster_size(width, height), GridDbscanResult::kEmpty);
  image.core.assign(raster_size(width, height), 0);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t at = raster_offset(cells[i].x(), cells[i].y(), width);
    image.labels[at] = on_cells.labels[i];
    image.core[at] = on_cells.core[i];
  }
  return image;
}

}  // namespace memnav
