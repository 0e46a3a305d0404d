// The people preview: it keeps the nominal law's command while the nominal motion stays
// clear of the predicted people, and replaces it with a motion that avoids a predicted
// contact with a person when there is one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "memnav/control/mcbf_controller.hpp"
#include "memnav/control/people_preview.hpp"
#include "memnav/field/gpdf.hpp"

namespace memnav {
namespace {

struct Scene {
  UnicycleState robot{0.0, 0.0, 0.0};
  Command last{1.0, 0.0};
  Vec2 target{8.0, 0.0};
  UnicycleLimits limits;
  NominalConfig law;
  PreviewConfig config;
  double radius = 0.3;

  Command nominal() const { return nominal_command(robot, target, law, limits); }
  PreviewDecision decide(const FieldSet& fields) const {
    return preview_nominal(robot, last, target, nominal(), fields, limits, law, radius, config);
  }
};

TEST(PeoplePreview, WithoutPeopleTheNominalLawDecides) {
  const Scene scene;
  const PreviewDecision empty = scene.decide(FieldSet{});
  EXPECT_FALSE(empty.active);
  EXPECT_FALSE(empty.replaced);
  EXPECT_EQ(empty.command.v, scene.nominal().v);
  EXPECT_EQ(empty.command.omega, scene.nominal().omega);
  // A person beyond preview.range is not previewed.
  FieldSet far;
  far.add_circle(Track{1, Vec2(0.0, scene.config.range + 1.0), Vec2(0.0, -1.0), 0.3});
  EXPECT_FALSE(scene.decide(far).active);
}

TEST(PeoplePreview, ADisabledPreviewIsTheNominalLaw) {
  Scene scene;
  scene.config.enabled = false;
  FieldSet crossing;
  crossing.add_circle(Track{1, Vec2(3.0, -3.0), Vec2(0.0, 1.0), 0.3});
  const PreviewDecision d = scene.decide(crossing);
  EXPECT_FALSE(d.active);
  EXPECT_EQ(d.command.v, scene.nominal().v);
}

TEST(PeoplePreview, APersonClearOfTheWayKeepsTheNominalCommand) {
  const Scene scene;
  FieldSet beside;  // walking parallel, 3 m to the side: clear by more than margin + spread x horizon
  beside.add_circle(Track{1, Vec2(0.0, 3.0), Vec2(1.0, 0.0), 0.3});
  const PreviewDecision d = scene.decide(beside);
  EXPECT_TRUE(d.active);
  EXPECT_FALSE(d.replaced);
  EXPECT_DOUBLE_EQ(d.contact_time, -1.0);
  EXPECT_EQ(d.command.v, scene.nominal().v);
}

// A person walking straight at the robot, tracked with the jitter of a real tracker: their
// position and velocity across the way alternate by a few centimetres (per second) from
// scan to scan. Returns how often the chosen side changes over `steps` decisions, each
// given the side before.
int side_switches(const PreviewConfig& config, int steps) {
  Scene scene;
  scene.config = config;
  scene.last = Command{0.5, 0.0};
  int side = 0, switches = 0;
  for (int k = 0; k < steps; ++k) {
    const double jitter = (k / 2) % 2 == 0 ? 1.0 : -1.0;  // a new scan every second step
    FieldSet ahead;
    ahead.add_circle(Track{1, Vec2(4.0, 0.02 * jitter), Vec2(-1.2, 0.05 * jitter), 0.3});
    const PreviewDecision d = preview_nominal(scene.robot, scene.last, scene.target, scene.nominal(), ahead,
                                              scene.limits, scene.law, scene.radius, scene.config, side);
    EXPECT_TRUE(d.replaced) << "step " << k;
    switches += side != 0 && d.side != 0 && d.side != side;
    if (d.side != 0) side = d.side;
  }
  return switches;
}

TEST(PeoplePreview, APersonStraightAheadIsPassedOnTheSideFirstTakenThoughTheTrackJitters) {
  PreviewConfig config;
  EXPECT_EQ(side_switches(config, 12), 0);
  // Without the side's memory the jitter alone turns the choice from side to side: the
  // robot, turning left and right in turn, turned neither way and met the person.
  config.side_hysteresis = 0.0;
  EXPECT_GT(side_switches(config, 12), 2);
}

TEST(PeoplePreview, APredictedCrossingIsAvoided) {
  const Scene scene;
  // Robot at 1 m/s toward +x; a person 3 m ahead and 3 m to the right walks across at
  // 1 m/s: both reach (3, 0) at about t = 3 s.
  FieldSet crossing;
  crossing.add_circle(Track{1, Vec2(3.0, -3.0), Vec2(0.0, 1.0), 0.3});
  const PreviewDecision d = scene.decide(crossing);
  EXPECT_TRUE(d.active);
  EXPECT_TRUE(d.replaced);
  EXPECT_GT(d.contact_time, 2.0);
  EXPECT_LT(d.contact_time, 3.6);
  // The chosen motion has no predicted contact: a contact alone would cost 20 s.
  EXPECT_LT(d.cost, 20.0);
  // It slows down or turns away from the straight way.
  EXPECT_TRUE(d.speed < scene.limits.v_max || std::abs(d.heading_offset) > 0.1 || d.lane != 0.0);
  EXPECT_TRUE(d.command.v < scene.nominal().v || std::abs(d.command.omega) > 0.1);
}

TEST(PeoplePreview, TheChosenMotionKeepsOutOfAWall) {
  Scene scene;
  scene.robot = UnicycleState{0.0, 0.0, 0.0};
  scene.last = Command{0.0, 0.0};
  // A person walks straight at the robot along its way; a wall 0.8 m to its right, 4 m long.
  // Without the wall both sides would do, and the fan's first side (the right) would win.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(4.0, 0.0), Vec2(-1.0, 0.0), 0.3});
  PointsXY wall(41, 2);
  for (int i = 0; i <= 40; ++i) wall.row(i) << -1.0 + 0.1 * i, -0.8;
  fields.add_gpdf(FieldKind::Environment, 7, wall, 4.0, Vec2::Zero(), GpdfConfig{});
  const PreviewDecision d = scene.decide(fields);
  EXPECT_TRUE(d.replaced);
  EXPECT_LT(d.cost, 20.0);
  // Not into the wall: a heading to the left, or a lane on the left.
  EXPECT_TRUE(d.lane > 0.0 || (d.lane == 0.0 && d.heading_offset >= 0.0)) << d.lane << " " << d.heading_offset;
}

TEST(PeoplePreview, APersonCatchingUpFromBehindIsLetPastFromALane) {
  // A 3 m corridor; the robot drives its middle at 0.8 m/s; a person 3 m behind walks the
  // same line at 1.6 m/s, their velocity well known (a small spread). A held heading away
  // from the line soon meets a wall; a lane beside it lets the person pass at less cost.
  Scene scene;
  scene.config.spread = 0.05;
  scene.last = Command{0.8, 0.0};
  scene.target = Vec2(12.0, 0.0);
  FieldSet fields;
  for (const double y : {-1.5, 1.5}) {
    PointsXY wall(141, 2);
    for (int i = 0; i <= 140; ++i) wall.row(i) << -2.0 + 0.1 * i, y;
    fields.add_gpdf(FieldKind::Environment, y > 0 ? 1 : 2, wall, 14.0, Vec2::Zero(), GpdfConfig{});
  }
  fields.add_circle(Track{3, Vec2(-3.0, 0.0), Vec2(1.6, 0.0), 0.3});
  const PreviewDecision d = scene.decide(fields);
  EXPECT_TRUE(d.replaced);
  EXPECT_NE(d.lane, 0.0);
  EXPECT_LT(d.cost, 20.0);  // no predicted contact
}

TEST(PeoplePreview, AWallOnTheLawsWayIsLeftToTheBarriers) {
  // The target lies behind a wall 1.5 m ahead: the law's motion runs into it. A person in
  // range walks away to the side, clear of every motion. The wall is the barriers' and the
  // route's business: the law keeps its command, where replacing it would stop the robot
  // whenever anyone is near.
  const Scene scene;
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(-2.0, 3.0), Vec2(-1.0, 0.5), 0.3});
  PointsXY wall(41, 2);
  for (int i = 0; i <= 40; ++i) wall.row(i) << 1.5, -2.0 + 0.1 * i;
  fields.add_gpdf(FieldKind::Environment, 7, wall, 4.0, Vec2::Zero(), GpdfConfig{});
  const PreviewDecision d = scene.decide(fields);
  EXPECT_TRUE(d.active);
  EXPECT_FALSE(d.replaced);
  EXPECT_DOUBLE_EQ(d.contact_time, -1.0);
  EXPECT_EQ(d.command.v, scene.nominal().v);
  EXPECT_EQ(d.command.omega, scene.nominal().omega);
}

