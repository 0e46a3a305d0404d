#pragma once
// DBSCAN (Ester et al. 1996) over occupied grid cells. Exact; the eps-disc is walked row
// by row through per-row prefix counts, so each cell costs O(eps in cells), not O(eps^2).

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace memnav {

struct GridDbscanResult {
  static constexpr int kEmpty = -2;  ///< (images only) cell not occupied
  static constexpr int kNoise = -1;  ///< occupied, but in no cluster
  int num_clusters = 0;
  std::vector<int> labels;           ///< per input cell: kNoise or a cluster id 0..k-1
  std::vector<std::uint8_t> core;    ///< per input cell: 1 for core cells
};

/// Reusable clustering: keeps its work buffers between calls.
class GridDbscan {
 public:
  /// `cells` are distinct (x, y) cells sorted by y, then x. Two cells are neighbours when
  /// their centres are at most `eps_cells` apart; a core cell has at least `min_pts`
  /// cells (itself included) in its neighbourhood. Cluster ids follow the order of each
  /// cluster's first core cell. A border cell joins the cluster of its nearest core cell
  /// (ties: the lower row, then the lower column).
  const GridDbscanResult& run(const std::vector<Eigen::Vector2i>& cells, double eps_cells, int min_pts);

 private:
  struct Window;
  struct Disc;
  static Window window_of(const std::vector<Eigen::Vector2i>& cells);
  Disc disc_of(double eps_cells);
  void rasterise(const std::vector<Eigen::Vector2i>& cells, const Window& win);
  void build_prefix(const Window& win, std::uint8_t level, std::vector<int>& prefix) const;
  void find_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc, int min_pts);
  void index_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win);
  /// Positions in core_cells_ of the first and one past the last core cell of row y with
  /// column in [lo, hi].
  std::pair<int, int> core_span(const Window& win, int y, int lo, int hi) const;
  /// Position in core_cells_ of the core cell (x, y).
  int core_position(const Window& win, int x, int y) const;
  bool is_core(const Window& win, int x, int y) const;
  void join_core_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc);
  void number_clusters();
  void label_border_cells(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc);
  int nearest_core_cell(const std::vector<Eigen::Vector2i>& cells, const Window& win, const Disc& disc, int x,
                        int y) const;

  GridDbscanResult result_;
  std::vector<std::uint8_t> state_;  // dense window: 0 empty, 1 occupied, 2 core
  std::vector<int> occupied_prefix_, core_prefix_, row_core_begin_, parent_, cluster_of_root_;
  std::vector<std::size_t> core_cells_;  // indices in `cells` of the core cells, row-major
  std::vector<int> disc_half_width_;
};

/// One-off clustering of a cell list; see GridDbscan::run.
GridDbscanResult grid_dbscan(const std::vector<Eigen::Vector2i>& cells, double eps_cells, int min_pts);

/// The same over a row-major `width` x `height` image (non-zero = occupied); `labels`
/// and `core` come back as images, with kEmpty for unoccupied cells.
GridDbscanResult grid_dbscan(const std::uint8_t* occupied, int width, int height, double eps_cells,
                             int min_pts);

}  // namespace memnav
