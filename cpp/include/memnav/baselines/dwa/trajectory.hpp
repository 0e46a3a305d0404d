#pragma once
// DWB's trajectories: the commands sampled across the dynamic window and each one's
// rollout over sim_time.
//
// The window is the box of commands the robot reaches within one control period under its
// acceleration limits (admissible_commands), sampled evenly edge to edge, v_samples x
// omega_samples; the standstill (0, 0) is no candidate (DWB's KinematicParameters). A
// rollout starts at the robot's pose and velocity, ramps the velocity to the command under
// the acceleration limits and moves on the unicycle's exact arcs; its poses lie at
// sim_time / n apart, n the fewest steps that keep each within linear_granularity of
// travel and angular_granularity of turn, the start and the end included.

#include <vector>

#include "memnav/baselines/dwa/dwa_config.hpp"

namespace memnav {

struct Trajectory {
  Command command;                    ///< the sampled command
  std::vector<UnicycleState> poses;   ///< t = 0 (the robot) .. sim_time
};

/// The sampled commands, v-major, from the window around `last` (the velocity applied).
std::vector<Command> window_samples(const DwaConfig& config, const Command& last);

/// Number of rollout steps of `command`: at least one.
int rollout_steps(const DwaConfig& config, const Command& command);

/// The rollout of `command` from state `s` at velocity `last`, into `out` (reused).
void roll_out(const DwaConfig& config, const UnicycleState& s, const Command& last, const Command& command,
              Trajectory& out);

}  // namespace memnav
