// The simulated LiDAR against analytic answers: a wall, the floor, a person, a low table.
#include <gtest/gtest.h>

#include <cmath>

#include "memnav/sim/lidar.hpp"

namespace memnav {
namespace {

Prism box(double x0, double y0, double x1, double y1, double z_min, double z_max) {
  return Prism{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, z_min, z_max};
}

// Whether point i of `s` is a return, not a ray that saw nothing.
bool returned(const LidarScan& s, Eigen::Index i) { return s.kind[static_cast<std::size_t>(i)] != HitKind::Nothing; }

LidarConfig flat_ring(int rays) {
  LidarConfig c;
  c.channels = 1;
  c.elevation_min = c.elevation_max = 0.0;
  c.horizontal_rays = rays;
  c.range_noise = 0.0;
  c.dropout_near = c.dropout_far = 0.0;  // every ray returns: the geometry alone
  return c;
}

TEST(Lidar, WallAtAKnownDistanceAndAngle) {
  // A wall x = 3 from y = -10 to 10, 3 m high; sensor at the origin facing +x.
  const PolygonWorld world({box(3.0, -10.0, 3.2, 10.0, 0.0, 3.0)});
  const Lidar lidar(flat_ring(360));
  Rng rng(1);
  const LidarScan s = lidar.scan(world, {}, Vec2(0.0, 0.0), 0.0, rng);
  ASSERT_GT(s.points.rows(), 100);
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    if (!returned(s, i)) continue;
    const double bearing = std::atan2(s.points(i, 1), s.points(i, 0));
    if (std::abs(bearing) > 1.2) continue;  // the wall's ends are 10 m out
    EXPECT_EQ(s.kind[static_cast<std::size_t>(i)], HitKind::Static);
    EXPECT_NEAR(s.points(i, 0), 3.0, 1e-9);  // every return on the plane x = 3
    EXPECT_NEAR(s.points(i, 2), 0.0, 1e-12);
  }
  // Rotating the sensor by 90 degrees puts the wall on the plane y = -3 of the sensor frame.
  const LidarScan r = lidar.scan(world, {}, Vec2(0.0, 0.0), M_PI / 2, rng);
  int seen = 0;
  for (Eigen::Index i = 0; i < r.points.rows(); ++i) {
    const double bearing = std::atan2(r.points(i, 1), r.points(i, 0));
    if (std::abs(bearing + M_PI / 2) > 1.2) continue;
    EXPECT_NEAR(r.points(i, 1), -3.0, 1e-9);
    ++seen;
  }
  EXPECT_GT(seen, 100);
}

TEST(Lidar, DownwardChannelHitsTheFloorAtHOverTan) {
  LidarConfig c = flat_ring(64);
  c.elevation_min = c.elevation_max = -0.2;
  c.mount_height = 0.5;
  const Lidar lidar(c);
  Rng rng(1);
  const LidarScan s = lidar.scan(PolygonWorld({}), {}, Vec2(1.0, 2.0), 0.3, rng);
  ASSERT_EQ(s.points.rows(), 64);
  const double horizontal = 0.5 / std::tan(0.2);
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    EXPECT_EQ(s.kind[static_cast<std::size_t>(i)], HitKind::Floor);
    EXPECT_NEAR(s.points.row(i).head<2>().norm(), horizontal, 1e-9);
    EXPECT_NEAR(s.points(i, 2), -0.5, 1e-9);
  }
}

TEST(Lidar, PersonCylinderAndALowTable) {
  // A person of radius 0.3 at (4, 0); a table top 0.8 m high from x = 2 to 2.5 at y in [2, 3].
  const PolygonWorld world({box(2.0, 1.5, 2.5, 3.5, 0.0, 0.8)});
  LidarConfig c;
  c.channels = 2;
  c.elevation_min = 0.0;  // level ring at 0.5 m: hits the table side
  c.elevation_max = 0.3;  // upward ring: passes over the table
  c.horizontal_rays = 2048;
  c.range_noise = 0.0;
  c.dropout_near = c.dropout_far = 0.0;  // every ray returns: the geometry alone
  const Lidar lidar(c);
  Rng rng(1);
  const std::vector<Cylinder> people = {Cylinder{Vec2(4.0, 0.0), 0.3, 1.7, 7}};
  const LidarScan s = lidar.scan(world, people, Vec2(0.0, 0.0), 0.0, rng);
  int person = 0, table_level = 0, table_up = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto kind = s.kind[k];
    const bool level = std::abs(s.points(i, 2)) < 1e-9;
    const Vec2 xy = s.points.row(i).head<2>().transpose();
    if (kind == HitKind::Person) {
      EXPECT_EQ(s.object[k], 7);
      EXPECT_NEAR((xy - Vec2(4.0, 0.0)).norm(), 0.3, 1e-9);  // on the cylinder's surface
      ++person;
    }
    if (kind == HitKind::Static) (level ? table_level : table_up) += 1;
  }
  EXPECT_GT(person, 20);
  EXPECT_GT(table_level, 20);
  // The upward ring reaches 0.8 m only 1.03 m out, before the table, which is 2 m away.
  EXPECT_EQ(table_up, 0);
}

