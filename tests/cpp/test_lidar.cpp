// The simulated LiDAR against analytic answers: a wall, the floor, a person, a low table.
#include <gtest/gtest.h>

#include <cmath>

#include "memnav/sim/lidar.hpp"

namespace memnav {
namespace {

Prism box(double x0, double y0, double x1, double y1, double z_min, double z_max) {
  return Prism{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, z_min, z_max};
}

LidarConfig flat_ring(int rays) {
  LidarConfig c;
  c.channels = 1;
  c.elevation_min = c.elevation_max = 0.0;
  c.horizontal_rays = rays;
  c.range_noise = 0.0;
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
