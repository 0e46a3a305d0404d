// The tracker: its bookkeeping on hand-made detections, then the checks on scans
// of walking people from the simulator's LiDAR (the whole perception, LiDAR only).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <tuple>
#include <utility>
#include <vector>

#include "memnav/perception/people_perception.hpp"
#include "memnav/sim/person_body.hpp"
#include "perception_scene.hpp"

namespace memnav {
namespace {

Detection at(double x, double y) {
  Detection d;
  d.position = Vec2(x, y);
  d.radius = 0.3;
  return d;
}

TEST(PeopleTracker, VelocityComesFromTheFirstTwoDetectionsNotFromZero) {
  PeopleTracker tracker;
  EXPECT_TRUE(tracker.update({at(1.0, 0.0)}, 0.0).empty()) << "one detection is not yet a track";
  const Tracks t = tracker.update({at(1.1, 0.05)}, 0.1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].velocity.x(), 1.0, 1e-9);
  EXPECT_NEAR(t[0].velocity.y(), 0.5, 1e-9);
}

TEST(PeopleTracker, TracksAreBornKeepTheirIdAndDieAfterMaxCoast) {
  TrackerConfig cfg;
  cfg.max_coast = 0.3;
  PeopleTracker tracker(cfg);
  tracker.update({at(0, 0), at(5, 0)}, 0.0);
  Tracks t = tracker.update({at(0.1, 0), at(5, 0.1)}, 0.1);
  ASSERT_EQ(t.size(), 2u);
  const int first = t[0].id;
  for (int k = 2; k <= 4; ++k) t = tracker.update({at(0.1 * k, 0)}, 0.1 * k);  // the second goes unseen
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].id, first);
  EXPECT_NEAR(t[0].position.x(), 0.4, 0.02);
  t = tracker.update({}, 0.5);
  EXPECT_EQ(t.size(), 1u) << "coasting";
  t = tracker.update({}, 0.8);
  EXPECT_TRUE(t.empty());
  EXPECT_THROW(tracker.update({}, 0.7), std::invalid_argument);
}

TEST(PeopleTracker, AFarDetectionStartsANewTrackAndAnUnconfirmedOneDiesAtItsFirstMiss) {
  PeopleTracker tracker;
  tracker.update({at(0, 0)}, 0.0);
  const int first = tracker.all().at(0).track.id;
  EXPECT_TRUE(tracker.update({at(2.0, 0)}, 0.1).empty());  // 20 m/s away: someone else
  ASSERT_EQ(tracker.all().size(), 1u);
  EXPECT_NE(tracker.all()[0].track.id, first);
  EXPECT_EQ(tracker.all()[0].track.position, Vec2(2.0, 0.0));
}

// People walking straight lines at constant velocity, scanned at 10 Hz.
struct Walk {
  Vec2 start, velocity;
  Vec2 at(double t) const { return start + t * velocity; }
};

TEST(PeopleTracker, AConstantVelocityPersonIsWithinATenthOfAMetrePerSecondAfterOneSecond) {
  test::PerceptionScene scene;
  const PolygonWorld world({});
  for (const Walk w : {Walk{Vec2(2.0, -2.5), Vec2(0.3, 1.1)}, Walk{Vec2(6.0, 1.0), Vec2(-1.2, 0.0)},
                       Walk{Vec2(-3.0, 3.0), Vec2(0.0, 0.0)}}) {
    PeoplePerception perception;
    Rng rng(9);
    double first = -1.0, worst = 0.0;
    for (int k = 0; k <= 30; ++k) {
      const double t = 0.1 * k;
      const std::vector<Cylinder> people = {Cylinder{w.at(t), 0.3, 1.7, 1}};
      const LidarScan scan = scene.scan(world, people, rng);
      const Tracks tracks = perception.update(scan.points, scene.sensor_to_world(), {}, {}, t);
      if (first < 0.0 && !perception.cross_check().detections.empty()) first = t;
      if (first >= 0.0 && t - first >= 1.0 - 1e-9) {
        ASSERT_EQ(tracks.size(), 1u) << "t = " << t;
        worst = std::max(worst, (tracks[0].velocity - w.velocity).norm());
      }
    }
    EXPECT_EQ(first, 0.0);
    EXPECT_LE(worst, 0.1) << "walk at (" << w.velocity.transpose() << ") m/s";
  }
}

