#pragma once
// DBSCAN (Ester et al. 1996) over the occupied cells of a binary image. Exact, with the
// eps-disc evaluated through per-row prefix counts, so the cost per cell grows with the
// disc radius in cells rather than with its area.

#include <cstdint>
#include <vector>

namespace memnav {

struct GridDbscanResult {
  static constexpr int kEmpty = -2;  ///< cell not occupied
  static constexpr int kNoise = -1;  ///< occupied, but in no cluster
  int width = 0;
  int height = 0;
  int num_clusters = 0;
  std::vector<int> labels;           ///< row-major; kEmpty, kNoise or a cluster id 0..k-1
  std::vector<std::uint8_t> core;    ///< row-major; 1 for core cells
};

/// `occupied` is row-major, `width` x `height`, non-zero for occupied cells. Two cells are
/// neighbours when their centres are at most `eps_cells` apart; a core cell has at least
/// `min_pts` occupied cells (itself included) in its neighbourhood. Cluster ids follow the
/// row-major order of each cluster's first core cell. A border cell joins the cluster of
/// its nearest core cell (ties: the lower row, then the lower column).
GridDbscanResult grid_dbscan(const std::uint8_t* occupied, int width, int height, double eps_cells,
                             int min_pts);

}  // namespace memnav
