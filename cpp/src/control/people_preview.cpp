#include "memnav/control/people_preview.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace memnav {

namespace {

// A predicted contact costs this much [s], and as much again when it comes at once: it
// outweighs any difference in the time still to go (at most the horizon's reach).
constexpr double kContactCost = 20.0;

// A field the preview looks at: a person, moving on at their velocity, or the environment.
struct Previewed {
  const FieldEntry* entry;
  bool person;
};

// What a motion meets along the horizon: the first predicted contact, with a person or
// with the environment, whichever comes first.
struct MotionRisk {
  double contact_time = -1.0;  // [s]; -1: none
  bool person_contact = false;  // the contact is with a person
  double severity = 0.0;       // 1: a contact with a person's exact path or the environment; less: how deep
                               // into a person's grown disc at most, as a share of its growth
  double close_time = 0.0;     // [s] nearer than the margin to a predicted person
  bool pruned = false;         // the scan stopped early: the motion cannot beat the budget it was given
};

double box_distance(const FieldEntry& e, const Vec2& q) {
  const Vec2 lo = e.is_circle ? Vec2(e.center.array() - e.radius) : e.points_lo;
  const Vec2 hi = e.is_circle ? Vec2(e.center.array() + e.radius) : e.points_hi;
  const Vec2 out = (lo - q).cwiseMax(q - hi).cwiseMax(Vec2::Zero());
  return out.norm();
}

double move_toward(double value, double target, double max_change) {
  return value + std::clamp(target - value, -max_change, max_change);
}

// The fields the preview looks at: people within range, and the environment the robot can
// reach within the horizon.
std::vector<Previewed> previewed_fields(const FieldSet& fields, const Vec2& p, double reach,
                                        const PreviewConfig& config) {
  std::vector<Previewed> out;
  for (const FieldEntry& e : fields.entries()) {
    if (e.kind == FieldKind::Dynamic) {
      if (e.field->distance(p) < config.range) out.push_back({&e, true});
    } else if (box_distance(e, p) < reach) {
      out.push_back({&e, false});
    }
  }
  return out;
}

// The positions of a motion every config.step over the horizon: `steer` gives the wanted
// command at each state, reached under the acceleration limits. The motion ends where it
// comes within `arrived` of the target: what happens after the robot's arrival is not its
// path's to answer for.
std::vector<Vec2> roll_out(UnicycleState x, Command u, const std::function<Command(const UnicycleState&)>& steer,
                           const Vec2& target, double arrived, const UnicycleLimits& limits,
                           const PreviewConfig& config) {
  const int steps = std::max(1, static_cast<int>(std::ceil(config.horizon / config.step - 1e-9)));
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const Command want = steer(x);
    u.v = move_toward(u.v, want.v, limits.accel_max * config.step);
    u.omega = move_toward(u.omega, want.omega, limits.alpha_max * config.step);
    x = unicycle_step(x, u, config.step);
    out.push_back(x.position());
    if ((x.position() - target).norm() < arrived) break;
  }
  return out;
}

// The gap [m] between the robot's disc at `q` and a person `t` seconds ahead, moved on at
// their velocity: their exact predicted path.
double exact_gap(const FieldEntry& person, const Vec2& q, double t, double robot_radius) {
  return person.field->distance(q - t * person.velocity) - robot_radius;
}

// How deep a motion reaches into a person's predicted disc, from its `exact` gap [m] to
// their exact path and the disc's `growth` [m] by then: 0 outside the disc, 1 on the exact
// path, and in between the share of the growth it reaches into. With graded_risk off every
// contact with the grown disc is 1.
double contact_severity(double exact, double growth, const PreviewConfig& config) {
  if (exact - growth >= 0.0) return 0.0;
  if (exact <= 0.0 || !config.graded_risk) return 1.0;
  return (growth - exact) / growth;
}

bool meets_environment(const FieldEntry& e, const Vec2& q, double robot_radius) {
  return box_distance(e, q) < robot_radius && e.field->distance(q) < robot_radius;
}

// The cost [s] a motion's risk adds to its time to go: the seconds near a person, and its
// contact's cost, heavier the sooner it comes.
double risk_cost(const MotionRisk& risk, const PreviewConfig& config) {
  const double contact = risk.contact_time >= 0.0
      ? kContactCost * risk.severity * (2.0 - risk.contact_time / config.horizon) : 0.0;
  return risk.close_time + contact;
}

