#include "memnav/mapping/beam_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace memnav {

namespace {

using Intervals = std::vector<RangeInterval>;

// a := a intersected with the sorted, disjoint b[0 .. n), a sorted and disjoint too.
void intersect(Intervals& a, const RangeInterval* b, int n, Intervals& scratch) {
  scratch.clear();
  for (std::size_t i = 0, j = 0; i < a.size() && j < static_cast<std::size_t>(n);) {
    const float lo = std::max(a[i].lo, b[j].lo), hi = std::min(a[i].hi, b[j].hi);
    if (lo < hi) scratch.push_back({lo, hi});
    (a[i].hi < b[j].hi) ? ++i : ++j;
  }
  a.swap(scratch);
}

// The planar ranges over which the rays of each beam crossed each height slab, as sorted,
// disjoint intervals per beam and slab, and from them where each beam proved the whole band
// free.
class SlabCrossings {
 public:
  // Disjoint crossings kept per beam and slab. Neighbouring rings' crossings overlap, so a
  // slab's crossings merge into a few; past this many a new disjoint one is dropped, which
  // only proves less free.
  static constexpr int kMaxSpans = 8;

  SlabCrossings(const BeamScanConfig& config, float sensor_z)
      : slabs_(config.z_slabs),
        z_min_(static_cast<float>(config.z_min)),
        slab_height_(static_cast<float>((config.z_max - config.z_min) / config.z_slabs)),
        sensor_z_(sensor_z),
        lists_(scratch()) {
    if (slabs_ < 2) return;  // the planar rule needs no crossings
    lists_.assign(static_cast<std::size_t>(config.num_beams) * static_cast<std::size_t>(slabs_), SpanList{});
  }

  // The slab of height z, or -1 below the band and slabs_ above it (clamped before the
  // conversion, which a height far outside the band would overflow).
  int slab_of(float z) const {
    const float k = std::floor((z - z_min_) * (1.0f / slab_height_));
    return static_cast<int>(std::clamp(k, -1.0f, static_cast<float>(slabs_)));
  }

  // The straight ray from the sensor to a point `range` away in the plane at height z lies in
  // each slab between the two heights over one interval of planar range.
  void add_ray(int beam, float range, float z) {
    const float dz = z - sensor_z_;
    const float lowest = std::min(z, sensor_z_), highest = std::max(z, sensor_z_);
    const int k_lo = std::max(0, slab_of(lowest));
    const int k_hi = std::min(slabs_ - 1, slab_of(highest));
    const bool level = std::abs(dz) < 1e-6f;
    const float range_per_z = level ? 0.0f : range / dz;
    SpanList* lists = lists_.data() + static_cast<std::size_t>(beam) * static_cast<std::size_t>(slabs_);
    for (int k = k_lo; k <= k_hi; ++k) {
      float lo = 0.0f, hi = range;
      if (!level) {
        const float bottom = z_min_ + static_cast<float>(k) * slab_height_;
        const float a = (bottom - sensor_z_) * range_per_z, b = (bottom + slab_height_ - sensor_z_) * range_per_z;
        lo = std::max(0.0f, std::min(a, b));
        hi = std::min(range, std::max(a, b));
        if (lo >= hi) continue;
      }
      lists[k].insert({lo, hi});
    }
  }

  // Per beam, where every slab that some ray of the scan crossed was crossed by a ray of
  // this beam: the intersection over those slabs of the beam's crossings. Slabs no ray of
  // the scan crossed are ones this sensor cannot see (a 2-D LiDAR's, those above an open
  // sky) and take no part. A beam no point fell into keeps [0, inf): whether it clears is
  // the grid's call.
  void clear_intervals(BeamScan& scan) const {
    const std::size_t beams = scan.beams.size(), slabs = static_cast<std::size_t>(slabs_);
    std::vector<bool> observable(slabs, false);
    for (std::size_t i = 0; i < lists_.size(); ++i) {
      if (lists_[i].n > 0) observable[i % slabs] = true;
    }
    scan.clear_begin.assign(beams + 1, 0);
    scan.clear.clear();
    Intervals result, scratch;
    for (std::size_t b = 0; b < beams; ++b) {
      result.assign(1, {0.0f, std::numeric_limits<float>::infinity()});
      for (std::size_t k = 0; k < slabs && scan.beams[b].seen && !result.empty(); ++k) {
        if (observable[k]) intersect(result, lists_[b * slabs + k].spans, lists_[b * slabs + k].n, scratch);
      }
      scan.clear.insert(scan.clear.end(), result.begin(), result.end());
      scan.clear_begin[b + 1] = static_cast<std::uint32_t>(scan.clear.size());
    }
  }

