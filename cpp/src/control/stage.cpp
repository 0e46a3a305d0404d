#include "memnav/control/stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "memnav/core/fast_atan2.hpp"

namespace memnav {

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::Normal: return "normal";
    case Stage::Narrow: return "narrow";
    case Stage::Dynamic: return "dynamic";
  }
  return "unknown";
}

void StageConfig::validate() const {
  settings().check(*this);
  if (!(dynamic_gain <= normal_gain && normal_gain <= narrow_gain)) settings().fail(&StageConfig::normal_gain, *this);
  if (!(narrow_margin <= normal_margin && normal_margin <= dynamic_margin)) {
    settings().fail(&StageConfig::normal_margin, *this);
  }
}

BarrierParams StageConfig::params(Stage stage) const {
  switch (stage) {
    case Stage::Narrow: return {narrow_gain, narrow_margin};
    case Stage::Dynamic: return {dynamic_gain, dynamic_margin};
    default: return {normal_gain, normal_margin};
  }
}

namespace {

int bearing_bin(const Vec2& d, int bins) {
  const double bearing = fast_atan2(static_cast<float>(d.y()), static_cast<float>(d.x()));
  return std::clamp(static_cast<int>((bearing + M_PI) / (2.0 * M_PI / bins)), 0, bins - 1);
}

}  // namespace

bool Confinement::hides(const Vec2& at, const Vec2& target) const {
  if (d_bin.empty()) return false;
  const Vec2 d = target - at;
  return d_bin[static_cast<std::size_t>(bearing_bin(d, static_cast<int>(d_bin.size())))] < d.norm();
}

Confinement confinement(const FieldSet& fields, const Vec2& at, const StageConfig& config) {
  const int n = config.bins;
  const auto bins = static_cast<std::size_t>(n);
  const double inf = std::numeric_limits<double>::infinity();
  Confinement out;
  out.d_bin.assign(bins, inf);
  std::vector<double>& d_bin = out.d_bin;
  for (const FieldEntry& e : fields.entries()) {
    if (e.kind != FieldKind::Environment) continue;
    for (Eigen::Index i = 0; i < e.points.rows(); ++i) {
      const Vec2 p = e.points.row(i).transpose();
      const Vec2 d = p - at;
      const auto bin = static_cast<std::size_t>(bearing_bin(d, n));
      d_bin[bin] = std::min(d_bin[bin], d.norm());
    }
  }
  int blocked = 0;
  for (const double d : d_bin) blocked += d < config.d_confined;
  out.blocked_fraction = static_cast<double>(blocked) / n;
  out.confined = out.blocked_fraction >= config.confined_fraction;
  if (!out.confined) return out;
  // Openings: runs of bins that see much farther than the enclosure around them (a
  // door shows the room beyond), or see nothing at all. A run is delimited by jumps of
  // more than opening_jump between neighbours; its target lies on its middle bearing,
  // opening_depth beyond the nearer of its two edges (the door jambs).
  std::vector<double> sorted(d_bin);
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double typical = sorted[bins / 2];
  std::vector<bool> far(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    far[k] = !(d_bin[k] < config.d_confined) || d_bin[k] > typical + config.opening_jump;
  }
  double farthest = -1.0;
  for (std::size_t k = 0; k < bins; ++k) {
    // Start of a run: far bin whose predecessor is not far.
    const std::size_t previous = (k + bins - 1) % bins;
    if (!far[k] || far[previous]) continue;
    std::size_t length = 0;
    while (length < bins && far[(k + length) % bins]) ++length;
    const double before = d_bin[previous];
    const double after = d_bin[(k + length) % bins];
    const double jamb = std::min(before, after);
    if (!std::isfinite(jamb)) continue;
    const double bearing = -M_PI + (static_cast<double>(k) + 0.5 * static_cast<double>(length)) * 2.0 * M_PI / n;
    const Vec2 target = at + (jamb + config.opening_depth) * Vec2(std::cos(bearing), std::sin(bearing));
    const double reach = (target - at).norm();
    if (reach > farthest) {
      farthest = reach;
      out.opening = target;
    }
  }
  return out;
}

