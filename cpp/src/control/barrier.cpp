#include "memnav/control/barrier.hpp"

#include <cmath>


namespace memnav {

namespace {

// The field's value that h is built on (BarrierDistance).
FieldValue barrier_field(const DistanceField& field, const Vec2& q, const BarrierConfig& config, bool with_hessian) {
  if (config.distance == BarrierDistance::Clearance) return field.clearance(q);
  return with_hessian ? field.evaluate(q) : field.first_order(q);
}

// The bounded form's heading term s(x) of x = <e, n>, with its slope: a smooth minimum of x
// and the cap c = delta / w, c - softplus(k (c - x)) / k, which never exceeds min(x, c)
// (softplus(y) >= max(0, y)) and lies within ln(2) / k of it. A hard minimum would switch
// the row's turn coefficient on and off as the robot's heading crosses the cap, which in
// a narrow aisle (c = 0, the heading parallel to the walls) it does every step.
struct HeadingTerm {
  double value, slope;
};
constexpr double kHeadingSharpness = 10.0;  // k: 3.5 mm below the hard minimum at its corner, for w = 0.05 m

HeadingTerm capped_heading(double x, double cap) {
  const double y = kHeadingSharpness * (cap - x);
  const double softplus = y > 30.0 ? y : std::log1p(std::exp(y));
  return {cap - softplus / kHeadingSharpness, 1.0 / (1.0 + std::exp(-y))};
}

// The share of the deceleration limit the stopping point is computed with: braking at the
// full limit then brings p_s back by (1 / share - 1) v dt per period, which covers the
// period's own discretisation (about decel_max dt^2).
constexpr double kStoppingDecelShare = 0.8;

}  // namespace

BarrierValue evaluate_barrier(const DistanceField& field, const Vec2& obstacle_velocity, const UnicycleState& s,
                              const BarrierConfig& config, double margin) {
  const Vec2 e(std::cos(s.theta), std::sin(s.theta));
  const Vec2 e_perp(-std::sin(s.theta), std::cos(s.theta));
  BarrierValue out;
  if (config.form == BarrierForm::LookAhead) {
    const double a = config.lookahead;
    const Vec2 p_a = s.position() + a * e;
    const FieldValue f = barrier_field(field, p_a, config, /*with_hessian=*/false);
    out.h = f.distance - (config.robot_radius + a) - margin;
    // d p_a / dt = [e, a e_perp] u; the obstacle moving at v_o moves the field with it.
    out.lg_h << f.gradient.dot(e), a * f.gradient.dot(e_perp);
    out.drift = -f.gradient.dot(obstacle_velocity);
    return out;
  }
  const FieldValue f = barrier_field(field, s.position(), config, /*with_hessian=*/true);
  const double norm = std::max(f.gradient.norm(), 1e-12);
  const Vec2 n = f.gradient / norm;
  // dn/dp = (I - n n^T) H / |grad d|
  const Eigen::Matrix2d dn_dp = (Eigen::Matrix2d::Identity() - n * n.transpose()) * f.hessian / norm;
  const double w = config.heading_weight;
  const bool capped = config.form == BarrierForm::HeadingBounded && w > 0.0;
  const HeadingTerm t = capped ? capped_heading(e.dot(n), margin / w) : HeadingTerm{e.dot(n), 1.0};
  out.h = f.distance + w * t.value - config.robot_radius - margin;
  // p moves along e with v; e turns with omega; the field moves with the obstacle.
  const double ws = w * t.slope;
  out.lg_h << f.gradient.dot(e) + ws * e.dot(dn_dp * e), ws * e_perp.dot(n);
  out.drift = -(f.gradient.dot(obstacle_velocity) + ws * e.dot(dn_dp * obstacle_velocity));
  return out;
}

std::vector<CbfRow> cbf_rows(const FieldSet& fields, const UnicycleState& s, const BarrierConfig& config,
                             const RowParams& params) {
  std::vector<CbfRow> rows;
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const FieldEntry& e = entries[i];
    // Range gate on the raw field distance at the robot: cheap, and a field out of range
    // cannot constrain the next step.
    if (e.field->distance(s.position()) > config.sensing_range) continue;
    const BarrierParams& p = e.kind == FieldKind::Environment ? params.environment : params.dynamic;
    const BarrierValue b = evaluate_barrier(*e.field, e.velocity, s, config, p.margin);
    rows.push_back({b.lg_h, -p.gain * b.h - b.drift, static_cast<int>(i), b.h});
  }
  return rows;
}

std::vector<CbfRow> cbf_rows(const FieldSet& fields, const UnicycleState& s, const BarrierConfig& config,
                             const BarrierParams& params) {
  return cbf_rows(fields, s, config, RowParams{params, params});
}

std::vector<CbfRow> stopping_rows(const FieldSet& fields, const UnicycleState& s, const Command& last,
                                  const BarrierConfig& config, const BarrierParams& params, double decel_max,
                                  double dt) {
  std::vector<CbfRow> rows;
  if (!config.stopping_rows) return rows;
  const double b = kStoppingDecelShare * decel_max;
  const Vec2 e(std::cos(s.theta), std::sin(s.theta));
  const Vec2 e_perp(-e.y(), e.x());
  const double sigma = last.v * std::abs(last.v) / (2.0 * b);
  const Vec2 p_s = s.position() + sigma * e;
  const double stretch = std::abs(last.v) / (b * dt);  // d sigma / d v' over one period, per dt
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const FieldEntry& entry = entries[i];
    if (entry.kind != FieldKind::Environment) continue;
    if (entry.field->distance(s.position()) > config.sensing_range) continue;
    const FieldValue f = barrier_field(*entry.field, p_s, config, /*with_hessian=*/false);
    const double h = f.distance - config.robot_radius - params.margin;
    const double along = f.gradient.dot(e);
    CbfRow row;
    row.a << along * (1.0 + stretch), sigma * f.gradient.dot(e_perp);
    row.b = -params.gain * h + along * stretch * last.v;
    row.field_index = static_cast<int>(i);
    row.h = h;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace memnav
