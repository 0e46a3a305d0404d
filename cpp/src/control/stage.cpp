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
  if (!(confined_release <= confined_fraction)) settings().fail(&StageConfig::confined_release, *this);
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

inline int bearing_bin(double dx, double dy, int bins) {
  const double bearing = fast_atan2(static_cast<float>(dy), static_cast<float>(dx));
  return std::clamp(static_cast<int>((bearing + M_PI) / (2.0 * M_PI / bins)), 0, bins - 1);
}

}  // namespace

bool Confinement::hides(const Vec2& at, const Vec2& target) const {
  if (d_bin.empty()) return false;
  const Vec2 d = target - at;
  return d_bin[static_cast<std::size_t>(bearing_bin(d.x(), d.y(), static_cast<int>(d_bin.size())))] < d.norm();
}

namespace {

// The distance from `at` and the bearing bin of each of `points`, in passes without
// branches that the compiler vectorises.
void distances_and_bins(const PointsXY& points, const Vec2& at, int bins, Eigen::ArrayXd& dist, Eigen::ArrayXi& bin) {
  const Eigen::ArrayXd dx = points.col(0).array() - at.x();
  const Eigen::ArrayXd dy = points.col(1).array() - at.y();
  dist = (dx.square() + dy.square()).sqrt();
  bin.resize(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) bin[i] = bearing_bin(dx[i], dy[i], bins);
}

// d_bin, the point giving it and that point's FieldSet entry, for each of the bearing
// bins around `at`; and the barrier that blocks the most bins on its own (a point nearer
// than d_confined in the bin), with the share of the bins it blocks.
void bin_points(const FieldSet& fields, const Barriers& barriers, const Vec2& at, const StageConfig& config,
                Confinement& out) {
  const auto bins = static_cast<std::size_t>(config.bins);
  out.d_bin.assign(bins, std::numeric_limits<double>::infinity());
  out.nearest.assign(bins, Vec2::Zero());
  out.owner.assign(bins, -1);
  const auto& entries = fields.entries();
  // blocks[b * bins + bin]: barrier b (its lowest entry index) has a point nearer than
  // d_confined in that bin.
  std::vector<char> blocks(entries.size() * bins, 0);
  Eigen::ArrayXd dist;
  Eigen::ArrayXi bin_of;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const int barrier = barriers.of_entry[k];
    if (barrier < 0) continue;
    const PointsXY& pts = entries[k].points;
    distances_and_bins(pts, at, config.bins, dist, bin_of);
    char* row = blocks.data() + static_cast<std::size_t>(barrier) * bins;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const auto bin = static_cast<std::size_t>(bin_of[i]);
      row[bin] |= dist[i] < config.d_confined;
      if (dist[i] < out.d_bin[bin]) {
        out.d_bin[bin] = dist[i];
        out.nearest[bin] = pts.row(i).transpose();
        out.owner[bin] = static_cast<int>(k);
      }
    }
  }
  std::size_t most = 0;
  for (std::size_t b = 0; b < entries.size(); ++b) {
    const auto row = blocks.begin() + static_cast<std::ptrdiff_t>(b * bins);
    const auto count = static_cast<std::size_t>(std::count(row, row + static_cast<std::ptrdiff_t>(bins), 1));
    if (count > most) {
      most = count;
      out.enclosing = static_cast<int>(b);
    }
  }
  out.blocked_fraction = static_cast<double>(most) / static_cast<double>(bins);
}

// The other side of the gap beyond the jump from bin `near` (the jamb) stepping by `step`
// (+1 or -1 bins): of the bins that lie more than `jump` beyond the jamb, and the first bin
// that does not (where the enclosure closes again), the point nearest the jamb. False when
// those bins hold no point.
bool other_side(const Confinement& c, std::size_t near, int step, double jump, Vec2& across) {
  const std::size_t n = c.d_bin.size();
  const Vec2& jamb = c.nearest[near];
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < n; ++i) {
    const std::size_t j = step > 0 ? (near + i) % n : (near + n - i) % n;
    if (std::isfinite(c.d_bin[j]) && (c.nearest[j] - jamb).norm() < best) {
      best = (c.nearest[j] - jamb).norm();
      across = c.nearest[j];
    }
    if (c.d_bin[j] <= c.d_bin[near] + jump) break;
  }
  return std::isfinite(best);
}

