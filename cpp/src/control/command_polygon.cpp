#include "memnav/control/command_polygon.hpp"

namespace memnav {

std::vector<Eigen::Vector2d> feasible_commands(const CommandBox& box, const std::vector<CbfRow>& rows,
                                               double tolerance) {
  std::vector<Eigen::Vector2d> poly = {{box.v_lo, box.omega_lo},
                                       {box.v_hi, box.omega_lo},
                                       {box.v_hi, box.omega_hi},
                                       {box.v_lo, box.omega_hi}};
  std::vector<Eigen::Vector2d> next;
  // Sutherland-Hodgman against one half-plane at a time; a convex polygon stays convex.
  for (const CbfRow& row : rows) {
    const Eigen::Vector2d a = row.a.transpose();
    const double b = row.b - tolerance;
    next.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& p = poly[i];
      const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
      const double sp = a.dot(p) - b;
      const double sq = a.dot(q) - b;
      if (sp >= 0.0) next.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) next.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    poly.swap(next);
    if (poly.empty()) break;
  }
  return poly;
}

}  // namespace memnav
