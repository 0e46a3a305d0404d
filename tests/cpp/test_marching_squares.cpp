#include <gtest/gtest.h>

#include <cmath>

#include "memnav/core/raster.hpp"
#include "memnav/scene/marching_squares.hpp"

namespace memnav {
namespace {

double signed_area(const Contour& loop) {
  double a = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2& p = loop[i];
    const Vec2& q = loop[(i + 1) % loop.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

std::vector<std::uint8_t> mask_from(const std::vector<std::string>& rows) {
  // rows[0] is the top row (highest y), as drawn.
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows[0].size());
  std::vector<std::uint8_t> m(raster_size(w, h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m[raster_offset(x, y, w)] = rows[h - 1 - y][x] == '#';
  return m;
}

// Every vertex sits half a cell from a set cell centre and half a cell from an unset one.
void expect_on_boundary(const Contour& loop, const std::vector<std::uint8_t>& m, int w, int h) {
  auto at = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && m[raster_offset(x, y, w)]; };
  for (const Vec2& v : loop) {
    const bool horizontal = std::abs(v.x() - std::round(v.x())) > 0.25;
    int ax, ay, bx, by;
    if (horizontal) {
      ax = static_cast<int>(std::floor(v.x())); bx = ax + 1; ay = by = static_cast<int>(std::round(v.y()));
    } else {
      ay = static_cast<int>(std::floor(v.y())); by = ay + 1; ax = bx = static_cast<int>(std::round(v.x()));
    }
    EXPECT_NE(at(ax, ay), at(bx, by)) << "vertex (" << v.x() << ", " << v.y() << ") is not on the boundary";
  }
}

TEST(MarchingSquares, SquareGivesOneCounterClockwiseLoop) {
  const auto m = mask_from({"......", ".####.", ".####.", ".####.", ".####.", "......"});
  const auto loops = marching_squares(m.data(), 6, 6);
  ASSERT_EQ(loops.size(), 1u);
  // 4 x 4 cells: 4 vertices per side, corners cut diagonally.
  EXPECT_EQ(loops[0].size(), 16u);
  EXPECT_GT(signed_area(loops[0]), 0.0);
  // Area of a 4 x 4 square with its four corners cut by half-cell triangles: 16 - 4 * 0.125.
  EXPECT_NEAR(signed_area(loops[0]), 16.0 - 0.5, 1e-12);
  EXPECT_NEAR(loop_length(loops[0]), 4 * 3.0 + 4 * std::sqrt(0.5), 1e-12);
  expect_on_boundary(loops[0], m, 6, 6);
}

TEST(MarchingSquares, LShapeAndInteriorCellsExcluded) {
  const auto m = mask_from({"#...", "#...", "#...", "####"});
  const auto loops = marching_squares(m.data(), 4, 4);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_GT(signed_area(loops[0]), 0.0);
  expect_on_boundary(loops[0], m, 4, 4);
  // A solid 5 x 5 block has 25 cells but only boundary vertices: 4 per side.
  std::vector<std::uint8_t> block(49, 0);
  for (int y = 1; y <= 5; ++y)
    for (int x = 1; x <= 5; ++x) block[raster_offset(x, y, 7)] = 1;
  const auto block_loops = marching_squares(block.data(), 7, 7);
  ASSERT_EQ(block_loops.size(), 1u);
  EXPECT_EQ(block_loops[0].size(), 20u);
  for (const Vec2& v : block_loops[0]) {
    const bool inside = v.x() > 1.25 && v.x() < 4.75 && v.y() > 1.25 && v.y() < 4.75;
    EXPECT_FALSE(inside);
  }
}

TEST(MarchingSquares, RingGivesOuterAndInnerBoundary) {
  const auto m = mask_from({"#####", "#...#", "#...#", "#...#", "#####"});
  const auto loops = marching_squares(m.data(), 5, 5);
  ASSERT_EQ(loops.size(), 2u);
  const double a0 = signed_area(loops[0]);
  const double a1 = signed_area(loops[1]);
  // One counter-clockwise outer loop, one clockwise hole inside it.
  EXPECT_LT(a0 * a1, 0.0);
  const Contour& hole = a0 < 0 ? loops[0] : loops[1];
  for (const Vec2& v : hole) {
    EXPECT_GT(v.x(), 0.4);
    EXPECT_LT(v.x(), 3.6);
  }
  for (const auto& loop : loops) expect_on_boundary(loop, m, 5, 5);
}

TEST(MarchingSquares, DiagonalContactIsOneLoopAndCellsAtTheImageEdgeClose) {
  const auto diagonal = mask_from({".#", "#."});
  EXPECT_EQ(marching_squares(diagonal.data(), 2, 2).size(), 1u);
  const auto anti = mask_from({"#.", ".#"});
  EXPECT_EQ(marching_squares(anti.data(), 2, 2).size(), 1u);
  const std::vector<std::uint8_t> single = {1};
  const auto loops = marching_squares(single.data(), 1, 1);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_TRUE(marching_squares(nullptr, 0, 0).empty());
}

}  // namespace
}  // namespace memnav
