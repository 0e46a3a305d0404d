#pragma once
// Unicycle (differential drive) model x = (x, y, theta), u = (v, omega):
//   x_dot = f(x) + g(x) u,  f = 0,  g = [[cos theta, 0], [sin theta, 0], [0, 1]].

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

/// The robot's command limits; keys, units and ranges in settings() below.
struct UnicycleLimits {
  double v_min = -1.0;
  double v_max = 1.0;
  double omega_max = 2.0;
  double accel_max = 1.0;
  double alpha_max = 3.0;
  static const Settings<UnicycleLimits>& settings();
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const { settings().check(*this); }
};

inline const Settings<UnicycleLimits>& UnicycleLimits::settings() {
  static const auto table = Settings<UnicycleLimits>("robot", "UnicycleLimits")
      .real(MEMNAV_MEMBER(UnicycleLimits, v_min), "m/s", Range().ge(-10.0).le(0.0), "most negative (reverse) speed")
      .real(MEMNAV_MEMBER(UnicycleLimits, v_max), "m/s", Range().gt(0.0).le(10.0), "top forward speed")
      .real(MEMNAV_MEMBER(UnicycleLimits, omega_max), "rad/s", Range().gt(0.0).le(20.0), "turn-rate bound")
      .real(MEMNAV_MEMBER(UnicycleLimits, accel_max), "m/s^2", Range().gt(0.0).le(50.0), "bound on dv/dt")
      .real(MEMNAV_MEMBER(UnicycleLimits, alpha_max), "rad/s^2", Range().gt(0.0).le(100.0), "bound on domega/dt");
  return table;
}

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
