#include "memnav/mapping/occupancy_grid_pcl.hpp"

namespace memnav {

IntegrateStats integrate_cloud(OccupancyGrid& grid, const pcl::PointCloud<pcl::PointXYZ>& cloud,
                               const Eigen::Isometry3d& sensor_to_world, const Tracks& tracks) {
  static_assert(sizeof(pcl::PointXYZ) % sizeof(float) == 0, "pcl::PointXYZ is an array of floats");
  constexpr std::size_t kStride = sizeof(pcl::PointXYZ) / sizeof(float);
  const float* data = cloud.empty() ? nullptr : cloud.points.front().data;
  return grid.integrate_raw(data, cloud.size(), kStride, sensor_to_world, tracks);
}

}  // namespace memnav
