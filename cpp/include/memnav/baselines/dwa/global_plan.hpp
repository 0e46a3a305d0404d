#pragma once
// The global plan DWB follows, and the part of it the critics see.
//
// Nav2 hands DWB a path from its planner server. Here that is the route memnav's planner
// made over the remembered grid when the navigator has one, else the straight line from the
// robot to the target (remade every replan_period, as Nav2's default behaviour tree replans
// at 1 Hz). Either way the plan is a polyline resampled to poses at the costmap's
// resolution. DWB hands the critics the stretch of it near the robot (transformGlobalPlan):
// from the first pose within `reach` of the robot (the poses before it are dropped from the
// plan for good) to the last before the first pose farther than `reach`.

#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

class GlobalPlan {
 public:
  /// The polyline through `waypoints` [m] (at least one), as poses `spacing` [m] apart
  /// along each segment, every waypoint kept, the last one last.
  GlobalPlan(const std::vector<Vec2>& waypoints, double spacing);
  /// The straight plan from `start` to `target` [m].
  GlobalPlan(const Vec2& start, const Vec2& target, double spacing) : GlobalPlan({start, target}, spacing) {}

  /// The poses within `reach` [m] of `robot`, in order, pruning the plan's passed part;
  /// empty when none of the poses still held is that near.
  std::vector<Vec2> near(const Vec2& robot, double reach);

  /// The plan's end: DWB's goal.
  const Vec2& target() const { return poses_.back(); }
  /// The heading of the plan's last segment [rad] (the robot's goal heading at its end; 0 for
  /// a plan of one pose).
  double heading() const;
  std::size_t size() const { return poses_.size() - first_; }

 private:
  std::vector<Vec2> poses_;
  std::size_t first_ = 0;  ///< poses before this are pruned
};

}  // namespace memnav