 private:
  // Sorted, disjoint crossings of one beam and slab.
  struct SpanList {
    RangeInterval spans[kMaxSpans];
    int n = 0;
    void insert(RangeInterval s) {
      // The spans [first, last) overlap or touch s: they merge into it.
      int first = 0;
      while (first < n && spans[first].hi < s.lo) ++first;
      int last = first;
      while (last < n && spans[last].lo <= s.hi) {
        s.lo = std::min(s.lo, spans[last].lo);
        s.hi = std::max(s.hi, spans[last].hi);
        ++last;
      }
      if (last == first && n == kMaxSpans) return;
      const int shift = 1 - (last - first);  // how far the spans after them move
      if (shift > 0) {
        for (int i = n - 1; i >= last; --i) spans[i + shift] = spans[i];
      } else if (shift < 0) {
        for (int i = last; i < n; ++i) spans[i + shift] = spans[i];
      }
      spans[first] = s;
      n += shift;
    }
  };
  // Reused from scan to scan: fresh memory per scan costs its page faults.
  static std::vector<SpanList>& scratch() {
    thread_local std::vector<SpanList> lists;
    return lists;
  }

  int slabs_;
  float z_min_, slab_height_, sensor_z_;
  std::vector<SpanList>& lists_;
};

// Points of one chunk of the scan in the world frame, and their beams: a branch-free pass
// that the compiler vectorises.
struct PointChunk {
  static constexpr std::size_t kSize = 512;
  float x[kSize], y[kSize], z[kSize], r2[kSize], range[kSize], ray[kSize];  // range: planar; ray: along it
  int bin[kSize];
  bool finite[kSize];
};

template <class Scalar>
void transform_chunk(const Scalar* xyz, std::size_t m, std::size_t stride, const Eigen::Matrix3f& rotation,
                     const Eigen::Vector3f& translation, int num_beams, PointChunk& c) {
  // Gathered first, so that the arithmetic runs over contiguous arrays.
  for (std::size_t j = 0; j < m; ++j) {
    const Scalar* p = xyz + j * stride;
    c.x[j] = static_cast<float>(p[0]);
    c.y[j] = static_cast<float>(p[1]);
    c.z[j] = static_cast<float>(p[2]);
  }
  const float bins_per_rad = static_cast<float>(num_beams / (2.0 * M_PI));
  const float pi = static_cast<float>(M_PI);
  // Larger coordinates count as not finite: within 1e18 m the rotation, the squared ranges
  // and the bearing stay finite in float, where a point near float's maximum overflows them.
  const float largest = 1e18f;
  const float r00 = rotation(0, 0), r01 = rotation(0, 1), r02 = rotation(0, 2);
  const float r10 = rotation(1, 0), r11 = rotation(1, 1), r12 = rotation(1, 2);
  const float r20 = rotation(2, 0), r21 = rotation(2, 1), r22 = rotation(2, 2);
  const float tx = translation.x(), ty = translation.y(), tz = translation.z();
  const int last_bin = num_beams - 1;
  for (std::size_t j = 0; j < m; ++j) {
    float px = c.x[j], py = c.y[j], pz = c.z[j];
    // fabs(NaN) <= largest is false, as is fabs(Inf) <= largest.
    const bool finite = (std::fabs(px) <= largest) & (std::fabs(py) <= largest) & (std::fabs(pz) <= largest);
    px = finite ? px : 0.0f;
    py = finite ? py : 0.0f;
    pz = finite ? pz : 0.0f;
    const float wx = r00 * px + r01 * py + r02 * pz + tx;
    const float wy = r10 * px + r11 * py + r12 * pz + ty;
    c.z[j] = r20 * px + r21 * py + r22 * pz + tz;
    c.x[j] = wx;
    c.y[j] = wy;
    const float dx = wx - tx, dy = wy - ty;
    const float r2 = dx * dx + dy * dy;
    const float dz = c.z[j] - tz;
    c.r2[j] = r2;
    c.range[j] = std::sqrt(r2);
    c.ray[j] = std::sqrt(r2 + dz * dz);
    const int bin = static_cast<int>((fast_atan2(dy, dx) + pi) * bins_per_rad);
    c.bin[j] = std::min(std::max(bin, 0), last_bin);  // atan2 == pi exactly gives num_beams
    c.finite[j] = finite;
  }
}

// Bins the points of one scan into its beams: each beam's nearest return in the band and,
// under the column rule, each slab's nearest return and the slabs its rays crossed.
class PointBinner {
 public:
  PointBinner(const BeamScanConfig& config, bool find_unseen, float sensor_z, BeamScan& scan)
      : config_(config),
        scan_(scan),
        z_min_(static_cast<float>(config.z_min)),
        z_max_(static_cast<float>(config.z_max)),
        min_range2_(static_cast<float>(config.min_range * config.min_range)),
        max_range_(config.max_range),
        per_slab_(static_cast<float>(config.z_slabs / (config.z_max - config.z_min))),
        column_rule_(config.z_slabs > 1),
        bin_every_point_(column_rule_ || find_unseen),
        crossings_(config, sensor_z) {
    if (!column_rule_) return;
    scan.slabs = config.z_slabs;
    scan.slab_hits.assign(scan.beams.size() * static_cast<std::size_t>(config.z_slabs), SlabHit{});
  }

