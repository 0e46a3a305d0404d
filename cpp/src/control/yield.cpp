#include "memnav/control/yield.hpp"

#include <cmath>


namespace memnav {

namespace {

// Below this length the gradient's part across the path gives no side to step to.
constexpr double kNoLateralDirection = 1e-3;
constexpr int kGoldenIterations = 20;  // shrinks the bracket by 1e-4
constexpr double kSearchFactor = 2.0;

}  // namespace

SweptDistance swept_distance(const DistanceField& field, const Vec2& sweep, const Vec2& q, const Vec2& right,
                             const YieldConfig& config) {
  // The search runs past the horizon so that a nearest tau beyond it is told apart from
  // one at it; yield_rows only takes interior ones within the horizon.
  const double T = kSearchFactor * config.horizon;
  auto d_at = [&](double tau) { return field.distance(q - tau * sweep); };
  // Coarse samples, then golden-section search in the bracket around the best one (exact
  // for a disc, whose distance along the path is convex in tau).
  const int k_max = config.samples;
  int best = 0;
  double best_d = d_at(0.0);
  for (int k = 1; k <= k_max; ++k) {
    const double d = d_at(T * k / k_max);
    if (d < best_d) best_d = d, best = k;
  }
  double lo = T * std::max(best - 1, 0) / k_max;
  double hi = T * std::min(best + 1, k_max) / k_max;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double da = d_at(a), db = d_at(b);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (da < db) {
      hi = b, b = a, db = da, a = hi - ratio * (hi - lo), da = d_at(a);
    } else {
      lo = a, a = b, da = db, b = lo + ratio * (hi - lo), db = d_at(b);
    }
  }
  SweptDistance out;
  out.tau = 0.5 * (lo + hi);
  out.distance = d_at(out.tau);
  if (best_d < out.distance) out.tau = T * best / k_max, out.distance = best_d;

  const Vec2 n = field.normal(q - out.tau * sweep);
  out.interior = out.tau > 1e-6 * T && out.tau < T * (1.0 - 1e-6);
  if (!out.interior) {
    out.direction = n;
    return out;
  }
  // Interior tau: the swept region's side, whose normal is across the path.
  const Vec2 across = Vec2(-sweep.y(), sweep.x()).normalized();
  const double side = n.dot(across);
  if (std::abs(side) > kNoLateralDirection) {
    out.direction = side > 0.0 ? across : Vec2(-across);
  } else {
    out.direction = right.dot(across) >= 0.0 ? across : Vec2(-across);
  }
  return out;
}

std::vector<CbfRow> yield_rows(const FieldSet& fields, const UnicycleState& s, const Command& last,
                               const BarrierConfig& barrier, const YieldConfig& config) {
  std::vector<CbfRow> rows;
  if (!config.enabled) return rows;
  const Vec2 e(std::cos(s.theta), std::sin(s.theta));
  const Vec2 e_perp(-e.y(), e.x());
  const double a = barrier.lookahead;
  const Vec2 p_a = s.position() + a * e;
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const FieldEntry& entry = entries[i];
    if (entry.kind != FieldKind::Dynamic || entry.velocity.norm() < config.min_speed) continue;
    const Vec2 sweep = entry.velocity - last.v * e;
    if (sweep.norm() < 1e-9) continue;
    const SweptDistance sd = swept_distance(*entry.field, sweep, p_a, -e_perp, config);
    // Only a closest approach ahead in time and within the horizon: at tau = 0 the obstacle
    // is moving away (the hard rows suffice), and at the end of a bounded sweep the
    // gradient points back along the path, which would make the robot back off in front of
    // the obstacle instead of stepping aside.
    if (!sd.interior || sd.tau > config.horizon) continue;
    // p_a leads the body by a: the margin covers it, as in the look-ahead barrier form.
    const double h = sd.distance - (barrier.robot_radius + a) - config.margin;
    if (h >= config.activation) continue;
    // S moves with the obstacle: d/dt h_y = direction . (d p_a/dt - v_o), with
    // d p_a/dt = [e, a e_perp] u (S's dependence on the robot's velocity is left out:
    // the row is soft).
    CbfRow row;
    row.a << sd.direction.dot(e), a * sd.direction.dot(e_perp);
    row.b = -config.gain * h + sd.direction.dot(entry.velocity);
    row.field_index = static_cast<int>(i);
    row.h = h;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace memnav