// What a motion meets over the horizon. Both parts of risk_cost only grow along the
// motion, so the scan stops, `pruned`, once they reach `budget` [s]: the motion can no
// longer cost less than the best so far.
MotionRisk risk_of(const std::vector<Vec2>& motion, const std::vector<Previewed>& seen, double robot_radius,
                   const PreviewConfig& config, double budget = std::numeric_limits<double>::infinity()) {
  MotionRisk risk;
  const auto contact = [&](double t, double severity, bool person) {
    if (risk.contact_time < 0.0) risk.contact_time = t, risk.person_contact = person;
    risk.severity = std::max(risk.severity, severity);
  };
  for (std::size_t k = 0; k < motion.size() && risk.severity < 1.0; ++k) {
    if (risk_cost(risk, config) >= budget) return risk.pruned = true, risk;
    const double t = config.step * static_cast<double>(k + 1);
    bool close = false;
    for (const Previewed& f : seen) {
      if (f.person) {
        const double exact = exact_gap(*f.entry, motion[k], t, robot_radius);
        const double severity = contact_severity(exact, config.spread * t, config);
        if (severity > 0.0) contact(t, severity, true);
        close = close || exact - config.spread * t < config.margin;
      } else if (meets_environment(*f.entry, motion[k], robot_radius)) {
        contact(t, 1.0, false);
      }
    }
    if (close && risk.severity < 1.0) risk.close_time += config.step;
  }
  return risk;
}

// The smallest gaps [m] of a motion to the people over the horizon: to their predicted,
// growing discs, and to their exact predicted paths (no spread).
struct Margins {
  double grown;
  double exact;
};

// A motion's Margins, or nothing when it meets the environment.
std::optional<Margins> smallest_margins(const std::vector<Vec2>& motion, const std::vector<Previewed>& seen,
                                        double robot_radius, const PreviewConfig& config) {
  Margins margins{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const double t = config.step * static_cast<double>(k + 1);
    for (const Previewed& f : seen) {
      if (f.person) {
        const double exact = exact_gap(*f.entry, motion[k], t, robot_radius);
        margins.exact = std::min(margins.exact, exact);
        margins.grown = std::min(margins.grown, exact - config.spread * t);
      } else if (meets_environment(*f.entry, motion[k], robot_radius)) {
        return std::nullopt;
      }
    }
  }
  return margins;
}

// A motion that turns to `heading` [rad] under the nominal law's turn gain and drives at
// `speed` [m/s] times the cosine of its heading error (never backwards).
Command toward_heading(const UnicycleState& x, double heading, double speed, const NominalConfig& law,
                       const UnicycleLimits& limits) {
  const double error = std::remainder(heading - x.theta, 2.0 * M_PI);
  return Command{speed * std::max(0.0, std::cos(error)),
                 std::clamp(law.k_omega * error, -limits.omega_max, limits.omega_max)};
}

// The heading [rad] of the straight way from the robot at `s` to `target` (its own heading
// at the target).
double way_to(const UnicycleState& s, const Vec2& target) {
  const Vec2 to_target = target - s.position();
  return to_target.norm() > 1e-9 ? std::atan2(to_target.y(), to_target.x()) : s.theta;
}

bool any_person(const std::vector<Previewed>& seen) {
  return std::any_of(seen.begin(), seen.end(), [](const Previewed& f) { return f.person; });
}

// Driving to the lane `lane` [m] to the left of the line through `p` along the heading
// `way` [rad] (heading toward it by atan(kLaneGain x the offset still to go)) and along it
// at `speed`, or waiting once in it.
std::function<Command(const UnicycleState&)> lane_motion(const Vec2& p, double way, double lane, double speed,
                                                         bool waits, const NominalConfig& law,
                                                         const UnicycleLimits& limits) {
  const Vec2 across(-std::sin(way), std::cos(way));
  return [=, &law, &limits](const UnicycleState& x) {
    const double off_lane = lane - across.dot(x.position() - p);
    const Command c = toward_heading(x, way + std::atan(kLaneGain * off_lane), speed, law, limits);
    return waits && std::abs(off_lane) < kLaneReached ? Command{0.0, c.omega} : c;
  };
}

// The lanes [m, to the left of the line through `p` along the heading `way`]: every
// lane_spacing out to `lanes` either side, and where the robot would pass each person at
// `margin` on either side of where they are now (a gap between people walking the way's
// line need not fall on the fixed lanes).
std::vector<double> lane_offsets(const std::vector<Previewed>& seen, const Vec2& p, double way, double robot_radius,
                                 const PreviewConfig& config) {
  const Vec2 across(-std::sin(way), std::cos(way));
  std::vector<double> out;
  for (int i = -config.lanes; i <= config.lanes; ++i) {
    if (i != 0) out.push_back(config.lane_spacing * i);
  }
  if (!config.person_lanes) return out;
  for (const Previewed& f : seen) {
    if (!f.person) continue;
    const FieldEntry& e = *f.entry;
    const double pass = robot_radius + config.margin;
    if (e.is_circle) {
      const double side = across.dot(e.center - p);
      out.push_back(side - e.radius - pass), out.push_back(side + e.radius + pass);
    } else {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec2& corner : {e.points_lo, e.points_hi, Vec2(e.points_lo.x(), e.points_hi.y()),
                                 Vec2(e.points_hi.x(), e.points_lo.y())}) {
        lo = std::min(lo, across.dot(corner - p)), hi = std::max(hi, across.dot(corner - p));
      }
      out.push_back(lo - pass), out.push_back(hi + pass);
    }
  }
  return out;
}

