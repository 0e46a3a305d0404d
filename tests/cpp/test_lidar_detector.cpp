// The LiDAR branch: a person is a circle of the right size where it stands, a wall is a
// line, and the clustering equals PCL's EuclideanClusterExtraction.
#include <gtest/gtest.h>

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <random>
#include <utility>
#include <vector>

#include "memnav/perception/lidar_detector.hpp"
#include "memnav/sim/person_body.hpp"
#include "perception_scene.hpp"

namespace memnav {
namespace {

using test::PerceptionScene;

TEST(LidarDetector, APersonInTheOpenIsOneCircleOfItsSizeWhereItStands) {
  PerceptionScene scene;
  const PolygonWorld world({});
  const std::vector<Cylinder> people = {Cylinder{Vec2(3.0, 1.0), 0.3, 1.7, 1}};
  Rng rng(3);
  const LidarScan scan = scene.scan(world, people, rng);
  LidarDetector detector;
  const LidarDetections& out = detector.detect(scan.points, scene.sensor_to_world());
  const std::vector<int> c = out.candidates();
  ASSERT_EQ(c.size(), 1u);
  const LidarCluster& cl = out.clusters[static_cast<std::size_t>(c[0])];
  EXPECT_LT((cl.circle.center - Vec2(3.0, 1.0)).norm(), 0.03);
  EXPECT_NEAR(cl.circle.radius, 0.3, 0.04);
  // The floor returns are outside the band.
  for (int i : out.band_points) EXPECT_NE(scan.kind[static_cast<std::size_t>(i)], HitKind::Floor);
}

// A walker on two legs (sim/person_body.hpp) at `center`, mid-stride, walking along +y.
std::vector<Cylinder> walker(const Vec2& center) {
  return person_body(center, 0.3, 1.7, Vec2(0.0, 1.2), M_PI / 2, 1, PersonBodyConfig{});
}

TEST(LidarDetector, AWalkerOnLegsIsOneCircleWhereItStandsNearAndFar) {
  // With rings to +-15 degrees (the default), at 1.2 m they pass under the torso: only the
  // two legs are seen. At 3 m the torso's front arc hides the legs behind it at the heights
  // where both are seen. Rings up to +45 degrees see the torso from 1.2 m on.
  std::vector<std::pair<double, double>> cases;  // (top ring [rad], range [m])
  for (const double top_ring : {0.7854, 0.2618}) {
    for (const double range : {1.2, 3.0, 5.0}) cases.emplace_back(top_ring, range);
  }
  for (const auto& [top_ring, range] : cases) {
    PerceptionScene scene;
    scene.lidar.elevation_max = top_ring;
    Rng rng(5);
    const Vec2 center(range, 0.2);
    const LidarScan scan = scene.scan(PolygonWorld({}), walker(center), rng);
    LidarDetector detector;
    const LidarDetections& out = detector.detect(scan.points, scene.sensor_to_world());
    const std::vector<int> c = out.candidates();
    ASSERT_EQ(c.size(), 1u) << "range " << range << ", top ring " << top_ring;
    EXPECT_LT((out.clusters[static_cast<std::size_t>(c[0])].circle.center - center).norm(), 0.15) << "range " << range;
    if (range < 1.5 && top_ring < 0.5) {
      // Without leg pairs the two legs alone are no person.
      LidarDetectorConfig single_arcs;
      single_arcs.leg_gap_max = 0.0;
      EXPECT_TRUE(LidarDetector(single_arcs).detect(scan.points, scene.sensor_to_world()).candidates().empty());
    }
  }
}

// A sweep of 0.1 s from the scene's sensor at rest, with `people` walking at `velocity`
// (where `people` says at the sweep's end), and each point's lag behind the sweep's end.
std::pair<LidarScan, Eigen::VectorXd> swept(const PerceptionScene& scene, const std::vector<Cylinder>& people,
                                           const Vec2& velocity) {
  constexpr double kPeriod = 0.1;
  LidarConfig cfg = scene.lidar;
  cfg.mount_height = scene.lidar_height;
  Rng rng(7);
  const LidarScan scan = Lidar(cfg).sweep(PolygonWorld({}), people, std::vector<Vec2>(people.size(), velocity),
                                          {Pose2{scene.robot, scene.yaw}}, kPeriod, rng);
  Eigen::VectorXd lags(static_cast<Eigen::Index>(scan.time.size()));
  for (std::size_t i = 0; i < scan.time.size(); ++i) lags[static_cast<Eigen::Index>(i)] = kPeriod - scan.time[i];
  return {scan, lags};
}

TEST(LidarDetector, APersonWalkingThroughTheSweepsSeamIsFoundWhereTheyAreAtTheStamp) {
  // The sweep starts and ends straight behind the sensor. A walker there, walking toward it
  // at 1.6 m/s, is seen half at the sweep's start, 0.16 m farther back, and half at its
  // end: no person fits both halves. With the lags the returns are moved on by the walking
  // velocity that fits them best, and the person is found where a scan at the sweep's end
  // finds them.
  for (const double range : {2.0, 3.0}) {
    SCOPED_TRACE("walker at " + std::to_string(range) + " m");
    PerceptionScene scene;
    const Vec2 center(-range, 0.05), velocity(1.6, 0.0);
    const std::vector<Cylinder> body = person_body(center, 0.3, 1.7, velocity, 0.0, 1, PersonBodyConfig{});
    const auto [scan, lags] = swept(scene, body, velocity);
    LidarDetector detector;
    EXPECT_TRUE(detector.detect(scan.points, scene.sensor_to_world()).candidates().empty())
        << "the seam no longer splits this person: the test no longer shows the refit";
    const LidarDetections with_lags = detector.detect(scan.points, scene.sensor_to_world(), lags);
    Rng rng(7);
    const LidarDetections& at_stamp = detector.detect(scene.scan(PolygonWorld({}), body, rng).points,
                                                      scene.sensor_to_world());
    ASSERT_EQ(with_lags.candidates().size(), 1u);
    ASSERT_EQ(at_stamp.candidates().size(), 1u);
    const Vec2 found = with_lags.clusters[static_cast<std::size_t>(with_lags.candidates()[0])].circle.center;
    const Vec2 instant = at_stamp.clusters[static_cast<std::size_t>(at_stamp.candidates()[0])].circle.center;
    EXPECT_LT((found - instant).norm(), 0.08);
  }
}

TEST(LidarDetector, APersonWalkingAwayFromTheSeamIsTheSameWithOrWithoutLags) {
  PerceptionScene scene;
  const Vec2 center(2.5, 1.0);
  const auto [scan, lags] = swept(scene, {Cylinder{center, 0.3, 1.7, 1}}, Vec2(0.0, 1.6));
  LidarDetector detector;
  const LidarDetections without = detector.detect(scan.points, scene.sensor_to_world());
  const LidarDetections& with = detector.detect(scan.points, scene.sensor_to_world(), lags);
  ASSERT_EQ(without.candidates().size(), 1u);
  ASSERT_EQ(with.candidates().size(), 1u);
  EXPECT_EQ(with.clusters[0].circle.center, without.clusters[0].circle.center);
}

TEST(LidarDetector, RejectsLagsThatDoNotMatchThePoints) {
  PerceptionScene scene;
  const auto [scan, lags] = swept(scene, {Cylinder{Vec2(2.0, 0.0), 0.3, 1.7, 1}}, Vec2::Zero());
  LidarDetector detector;
  EXPECT_THROW(detector.detect(scan.points, scene.sensor_to_world(), lags.head(lags.size() - 1)),
               std::invalid_argument);
  Eigen::VectorXd bad = lags;
  bad[0] = -0.01;
  EXPECT_THROW(detector.detect(scan.points, scene.sensor_to_world(), bad), std::invalid_argument);
  bad[0] = std::nan("");
  EXPECT_THROW(detector.detect(scan.points, scene.sensor_to_world(), bad), std::invalid_argument);
}

TEST(LidarDetector, TwoPostsFartherApartThanAStrideAreNoLegPair) {
  // Two thin posts 1.2 m apart: two small arcs, but no person's legs.
  PerceptionScene scene;
  Rng rng(6);
  const std::vector<Cylinder> posts = {Cylinder{Vec2(3.0, -0.6), 0.05, 1.0, 1}, Cylinder{Vec2(3.0, 0.6), 0.05, 1.0, 2}};
  const LidarScan scan = scene.scan(PolygonWorld({}), posts, rng);
  LidarDetector detector;
  EXPECT_TRUE(detector.detect(scan.points, scene.sensor_to_world()).candidates().empty());
}

// Candidates in `scans` scans of a 3 m corridor's walls (y = +-1.5 m, x from -2 to 22 m)
// from its middle, with the simulator's dropout, and whether each found the walker
// `walker_at` (if any) within 0.3 m.
std::pair<int, int> corridor_candidates(const LidarDetectorConfig& config, int scans,
                                        const std::optional<Vec2>& walker_at = std::nullopt) {
  PerceptionScene scene;
  scene.lidar.dropout_near = 0.02;
  scene.lidar.dropout_far = 0.3;
  const PolygonWorld world({test::wall(Vec2(-2.0, 1.5), Vec2(22.0, 1.5)), test::wall(Vec2(-2.0, -1.5), Vec2(22.0, -1.5))});
  int phantoms = 0, found = 0;
  for (int k = 0; k < scans; ++k) {
    Rng rng(100 + static_cast<std::uint64_t>(k));
    const LidarScan scan = scene.scan(world, walker_at ? walker(*walker_at) : std::vector<Cylinder>{}, rng);
    LidarDetector detector(config);
    const LidarDetections& out = detector.detect(scan.points, scene.sensor_to_world());
    bool seen = false;
    for (const int c : out.candidates()) {
      const Vec2 at = out.clusters[static_cast<std::size_t>(c)].circle.center;
      if (walker_at && (at - *walker_at).norm() < 0.3) {
        seen = true;
      } else {
        ++phantoms;
      }
    }
    found += seen ? 1 : 0;
  }
  return {phantoms, found};
}

TEST(LidarDetector, AWallSeenAtAGrazingAngleIsNoPerson) {
  // Far down the corridor the rays meet the walls at a few degrees: each bearing's returns
  // land in one floor cell, 0.2-0.5 m from the next, and the dropout breaks them into
  // groups of three or four cells on a straight line, which a circle fits exactly.
  LidarDetectorConfig any_three_cells;
  any_three_cells.arc_line_rms_min = 0.0;
  EXPECT_GE(corridor_candidates(any_three_cells, 20).first, 5);
  EXPECT_EQ(corridor_candidates(LidarDetectorConfig{}, 20).first, 0);
  // A walker 8 m down the corridor is still found on its legs.
  const auto [phantoms, found] = corridor_candidates(LidarDetectorConfig{}, 20, Vec2(8.0, 0.3));
  EXPECT_EQ(phantoms, 0);
  EXPECT_GE(found, 18);
}

// Points of a vertical surface at world (x, 1.5) for each x, at heights 0.3, 0.6 and 0.9 m,
// in the frame of a sensor 0.5 m up at the origin.
PointsXYZ wall_pieces(const std::vector<double>& xs) {
  PointsXYZ pts(static_cast<Eigen::Index>(3 * xs.size()), 3);
  Eigen::Index r = 0;
  for (const double x : xs) {
    for (const double z : {0.3, 0.6, 0.9}) pts.row(r++) << x, 1.5, z - 0.5;
  }
  return pts;
}

TEST(LidarDetector, PiecesOfAWallAreNoLegPair) {
  // Two short straight pieces 0.15 m apart, 10 m out (one group of two parts), pair as two
  // legs; where the wall they lie on goes on beyond them, they are pieces of it.
  Eigen::Matrix4d sensor = Eigen::Matrix4d::Identity();
  sensor(2, 3) = 0.5;
  const std::vector<double> pair = {10.0, 10.05, 10.2, 10.25};
  const auto people_near_pair = [&](const std::vector<double>& xs, const LidarDetectorConfig& config = {}) {
    LidarDetector detector(config);
    const LidarDetections& out = detector.detect(wall_pieces(xs), sensor);
    int n = 0;
    for (const int c : out.candidates()) {
      n += (out.clusters[static_cast<std::size_t>(c)].circle.center - Vec2(10.12, 1.5)).norm() < 0.3 ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(people_near_pair(pair), 1);
  std::vector<double> wall = pair;
  for (int i = 0; i <= 8; ++i) {  // 0.4 m of wall either side, 0.3 m off: wider than a leg
    wall.push_back(9.3 + 0.05 * i);
    wall.push_back(10.55 + 0.05 * i);
  }
  EXPECT_EQ(people_near_pair(wall), 0);
  // Nor are two single cells, as the far wall breaks into under dropout; a 0.14 m leg
  // covers two 5 cm cells as far as the search reaches.
  const std::vector<double> two_cells = {10.05, 10.2, 10.25};
  LidarDetectorConfig single_cell_legs;
  single_cell_legs.leg_cells_min = 1;
  EXPECT_EQ(people_near_pair(two_cells, single_cell_legs), 1);
  EXPECT_EQ(people_near_pair(two_cells), 0);
}

TEST(LidarDetector, AWallIsALineAndNoCandidate) {
  PerceptionScene scene;
  const PolygonWorld world({test::wall(Vec2(2.0, -3.0), Vec2(2.0, 3.0))});
  Rng rng(4);
  const LidarScan scan = scene.scan(world, {}, rng);
  LidarDetector detector;
  const LidarDetections& out = detector.detect(scan.points, scene.sensor_to_world());
  ASSERT_EQ(out.clusters.size(), 1u);
  EXPECT_EQ(out.clusters[0].shape, ClusterShape::Line);
  EXPECT_TRUE(out.candidates().empty());
}

TEST(LidarDetector, NonFinitePointsAreDroppedAndCounted) {
  PointsXYZ pts(3, 3);
  pts << 1.0, 0.0, 0.5, std::nan(""), 0.0, 0.5, 1.0, INFINITY, 0.5;
  LidarDetector detector;
  const LidarDetections& out = detector.detect(pts, Eigen::Matrix4d::Identity());
  EXPECT_EQ(out.dropped_non_finite, 2);
  EXPECT_EQ(out.band_points.size(), 1u);
}

TEST(LidarDetector, ClustersEqualPclEuclideanClusterExtraction) {
  // Points at distinct cell centres, so that the binning changes nothing.
  LidarDetectorConfig cfg;
  cfg.cluster_tolerance = 0.17;  // 3.4 cells: no pair sits exactly at the tolerance
  cfg.min_cluster_cells = 1;
  cfg.leg_gap_max = 0.0;  // the clustering alone: leg pairs would join small groups afterwards
  LidarDetector detector(cfg);
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> cell(-60, 59);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::map<std::pair<int, int>, int> taken;
    std::vector<Vec3> pts;
    // Blobs and strands of cells: groups of all sizes, some touching.
    for (int blob = 0; blob < 25; ++blob) {
      int x = cell(gen), y = cell(gen);
      const int len = 1 + static_cast<int>(u(gen) * 20);
      for (int s = 0; s < len; ++s) {
        x += static_cast<int>(u(gen) * 5) - 2;
        y += static_cast<int>(u(gen) * 5) - 2;
        if (taken.emplace(std::make_pair(x, y), 0).second)
          pts.emplace_back((x + 0.5) * cfg.cell, (y + 0.5) * cfg.cell, 0.5);
      }
    }
    PointsXYZ P(static_cast<Eigen::Index>(pts.size()), 3);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      P.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
      cloud->push_back(pcl::PointXYZ(static_cast<float>(pts[i].x()), static_cast<float>(pts[i].y()), 0.0f));
    }
    const LidarDetections& ours = detector.detect(P, Eigen::Matrix4d::Identity());
    ASSERT_EQ(ours.band_points.size(), pts.size());

    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    std::vector<pcl::PointIndices> theirs;
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(cfg.cluster_tolerance);
    ec.setMinClusterSize(1);
    ec.setMaxClusterSize(1 << 30);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.extract(theirs);
    ASSERT_EQ(ours.clusters.size(), theirs.size()) << "trial " << trial;
    // Same partition: every PCL cluster maps onto one of ours, of the same size.
    Eigen::VectorXi ours_of_point = Eigen::VectorXi::Zero(P.rows());  // per row of P
    for (std::size_t b = 0; b < ours.band_points.size(); ++b)
      ours_of_point(ours.band_points[b]) = ours.point_cluster[b];
    for (const pcl::PointIndices& group : theirs) {
      const int label = ours_of_point(group.indices[0]);
      for (int i : group.indices) ASSERT_EQ(ours_of_point(i), label);
      EXPECT_EQ(ours.clusters[static_cast<std::size_t>(label)].points, static_cast<int>(group.indices.size()));
    }
  }
}

TEST(LidarDetector, RejectsBadConfig) {
  LidarDetectorConfig cfg;
  cfg.radius_min = 0.7;  // above radius_max
  EXPECT_THROW(LidarDetector{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
