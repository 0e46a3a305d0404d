#pragma once
// Persistent 2-D occupancy grid with binary Bayes log-odds updates, ray tracing and the
// vacate reset for tracked people (paper Sec. III-C).
//
// Under the column rule (z_slabs > 1) a 3-D scan clears a cell only where its rays proved
// the whole height band free there, up to the robot's height (z_max): every one of the
// band's height slabs crossed by some ray of the beam. A ray that passes under a table top
// or a shelf crosses only the slabs below it, so the cells under the top keep what was seen
// of it; a lintel above the band blocks no slab, so the doorway under it clears. One slab,
// the default, is the paper's planar rule: a beam clears everything short of its nearest
// return in the band.
//
// The grid has no bounds: cells live in square tiles allocated the first time a scan
// touches them, so memory follows the explored area and the cost of one integrate()
// follows the scan, not the map.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "memnav/core/raster.hpp"
#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"
#include "memnav/mapping/beam_scan.hpp"

namespace memnav {

/// Longest beam in cells: the per-scan window must fit 16-bit coordinates.
inline constexpr double kMaxRangeCells = 4000.0;

struct GridConfig {
  double resolution = 0.05;
  // Log-odds (Elfes 1989). A cell starts at l_init and is occupied when l > l_thr.
  double l_init = 0.0;
  double l_free = -0.4;
  double l_occ = 0.85;
  double l_min = -2.0;
  double l_max = 3.5;
  double l_thr = 0.5;
  // How a scan becomes beams.
  int num_beams = 720;
  double z_min = 0.1;
  double z_max = 1.0;
  int z_slabs = 4;
  double min_range = 0.2;
  double max_range = 10.0;
  int min_scan_points = 30;
  double vacate_margin = 0.15;

  BeamScanConfig beam_config() const {
    return {num_beams, z_min, z_max, z_slabs, min_range, max_range, min_scan_points};
  }
  static const Settings<GridConfig>& settings();
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const;
};

inline const Settings<GridConfig>& GridConfig::settings() {
  static const auto table = Settings<GridConfig>("grid", "GridConfig")
      .real(MEMNAV_MEMBER(GridConfig, resolution), "m", Range().gt(0.0).le(1.0), "cell side")
      .real(MEMNAV_MEMBER(GridConfig, l_init), "log-odds", Range(), "value of a cell never observed",
            "[grid.l_min, grid.l_max]")
      .real(MEMNAV_MEMBER(GridConfig, l_free), "log-odds", Range().lt(0.0), "update of a cell a beam passes through")
      .real(MEMNAV_MEMBER(GridConfig, l_occ), "log-odds", Range().gt(0.0), "update of the cell of a return")
      .real(MEMNAV_MEMBER(GridConfig, l_min), "log-odds", Range(), "clamp floor; value of a vacated cell", "< grid.l_max")
      .real(MEMNAV_MEMBER(GridConfig, l_max), "log-odds", Range(), "clamp ceiling")
      .real(MEMNAV_MEMBER(GridConfig, l_thr), "log-odds", Range(), "a cell is occupied when its value exceeds this",
            "(grid.l_min, grid.l_max)")
      .integer(MEMNAV_MEMBER(GridConfig, num_beams), "", Range().ge(8).le(65536),
               "beams over 360 degrees; the nearest return per beam is kept")
      .real(MEMNAV_MEMBER(GridConfig, z_min), "m", Range(), "lowest kept point, world frame (drops the floor)",
            "< grid.z_max")
      .real(MEMNAV_MEMBER(GridConfig, z_max), "m", Range(),
            "highest kept point, world frame: at least the robot's height, robot.height (what is higher does not "
            "block it: the robot passes under a lintel)")
      .integer(MEMNAV_MEMBER(GridConfig, z_slabs), "", Range().ge(1).le(64),
               "height slabs of [z_min, z_max]: a beam clears a cell only where its rays crossed every slab there "
               "(a ray under a table top does not clear the top); 1 is the planar rule of a 2-D LiDAR, the paper's")
      .real(MEMNAV_MEMBER(GridConfig, vacate_margin), "m", Range().ge(0.0).le(2.0),
            "the vacate reset also takes the cells within this distance of a person's disc that a return marked "
            "while the person was there: a track's disc falls short of the returns off the person's surface by "
            "its error, and under the column rule rays prove no cell free beyond a few metres (3.25 m on the "
            "simulated LiDAR), so those cells stayed as walls. They lose only their occupancy (to l_init), so a "
            "wall beside the person comes back at its next return (0: the paper's disc alone)")
      .real(MEMNAV_MEMBER(GridConfig, min_range), "m", Range().ge(0.0),
            "planar returns nearer than this are the robot itself", "< grid.max_range")
      .real(MEMNAV_MEMBER(GridConfig, max_range), "m", Range().gt(0.0).le(100.0),
            "returns at this planar range or beyond only clear space (set it to the LiDAR's range_max, "
            "which drivers report for no return)", "<= 4000 cells (4000 x grid.resolution)")
      .integer(MEMNAV_MEMBER(GridConfig, min_scan_points), "", Range().ge(0).le(1e7),
               "a scan with fewer returns than this (any height, beyond min_range) and more returns nearer than "
               "min_range, or with no finite point, is a blinded sensor (a person covering the LiDAR) and clears "
               "nothing; few returns and none that near is open space");
  return table;
}

/// What one integrate() did.
struct IntegrateStats {
  ScanStats scan;
  std::size_t cells_free = 0;      ///< cells updated with l_free
  std::size_t cells_occupied = 0;  ///< cells updated with l_occ
  std::size_t cells_vacated = 0;   ///< cells reset because a tracked person left them
  std::size_t tiles_allocated = 0; ///< tiles created by this call
};

/// Inclusive box of cells.
struct CellBox {
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;
  bool empty() const { return x_max < x_min || y_max < y_min; }
  int width() const { return empty() ? 0 : x_max - x_min + 1; }
  int height() const { return empty() ? 0 : y_max - y_min + 1; }
  /// Cells in the box: the size of a row-major buffer laid over it (read_region's).
  std::size_t area() const { return raster_size(width(), height()); }
  /// Offset in that buffer of the cell (cx, cy), which lies in the box.
  std::size_t offset(int cx, int cy) const { return raster_offset(cx - x_min, cy - y_min, width()); }
};

class OccupancyGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;  ///< cells per tile side
  using Tile = std::array<float, kTileSize * kTileSize>;

