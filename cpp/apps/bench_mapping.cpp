// C++ timing of the mapping hot paths without the Python layer: beam binning alone and
// the whole integrate(), for a synthetic 32 x 1024 scan of a 12 x 8 m room with pillars.
// Prints median and p99 in microseconds. bench/bench_mapping.py is the full benchmark.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "memnav/mapping/beam_scan.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

namespace {

using memnav::PointsXYZ;

PointsXYZ room_scan(int channels, int columns) {
  PointsXYZ points(channels * columns, 3);
  int k = 0;
  for (int c = 0; c < channels; ++c) {
    const double elevation = (-22.5 + 45.0 * c / (channels - 1)) * M_PI / 180.0;
    for (int j = 0; j < columns; ++j) {
      const double a = -M_PI + (j + 0.5) * 2.0 * M_PI / columns;
      // Distance to the walls of a 12 x 8 m room centred on the sensor.
      const double tx = std::abs(std::cos(a)) > 1e-9 ? 6.0 / std::abs(std::cos(a)) : 1e9;
      const double ty = std::abs(std::sin(a)) > 1e-9 ? 4.0 / std::abs(std::sin(a)) : 1e9;
      double r = std::min(tx, ty) * (1.0 + 0.02 * std::sin(7 * a));
      double z = r * std::tan(elevation);
      if (z < -0.5) {  // floor hit
        r = -0.5 / std::tan(elevation);
        z = -0.5;
      }
      points.row(k++) << r * std::cos(a), r * std::sin(a), z;
    }
  }
  return points;
}

template <class F>
void report(const char* name, F&& fn, int repeats) {
  std::vector<double> us(static_cast<std::size_t>(repeats));
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    us[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(us.begin(), us.end());
  std::printf("| %s | %.1f | %.1f |\n", name, us[us.size() / 2], us[us.size() * 99 / 100]);
}

}  // namespace

int main() {
  const PointsXYZ scan = room_scan(32, 1024);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() << 0.3, 0.2, 0.5;
  memnav::OccupancyGrid grid;
  const memnav::Tracks none;
  grid.integrate(scan, pose, none);
  std::printf("| case (%ld points) | median [us] | p99 [us] |\n|---|---|---|\n", static_cast<long>(scan.rows()));
  report("beam binning", [&] {
    auto beams = memnav::project_to_beams(scan.data(), static_cast<std::size_t>(scan.rows()), 3, pose,
                                          grid.config().beam_config());
    if (beams.beams.empty()) std::puts("");
  }, 2000);
  report("integrate", [&] { grid.integrate(scan, pose, none); }, 2000);
  memnav::GridConfig near;
  near.max_range = 0.3;
  near.min_range = 0.1;
  memnav::OccupancyGrid tiny(near);
  const PointsXYZ empty(0, 3);
  report("integrate, no points, max_range 0.3 m (fixed cost)", [&] { tiny.integrate(empty, pose, none); }, 2000);
  report("integrate, max_range 0.3 m (binning + fixed cost)", [&] { tiny.integrate(scan, pose, none); }, 2000);
  return 0;
}