// A 3 m corridor along x (walls at y = +-1.5 m, from x = -3 to 11 m) and a group of three
// abreast walking at the robot along it at 1 m/s, `ahead` [m] in front of it, at y = -1.0,
// -0.35 and 0.3 m: the only way past is the 0.9 m between the group and the left wall.
void add_corridor_walls(FieldSet& fields) {
  for (const double y : {-1.5, 1.5}) {
    PointsXY wall(141, 2);
    for (int i = 0; i <= 140; ++i) wall.row(i) << -3.0 + 0.1 * i, y;
    fields.add_gpdf(FieldKind::Environment, y > 0 ? 1 : 2, wall, 14.0, Vec2::Zero(), GpdfConfig{});
  }
}

std::vector<Track> group_of_three(double ahead) {
  std::vector<Track> people;
  int id = 10;
  for (const double y : {-1.0, -0.35, 0.3}) people.push_back(Track{id++, Vec2(ahead, y), Vec2(-1.0, 0.0), 0.3});
  return people;
}

FieldSet corridor_with_group(double ahead) {
  FieldSet fields;
  add_corridor_walls(fields);
  for (const Track& person : group_of_three(ahead)) fields.add_circle(person);
  return fields;
}

TEST(PeoplePreview, TheGapBesideAGroupIsTakenThoughThePredictedDiscsCloseIt) {
  // Grown by the spread, the group's discs close the gap within the horizon: no motion is
  // clear of them. With the graded risk the motion into the gap, which reaches only into
  // the discs' growth, replaces the law's, which drives into the group; without it the law's
  // command stays.
  Scene scene;
  scene.target = Vec2(10.0, 0.0);
  const FieldSet fields = corridor_with_group(5.0);
  const PreviewDecision graded = scene.decide(fields);
  EXPECT_TRUE(graded.replaced);
  EXPECT_GT(graded.command.omega, 0.3);  // toward the gap, on the left
  EXPECT_GT(graded.lane, 0.6) << "heading offset " << graded.heading_offset;
  scene.config.graded_risk = false;
  const PreviewDecision all_or_nothing = scene.decide(fields);
  EXPECT_FALSE(all_or_nothing.replaced);
  EXPECT_EQ(all_or_nothing.command.omega, scene.nominal().omega);
}

