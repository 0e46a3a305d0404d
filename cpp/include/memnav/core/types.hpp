#pragma once
// Plain value types shared by every module. Units SI, angles in radians, world frame as
// REP-103 (x forward, y left, z up) anchored at the robot's start pose.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace memnav {

/// The farthest from the origin, in x and in y [m], that a position, a goal or a field's
/// point may lie: beyond the Earth's circumference, where no map frame reaches (UTM
/// northings stay under 1e7 m), and far below where differences and squared distances
/// overflow to inf and NaN.
constexpr double kMaxCoordinate = 1e8;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// N x 3 points, one row per point, in metres. Row-major so a C-contiguous numpy array
/// maps onto it without a copy.
using PointsXYZ = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// N x 2 points in the world xy plane, in metres.
using PointsXY = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// A planar pose: position [m] and heading [rad] in the world's xy plane.
struct Pose2 {
  Vec2 position = Vec2::Zero();
  double yaw = 0.0;
};

/// A tracked dynamic obstacle (a person, usually) in the world frame.
struct Track {
  int id = -1;
  Vec2 position = Vec2::Zero();  ///< centre [m]
  Vec2 velocity = Vec2::Zero();  ///< [m/s]
  double radius = 0.3;           ///< footprint radius [m]
};

using Tracks = std::vector<Track>;

}  // namespace memnav
