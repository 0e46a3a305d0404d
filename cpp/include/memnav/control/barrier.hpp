#pragma once
// Control barrier functions of the unicycle against distance fields, and their rows in the
// QP (paper Eq. 5 and Sec. III-E.1):  dh/dt = a^T u + c >= -alpha (h), i.e. a^T u >= -alpha h - c.
//
// Two forms of h, selectable:
//  - LookAhead: h = d(p_a) - (r + a) - delta at p_a = p + a (cos theta, sin theta). The
//    point p_a moves with full rank in u, and the margin r + a covers the whole body.
//  - HeadingAugmented (the paper's f_other): h = d(p) + w <e, n(p)> - r - delta with
//    e = (cos theta, sin theta) and n the field's unit normal. Its derivative needs the
//    field's Hessian (through dn/dp). Facing away from the obstacle (<e, n> > 0) the term
//    adds to h: h >= 0 then allows d down to r + delta - w, and a robot that backs toward
//    the obstacle (v < 0) can reach it with the margin below w.
//  - HeadingBounded: the heading term is capped at the margin, h = d(p) + w s(<e, n>) - r
//    - delta with s a smooth minimum of <e, n> and delta / w (never above either), so
//    h >= 0 keeps d >= r at every heading, backing included. Where delta >= w (people,
//    the normal stage) it is the paper's form; in the narrow stage (delta = 0) the term
//    only takes distance away.
// Either form takes d, with its derivatives, from the field's distance (the paper's GPDF)
// or from the field's clearance, a lower bound on the Euclidean distance (BarrierDistance).
// The log-GPDF underestimates by 0.1-0.15 m at 0.25-0.5 m from a wall, and by up to L ln 2
// more between two walls of one cluster, where its gradient also shrinks toward zero: with
// it a 0.91 m aisle has no safe point for a robot of 0.25 m radius.
// Stopping rows (beyond the paper, `control.stopping_rows`; mcbf and cbf run without) add, for each
// environment field, the barrier of the point where the robot would come to rest if it
// braked now along its heading (stopping_rows below): the first-order rows above bound
// the rate at which the robot closes on the distance of now, and a robot driving fast at
// a corner or a jamb that the field only starts to show near it cannot then decelerate
// within its limits.
// delta is subtracted, so the paper's ordering delta_dyn >= delta_normal >= delta_narrow
// means more clearance from people and less in narrow passages.

#include <vector>

#include "memnav/control/unicycle.hpp"
#include "memnav/field/field_set.hpp"

namespace memnav {

enum class BarrierForm { LookAhead, HeadingAugmented, HeadingBounded };
enum class BarrierDistance { Field, Clearance };

struct BarrierConfig {
  BarrierForm form = BarrierForm::HeadingBounded;  // docs/control.md; mcbf and cbf take heading_augmented
  BarrierDistance distance = BarrierDistance::Clearance;  // mcbf and cbf take the paper's field
  double robot_radius = 0.25;
  double lookahead = 0.2;
  double heading_weight = 0.05;
  double sensing_range = 3.0;
  bool stopping_rows = true;  // mcbf and cbf take the paper's rows alone
  static const Settings<BarrierConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<BarrierConfig>& BarrierConfig::settings() {
  static const auto table = Settings<BarrierConfig>("control", "BarrierConfig")
      .choice(MEMNAV_MEMBER(BarrierConfig, form), {"look_ahead", "heading_augmented", "heading_bounded"},
              "barrier form: the look-ahead point's h = d(p + a e) - (r + a) - delta, the paper's "
              "h = d + w <e, n> - r - delta, or that with w <e, n> capped at delta (a smooth minimum), whose "
              "heading term never lets the robot's disc touch the obstacle")
      .as("control", "barrier")
      .choice(MEMNAV_MEMBER(BarrierConfig, distance), {"field", "clearance"},
              "d in h, with its derivatives: the field's distance (the paper's GPDF distance, which "
              "underestimates, most between two walls of one cluster), or its clearance, a lower bound on the "
              "Euclidean distance from the nearest of its points (docs/fields.md)")
      .as("control", "barrier_distance")
      .real(MEMNAV_MEMBER(BarrierConfig, robot_radius), "m", Range().gt(0.0).le(5.0),
            "r: radius of the disc covering the footprint")
      .as("robot", "radius")
      .real(MEMNAV_MEMBER(BarrierConfig, lookahead), "m", Range().gt(0.0).le(2.0),
            "a: look-ahead distance (look_ahead form, guidance and yield rows)")
      .real(MEMNAV_MEMBER(BarrierConfig, heading_weight), "m", Range().ge(0.0).le(1.0),
            "w of the heading_augmented and heading_bounded forms")
      .real(MEMNAV_MEMBER(BarrierConfig, sensing_range), "m", Range().gt(0.0).le(50.0),
            "fields farther than this give no CBF row")
      .flag(MEMNAV_MEMBER(BarrierConfig, stopping_rows),
            "one more hard row per environment field: the barrier at the point where the robot would stop, "
            "braking along its heading (false: the paper's rows alone, docs/control.md)")
      .as("control", "stopping_rows");
  return table;
}

/// Class-K function alpha(h) = gain * h and margin delta of one stage.
struct BarrierParams {
  double gain = 1.0;    ///< [1/s]
  double margin = 0.0;  ///< delta [m]
};

/// The class-K gain and margin of a step's rows: of the people's and of the environment's.
struct RowParams {
  BarrierParams dynamic;
  BarrierParams environment;
};

/// The barrier of one field at one state.
struct BarrierValue {
  double h = 0.0;              ///< [m]
  Eigen::RowVector2d lg_h;     ///< dh/du: dh/dt = lg_h u + drift
  double drift = 0.0;          ///< dh/dt terms not multiplied by u: the obstacle's motion [m/s]
};

BarrierValue evaluate_barrier(const DistanceField& field, const Vec2& obstacle_velocity, const UnicycleState& s,
                              const BarrierConfig& config, double margin);

/// One QP row `a u >= b` per field within sensing range; `field_index` ties it to the
/// FieldSet entry. Every row takes `params` (the active stage's): the stage, not the
/// field's kind, sets gain and margin.
struct CbfRow {
  Eigen::RowVector2d a;
  double b = 0.0;
  int field_index = -1;
  double h = 0.0;
};

std::vector<CbfRow> cbf_rows(const FieldSet& fields, const UnicycleState& s, const BarrierConfig& config,
                             const BarrierParams& params);
/// The same with the people's rows on `params.dynamic` and the environment's on `params.environment`.
std::vector<CbfRow> cbf_rows(const FieldSet& fields, const UnicycleState& s, const BarrierConfig& config,
                             const RowParams& params);

/// The stopping rows: for each environment field within sensing range, a row on the barrier
/// h_s = d(p_s) - r - delta of the stopping point p_s = p + sigma e, sigma = v |v| / (2 b),
/// with v the command applied during the last period (`last`) and b a share of
/// `decel_max` [m/s^2] (so that braking at the limit moves p_s back, and the row can always
/// be met by braking). The command u = (v', omega) moves p_s over one period `dt` [s] by
/// e (v' + |v| (v' - v) / (b dt)) dt + sigma omega dt e_perp, and the row asks
/// dh_s/dt >= -gain h_s of it. Empty unless config.stopping_rows.
std::vector<CbfRow> stopping_rows(const FieldSet& fields, const UnicycleState& s, const Command& last,
                                  const BarrierConfig& config, const BarrierParams& params, double decel_max,
                                  double dt);

}  // namespace memnav
