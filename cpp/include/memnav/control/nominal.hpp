#pragma once
// Nominal command toward the current goal (the real one, or a temporary one): a clipped
// proportional law. It turns in place while the goal is more than 90 degrees off.

#include "memnav/control/unicycle.hpp"

namespace memnav {

struct NominalConfig {
  double k_v = 1.0;      ///< [1/s] speed per metre to the goal
  double k_omega = 2.0;  ///< [1/s] turn rate per radian of heading error
  double v_nominal = 1.0;  ///< top nominal speed [m/s]
  void validate() const;
};

Command nominal_command(const UnicycleState& s, const Vec2& goal, const NominalConfig& config,
                        const UnicycleLimits& limits);

}  // namespace memnav
