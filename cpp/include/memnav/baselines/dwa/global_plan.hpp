#pragma once
// The global plan DWB follows, and the part of it the critics see.
//
// The Table I methods have no global planner, so the plan is the straight line from the
// robot to the target, made anew every replan_period (Nav2's default behaviour tree
// replans at 1 Hz) and whenever the target changes, as poses at the costmap's resolution.
// DWB hands the critics the stretch of it near the robot (transformGlobalPlan): from the
// first pose within `reach` of the robot (the poses before it are dropped from the plan
// for good) to the last before the first pose farther than `reach`.

#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

class StraightPlan {
 public:
  /// A new plan from `start` to `target` [m], poses `spacing` [m] apart, the target last.
  StraightPlan(const Vec2& start, const Vec2& target, double spacing);

  /// The poses within `reach` [m] of `robot`, in order, pruning the plan's passed part;
  /// empty when none of the poses still held is that near.
  std::vector<Vec2> near(const Vec2& robot, double reach);

  const Vec2& start() const { return start_; }
  const Vec2& target() const { return target_; }
  /// The plan's heading [rad] (the robot's goal heading at its end).
  double heading() const;
  std::size_t size() const { return poses_.size() - first_; }

 private:
  Vec2 start_, target_;
  std::vector<Vec2> poses_;
  std::size_t first_ = 0;  ///< poses before this are pruned
};

}  // namespace memnav
