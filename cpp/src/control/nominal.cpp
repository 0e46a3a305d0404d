#include "memnav/control/nominal.hpp"

#include <algorithm>
#include <cmath>


namespace memnav {

Command nominal_command(const UnicycleState& s, const Vec2& goal, const NominalConfig& config,
                        const UnicycleLimits& limits) {
  const Vec2 e = goal - s.position();
  const double distance = e.norm();
  if (distance < 1e-9) return {0.0, 0.0};
  const double error = std::remainder(std::atan2(e.y(), e.x()) - s.theta, 2.0 * M_PI);
  const double speed = std::min({config.k_v * distance, config.v_nominal, limits.v_max});
  return {speed * std::max(0.0, std::cos(error)),
          std::clamp(config.k_omega * error, -limits.omega_max, limits.omega_max)};
}

}  // namespace memnav
