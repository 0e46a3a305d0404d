#pragma once
// A walking person as the sensors see it: a torso from the hips up and two legs below the
// hips. A 3-D LiDAR sees a person's legs as two small arcs that swing past each other with
// the gait, not one clean arc; the legs here are upright cylinders whose offsets along the
// walking direction follow the gait phase, as a leg's knee-height section does.

#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/sim/ray_fan.hpp"

namespace memnav {

struct PersonBodyConfig {
  double hip_height = 0.85;
  double leg_radius = 0.07;
  double hip_width = 0.2;
  double stride = 1.4;
  double leg_swing = 0.2;
  static const Settings<PersonBodyConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<PersonBodyConfig>& PersonBodyConfig::settings() {
  static const auto table = Settings<PersonBodyConfig>("sim", "PersonBodyConfig", "person_")
      .real(MEMNAV_MEMBER(PersonBodyConfig, hip_height), "m", Range().gt(0.0).le(3.0),
            "legs below this height, the torso above it (an adult's hip: about half the height)")
      .real(MEMNAV_MEMBER(PersonBodyConfig, leg_radius), "m", Range().gt(0.0).le(0.5), "radius of each leg")
      .real(MEMNAV_MEMBER(PersonBodyConfig, hip_width), "m", Range().ge(0.0).le(1.0),
            "distance between the legs' centres, across the walking direction")
      .real(MEMNAV_MEMBER(PersonBodyConfig, stride), "m", Range().gt(0.0).le(5.0),
            "distance walked per gait cycle (two steps)")
      .real(MEMNAV_MEMBER(PersonBodyConfig, leg_swing), "m", Range().ge(0.0).le(1.0),
            "largest offset of a leg along the walking direction, at knee height where the LiDAR sees it (the feet "
            "swing farther); with the defaults the legs stay inside the person's disc");
  return table;
}

/// The cylinders of a person of `radius` and `height` [m] at `center` [m] walking with
/// `velocity` [m/s], `phase` [rad] into its gait: the torso (the person's radius, from
/// hip_height to height), then the left and the right leg. A person standing still stands
/// with the legs side by side. Throws std::invalid_argument when hip_height is not below
/// height.
std::vector<Cylinder> person_body(const Vec2& center, double radius, double height, const Vec2& velocity, double phase,
                                  int id, const PersonBodyConfig& config);

/// The gait phase [rad] after walking `distance` [m].
inline double gait_phase(double distance, const PersonBodyConfig& config) {
  return 2.0 * M_PI * distance / config.stride;
}

}  // namespace memnav