// A walker on legs walking toward the sensor at rest along the line straight behind it,
// where the sweep starts and ends, at 1.5 m/s; and a wall beside. Scans of 0.1 s, each
// point with its lag behind the scan's end.
struct SeamWalk {
  static constexpr double kPeriod = 0.1;
  test::PerceptionScene scene;
  PolygonWorld world{{test::wall(Vec2(-6.0, -2.0), Vec2(2.0, -2.0))}};
  Vec2 start{-5.0, 0.05}, velocity{1.5, 0.0};
  Vec2 at(double t) const { return start + t * velocity; }
  std::pair<LidarScan, Eigen::VectorXd> sweep(double t, Rng& rng) const {
    LidarConfig cfg = scene.lidar;
    cfg.mount_height = scene.lidar_height;
    const std::vector<Cylinder> body = person_body(at(t), 0.3, 1.7, velocity, t * 3.0, 1, PersonBodyConfig{});
    const LidarScan scan = Lidar(cfg).sweep(world, body, std::vector<Vec2>(body.size(), velocity),
                                            {Pose2{scene.robot, scene.yaw}}, kPeriod, rng);
    Eigen::VectorXd lags(static_cast<Eigen::Index>(scan.time.size()));
    for (std::size_t i = 0; i < scan.time.size(); ++i) lags[static_cast<Eigen::Index>(i)] = kPeriod - scan.time[i];
    return {scan, lags};
  }
};

TEST(PeoplePerception, APersonWalkingThroughTheSweepsSeamIsTrackedOnEveryScan) {
  // Without the lags the LiDAR branch fits no person to the two half arcs, a sweep apart,
  // on most of the 26 scans; with them it finds the person on every scan (by the velocity
  // search, then along their track), and the track follows them on every scan once
  // published.
  const SeamWalk walk;
  for (const bool with_lags : {true, false}) {
    PeoplePerception perception;
    Rng rng(4);
    int tracked = 0, scans = 0, found = 0;
    for (int k = 0; k <= 25; ++k) {
      const double t = 0.1 * k;
      const auto [scan, lags] = walk.sweep(t, rng);
      const Tracks tracks = perception.update(scan.points, walk.scene.sensor_to_world(), {}, {}, t,
                                              with_lags ? lags : Eigen::VectorXd());
      const std::vector<Detection>& seen = perception.cross_check().detections;
      found += std::any_of(seen.begin(), seen.end(),
                           [&](const Detection& d) { return (d.position - walk.at(t)).norm() < 0.2; });
      if (k < 5) continue;  // a track is published on its confirm_hits-th detection
      ++scans;
      tracked += std::any_of(tracks.begin(), tracks.end(),
                             [&](const Track& tr) { return (tr.position - walk.at(t)).norm() < 0.2; });
    }
    if (with_lags) {
      EXPECT_EQ(found, 26);
      EXPECT_EQ(tracked, scans);
    } else {
      EXPECT_LT(found, 13) << "the seam no longer splits this person: the test no longer shows the lags' use";
    }
  }
}

