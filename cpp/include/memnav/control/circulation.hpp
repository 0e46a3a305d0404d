#pragma once
// The circulation term of the circulation-embedded CBF (Keyumarsi et al., the paper's
// CE-CBF baseline): a second QP row  u_cir^T u >= k_sts  that, near an obstacle the nominal
// command heads into, asks for a speed of at least k_abs along the tangent
// u_cir = R(+90 deg) grad h / |grad h| of the safety function, so the single integrator
// slides around the obstacle instead of stopping at the CBF's equilibrium.
//
// Its activation is a sigmoid of how squarely and how close the nominal command heads in:
//   k_cir = 2 / (1 + exp(-a_c (cos psi / max(h, b) - 1 / h_c0))) - 1   in (-1, 1),
//   cos psi = <u_nom / |u_nom|, -grad h / |grad h|>,  b = cos(psi_1) / (1 / h_c0 + 3.66 / a_c),
//   k_sts = ((k_abs - u_m) + (k_abs + u_m) k_cir) / 2   in (-u_m, k_abs),
// so k_cir = -1 leaves the row slack at any speed up to u_m, and k_cir = 1 demands k_abs.
// Once k_cir exceeds hold_threshold it is held at 1 until the robot has come
// release_progress closer to the goal than where the hold began. The rotation is always
// counter-clockwise about grad h (the direction the authors' code fixes).

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

struct CirculationConfig {
  bool enabled = true;
  double h_c0 = 0.8;
  double a_c = 30.0;
  double psi_1 = 0.39269908169872414;  // pi / 8
  double speed_ratio = 0.7071067811865476;  // 1 / sqrt(2)
  double hold_threshold = 0.99;
  double release_progress = 0.3;
  static const Settings<CirculationConfig>& settings();
  void validate() const { settings().check(*this); }
  /// b: the floor on h in the activation, cos(psi_1) / (1 / h_c0 + 3.66 / a_c).
  double h_floor() const;
};

inline const Settings<CirculationConfig>& CirculationConfig::settings() {
  static const auto table = Settings<CirculationConfig>("ce_cbf", "CirculationConfig")
      .flag(MEMNAV_MEMBER(CirculationConfig, enabled),
            "false: no circulation row, the plain GP-CBF-QP (for comparison; not a Table I method)")
      .as("ce_cbf", "circulation")
      .real(MEMNAV_MEMBER(CirculationConfig, h_c0), "", Range().gt(0.0).le(100.0),
            "h_c0: safety value below which a head-on nominal command activates circulation (CE-CBF code: 0.8)")
      .real(MEMNAV_MEMBER(CirculationConfig, a_c), "", Range().gt(0.0).le(1e4),
            "a_c: steepness of the activation sigmoid (CE-CBF code: 30)")
      .real(MEMNAV_MEMBER(CirculationConfig, psi_1), "rad", Range().ge(0.0).lt(1.5707963267948966),
            "psi_1: sets the floor b on h in the activation (CE-CBF code: pi/8)")
      .real(MEMNAV_MEMBER(CirculationConfig, speed_ratio), "", Range().gt(0.0).le(1.0),
            "k_abs / u_m: tangential speed demanded while circulating, per robot.v_max (CE-CBF code: 1/sqrt(2))")
      .real(MEMNAV_MEMBER(CirculationConfig, hold_threshold), "", Range().gt(-1.0).lt(1.0),
            "k_cir above this starts holding k_cir = 1 (CE-CBF code: 0.99)")
      .real(MEMNAV_MEMBER(CirculationConfig, release_progress), "m", Range().ge(0.0).le(100.0),
            "the hold ends once the robot is this much closer to the goal than where it began (CE-CBF code: 0.3)");
  return table;
}

/// One step's circulation row u_cir^T u >= k_sts and how it was activated.
struct CirculationTerm {
  Vec2 direction = Vec2::Zero();  ///< u_cir, unit
  double k_cir = -1.0;            ///< activation in [-1, 1]
  double k_sts = 0.0;             ///< the row's bound [m/s]
  double cos_psi = 0.0;           ///< of the nominal command against -grad h
  bool holding = false;           ///< k_cir held at 1
};

class CirculationGain {
 public:
  explicit CirculationGain(const CirculationConfig& config = CirculationConfig{});

  /// The row for safety value `h` with gradient `grad_h` (nonzero) at the robot, nominal
  /// single-integrator command `u_nom` [m/s], top speed `speed_limit` = u_m [m/s] and
  /// distance `goal_distance` [m] from the robot to the goal; advances the hold.
  CirculationTerm update(double h, const Vec2& grad_h, const Vec2& u_nom, double speed_limit, double goal_distance);

  bool holding() const { return holding_; }
  void reset();

 private:
  double activation(double h, double cos_psi) const;

  CirculationConfig config_;
  bool holding_ = false;
  double hold_goal_distance_ = 0.0;  ///< [m] when the hold began
};

}  // namespace memnav
