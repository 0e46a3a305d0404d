#include "memnav/control/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


namespace memnav {

namespace {

constexpr double kSampleSpacing = 0.1;  // along the straight segment [m]
constexpr double kReach = 0.3;          // GPDF distance error allowance near a cluster [m]
constexpr int kCorrections = 2;         // Newton steps back onto the isoline per rollout step
constexpr double kMinStep = 0.02;       // rollout step on the shortest boundaries [m]

}  // namespace

Vec2 project_to_isoline(const DistanceField& field, Vec2 x, double level, int steps) {
  for (int i = 0; i < steps; ++i) {
    const FieldValue v = field.evaluate(x);
    const double g2 = v.gradient.squaredNorm();
    if (g2 < 1e-12) break;
    const double error = v.distance - level;
    x -= error * v.gradient / g2;  // along the normal, not diagonally
    if (std::abs(error) < 1e-6) break;
  }
  return x;
}

Guidance::Guidance(const GuidanceConfig& config) : config_(config) { config_.validate(); }

int Guidance::obstructing_field(const FieldSet& fields, const Vec2& robot, const Vec2& goal) const {
  const Vec2 segment = goal - robot;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].kind != FieldKind::Environment || entries[i].points.rows() == 0) continue;
    const DistanceField& f = *entries[i].field;
    const double at_robot = f.distance(robot);
    if (at_robot > config_.activation_range || at_robot >= best_distance) continue;
    // Only the part of the segment near the cluster can pass within `clearance` of it:
    // clip it to the points' bounding box grown by clearance plus a field-error allowance.
    const Vec2 lo = entries[i].points.colwise().minCoeff().transpose().array() - kReach - config_.clearance;
    const Vec2 hi = entries[i].points.colwise().maxCoeff().transpose().array() + kReach + config_.clearance;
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
    bool blocks = false;
    for (int k = 0; k < samples && !blocks; ++k) {
      blocks = f.distance(robot + segment * (t0 + (t1 - t0) * k / (samples - 1))) < config_.clearance;
    }
    if (blocks) {
      best = static_cast<int>(i);
      best_distance = at_robot;
    }
  }
  return best;
}

GuidanceResult Guidance::compute(const FieldSet& fields, const Vec2& robot, const Vec2& goal, bool from_zero_isoline) {
  GuidanceResult out;
  out.field_index = obstructing_field(fields, robot, goal);
  if (out.field_index < 0) {
    has_previous_ = false;
    return out;
  }
  const FieldEntry& entry = fields.entries()[static_cast<std::size_t>(out.field_index)];
  const DistanceField& f = *entry.field;
  out.start = from_zero_isoline ? project_to_isoline(f, robot, 0.0, config_.projection_steps) : robot;
  const double level = f.distance(out.start);
  // The whole boundary per candidate, so either rollout can round the obstacle and reach
  // an opening on its far side: N steps, or more of max_step on a long boundary. A longer
  // first-order step leaves the isoline by more than the Newton corrections bring back,
  // and lands on another branch of it (across a room, through a wall).
  out.beta = std::clamp(entry.boundary_length / config_.steps, kMinStep, config_.max_step);
  const int steps = std::max(config_.steps, static_cast<int>(std::ceil(entry.boundary_length / out.beta)));

  Vec2 first[2];
  std::vector<Vec2> paths[2];
  // Each step goes along the tangent, then Newton corrections go back onto the isoline (the
  // first-order step drifts off it on curved boundaries); the last correction's gradient
  // gives the next tangent.
  for (int c = 0; c < 2; ++c) {
    Vec2 x = out.start;
    Vec2 n = f.normal(x);
    Vec2 e = (c == 0 ? 1.0 : -1.0) * Vec2(-n.y(), n.x());
    first[c] = e;
    double cost = 0.0;
    paths[c].push_back(x);
    for (int i = 0; i < steps; ++i) {
      const Vec2 t(-n.y(), n.x());
      const Vec2 p = t.dot(e) * t;  // e projected on the tangent line
      const double norm = p.norm();
      if (norm < 1e-12) break;
      e = p / norm;
      x += out.beta * e;
      bool flat = false;
      for (int k = 0; k < kCorrections && !flat; ++k) {
        const FieldValue v = f.evaluate(x);
        const double g2 = v.gradient.squaredNorm();
        flat = g2 < 1e-12;
        if (flat) break;
        x -= (v.distance - level) * v.gradient / g2;
        n = v.gradient / std::sqrt(g2);
      }
      if (flat) break;
      cost += out.beta * (x - goal).norm();
      paths[c].push_back(x);
    }
    out.cost[c] = cost;
  }
  double effective[2] = {out.cost[0], out.cost[1]};
  if (has_previous_) {
    for (int c = 0; c < 2; ++c) {
      if (first[c].dot(previous_phi_) > 0.0) effective[c] *= 1.0 - config_.hysteresis;
    }
  }
  const int best = effective[0] <= effective[1] ? 0 : 1;
  out.defined = true;
  out.phi = first[best];
  out.rollout = std::move(paths[best]);
  previous_phi_ = out.phi;
  has_previous_ = true;
  return out;
}

}  // namespace memnav
