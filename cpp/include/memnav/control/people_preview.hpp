#pragma once
// The people preview (beyond the paper): a nominal command chosen by looking a few seconds
// ahead at where the people will be.
//
// The CBF rows react to the distances of now. Among people who converge on the robot from
// several sides, that is too late for a unicycle under acceleration limits: the rows of the
// people ahead ask it to slow, those of the people behind or beside ask it to go on, no
// command meets them all, and the people walk into it (docs/people.md). The preview sees
// the convergence coming. While a person is within `range`, it rolls out a fan of
// candidate motions (a heading held relative to the way to the target, at one of several
// speeds; or a lane beside the line along that way, driven to and along or waited in,
// where a person walking that line from ahead or behind passes: fixed lanes, and with
// `person_lanes` the lanes that pass each person at `margin`; each reached under the
// robot's acceleration limits and steered by the nominal law's turn gain) over
// `horizon`, against each person moving on at their velocity with a disc
// that grows by `spread` per second (the prediction's uncertainty), and against the
// environment fields. A candidate's cost is the time it would still need to the target
// after the horizon, plus a heavy cost for a predicted contact (earlier contacts cost
// more) and a cost for each second spent nearer than `margin` to a person. The nominal
// law's own command is kept while its motion has no predicted person contact (the law is
// blind to the walls, which the barriers and the route answer for); otherwise the first
// command of the cheapest candidate becomes the QP's nominal command. With `graded_risk`
// a contact costs in full on a person's exact path or with the environment, and by the
// share of the growth it reaches into where it meets only a disc's growth; without it
// every contact costs in full and only a candidate with no contact replaces the law's.
// The CBF rows still keep the robot safe; the preview only chooses where to go.
//
// The evasive command (evasive_command) answers the steps where no command meets the
// safety rows because a person closes in faster than the rows allow for. The
// least-violation command then looks only at the rates of now: it turns the robot away
// from the person and drives it off along the person's own path, where a person faster
// than the robot catches it, and where it leaves the way to its goal. The evasion looks
// at the same predicted, growing discs over the same horizon, for a motion that keeps
// the largest margin to them: mostly a step out of the person's path. With `graded_risk`
// the motions that keep off the people's exact paths come first, and the lanes are among
// its motions.

#include <optional>
#include <vector>

#include "memnav/control/nominal.hpp"
#include "memnav/control/unicycle.hpp"
#include "memnav/field/field_set.hpp"

