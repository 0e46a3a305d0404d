#include "memnav/control/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>


namespace memnav {

namespace {

constexpr double kSampleSpacing = 0.1;  // along the straight segment [m]
constexpr double kReach = 0.3;          // GPDF distance error allowance near a cluster [m]
constexpr int kCorrections = 2;         // Newton steps back onto the isoline per rollout step
constexpr double kMinStep = 0.02;       // rollout step on the shortest boundaries [m]
constexpr int kLeafSamples = 4;         // pieces of the segment this short are sampled, not bounded
constexpr double kBoundRoundoff = 1e-9; // a bound this close to the clearance is not trusted [m]
// toward_target: the target's side of the tangent counts where the direction to the target
// is at least this far from the obstacle's normal (sin 6 degrees).
constexpr double kTargetSide = 0.1;

}  // namespace

Vec2 project_to_isoline(const DistanceField& field, Vec2 x, double level, int steps) {
  for (int i = 0; i < steps; ++i) {
    const FieldValue v = field.first_order(x);
    const double g2 = v.gradient.squaredNorm();
    if (g2 < 1e-12) break;
    const double error = v.distance - level;
    x -= error * v.gradient / g2;  // along the normal, not diagonally
    if (std::abs(error) < 1e-6) break;
  }
  return x;
}

Guidance::Guidance(const GuidanceConfig& config) : config_(config) { config_.validate(); }

namespace {

// Whether any of the samples k0..k1 (inclusive) of `at` lies closer than `clearance` to
// `f`. A piece whose distance bound is above it holds none and is not sampled; others are
// halved down to a few samples. The answer is the one sampling all of them gives: the
// bound only skips samples that cannot block.
template <typename At>
bool any_sample_within(const DistanceField& f, const At& at, int k0, int k1, double clearance) {
  if (k1 - k0 < kLeafSamples) {
    for (int k = k0; k <= k1; ++k) {
      if (f.distance(at(k)) < clearance) return true;
    }
    return false;
  }
  if (f.distance_bound(at(k0), at(k1)) >= clearance + kBoundRoundoff) return false;
  const int mid = (k0 + k1) / 2;
  return any_sample_within(f, at, k0, mid, clearance) || any_sample_within(f, at, mid + 1, k1, clearance);
}

}  // namespace

int Guidance::obstructing_field(const FieldSet& fields, const Vec2& robot, const Vec2& goal) const {
  const Vec2 segment = goal - robot;
  // Nearest first: the first cluster found obstructing is the answer.
  const auto& entries = fields.entries();
  std::vector<std::pair<double, int>> near;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].kind != FieldKind::Environment || entries[i].points.rows() == 0) continue;
    const double at_robot = entries[i].field->distance(robot);
    if (at_robot <= config_.activation_range) near.emplace_back(at_robot, static_cast<int>(i));
  }
  std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [at_robot, i] : near) {
    const FieldEntry& entry = entries[static_cast<std::size_t>(i)];
    // Only the part of the segment near the cluster can pass within `clearance` of it:
    // clip it to the points' bounding box grown by clearance plus a field-error allowance.
    const Vec2 lo = entry.points_lo.array() - kReach - config_.clearance;
    const Vec2 hi = entry.points_hi.array() + kReach + config_.clearance;
    // From one sample spacing ahead: the robot's own clearance is the CBF's business.
    double t0 = std::min(1.0, kSampleSpacing / std::max(segment.norm(), 1e-12)), t1 = 1.0;
    for (int axis = 0; axis < 2 && t0 <= t1; ++axis) {
      if (std::abs(segment[axis]) < 1e-12) {
        if (robot[axis] < lo[axis] || robot[axis] > hi[axis]) t1 = -1.0;
        continue;
      }
      double a = (lo[axis] - robot[axis]) / segment[axis], b = (hi[axis] - robot[axis]) / segment[axis];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a), t1 = std::min(t1, b);
    }
    if (t0 > t1) continue;
    const int samples = std::max(2, static_cast<int>(std::ceil((t1 - t0) * segment.norm() / kSampleSpacing)) + 1);
    const auto at = [&](int k) -> Vec2 { return robot + segment * (t0 + (t1 - t0) * k / (samples - 1)); };
    if (any_sample_within(*entry.field, at, 0, samples - 1, config_.clearance)) return i;
  }
  return -1;
}

