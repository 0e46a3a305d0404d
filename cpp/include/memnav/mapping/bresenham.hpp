#pragma once
// Bresenham's line over integer grid cells (Bresenham 1965), in all eight octants.

#include <Eigen/Core>
#include <cstdlib>
#include <vector>

namespace memnav {

/// Calls visit(x, y) for every cell of the 8-connected line from (x0, y0) to (x1, y1),
/// both ends included, in order from the start. visit returns false to stop early.
template <class Visit>
void bresenham(int x0, int y0, int x1, int y1, Visit&& visit) {
  const int dx = std::abs(x1 - x0);
  const int dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1;
  const int sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    if (!visit(x0, y0)) return;
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

/// The cells of bresenham() as a list, for tests and bindings.
inline std::vector<Eigen::Vector2i> bresenham_cells(int x0, int y0, int x1, int y1) {
  std::vector<Eigen::Vector2i> cells;
  bresenham(x0, y0, x1, y1, [&](int x, int y) {
    cells.emplace_back(x, y);
    return true;
  });
  return cells;
}

}  // namespace memnav
