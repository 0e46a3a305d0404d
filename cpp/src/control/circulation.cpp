#include "memnav/control/circulation.hpp"

#include <algorithm>
#include <cmath>

namespace memnav {

double CirculationConfig::h_floor() const { return std::cos(psi_1) / (1.0 / h_c0 + 3.66 / a_c); }

CirculationGain::CirculationGain(const CirculationConfig& config) : config_(config) { config_.validate(); }

void CirculationGain::reset() {
  holding_ = false;
  hold_goal_distance_ = 0.0;
}

double CirculationGain::activation(double h, double cos_psi) const {
  const double h_eff = std::max(h, config_.h_floor());
  return 2.0 / (1.0 + std::exp(-config_.a_c * (cos_psi / h_eff - 1.0 / config_.h_c0))) - 1.0;
}

CirculationTerm CirculationGain::update(double h, const Vec2& grad_h, const Vec2& u_nom, double speed_limit,
                                        double goal_distance) {
  CirculationTerm out;
  const Vec2 n = grad_h.normalized();
  out.direction = Vec2(-n.y(), n.x());
  const double speed = u_nom.norm();
  // A nominal command of zero (at the goal) heads nowhere: no reason to circulate.
  out.cos_psi = speed > 0.0 ? -u_nom.dot(n) / speed : 0.0;

  if (holding_ && goal_distance < hold_goal_distance_ - config_.release_progress) holding_ = false;
  if (holding_) {
    out.k_cir = 1.0;
  } else {
    out.k_cir = activation(h, out.cos_psi);
    if (out.k_cir > config_.hold_threshold) {
      holding_ = true;
      hold_goal_distance_ = goal_distance;
    }
  }
  out.holding = holding_;
  const double k_abs = config_.speed_ratio * speed_limit;
  out.k_sts = ((k_abs - speed_limit) + (k_abs + speed_limit) * out.k_cir) / 2.0;
  return out;
}

}  // namespace memnav
