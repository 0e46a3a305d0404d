#pragma once
// Settings of the dynamic window approach (Fox, Burgard and Thrun 1997) as Nav2's DWB local
// planner runs it with its default critics. Values are those of Nav2's default
// configuration (nav2_bringup nav2_params.yaml, FollowPath and local_costmap), the plugins'
// own defaults where that file sets none, and memnav's robot (radius, velocity and
// acceleration limits, control period) for the robot's part.

#include "memnav/control/unicycle.hpp"
#include "memnav/core/settings.hpp"

namespace memnav {

struct DwaConfig {
  // Trajectory generation (DWB StandardTrajectoryGenerator, XYThetaIterator).
  double sim_time = 1.7;
  int v_samples = 20;
  int omega_samples = 20;
  double linear_granularity = 0.05;
  double angular_granularity = 0.025;
  // Local costmap (Nav2 costmap_2d: rolling window, obstacle and inflation layers).
  double costmap_size = 5.0;
  double inflation_radius = 0.55;
  double cost_scaling_factor = 3.0;
  // The global plan (global_plan.hpp) and the part of it the critics see.
  double replan_period = 1.0;
  double forward_prune_distance = 2.0;
  // Critics.
  double forward_point_distance = 0.1;
  double xy_goal_tolerance = 0.25;
  double trans_stopped_velocity = 0.25;
  double slowing_factor = 5.0;
  double oscillation_reset_dist = 0.05;
  double oscillation_reset_angle = 0.2;
  double x_only_threshold = 0.05;
  double rotate_to_goal_scale = 32.0;
  double base_obstacle_scale = 0.02;
  double goal_align_scale = 24.0;
  double path_align_scale = 32.0;
  double path_dist_scale = 32.0;
  double goal_dist_scale = 24.0;

  // The robot: filled from the robot and control sections, no keys of their own here.
  UnicycleLimits limits;
  double robot_radius = 0.25;  ///< [m] the inscribed radius of the costmap
  double dt = 0.05;            ///< [s] control period: the dynamic window spans this much acceleration

  static const Settings<DwaConfig>& settings();
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const;
};

inline const Settings<DwaConfig>& DwaConfig::settings() {
  static const auto table = Settings<DwaConfig>("dwa", "DwaConfig")
      .real(MEMNAV_MEMBER(DwaConfig, sim_time), "s", Range().gt(0.0).le(20.0),
            "each sampled command is rolled out this long (DWB sim_time)")
      .integer(MEMNAV_MEMBER(DwaConfig, v_samples), "", Range().ge(1).le(1000),
               "speeds sampled across the dynamic window (DWB vx_samples)")
      .integer(MEMNAV_MEMBER(DwaConfig, omega_samples), "", Range().ge(1).le(1000),
               "turn rates sampled across the dynamic window (DWB vtheta_samples)")
      .real(MEMNAV_MEMBER(DwaConfig, linear_granularity), "m", Range().gt(0.0).le(10.0),
            "a rollout has a pose at least every this far travelled (nav2_params.yaml; plugin default 0.5)")
      .real(MEMNAV_MEMBER(DwaConfig, angular_granularity), "rad", Range().gt(0.0).le(6.3),
            "... and at least every this far turned")
      .real(MEMNAV_MEMBER(DwaConfig, costmap_size), "m", Range().gt(0.0).le(100.0),
            "side of the local costmap, a window centred on the robot at each scan; a rollout leaving it is "
            "invalid (costmap_2d default width and height; nav2_params.yaml's 3 m is sized for 0.26 m/s)")
      .real(MEMNAV_MEMBER(DwaConfig, inflation_radius), "m", Range().ge(0.0).le(20.0),
            "obstacle cost decays to zero this far from an obstacle cell (inflation layer)")
      .real(MEMNAV_MEMBER(DwaConfig, cost_scaling_factor), "1/m", Range().gt(0.0).le(1000.0),
            "exponential decay rate of the inflated cost beyond the robot radius (nav2_params.yaml; plugin "
            "default 10)")
      .real(MEMNAV_MEMBER(DwaConfig, replan_period), "s", Range().gt(0.0).le(1e6),
            "the straight plan to the target is made anew this often, resetting the critics (Nav2's default "
            "behaviour tree replans at 1 Hz)")
      .real(MEMNAV_MEMBER(DwaConfig, forward_prune_distance), "m", Range().gt(0.0).le(100.0),
            "the critics see the plan's poses within this distance of the robot (DWB prune_distance and "
            "forward_prune_distance)")
      .real(MEMNAV_MEMBER(DwaConfig, forward_point_distance), "m", Range().ge(0.0).le(10.0),
            "PathAlign and GoalAlign score the point this far ahead of a pose (nav2_params.yaml; plugin "
            "default 0.325)")
      .real(MEMNAV_MEMBER(DwaConfig, xy_goal_tolerance), "m", Range().ge(0.0).le(10.0),
            "RotateToGoal takes over this close to the target")
      .real(MEMNAV_MEMBER(DwaConfig, trans_stopped_velocity), "m/s", Range().ge(0.0).le(10.0),
            "RotateToGoal: below this speed the robot counts as stopped and may only turn")
      .real(MEMNAV_MEMBER(DwaConfig, slowing_factor), "s^2/m^2", Range().ge(0.0).le(1e6),
            "RotateToGoal: cost of the squared speed while slowing down at the target")
      .real(MEMNAV_MEMBER(DwaConfig, oscillation_reset_dist), "m", Range().ge(0.0).le(100.0),
            "Oscillation: a direction flip is forgotten after moving this far")
      .real(MEMNAV_MEMBER(DwaConfig, oscillation_reset_angle), "rad", Range().ge(0.0).le(6.3),
            "Oscillation: ... or turning this far")
      .real(MEMNAV_MEMBER(DwaConfig, x_only_threshold), "m/s", Range().ge(0.0).le(10.0),
            "Oscillation: turn-rate flips count only while the speed is at most this")
      .real(MEMNAV_MEMBER(DwaConfig, rotate_to_goal_scale), "", Range().ge(0.0).le(1e6), "RotateToGoal weight")
      .real(MEMNAV_MEMBER(DwaConfig, base_obstacle_scale), "", Range().ge(0.0).le(1e6),
            "BaseObstacle weight, per unit of costmap cost (0-252) at a rollout's last pose")
      .real(MEMNAV_MEMBER(DwaConfig, goal_align_scale), "", Range().ge(0.0).le(1e6), "GoalAlign weight")
      .real(MEMNAV_MEMBER(DwaConfig, path_align_scale), "", Range().ge(0.0).le(1e6),
            "PathAlign weight; DWB applies it times half the cell side in metres")
      .real(MEMNAV_MEMBER(DwaConfig, path_dist_scale), "", Range().ge(0.0).le(1e6), "PathDist weight")
      .real(MEMNAV_MEMBER(DwaConfig, goal_dist_scale), "", Range().ge(0.0).le(1e6), "GoalDist weight");
  return table;
}

inline void DwaConfig::validate() const {
  settings().check(*this);
  limits.validate();
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius)) throw_bad_setting("robot.radius", robot_radius, "(0, inf) m");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw_bad_setting("control.dt", dt, "(0, inf) s");
}

}  // namespace memnav
