#include "memnav/sim/person_walk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "memnav/core/random.hpp"

namespace memnav {

namespace {

constexpr double kGoldenRatio = 1.6180339887498949;

// The smoothstep 3x^2 - 2x^3 and its integral from 0: the blend weight of the outgoing
// direction, and the share of the outgoing segment in the displacement so far.
double smoothstep(double x) { return x * x * (3.0 - 2.0 * x); }
double smoothstep_integral(double x) { return x * x * x * (1.0 - 0.5 * x); }

double wrap_angle(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

PersonWalk::PersonWalk(const std::vector<Vec2>& waypoints, double speed, double start_fraction,
                       const PersonWalkConfig& config, std::uint64_t seed)
    : speed_(speed), config_(config) {
  config.validate();
  if (waypoints.size() < 2) throw std::invalid_argument("a person's route needs at least 2 waypoints");
  if (!(speed > 0.0)) throw std::invalid_argument("a person's speed must be positive");
  corners_ = waypoints;
  corners_.push_back(waypoints.front());  // closed; a 2-point loop goes back and forth
  const std::size_t segments = waypoints.size();
  cumulative_.assign(1, 0.0);
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec2 d = corners_[k + 1] - corners_[k];
    const double length = d.norm();
    // The direction's length is rounded with one fused multiply-add, as numpy's BLAS vector
    // norm rounds it. The tables in docs/ were measured with this rounding, and the closed
    // loop turns a change of one ulp in where a person stands into other episodes.
    const double norm = std::sqrt(std::fma(d.y(), d.y(), d.x() * d.x()));
    direction_.push_back(d / std::max(norm, 1e-12));
    cumulative_.push_back(cumulative_.back() + length);
  }
  if (!(length() > 0.0)) throw std::invalid_argument("a person's route has zero length");
  // Each turn takes at most half of either segment it joins, so turns never overlap.
  const double half_window = 0.5 * speed * config.turn_time;
  for (std::size_t k = 0; k < segments; ++k) {
    const double in = cumulative_[k == 0 ? segments : k] - cumulative_[k == 0 ? segments - 1 : k - 1];
    const double out = cumulative_[k + 1] - cumulative_[k];
    half_turn_.push_back(std::min({half_window, 0.5 * in, 0.5 * out}));
  }
  offset_ = start_fraction * length();
  Rng rng(seed);
  omega_[0] = 2.0 * M_PI / config.speed_period;
  omega_[1] = omega_[0] / kGoldenRatio;
  phase_[0] = 2.0 * M_PI * rng.uniform();
  phase_[1] = 2.0 * M_PI * rng.uniform();
}

double PersonWalk::pace(double t) const {
  return 1.0 + 0.5 * config_.speed_variation * (std::sin(omega_[0] * t + phase_[0]) + std::sin(omega_[1] * t + phase_[1]));
}

double PersonWalk::clock(double t) const {
  double wander = 0.0;
  for (int i = 0; i < 2; ++i) wander += (std::cos(phase_[i]) - std::cos(omega_[i] * t + phase_[i])) / omega_[i];
  return t + 0.5 * config_.speed_variation * wander;
}

WalkState PersonWalk::at(double t) const {
  WalkState state;
  state.distance = speed_ * clock(t);
  double s = std::fmod(offset_ + state.distance, length());
  if (s < 0.0) s += length();
  on_route(s, state);
  state.velocity *= speed_ * pace(t);
  return state;
}

void PersonWalk::on_route(double s, WalkState& state) const {
  const std::size_t segments = direction_.size();
  const auto upper = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(upper - cumulative_.begin()) - 1, segments - 1);
  // The turn this point lies in, if any: at corner k (just past it) or at corner k + 1 (before it).
  std::size_t corner = segments;
  double past = 0.0;  // arc length past the corner (negative before it)
  if (s - cumulative_[k] < half_turn_[k]) {
    corner = k;
    past = s - cumulative_[k];
  } else if (cumulative_[k + 1] - s < half_turn_[(k + 1) % segments]) {
    corner = (k + 1) % segments;
    past = s - cumulative_[k + 1];
  }
  if (corner == segments) {
    state.position = corners_[k] + direction_[k] * (s - cumulative_[k]);
    state.velocity = direction_[k];
    state.facing = direction_[k];
    return;
  }
  const Vec2& in = direction_[(corner + segments - 1) % segments];
  const Vec2& out = direction_[corner];
  const double h = half_turn_[corner];
  const double x = (past + h) / (2.0 * h);
  const double w = smoothstep(x);
  const double shared = smoothstep_integral(x);
  state.position = corners_[corner] - h * in + 2.0 * h * ((x - shared) * in + shared * out);
  state.velocity = (1.0 - w) * in + w * out;
  const double heading_in = std::atan2(in.y(), in.x());
  double turn = wrap_angle(std::atan2(out.y(), out.x()) - heading_in);
  if (turn <= -M_PI + 1e-12) turn = M_PI;  // a reversal turns to the left
  const double heading = heading_in + w * turn;
  state.facing = Vec2(std::cos(heading), std::sin(heading));
}

}  // namespace memnav