bool way_blocked(const FieldSet& fields, const Vec2& from, const Vec2& to, double clearance) {
  const Vec2 d = to - from;
  const double len2 = std::max(d.squaredNorm(), 1e-12);
  const double c2 = clearance * clearance;
  for (const FieldEntry& e : fields.entries()) {
    if (e.kind != FieldKind::Environment) continue;
    for (Eigen::Index i = 0; i < e.points.rows(); ++i) {
      const Vec2 q = e.points.row(i).transpose();
      const double t = std::clamp((q - from).dot(d) / len2, 0.0, 1.0);
      if ((q - (from + t * d)).squaredNorm() < c2) return true;
    }
  }
  return false;
}

double passage_width(const FieldSet& fields, const Vec2& at, const Vec2& direction, const StageConfig& config) {
  const Vec2 u = direction.normalized();
  const Vec2 v(-u.y(), u.x());
  std::vector<std::pair<int, Vec2>> inside;
  const auto& entries = fields.entries();
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (entries[k].kind != FieldKind::Environment) continue;
    for (Eigen::Index i = 0; i < entries[k].points.rows(); ++i) {
      const Vec2 d = entries[k].points.row(i).transpose() - at;
      if (std::abs(d.dot(u)) <= 0.5 * config.rect_length && std::abs(d.dot(v)) <= 0.5 * config.rect_width) {
        inside.emplace_back(static_cast<int>(k), d);
      }
    }
  }
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < inside.size(); ++i) {
    for (std::size_t j = i + 1; j < inside.size(); ++j) {
      if (inside[i].first == inside[j].first) continue;
      best2 = std::min(best2, (inside[i].second - inside[j].second).squaredNorm());
    }
  }
  return std::sqrt(best2);
}

StageSelector::StageSelector(const StageConfig& config) : config_(config) { config_.validate(); }

StageDecision StageSelector::select(const FieldSet& fields, const UnicycleState& robot, const Vec2& goal,
                                    const std::optional<Vec2>& phi) {
  StageDecision out;
  out.goal = goal;
  const Vec2 p = robot.position();
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].kind != FieldKind::Dynamic) continue;
    const FieldValue f = entries[i].field->evaluate(p);
    // grad_{p_c} d = -grad_p d: the obstacle closes in when grad_p d . v_obs > v_close.
    if (f.distance < config_.r_close && f.gradient.dot(entries[i].velocity) > config_.v_close) {
      out.stage = Stage::Dynamic;
      out.dynamic_trigger = static_cast<int>(i);
      break;
    }
  }

  const Confinement robot_box = confinement(fields, p, config_);
  out.robot_confined = robot_box.confined;
  // The temporary target lives until the robot reaches it: near the door, still inside,
  // the robot is no longer confined (the door's bins open up), and dropping the target
  // there leaves it facing the wall between it and the real goal.
  // Once the goal is in view the direct way to it is open, and the target has done its job.
  const bool goal_hidden = robot_box.hides(p, goal);
  if (temporary_ && ((*temporary_ - p).norm() < config_.temporary_reached || !goal_hidden ||
                     way_blocked(fields, p, *temporary_, config_.opening_clearance))) {
    temporary_.reset();
  }
  if (robot_box.confined && goal_hidden && !temporary_ && robot_box.opening &&
      !way_blocked(fields, p, *robot_box.opening, config_.opening_clearance)) {
    temporary_ = robot_box.opening;
  }
  if (temporary_) {
    out.goal = *temporary_;
    out.temporary_goal = true;
  }
  out.goal_confined = !robot_box.confined && confinement(fields, goal, config_).confined;
  const Vec2 along = phi ? *phi : Vec2(std::cos(robot.theta), std::sin(robot.theta));
  out.passage = passage_width(fields, p, along, config_);
  if (out.stage == Stage::Dynamic) return out;
  const bool narrow = out.passage < config_.r_narrow || robot_box.confined ||
                      (out.goal_confined && (goal - p).norm() < config_.goal_near);
  out.stage = narrow ? Stage::Narrow : Stage::Normal;
  return out;
}

}  // namespace memnav
