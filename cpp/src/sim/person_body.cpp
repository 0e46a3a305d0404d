#include "memnav/sim/person_body.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace memnav {

namespace {

constexpr double kStandingSpeed = 0.05;  // [m/s]: slower is standing, the legs side by side

}  // namespace

std::vector<Cylinder> person_body(const Vec2& center, double radius, double height, const Vec2& velocity, double phase,
                                  int id, const PersonBodyConfig& config) {
  config.validate();
  if (!(config.hip_height < height)) {
    throw std::invalid_argument("person " + std::to_string(id) + ": hip height " + std::to_string(config.hip_height) +
                                " m is not below the height " + std::to_string(height) + " m");
  }
  const double speed = velocity.norm();
  const bool walking = speed > kStandingSpeed;
  const Vec2 ahead = walking ? Vec2(velocity / speed) : Vec2::UnitX();
  const Vec2 left(-ahead.y(), ahead.x());
  // The legs swing ahead of the hips and behind them in opposite phase.
  const double swing = walking ? config.leg_swing * std::sin(phase) : 0.0;
  const double half_width = 0.5 * config.hip_width;
  return {Cylinder{center, radius, height, id, config.hip_height},
          Cylinder{center + half_width * left + swing * ahead, config.leg_radius, config.hip_height, id, 0.0},
          Cylinder{center - half_width * left - swing * ahead, config.leg_radius, config.hip_height, id, 0.0}};
}

}  // namespace memnav
