#pragma once
// Geodesic tangential guidance phi (paper Eq. geo_approx, after Xue et al. 2025).
//
// h^phi is the environment field nearest the robot among those that obstruct the straight
// segment to the goal; dynamic fields never shape phi. In the plane the tangent space of
// an isoline is one line, so the candidates are its two directions. Each is rolled out
// along the isoline through the start point over the cluster's boundary length, in N steps
// of length beta or in steps of max_step where those would be longer, accumulating
// beta * |x - goal|; phi is the first direction of the cheaper rollout, last cycle's
// direction counting (1 - hysteresis) of its cost.
//
// Toward a route's waypoint (toward_target, which memnav.config sets from route.enabled)
// the route has already chosen the way round: phi is the tangent direction on the
// waypoint's side, which the route planner sees in a straight line, and no rollout runs.
// Local rollouts scored by the distance to the waypoint can choose the other way round a
// room's outline, and then the guidance row turns the robot away from its route at a door.
// Only where the waypoint lies within about 6 degrees of the obstacle's normal do the
// rollouts decide.

#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/field/field_set.hpp"

namespace memnav {

struct GuidanceConfig {
  int steps = 40;
  double max_step = 0.2;
  double activation_range = 3.0;
  double clearance = 0.35;
  double nu_phi = 0.3;
  double hysteresis = 0.15;
  int projection_steps = 8;
  double narrow_level = 0.0;
  bool toward_target = false;  ///< the target is a route's waypoint: memnav.config sets it from route.enabled
  static const Settings<GuidanceConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<GuidanceConfig>& GuidanceConfig::settings() {
  static const auto table = Settings<GuidanceConfig>("guidance", "GuidanceConfig")
      .integer(MEMNAV_MEMBER(GuidanceConfig, steps), "", Range().ge(1).le(1000),
               "N: rollout steps per candidate direction (more on boundaries longer than N max_step)")
      .real(MEMNAV_MEMBER(GuidanceConfig, max_step), "m", Range().gt(0.0).le(5.0),
            "beta at most this: the rollouts follow isoline features of about this size (the GPDF length scale)")
      .real(MEMNAV_MEMBER(GuidanceConfig, activation_range), "m", Range().gt(0.0).le(50.0),
            "h^phi is only taken from clusters this close")
      .real(MEMNAV_MEMBER(GuidanceConfig, clearance), "m", Range().ge(0.0).le(5.0),
            "a cluster obstructs the straight path when it passes this close")
      .real(MEMNAV_MEMBER(GuidanceConfig, nu_phi), "m/s", Range().gt(0.0).le(5.0),
            "minimum speed along phi in the guidance row")
      .real(MEMNAV_MEMBER(GuidanceConfig, hysteresis), "", Range().ge(0.0).lt(1.0),
            "relative cost bonus of last cycle's direction")
      .integer(MEMNAV_MEMBER(GuidanceConfig, projection_steps), "", Range().ge(0).le(100),
               "Newton steps onto the narrow stage's isoline")
      .real(MEMNAV_MEMBER(GuidanceConfig, narrow_level), "m", Range().ge(0.0).le(1.0),
            "level of the isoline the narrow stage projects onto; 0 is the paper's. The GPDF is an unsigned "
            "distance whose gradient flips across its zero isoline (the boundary itself), and phi flips with it: "
            "0.1 holds phi (above the ripple between boundary points, under 0.06 m at 0.3 m spacing, and below "
            "half a passage the robot fits through)");
  return table;
}

struct GuidanceResult {
  bool defined = false;
  Vec2 phi = Vec2::Zero();   ///< unit direction
  int field_index = -1;      ///< FieldSet entry giving h^phi
  Vec2 start = Vec2::Zero(); ///< where the rollouts start (robot, or its projection)
  double beta = 0.0;         ///< step size [m]
  std::vector<Vec2> rollout; ///< the chosen rollout, for display (empty where toward_target chose)
  double cost[2] = {0.0, 0.0};  ///< C of the rollouts along +tangent and -tangent; the loser's up to where it lost
};

/// Newton steps x <- x - (d(x) - level) grad d / |grad d|^2 onto the isoline d = level.
Vec2 project_to_isoline(const DistanceField& field, Vec2 x, double level, int steps);

class Guidance {
 public:
  explicit Guidance(const GuidanceConfig& config = GuidanceConfig{});

  /// phi for this cycle; in the `narrow_stage` the rollouts start at the robot's
  /// projection onto d = narrow_level (the paper: d = 0).
  GuidanceResult compute(const FieldSet& fields, const Vec2& robot, const Vec2& goal, bool narrow_stage);

  /// The environment entry obstructing robot -> goal nearest the robot, or -1.
  int obstructing_field(const FieldSet& fields, const Vec2& robot, const Vec2& goal) const;

  void reset() { has_previous_ = false; }
  const GuidanceConfig& config() const { return config_; }

 private:
  GuidanceConfig config_;
  bool has_previous_ = false;
  Vec2 previous_phi_ = Vec2::Zero();
};

}  // namespace memnav