// The side of the way a candidate `offset` to its left [rad or m] takes: +1, -1 or 0.
int side_of(double offset) { return (offset > 0.0) - (offset < 0.0); }

double cost_of(const std::vector<Vec2>& motion, const MotionRisk& risk, const Vec2& target, double v_max,
               const PreviewConfig& config) {
  double cost = (motion.back() - target).norm() / v_max + risk.close_time;
  if (risk.contact_time >= 0.0) cost += kContactCost * risk.severity * (2.0 - risk.contact_time / config.horizon);
  return cost;
}

}  // namespace

PreviewDecision preview_nominal(const UnicycleState& s, const Command& last, const Vec2& target,
                                const Command& nominal, const FieldSet& fields, const UnicycleLimits& limits,
                                const NominalConfig& law, double robot_radius, const PreviewConfig& config,
                                int last_side) {
  PreviewDecision out;
  out.command = nominal;
  if (!config.enabled) return out;
  const Vec2 p = s.position();
  const std::vector<Previewed> seen = previewed_fields(fields, p, limits.v_max * config.horizon + robot_radius, config);
  if (!any_person(seen)) return out;
  out.active = true;

  const auto nominal_motion = roll_out(
      s, last, [&](const UnicycleState& x) { return nominal_command(x, target, law, limits); }, target,
      robot_radius, limits, config);
  const MotionRisk nominal_risk = risk_of(nominal_motion, seen, robot_radius, config);
  // The law is blind to the walls, which the barriers and the route answer for: only a
  // predicted person contact of its motion is the preview's business. Its motion ends at
  // a wall it meets first, as the robot would.
  if (!nominal_risk.person_contact) return out;
  out.contact_time = nominal_risk.contact_time;
  out.cost = cost_of(nominal_motion, nominal_risk, target, limits.v_max, config);

  const double way = way_to(s, target);
  // With graded_risk off, only a motion clear of every predicted disc replaces the law's:
  // where every motion meets someone, the law's command stays. With it on, a motion that
  // reaches only into the discs' growth, the prediction's uncertainty, costs by how deep,
  // and the cheapest motion replaces the law's: in a corridor where a group leaves a gap
  // narrower than the discs grow, the law drove straight into the group.
  const auto consider = [&](const std::function<Command(const UnicycleState&)>& steer, double offset, double lane,
                            double speed) {
    const int side = side_of(lane != 0.0 ? lane : offset);
    const double switching = side * last_side < 0 ? config.side_hysteresis : 0.0;
    const auto motion = roll_out(s, last, steer, target, robot_radius, limits, config);
    const MotionRisk risk = risk_of(motion, seen, robot_radius, config,
                                    out.cost - switching - (motion.back() - target).norm() / limits.v_max);
    if (risk.pruned) return;
    const double cost = cost_of(motion, risk, target, limits.v_max, config) + switching;
    if ((config.graded_risk || risk.contact_time < 0.0) && cost < out.cost) {
      out.cost = cost, out.replaced = true, out.command = steer(s);
      out.heading_offset = offset, out.lane = lane, out.speed = speed, out.side = side;
    }
  };
  for (int i = 0; i < config.headings; ++i) {
    const double offset = config.headings == 1 ? 0.0
        : config.heading_span * (2.0 * i / (config.headings - 1) - 1.0);
    for (int j = 0; j < config.speeds; ++j) {
      const double speed = limits.v_max * j / (config.speeds - 1);
      consider([&](const UnicycleState& x) { return toward_heading(x, way + offset, speed, law, limits); }, offset,
               0.0, speed);
    }
  }
  // Lanes: a lateral offset from the line through the robot along the way to the target,
  // driven to and along, or waited in.
  for (const double lane : lane_offsets(seen, p, way, robot_radius, config)) {
    for (const double share : kLaneSpeedShares) {
      for (const bool waits : {false, true}) {
        const double speed = share * limits.v_max;
        consider(lane_motion(p, way, lane, speed, waits, law, limits), 0.0, lane, waits ? 0.0 : speed);
      }
    }
  }
  return out;
}

