#include "memnav/control/barriers.hpp"

#include <algorithm>
#include <vector>

namespace memnav {

namespace {

// Whether the points of two entries come closer than `gap`. Only the points of each inside
// the other's bounding box grown by `gap` can be that close; clusters whose boxes overlap
// mostly share a corner.
bool closer_than(const FieldEntry& a, const FieldEntry& b, double gap) {
  if (a.points.rows() == 0 || b.points.rows() == 0) return false;
  const Eigen::Array2d lo_a = a.points_lo.array() - gap, hi_a = a.points_hi.array() + gap;
  const Eigen::Array2d lo_b = b.points_lo.array() - gap, hi_b = b.points_hi.array() + gap;
  // No point of a can lie inside b's grown box when a's own box does not reach into it.
  if ((a.points_hi.array() < lo_b).any() || (a.points_lo.array() > hi_b).any()) return false;
  const auto inside = [](const PointsXY& pts, const Eigen::Array2d& lo, const Eigen::Array2d& hi) {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const Eigen::Array2d q = pts.row(i).transpose().array();
      if ((q >= lo).all() && (q <= hi).all()) rows.push_back(i);
    }
    return rows;
  };
  const std::vector<Eigen::Index> near_b = inside(a.points, lo_b, hi_b);
  if (near_b.empty()) return false;
  const std::vector<Eigen::Index> near_a = inside(b.points, lo_a, hi_a);
  const double gap2 = gap * gap;
  for (const Eigen::Index i : near_b) {
    for (const Eigen::Index j : near_a) {
      if ((a.points.row(i) - b.points.row(j)).squaredNorm() < gap2) return true;
    }
  }
  return false;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

Barriers group_barriers(const FieldSet& fields, double gap) {
  const auto& entries = fields.entries();
  const auto n = static_cast<int>(entries.size());
  std::vector<int> parent(entries.size());
  for (int i = 0; i < n; ++i) parent[static_cast<std::size_t>(i)] = i;
  const auto environment = [&entries](int i) { return entries[static_cast<std::size_t>(i)].kind == FieldKind::Environment; };
  for (int i = 0; i < n; ++i) {
    if (!environment(i)) continue;
    for (int j = i + 1; j < n; ++j) {
      if (!environment(j) || find_root(parent, i) == find_root(parent, j)) continue;
      if (closer_than(entries[static_cast<std::size_t>(i)], entries[static_cast<std::size_t>(j)], gap)) {
        // The lower index as root keeps each barrier named by its lowest entry.
        const int a = find_root(parent, i), b = find_root(parent, j);
        parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  }
  Barriers out;
  out.of_entry.assign(entries.size(), -1);
  for (int i = 0; i < n; ++i) {
    if (environment(i)) out.of_entry[static_cast<std::size_t>(i)] = find_root(parent, i);
  }
  return out;
}

double impassable_gap(double robot_radius, double margin) { return 2.0 * (robot_radius + margin); }

}  // namespace memnav
