// libFuzzer target: OccupancyGrid::integrate with arbitrary scans, sensor poses and tracks.
// A scan is either refused with std::invalid_argument or integrated; either way every cell
// stays finite and within [l_min, l_max].
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "fuzz_input.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

using memnav::fuzz::FuzzInput;

namespace {

memnav::PointsXYZ scan_of(FuzzInput& in) {
  const int n = in.integer(0, 600);
  memnav::PointsXYZ points(n, 3);
  for (int i = 0; i < n; ++i) {
    points(i, 0) = in.value(-15.0, 15.0);
    points(i, 1) = in.value(-15.0, 15.0);
    points(i, 2) = in.value(-1.0, 2.0);
  }
  return points;
}

Eigen::Isometry3d pose_of(FuzzInput& in) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(in.value(-4.0, 4.0), Eigen::Vector3d::UnitZ()));
  if (in.flag()) T.rotate(Eigen::AngleAxisd(in.value(-0.3, 0.3), Eigen::Vector3d::UnitX()));
  T.translation() = Eigen::Vector3d(in.value(-50.0, 50.0), in.value(-50.0, 50.0), in.value(0.0, 1.5));
  return T;
}

memnav::Tracks tracks_of(FuzzInput& in) {
  memnav::Tracks tracks(static_cast<std::size_t>(in.integer(0, 4)));
  for (memnav::Track& t : tracks) {
    t.id = in.integer(-2, 5);
    t.position = memnav::Vec2(in.value(-20.0, 20.0), in.value(-20.0, 20.0));
    t.velocity = memnav::Vec2(in.value(-2.0, 2.0), in.value(-2.0, 2.0));
    t.radius = in.value(0.0, 1.0);
  }
  return tracks;
}

void check_cells(const memnav::OccupancyGrid& grid) {
  const memnav::CellBox box = grid.allocated_bounds();
  if (box.empty()) return;
  if (box.area() > (1u << 26)) memnav::fuzz::violated("the allocated grid spans over 2^26 cells");
  std::vector<float> cells(box.area());
  grid.read_region(box, cells.data(), static_cast<float>(grid.config().l_init));
  for (const float l : cells) {
    if (!std::isfinite(l) || l < grid.config().l_min - 1e-6 || l > grid.config().l_max + 1e-6) {
      memnav::fuzz::violated("a cell's log-odds is not finite or outside [l_min, l_max]");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  memnav::GridConfig config;
  config.z_slabs = in.integer(1, 4);
  config.resolution = in.flag() ? 0.05 : 0.1;
  memnav::OccupancyGrid grid(config);
  const int scans = in.integer(1, 4);
  for (int k = 0; k < scans; ++k) {
    const memnav::PointsXYZ points = scan_of(in);
    const Eigen::Isometry3d pose = pose_of(in);
    const memnav::Tracks tracks = tracks_of(in);
    try {
      grid.integrate(points, pose, tracks, in.flag());
    } catch (const std::invalid_argument&) {
      // A refused scan: the grid must be as it was, which check_cells cannot see, but a
      // half-written cell would show as out of range.
    }
    check_cells(grid);
  }
  return 0;
}
