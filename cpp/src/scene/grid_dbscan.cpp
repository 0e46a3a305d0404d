#include "memnav/scene/grid_dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace memnav {

namespace {

int find_root(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) {
    parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    a = parent[static_cast<std::size_t>(a)];
  }
  return a;
}

void unite(std::vector<int>& parent, int a, int b) {
  // Cheap exit for the common case of two cells already hanging off the same node.
  if (parent[static_cast<std::size_t>(a)] == parent[static_cast<std::size_t>(b)]) return;
  a = find_root(parent, a);
  b = find_root(parent, b);
  // The smaller id becomes the root, so a set's root is its first member.
  if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

}  // namespace

const GridDbscanResult& GridDbscan::run(const std::vector<Eigen::Vector2i>& cells, double eps_cells, int min_pts) {
  if (!(eps_cells >= 1.0)) throw std::invalid_argument("grid_dbscan: eps must be at least one cell");
  if (min_pts < 1) throw std::invalid_argument("grid_dbscan: min_pts must be >= 1");
  GridDbscanResult& result = result_;
  const std::size_t n = cells.size();
  result.num_clusters = 0;
  result.labels.assign(n, GridDbscanResult::kNoise);
  result.core.assign(n, 0);
  if (n == 0) return result;

  int x_min = cells[0].x(), x_max = cells[0].x();
  for (std::size_t i = 1; i < n; ++i) {
    const bool ordered = cells[i - 1].y() < cells[i].y() ||
                         (cells[i - 1].y() == cells[i].y() && cells[i - 1].x() < cells[i].x());
    if (!ordered) throw std::invalid_argument("grid_dbscan: cells must be distinct and sorted by y, then x");
    x_min = std::min(x_min, cells[i].x());
    x_max = std::max(x_max, cells[i].x());
  }
  const int y_min = cells.front().y();
  const int width = x_max - x_min + 1;
  const int height = cells.back().y() - y_min + 1;
  const int pw = width + 1;
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y - y_min) * width + (x - x_min); };
  auto prefix_at = [&](int x, int y) { return static_cast<std::size_t>(y - y_min) * pw + (x - x_min); };

  const int reach = static_cast<int>(std::floor(eps_cells));
  int half_width[64];
  std::vector<int> wide_half_width;
  int* hw = half_width;
  if (reach >= 64) {
    wide_half_width.resize(static_cast<std::size_t>(reach) + 1);
    hw = wide_half_width.data();
  }
  for (int dy = 0; dy <= reach; ++dy) {
    hw[dy] = static_cast<int>(std::floor(std::sqrt(eps_cells * eps_cells - dy * dy) + 1e-9));
  }

  state_.assign(static_cast<std::size_t>(width) * height, 0);
  for (const Eigen::Vector2i& c : cells) state_[at(c.x(), c.y())] = 1;
  // Per-row prefix counts: P[row][k] = cells of that row in the first k columns.
  auto build_prefix = [&](std::vector<int>& prefix, std::uint8_t level) {
    prefix.resize(static_cast<std::size_t>(pw) * height);
    for (int r = 0; r < height; ++r) {
      const std::uint8_t* s = &state_[static_cast<std::size_t>(r) * width];
      int* p = &prefix[static_cast<std::size_t>(r) * pw];
      p[0] = 0;
      for (int x = 0; x < width; ++x) p[x + 1] = p[x] + (s[x] >= level ? 1 : 0);
    }
  };
  build_prefix(occupied_prefix_, 1);
  // Count of `prefix` cells in row y with column in [lo, hi], clipped to the window.
  auto count = [&](const std::vector<int>& prefix, int y, int lo, int hi) {
    if (y < y_min || y >= y_min + height) return 0;
    lo = std::max(lo, x_min);
    hi = std::min(hi, x_max);
    if (lo > hi) return 0;
    return prefix[prefix_at(hi + 1, y)] - prefix[prefix_at(lo, y)];
  };

  // Core test, visiting rows from the cell's own outwards so dense cells stop early.
  core_cells_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const int x = cells[i].x();
    const int y = cells[i].y();
    int found = 0;
    for (int k = 0; k <= 2 * reach && found < min_pts; ++k) {
      const int dy = (k & 1) ? (k + 1) / 2 : -(k / 2);
      const int w = hw[std::abs(dy)];
      found += count(occupied_prefix_, y + dy, x - w, x + w);
    }
    if (found >= min_pts) {
      result.core[i] = 1;
      state_[at(x, y)] = 2;
      core_cells_.push_back(static_cast<int>(i));
    }
  }
  if (core_cells_.empty()) return result;
  build_prefix(core_prefix_, 2);
  // core_cells_ is row-major, so row r's core cells start at row_core_begin_[r] and the
  // k-th core cell of a row (by column) is core_cells_[row_core_begin_[r] + k].
  row_core_begin_.assign(static_cast<std::size_t>(height) + 1, 0);
  for (const int i : core_cells_) ++row_core_begin_[static_cast<std::size_t>(cells[i].y() - y_min) + 1];
  std::partial_sum(row_core_begin_.begin(), row_core_begin_.end(), row_core_begin_.begin());
  // Positions in core_cells_ of the first and one past the last core cell of row y with
  // column in [lo, hi].
  auto core_span = [&](int y, int lo, int hi) -> std::pair<int, int> {
    if (y < y_min || y >= y_min + height) return {0, 0};
    lo = std::max(lo, x_min);
    hi = std::min(hi, x_max);
    if (lo > hi) return {0, 0};
    const int base = row_core_begin_[static_cast<std::size_t>(y - y_min)];
    return {base + core_prefix_[prefix_at(lo, y)], base + core_prefix_[prefix_at(hi + 1, y)]};
  };

  // Union core cells within eps, each pair once from its lower cell c = (x, y):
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
  parent_.resize(core_cells_.size());
  std::iota(parent_.begin(), parent_.end(), 0);
  auto is_core = [&](int x, int y) {
    return x >= x_min && x <= x_max && y >= y_min && y < y_min + height && state_[at(x, y)] == 2;
  };
  // Position in core_cells_ of the core cell (x, y).
  auto core_position = [&](int x, int y) { return core_span(y, x, x).first; };
  for (std::size_t c = 0; c < core_cells_.size(); ++c) {
    const Eigen::Vector2i& p = cells[static_cast<std::size_t>(core_cells_[c])];
    const int self = static_cast<int>(c);
    if (c + 1 < core_cells_.size()) {
      const Eigen::Vector2i& q = cells[static_cast<std::size_t>(core_cells_[c + 1])];
      if (q.y() == p.y() && q.x() - p.x() <= reach) unite(parent_, self, self + 1);
    }
    if (is_core(p.x(), p.y() + 1)) {
      unite(parent_, self, core_position(p.x(), p.y() + 1));
      continue;
    }
    if (is_core(p.x() - 1, p.y()) && is_core(p.x() + 1, p.y())) {
      for (int dy = 2; dy <= reach; ++dy) {
        if (is_core(p.x(), p.y() + dy)) {
          unite(parent_, self, core_position(p.x(), p.y() + dy));
          break;
        }
      }
      continue;
    }
    for (int dy = 1; dy <= reach; ++dy) {
      const int w = hw[dy];
      const auto span = core_span(p.y() + dy, p.x() - w, p.x() + w);
      if (span.first == span.second) continue;
      unite(parent_, self, span.first);
      if (span.second - 1 != span.first) unite(parent_, self, span.second - 1);
    }
  }

  cluster_of_root_.assign(core_cells_.size(), -1);
  for (std::size_t c = 0; c < core_cells_.size(); ++c) {
    int& id = cluster_of_root_[static_cast<std::size_t>(find_root(parent_, static_cast<int>(c)))];
    if (id < 0) id = result.num_clusters++;
    result.labels[static_cast<std::size_t>(core_cells_[c])] = id;
  }

  // Border cells: the nearest core cell within eps; in each row it is the last core
  // cell left of x or the first at or right of x.
  for (std::size_t i = 0; i < n; ++i) {
    if (result.core[i]) continue;
    const int x = cells[i].x();
    const int y = cells[i].y();
    long best_d2 = std::numeric_limits<long>::max();
    int best = -1;
    for (int dy = -reach; dy <= reach; ++dy) {
      const int w = hw[std::abs(dy)];
      const auto span = core_span(y + dy, x - w, x + w);
      if (span.first == span.second) continue;
      const int right = core_span(y + dy, x, x + w).first;
      for (const int pos : {right - 1, right}) {
        if (pos < span.first || pos >= span.second) continue;
        const int cell = core_cells_[static_cast<std::size_t>(pos)];
        const int cx = cells[static_cast<std::size_t>(cell)].x();
        const long d2 = static_cast<long>(cx - x) * (cx - x) + static_cast<long>(dy) * dy;
        if (d2 < best_d2) {
          best_d2 = d2;
          best = cell;
        }
      }
    }
    if (best >= 0) result.labels[i] = result.labels[static_cast<std::size_t>(best)];
  }
  return result;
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
      if (occupied[static_cast<std::size_t>(y) * width + x]) cells.emplace_back(x, y);
    }
  }
  const GridDbscanResult on_cells = grid_dbscan(cells, eps_cells, min_pts);
  GridDbscanResult image;
  image.num_clusters = on_cells.num_clusters;
  image.labels.assign(static_cast<std::size_t>(width) * height, GridDbscanResult::kEmpty);
  image.core.assign(static_cast<std::size_t>(width) * height, 0);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(cells[i].y()) * width + cells[i].x();
    image.labels[at] = on_cells.labels[i];
    image.core[at] = on_cells.core[i];
  }
  return image;
}

}  // namespace memnav