// The gap from `jamb` to `across`, its target `depth` beyond the centre along the gap's
// normal, on the far side from `at`: through a door, or round the corner that hid it.
Opening make_opening(const Vec2& at, const Vec2& jamb, const Vec2& across, double depth) {
  Opening o;
  o.jamb = jamb;
  o.across = across;
  o.centre = 0.5 * (jamb + across);
  o.width = (across - jamb).norm();
  Vec2 normal = o.width > 1e-9 ? Vec2(jamb.y() - across.y(), across.x() - jamb.x()) / o.width
                               : (o.centre - at).normalized();
  if (normal.dot(o.centre - at) < 0.0) normal = -normal;
  o.target = o.centre + depth * normal;
  return o;
}

// The openings in the enclosing barrier: one per jump of more than opening_jump between
// neighbouring bins (a bin with no point is infinitely far) whose nearer side belongs to
// that barrier, the farthest centre first. A jump from something standing in the room
// (the edge of a desk) to the wall behind it is no way out.
std::vector<Opening> find_openings(const Confinement& c, const Barriers& barriers, const Vec2& at,
                                   const StageConfig& config) {
  std::vector<Opening> out;
  const std::size_t n = c.d_bin.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    const double a = c.d_bin[k], b = c.d_bin[next];
    if (!(std::isfinite(a) || std::isfinite(b)) || !(std::abs(b - a) > config.opening_jump)) continue;
    const std::size_t near = a < b ? k : next;
    if (c.owner[near] < 0 || barriers.of_entry[static_cast<std::size_t>(c.owner[near])] != c.enclosing) continue;
    Vec2 across;
    if (!other_side(c, near, a < b ? 1 : -1, config.opening_jump, across)) continue;
    out.push_back(make_opening(at, c.nearest[near], across, config.opening_depth));
  }
  std::sort(out.begin(), out.end(), [&at](const Opening& l, const Opening& r) {
    return (l.centre - at).squaredNorm() > (r.centre - at).squaredNorm();
  });
  return out;
}

}  // namespace

Confinement confinement(const FieldSet& fields, const Barriers& barriers, const Vec2& at, const StageConfig& config) {
  Confinement out;
  bin_points(fields, barriers, at, config, out);
  out.confined = out.blocked_fraction >= config.confined_fraction;
  if (out.blocked_fraction >= config.confined_release) out.openings = find_openings(out, barriers, at, config);
  return out;
}