namespace {

struct Rollout {
  Vec2 first = Vec2::Zero();  ///< the initial direction e^(0)
  std::vector<Vec2> path;
  double cost = 0.0;          ///< C^(N), or C where it passed `budget`
};

// One candidate: `steps` steps of `beta` along the isoline of `f` through `start` (level
// `level`), starting along `sign` times the tangent. Each step goes along the tangent, then
// Newton corrections go back onto the isoline (the first-order step drifts off it on curved
// boundaries); the last correction's gradient gives the next tangent. It stops once its
// cost passes `budget`: it has lost to the other candidate then.
Rollout roll_out(const DistanceField& f, const Vec2& start, double level, double sign, double beta, int steps,
                 const Vec2& goal, double budget) {
  Rollout r;
  Vec2 x = start;
  Vec2 n = f.normal(x);
  Vec2 e = sign * Vec2(-n.y(), n.x());
  r.first = e;
  r.path.push_back(x);
  for (int i = 0; i < steps && r.cost <= budget; ++i) {
    const Vec2 t(-n.y(), n.x());
    const Vec2 p = t.dot(e) * t;  // e projected on the tangent line
    const double norm = p.norm();
    if (norm < 1e-12) break;
    e = p / norm;
    x += beta * e;
    for (int k = 0; k < kCorrections; ++k) {
      const FieldValue v = f.first_order(x);
      const double g2 = v.gradient.squaredNorm();
      if (g2 < 1e-12) return r;
      x -= (v.distance - level) * v.gradient / g2;
      n = v.gradient / std::sqrt(g2);
    }
    r.cost += beta * (x - goal).norm();
    r.path.push_back(x);
  }
  return r;
}

}  // namespace

GuidanceResult Guidance::compute(const FieldSet& fields, const Vec2& robot, const Vec2& goal, bool narrow_stage) {
  GuidanceResult out;
  out.field_index = obstructing_field(fields, robot, goal);
  if (out.field_index < 0) {
    has_previous_ = false;
    return out;
  }
  const FieldEntry& entry = fields.entries()[static_cast<std::size_t>(out.field_index)];
  const DistanceField& f = *entry.field;
  out.start = narrow_stage ? project_to_isoline(f, robot, config_.narrow_level, config_.projection_steps) : robot;
  const double level = f.distance(out.start);
  // The whole boundary per candidate, so either rollout can round the obstacle and reach
  // an opening on its far side: N steps, or more of max_step on a long boundary. A longer
  // first-order step leaves the isoline by more than the Newton corrections bring back,
  // and lands on another branch of it (across a room, through a wall).
  out.beta = std::clamp(entry.boundary_length / config_.steps, kMinStep, config_.max_step);
  const int steps = std::max(config_.steps, static_cast<int>(std::ceil(entry.boundary_length / out.beta)));

  // Last cycle's direction gets the hysteresis bonus: its cost counts (1 - hysteresis).
  // It is rolled out first, as the likely winner; the other stops once it has lost.
  const Vec2 n0 = f.normal(out.start);
  const Vec2 tangent(-n0.y(), n0.x());
  const double side = tangent.dot((goal - out.start).normalized());
  if (config_.toward_target && std::abs(side) >= kTargetSide) {
    out.defined = true;
    out.phi = (side > 0.0 ? 1.0 : -1.0) * tangent.normalized();
    previous_phi_ = out.phi;
    has_previous_ = true;
    return out;
  }
  const double kept = has_previous_ && tangent.dot(previous_phi_) < 0.0 ? -1.0 : 1.0;
  const double weight[2] = {has_previous_ ? 1.0 - config_.hysteresis : 1.0, 1.0};
  const Rollout lead = roll_out(f, out.start, level, kept, out.beta, steps, goal, std::numeric_limits<double>::infinity());
  const Rollout other = roll_out(f, out.start, level, -kept, out.beta, steps, goal, weight[0] * lead.cost / weight[1]);
  const bool lead_wins = weight[0] * lead.cost <= weight[1] * other.cost;
  // cost[0] belongs to the rollout along +tangent, cost[1] to the one along -tangent.
  out.cost[kept > 0 ? 0 : 1] = lead.cost;
  out.cost[kept > 0 ? 1 : 0] = other.cost;
  const Rollout& best = lead_wins ? lead : other;
  out.defined = true;
  out.phi = best.first;
  out.rollout = best.path;
  previous_phi_ = out.phi;
  has_previous_ = true;
  return out;
}

}  // namespace memnav