namespace memnav {

struct PreviewConfig {
  bool enabled = true;
  double horizon = 4.0;
  double step = 0.2;
  double range = 6.0;
  double spread = 0.2;
  double margin = 0.3;
  int speeds = 5;
  int headings = 9;
  double heading_span = 1.5707963267948966;
  int lanes = 3;
  double lane_spacing = 0.3;
  bool evasion = true;
  bool graded_risk = true;
  bool person_lanes = true;
  double side_hysteresis = 10.0;
  static const Settings<PreviewConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<PreviewConfig>& PreviewConfig::settings() {
  static const auto table = Settings<PreviewConfig>("preview", "PreviewConfig")
      .flag(MEMNAV_MEMBER(PreviewConfig, enabled), "false: the nominal law alone, as in the paper")
      .real(MEMNAV_MEMBER(PreviewConfig, horizon), "s", Range().gt(0.0).le(20.0), "how far ahead the motions are rolled out")
      .real(MEMNAV_MEMBER(PreviewConfig, step), "s", Range().gt(0.0).le(2.0), "time step of the rollouts")
      .real(MEMNAV_MEMBER(PreviewConfig, range), "m", Range().gt(0.0).le(100.0),
            "the preview runs while a person is this near; people farther away are left out")
      .real(MEMNAV_MEMBER(PreviewConfig, spread), "m/s", Range().ge(0.0).le(5.0),
            "a person's predicted disc grows by this per second ahead")
      .real(MEMNAV_MEMBER(PreviewConfig, margin), "m", Range().ge(0.0).le(5.0),
            "clearance from the predicted discs below which a motion counts as too close")
      .integer(MEMNAV_MEMBER(PreviewConfig, speeds), "", Range().ge(2).le(50),
               "candidate speeds, evenly from 0 to robot.v_max")
      .integer(MEMNAV_MEMBER(PreviewConfig, headings), "", Range().ge(1).le(99),
               "candidate headings, evenly across heading_span either side of the way to the target (odd: "
               "the way itself is one)")
      .real(MEMNAV_MEMBER(PreviewConfig, heading_span), "rad", Range().ge(0.0).le(3.1416),
            "the farthest candidate heading from the way to the target")
      .integer(MEMNAV_MEMBER(PreviewConfig, lanes), "", Range().ge(0).le(20),
               "lane candidates either side of the line along the way to the target, lane_spacing apart: each "
               "driven to and along at a quarter, half and full robot.v_max, or driven to and waited in")
      .real(MEMNAV_MEMBER(PreviewConfig, lane_spacing), "m", Range().gt(0.0).le(5.0),
            "lateral spacing of the lane candidates")
      .flag(MEMNAV_MEMBER(PreviewConfig, evasion),
            "when no command meets the safety rows and a person's row is among those the least-violation command "
            "violates, take the evasive motion (the largest margin to the predicted discs) instead, as far as it "
            "keeps the static rows; false: the least-violation command")
      .flag(MEMNAV_MEMBER(PreviewConfig, graded_risk),
            "a motion that reaches into a person's predicted disc only where it has grown costs by the share of "
            "the growth it reaches into, and the cheapest motion replaces the law's; the evasion puts the motions "
            "that keep off the people's exact paths first and has the lanes among its motions; false: any contact "
            "with the grown disc counts in full, only a motion clear of every disc replaces the law's, and the "
            "evasion takes the largest margin to the grown discs, from the headings and the reverse motions")
      .flag(MEMNAV_MEMBER(PreviewConfig, person_lanes),
            "more lane candidates: where the robot would pass each person within range at `margin` on either "
            "side of where they are now; false: the fixed lanes alone")
      .real(MEMNAV_MEMBER(PreviewConfig, side_hysteresis), "s", Range().ge(0.0).le(100.0),
            "a candidate on the other side of the way from the side the preview last chose costs this much more, "
            "while a person stays within range: of two sides that cost about the same (a person straight ahead) "
            "the robot keeps the one it took, where switching every step left it turning neither way; 0: no "
            "memory");
  return table;
}

/// What the preview saw and chose in one step.
struct PreviewDecision {
  bool active = false;          ///< a person was within range: the fan was rolled out
  bool replaced = false;        ///< a candidate replaced the nominal law's command
  Command command;              ///< the nominal command the QP is given
  double heading_offset = 0.0;  ///< the chosen candidate's heading from the way to the target [rad]
  double lane = 0.0;            ///< the chosen lane candidate's offset to the left of the way [m]; 0: a heading
  double speed = 0.0;           ///< the chosen candidate's speed [m/s]; 0 for a lane waited in
  double contact_time = -1.0;   ///< the nominal motion's first predicted contact [s] when it meets a person; -1: none
  double cost = 0.0;            ///< the chosen candidate's cost [s]
  int side = 0;                 ///< the side of the way the chosen candidate takes: +1 left, -1 right, 0 neither
};

/// The preview's nominal command for the robot at `s` that applied `last`, steering to
/// `target`; `nominal` is the nominal law's command there; `last_side` the side the
/// preview chose before (PreviewDecision::side; 0: none). Returns `nominal` unchanged
/// (active false) with no dynamic field within range.
PreviewDecision preview_nominal(const UnicycleState& s, const Command& last, const Vec2& target,
                                const Command& nominal, const FieldSet& fields, const UnicycleLimits& limits,
                                const NominalConfig& law, double robot_radius, const PreviewConfig& config,
                                int last_side = 0);

/// Lane candidates: their speeds as shares of robot.v_max, how sharply they steer back to
/// their lane [rad per m off it, through atan], and how near it counts as in it [m].
constexpr double kLaneSpeedShares[] = {0.25, 0.5, 1.0};
constexpr double kLaneGain = 2.0;
constexpr double kLaneReached = 0.1;

/// The evasive fan's headings, evenly around the circle, and the margins [m] it counts as
/// equal (so that progress decides between them).
constexpr int kEvasionHeadings = 16;
constexpr double kEvasionTie = 0.05;

/// The evasive command for the robot at `s` that applied `last`, steering to `target`.
/// The fan: each of kEvasionHeadings headings around the circle at rest, at half and at
/// full speed (the nominal law's turn gain), straight back at half and at full reverse
/// speed, and with `graded_risk` the preview's lanes at full speed, each reached under the
/// acceleration limits and rolled out over the preview's horizon. Of the motions that keep
/// out of the environment, the one with the largest smallest margin [m] to the people's
/// predicted, growing discs; with `graded_risk` only among those that keep off every
/// person's exact path (no spread) where any does, and where none does, the one with the
/// largest smallest margin to the exact paths. Margins within kEvasionTie of the largest go
/// to the motion that ends nearest the target. Returns its first command, or nothing with
/// no person within range or every motion meeting the environment.
std::optional<Command> evasive_command(const UnicycleState& s, const Command& last, const Vec2& target,
                                       const FieldSet& fields, const UnicycleLimits& limits, const NominalConfig& law,
                                       double robot_radius, const PreviewConfig& config);

}  // namespace memnav
