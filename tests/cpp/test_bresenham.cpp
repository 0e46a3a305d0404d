#include <gtest/gtest.h>

#include <cmath>

#include "memnav/mapping/bresenham.hpp"

namespace memnav {
namespace {

// Checks the defining properties of a Bresenham line instead of a table of cells: right
// ends, one cell per step along the major axis, 8-connected, and every cell within half a
// cell of the ideal line along the minor axis.
void expect_bresenham_line(int x0, int y0, int x1, int y1) {
  SCOPED_TRACE(::testing::Message() << "(" << x0 << "," << y0 << ") -> (" << x1 << "," << y1 << ")");
  const auto cells = bresenham_cells(x0, y0, x1, y1);
  const int dx = x1 - x0;
  const int dy = y1 - y0;
  ASSERT_EQ(cells.size(), static_cast<std::size_t>(std::max(std::abs(dx), std::abs(dy)) + 1));
  EXPECT_EQ(cells.front(), Eigen::Vector2i(x0, y0));
  EXPECT_EQ(cells.back(), Eigen::Vector2i(x1, y1));
  const bool x_major = std::abs(dx) >= std::abs(dy);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k > 0) {
      const Eigen::Vector2i step = cells[k] - cells[k - 1];
      EXPECT_LE(std::abs(step.x()), 1);
      EXPECT_LE(std::abs(step.y()), 1);
      // The major coordinate advances by exactly one every step.
      EXPECT_EQ(std::abs(x_major ? step.x() : step.y()), 1);
    }
    if (x_major && dx != 0) {
      const double ideal_y = y0 + static_cast<double>(dy) * (cells[k].x() - x0) / dx;
      EXPECT_LE(std::abs(cells[k].y() - ideal_y), 0.5 + 1e-12);
    } else if (!x_major) {
      const double ideal_x = x0 + static_cast<double>(dx) * (cells[k].y() - y0) / dy;
      EXPECT_LE(std::abs(cells[k].x() - ideal_x), 0.5 + 1e-12);
    }
  }
}

TEST(Bresenham, AllEightOctants) {
  // One end point per octant: shallow and steep, in each quadrant.
  const int ends[8][2] = {{7, 3}, {3, 7}, {-3, 7}, {-7, 3}, {-7, -3}, {-3, -7}, {3, -7}, {7, -3}};
  for (const auto& e : ends) {
    expect_bresenham_line(0, 0, e[0], e[1]);
    expect_bresenham_line(5, -2, 5 + 3 * e[0], -2 + 2 * e[1]);
  }
}

TEST(Bresenham, AxesAndDiagonals) {
  for (const auto& e : {Eigen::Vector2i(9, 0), Eigen::Vector2i(-9, 0), Eigen::Vector2i(0, 9),
                        Eigen::Vector2i(0, -9), Eigen::Vector2i(6, 6), Eigen::Vector2i(-6, 6),
                        Eigen::Vector2i(-6, -6), Eigen::Vector2i(6, -6)}) {
    expect_bresenham_line(0, 0, e.x(), e.y());
  }
  const auto horizontal = bresenham_cells(0, 0, 4, 0);
  for (int k = 0; k <= 4; ++k) EXPECT_EQ(horizontal[k], Eigen::Vector2i(k, 0));
  const auto diagonal = bresenham_cells(0, 0, -3, -3);
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(diagonal[k], Eigen::Vector2i(-k, -k));
}

TEST(Bresenham, SingleCellAndEarlyStop) {
  EXPECT_EQ(bresenham_cells(2, 3, 2, 3).size(), 1u);
  int visited = 0;
  bresenham(0, 0, 100, 0, [&](int, int) { return ++visited < 5; });
  EXPECT_EQ(visited, 5);
}

}  // namespace
}  // namespace memnav
