#include "memnav/baselines/dwa/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace memnav {
namespace {

/// `n` values evenly from lo to hi, both included; one when the interval is a point.
std::vector<double> even_samples(double lo, double hi, int n) {
  if (hi - lo < 1e-9 || n < 2) return {hi - lo < 1e-9 ? lo : 0.5 * (lo + hi)};
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out[k] = lo + (hi - lo) * k / (n - 1);
  return out;
}

/// The velocity after `dt` of accelerating from `current` toward `target` at most `accel`.
double ramp(double current, double target, double accel, double dt) {
  return std::clamp(target, current - accel * dt, current + accel * dt);
}

}  // namespace

std::vector<Command> window_samples(const DwaConfig& config, const Command& last) {
  const CommandBox box = admissible_commands(config.limits, last, config.dt);
  const std::vector<double> vs = even_samples(box.v_lo, box.v_hi, config.v_samples);
  const std::vector<double> ws = even_samples(box.omega_lo, box.omega_hi, config.omega_samples);
  std::vector<Command> out;
  out.reserve(vs.size() * ws.size());
  for (double v : vs) {
    for (double w : ws) {
      if (v != 0.0 || w != 0.0) out.push_back({v, w});
    }
  }
  return out;
}

int rollout_steps(const DwaConfig& config, const Command& command) {
  const double linear = std::abs(command.v) * config.sim_time / config.linear_granularity;
  const double angular = std::abs(command.omega) * config.sim_time / config.angular_granularity;
  return std::max(1, static_cast<int>(std::ceil(std::max(linear, angular))));
}

void roll_out(const DwaConfig& config, const UnicycleState& s, const Command& last, const Command& command,
              Trajectory& out) {
  const int n = rollout_steps(config, command);
  const double dt = config.sim_time / n;
  out.command = command;
  out.poses.resize(static_cast<std::size_t>(n) + 1);
  out.poses[0] = s;
  Command u = last;
  for (int k = 0; k < n; ++k) {
    u.v = ramp(u.v, command.v, config.limits.accel_max, dt);
    u.omega = ramp(u.omega, command.omega, config.limits.alpha_max, dt);
    out.poses[k + 1] = unicycle_step(out.poses[k], u, dt);
  }
}

}  // namespace memnav
