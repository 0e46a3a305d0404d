#pragma once
// Stage selection and the stage-dependent barrier parameters (paper Sec. III-E.2, III-E.3).
//
//  - Dynamic: a dynamic field closer than r_close that approaches faster than v_close.
//  - Narrow: environment clusters closer than r_narrow to each other inside an L x W
//    rectangle around the robot along phi (or the heading); or the robot confined by one
//    barrier (clusters it cannot pass between, which alone block 90 % of N_bin bearing
//    bins within d_confined), which also places a temporary target through an opening of
//    that barrier (a jump of d_bin between neighbouring bins: the one whose target is least
//    enclosed, the farthest among equals) when the goal lies outside the enclosure, kept
//    until the robot reaches it, sees the goal, or finds the way to the opening blocked; a
//    confined robot stays confined until fewer than confined_release of the bins are blocked;
//    or the goal confined and the robot near it.
//  - Normal otherwise.

#include <optional>
#include <vector>

#include "memnav/control/barrier.hpp"
#include "memnav/control/barriers.hpp"

namespace memnav {

enum class Stage { Normal, Narrow, Dynamic };
const char* to_string(Stage stage);

struct StageConfig {
  double r_close = 1.5;
  double v_close = 0.2;
  double rect_length = 3.0;
  double rect_width = 1.6;
  double r_narrow = 1.3;
  int bins = 36;
  double d_confined = 4.0;
  double confined_fraction = 0.9;
  double confined_release = 0.75;
  double opening_jump = 1.0;
  double opening_depth = 0.8;
  double goal_near = 2.5;
  double temporary_reached = 0.5;
  double opening_clearance = 0.25;
  double normal_gain = 1.0;
  double narrow_gain = 2.0;
  double dynamic_gain = 0.6;
  double normal_margin = 0.05;
  double narrow_margin = 0.0;
  double dynamic_margin = 0.2;
  bool dynamic_people_only = true;
  static const Settings<StageConfig>& settings();
  /// Also checks alpha_dyn <= alpha_normal <= alpha_narrow and delta_narrow <= delta_normal <= delta_dyn.
  void validate() const;
  BarrierParams params(Stage stage) const;
};

inline const Settings<StageConfig>& StageConfig::settings() {
  static const auto table = Settings<StageConfig>("stages", "StageConfig")
      .real(MEMNAV_MEMBER(StageConfig, r_close), "m", Range().gt(0.0).le(50.0), "dynamic stage: a person closer than this ...")
      .real(MEMNAV_MEMBER(StageConfig, v_close), "m/s", Range().gt(0.0).le(20.0), "... and approaching faster than this")
      .real(MEMNAV_MEMBER(StageConfig, rect_length), "m", Range().gt(0.0).le(50.0), "L of the inter-cluster rectangle")
      .real(MEMNAV_MEMBER(StageConfig, rect_width), "m", Range().gt(0.0).le(50.0), "W of the inter-cluster rectangle")
      .real(MEMNAV_MEMBER(StageConfig, r_narrow), "m", Range().gt(0.0).le(50.0),
            "narrow stage: clusters closer than this inside the rectangle")
      .integer(MEMNAV_MEMBER(StageConfig, bins), "", Range().ge(4).le(3600), "N_bin: bearing bins of the confinement test")
      .real(MEMNAV_MEMBER(StageConfig, d_confined), "m", Range().gt(0.0).le(50.0),
            "a bin is blocked by a point nearer than this")
      .real(MEMNAV_MEMBER(StageConfig, confined_fraction), "", Range().gt(0.0).le(1.0),
            "confined when this share of the bins is blocked")
      .real(MEMNAV_MEMBER(StageConfig, confined_release), "", Range().gt(0.0).le(1.0),
            "a confined robot stays confined until fewer than this share of the bins is blocked",
            "stages.confined_release <= stages.confined_fraction")
      .real(MEMNAV_MEMBER(StageConfig, opening_jump), "m", Range().gt(0.0).le(50.0),
            "a d_bin change this large between neighbouring bins marks an opening")
      .real(MEMNAV_MEMBER(StageConfig, opening_depth), "m", Range().ge(0.0).le(50.0),
            "the temporary target lies this far beyond the middle of the opening, across it")
      .real(MEMNAV_MEMBER(StageConfig, goal_near), "m", Range().ge(0.0).le(50.0),
            "a confined goal switches to the narrow stage within this")
      .real(MEMNAV_MEMBER(StageConfig, temporary_reached), "m", Range().gt(0.0).le(50.0),
            "the temporary target is dropped this close to it")
      .real(MEMNAV_MEMBER(StageConfig, opening_clearance), "m", Range().ge(0.0).le(5.0),
            "the straight way to a temporary target's opening keeps this far from the environment, else it is dropped")
      .real(MEMNAV_MEMBER(StageConfig, normal_gain), "1/s", Range().gt(0.0).le(100.0), "class-K gain, normal stage",
            "stages.dynamic_gain <= stages.normal_gain <= stages.narrow_gain")
      .real(MEMNAV_MEMBER(StageConfig, narrow_gain), "1/s", Range().gt(0.0).le(100.0), "class-K gain, narrow stage")
      .real(MEMNAV_MEMBER(StageConfig, dynamic_gain), "1/s", Range().gt(0.0).le(100.0), "class-K gain, dynamic stage")
      .real(MEMNAV_MEMBER(StageConfig, normal_margin), "m", Range().ge(0.0).le(5.0), "delta, normal stage",
            "stages.narrow_margin <= stages.normal_margin <= stages.dynamic_margin")
      .real(MEMNAV_MEMBER(StageConfig, narrow_margin), "m", Range().ge(0.0).le(5.0), "delta, narrow stage")
      .real(MEMNAV_MEMBER(StageConfig, dynamic_margin), "m", Range().ge(0.0).le(5.0), "delta, dynamic stage")
      .flag(MEMNAV_MEMBER(StageConfig, dynamic_people_only),
            "in the dynamic stage only the rows of people take its gain and margin, and the rows of the environment "
            "those of the stage it alone selects (narrow or normal); false: every row takes them (the paper; "
            "mcbf and cbf)");
  return table;
}

/// An opening in the barrier enclosing a query point: a jump of more than opening_jump
/// between the d_bin of neighbouring bearing bins whose nearer side (the jamb) belongs to
/// that barrier (paper Sec. III-E.2, where it is a cluster). The gap runs from the jamb to the environment point
/// beyond the jump nearest it (the other side: a door's other jamb, or the wall a corner
/// hides).
struct Opening {
  Vec2 jamb = Vec2::Zero();    ///< the nearer side of the jump [m, world]
  Vec2 across = Vec2::Zero();  ///< the other side of the gap [m, world]
  Vec2 centre = Vec2::Zero();  ///< the middle of the gap [m, world]
  Vec2 target = Vec2::Zero();  ///< opening_depth beyond the centre, across the gap away from the query point
  double width = 0.0;          ///< |across - jamb| [m]
};

/// The paper's confinement indicator, with a barrier (Barriers) in place of its single
/// cluster: the point is enclosed by one barrier, which alone blocks (has a point nearer
/// than d_confined in) at least confined_fraction of the N_bin bearing bins. Several
/// barriers that block the bins between them (the legs of a row of shelves, the two walls
/// of a corridor) enclose nothing.
struct Confinement {
  bool confined = false;          ///< `enclosing` blocks at least confined_fraction of the bins
  double blocked_fraction = 0.0;  ///< the share of the bins `enclosing` blocks
  int enclosing = -1;             ///< the barrier that blocks the most bins (Barriers::of_entry; -1: none)
  std::vector<Opening> openings;  ///< from confined_release on: the openings in `enclosing`, the farthest centre first
  std::vector<double> d_bin;      ///< nearest environment point per bearing bin [m] (+inf: none)
  std::vector<Vec2> nearest;      ///< that point per bin [m, world] (unset where d_bin is +inf)
  std::vector<int> owner;         ///< its FieldSet entry per bin (-1: none)