  void add(const PointChunk& c, std::size_t j) {
    ScanStats& stats = scan_.stats;
    if (!c.finite[j]) {
      ++stats.non_finite;
      return;
    }
    const float wz = c.z[j], r2 = c.r2[j];
    const bool beyond_min = r2 >= min_range2_;
    stats.seeing += beyond_min;
    stats.covering += !beyond_min;
    const int bin = c.bin[j];
    Beam& beam = scan_.beams[static_cast<std::size_t>(bin)];
    if (!within_max_range(c.ray[j], max_range_)) {
      // A ray that saw nothing to max_range: the sensor looked into its beam, and the ray
      // crossed the band's slabs on its way.
      ++stats.no_return;
      beam.seen = true;
      if (column_rule_) crossings_.add_ray(bin, c.range[j], wz);
      return;
    }
    const bool in_band = wz >= z_min_ && wz <= z_max_;
    // Points outside the band still cross it on their way (the floor's, the ceiling's).
    if (!in_band && !bin_every_point_) {
      ++stats.out_of_band;
      return;
    }
    beam.seen = true;
    // Nearer than min_range is the robot itself: its rays prove nothing.
    if (column_rule_ && beyond_min) crossings_.add_ray(bin, c.range[j], wz);
    if (!in_band) {
      ++stats.out_of_band;
      return;
    }
    if (!beyond_min) {
      ++stats.too_close;
      beam.blocked = true;
      return;
    }
    if (r2 < beam.range) {  // range holds the squared range until finish_beams()
      beam.range = r2;
      beam.end_x = c.x[j];
      beam.end_y = c.y[j];
    }
    if (column_rule_) {
      const int k = std::min(config_.z_slabs - 1, static_cast<int>((wz - z_min_) * per_slab_));
      SlabHit& hit = scan_.slab_hit(static_cast<std::size_t>(bin), k);
      if (c.range[j] < hit.range) hit = {c.range[j], c.x[j], c.y[j]};
    }
    ++stats.used;
  }

  void finish() {
    if (column_rule_) crossings_.clear_intervals(scan_);
  }

 private:
  const BeamScanConfig& config_;
  BeamScan& scan_;
  float z_min_, z_max_, min_range2_;
  double max_range_;
  float per_slab_;
  bool column_rule_, bin_every_point_;
  SlabCrossings crossings_;
};

// Each beam's range from squared to planar [m], and the beams counted by what they saw.
void finish_beams(BeamScan& scan, bool find_unseen) {
  ScanStats& stats = scan.stats;
  for (Beam& beam : scan.beams) {
    if (!beam.has_return()) {
      if (beam.blocked) {
        ++stats.beams_blocked;
      } else if (find_unseen && !beam.seen) {
        ++stats.beams_unseen;
      } else {
        ++stats.beams_clear;
      }
      continue;
    }
    beam.range = std::sqrt(beam.range);
    ++stats.beams_hit;
  }
}

}  // namespace

template <class Scalar>
BeamScan project_to_beams(const Scalar* xyz, std::size_t n, std::size_t stride,
                          const Eigen::Isometry3d& sensor_to_world, const BeamScanConfig& config, bool find_unseen) {
  BeamScan scan;
  scan.beams.assign(static_cast<std::size_t>(config.num_beams), Beam{Beam::kNoReturn, 0.0f, 0.0f});
  scan.origin = sensor_to_world.translation().head<2>();
  scan.unseen_found = find_unseen;
  scan.stats.points_in = n;
  // Single precision is ample inside one scan (sub-millimetre within 100 m) and lets the
  // compiler vectorise the transform.
  const Eigen::Matrix3f rotation = sensor_to_world.linear().cast<float>();
  const Eigen::Vector3f translation = sensor_to_world.translation().cast<float>();
  PointBinner binner(config, find_unseen, translation.z(), scan);
  PointChunk chunk;
  for (std::size_t base = 0; base < n; base += PointChunk::kSize) {
    const std::size_t m = std::min(PointChunk::kSize, n - base);
    transform_chunk(xyz + base * stride, m, stride, rotation, translation, config.num_beams, chunk);
    for (std::size_t j = 0; j < m; ++j) binner.add(chunk, j);
  }
  const ScanStats& st = scan.stats;
  scan.stats.blinded = st.seeing < static_cast<std::size_t>(config.min_scan_points) &&
                       (st.covering > st.seeing || st.seeing + st.covering == 0);
  binner.finish();
  finish_beams(scan, find_unseen);
  return scan;
}

template BeamScan project_to_beams<double>(const double*, std::size_t, std::size_t,
                                           const Eigen::Isometry3d&, const BeamScanConfig&, bool);
template BeamScan project_to_beams<float>(const float*, std::size_t, std::size_t,
                                          const Eigen::Isometry3d&, const BeamScanConfig&, bool);

}  // namespace memnav