TEST(PeoplePreview, ALaneBesideEachPersonIsACandidate) {
  // A person 0.5 m to the left of the robot's line walks at it. One fixed lane either
  // side (0.3 m out) passes them nearer than the margin (0.3 m): at 0.2 m on the right and
  // through them on the left. The lane that passes them at the margin on the right
  // (0.5 - 0.3 - 0.3 - 0.3 = -0.4 m) is one of the candidates, and the cheapest.
  Scene scene;
  scene.config.spread = 0.02;
  scene.config.headings = 1;
  scene.config.lanes = 1;
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(5.0, 0.5), Vec2(-1.0, 0.0), 0.3});
  const PreviewDecision with = scene.decide(fields);
  EXPECT_TRUE(with.replaced);
  EXPECT_NEAR(with.lane, -0.4, 1e-9);
  scene.config.person_lanes = false;
  const PreviewDecision without = scene.decide(fields);
  EXPECT_NE(without.lane, with.lane);
  EXPECT_GT(without.cost, with.cost);
}

// The smallest gap [m] between the robot's disc and the discs of `people` walking at
// constant velocity, over `seconds` of driving by `policy` (asked each control period with
// the people where they are and the static fields of `walls`, held to the admissible box of
// the robot's limits).
double smallest_gap(const std::function<Command(const UnicycleState&, const Command&, const FieldSet&)>& policy,
                    const Scene& scene, const std::vector<Track>& people, double seconds,
                    const std::function<void(FieldSet&)>& walls = [](FieldSet&) {}) {
  const double dt = 0.05;
  UnicycleState robot = scene.robot;
  Command last = scene.last;
  double gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k * dt < seconds; ++k) {
    FieldSet fields;
    walls(fields);
    for (const Track& person : people) {
      const Vec2 at = person.position + k * dt * person.velocity;
      fields.add_circle(Track{person.id, at, person.velocity, person.radius});
      gap = std::min(gap, (robot.position() - at).norm() - person.radius - scene.radius);
    }
    const Command want = policy(robot, last, fields);
    const CommandBox box = admissible_commands(scene.limits, last, dt);
    last = Command{std::clamp(want.v, box.v_lo, box.v_hi), std::clamp(want.omega, box.omega_lo, box.omega_hi)};
    robot = unicycle_step(robot, last, dt);
  }
  return gap;
}

