#include "memnav/control/unicycle.hpp"

#include <algorithm>
#include <cmath>

#include "memnav/core/config_error.hpp"

namespace memnav {

void UnicycleLimits::validate() const {
  if (!(v_min <= 0.0 && v_min >= -10.0)) throw_bad_config("robot", "v_min", v_min, "[-10, 0] m/s");
  if (!(v_max > 0.0 && v_max <= 10.0)) throw_bad_config("robot", "v_max", v_max, "(0, 10] m/s");
  if (!(omega_max > 0.0 && omega_max <= 20.0)) throw_bad_config("robot", "omega_max", omega_max, "(0, 20] rad/s");
  if (!(accel_max > 0.0 && accel_max <= 50.0)) throw_bad_config("robot", "accel_max", accel_max, "(0, 50] m/s^2");
  if (!(alpha_max > 0.0 && alpha_max <= 100.0)) throw_bad_config("robot", "alpha_max", alpha_max, "(0, 100] rad/s^2");
}

CommandBox admissible_commands(const UnicycleLimits& l, const Command& last, double dt) {
  // The acceleration box around the last command, clipped to the velocity limits. When
  // the last command lies outside the limits (a new limit, a bad estimate), the box is
  // the part of the limits nearest to it, so braking back inside is always possible.
  auto clip = [](double lo, double hi, double min, double max) {
    lo = std::clamp(lo, min, max);
    hi = std::clamp(hi, min, max);
    return std::make_pair(lo, hi);
  };
  const auto v = clip(last.v - l.accel_max * dt, last.v + l.accel_max * dt, l.v_min, l.v_max);
  const auto w = clip(last.omega - l.alpha_max * dt, last.omega + l.alpha_max * dt, -l.omega_max, l.omega_max);
  return {v.first, v.second, w.first, w.second};
}

UnicycleState unicycle_step(const UnicycleState& s, const Command& u, double dt) {
  UnicycleState out = s;
  const double dtheta = u.omega * dt;
  if (std::abs(dtheta) < 1e-9) {
    out.x += u.v * dt * std::cos(s.theta + 0.5 * dtheta);
    out.y += u.v * dt * std::sin(s.theta + 0.5 * dtheta);
  } else {
    const double r = u.v / u.omega;
    out.x += r * (std::sin(s.theta + dtheta) - std::sin(s.theta));
    out.y -= r * (std::cos(s.theta + dtheta) - std::cos(s.theta));
  }
  out.theta = std::remainder(s.theta + dtheta, 2.0 * M_PI);
  return out;
}

Command braking_command(const UnicycleLimits& limits, const Command& last, double dt) {
  const CommandBox box = admissible_commands(limits, last, dt);
  return {std::clamp(0.0, box.v_lo, box.v_hi), std::clamp(0.0, box.omega_lo, box.omega_hi)};
}

}  // namespace memnav
