#include "memnav/scene/grid_dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace memnav {

namespace {

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

GridDbscanResult grid_dbscan(const std::uint8_t* occupied, int width, int height, double eps_cells,
                             int min_pts) {
  if (width < 0 || height < 0) throw std::invalid_argument("grid_dbscan: negative image size");
  if (!(eps_cells >= 1.0)) throw std::invalid_argument("grid_dbscan: eps must be at least one cell");
  if (min_pts < 1) throw std::invalid_argument("grid_dbscan: min_pts must be >= 1");
  GridDbscanResult result;
  result.width = width;
  result.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  result.labels.assign(n, GridDbscanResult::kEmpty);
  result.core.assign(n, 0);
  if (n == 0) return result;

  // Half-width of the eps-disc in each row offset.
  const int reach = static_cast<int>(std::floor(eps_cells));
  std::vector<int> half_width(static_cast<std::size_t>(reach) + 1);
  for (int dy = 0; dy <= reach; ++dy) {
    half_width[dy] = static_cast<int>(std::floor(std::sqrt(eps_cells * eps_cells - dy * dy) + 1e-9));
  }

  // prefix[y * (width + 1) + x] = occupied cells in row y with column < x.
  const int pw = width + 1;
  std::vector<int> prefix(static_cast<std::size_t>(pw) * height, 0);
  std::vector<int> occupied_cells;
  for (int y = 0; y < height; ++y) {
    int* row = &prefix[static_cast<std::size_t>(y) * pw];
    for (int x = 0; x < width; ++x) {
      const bool occ = occupied[static_cast<std::size_t>(y) * width + x] != 0;
      row[x + 1] = row[x] + (occ ? 1 : 0);
      if (occ) occupied_cells.push_back(y * width + x);
    }
  }
  if (occupied_cells.empty()) return result;

  for (const int idx : occupied_cells) {
    const int x = idx % width;
    const int y = idx / width;
    result.labels[idx] = GridDbscanResult::kNoise;
    int count = 0;
    for (int dy = -reach; dy <= reach && count < min_pts; ++dy) {
      const int yy = y + dy;
      if (yy < 0 || yy >= height) continue;
      const int w = half_width[std::abs(dy)];
      const int* row = &prefix[static_cast<std::size_t>(yy) * pw];
      count += row[std::min(width, x + w + 1)] - row[std::max(0, x - w)];
    }
    if (count >= min_pts) result.core[idx] = 1;
  }

  // Nearest core cell at or after / at or before each column, per row.
  std::vector<int> next_core(n), prev_core(n);
  for (int y = 0; y < height; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * width;
    int next = width;
    for (int x = width - 1; x >= 0; --x) {
      if (result.core[base + x]) next = x;
      next_core[base + x] = next;
    }
    int prev = -1;
    for (int x = 0; x < width; ++x) {
      if (result.core[base + x]) prev = x;
      prev_core[base + x] = prev;
    }
  }

  // Union core cells within eps. In one row the core cells of a segment no wider than
  // 2*eps+1 form at most two runs already joined by that row's own dy = 0 pass (two gaps
  // wider than eps would not fit), so joining the segment's first and last core cell is
  // enough.
  DisjointSets sets(static_cast<int>(n));
  for (const int idx : occupied_cells) {
    if (!result.core[idx]) continue;
    const int x = idx % width;
    const int y = idx / width;
    if (x + 1 < width) {
      const int right = next_core[static_cast<std::size_t>(y) * width + x + 1];
      if (right <= x + reach) sets.unite(idx, y * width + right);
    }
    for (int dy = 1; dy <= reach && y + dy < height; ++dy) {
      const int yy = y + dy;
      const int w = half_width[dy];
      const std::size_t base = static_cast<std::size_t>(yy) * width;
      const int first = next_core[base + std::max(0, x - w)];
      if (first > std::min(width - 1, x + w)) continue;
      sets.unite(idx, yy * width + first);
      const int last = prev_core[base + std::min(width - 1, x + w)];
      if (last != first) sets.unite(idx, yy * width + last);
    }
  }

  // Cluster ids in row-major order of first core cell: roots are the minimum index.
  std::vector<int> cluster_of_root(n, -1);
  for (const int idx : occupied_cells) {
    if (!result.core[idx]) continue;
    const int root = sets.find(idx);
    if (cluster_of_root[root] < 0) cluster_of_root[root] = result.num_clusters++;
    result.labels[idx] = cluster_of_root[root];
  }

  // Border cells: nearest core cell within eps.
  for (const int idx : occupied_cells) {
    if (result.core[idx]) continue;
    const int x = idx % width;
    const int y = idx / width;
    long best_d2 = std::numeric_limits<long>::max();
    int best = -1;
    for (int dy = -reach; dy <= reach; ++dy) {
      const int yy = y + dy;
      if (yy < 0 || yy >= height) continue;
      const int w = half_width[std::abs(dy)];
      const std::size_t base = static_cast<std::size_t>(yy) * width;
      // The nearest core cell of this row lies next to x on one side or the other.
      const int right = next_core[base + x];
      const int left = prev_core[base + x];
      for (const int cx : {left, right}) {
        if (cx < 0 || cx >= width || std::abs(cx - x) > w) continue;
        const long d2 = static_cast<long>(cx - x) * (cx - x) + static_cast<long>(dy) * dy;
        if (d2 < best_d2) {
          best_d2 = d2;
          best = yy * width + cx;
        }
      }
    }
    if (best >= 0) result.labels[idx] = result.labels[best];
  }
  return result;
}

}  // namespace memnav