// The evasive command where there is one, the nominal law where not (no person in range).
Command evade_or_law(const Scene& scene, const UnicycleState& x, const Command& last, const FieldSet& fields) {
  return evasive_command(x, last, scene.target, fields, scene.limits, scene.law, scene.radius, scene.config)
      .value_or(nominal_command(x, scene.target, scene.law, scene.limits));
}

TEST(Evasion, APersonFasterThanTheRobotIsSteppedAsideFromNotFled) {
  // A person walks head-on at the robot at 1.3 m/s, faster than it can back away (1 m/s).
  Scene scene;
  scene.last = Command{0.5, 0.0};
  const Track person{1, Vec2(3.0, 0.0), Vec2(-1.3, 0.0), 0.3};
  const double fled = smallest_gap(
      [&](const UnicycleState&, const Command&, const FieldSet&) { return Command{scene.limits.v_min, 0.0}; },
      scene, {person}, 6.0);
  EXPECT_LT(fled, 0.0);  // caught from the front while backing off along the person's path
  const double evaded = smallest_gap(
      [&](const UnicycleState& x, const Command& last, const FieldSet& fields) {
        return evade_or_law(scene, x, last, fields);
      },
      scene, {person}, 6.0);
  EXPECT_GT(evaded, 0.0) << "fled: " << fled;
}

TEST(Evasion, NoPersonNoEvasionAndNoMotionIntoTheEnvironment) {
  Scene scene;
  scene.last = Command{0.0, 0.0};
  EXPECT_FALSE(evasive_command(scene.robot, scene.last, scene.target, FieldSet{}, scene.limits, scene.law,
                               scene.radius, scene.config));
  // A person closes head-on; a wall runs 0.6 m to the robot's left: the step aside goes right.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(2.0, 0.0), Vec2(-1.3, 0.0), 0.3});
  PointsXY wall(61, 2);
  for (int i = 0; i <= 60; ++i) wall.row(i) << -3.0 + 0.1 * i, 0.6;
  fields.add_gpdf(FieldKind::Environment, 7, wall, 6.0, Vec2::Zero(), GpdfConfig{});
  const std::optional<Command> c = evasive_command(scene.robot, scene.last, scene.target, fields, scene.limits,
                                                   scene.law, scene.radius, scene.config);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT(c->omega, 0.0);
}

TEST(Evasion, TheEvasionKeepsOffTheExactPathsOfAGroupWhoseGrownDiscsCatchEveryMotion) {
  // The group, 2.5 m ahead, closes at 2 m/s: every motion meets their grown discs within the
  // horizon. Scored by the smallest margin to the grown discs, the motions tie, and the tie
  // goes to the motion nearest the target, through the group; with the graded risk the
  // motions that keep off the group's exact paths come first. Driven by the evasion for 4 s:
  const Scene scene = [] {
    Scene s;
    s.target = Vec2(10.0, 0.0);
    return s;
  }();
  const std::vector<Track> people = group_of_three(2.5);
  Scene by_margin = scene;
  by_margin.config.graded_risk = false;
  const auto driven_by = [&](const Scene& evading) {
    return smallest_gap(
        [&](const UnicycleState& x, const Command& last, const FieldSet& f) { return evade_or_law(evading, x, last, f); },
        evading, people, 4.0, add_corridor_walls);
  };
  const double graded_gap = driven_by(scene);
  const double margin_gap = driven_by(by_margin);
  EXPECT_GT(graded_gap, 0.0);
  EXPECT_LT(margin_gap, 0.0);
}

