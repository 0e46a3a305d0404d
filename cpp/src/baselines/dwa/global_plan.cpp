#include "memnav/baselines/dwa/global_plan.hpp"

#include <algorithm>
#include <cmath>

namespace memnav {

StraightPlan::StraightPlan(const Vec2& start, const Vec2& target, double spacing) : start_(start), target_(target) {
  const double length = (target - start).norm();
  const int n = static_cast<int>(std::floor(length / spacing));
  poses_.reserve(static_cast<std::size_t>(n) + 2);
  for (int k = 0; k <= n; ++k) poses_.push_back(start + (k * spacing / std::max(length, 1e-12)) * (target - start));
  if (poses_.back() != target) poses_.push_back(target);
}

std::vector<Vec2> StraightPlan::near(const Vec2& robot, double reach) {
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

double StraightPlan::heading() const {
  const Vec2 d = target_ - start_;
  return std::atan2(d.y(), d.x());
}

}  // namespace memnav
