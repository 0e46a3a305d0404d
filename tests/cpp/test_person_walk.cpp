// A simulated person's walk: smooth turns at the waypoints and a pace that wanders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "memnav/sim/person_walk.hpp"

namespace memnav {
namespace {

PersonWalkConfig turning(double turn_time, double speed_variation = 0.0) {
  PersonWalkConfig c;
  c.turn_time = turn_time;
  c.speed_variation = speed_variation;
  return c;
}

// The largest change of the velocity [m/s] between samples dt [s] apart over [0, duration].
double largest_velocity_step(const PersonWalk& walk, double duration, double dt) {
  double largest = 0.0;
  Vec2 last = walk.at(0.0).velocity;
  for (double t = dt; t <= duration; t += dt) {
    const Vec2 v = walk.at(t).velocity;
    largest = std::max(largest, (v - last).norm());
    last = v;
  }
  return largest;
}

TEST(PersonWalk, AReversalSlowsTurnsAndSpeedsUpWithTheVelocityContinuous) {
  // Back and forth over 4 m at 1.3 m/s: the person reverses at each end.
  const std::vector<Vec2> route{Vec2(0.0, 0.0), Vec2(4.0, 0.0)};
  const double dt = 1e-3;
  const PersonWalk instant(route, 1.3, 0.0, turning(0.0), 1);
  const PersonWalk smooth(route, 1.3, 0.0, turning(1.0), 1);
  // Without a turn time the velocity steps by 2v at the end of the route...
  EXPECT_NEAR(largest_velocity_step(instant, 8.0, dt), 2.6, 1e-9);
  // ...with one it changes at most by the smoothstep's peak acceleration, 1.5 * 2v / turn_time.
  EXPECT_LT(largest_velocity_step(smooth, 8.0, dt), 1.5 * 2.6 * dt * 1.01);
  // The person comes to rest once in the turn and walks at full speed outside it.
  double slowest = 1e9;
  for (double t = 2.5; t <= 3.7; t += dt) slowest = std::min(slowest, smooth.at(t).velocity.norm());
  EXPECT_LT(slowest, 0.01);
  EXPECT_NEAR(smooth.at(1.0).velocity.norm(), 1.3, 1e-12);
  EXPECT_NEAR(smooth.at(4.5).velocity.norm(), 1.3, 1e-12);
  // The body turns round through the stop instead of flipping.
  double largest_turn = 0.0;
  for (double t = 2.5; t <= 3.7; t += dt) {
    const double c = smooth.at(t).facing.dot(smooth.at(t + dt).facing);
    largest_turn = std::max(largest_turn, std::acos(std::clamp(c, -1.0, 1.0)));
  }
  EXPECT_LT(largest_turn, 1.5 * M_PI * dt * 1.01);
  EXPECT_NEAR(smooth.at(4.5).facing.x(), -1.0, 1e-12);
}

TEST(PersonWalk, ARightAngleIsRoundedAndTheRouteRejoinedAfterTheTurn) {
  // A square of 4 m sides at 1 m/s, turn time 1 s: each turn spans 0.5 m either side of a corner.
  const std::vector<Vec2> square{Vec2(0.0, 0.0), Vec2(4.0, 0.0), Vec2(4.0, 4.0), Vec2(0.0, 4.0)};
  const PersonWalk walk(square, 1.0, 0.0, turning(1.0), 1);
  // At the corner's time the person walks at v cos(45 deg), inside the corner.
  const WalkState corner = walk.at(4.0);
  EXPECT_NEAR(corner.velocity.norm(), std::cos(M_PI / 4), 1e-12);
  EXPECT_LT(corner.position.x(), 4.0);
  EXPECT_GT(corner.position.y(), 0.0);
  // Half a window later it is back on the polyline, where constant speed would have put it.
  EXPECT_NEAR((walk.at(4.5).position - Vec2(4.0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((walk.at(3.5).position - Vec2(3.5, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((walk.at(17.0).position - Vec2(1.0, 0.0)).norm(), 0.0, 1e-9);  // once round and 1 m on
}

TEST(PersonWalk, ThePositionIsTheIntegralOfTheVelocityWithTurnsAndAWanderingPace) {
  const std::vector<Vec2> route{Vec2(0.0, 0.0), Vec2(5.0, 1.0), Vec2(3.0, 4.0)};
  const PersonWalk walk(route, 1.2, 0.3, turning(1.0, 0.2), 7);
  const double h = 1e-5;
  double pace_lo = 1e9, pace_hi = 0.0;
  for (double t = 0.0; t < 60.0; t += 0.37) {
    const WalkState s = walk.at(t);
    const Vec2 numeric = (walk.at(t + h).position - walk.at(t - h).position) / (2.0 * h);
    EXPECT_NEAR((numeric - s.velocity).norm(), 0.0, 1e-5) << "t = " << t;
    const double numeric_distance = (walk.at(t + h).distance - walk.at(t - h).distance) / (2.0 * h);
    pace_lo = std::min(pace_lo, numeric_distance / 1.2);
    pace_hi = std::max(pace_hi, numeric_distance / 1.2);
  }
  // The pace stays within 1 +- 0.2 and uses most of that range over a minute.
  EXPECT_GE(pace_lo, 0.8 - 1e-6);
  EXPECT_LE(pace_hi, 1.2 + 1e-6);
  EXPECT_LT(pace_lo, 0.9);
  EXPECT_GT(pace_hi, 1.1);
}

TEST(PersonWalk, NoTurnTimeAndASteadyPaceWalkThePolylineAtConstantSpeed) {
  const std::vector<Vec2> route{Vec2(0.0, 0.0), Vec2(4.0, 0.0)};
  const PersonWalk walk(route, 1.0, 0.0, turning(0.0), 3);
  EXPECT_NEAR((walk.at(1.0).position - Vec2(1.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((walk.at(5.0).position - Vec2(3.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((walk.at(5.0).velocity - Vec2(-1.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(walk.at(5.0).distance, 5.0);
}

TEST(PersonWalk, BadRoutesAreRefused) {
  EXPECT_THROW(PersonWalk({Vec2(1.0, 1.0)}, 1.0, 0.0, PersonWalkConfig{}, 0), std::invalid_argument);
  EXPECT_THROW(PersonWalk({Vec2(1.0, 1.0), Vec2(1.0, 1.0)}, 1.0, 0.0, PersonWalkConfig{}, 0), std::invalid_argument);
  EXPECT_THROW(PersonWalk({Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 0.0, 0.0, PersonWalkConfig{}, 0), std::invalid_argument);
  EXPECT_THROW(PersonWalk({Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 1.0, 0.0, turning(-1.0), 0), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