  /// Whether `target` is hidden behind the enclosure seen from `at`: an environment point
  /// nearer than it in its bearing bin. A goal in the same room is not.
  bool hides(const Vec2& at, const Vec2& target) const;
};

/// Bearing-bin confinement test of `at` against the barriers of the environment clusters of `fields`.
Confinement confinement(const FieldSet& fields, const Barriers& barriers, const Vec2& at, const StageConfig& config);

/// Whether the straight way from `from` to `to`, from `clearance` ahead of `from` on,
/// passes within `clearance` of an environment point: an "opening" seen through a part of
/// a wall not yet observed closes once the robot sees that part. The wall beside the robot
/// does not block its way (keeping off it is the CBF's business).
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
  bool goal_confined = false;         ///< the goal confined and the robot within goal_near of it
  int dynamic_trigger = -1;           ///< FieldSet entry that triggered the dynamic stage
  Stage environment_stage = Stage::Normal;  ///< the stage the environment alone selects: Narrow or Normal

  /// The parameters of the rows under this decision (StageConfig::dynamic_people_only).
  RowParams row_params(const StageConfig& config) const;
};

/// Keeps the temporary target between cycles.
class StageSelector {
 public:
  /// `robot_radius` [m] sets the impassable gap between clusters (impassable_gap).
  explicit StageSelector(const StageConfig& config = StageConfig{},
                         double robot_radius = BarrierConfig{}.robot_radius);
  StageDecision select(const FieldSet& fields, const UnicycleState& robot, const Vec2& goal,
                       const std::optional<Vec2>& phi);
  const StageConfig& config() const { return config_; }
  void reset() {
    temporary_.reset();
    confined_ = false;
  }

 private:
  /// Drops the temporary target once reached, once the goal is in view, or once the way to
  /// its gap is blocked; places one at the reachable opening that leads out most when the
  /// robot is confined and the goal hidden.
  void update_temporary(const FieldSet& fields, const Barriers& barriers, const Vec2& p, const Vec2& goal,
                        const Confinement& robot_box);
  /// Whether the robot at `p` can take opening `o` (see update_temporary).
  bool passable(const FieldSet& fields, const Vec2& p, const Opening& o) const;

  StageConfig config_;
  double gap_;                         ///< impassable_gap [m]
  std::optional<Opening> temporary_;  ///< the opening the temporary target goes through
  bool confined_ = false;               ///< the robot's confinement, with its release threshold
};

}  // namespace memnav