TEST(Lidar, TopOfATableSeenFromAbove) {
  // Sensor 1.5 m up looking down at -0.3 rad: the ray crosses z = 0.8 at r = 0.7 / tan 0.3
  // = 2.27 m, inside a table spanning x in [1.5, 3.0].
  LidarConfig c = flat_ring(720);
  c.elevation_min = c.elevation_max = -0.3;
  c.mount_height = 1.5;
  const Lidar lidar(c);
  Rng rng(1);
  const LidarScan s = lidar.scan(PolygonWorld({box(1.5, -0.5, 3.0, 0.5, 0.0, 0.8)}), {}, Vec2::Zero(), 0.0, rng);
  bool found = false;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    if (std::abs(s.points(i, 1)) < 0.01 && s.points(i, 0) > 0.0) {
      EXPECT_EQ(s.kind[static_cast<std::size_t>(i)], HitKind::Static);
      EXPECT_NEAR(s.points(i, 0), 0.7 / std::tan(0.3), 1e-3);
      EXPECT_NEAR(s.points(i, 2), -0.7, 1e-9);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(Lidar, DropoutGrowsWithTheSquareOfTheRange) {
  // Walls at 5 m and at 25 m, max range 30 m: 10 % lost near, 60 % at max range.
  const PolygonWorld world({box(5.0, -1.0, 5.2, 1.0, 0.0, 3.0), box(-25.2, -5.0, -25.0, 5.0, 0.0, 3.0)});
  LidarConfig c = flat_ring(16384);
  c.dropout_near = 0.1;
  c.dropout_far = 0.6;
  const Lidar lidar(c);
  const Lidar all(flat_ring(16384));
  Rng rng(3), rng_all(3);
  const LidarScan lossy = lidar.scan(world, {}, Vec2::Zero(), 0.0, rng);
  const LidarScan full = all.scan(world, {}, Vec2::Zero(), 0.0, rng_all);
  auto count = [](const LidarScan& s, double x_sign) {
    int n = 0;
    for (Eigen::Index i = 0; i < s.points.rows(); ++i) n += returned(s, i) && s.points(i, 0) * x_sign > 0.0;
    return n;
  };
  const double near_kept = static_cast<double>(count(lossy, 1.0)) / count(full, 1.0);
  const double far_kept = static_cast<double>(count(lossy, -1.0)) / count(full, -1.0);
  const double near_expected = 1.0 - (0.1 + 0.5 * std::pow(5.0 / 30.0, 2));
  const double far_expected = 1.0 - (0.1 + 0.5 * std::pow(25.0 / 30.0, 2));
  EXPECT_NEAR(near_kept, near_expected, 0.05);  // ~1100 and ~650 rays: a few standard deviations
  EXPECT_NEAR(far_kept, far_expected, 0.06);
}

TEST(Lidar, RaysThatSeeNothingComeAtMaxRangeAlongTheRayUnlessLeftOut) {
  // A wall in front (x = 5) and nothing elsewhere; rings at -10, +10 and +40 degrees, 1 m up.
  const PolygonWorld world({box(5.0, -1.0, 5.2, 1.0, 0.0, 3.0)});
  LidarConfig c;
  c.channels = 3;
  c.elevation_min = -0.1745;
  c.elevation_max = 0.6981;
  c.horizontal_rays = 360;
  c.range_noise = 0.0;
  c.dropout_near = c.dropout_far = 0.0;  // every ray returns: the geometry alone
  c.mount_height = 1.0;
  Rng rng(2);
  const LidarScan s = Lidar(c).scan(world, {}, Vec2::Zero(), 0.0, rng);
  int nothing = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    if (returned(s, i)) continue;
    ++nothing;
    EXPECT_NEAR(s.points.row(i).norm(), c.max_range, 1e-9);
    EXPECT_GT(s.points(i, 2), 0.0);  // the downward ring always meets the floor
    EXPECT_EQ(s.object[static_cast<std::size_t>(i)], -1);
  }
  // The two upward rings see the sky at every bearing but where the wall stands.
  EXPECT_GT(nothing, 2 * 360 - 2 * 30);
  EXPECT_LT(nothing, 2 * 360);
  EXPECT_EQ(s.points.rows(), 3 * 360);
  // A return lost to dropout is reported as nothing too.
  c.dropout_near = c.dropout_far = 1.0;
  Rng lossy_rng(2);
  const LidarScan lossy = Lidar(c).scan(world, {}, Vec2::Zero(), 0.0, lossy_rng);
  EXPECT_EQ(lossy.points.rows(), 3 * 360);
  for (Eigen::Index i = 0; i < lossy.points.rows(); ++i) EXPECT_FALSE(returned(lossy, i));
  // Left out, only the returns remain.
  c.dropout_near = c.dropout_far = 0.0;
  c.no_return_points = false;
  Rng left_out_rng(2);
  const LidarScan left_out = Lidar(c).scan(world, {}, Vec2::Zero(), 0.0, left_out_rng);
  EXPECT_EQ(left_out.points.rows(), 3 * 360 - nothing);
}

TEST(Lidar, RangeNoiseGrowsWithRangeAsSet) {
  const PolygonWorld world({box(20.0, -3.0, 20.2, 3.0, 0.0, 3.0)});
  LidarConfig c = flat_ring(16384);
  c.range_noise = 0.01;
  c.range_noise_per_m = 0.002;
  const Lidar lidar(c);
  Rng rng(5);
  const LidarScan s = lidar.scan(world, {}, Vec2::Zero(), 0.0, rng);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    if (!returned(s, i)) continue;
    const double bearing = std::atan2(s.points(i, 1), s.points(i, 0));
    const double error = s.points.row(i).norm() - 20.0 / std::cos(bearing);
    sum += error;
    sum2 += error * error;
    ++n;
  }
  ASSERT_GT(n, 300);
  // At about 20 m the standard deviation is 0.01 + 0.002 * 20 = 0.05 m.
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.05, 0.005);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
}

