#include "memnav/baselines/dwa/global_plan.hpp"

#include <cmath>
#include <stdexcept>

namespace memnav {

GlobalPlan::GlobalPlan(const std::vector<Vec2>& waypoints, double spacing) {
  if (waypoints.empty()) throw std::invalid_argument("GlobalPlan needs at least one waypoint");
  poses_.push_back(waypoints.front());
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    const Vec2 from = waypoints[w - 1], to = waypoints[w];
    const double length = (to - from).norm();
    for (int k = 1; k * spacing < length; ++k) poses_.push_back(from + (k * spacing / length) * (to - from));
    if (length > 0.0) poses_.push_back(to);
  }
}

std::vector<Vec2> GlobalPlan::near(const Vec2& robot, double reach) {
  // DWB looks for the first near pose only within `reach` of travel along the plan's remainder.
  double travelled = 0.0;
  std::size_t begin = first_;
  while (begin < poses_.size() && (poses_[begin] - robot).norm() >= reach) {
    if (begin > first_) travelled += (poses_[begin] - poses_[begin - 1]).norm();
    if (travelled > reach) return {};
    ++begin;
  }
  if (begin == poses_.size()) return {};
  first_ = begin;
  std::vector<Vec2> out;
  for (std::size_t k = begin; k < poses_.size() && (poses_[k] - robot).norm() <= reach; ++k) out.push_back(poses_[k]);
  return out;
}

double GlobalPlan::heading() const {
  if (poses_.size() < 2) return 0.0;
  const Vec2 d = poses_.back() - poses_[poses_.size() - 2];
  return std::atan2(d.y(), d.x());
}

}  // namespace memnav
