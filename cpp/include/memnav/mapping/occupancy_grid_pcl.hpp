#pragma once
// PCL entry point for the grid, so a ROS node can hand over a pcl::PointCloud (from
// pcl_conversions) without copying it into an N x 3 array.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "memnav/mapping/occupancy_grid.hpp"

namespace memnav {

/// Integrates a cloud given in the sensor frame; see OccupancyGrid::integrate.
IntegrateStats integrate_cloud(OccupancyGrid& grid, const pcl::PointCloud<pcl::PointXYZ>& cloud,
                               const Eigen::Isometry3d& sensor_to_world, const Tracks& tracks);

}  // namespace memnav
