#pragma once
// Yielding to moving obstacles by motion prediction (beyond the paper).
//
// A CBF on the distance to a person can only hold the closing rate below alpha h: against
// someone walking head-on faster than the robot can reverse, it brakes and backs off until
// the QP is infeasible. Yielding looks ahead instead. If robot and obstacle keep their
// velocities v_r and v_o, they collide within T exactly when the robot lies in the region
// the obstacle sweeps relative to it, S = { x + w tau : x in obstacle, tau in [0, T] } with
// w = v_o - v_r (a velocity obstacle, in positions), whose field is
// d_S(q) = min over tau of d(q - w tau). A soft barrier h_y = d_S(p_a) - (r + a) - delta at
// the robot's look-ahead point p_a asks the robot to leave S, whenever the closest approach
// lies ahead within T. There the gradient is perpendicular to w: the robot steps aside
// rather than backing up, and S, carried along by the obstacle at v_o, does not close on
// it from the side. Ties (the robot on the obstacle's path) go to the robot's right. The rows share
// one slack of large penalty: they shape the motion, the hard CBF rows keep it safe.

#include <vector>

#include "memnav/control/barrier.hpp"

namespace memnav {

struct YieldConfig {
  bool enabled = true;
  double horizon = 3.0;
  double min_speed = 0.2;
  double activation = 0.5;
  double gain = 1.0;
  double margin = 0.2;
  int samples = 8;
  static const Settings<YieldConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<YieldConfig>& YieldConfig::settings() {
  static const auto table = Settings<YieldConfig>("yielding", "YieldConfig")
      .flag(MEMNAV_MEMBER(YieldConfig, enabled), "false: only the paper's CBF rows against people")
      .real(MEMNAV_MEMBER(YieldConfig, horizon), "s", Range().gt(0.0).le(10.0),
            "T: closest approaches within this time ahead are yielded to")
      .real(MEMNAV_MEMBER(YieldConfig, min_speed), "m/s", Range().gt(0.0).le(20.0),
            "obstacles slower than this are not predicted")
      .real(MEMNAV_MEMBER(YieldConfig, activation), "m", Range().ge(0.0).le(10.0),
            "a row is added when the soft barrier h_y is below this")
      .real(MEMNAV_MEMBER(YieldConfig, gain), "1/s", Range().gt(0.0).le(100.0), "class-K gain of the soft barrier")
      .real(MEMNAV_MEMBER(YieldConfig, margin), "m", Range().ge(0.0).le(5.0), "delta of the soft barrier")
      .integer(MEMNAV_MEMBER(YieldConfig, samples), "", Range().ge(2).le(100),
               "tau samples before the golden-section refinement");
  return table;
}

/// The swept distance of one field at `q`: d_S, the tau that attains it [s], and the
/// direction of steepest ascent used in the row (unit).
struct SweptDistance {
  double distance = 0.0;
  double tau = 0.0;
  Vec2 direction = Vec2::Zero();
  bool interior = false;  ///< tau strictly inside the search window [0, 2 T]
};

/// d_S of `field` swept along `sweep` = w [m/s] for twice config.horizon, at `q`. `right` is the
/// robot's right-hand unit vector, the tie-break on the obstacle's path.
SweptDistance swept_distance(const DistanceField& field, const Vec2& sweep, const Vec2& q, const Vec2& right,
                             const YieldConfig& config);

/// One soft row `a u >= b` (field_index, h = h_y) per dynamic entry moving faster than
/// min_speed whose h_y is below `activation`. `last` is the command being applied (the
/// robot's velocity); `barrier` gives the robot radius and look-ahead distance.
std::vector<CbfRow> yield_rows(const FieldSet& fields, const UnicycleState& s, const Command& last,
                               const BarrierConfig& barrier, const YieldConfig& config);

}  // namespace memnav
