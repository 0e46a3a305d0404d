#include <gtest/gtest.h>

#include <set>

#include "memnav/core/raster.hpp"
#include "memnav/scene/grid_dbscan.hpp"

namespace memnav {
namespace {

struct Image {
  int width, height;
  std::vector<std::uint8_t> cells;
  Image(int w, int h) : width(w), height(h), cells(raster_size(w, h), 0) {}
  void set(int x, int y) { cells[raster_offset(x, y, width)] = 1; }
  void rect(int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) set(x, y);
  }
};

// Images in these tests are 60 cells wide at most; the image overload returns label images.
int label_at(const GridDbscanResult& r, int width, int x, int y) { return r.labels[raster_offset(x, y, width)]; }

TEST(GridDbscan, SeparatesShapesFartherApartThanEps) {
  Image img(60, 40);
  img.rect(2, 2, 20, 3);    // wall
  img.rect(2, 10, 3, 30);   // second wall, 6 cells away from the first
  img.rect(40, 20, 45, 25); // box
  const GridDbscanResult r = grid_dbscan(img.cells.data(), img.width, img.height, 5.0, 3);
  EXPECT_EQ(r.num_clusters, 3);
  EXPECT_NE(label_at(r, img.width, 10, 2), label_at(r, img.width, 2, 20));
  EXPECT_NE(label_at(r, img.width, 10, 2), label_at(r, img.width, 42, 22));
  EXPECT_EQ(label_at(r, img.width, 2, 2), label_at(r, img.width, 20, 3));
  EXPECT_EQ(label_at(r, img.width, 0, 0), GridDbscanResult::kEmpty);
  // Ids follow the row-major order of each cluster's first core cell.
  EXPECT_EQ(label_at(r, img.width, 10, 2), 0);
  EXPECT_EQ(label_at(r, img.width, 2, 10), 1);
  EXPECT_EQ(label_at(r, img.width, 40, 20), 2);
}

TEST(GridDbscan, JoinsShapesWithinEpsIncludingDiagonalGaps) {
  Image img(40, 40);
  img.rect(2, 2, 20, 3);
  img.rect(2, 8, 3, 30);    // 4.x cells from the first wall along the diagonal, 5 straight
  const GridDbscanResult r = grid_dbscan(img.cells.data(), img.width, img.height, 5.0, 3);
  EXPECT_EQ(r.num_clusters, 1);
  Image diag(20, 20);
  diag.rect(2, 2, 6, 6);
  diag.rect(10, 10, 14, 14);  // corner to corner: (4, 4) apart = 5.66 cells
  EXPECT_EQ(grid_dbscan(diag.cells.data(), 20, 20, 5.0, 3).num_clusters, 2);
  EXPECT_EQ(grid_dbscan(diag.cells.data(), 20, 20, 5.7, 3).num_clusters, 1);
}

TEST(GridDbscan, NoiseBorderAndCore) {
  Image img(30, 30);
  img.rect(5, 5, 14, 5);  // a line of 10 cells: all core with eps 2, min_pts 3
  img.set(16, 5);         // 2 cells from the line's end: a border cell (only 2 in reach)
  img.set(25, 25);        // isolated: noise
  const GridDbscanResult r = grid_dbscan(img.cells.data(), 30, 30, 2.0, 3);
  EXPECT_EQ(r.num_clusters, 1);
  EXPECT_EQ(label_at(r, img.width, 25, 25), GridDbscanResult::kNoise);
  EXPECT_EQ(label_at(r, img.width, 16, 5), 0);
  EXPECT_FALSE(r.core[5 * 30 + 16]);
  EXPECT_TRUE(r.core[5 * 30 + 14]);
  // With min_pts 1 every occupied cell is a core cell and nothing is noise.
  const GridDbscanResult all = grid_dbscan(img.cells.data(), 30, 30, 2.0, 1);
  EXPECT_EQ(all.num_clusters, 2);
}

TEST(GridDbscan, RingIsOneClusterAndCentreDotIsSeparate) {
  Image img(41, 41);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      const int d2 = (x - 20) * (x - 20) + (y - 20) * (y - 20);
      if (d2 >= 15 * 15 && d2 <= 17 * 17) img.set(x, y);
    }
  img.rect(19, 19, 21, 21);
  const GridDbscanResult r = grid_dbscan(img.cells.data(), 41, 41, 3.0, 4);
  EXPECT_EQ(r.num_clusters, 2);
  EXPECT_NE(label_at(r, img.width, 20, 20), label_at(r, img.width, 20, 4));
}

TEST(GridDbscan, CellListMatchesImageAndRejectsUnsortedInput) {
  Image img(20, 20);
  img.rect(2, 2, 9, 3);
  img.rect(15, 15, 17, 17);
  std::vector<Eigen::Vector2i> cells;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      if (img.cells[raster_offset(x, y, 20)]) cells.emplace_back(x + 100, y - 50);
  GridDbscan dbscan;
  const GridDbscanResult& r = dbscan.run(cells, 3.0, 3);
  EXPECT_EQ(r.num_clusters, 2);
  ASSERT_EQ(r.labels.size(), cells.size());
  EXPECT_EQ(r.labels.front(), 0);
  EXPECT_EQ(r.labels.back(), 1);
  // Reusing the buffers for a second, different input gives that input's answer.
  const std::vector<Eigen::Vector2i> two = {{0, 0}, {1, 0}};
  EXPECT_EQ(dbscan.run(two, 1.0, 2).num_clusters, 1);
  std::swap(cells[0], cells[1]);
  EXPECT_THROW(dbscan.run(cells, 3.0, 3), std::invalid_argument);
}

TEST(GridDbscan, EmptyImageAndBadArguments) {
  Image img(10, 10);
  EXPECT_EQ(grid_dbscan(img.cells.data(), 10, 10, 2.0, 3).num_clusters, 0);
  EXPECT_THROW(grid_dbscan(img.cells.data(), 10, 10, 0.5, 3), std::invalid_argument);
  EXPECT_THROW(grid_dbscan(img.cells.data(), 10, 10, 2.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace memnav

namespace memnav {
namespace {

TEST(GridDbscan, CoreCellsAtTheRightEdgeDoNotReachIntoTheNextRow) {
  // A column of core cells on the right edge and a separate blob starting at column 0 of
  // the following rows: they are far apart and must stay two clusters.
  Image img(30, 10);
  img.rect(27, 0, 29, 4);
  img.rect(0, 5, 2, 9);
  const GridDbscanResult r = grid_dbscan(img.cells.data(), 30, 10, 3.0, 3);
  EXPECT_EQ(r.num_clusters, 2);
}

}  // namespace
}  // namespace memnav
