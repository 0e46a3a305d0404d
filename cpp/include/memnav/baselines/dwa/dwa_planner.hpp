#pragma once
// The dynamic window approach (Fox, Burgard and Thrun 1997) as Nav2's DWB local planner
// with its default critics, over memnav's remembered occupancy grid: at each scan the local
// costmap is rebuilt around the robot (local_costmap.hpp); at each control period every
// command of the dynamic window is rolled out (trajectory.hpp) and scored by the critics
// (critics.hpp) against a straight global plan from the robot to the target
// (global_plan.hpp), and the legal rollout of least total score gives the command. With no legal rollout DWB fails
// and the robot stops: the brake within the acceleration limits.

#include <map>
#include <string>
#include <vector>

#include <optional>

#include "memnav/baselines/dwa/critics.hpp"
#include "memnav/baselines/dwa/global_plan.hpp"
#include "memnav/control/mcbf_controller.hpp"

namespace memnav {

struct DwaOutput {
  Command command;
  /// Nominal: every sampled rollout was legal; Constrained: critics ruled some out and the
  /// best of the rest was taken; Braking: none was legal (or the plan missed the costmap).
  ControlOutcome outcome = ControlOutcome::Nominal;
  int sampled = 0;          ///< rollouts scored
  int legal = 0;            ///< of which legal
  std::map<std::string, int> rejected;  ///< rollouts ruled out, by the critic that did
  CriticScores best;        ///< the chosen rollout's scores
  Trajectory trajectory;    ///< the chosen rollout (empty poses when braking)
  double total_us = 0.0;    ///< whole step
};

class DwaPlanner {
 public:
  /// Throws std::invalid_argument for a bad config.
  explicit DwaPlanner(const DwaConfig& config = DwaConfig{});

  /// Rebuilds the local costmap around `center` (x, y) [m] from the grid and the scan's
  /// returns `scan_xy` (N x 2, world frame [m]).
  void update_costmap(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy, const Vec2& center);

  /// One control period at `stamp` [s] and state `s`, `last` the command applied during the
  /// previous one, toward `target` [m, world]. Throws std::logic_error before the first costmap.
  DwaOutput step(const UnicycleState& s, const Command& last, const Vec2& target, double stamp);

  /// Follow `route` (K x 2 [m], from the robot to the goal) as the global plan from now on, as
  /// Nav2's planner server hands DWB a new path (the critics reset); an empty route goes
  /// back to straight plans to the target.
  void follow(const Eigen::Ref<const PointsXY>& route);

  /// A new episode: no costmap, no plan, critics reset.
  void reset();

  const DwaConfig& config() const { return config_; }
  const LocalCostmap& costmap() const { return costmap_; }
  const DwbCritics& critics() const { return critics_; }
  /// The plan in use; none before the first step.
  const std::optional<GlobalPlan>& plan() const { return plan_; }

 private:
  DwaConfig config_;
  LocalCostmap costmap_;
  DwbCritics critics_;
  std::optional<GlobalPlan> plan_;
  double plan_stamp_ = 0.0;  ///< [s] when plan_ was made
  bool following_ = false;   ///< plan_ is a route given by follow(), not a straight plan
  Trajectory scratch_;
};

}  // namespace memnav
