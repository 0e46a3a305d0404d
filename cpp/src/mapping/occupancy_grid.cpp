#include "memnav/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "memnav/mapping/bresenham.hpp"

namespace memnav {

namespace {

int floor_div_tile(int c) { return c >> OccupancyGrid::kTileBits; }  // arithmetic shift floors

// The cell (cx, cy) of a key made by OccupancyGrid::cell_key.
Eigen::Vector2i cell_of_key(std::uint64_t key) {
  return {static_cast<int>(static_cast<std::uint32_t>(key >> 32)),
          static_cast<int>(static_cast<std::uint32_t>(key & 0xffffffffULL))};
}

void sort_unique(std::vector<std::uint64_t>& keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

}  // namespace

void GridConfig::validate() const {
  const auto& table = settings();
  table.check(*this);
  if (!(l_min < l_max)) table.fail(&GridConfig::l_min, *this);
  if (!(l_init >= l_min && l_init <= l_max)) table.fail(&GridConfig::l_init, *this);
  if (!(l_thr > l_min && l_thr < l_max)) table.fail(&GridConfig::l_thr, *this);
  if (!(z_min < z_max)) table.fail(&GridConfig::z_min, *this);
  if (!(min_range < max_range)) table.fail(&GridConfig::min_range, *this);
  // The per-scan window spans 2 * max_range; its cells are addressed with 16 bits a side.
  if (!(max_range / resolution <= kMaxRangeCells)) table.fail(&GridConfig::max_range, *this);
}

OccupancyGrid::OccupancyGrid(const GridConfig& config) : config_(config) {
  config_.validate();
  // Unit vectors of the beam centres, for beams without a return.
  for (int i = 0; i < config_.num_beams; ++i) {
    const double bearing = beam_bearing(i, config_.num_beams);
    beam_directions_.emplace_back(std::cos(bearing), std::sin(bearing));
  }
}

double OccupancyGrid::reach() const {
  // Cells are addressed with 32-bit integers; a scan spans max_range around its sensor.
  return std::ldexp(1.0, 30) * config_.resolution - config_.max_range;
}

bool OccupancyGrid::within_reach(const Vec2& xy) const {
  return xy.allFinite() && std::abs(xy.x()) <= reach() && std::abs(xy.y()) <= reach();
}

Eigen::Vector2i OccupancyGrid::cell_of(const Vec2& xy) const {
  return {static_cast<int>(std::floor(xy.x() / config_.resolution)),
          static_cast<int>(std::floor(xy.y() / config_.resolution))};
}

Vec2 OccupancyGrid::cell_center(int cx, int cy) const {
  return {(cx + 0.5) * config_.resolution, (cy + 0.5) * config_.resolution};
}

const OccupancyGrid::Tile* OccupancyGrid::find_tile(int tx, int ty) const {
  const auto it = tiles_.find(tile_key(tx, ty));
  return it == tiles_.end() ? nullptr : it->second.get();
}

OccupancyGrid::Tile* OccupancyGrid::find_tile(int tx, int ty) {
  const auto it = tiles_.find(tile_key(tx, ty));
  return it == tiles_.end() ? nullptr : it->second.get();
}

OccupancyGrid::Tile& OccupancyGrid::tile_for_cell(int cx, int cy, std::size_t* created) {
  auto& slot = tiles_[tile_key(floor_div_tile(cx), floor_div_tile(cy))];
  if (!slot) {
    slot = std::make_unique<Tile>();
    slot->fill(static_cast<float>(config_.l_init));
    if (created) ++*created;
  }
  return *slot;
}

float OccupancyGrid::logodds(int cx, int cy) const {
  const Tile* tile = find_tile(floor_div_tile(cx), floor_div_tile(cy));
  return tile ? (*tile)[cell_index(cx, cy)] : static_cast<float>(config_.l_init);
}

bool OccupancyGrid::allocated(int cx, int cy) const {
  return find_tile(floor_div_tile(cx), floor_div_tile(cy)) != nullptr;
}

void OccupancyGrid::set_logodds(int cx, int cy, float value) {
  tile_for_cell(cx, cy, nullptr)[cell_index(cx, cy)] = clamp(value);
}

OccupancyGrid::TrackCells OccupancyGrid::track_cells(const Tracks& tracks) const {
  TrackCells out;
  const double res = config_.resolution;
  for (const Track& track : tracks) {
    if (!track.position.allFinite() || !std::isfinite(track.radius) || track.radius < 0.0) {
      throw std::invalid_argument("track " + std::to_string(track.id) +
                                  ": position and radius must be finite and radius >= 0");
    }
    if (!within_reach(track.position) || track.radius > config_.max_range) {
      throw std::invalid_argument("track " + std::to_string(track.id) + " at (" + std::to_string(track.position.x()) +
                                  ", " + std::to_string(track.position.y()) + ") m with radius " +
                                  std::to_string(track.radius) + " m: beyond the grid's reach of +-" +
                                  std::to_string(reach()) + " m, or wider than grid.max_range");
    }
    // The rim: cells whose centre lies within vacate_margin of the disc, where the returns
    // off the person's surface land that the track's disc misses.
    const double rim_reach = track.radius + config_.vacate_margin;
    const Eigen::Vector2i lo = cell_of(track.position.array() - rim_reach);
    const Eigen::Vector2i hi = cell_of(track.position.array() + rim_reach);
    const double r2 = track.radius * track.radius;
    const double reach2 = rim_reach * rim_reach;
    for (int cy = lo.y(); cy <= hi.y(); ++cy) {
      for (int cx = lo.x(); cx <= hi.x(); ++cx) {
        const double dx = (cx + 0.5) * res - track.position.x();
        const double dy = (cy + 0.5) * res - track.position.y();
        const double d2 = dx * dx + dy * dy;
        if (d2 <= r2) {
          out.disc.push_back(cell_key(cx, cy));
        } else if (d2 <= reach2) {
          out.rim.push_back(cell_key(cx, cy));
        }
      }
    }
  }
  for (auto* keys : {&out.disc, &out.rim}) sort_unique(*keys);
  std::vector<std::uint64_t> rim_only;  // a cell in one track's disc is no rim cell
  std::set_difference(out.rim.begin(), out.rim.end(), out.disc.begin(), out.disc.end(), std::back_inserter(rim_only));
  out.rim = std::move(rim_only);
  return out;
}

std::size_t OccupancyGrid::update_tracks(const Tracks& tracks) {
  TrackCells now = track_cells(tracks);
  std::vector<std::uint64_t> covered_now, covered_last;
  std::set_union(now.disc.begin(), now.disc.end(), now.rim.begin(), now.rim.end(), std::back_inserter(covered_now));
  std::set_union(track_cells_.disc.begin(), track_cells_.disc.end(), track_cells_.rim.begin(), track_cells_.rim.end(),
                 std::back_inserter(covered_last));
  vacated_now_.clear();
  std::set_difference(covered_last.begin(), covered_last.end(), covered_now.begin(), covered_now.end(),
                      std::back_inserter(vacated_now_));
  const float l_min = static_cast<float>(config_.l_min);
  const float l_init = static_cast<float>(config_.l_init);
  std::size_t reset = 0;
  for (const std::uint64_t key : vacated_now_) {
    const Eigen::Vector2i c = cell_of_key(key);
    // A cell whose tile was never allocated was never observed: there is nothing to clear.
    Tile* tile = find_tile(floor_div_tile(c.x()), floor_div_tile(c.y()));
    if (tile == nullptr) continue;
    float& l = (*tile)[cell_index(c.x(), c.y())];
    if (std::binary_search(track_cells_.disc.begin(), track_cells_.disc.end(), key)) {
      l = l_min;  // the disc's cells were the person's (the paper's reset)
    } else if (std::binary_search(person_marks_.begin(), person_marks_.end(), key)) {
      // A rim cell a return marked may hold a wall the person brushed: it only loses its
      // occupancy, and its next return restores it.
      l = std::min(l, l_init);
    } else {
      continue;
    }
    ++reset;
  }
  std::vector<std::uint64_t> still_covered;
  std::set_intersection(person_marks_.begin(), person_marks_.end(), covered_now.begin(), covered_now.end(),
                        std::back_inserter(still_covered));
  person_marks_ = std::move(still_covered);
  track_cells_ = std::move(now);
  adopt_marks_of_new_tracks(tracks);
  return reset;
}

void OccupancyGrid::adopt_marks_of_new_tracks(const Tracks& tracks) {
  // A tracker publishes a person a scan or more after it first saw them: the cells those
  // scans marked around a new track are the person's too.
  Tracks born;
  std::vector<int> ids;
  for (const Track& track : tracks) {
    if (!std::binary_search(track_ids_.begin(), track_ids_.end(), track.id)) born.push_back(track);
    ids.push_back(track.id);
  }
  std::sort(ids.begin(), ids.end());
  track_ids_ = std::move(ids);
  if (born.empty()) return;
  const TrackCells cells = track_cells(born);
  for (const auto* keys : {&cells.disc, &cells.rim}) {
    for (const std::uint64_t key : *keys) {
      const Eigen::Vector2i c = cell_of_key(key);
      if (occupied(c.x(), c.y())) person_marks_.push_back(key);
    }
  }
  sort_unique(person_marks_);
}

IntegrateStats OccupancyGrid::integrate(const Eigen::Ref<const PointsXYZ>& points,
                                        const Eigen::Isometry3d& sensor_to_world,
                                        const Tracks& tracks, bool empty_beams_clear) {
  // Eigen::Ref of a row-major N x 3 matrix may still carry an outer stride.
  return integrate_raw(points.data(), static_cast<std::size_t>(points.rows()),
                       static_cast<std::size_t>(points.outerStride()), sensor_to_world, tracks, empty_beams_clear);
}

// The scratch window around the sensor: `side` x `side` cells from (x0, y0).
struct OccupancyGrid::ScanWindow {
  int x0 = 0, y0 = 0, side = 0;
  std::size_t cells() const { return raster_size(side, side); }
  // The row-major slot of the window cell (lx, ly), both in [0, side).
  std::size_t slot(int lx, int ly) const { return raster_offset(lx, ly, side); }
};

template <class Scalar>
IntegrateStats OccupancyGrid::integrate_raw(const Scalar* xyz, std::size_t n, std::size_t stride,
                                            const Eigen::Isometry3d& sensor_to_world,
                                            const Tracks& tracks, bool empty_beams_clear) {
  const Vec2 sensor = sensor_to_world.translation().head<2>();
  const double sensor_z = sensor_to_world.translation().z();
  if (!within_reach(sensor) || !std::isfinite(sensor_z) || std::abs(sensor_z) > kMaxCoordinate) {
    throw std::invalid_argument("grid integrate: the sensor at (" + std::to_string(sensor.x()) + ", " +
                                std::to_string(sensor.y()) + ", " + std::to_string(sensor_z) +
                                ") m is not finite or beyond the grid's reach of +-" + std::to_string(reach()) +
                                " m from its origin: is the pose right?");
  }
  // A rotation within float rounding of a pose built from float data (ROS quaternions).
  const Eigen::Matrix3d rotation = sensor_to_world.linear();
  const double off_rotation = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!rotation.allFinite() || off_rotation > 1e-3) {
    throw std::invalid_argument("grid integrate: the sensor pose's rotation is not finite or not a rotation: "
                                "is the pose right?");
  }
  IntegrateStats stats;
  stats.cells_vacated = update_tracks(tracks);
  const BeamScan scan = project_to_beams(xyz, n, stride, sensor_to_world, config_.beam_config(), !empty_beams_clear);
  stats.scan = scan.stats;
  const Eigen::Vector2i sensor_cell = cell_of(scan.origin);
  const ScanWindow win = scan_window(sensor_cell);
  trace_beams(scan, sensor_cell, win);
  apply_marks(win, stats);
  return stats;
}

// The window holds every cell a beam can reach: max_range plus a cell of slack for the
// rounding of the end cell.
OccupancyGrid::ScanWindow OccupancyGrid::scan_window(const Eigen::Vector2i& sensor_cell) {
  const int half = static_cast<int>(std::ceil(config_.max_range / config_.resolution)) + 2;
  ScanWindow win;
  win.side = 2 * half + 1;
  win.x0 = sensor_cell.x() - half;
  win.y0 = sensor_cell.y() - half;
  if (marks_.size() != win.cells()) marks_.assign(win.cells(), kUntouched);
  touched_.clear();
  return win;
}

void OccupancyGrid::mark(ScanWindow win, int cx, int cy, Mark value) {
  // Touched cells are kept as (row << 16 | column) in the window: no division to undo.
  const int lx = cx - win.x0;
  const int ly = cy - win.y0;
  std::uint8_t& m = marks_[win.slot(lx, ly)];
  if (m == kUntouched) touched_.push_back((static_cast<std::uint32_t>(ly) << 16) | static_cast<std::uint32_t>(lx));
  // A return wins over a pass-through from another beam of the same scan.
  if (value > m) m = value;
}

void OccupancyGrid::trace_beams(const BeamScan& scan, const Eigen::Vector2i& sensor_cell, ScanWindow win) {
  float nearest_proof = Beam::kNoReturn;
  for (std::size_t i = 0; i < scan.beams.size(); ++i) {
    const Beam& beam = scan.beams[i];
    // Without a return a beam clears only when the sensor could see: not past something
    // standing on it (blocked), not when the whole scan is dark (blinded), not where no
    // ray went (unseen, when asked for).
    const bool unseen = scan.unseen_found && !beam.seen;
    if (!beam.has_return() && (beam.blocked || scan.stats.blinded || unseen)) continue;
    const bool hit = beam.has_return();
    const bool proves = !scan.column_rule() || scan.clear_begin[i + 1] > scan.clear_begin[i];
    if (scan.column_rule() && proves && beam.seen) {
      nearest_proof = std::min(nearest_proof, scan.clear[scan.clear_begin[i]].lo);
    }
    if (!hit && !proves) continue;
    trace_beam(scan, i, hit, sensor_cell, win);
  }
  if (nearest_proof < Beam::kNoReturn) nearest_proof_ = nearest_proof;
}

void OccupancyGrid::trace_beam(const BeamScan& scan, std::size_t i, bool hit, const Eigen::Vector2i& sensor_cell,
                               ScanWindow win) {
  // Cell centres relative to the sensor, in cells: (c + 0.5 - origin / res).
  const float res = static_cast<float>(config_.resolution);
  const float origin_x = static_cast<float>(scan.origin.x() / config_.resolution - 0.5);
  const float origin_y = static_cast<float>(scan.origin.y() / config_.resolution - 0.5);
  const Eigen::Vector2i end_cell = cell_of(beam_end(scan, i, hit));
  bresenham(sensor_cell.x(), sensor_cell.y(), end_cell.x(), end_cell.y(), [&](int cx, int cy) {
    if (hit && cx == end_cell.x() && cy == end_cell.y()) {
      mark(win, cx, cy, kHit);
    } else if (!scan.column_rule()) {
      mark(win, cx, cy, kFree);
    } else {
      const float ex = static_cast<float>(cx) - origin_x, ey = static_cast<float>(cy) - origin_y;
      if (scan.clears(i, std::sqrt(ex * ex + ey * ey) * res)) mark(win, cx, cy, kFree);
    }
    return true;
  });
  // Each slab's own nearest return is a return too (the beam's nearest is one of them).
  for (int k = 0; k < scan.slabs && !scan.slab_hits.empty(); ++k) {
    const SlabHit& h = scan.slab_hit(i, k);
    if (h.range < Beam::kNoReturn) {
      const Eigen::Vector2i c = cell_of(Vec2(h.x, h.y));
      mark(win, c.x(), c.y(), kHit);
    }
  }
}

Vec2 OccupancyGrid::beam_end(const BeamScan& scan, std::size_t i, bool hit) const {
  const Beam& beam = scan.beams[i];
  if (hit) return Vec2(beam.end_x, beam.end_y);
  // Clear along the beam's centre, as far as the beam proved the band free.
  double reach = config_.max_range;
  if (scan.column_rule()) reach = std::min(reach, static_cast<double>(scan.clear[scan.clear_begin[i + 1] - 1].hi));
  return scan.origin + reach * beam_directions_[i];
}

// One update per touched cell: each scan is one measurement of each cell it saw.
void OccupancyGrid::apply_marks(ScanWindow win, IntegrateStats& stats) {
  const int tx_min = floor_div_tile(win.x0);
  const int ty_min = floor_div_tile(win.y0);
  const int tiles_x = floor_div_tile(win.x0 + win.side - 1) - tx_min + 1;
  const int tiles_y = floor_div_tile(win.y0 + win.side - 1) - ty_min + 1;
  std::vector<Tile*> window_tiles(raster_size(tiles_x, tiles_y), nullptr);
  const float l_free = static_cast<float>(config_.l_free);
  const float l_occ = static_cast<float>(config_.l_occ);
  const float l_init = static_cast<float>(config_.l_init);
  for (const std::uint32_t packed : touched_) {
    const int lx = static_cast<int>(packed & 0xffffu);
    const int ly = static_cast<int>(packed >> 16);
    std::uint8_t& m = marks_[win.slot(lx, ly)];
    const int cx = win.x0 + lx;
    const int cy = win.y0 + ly;
    Tile*& tile = window_tiles[raster_offset(floor_div_tile(cx) - tx_min, floor_div_tile(cy) - ty_min, tiles_x)];
    if (!tile) tile = &tile_for_cell(cx, cy, &stats.tiles_allocated);
    float& l = (*tile)[cell_index(cx, cy)];
    if (m == kHit) {
      // A return inside a cell that was vacated this very cycle is new evidence of a
      // static object: start it from l_init rather than from the reset floor, so walls
      // next to a person who walks away do not flicker out for several scans.
      if (vacated_this_cycle(cx, cy)) l = l_init;
      l = clamp(l + l_occ);
      ++stats.cells_occupied;
      if (track_cells_.covers(cell_key(cx, cy))) person_marks_.push_back(cell_key(cx, cy));
    } else {
      l = clamp(l + l_free);
      ++stats.cells_free;
    }
    m = kUntouched;
  }
  touched_.clear();
  sort_unique(person_marks_);
}

bool OccupancyGrid::vacated_this_cycle(int cx, int cy) const {
  return !vacated_now_.empty() && std::binary_search(vacated_now_.begin(), vacated_now_.end(), cell_key(cx, cy));
}

template IntegrateStats OccupancyGrid::integrate_raw<double>(const double*, std::size_t, std::size_t,
                                                             const Eigen::Isometry3d&, const Tracks&, bool);
template IntegrateStats OccupancyGrid::integrate_raw<float>(const float*, std::size_t, std::size_t,
                                                            const Eigen::Isometry3d&, const Tracks&, bool);

void OccupancyGrid::read_region(const CellBox& box, float* out, float unknown) const {
  if (box.empty()) return;
  std::fill(out, out + box.area(), unknown);
  for (int ty = floor_div_tile(box.y_min); ty <= floor_div_tile(box.y_max); ++ty) {
    for (int tx = floor_div_tile(box.x_min); tx <= floor_div_tile(box.x_max); ++tx) {
      const Tile* tile = find_tile(tx, ty);
      if (!tile) continue;
      const int cy0 = std::max(box.y_min, ty * kTileSize);
      const int cy1 = std::min(box.y_max, ty * kTileSize + kTileSize - 1);
      const int cx0 = std::max(box.x_min, tx * kTileSize);
      const int cx1 = std::min(box.x_max, tx * kTileSize + kTileSize - 1);
      for (int cy = cy0; cy <= cy1; ++cy) {
        const float* src = tile->data() + cell_index(cx0, cy);
        std::copy(src, src + (cx1 - cx0 + 1), out + box.offset(cx0, cy));
      }
    }
  }
}

void OccupancyGrid::write_region(const CellBox& box, const float* values) {
  for (int cy = box.y_min; cy <= box.y_max; ++cy) {
    for (int cx = box.x_min; cx <= box.x_max; ++cx) {
      const float v = values[box.offset(cx, cy)];
      if (!std::isnan(v)) set_logodds(cx, cy, v);
    }
  }
}

CellBox OccupancyGrid::allocated_bounds() const {
  if (tiles_.empty()) return {};
  int tx_min = INT32_MAX, ty_min = INT32_MAX, tx_max = INT32_MIN, ty_max = INT32_MIN;
  for (const auto& entry : tiles_) {
    const int tx = static_cast<int>(static_cast<std::uint32_t>(entry.first >> 32));
    const int ty = static_cast<int>(static_cast<std::uint32_t>(entry.first & 0xffffffffULL));
    tx_min = std::min(tx_min, tx);
    ty_min = std::min(ty_min, ty);
    tx_max = std::max(tx_max, tx);
    ty_max = std::max(ty_max, ty);
  }
  return {tx_min * kTileSize, ty_min * kTileSize, tx_max * kTileSize + kTileSize - 1,
          ty_max * kTileSize + kTileSize - 1};
}

std::size_t OccupancyGrid::memory_bytes() const {
  // Tile payloads plus a per-entry estimate for the hash index (node, key, pointer, bucket).
  constexpr std::size_t kIndexEntry = sizeof(std::uint64_t) + sizeof(void*) * 3;
  return tiles_.size() * (sizeof(Tile) + kIndexEntry) + tiles_.bucket_count() * sizeof(void*);
}

void OccupancyGrid::clear() {
  nearest_proof_ = 0.0;
  tiles_.clear();
  track_cells_ = TrackCells{};
  track_ids_.clear();
  person_marks_.clear();
  vacated_now_.clear();
}

}  // namespace memnav
