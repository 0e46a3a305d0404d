// The people preview: it keeps the nominal law's command while the nominal motion stays
// clear of the predicted people, and replaces it with a motion that avoids a predicted
// contact with a person when there is one.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_TRUE(d.speed < scene.limits.v_max || std::abs(d.heading_offset) > 0.1);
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
  EXPECT_GE(d.heading_offset, 0.0);  // not into the wall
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

}  // namespace
}  // namespace memnav
