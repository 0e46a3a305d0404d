#include "memnav/baselines/dwa/critics.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace memnav {
namespace {

double wrap(double angle) { return std::remainder(angle, 2.0 * M_PI); }

}  // namespace

void DwbCritics::reset() {
  in_window_ = false;
  rotating_ = false;
  v_trend_ = Trend{};
  omega_trend_ = Trend{};
}

bool DwbCritics::prepare(const LocalCostmap& costmap, const UnicycleState& pose, const Command& velocity,
                         const std::vector<Vec2>& plan, const Vec2& goal, double goal_yaw) {
  costmap_ = &costmap;
  pose_ = pose;
  const Vec2 p = pose.position();
  const double distance = (goal - p).norm();

  // RotateToGoal's window is sticky: once inside, the robot finishes there.
  in_window_ = in_window_ || distance <= config_.xy_goal_tolerance;
  speed_sq_ = velocity.v * velocity.v;
  rotating_ = rotating_ || (in_window_ && speed_sq_ <= config_.trans_stopped_velocity * config_.trans_stopped_velocity);
  goal_yaw_ = goal_yaw;
  plan_.path_align_active = distance > config_.forward_point_distance;

  // The plan's cells from its first pose on the costmap to the last before it leaves it.
  plan_.cells.clear();
  int i = 0, j = 0;
  Vec2 end = p;  // the last plan pose on the costmap
  for (const Vec2& xy : plan) {
    if (!costmap.cell_of(xy, &i, &j)) {
      if (!plan_.cells.empty()) break;
      continue;
    }
    end = xy;
    if (plan_.cells.empty() || plan_.cells.back() != Eigen::Vector2i(i, j)) plan_.cells.emplace_back(i, j);
  }
  if (plan_.cells.empty()) return false;
  plan_.goal_cell = plan_.cells.back();
  // GoalAlign draws the robot's nose to the plan's end moved on toward the goal: the last
  // costmap cell on the way there, at the costmap's resolution.
  const Vec2 to_goal = distance > 0.0 ? Vec2((goal - p) / distance) : Vec2(std::cos(pose.theta), std::sin(pose.theta));
  plan_.align_cell = plan_.goal_cell;
  const double res = costmap.resolution();
  const int n = static_cast<int>(std::ceil(config_.forward_point_distance / res));
  for (int k = 1; k <= n; ++k) {
    if (!costmap.cell_of(end + std::min(k * res, config_.forward_point_distance) * to_goal, &i, &j)) break;
    plan_.align_cell = {i, j};
  }
  return true;
}

CriticScores DwbCritics::score(const Trajectory& t, double bound) const {
  CriticScores s;
  auto reject = [&s](const char* critic) {
    s.legal = false;
    s.rejected_by = critic;
    return s;
  };
  // Adds one weighted value; true once the total is past the bound.
  auto add = [&s, bound](double& field, double weight, double value) {
    field = weight * value;
    s.total += field;
    return s.total > bound;
  };
  const UnicycleState& end = t.poses.back();
  double value = 0.0;
  if (config_.rotate_to_goal_scale > 0.0) {
    if (!rotate_to_goal(t, &value)) return reject("RotateToGoal");
    if (add(s.rotate_to_goal, config_.rotate_to_goal_scale, value)) return s;
  }
  if (oscillating(t.command)) return reject("Oscillation");
  if (config_.base_obstacle_scale > 0.0) {
    if (!base_obstacle(t, &value)) return reject("BaseObstacle");
    if (add(s.base_obstacle, config_.base_obstacle_scale, value)) return s;
  }
  if (config_.goal_align_scale > 0.0) {
    if (!cells_to(forward_point(end), plan_.align_cell, &value)) return reject("GoalAlign");
    if (add(s.goal_align, config_.goal_align_scale, value)) return s;
  }
  if (config_.path_align_scale > 0.0 && plan_.path_align_active) {
    if (!cells_to_plan(forward_point(end), &value)) return reject("PathAlign");
    if (add(s.path_align, 0.5 * costmap_->resolution() * config_.path_align_scale, value)) return s;
  }
  if (config_.path_dist_scale > 0.0) {
    if (!all_on_costmap(t) || !cells_to_plan(end.position(), &value)) return reject("PathDist");
    if (add(s.path_dist, config_.path_dist_scale, value)) return s;
  }
  if (config_.goal_dist_scale > 0.0) {
    if (!all_on_costmap(t) || !cells_to(end.position(), plan_.goal_cell, &value)) return reject("GoalDist");
    add(s.goal_dist, config_.goal_dist_scale, value);
  }
  return s;
}

