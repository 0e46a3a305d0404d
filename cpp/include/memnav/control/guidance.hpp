#pragma once
// Geodesic tangential guidance phi (paper Eq. geo_approx, after Xue et al. 2025).
//
// h^phi is the environment field nearest the robot among those that obstruct the straight
// segment to the goal; dynamic fields never shape phi. In the plane the tangent space of
// an isoline is one line, so the candidates are its two directions. Each is rolled out N
// steps of length beta along the isoline through the start point, accumulating
// beta * |x - goal|; phi is the first direction of the cheaper rollout.

#include <vector>

#include "memnav/field/field_set.hpp"

namespace memnav {

struct GuidanceConfig {
  int steps = 40;                 ///< N, rollout steps per candidate
  double activation_range = 3.0;  ///< h^phi is only considered this close to the robot [m]
  double clearance = 0.35;        ///< a field obstructs the segment when it passes this close [m]
  double nu_phi = 0.3;            ///< minimum speed along phi in the QP row [m/s]
  double hysteresis = 0.15;       ///< relative cost bonus for last cycle's direction
  int projection_steps = 8;       ///< Newton steps onto the zero isoline (narrow stage)
  void validate() const;
};

struct GuidanceResult {
  bool defined = false;
  Vec2 phi = Vec2::Zero();   ///< unit direction
  int field_index = -1;      ///< FieldSet entry giving h^phi
  Vec2 start = Vec2::Zero(); ///< where the rollouts start (robot, or its projection)
  double beta = 0.0;         ///< step size [m]
  std::vector<Vec2> rollout; ///< the chosen rollout, for display
  double cost[2] = {0.0, 0.0};
};

/// Newton steps x <- x - (d(x) - level) grad d / |grad d|^2 onto the isoline d = level.
Vec2 project_to_isoline(const DistanceField& field, Vec2 x, double level, int steps);

class Guidance {
 public:
  explicit Guidance(const GuidanceConfig& config = GuidanceConfig{});

  /// phi for this cycle; `from_zero_isoline` starts the rollouts at the robot's
  /// projection onto d = 0 (narrow stage).
  GuidanceResult compute(const FieldSet& fields, const Vec2& robot, const Vec2& goal, bool from_zero_isoline);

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
