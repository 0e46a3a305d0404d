#include "memnav/control/unicycle.hpp"

#include <algorithm>
#include <cmath>


namespace memnav {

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