// Two walls along x, `half_gap` [m] either side of the robot's line, 6 m long.
void add_walls(FieldSet& fields, double half_gap) {
  for (const double y : {-half_gap, half_gap}) {
    PointsXY wall(61, 2);
    for (int i = 0; i <= 60; ++i) wall.row(i) << -3.0 + 0.1 * i, y;
    fields.add_gpdf(FieldKind::Environment, y > 0 ? 1 : 2, wall, 6.0, Vec2::Zero(), GpdfConfig{});
  }
}

TEST(Evasion, TheControllerEvadesWhereAPersonsRowCannotBeMet) {
  // A person 1.2 m ahead walks at the robot at 1.3 m/s: no command meets their row.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(1.2, 0.0), Vec2(-1.3, 0.0), 0.3});
  const UnicycleState robot{0.0, 0.0, 0.0};
  const Command last{0.5, 0.0};
  ControllerConfig config;
  const ControlOutput evaded = McbfController(config).step(robot, last, Vec2(8.0, 0.0), fields);
  EXPECT_EQ(evaded.outcome, ControlOutcome::Evasive);
  config.preview.evasion = false;
  const ControlOutput least = McbfController(config).step(robot, last, Vec2(8.0, 0.0), fields);
  EXPECT_EQ(least.outcome, ControlOutcome::LeastViolation);
  EXPECT_EQ(least.solver_status, evaded.solver_status);
  EXPECT_NE(least.command.omega, evaded.command.omega);
}

TEST(Evasion, AnEvasionThatWouldPressIntoAWallIsHeldToTheWallAndStillTaken) {
  // A person 1 m ahead walks at the robot at 1.3 m/s, a wall runs 0.55 m to its right. The
  // evasion itself presses into the wall more than the least-violation command does; the
  // controller takes the admissible command nearest to it that keeps every static row as
  // well as the least-violation command, not the least-violation command itself.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(1.0, 0.0), Vec2(-1.3, 0.0), 0.3});
  PointsXY wall(61, 2);
  for (int i = 0; i <= 60; ++i) wall.row(i) << -3.0 + 0.1 * i, -0.55;
  fields.add_gpdf(FieldKind::Environment, 7, wall, 6.0, Vec2::Zero(), GpdfConfig{});
  const UnicycleState robot{0.0, 0.0, 0.0};
  const Command last{0.5, 0.0};
  const Vec2 goal(8.0, 0.0);
  ControllerConfig config;
  const ControlOutput evaded = McbfController(config).step(robot, last, goal, fields);
  config.preview.evasion = false;
  const ControlOutput least = McbfController(config).step(robot, last, goal, fields);
  ASSERT_EQ(least.outcome, ControlOutcome::LeastViolation);
  const std::optional<Command> evasion = evasive_command(robot, last, goal, fields, config.limits, config.nominal,
                                                         config.barrier.robot_radius, config.preview);
  ASSERT_TRUE(evasion.has_value());
  const auto u_of = [](const Command& c) { return Eigen::Vector2d(c.v, c.omega); };
  bool evasion_presses_the_wall = false;
  for (std::size_t i = 0; i < least.rows.size(); ++i) {
    const CbfRow& row = least.rows[i];
    if (fields.entries()[static_cast<std::size_t>(row.field_index)].kind != FieldKind::Environment) continue;
    const double kept_by_least = std::min(row.b, row.a.dot(u_of(least.command)));
    evasion_presses_the_wall = evasion_presses_the_wall || row.a.dot(u_of(*evasion)) < kept_by_least - 1e-6;
    EXPECT_GE(row.a.dot(u_of(evaded.command)), kept_by_least - 1e-6) << "static row " << i;
  }
  ASSERT_TRUE(evasion_presses_the_wall);
  EXPECT_EQ(evaded.outcome, ControlOutcome::Evasive);
  EXPECT_LT((u_of(evaded.command) - u_of(*evasion)).norm(), (u_of(least.command) - u_of(*evasion)).norm() - 0.05);
}

