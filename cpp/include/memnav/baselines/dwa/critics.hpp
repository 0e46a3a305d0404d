#pragma once
// The default critics of Nav2's DWB, which score each rollout (lower is better) or rule it
// out, in DWB's order:
//  - RotateToGoal: within xy_goal_tolerance of the target, slow down (a faster command is
//    ruled out; cost slowing_factor v^2 plus the heading error at the end), then, once
//    below trans_stopped_velocity, only turn in place toward the goal heading.
//  - Oscillation: after the command's speed (or, while nearly stopped, its turn rate)
//    changed sign, the opposite sign is ruled out until the robot moved
//    oscillation_reset_dist or turned oscillation_reset_angle.
//  - BaseObstacle: a pose on a lethal or inscribed cell, or off the costmap, rules the rollout
//    out; else the cost of its last pose.
//  - The map-grid critics, on the plan's poses near the robot (global_plan.hpp) that lie
//    on the costmap: PathDist, the last pose's Manhattan distance in cells to the plan cell nearest it;
//    GoalDist, to the plan's last cell; PathAlign, PathDist of the point
//    forward_point_distance ahead of the last pose (off within forward_point_distance of
//    the target), weighted by half the cell side; GoalAlign, GoalDist of that point to the
//    plan's end moved forward_point_distance on toward the target. DWB's brushfire from the
//    plan cells ignores obstacles, so these are plain cell distances.
// Each score is the critic's weight times its value; a critic of weight 0 is skipped.

#include <string>
#include <vector>

#include "memnav/baselines/dwa/dwa_config.hpp"
#include "memnav/baselines/dwa/local_costmap.hpp"
#include "memnav/baselines/dwa/trajectory.hpp"

namespace memnav {

/// What the critics made of one rollout: each critic's weighted score, or which critic
/// ruled it out. `total` may stop short once it exceeds the bound given to score().
struct CriticScores {
  bool legal = true;
  std::string rejected_by;  ///< the critic that ruled it out; empty when legal
  double rotate_to_goal = 0.0;
  double base_obstacle = 0.0;
  double goal_align = 0.0;
  double path_align = 0.0;
  double path_dist = 0.0;
  double goal_dist = 0.0;
  double total = 0.0;
};

/// The plan the map-grid critics follow this step, in costmap cells (i, j).
struct LocalPlan {
  std::vector<Eigen::Vector2i> cells;  ///< the pruned plan's cells, from the robot on
  Eigen::Vector2i goal_cell = Eigen::Vector2i::Zero();   ///< GoalDist's target: the plan's last cell
  Eigen::Vector2i align_cell = Eigen::Vector2i::Zero();  ///< GoalAlign's target
  bool path_align_active = true;       ///< false within forward_point_distance of the target
};

class DwbCritics {
 public:
  explicit DwbCritics(const DwaConfig& config) : config_(config) { reset(); }

  /// A new plan: forgets the oscillation flags and the goal-window state (DWB's setPlan).
  void reset();
  /// Readies the step for the robot at `pose` moving at `velocity`: `plan` the plan's poses
  /// near the robot [m], ending toward `goal` [m], whose heading is `goal_yaw` [rad]. False
  /// when no plan pose lies on the costmap (nothing to score by).
  bool prepare(const LocalCostmap& costmap, const UnicycleState& pose, const Command& velocity,
               const std::vector<Vec2>& plan, const Vec2& goal, double goal_yaw);
  /// The rollout's scores; scoring stops once the total exceeds `bound` (DWB's short circuit).
  CriticScores score(const Trajectory& trajectory, double bound) const;
  /// Tells the stateful critics the command chosen.
  void debrief(const Command& chosen);

  const LocalPlan& plan() const { return plan_; }

 private:
  /// RotateToGoal's unweighted value, or false when it rules the rollout out.
  bool rotate_to_goal(const Trajectory& t, double* value) const;
  bool oscillating(const Command& c) const;
  /// BaseObstacle's unweighted value, or false.
  bool base_obstacle(const Trajectory& t, double* value) const;
  /// Manhattan cells from the cell of `xy` to `target`, or false off the costmap.
  bool cells_to(const Vec2& xy, const Eigen::Vector2i& target, double* value) const;
  /// Manhattan cells from the cell of `xy` to the plan cell nearest it, or false off the costmap.
  bool cells_to_plan(const Vec2& xy, double* value) const;
  bool all_on_costmap(const Trajectory& t) const;
  Vec2 forward_point(const UnicycleState& s) const;
  void update_oscillation_flags(const Command& chosen);

  /// The sign history of one command component (DWB's CommandTrend).
  struct Trend {
    int sign = 0;
    bool positive_only = false;
    bool negative_only = false;
    bool update(double value);  ///< true when the sign flipped
    bool flipped() const { return positive_only || negative_only; }
    bool forbids(double value) const { return (positive_only && value < 0.0) || (negative_only && value > 0.0); }
  };

  DwaConfig config_;
  const LocalCostmap* costmap_ = nullptr;
  LocalPlan plan_;
  UnicycleState pose_;
  // RotateToGoal
  bool in_window_ = false;
  bool rotating_ = false;
  double speed_sq_ = 0.0;
  double goal_yaw_ = 0.0;
  // Oscillation
  Trend v_trend_, omega_trend_;
  UnicycleState flip_pose_;
};

}  // namespace memnav
