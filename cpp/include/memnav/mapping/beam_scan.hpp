#pragma once
// Turns one 3-D LiDAR scan into N planar beams (paper Sec. III-C): drop non-finite points,
// keep the world-frame height band, project to xy and keep the nearest return per beam.
//
// With the band cut into several height slabs, each beam also finds the planar ranges over
// which its rays proved the whole band free: a range where every slab was crossed by some
// ray before it returned. A ray that passes under a table top crosses only the slabs below
// the top, so it proves nothing about the cells under the top (the grid's overhang rule).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "memnav/core/fast_atan2.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

/// The grid's keys that shape the beams, as GridConfig::beam_config() hands them over
/// (meanings and ranges in GridConfig's settings).
struct BeamScanConfig {
  BeamScanConfig(int num_beams, double z_min, double z_max, int z_slabs, double min_range, double max_range,
                 int min_scan_points)
      : num_beams(num_beams), z_min(z_min), z_max(z_max), z_slabs(z_slabs), min_range(min_range),
        max_range(max_range), min_scan_points(min_scan_points) {}
  int num_beams;
  double z_min;
  double z_max;
  int z_slabs;  ///< 1: the planar rule (a beam clears up to its nearest return); more: the column rule
  double min_range;
  double max_range;
  int min_scan_points;
};

/// Counts of what happened to the points of one scan.
struct ScanStats {
  std::size_t points_in = 0;
  std::size_t non_finite = 0;     ///< NaN or Inf in any coordinate, dropped
  std::size_t out_of_band = 0;    ///< outside [z_min, z_max] in the world frame
  std::size_t too_close = 0;      ///< planar range below min_range
  std::size_t used = 0;           ///< binned into a beam
  /// At max_range or beyond along their ray: no return (see within_max_range), only a ray
  /// that crossed the band's slabs.
  std::size_t no_return = 0;
  std::size_t beams_hit = 0;      ///< beams with a return within max_range
  std::size_t beams_clear = 0;    ///< beams with no return within max_range
  std::size_t beams_blocked = 0;  ///< beams with only returns nearer than min_range: they clear nothing
  /// Beams into which no point fell at any height, counted when asked for (see
  /// project_to_beams): no ray covered them, so they clear nothing.
  std::size_t beams_unseen = 0;
  /// Points at any height at least min_range away, in the band or not (the floor counts),
  /// no returns at max_range included: the sensor looked past its own body.
  std::size_t seeing = 0;
  /// Returns at any height nearer than min_range: the robot's own body, or something that
  /// covers the sensor.
  std::size_t covering = 0;
  /// Something covers the sensor (a person walking through the robot), so no beam without a
  /// return clears anything: fewer than min_scan_points seeing returns, and more covering
  /// ones or no finite point at all. Few returns and fewer covering is open space, whose
  /// beams without a return clear.
  bool blinded = false;
};

/// Nearest return of one beam within max_range, in the world xy plane.
struct Beam {
  float range = 0.0f;  ///< planar distance from the sensor [m]; kNoReturn when none
  float end_x = 0.0f;  ///< world x of the return [m] (undefined when no return)
  float end_y = 0.0f;  ///< world y of the return [m]
  /// Something in the height band nearer than min_range: the sensor is blocked (a person
  /// standing over it), so the beam saw nothing beyond; without a return it clears nothing.
  bool blocked = false;
  /// A point at some height fell into the beam.
  bool seen = false;
  bool has_return() const { return range < kNoReturn; }
  static constexpr float kNoReturn = 3.0e38f;
};

/// Whether a point `range` [m] from the sensor along its ray is a return: only nearer than
/// `max_range`. A point at max_range (to 1 mm) is how a driver reports a ray that saw
/// nothing (its range_max); like one beyond it, its ray only crosses the band. Along the
/// ray, not in the plane: a ring a degree above level that saw nothing reaches the band's
/// top only at max_range, where its planar range falls short of max_range.
inline bool within_max_range(float range, double max_range) { return range < max_range - 1e-3; }

/// Planar ranges lo <= s < hi from the sensor [m].
struct RangeInterval {
  float lo = 0.0f, hi = 0.0f;
};

/// The nearest return of one beam within one height slab (column rule).
struct SlabHit {
  float range = Beam::kNoReturn;  ///< planar distance from the sensor [m]; kNoReturn when none
  float x = 0.0f, y = 0.0f;       ///< world xy of the return [m]
};

struct BeamScan {
  Vec2 origin = Vec2::Zero();  ///< sensor position in the world xy plane [m]
  bool unseen_found = false;   ///< project_to_beams' find_unseen: beams no point fell into clear nothing
  std::vector<Beam> beams;     ///< beam i covers bearings [-pi + i*2pi/N, -pi + (i+1)*2pi/N)
  /// Under the column rule, beam i's nearest return in slab k at i * slabs + k: a wall seen
  /// under a table is marked although the table's edge is the beam's nearest return.
  int slabs = 1;
  std::vector<SlabHit> slab_hits;
  SlabHit& slab_hit(std::size_t beam, int slab) { return slab_hits[beam * static_cast<std::size_t>(slabs) + slab]; }
  const SlabHit& slab_hit(std::size_t beam, int slab) const {
    return slab_hits[beam * static_cast<std::size_t>(slabs) + slab];
  }
  /// Under the column rule, where beam i's rays proved the whole band free: the sorted,
  /// disjoint intervals clear[clear_begin[i]] .. clear[clear_begin[i + 1] - 1]; empty when
  /// some slab was never crossed. Under the planar rule (no intervals kept) everywhere.
  std::vector<RangeInterval> clear;
  std::vector<std::uint32_t> clear_begin;
  bool column_rule() const { return !clear_begin.empty(); }
  /// Whether beam i proved the band free at planar range s [m].
  bool clears(std::size_t i, float s) const {
    if (!column_rule()) return true;
    for (std::uint32_t k = clear_begin[i]; k < clear_begin[i + 1]; ++k) {
      if (s >= clear[k].lo && s < clear[k].hi) return true;
    }
    return false;
  }
  ScanStats stats;
};

/// World bearing of the centre of beam i of num_beams [rad].
inline double beam_bearing(int i, int num_beams) {
  return -M_PI + (static_cast<double>(i) + 0.5) * (2.0 * M_PI / num_beams);
}



/// Bins points given in the sensor frame. `xyz` holds n points with `stride` values between
/// consecutive points (3 for an N x 3 array, 4 for pcl::PointXYZ). Every point, in the band
/// or not, marks its beam seen and, under the column rule, the slabs its ray crossed. With
/// `find_unseen` a beam no point fell into clears nothing: a de-skewed sweep taken while the
/// robot turned against the spin leaves a sector no ray covered, which must not count as
/// seen free.
template <class Scalar>
BeamScan project_to_beams(const Scalar* xyz, std::size_t n, std::size_t stride,
                          const Eigen::Isometry3d& sensor_to_world, const BeamScanConfig& config,
                          bool find_unseen = false);

}  // namespace memnav