TEST(Evasion, ASqueezeBetweenWallsIsLeftToTheLeastViolationCommand) {
  // The robot drives between two walls nearer than its margins; a person in the preview's
  // range stands still 4 m behind it and is not the trouble. (Without the rule, the evasion
  // would drive on straight ahead, away from the person, which these rows allow.) On the
  // paper's GPDF distance, which reads the walls nearer than they are: on their clearance
  // the narrow stage's zero margin leaves room between them.
  FieldSet fields;
  add_walls(fields, 0.27);
  fields.add_circle(Track{1, Vec2(-4.0, 0.0), Vec2(0.0, 0.0), 0.3});
  ControllerConfig config;
  config.barrier.distance = BarrierDistance::Field;
  const ControlOutput out = McbfController(config).step(UnicycleState{0.0, 0.0, 0.0}, Command{0.5, 0.0}, Vec2(8.0, 0.0),
                                                  fields);
  ASSERT_EQ(out.solver_status, QpStatus::PrimalInfeasible);
  EXPECT_EQ(out.outcome, ControlOutcome::LeastViolation);
}

TEST(McbfController, InTheDynamicStageTheWallsKeepTheMarginOfTheStageTheyAloneSelect) {
  // A person 1 m ahead closes at 1 m/s (the dynamic stage); a wall runs 0.6 m to the left.
  // With dynamic_people_only the wall's rows take the normal stage's margin, the person's
  // the dynamic stage's; without it (the paper, mcbf and cbf) every row takes the dynamic's.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(1.0, 0.0), Vec2(-1.0, 0.0), 0.3});
  PointsXY wall(61, 2);
  for (int i = 0; i <= 60; ++i) wall.row(i) << -3.0 + 0.1 * i, 0.6;
  fields.add_gpdf(FieldKind::Environment, 7, wall, 6.0, Vec2::Zero(), GpdfConfig{});
  const auto step = [&](bool people_only) {
    ControllerConfig config;
    config.barrier.form = BarrierForm::LookAhead;  // h = d(p_a) - (r + a) - delta: the margin enters as is
    config.stages.dynamic_people_only = people_only;
    return McbfController(config).step(UnicycleState{0.0, 0.0, 0.0}, Command{0.3, 0.0}, Vec2(8.0, 0.0), fields);
  };
  const ControlOutput own = step(true), paper = step(false);
  ASSERT_EQ(own.stage, Stage::Dynamic);
  ASSERT_EQ(own.decision.environment_stage, Stage::Normal);
  const StageConfig stages;
  const double margin_gap = stages.dynamic_margin - stages.normal_margin;
  for (std::size_t i = 0; i < own.rows.size(); ++i) {
    const bool is_wall = fields.entries()[static_cast<std::size_t>(own.rows[i].field_index)].kind ==
                         FieldKind::Environment;
    EXPECT_NEAR(own.rows[i].h - paper.rows[i].h, is_wall ? margin_gap : 0.0, 1e-12) << "row " << i;
  }
}

TEST(McbfController, AStepWithAStateCommandOrGoalThatIsNotFiniteOrBeyondAnyMapIsRefused) {
  // Found by fuzzing: a finite state 1e300 m out made NaN bearings in the confinement test.
  FieldSet fields;
  fields.add_circle(Track{1, Vec2(3.0, 0.0), Vec2(-1.0, 0.0), 0.3});
  McbfController controller;
  const double nan = std::nan("");
  EXPECT_THROW(controller.step(UnicycleState{nan, 0.0, 0.0}, Command{}, Vec2(8.0, 0.0), fields), std::invalid_argument);
  EXPECT_THROW(controller.step(UnicycleState{1e300, 0.0, 0.0}, Command{}, Vec2(8.0, 0.0), fields), std::invalid_argument);
  EXPECT_THROW(controller.step(UnicycleState{0.0, 0.0, 0.0}, Command{nan, 0.0}, Vec2(8.0, 0.0), fields),
               std::invalid_argument);
  EXPECT_THROW(controller.step(UnicycleState{0.0, 0.0, 0.0}, Command{}, Vec2(-2e8, 0.0), fields), std::invalid_argument);
  const Command u = controller.step(UnicycleState{0.0, 0.0, 0.0}, Command{}, Vec2(8.0, 0.0), fields).command;
  EXPECT_TRUE(std::isfinite(u.v) && std::isfinite(u.omega));
}

}  // namespace
}  // namespace memnav