TEST(PeoplePerception, ATrackedPersonsReturnsMoveToWhereTheyAreAtTheStampAndTheWallsStay) {
  const SeamWalk walk;
  PeoplePerception perception;
  Rng rng(6);
  double t = 0.0;
  for (int k = 0; k <= 10; ++k, t = 0.1 * k) {
    const auto [scan, lags] = walk.sweep(t, rng);
    perception.update(scan.points, walk.scene.sensor_to_world(), {}, {}, t, lags);
  }
  ASSERT_EQ(perception.tracker().published().size(), 1u);
  t += 0.1;
  const auto [scan, lags] = walk.sweep(t, rng);
  const PointsXYZ moved = perception.people_to_stamp(scan.points, walk.scene.sensor_to_world(), lags, t);
  int person_points = 0;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (scan.kind[k] == HitKind::Person) {
      // Every return of the body lies within its torso's radius of where it is at the stamp.
      ++person_points;
      EXPECT_LT((moved.row(i).head<2>().transpose() - walk.at(t)).norm(), 0.3 + 0.05) << "lag " << lags[i];
    } else {
      EXPECT_EQ(moved.row(i), scan.points.row(i)) << "a return of the wall or the floor moved";
    }
  }
  EXPECT_GT(person_points, 50);
  EXPECT_THROW(perception.people_to_stamp(scan.points, walk.scene.sensor_to_world(), lags.head(3), t),
               std::invalid_argument);
}

// Two people cross. At the end, the track nearest each person should carry the id it had
// when both were first tracked: a swap is the other's id, a break a new id (the track was
// lost, here while one hid the other from the sensor, and born again).
struct CrossingOutcome {
  int swaps = 0, breaks = 0;
};

CrossingOutcome cross(const Walk& a, const Walk& b, int seeds, double duration) {
  test::PerceptionScene scene;
  const PolygonWorld world({});
  CrossingOutcome out;
  for (int seed = 0; seed < seeds; ++seed) {
    PeoplePerception perception;
    Rng rng(100 + static_cast<std::uint64_t>(seed));
    int id_a = -1, id_b = -1;
    Tracks tracks;
    for (int k = 0; k * 0.1 <= duration + 1e-9; ++k) {
      const double t = 0.1 * k;
      const std::vector<Cylinder> people = {Cylinder{a.at(t), 0.25, 1.7, 1}, Cylinder{b.at(t), 0.25, 1.7, 2}};
      const LidarScan scan = scene.scan(world, people, rng);
      tracks = perception.update(scan.points, scene.sensor_to_world(), {}, {}, t);
      if (id_a < 0 && tracks.size() == 2) {
        const bool first_is_a = (tracks[0].position - a.at(t)).norm() < (tracks[1].position - a.at(t)).norm();
        id_a = tracks[first_is_a ? 0 : 1].id;
        id_b = tracks[first_is_a ? 1 : 0].id;
      }
    }
    for (const auto& [walk, id, other] : {std::make_tuple(a, id_a, id_b), std::make_tuple(b, id_b, id_a)}) {
      int end_id = -1;
      double best = 0.5;
      for (const Track& tr : tracks) {
        const double d = (tr.position - walk.at(duration)).norm();
        if (d < best) best = d, end_id = tr.id;
      }
      out.swaps += end_id == other;
      out.breaks += end_id != id && end_id != other;
    }
  }
  return out;
}

TEST(PeopleTracker, CrossingPeopleKeepTheirIds) {
  // Perpendicular paths through (5, 0), the second 1.2 s behind the first: 0.85 m apart at
  // their closest, two clusters throughout; the second passes in front of the first as
  // the sensor sees them.
  const CrossingOutcome x = cross(Walk{Vec2(5.0, -3.0), Vec2(0.0, 1.0)}, Walk{Vec2(0.8, 0.0), Vec2(1.0, 0.0)}, 10, 6.0);
  // Head-on on lines 0.7 m apart: they pass 0.2 m from each other, at the clustering
  // tolerance, so for a few scans they may be one cluster and no detection.
  const CrossingOutcome h = cross(Walk{Vec2(0.0, 3.0), Vec2(1.0, 0.0)}, Walk{Vec2(6.0, 3.7), Vec2(-1.0, 0.0)}, 10, 6.0);
  std::printf("crossing: %d swaps, %d breaks; head-on: %d swaps, %d breaks (of 20 ids each)\n", x.swaps, x.breaks,
              h.swaps, h.breaks);
  EXPECT_EQ(x.swaps, 0);
  EXPECT_EQ(h.swaps, 0);
  EXPECT_LE(x.breaks + h.breaks, 4);
}

}  // namespace
}  // namespace memnav
