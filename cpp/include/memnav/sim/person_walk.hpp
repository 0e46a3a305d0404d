#pragma once
// A person walking a closed loop of waypoints, as people walk it: slowing into each turn,
// turning, and speeding up out of it, at a pace that wanders a little around the nominal
// speed. Position, velocity and acceleration stay continuous; a two-point loop is walked back
// and forth, stopping and turning round at each end rather than reversing its velocity in
// one step.
//
// The turn: over a window of `turn_time` seconds centred on the waypoint, the velocity blends
// from the incoming to the outgoing segment's, v ((1 - w) u_in + w u_out), with w the
// smoothstep 3x^2 - 2x^3 of the window's fraction x. The blend's displacement over the window
// equals the polyline's, so the person rejoins its route exactly after the turn; the corner is
// rounded inward, and the speed at the waypoint is v cos(theta / 2) for a turn of theta (zero
// for a reversal). The window shrinks where a segment is shorter than v turn_time, so two
// turns never overlap.
//
// The pace: the person walks the route on a clock that runs at 1 + a (sin(w1 t + p1) +
// sin(w2 t + p2)) / 2 of real time, a = speed_variation, with periods speed_period and
// speed_period times the golden ratio (so the pace never repeats exactly) and phases drawn
// from the seed.

#include <cstdint>
#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

struct PersonWalkConfig {
  double turn_time = 1.0;
  double speed_variation = 0.1;
  double speed_period = 10.0;
  static const Settings<PersonWalkConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<PersonWalkConfig>& PersonWalkConfig::settings() {
  static const auto table = Settings<PersonWalkConfig>("sim", "PersonWalkConfig", "person_")
      .real(MEMNAV_MEMBER(PersonWalkConfig, turn_time), "s", Range().ge(0.0).le(10.0),
            "time a person takes to slow, turn and speed up again at a waypoint (about 1 s for a person; 0 turns "
            "in no time, reversing at once at the end of a two-point route)")
      .real(MEMNAV_MEMBER(PersonWalkConfig, speed_variation), "", Range().ge(0.0).lt(1.0),
            "largest relative change of a person's pace along the route (0.1: between 0.9 and 1.1 times the speed)")
      .real(MEMNAV_MEMBER(PersonWalkConfig, speed_period), "s", Range().gt(0.0).le(1000.0),
            "period of the slower of the pace's two oscillations");
  return table;
}

/// Where a person is at one instant [m, m/s, rad].
struct WalkState {
  Vec2 position;
  Vec2 velocity;
  /// Unit vector the body faces: along the velocity while walking, turning smoothly through
  /// each turn (also where a reversal stops the person).
  Vec2 facing;
  /// Distance along the route walked since t = 0 [m], for the gait.
  double distance = 0.0;
};

class PersonWalk {
 public:
  /// A closed loop through `waypoints` [m] walked at `speed` [m/s], starting `start_fraction`
  /// of the way round; `seed` draws the phases of the pace. Throws std::invalid_argument for
  /// fewer than two waypoints, a route of zero length or a speed that is not positive.
  PersonWalk(const std::vector<Vec2>& waypoints, double speed, double start_fraction, const PersonWalkConfig& config,
             std::uint64_t seed);

  /// The state at time `t` [s].
  WalkState at(double t) const;

  double length() const { return cumulative_.back(); }

 private:
  // The point, the velocity direction times the pace factor and the facing at arc length `s`
  // of the polyline walked at unit pace.
  void on_route(double s, WalkState& state) const;
  double clock(double t) const;
  double pace(double t) const;

  std::vector<Vec2> corners_;       // the loop's waypoints, the first repeated at the end
  std::vector<Vec2> direction_;     // unit direction of segment k (corner k to k + 1)
  std::vector<double> cumulative_;  // arc length at corner k
  std::vector<double> half_turn_;   // half the turn window at corner k, in arc length [m]
  double speed_;
  double offset_;
  PersonWalkConfig config_;
  double omega_[2];
  double phase_[2];
};

}  // namespace memnav