bool way_blocked(const FieldSet& fields, const Vec2& from, const Vec2& to, double clearance) {
  const Vec2 d = to - from;
  const double len2 = std::max(d.squaredNorm(), 1e-12);
  const double c2 = clearance * clearance;
  // From `clearance` ahead of `from` on: the wall beside the robot is the CBF's business.
  const double t0 = std::min(1.0, clearance / std::sqrt(len2));
  for (const FieldEntry& e : fields.entries()) {
    if (e.kind != FieldKind::Environment) continue;
    for (Eigen::Index i = 0; i < e.points.rows(); ++i) {
      const Vec2 q = e.points.row(i).transpose();
      const double t = std::clamp((q - from).dot(d) / len2, t0, 1.0);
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
  // The closest pair from different clusters, by a sweep along x: once two points lie
  // farther apart in x than the best pair so far, so do all the points after them.
  std::sort(inside.begin(), inside.end(), [](const auto& a, const auto& b) { return a.second.x() < b.second.x(); });
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < inside.size(); ++i) {
    for (std::size_t j = i + 1; j < inside.size(); ++j) {
      const double dx = inside[j].second.x() - inside[i].second.x();
      if (dx * dx >= best2) break;
      if (inside[i].first == inside[j].first) continue;
      best2 = std::min(best2, (inside[i].second - inside[j].second).squaredNorm());
    }
  }
  return std::sqrt(best2);
}

StageSelector::StageSelector(const StageConfig& config, double robot_radius)
    : config_(config), gap_(impassable_gap(robot_radius, config.normal_margin)) {
  config_.validate();
}

void StageSelector::update_temporary(const FieldSet& fields, const Barriers& barriers, const Vec2& p,
                                     const Vec2& goal, const Confinement& robot_box) {
  // The temporary target lives until the robot reaches it: near the door, still inside,
  // the robot is no longer confined (the door's bins open up), and dropping the target
  // there leaves it facing the wall between it and the real goal.
  // Once the goal is in view the direct way to it is open, and the target has done its job.
  const bool goal_hidden = robot_box.hides(p, goal);
  if (temporary_ && ((temporary_->target - p).norm() < config_.temporary_reached || !goal_hidden ||
                     way_blocked(fields, p, temporary_->centre, config_.opening_clearance))) {
    temporary_.reset();
  }
  if (temporary_ || !confined_ || !goal_hidden) return;
  // Of the openings the robot can drive straight to and through, the one that leads out of
  // the enclosure: its target the least enclosed (the paper's purpose for the target:
  // departure), the farthest among equals (the paper's rule). The farthest alone is often
  // a gap between the furniture and the far end of the room the robot stands in.
  double least = 2.0;
  for (const Opening& o : robot_box.openings) {
    if (!passable(fields, p, o)) continue;
    const double enclosed = confinement(fields, barriers, o.target, config_).blocked_fraction;
    if (enclosed < least) {
      least = enclosed;
      temporary_ = o;
    }
  }
}

bool StageSelector::passable(const FieldSet& fields, const Vec2& p, const Opening& o) const {
  // The way to its middle in view (the way to a gap seen round a corner may pass that
  // corner, the way to its middle does not), and the target beyond the middle not behind
  // a wall (a jump where a wall is seen edge-on has its "target" there).
  return !way_blocked(fields, p, o.centre, config_.opening_clearance) &&
         !way_blocked(fields, o.centre, o.target, config_.opening_clearance);
}

StageDecision StageSelector::select(const FieldSet& fields, const UnicycleState& robot, const Vec2& goal,
                                    const std::optional<Vec2>& phi) {
  StageDecision out;
  out.goal = goal;
  const Vec2 p = robot.position();
  const auto& entries = fields.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].kind != FieldKind::Dynamic) continue;
    const FieldValue f = entries[i].field->first_order(p);
    // grad_{p_c} d = -grad_p d: the obstacle closes in when grad_p d . v_obs > v_close.
    if (f.distance < config_.r_close && f.gradient.dot(entries[i].velocity) > config_.v_close) {
      out.stage = Stage::Dynamic;
      out.dynamic_trigger = static_cast<int>(i);
      break;
    }
  }

  const Barriers barriers = group_barriers(fields, gap_);
  const Confinement robot_box = confinement(fields, barriers, p, config_);
  confined_ = robot_box.confined || (confined_ && robot_box.blocked_fraction >= config_.confined_release);
  out.robot_confined = confined_;
  update_temporary(fields, barriers, p, goal, robot_box);
  if (temporary_) {
    out.goal = temporary_->target;
    out.temporary_goal = true;
  }
  // The goal's confinement only matters near it: the test is skipped farther away.
  out.goal_confined = !confined_ && (goal - p).norm() < config_.goal_near &&
                      confinement(fields, barriers, goal, config_).confined;
  const Vec2 along = phi ? *phi : Vec2(std::cos(robot.theta), std::sin(robot.theta));
  out.passage = passage_width(fields, p, along, config_);
  const bool narrow = out.passage < config_.r_narrow || confined_ || out.goal_confined;
  out.environment_stage = narrow ? Stage::Narrow : Stage::Normal;
  if (out.stage != Stage::Dynamic) out.stage = out.environment_stage;
  return out;
}

RowParams StageDecision::row_params(const StageConfig& config) const {
  const BarrierParams of_stage = config.params(stage);
  return {of_stage, config.dynamic_people_only ? config.params(environment_stage) : of_stage};
}

}  // namespace memnav
