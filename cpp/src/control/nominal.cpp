#include "memnav/control/nominal.hpp"

#include <algorithm>
#include <cmath>

#include "memnav/core/config_error.hpp"

namespace memnav {

void NominalConfig::validate() const {
  if (!(k_v > 0.0 && k_v <= 100.0)) throw_bad_config("nominal", "k_v", k_v, "(0, 100] 1/s");
  if (!(k_omega > 0.0 && k_omega <= 100.0)) throw_bad_config("nominal", "k_omega", k_omega, "(0, 100] 1/s");
  if (!(v_nominal > 0.0 && v_nominal <= 10.0)) throw_bad_config("nominal", "v_nominal", v_nominal, "(0, 10] m/s");
}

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
