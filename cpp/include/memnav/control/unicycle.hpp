#pragma once
// Unicycle (differential drive) model x = (x, y, theta), u = (v, omega):
//   x_dot = f(x) + g(x) u,  f = 0,  g = [[cos theta, 0], [sin theta, 0], [0, 1]].

#include "memnav/core/types.hpp"

namespace memnav {

struct UnicycleLimits {
  double v_min = -1.0;       ///< [m/s]
  double v_max = 1.0;        ///< [m/s]
  double omega_max = 2.0;    ///< |omega| bound [rad/s]
  double accel_max = 1.0;    ///< |dv/dt| bound [m/s^2]
  double alpha_max = 3.0;    ///< |domega/dt| bound [rad/s^2]
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const;
};

struct UnicycleState {
  double x = 0.0, y = 0.0, theta = 0.0;  ///< [m, m, rad]
  Vec2 position() const { return {x, y}; }
};

struct Command {
  double v = 0.0;      ///< [m/s]
  double omega = 0.0;  ///< [rad/s]
};

/// Box of commands [v_lo, v_hi] x [omega_lo, omega_hi] within the velocity limits and
/// reachable from `last` within `dt` [s] under the acceleration limits.
struct CommandBox {
  double v_lo, v_hi, omega_lo, omega_hi;
};
CommandBox admissible_commands(const UnicycleLimits& limits, const Command& last, double dt);

/// One step of the exact unicycle motion under constant u for dt [s] (arc of a circle),
/// which RK4 approximates; exact is cheaper and has no step-size error.
UnicycleState unicycle_step(const UnicycleState& s, const Command& u, double dt);

/// The brake: the admissible command nearest to (0, 0).
Command braking_command(const UnicycleLimits& limits, const Command& last, double dt);

}  // namespace memnav
