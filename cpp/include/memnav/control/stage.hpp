#pragma once
// Stage selection and the stage-dependent barrier parameters (paper Sec. III-E.2, III-E.3).
//
//  - Dynamic: a dynamic field closer than r_close that approaches faster than v_close.
//  - Narrow: environment clusters closer than r_narrow to each other inside an L x W
//    rectangle around the robot along phi (or the heading); or the robot confined by one
//    cluster (at least 90 % of N_bin bearing bins blocked within d_confined), which also
//    places a temporary target at the farthest opening when the goal lies outside the
//    enclosure, kept until the robot reaches it, sees the goal, or finds the way to it
//    blocked;
//    or the goal confined and the robot near it.
//  - Normal otherwise.

#include <optional>
#include <vector>

#include "memnav/control/barrier.hpp"

namespace memnav {

enum class Stage { Normal, Narrow, Dynamic };
const char* to_string(Stage stage);

struct StageConfig {
  double r_close = 1.5;          ///< [m]
  double v_close = 0.2;          ///< closing speed [m/s]
  double rect_length = 3.0;      ///< L [m]
  double rect_width = 1.6;       ///< W [m]
  double r_narrow = 1.3;         ///< a gap narrower than this is a narrow passage [m]
  int bins = 36;                 ///< N_bin
  double d_confined = 4.0;       ///< a bin is blocked by a point nearer than this [m]
  double confined_fraction = 0.9;
  double opening_jump = 1.0;     ///< d_bin change between neighbours that marks an opening [m]
  double opening_depth = 0.8;    ///< the temporary target lies this far out through the opening [m]
  double goal_near = 2.5;        ///< a confined goal switches to narrow within this [m]
  double temporary_reached = 0.5;  ///< the temporary target is dropped this close to it [m]
  double opening_clearance = 0.25; ///< the way to a temporary target keeps this far from the environment [m]
  BarrierParams normal{1.0, 0.05};
  BarrierParams narrow{2.0, 0.0};
  BarrierParams dynamic{0.6, 0.2};
  /// Also checks alpha_dyn <= alpha_normal <= alpha_narrow and delta_narrow <= delta_normal <= delta_dyn.
  void validate() const;
  const BarrierParams& params(Stage stage) const;
};

struct Confinement {
  bool confined = false;
  double blocked_fraction = 0.0;
  std::optional<Vec2> opening;  ///< farthest opening from the query point, if any
  std::vector<double> d_bin;    ///< nearest environment point per bearing bin [m] (+inf: none)

  /// Whether `target` is hidden behind the enclosure seen from `at`: an environment point
  /// nearer than it in its bearing bin. A goal in the same room is not.
  bool hides(const Vec2& at, const Vec2& target) const;
};

/// Bearing-bin confinement test of `at` against the environment points of `fields`.
Confinement confinement(const FieldSet& fields, const Vec2& at, const StageConfig& config);

/// Whether the straight way from `from` to `to` passes within `clearance` of an
/// environment point: an "opening" seen through a part of a wall not yet observed closes
/// once the robot sees that part.
bool way_blocked(const FieldSet& fields, const Vec2& from, const Vec2& to, double clearance);

/// Smallest distance between points of distinct environment entries inside the L x W
/// rectangle centred at `at` and oriented along `direction`; +inf when fewer than two
/// clusters reach into it.
double passage_width(const FieldSet& fields, const Vec2& at, const Vec2& direction, const StageConfig& config);

struct StageDecision {
  Stage stage = Stage::Normal;
  Vec2 goal = Vec2::Zero();           ///< the goal to steer to: real or temporary
  bool temporary_goal = false;
  double passage = 0.0;               ///< r_pass [m]
  bool robot_confined = false;
  bool goal_confined = false;
  int dynamic_trigger = -1;           ///< FieldSet entry that triggered the dynamic stage
};

/// Keeps the temporary target between cycles.
class StageSelector {
 public:
  explicit StageSelector(const StageConfig& config = StageConfig{});
  StageDecision select(const FieldSet& fields, const UnicycleState& robot, const Vec2& goal,
                       const std::optional<Vec2>& phi);
  const StageConfig& config() const { return config_; }
  void reset() { temporary_.reset(); }

 private:
  StageConfig config_;
  std::optional<Vec2> temporary_;
};

}  // namespace memnav
