#pragma once
// Nominal command toward the current goal (the real one, or a temporary one): a clipped
// proportional law. It turns in place while the goal is more than 90 degrees off.

#include "memnav/control/unicycle.hpp"

namespace memnav {

struct NominalConfig {
  double k_v = 1.0;
  double k_omega = 2.0;
  double v_nominal = 1.0;
  static const Settings<NominalConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<NominalConfig>& NominalConfig::settings() {
  static const auto table = Settings<NominalConfig>("control", "NominalConfig")
      .real(MEMNAV_MEMBER(NominalConfig, k_v), "1/s", Range().gt(0.0).le(100.0), "nominal speed per metre to the goal")
      .real(MEMNAV_MEMBER(NominalConfig, k_omega), "1/s", Range().gt(0.0).le(100.0),
            "nominal turn rate per radian of heading error")
      .real(MEMNAV_MEMBER(NominalConfig, v_nominal), "m/s", Range().gt(0.0).le(10.0), "top nominal speed");
  return table;
}

Command nominal_command(const UnicycleState& s, const Vec2& goal, const NominalConfig& config,
                        const UnicycleLimits& limits);

}  // namespace memnav