bool DwbCritics::rotate_to_goal(const Trajectory& t, double* value) const {
  *value = 0.0;
  if (!in_window_) return true;
  const double heading_error = std::abs(wrap(t.poses.back().theta - goal_yaw_));
  const double speed_sq = t.command.v * t.command.v;
  if (!rotating_) {
    if (speed_sq >= speed_sq_) return false;  // not slowing down near the goal
    *value = config_.slowing_factor * speed_sq + heading_error;
    return true;
  }
  if (t.command.v != 0.0) return false;  // only turning in place once stopped there
  *value = heading_error;
  return true;
}

bool DwbCritics::oscillating(const Command& c) const { return v_trend_.forbids(c.v) || omega_trend_.forbids(c.omega); }

bool DwbCritics::base_obstacle(const Trajectory& t, double* value) const {
  for (const UnicycleState& pose : t.poses) {
    if (costmap_->cost_at(pose.position()) >= LocalCostmap::kInscribed) return false;
  }
  *value = costmap_->cost_at(t.poses.back().position());
  return true;
}

bool DwbCritics::cells_to(const Vec2& xy, const Eigen::Vector2i& target, double* value) const {
  int i = 0, j = 0;
  if (!costmap_->cell_of(xy, &i, &j)) return false;
  *value = std::abs(i - target.x()) + std::abs(j - target.y());
  return true;
}

bool DwbCritics::cells_to_plan(const Vec2& xy, double* value) const {
  int i = 0, j = 0;
  if (!costmap_->cell_of(xy, &i, &j)) return false;
  // The brushfire reaches each cell from the plan cell nearest it (Euclidean), and DWB
  // scores the Manhattan distance to that cell.
  int best_d2 = std::numeric_limits<int>::max();
  Eigen::Vector2i nearest = plan_.cells.front();
  for (const Eigen::Vector2i& c : plan_.cells) {
    const int dx = i - c.x(), dy = j - c.y();
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      nearest = c;
    }
  }
  *value = std::abs(i - nearest.x()) + std::abs(j - nearest.y());
  return true;
}

bool DwbCritics::all_on_costmap(const Trajectory& t) const {
  int i = 0, j = 0;
  for (const UnicycleState& pose : t.poses) {
    if (!costmap_->cell_of(pose.position(), &i, &j)) return false;
  }
  return true;
}

Vec2 DwbCritics::forward_point(const UnicycleState& s) const {
  return s.position() + config_.forward_point_distance * Vec2(std::cos(s.theta), std::sin(s.theta));
}

bool DwbCritics::Trend::update(double value) {
  bool flipped_now = false;
  if (value < 0.0) {
    if (sign > 0) negative_only = flipped_now = true;
    sign = -1;
  } else if (value > 0.0) {
    if (sign < 0) positive_only = flipped_now = true;
    sign = 1;
  }
  return flipped_now;
}

void DwbCritics::debrief(const Command& chosen) {
  bool flipped_now = v_trend_.update(chosen.v);
  // Turn-rate flips count only while the robot hardly moves (it may weave while driving).
  if (std::abs(chosen.v) <= config_.x_only_threshold) flipped_now = omega_trend_.update(chosen.omega) || flipped_now;
  if (flipped_now) flip_pose_ = pose_;
  if (!v_trend_.flipped() && !omega_trend_.flipped()) return;
  const bool moved = (pose_.position() - flip_pose_.position()).norm() > config_.oscillation_reset_dist;
  const bool turned = std::abs(wrap(pose_.theta - flip_pose_.theta)) > config_.oscillation_reset_angle;
  if (moved || turned) {
    v_trend_ = Trend{};
    omega_trend_ = Trend{};
  }
}

}  // namespace memnav
