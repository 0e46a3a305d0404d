#include "memnav/baselines/dwa/dwa_planner.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

namespace memnav {

DwaPlanner::DwaPlanner(const DwaConfig& config) : config_(config), critics_(config) { config_.validate(); }

void DwaPlanner::update_costmap(const OccupancyGrid& grid, const Eigen::Ref<const PointsXY>& scan_xy,
                                const Vec2& center) {
  const CostmapParams params{config_.costmap_size, config_.robot_radius, config_.inflation_radius,
                             config_.cost_scaling_factor};
  costmap_.update(grid, scan_xy, center, params);
}

void DwaPlanner::reset() {
  costmap_ = LocalCostmap{};
  critics_.reset();
  plan_.reset();
  following_ = false;
}

void DwaPlanner::follow(const Eigen::Ref<const PointsXY>& route) {
  critics_.reset();
  following_ = route.rows() > 0;
  if (!following_) {
    plan_.reset();
    return;
  }
  std::vector<Vec2> waypoints(static_cast<std::size_t>(route.rows()));
  for (Eigen::Index k = 0; k < route.rows(); ++k) waypoints[static_cast<std::size_t>(k)] = route.row(k).transpose();
  plan_.emplace(waypoints, costmap_.resolution());
}

DwaOutput DwaPlanner::step(const UnicycleState& s, const Command& last, const Vec2& target, double stamp) {
  if (costmap_.empty()) throw std::logic_error("DwaPlanner::step() before the first update_costmap()");
  const auto t0 = std::chrono::steady_clock::now();
  // A new plan resets the critics, as DWB's setPlan does. A followed route is the plan until
  // the next one; its end is the goal the critics steer to.
  if (!following_ && (!plan_ || plan_->target() != target || stamp - plan_stamp_ >= config_.replan_period)) {
    plan_.emplace(s.position(), target, costmap_.resolution());
    plan_stamp_ = stamp;
    critics_.reset();
  }
  const double reach = std::min(config_.forward_prune_distance, 0.5 * costmap_.width() * costmap_.resolution());
  const std::vector<Vec2> near = plan_->near(s.position(), reach);

  DwaOutput out;
  if (critics_.prepare(costmap_, s, last, near, plan_->target(), plan_->heading())) {
    double best_total = std::numeric_limits<double>::infinity();
    for (const Command& c : window_samples(config_, last)) {
      roll_out(config_, s, last, c, scratch_);
      CriticScores scores = critics_.score(scratch_, best_total);
      ++out.sampled;
      if (!scores.legal) {
        ++out.rejected[scores.rejected_by];
        continue;
      }
      ++out.legal;
      if (scores.total < best_total) {
        best_total = scores.total;
        out.best = std::move(scores);
        out.trajectory = scratch_;
      }
    }
  }
  if (out.legal == 0) {
    out.command = braking_command(config_.limits, last, config_.dt);
    out.outcome = ControlOutcome::Braking;
    out.trajectory = Trajectory{};
    out.best = CriticScores{};
  } else {
    out.command = out.trajectory.command;
    out.outcome = out.legal == out.sampled ? ControlOutcome::Nominal : ControlOutcome::Constrained;
  }
  if (out.legal > 0) critics_.debrief(out.command);  // a failed DWB step tells its critics nothing
  out.total_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace memnav
