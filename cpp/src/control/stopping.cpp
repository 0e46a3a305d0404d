#include "memnav/control/stopping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace memnav {

namespace {

// Sphere-tracing steps never shorter than this [m], so that a run grazing a boundary ends.
constexpr double kMinStep = 0.01;

// Distance from q to the box [lo, hi] [m]: a lower bound on the distance to its points.
double box_distance(const Vec2& q, const Vec2& lo, const Vec2& hi) {
  return std::hypot(std::max({lo.x() - q.x(), 0.0, q.x() - hi.x()}), std::max({lo.y() - q.y(), 0.0, q.y() - hi.y()}));
}

}  // namespace

double free_run(const FieldSet& fields, const Vec2& p, const Vec2& direction, double radius, double horizon) {
  // Only the environment fields whose points can come within reach of the run.
  std::vector<const DistanceField*> near;
  for (const FieldEntry& e : fields.entries()) {
    if (e.kind != FieldKind::Environment) continue;
    if (box_distance(p, e.points_lo, e.points_hi) <= horizon + radius) near.push_back(e.field.get());
  }
  double s = 0.0;
  while (s < horizon) {
    const Vec2 q = p + s * direction;
    double clearance = std::numeric_limits<double>::infinity();
    for (const DistanceField* f : near) clearance = std::min(clearance, f->clearance(q).distance);
    const double gap = clearance - radius;
    if (gap <= 0.0) return s;
    s += std::max(gap, kMinStep);
  }
  return horizon;
}

CommandBox held_to_stopping_distance(CommandBox box, double run_forward, double run_backward, double accel_max,
                                     double margin) {
  const double forward = std::sqrt(2.0 * accel_max * std::max(run_forward - margin, 0.0));
  const double backward = std::sqrt(2.0 * accel_max * std::max(run_backward - margin, 0.0));
  box.v_hi = std::max(std::min(box.v_hi, forward), box.v_lo);
  box.v_lo = std::min(std::max(box.v_lo, -backward), box.v_hi);
  return box;
}

}  // namespace memnav
