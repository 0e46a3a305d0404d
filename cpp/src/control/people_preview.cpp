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
  double close_time = 0.0;     // [s] nearer than the margin to a predicted person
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

// The gap [m] between the robot's disc at `q` and a person's predicted disc `t` seconds
// ahead: the person moved on at their velocity, the disc grown by the spread.
double predicted_gap(const FieldEntry& person, const Vec2& q, double t, double robot_radius,
                     const PreviewConfig& config) {
  return person.field->distance(q - t * person.velocity) - robot_radius - config.spread * t;
}

bool meets_environment(const FieldEntry& e, const Vec2& q, double robot_radius) {
  return box_distance(e, q) < robot_radius && e.field->distance(q) < robot_radius;
}

MotionRisk risk_of(const std::vector<Vec2>& motion, const std::vector<Previewed>& seen, double robot_radius,
                   const PreviewConfig& config) {
  MotionRisk risk;
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const double t = config.step * static_cast<double>(k + 1);
    bool close = false;
    for (const Previewed& f : seen) {
      if (f.person) {
        const double c = predicted_gap(*f.entry, motion[k], t, robot_radius, config);
        if (c < 0.0) return risk.contact_time = t, risk.person_contact = true, risk;
        close = close || c < config.margin;
      } else if (meets_environment(*f.entry, motion[k], robot_radius)) {
        return risk.contact_time = t, risk;
      }
    }
    if (close) risk.close_time += config.step;
  }
  return risk;
}

// The smallest gap [m] of a motion to the people's predicted discs over the horizon, or
// nothing when it meets the environment.
std::optional<double> smallest_margin(const std::vector<Vec2>& motion, const std::vector<Previewed>& seen,
                                      double robot_radius, const PreviewConfig& config) {
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const double t = config.step * static_cast<double>(k + 1);
    for (const Previewed& f : seen) {
      if (f.person) {
        margin = std::min(margin, predicted_gap(*f.entry, motion[k], t, robot_radius, config));
      } else if (meets_environment(*f.entry, motion[k], robot_radius)) {
        return std::nullopt;
      }
    }
  }
  return margin;
}

// A motion that turns to `heading` [rad] under the nominal law's turn gain and drives at
// `speed` [m/s] times the cosine of its heading error (never backwards).
Command toward_heading(const UnicycleState& x, double heading, double speed, const NominalConfig& law,
                       const UnicycleLimits& limits) {
  const double error = std::remainder(heading - x.theta, 2.0 * M_PI);
  return Command{speed * std::max(0.0, std::cos(error)),
                 std::clamp(law.k_omega * error, -limits.omega_max, limits.omega_max)};
}

bool any_person(const std::vector<Previewed>& seen) {
  return std::any_of(seen.begin(), seen.end(), [](const Previewed& f) { return f.person; });
}

double cost_of(const std::vector<Vec2>& motion, const MotionRisk& risk, const Vec2& target, double v_max,
               const PreviewConfig& config) {
  double cost = (motion.back() - target).norm() / v_max + risk.close_time;
  if (risk.contact_time >= 0.0) cost += kContactCost * (2.0 - risk.contact_time / config.horizon);
  return cost;
}

}  // namespace

PreviewDecision preview_nominal(const UnicycleState& s, const Command& last, const Vec2& target,
                                const Command& nominal, const FieldSet& fields, const UnicycleLimits& limits,
                                const NominalConfig& law, double robot_radius, const PreviewConfig& config) {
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

  const Vec2 to_target = target - p;
  const double way = to_target.norm() > 1e-9 ? std::atan2(to_target.y(), to_target.x()) : s.theta;
  // Only a motion clear of every predicted disc replaces the law's: where every motion
  // meets someone, the prediction is too uncertain to choose between them, and waiting
  // for the latest contact is freezing.
  const auto consider = [&](const std::function<Command(const UnicycleState&)>& steer, double offset, double lane,
                            double speed) {
    const auto motion = roll_out(s, last, steer, target, robot_radius, limits, config);
    const MotionRisk risk = risk_of(motion, seen, robot_radius, config);
    const double cost = cost_of(motion, risk, target, limits.v_max, config);
    if (risk.contact_time < 0.0 && cost < out.cost) {
      out.cost = cost, out.replaced = true, out.command = steer(s);
      out.heading_offset = offset, out.lane = lane, out.speed = speed;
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
  const Vec2 across(-std::sin(way), std::cos(way));
  for (int i = -config.lanes; i <= config.lanes; ++i) {
    if (i == 0) continue;
    const double lane = config.lane_spacing * i;
    for (const double share : kLaneSpeedShares) {
      for (const bool waits : {false, true}) {
        const double speed = share * limits.v_max;
        consider([&](const UnicycleState& x) {
          const double off_lane = lane - across.dot(x.position() - p);
          const Command c = toward_heading(x, way + std::atan(kLaneGain * off_lane), speed, law, limits);
          return waits && std::abs(off_lane) < kLaneReached ? Command{0.0, c.omega} : c;
        }, 0.0, lane, waits ? 0.0 : speed);
      }
    }
  }
  return out;
}

std::optional<Command> evasive_command(const UnicycleState& s, const Command& last, const Vec2& target,
                                       const FieldSet& fields, const UnicycleLimits& limits, const NominalConfig& law,
                                       double robot_radius, const PreviewConfig& config) {
  const std::vector<Previewed> seen =
      previewed_fields(fields, s.position(), limits.v_max * config.horizon + robot_radius, config);
  if (!any_person(seen)) return std::nullopt;
  struct Evasion {
    Command command;
    double margin;  // [m]
    double to_go;   // [m] from the motion's end to the target
  };
  std::vector<Evasion> kept;
  const auto consider = [&](const std::function<Command(const UnicycleState&)>& steer) {
    const auto motion = roll_out(s, last, steer, target, robot_radius, limits, config);
    if (const std::optional<double> margin = smallest_margin(motion, seen, robot_radius, config)) {
      kept.push_back({steer(s), *margin, (motion.back() - target).norm()});
    }
  };
  for (int i = 0; i < kEvasionHeadings; ++i) {
    const double heading = s.theta + 2.0 * M_PI * i / kEvasionHeadings;
    for (const double share : {0.0, 0.5, 1.0}) {
      consider([&](const UnicycleState& x) { return toward_heading(x, heading, share * limits.v_max, law, limits); });
    }
  }
  for (const double share : {0.5, 1.0}) {
    consider([&](const UnicycleState&) { return Command{share * limits.v_min, 0.0}; });
  }
  if (kept.empty()) return std::nullopt;
  const double widest = std::max_element(kept.begin(), kept.end(), [](const Evasion& a, const Evasion& b) {
                          return a.margin < b.margin;
                        })->margin;
  const Evasion* best = nullptr;
  for (const Evasion& e : kept) {
    if (e.margin >= widest - kEvasionTie && (best == nullptr || e.to_go < best->to_go)) best = &e;
  }
  return best->command;
}

}  // namespace memnav