TEST(Lidar, ASweepAtRestIsTheInstantScanAndAMovingOneTimesItsBearings) {
  const PolygonWorld world({box(3.0, -10.0, 3.2, 10.0, 0.0, 3.0)});
  LidarConfig c = flat_ring(720);
  c.range_noise = 0.01;
  const Lidar lidar(c);
  Rng a(9), b(9);
  const LidarScan instant = lidar.scan(world, {}, Vec2(0.5, 0.2), 0.3, a);
  const LidarScan rest = lidar.sweep(world, {}, {}, {Pose2{Vec2(0.5, 0.2), 0.3}}, 0.1, b);
  ASSERT_EQ(instant.points.rows(), rest.points.rows());
  EXPECT_EQ((instant.points - rest.points).cwiseAbs().maxCoeff(), 0.0);
  // Turning in place over the sweep: a bearing's return lies where the sensor faced at its
  // instant, and the times run from 0 to just under the duration.
  const std::vector<Pose2> turning{Pose2{Vec2::Zero(), 0.0}, Pose2{Vec2::Zero(), 0.2}};
  Rng r(1);
  const LidarScan swept = Lidar(flat_ring(720)).sweep(world, {}, {}, turning, 0.1, r);
  ASSERT_GT(swept.points.rows(), 100);
  for (Eigen::Index i = 0; i < swept.points.rows(); ++i) {
    const double t = swept.time[static_cast<std::size_t>(i)];
    ASSERT_GE(t, 0.0);
    ASSERT_LT(t, 0.1);
    const double yaw = 0.2 * t / 0.1;
    const double world_x = std::cos(yaw) * swept.points(i, 0) - std::sin(yaw) * swept.points(i, 1);
    if (world_x > 0.0 && returned(swept, i)) EXPECT_NEAR(world_x, 3.0, 1e-9);
  }
  // A person walking across the line of sight is where its velocity puts it at the ray's time.
  const std::vector<Cylinder> person{Cylinder{Vec2(2.0, 0.0), 0.3, 1.7, 1}};
  Rng p(1);
  const LidarScan walking =
      Lidar(flat_ring(720)).sweep(PolygonWorld({}), person, {Vec2(0.0, 10.0)}, {Pose2{}}, 0.1, p);
  for (Eigen::Index i = 0; i < walking.points.rows(); ++i) {
    if (!returned(walking, i)) continue;
    const double y = 10.0 * (walking.time[static_cast<std::size_t>(i)] - 0.1);
    EXPECT_NEAR((walking.points.row(i).head<2>().transpose() - Vec2(2.0, y)).norm(), 0.3, 1e-9);
  }
  EXPECT_GT(walking.points.rows(), 0);
}

TEST(PolygonWorld, ClearanceIsSignedAndRespectsTheHeightBand) {
  const PolygonWorld world({box(0.0, 0.0, 1.0, 1.0, 0.0, 1.0), box(3.0, 0.0, 4.0, 1.0, 0.9, 1.8)});
  EXPECT_NEAR(world.clearance(Vec2(2.0, 0.5), 0.0, 0.5, 10.0), 1.0, 1e-12);  // the raised box is above the band
  EXPECT_NEAR(world.clearance(Vec2(2.0, 0.5), 0.0, 1.5, 10.0), 1.0, 1e-12);
  EXPECT_NEAR(world.clearance(Vec2(2.8, 0.5), 0.0, 1.5, 10.0), 0.2, 1e-12);
  EXPECT_NEAR(world.clearance(Vec2(0.5, 0.4), 0.0, 0.5, 10.0), -0.4, 1e-12);  // inside
  EXPECT_NEAR(world.clearance(Vec2(20.0, 0.5), 0.0, 0.5, 5.0), 5.0, 1e-12);   // capped
}

}  // namespace
}  // namespace memnav
