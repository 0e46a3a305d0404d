#include "memnav/mapping/beam_scan.hpp"

#include <cmath>

namespace memnav {

template <class Scalar>
BeamScan project_to_beams(const Scalar* xyz, std::size_t n, std::size_t stride,
                          const Eigen::Isometry3d& sensor_to_world, const BeamScanConfig& config, bool find_unseen) {
  BeamScan scan;
  const int num_beams = config.num_beams;
  scan.beams.assign(static_cast<std::size_t>(num_beams), Beam{Beam::kNoReturn, 0.0f, 0.0f});
  scan.origin = sensor_to_world.translation().head<2>();
  scan.unseen_found = find_unseen;
  ScanStats& stats = scan.stats;
  stats.points_in = n;

  // Single precision is ample inside one scan (sub-millimetre within 100 m) and lets the
  // compiler vectorise the transform.
  const Eigen::Matrix3f rotation = sensor_to_world.linear().cast<float>();
  const Eigen::Vector3f translation = sensor_to_world.translation().cast<float>();
  const float ox = translation.x();
  const float oy = translation.y();
  const float z_min = static_cast<float>(config.z_min);
  const float z_max = static_cast<float>(config.z_max);
  const float min_range2 = static_cast<float>(config.min_range * config.min_range);
  const float bins_per_rad = static_cast<float>(num_beams / (2.0 * M_PI));
  const float pi = static_cast<float>(M_PI);

  for (std::size_t i = 0; i < n; ++i) {
    const Scalar* p = xyz + i * stride;
    const float px = static_cast<float>(p[0]);
    const float py = static_cast<float>(p[1]);
    const float pz = static_cast<float>(p[2]);
    if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
      ++stats.non_finite;
      continue;
    }
    const float wz = rotation(2, 0) * px + rotation(2, 1) * py + rotation(2, 2) * pz + translation.z();
    const float wx = rotation(0, 0) * px + rotation(0, 1) * py + rotation(0, 2) * pz + ox;
    const float wy = rotation(1, 0) * px + rotation(1, 1) * py + rotation(1, 2) * pz + oy;
    const float dx = wx - ox;
    const float dy = wy - oy;
    const float r2 = dx * dx + dy * dy;
    stats.seeing += r2 >= min_range2;
    const bool in_band = wz >= z_min && wz <= z_max;
    if (!in_band && !find_unseen) {
      ++stats.out_of_band;
      continue;
    }
    int bin = static_cast<int>((fast_atan2(dy, dx) + pi) * bins_per_rad);
    if (bin >= num_beams) bin = num_beams - 1;  // atan2 == pi exactly
    if (bin < 0) bin = 0;
    Beam& beam = scan.beams[static_cast<std::size_t>(bin)];
    beam.seen = true;
    if (!in_band) {
      ++stats.out_of_band;
      continue;
    }
    if (r2 < min_range2) {
      ++stats.too_close;
      beam.blocked = true;
      continue;
    }
    if (r2 < beam.range) {  // range holds the squared range until the end of the loop
      beam.range = r2;
      beam.end_x = wx;
      beam.end_y = wy;
    }
    ++stats.used;
  }

  stats.blinded = stats.seeing < static_cast<std::size_t>(config.min_scan_points);
  const float max_range = static_cast<float>(config.max_range);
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
    if (beam.range <= max_range) {
      ++stats.beams_hit;
    } else {
      ++stats.beams_clear;
    }
  }
  return scan;
}

template BeamScan project_to_beams<double>(const double*, std::size_t, std::size_t,
                                           const Eigen::Isometry3d&, const BeamScanConfig&, bool);
template BeamScan project_to_beams<float>(const float*, std::size_t, std::size_t,
                                          const Eigen::Isometry3d&, const BeamScanConfig&, bool);

}  // namespace memnav
