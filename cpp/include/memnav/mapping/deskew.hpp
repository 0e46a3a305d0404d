#pragma once
// De-skewing a LiDAR sweep. A spinning LiDAR takes its returns over a whole revolution
// while the robot moves; each comes in the sensor frame of its own instant. Turning at
// 2 rad/s, a 10 Hz sweep ends 11 degrees from where it began, which puts a wall 5 m away
// up to a metre off. Here every point is moved into the frame of the sweep's end, with the
// sensor taken to move at a constant planar twist (speed and turn rate) from its start
// pose to its end pose: for a unicycle holding its command over the sweep, that is its
// exact path. Heights are kept: the sensor is taken to stay level.

#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

/// The sensor's pose at `fraction` (0: the sweep's start, 1: its end) in the frame of its
/// end pose, moving at a constant twist from `start`, the start pose in that frame.
Pose2 sweep_pose(const Pose2& start, double fraction);

/// `points` (sensor frame at each point's instant; point i taken at `fraction[i]` of the
/// sweep) in the sensor frame at the sweep's end. Throws std::invalid_argument when the
/// sizes differ or a fraction lies outside [0, 1].
PointsXYZ deskew(const Eigen::Ref<const PointsXYZ>& points, const Eigen::Ref<const Eigen::VectorXd>& fraction,
                 const Pose2& start);

}  // namespace memnav