  explicit OccupancyGrid(const GridConfig& config = GridConfig{});

  const GridConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }
  /// How far from the origin [m] a sensor or a track may be, in x and in y: cells are
  /// addressed with 32-bit integers (at 0.05 m, about 53,700 km).
  double reach() const;
  bool within_reach(const Vec2& xy) const;

  /// Integrates one scan. `points` are in the sensor frame [m]; `sensor_to_world` maps
  /// them into the world frame; `tracks` are the people tracked at the scan time.
  /// Order: vacate reset first (the people's old cells), then the scan's evidence. A beam
  /// without a return clears up to max_range; with `empty_beams_clear` false only where
  /// some point, at any height, fell into it (a de-skewed sweep: see project_to_beams).
  /// Throws std::invalid_argument, with the grid unchanged, for a sensor or a track that is
  /// not finite or beyond reach(), and for a track wider than max_range.
  IntegrateStats integrate(const Eigen::Ref<const PointsXYZ>& points,
                           const Eigen::Isometry3d& sensor_to_world, const Tracks& tracks,
                           bool empty_beams_clear = true);

  /// Same as integrate() over raw memory: n points, `stride` scalars apart (4 for
  /// pcl::PointXYZ). See mapping/occupancy_grid_pcl.hpp for the PCL overload.
  template <class Scalar>
  IntegrateStats integrate_raw(const Scalar* xyz, std::size_t n, std::size_t stride,
                               const Eigen::Isometry3d& sensor_to_world, const Tracks& tracks,
                               bool empty_beams_clear = true);

  /// The nearest planar range [m] at which the last scan that proved anything free proved
  /// the whole band free: the sensor cannot see the band up to the robot's top any nearer,
  /// so cells closer to it are cleared only from farther away. 0 under the planar rule.
  double nearest_proof() const { return nearest_proof_; }

  /// Vacate reset alone: cells inside a track's disc last call and reached by none now are
  /// reset to l_min (the paper's reset); cells only in a disc's rim last call (reached into,
  /// their centre outside) and reached by none now lose their occupancy (to at most
  /// l_init), as a wall the person brushed may lie there. Returns the number of reset
  /// cells. integrate() calls it.
  std::size_t update_tracks(const Tracks& tracks);

  // ---- cells -------------------------------------------------------------------------
  /// Cell containing a world point; cell (i, j) covers [i*res, (i+1)*res) x [j*res, (j+1)*res).
  Eigen::Vector2i cell_of(const Vec2& xy) const;
  Vec2 cell_center(int cx, int cy) const;
  /// l_init for cells never touched.
  float logodds(int cx, int cy) const;
  bool occupied(int cx, int cy) const { return logodds(cx, cy) > config_.l_thr; }
  /// True when the cell's tile has been allocated (the cell was in reach of some update).
  bool allocated(int cx, int cy) const;
  /// Sets one cell, clamped to [l_min, l_max].
  void set_logodds(int cx, int cy, float value);

  // ---- regions -----------------------------------------------------------------------
  /// Copies log-odds of the box into out (row-major, box.height() rows of box.width(),
  /// row 0 = y_min). Cells in unallocated tiles get `unknown`.
  void read_region(const CellBox& box, float* out, float unknown) const;
  /// Writes log-odds into the box (same layout as read_region); NaN entries are skipped.
  void write_region(const CellBox& box, const float* values);
  /// The cells covered by allocated tiles; empty for a new grid.
  CellBox allocated_bounds() const;

  std::size_t num_tiles() const { return tiles_.size(); }
  /// Bytes held by tiles and their index.
  std::size_t memory_bytes() const;
  void clear();

 private:
  static std::uint64_t tile_key(int tx, int ty) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
           static_cast<std::uint32_t>(ty);
  }
  static std::uint64_t cell_key(int cx, int cy) { return tile_key(cx, cy); }
  static int cell_index(int cx, int cy) {
    return ((cy & (kTileSize - 1)) << kTileBits) | (cx & (kTileSize - 1));
  }
  const Tile* find_tile(int tx, int ty) const;
  Tile* find_tile(int tx, int ty);
  Tile& tile_for_cell(int cx, int cy, std::size_t* created);
  float clamp(float value) const {
    return std::min(std::max(value, static_cast<float>(config_.l_min)), static_cast<float>(config_.l_max));
  }
  struct ScanWindow;
  ScanWindow scan_window(const Eigen::Vector2i& sensor_cell);
  enum Mark : std::uint8_t { kUntouched = 0, kFree = 1, kHit = 2 };
  /// Marks the cells the beams of `scan` proved free (kFree) and those they end in (kHit).
  void trace_beams(const BeamScan& scan, const Eigen::Vector2i& sensor_cell, ScanWindow win);
  /// The same for beam i, which ends in a return within max_range when `hit`.
  void trace_beam(const BeamScan& scan, std::size_t i, bool hit, const Eigen::Vector2i& sensor_cell, ScanWindow win);
  /// One mark in the scan's scratch window; a return wins over a pass-through.
  void mark(ScanWindow win, int cx, int cy, Mark value);
  /// Where beam i of `scan` stops: its return when `hit` (one within max_range), otherwise
  /// as far as it proved the band free.
  Vec2 beam_end(const BeamScan& scan, std::size_t i, bool hit) const;
  /// Applies the marks to the tiles and clears them.
  void apply_marks(ScanWindow win, IntegrateStats& stats);
  bool vacated_this_cycle(int cx, int cy) const;

  GridConfig config_;
  std::vector<Vec2> beam_directions_;  ///< unit vector of each beam's centre bearing
  std::unordered_map<std::uint64_t, std::unique_ptr<Tile>> tiles_;
  /// Sorted keys of the cells of some tracks: in a disc (centre covered), and only in a rim
  /// (centre within grid.vacate_margin of a disc).
  struct TrackCells {
    std::vector<std::uint64_t> disc, rim;
    bool covers(std::uint64_t key) const {
      return std::binary_search(disc.begin(), disc.end(), key) || std::binary_search(rim.begin(), rim.end(), key);
    }
  };
  TrackCells track_cells(const Tracks& tracks) const;
  TrackCells track_cells_;  ///< of last call's tracks
  /// Sorted keys of the cells a return marked while some track covered them, or that were
  /// occupied when a new track first covered them, as long as one still does: the vacate
  /// reset takes those of the rim.
  std::vector<std::uint64_t> person_marks_;
  std::vector<int> track_ids_;  ///< sorted ids of last call's tracks
  /// The occupied cells around tracks not in the last call join person_marks_.
  void adopt_marks_of_new_tracks(const Tracks& tracks);
  std::vector<std::uint64_t> vacated_now_;   ///< sorted keys reset in the current integrate()
  double nearest_proof_ = 0.0;

  // Per-scan scratch around the sensor, reused between calls; reset through `touched_`.
  std::vector<std::uint8_t> marks_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace memnav
