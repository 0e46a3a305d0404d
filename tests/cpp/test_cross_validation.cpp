// The checks of the two cross-checks, on scenes from the simulator's LiDAR and
// cameras: a person-shaped pillar without a mask is suppressed, a person the geometry
// merged into a wall is recovered from its mask, a mask bleeding onto the wall behind
// still puts p_image on the person, a person on the seam of two cameras is one detection,
// and a mask confirms only what lies at its person's depth.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "memnav/perception/cross_validation.hpp"
#include "memnav/perception/people_perception.hpp"
#include "perception_scene.hpp"

namespace memnav {
namespace {

using test::PerceptionScene;

struct Outcome {
  LidarDetections lidar;
  CrossCheckResult result;
};

Outcome perceive(const PerceptionScene& scene, const PolygonWorld& world, const std::vector<Cylinder>& people,
                 const std::vector<InstanceMask>& masks, bool cameras = true, std::uint64_t seed = 5,
                 const CrossCheckConfig& config = CrossCheckConfig{}) {
  Rng rng(seed);
  const LidarScan scan = scene.scan(world, people, rng);
  LidarDetector detector;
  Outcome out{detector.detect(scan.points, scene.sensor_to_world()), {}};
  out.result = CrossValidator(config).run(scan.points, scene.sensor_to_world(), out.lidar,
                                          cameras ? scene.cameras() : std::vector<PinholeCamera>{}, masks);
  return out;
}

int near(const std::vector<Detection>& ds, const Vec2& p, double tol) {
  int n = 0;
  for (const Detection& d : ds) n += (d.position - p).norm() <= tol;
  return n;
}

// The masks grown by `px` pixels all round: a mask that bleeds past its person.
std::vector<InstanceMask> grown(const std::vector<InstanceMask>& masks, int px) {
  std::vector<InstanceMask> out;
  for (const InstanceMask& m : masks) {
    InstanceMask::Pixels p = m.pixels();
    for (int step = 0; step < px; ++step) {
      InstanceMask::Pixels g = p;
      g.topRows(p.rows() - 1) = g.topRows(p.rows() - 1).array() || p.bottomRows(p.rows() - 1).array();
      g.bottomRows(p.rows() - 1) = g.bottomRows(p.rows() - 1).array() || p.topRows(p.rows() - 1).array();
      g.leftCols(p.cols() - 1) = g.leftCols(p.cols() - 1).array() || p.rightCols(p.cols() - 1).array();
      g.rightCols(p.cols() - 1) = g.rightCols(p.cols() - 1).array() || p.leftCols(p.cols() - 1).array();
      p = g;
    }
    out.emplace_back(m.camera(), p);
  }
  return out;
}

TEST(CrossValidation, APersonShapedPillarWithoutAMaskIsSuppressed) {
  PerceptionScene scene;
  const PolygonWorld world({test::pillar(Vec2(3.0, -1.2), 0.3)});
  const std::vector<Cylinder> people = {Cylinder{Vec2(3.0, 1.2), 0.3, 1.7, 1}};
  const Outcome fused = perceive(scene, world, people, scene.masks(world, people));
  ASSERT_EQ(fused.lidar.candidates().size(), 2u) << "geometry alone cannot tell them apart";
  ASSERT_EQ(fused.result.detections.size(), 1u);
  EXPECT_EQ(fused.result.suppressed, 1);
  EXPECT_EQ(fused.result.detections[0].source, DetectionSource::Fused);
  EXPECT_EQ(near(fused.result.detections, Vec2(3.0, 1.2), 0.05), 1);
  // LiDAR alone keeps both, unverified.
  const Outcome alone = perceive(scene, world, people, {}, false);
  ASSERT_EQ(alone.result.detections.size(), 2u);
  EXPECT_EQ(alone.result.detections[0].source, DetectionSource::Unverified);
}

TEST(CrossValidation, APersonMergedIntoAWallIsRecoveredFromItsMask) {
  PerceptionScene scene;
  // The wall 0.05 m behind the person's side: one cluster, a line with a bump.
  const PolygonWorld world({test::wall(Vec2(1.0, 0.9), Vec2(6.0, 0.9))});
  const Vec2 person(3.0, 0.55);
  const std::vector<Cylinder> people = {Cylinder{person, 0.3, 1.7, 1}};
  const Outcome geometry_only = perceive(scene, world, people, {}, false);
  EXPECT_EQ(near(geometry_only.result.detections, person, 0.5), 0) << "geometry should not find this person";
  const Outcome fused = perceive(scene, world, people, scene.masks(world, people));
  ASSERT_EQ(fused.result.detections.size(), 1u);
  EXPECT_EQ(fused.result.detections[0].source, DetectionSource::Recovered);
  EXPECT_EQ(fused.result.recovered, 1);
  EXPECT_LT((fused.result.detections[0].position - person).norm(), 0.05);
}

TEST(CrossValidation, AMaskBleedingOntoTheWallBehindKeepsPImageOnThePerson) {
  PerceptionScene scene;
  const Vec2 person(3.0, 0.0);
  const PolygonWorld world({test::wall(Vec2(4.0, -3.0), Vec2(4.0, 3.0))});
  const std::vector<Cylinder> people = {Cylinder{person, 0.3, 1.7, 1}};
  const std::vector<InstanceMask> masks = grown(scene.masks(world, people), 12);  // 12 px of bleed all round
  Rng rng(6);
  const LidarScan scan = scene.scan(world, people, rng);
  LidarDetector detector;
  const LidarDetections& lidar = detector.detect(scan.points, scene.sensor_to_world());
  const std::vector<PinholeCamera> cams = scene.cameras();
  const CrossCheckResult r = CrossValidator().run(scan.points, scene.sensor_to_world(), lidar, cams, masks);
  ASSERT_EQ(r.masks.size(), 1u);
  ASSERT_TRUE(r.masks[0].has_p_image);
  // The bleed really takes in wall points...
  int wall_points = 0;
  for (int i : lidar.band_points) {
    const auto uv = cams[static_cast<std::size_t>(masks[0].camera())].project(scan.points.row(i).transpose());
    if (uv && masks[0].contains(*uv)) wall_points += scan.kind[static_cast<std::size_t>(i)] == HitKind::Static;
  }
  ASSERT_GT(wall_points, 10);
  // ...but p_image is on the person's surface.
  EXPECT_NEAR((r.masks[0].p_image.head<2>() - person).norm(), 0.3, 0.06);
}

TEST(PinholeCamera, ProjectsByTheFormulaAndDropsPointsBehindOrOutside) {
  const PinholeCamera cam = PerceptionScene().cameras()[0];  // looking along the LiDAR's +x, 0.5 m above it
  const auto uv = cam.project(Vec3(4.0, 1.0, 0.5));          // at the camera's height, 1 m to its left
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 160.0 - 160.0 * 1.0 / 4.0, 1e-9);
  EXPECT_NEAR(uv->y(), 120.0, 1e-9);
  EXPECT_NEAR(cam.depth(Vec3(4.0, 1.0, 0.5)), 4.0, 1e-12);
  EXPECT_FALSE(cam.project(Vec3(-4.0, 0.0, 0.5)).has_value()) << "behind";
  EXPECT_FALSE(cam.project(Vec3(1.0, 3.0, 0.5)).has_value()) << "outside the 90 degree view";
  Eigen::Matrix4d skewed = Eigen::Matrix4d::Identity();
  skewed(0, 1) = 0.5;
  EXPECT_THROW(PinholeCamera(cam.K(), 320, 240, skewed), std::invalid_argument);
}

TEST(CrossValidation, APersonOnTheSeamOfTwoCamerasIsOneDetection) {
  const Vec2 person(2.5, 2.5);  // 45 degrees: the edge of camera 0 and of camera 1
  // By a wall 0.1 m behind them, a LiDAR with rings to +-15 degrees (the default) sees the
  // person's side of the wall only as one cluster with it, and the masks recover the
  // person; rings up to +45 degrees see the torso above the legs and find the circle.
  std::vector<std::pair<double, bool>> cases;  // (top ring [rad], by a wall)
  for (const double top_ring : {0.7854, 0.2618}) {
    for (const bool by_a_wall : {false, true}) cases.emplace_back(top_ring, by_a_wall);
  }
  for (const auto& [top_ring, by_a_wall] : cases) {
    PerceptionScene scene;
    scene.lidar.elevation_max = top_ring;
    const bool recovered = by_a_wall && top_ring < 0.5;
    std::vector<Prism> prisms;
    if (by_a_wall) prisms.push_back(test::wall(Vec2(2.9, 0.5), Vec2(2.9, 5.0)));
    const PolygonWorld world(prisms);
    const std::vector<Cylinder> people = {Cylinder{person, 0.3, 1.7, 1}};
    const std::vector<InstanceMask> masks = scene.masks(world, people);
    ASSERT_EQ(masks.size(), 2u);
    EXPECT_NE(masks[0].camera(), masks[1].camera());
    const Outcome fused = perceive(scene, world, people, masks);
    ASSERT_EQ(fused.result.detections.size(), 1u) << (by_a_wall ? "by a wall" : "in the open") << ", " << top_ring;
    EXPECT_EQ(fused.result.detections[0].source, recovered ? DetectionSource::Recovered : DetectionSource::Fused)
        << (by_a_wall ? "by a wall" : "in the open") << ", top ring " << top_ring;
    EXPECT_LT((fused.result.detections[0].position - person).norm(), 0.15);
    // ...and one track.
    PeoplePerception perception;
    Rng rng(8);
    Tracks tracks;
    for (int k = 0; k < 5; ++k)
      tracks = perception.update(scene.scan(world, people, rng).points, scene.sensor_to_world(), scene.cameras(),
                                 masks, 0.1 * k);
    EXPECT_EQ(tracks.size(), 1u);
    EXPECT_EQ(perception.tracker().all().size(), 1u);
  }
}

TEST(CrossValidation, AMaskHoldingOnlyTheWallFarBehindRecoversNoOne) {
  // The camera sees a person the LiDAR does not (here: absent from the scan); the mask's
  // points are the wall 8 m away, where a person would be a quarter of the mask's width.
  PerceptionScene scene;
  const PolygonWorld world({test::wall(Vec2(8.0, -4.0), Vec2(8.0, 4.0))});
  const std::vector<Cylinder> people = {Cylinder{Vec2(3.0, 0.0), 0.3, 1.7, 1}};
  const Outcome fused = perceive(scene, world, {}, scene.masks(world, people));
  ASSERT_EQ(fused.result.masks.size(), 1u);
  EXPECT_TRUE(fused.result.masks[0].has_p_image);
  EXPECT_TRUE(fused.result.masks[0].implausible);
  EXPECT_TRUE(fused.result.detections.empty());
}

TEST(CrossValidation, APillarSeenPastAPersonInTheirMaskIsNotConfirmedByIt) {
  // The person's mask overhangs them by 12 px and takes in a pillar of a person's shape 3.5 m
  // behind, which the LiDAR sees beside the person: without the depth rule the mask would
  // confirm it.
  PerceptionScene scene;
  const Vec2 person(4.0, 0.0), pillar(7.5, 0.9);
  const PolygonWorld world({test::pillar(pillar, 0.3)});
  const std::vector<Cylinder> people = {Cylinder{person, 0.3, 1.7, 1}};
  const std::vector<InstanceMask> masks = grown(scene.masks(world, people), 12);
  ASSERT_EQ(masks.size(), 1u);
  CrossCheckConfig no_depth_rule;
  no_depth_rule.mask_depth = 100.0;
  const Outcome without = perceive(scene, world, people, masks, true, 5, no_depth_rule);
  ASSERT_EQ(without.lidar.candidates().size(), 2u);
  ASSERT_EQ(near(without.result.detections, pillar, 0.2), 1) << "the scene must put the pillar inside the mask";
  const Outcome fused = perceive(scene, world, people, masks);
  ASSERT_EQ(fused.result.detections.size(), 1u);
  EXPECT_EQ(fused.result.detections[0].source, DetectionSource::Fused);
  EXPECT_EQ(near(fused.result.detections, person, 0.1), 1);
  EXPECT_EQ(fused.result.suppressed, 1);
}

TEST(CrossValidation, APersonBehindAnotherStaysConfirmedByTheirOwnMask) {
  // The far person's mask overhangs onto the near person's edge: the near person, most of
  // whom lies outside that mask, is not taken for its person.
  PerceptionScene scene;
  const Vec2 near_person(3.0, 0.6), far_person(6.0, 0.0);
  const PolygonWorld world({});
  const std::vector<Cylinder> people = {Cylinder{near_person, 0.3, 1.7, 1}, Cylinder{far_person, 0.3, 1.7, 2}};
  std::vector<int> ids;
  const std::vector<InstanceMask> exact = scene.masks(world, people, &ids);
  std::vector<InstanceMask> masks;
  for (std::size_t m = 0; m < exact.size(); ++m) {
    masks.push_back(ids[m] == 2 ? grown({exact[m]}, 12)[0] : exact[m]);
  }
  const Outcome fused = perceive(scene, world, people, masks);
  ASSERT_EQ(fused.result.detections.size(), 2u);
  for (const Vec2& p : {near_person, far_person}) {
    EXPECT_EQ(near(fused.result.detections, p, 0.1), 1) << p.transpose();
  }
  for (const Detection& d : fused.result.detections) EXPECT_EQ(d.source, DetectionSource::Fused);
}

TEST(CrossValidation, WhatTheLidarSeesBetweenAPersonsLegsIsHiddenFromTheCameraNotRejected) {
  // Hand-made returns: a person's front arc 4 m ahead and, 3 m behind them within their
  // bearing extent, a person-sized arc that the LiDAR saw between the legs. The camera
  // sees only the near person there; their mask spans every row of their columns.
  PerceptionScene scene;
  const auto arc = [](const Vec2& centre, double radius, int n) {
    std::vector<Vec3> out;
    for (int i = 0; i < n; ++i) {
      const double a = M_PI + (i - (n - 1) / 2.0) * 1.2 / n;  // facing the sensor at the origin
      for (const double z : {-0.3, -0.1, 0.1}) out.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a), z);
    }
    return out;
  };
  std::vector<Vec3> pts = arc(Vec2(4.0, 0.0), 0.3, 12);
  const std::vector<Vec3> behind = arc(Vec2(7.0, 0.05), 0.25, 12);
  pts.insert(pts.end(), behind.begin(), behind.end());
  PointsXYZ points(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  const std::vector<PinholeCamera> cams = scene.cameras();
  InstanceMask::Pixels px = InstanceMask::Pixels::Zero(240, 320);
  for (int i = 0; i < 36; ++i) {  // the near person's columns, from their own returns
    const auto uv = cams[0].project(pts[static_cast<std::size_t>(i)]);
    ASSERT_TRUE(uv.has_value());
    px.col(static_cast<int>(uv->x())).setConstant(true);
  }
  const int lo = static_cast<int>(cams[0].project(pts[0])->x()), hi = static_cast<int>(cams[0].project(pts[33])->x());
  px.middleCols(std::min(lo, hi), std::abs(hi - lo) + 1).setConstant(true);
  LidarDetector detector;
  const LidarDetections& lidar = detector.detect(points, scene.sensor_to_world());
  ASSERT_EQ(lidar.candidates().size(), 2u);
  const CrossCheckResult r = CrossValidator().run(points, scene.sensor_to_world(), lidar, cams, {InstanceMask(0, px)});
  ASSERT_EQ(r.detections.size(), 2u);
  EXPECT_EQ(r.suppressed, 0);
  for (const Detection& d : r.detections) {
    const bool is_near = d.position.x() < 5.5;
    EXPECT_EQ(d.source, is_near ? DetectionSource::Fused : DetectionSource::Unverified) << d.position.transpose();
  }
}

TEST(CrossValidation, AMaskForAMissingCameraIsAnError) {
  PerceptionScene scene;
  const PolygonWorld world({});
  std::vector<InstanceMask> masks = {InstanceMask(7, InstanceMask::Pixels::Ones(240, 320))};
  EXPECT_THROW(perceive(scene, world, {}, masks), std::invalid_argument);
  masks = {InstanceMask(0, InstanceMask::Pixels::Ones(10, 10))};
  EXPECT_THROW(perceive(scene, world, {}, masks), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