namespace {

// One motion of the evasive fan, in the world frame.
struct EvasiveMotion {
  enum class Kind {
    Heading,  // turn to `heading` [rad] and drive at `speed` times the cosine of the heading error
    Reverse,  // straight back at `speed` [m/s] (negative)
    Lane,     // to the line through `lane_point` along `heading` and along it at `speed`
  };
  Kind kind = Kind::Heading;
  double heading = 0.0;            // [rad]
  double speed = 0.0;              // [m/s]
  Vec2 lane_point = Vec2::Zero();  // [m]
};

// How an evasive motion steers.
std::function<Command(const UnicycleState&)> steer_of(const EvasiveMotion& m, const NominalConfig& law,
                                                      const UnicycleLimits& limits) {
  switch (m.kind) {
    case EvasiveMotion::Kind::Reverse: return [v = m.speed](const UnicycleState&) { return Command{v, 0.0}; };
    case EvasiveMotion::Kind::Lane: return lane_motion(m.lane_point, m.heading, 0.0, m.speed, false, law, limits);
    case EvasiveMotion::Kind::Heading: break;
  }
  return [=, &law, &limits](const UnicycleState& x) { return toward_heading(x, m.heading, m.speed, law, limits); };
}

// The evasive fan for the robot at `s`.
std::vector<EvasiveMotion> evasive_fan(const UnicycleState& s, const Vec2& target, const std::vector<Previewed>& seen,
                                       const UnicycleLimits& limits, double robot_radius, const PreviewConfig& config) {
  std::vector<EvasiveMotion> fan;
  for (int i = 0; i < kEvasionHeadings; ++i) {
    const double heading = s.theta + 2.0 * M_PI * i / kEvasionHeadings;
    for (const double share : {0.0, 0.5, 1.0}) {
      fan.push_back({EvasiveMotion::Kind::Heading, heading, share * limits.v_max, Vec2::Zero()});
    }
  }
  for (const double share : {0.5, 1.0}) {
    fan.push_back({EvasiveMotion::Kind::Reverse, s.theta, share * limits.v_min, Vec2::Zero()});
  }
  // With graded_risk, the preview's lanes too, at full speed: in a corridor every heading
  // held for the horizon meets a wall, where a step into a lane and along it does not.
  if (config.graded_risk) {
    const double way = way_to(s, target);
    const Vec2 across(-std::sin(way), std::cos(way));
    for (const double lane : lane_offsets(seen, s.position(), way, robot_radius, config)) {
      fan.push_back({EvasiveMotion::Kind::Lane, way, limits.v_max, Vec2(s.position() + lane * across)});
    }
  }
  return fan;
}

}  // namespace

std::optional<Command> evasive_command(const UnicycleState& s, const Command& last, const Vec2& target,
                                       const FieldSet& fields, const UnicycleLimits& limits, const NominalConfig& law,
                                       double robot_radius, const PreviewConfig& config) {
  const std::vector<Previewed> seen =
      previewed_fields(fields, s.position(), limits.v_max * config.horizon + robot_radius, config);
  if (!any_person(seen)) return std::nullopt;
  struct Evasion {
    Command command;
    Margins margins;
    double to_go;  // [m] from the motion's end to the target
  };
  std::vector<Evasion> kept;
  for (const EvasiveMotion& m : evasive_fan(s, target, seen, limits, robot_radius, config)) {
    const auto steer = steer_of(m, law, limits);
    const auto motion = roll_out(s, last, steer, target, robot_radius, limits, config);
    if (const std::optional<Margins> margins = smallest_margins(motion, seen, robot_radius, config)) {
      kept.push_back({steer(s), *margins, (motion.back() - target).norm()});
    }
  }
  if (kept.empty()) return std::nullopt;
  // With graded_risk, the motions that keep off every person's exact path come first, and
  // where none does, the one that reaches least deep into a path decides. Where every motion
  // meets the grown discs, their smallest margins tie, and the tie went to the motion nearest
  // the target: into a group the robot could not outrun.
  const bool some_clear_of_paths = std::any_of(kept.begin(), kept.end(), [](const Evasion& e) {
    return e.margins.exact >= 0.0;
  });
  const auto score = [&](const Evasion& e) {
    if (!config.graded_risk || (some_clear_of_paths && e.margins.exact >= 0.0)) return e.margins.grown;
    return some_clear_of_paths ? -std::numeric_limits<double>::infinity() : e.margins.exact;
  };
  double widest = -std::numeric_limits<double>::infinity();
  for (const Evasion& e : kept) widest = std::max(widest, score(e));
  const Evasion* best = nullptr;
  for (const Evasion& e : kept) {
    if (score(e) >= widest - kEvasionTie && (best == nullptr || e.to_go < best->to_go)) best = &e;
  }
  return best->command;
}

}  // namespace memnav
