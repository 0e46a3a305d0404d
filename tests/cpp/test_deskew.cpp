// De-skewing a sweep: the constant-twist pose and the points moved into the end frame.
#include <gtest/gtest.h>

#include <cmath>

#include "memnav/control/unicycle.hpp"
#include "memnav/mapping/deskew.hpp"
#include "memnav/sim/lidar.hpp"

namespace memnav {
namespace {

// The unicycle's pose after `t` [s] of (v, omega) from the origin: an exact arc.
Pose2 arc(double v, double omega, double t) {
  const double th = omega * t;
  return Pose2{Vec2(v * std::sin(th) / omega, v * (1.0 - std::cos(th)) / omega), th};
}

// `p` expressed in the frame of `frame`.
Pose2 relative(const Pose2& frame, const Pose2& p) {
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  const Vec2 d = p.position - frame.position;
  return Pose2{Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y()), p.yaw - frame.yaw};
}

TEST(Deskew, TheSweepPoseFollowsTheUnicycleArcExactly) {
  const double v = 1.0, omega = 2.0, duration = 0.1;
  const Pose2 end = arc(v, omega, duration);
  const Pose2 start = relative(end, Pose2{});
  for (double f : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const Pose2 expected = relative(end, arc(v, omega, f * duration));
    const Pose2 got = sweep_pose(start, f);
    EXPECT_NEAR((got.position - expected.position).norm(), 0.0, 1e-12) << f;
    EXPECT_NEAR(got.yaw, expected.yaw, 1e-12) << f;
  }
  // Straight driving has no turn: the pose moves along the line.
  const Pose2 straight = sweep_pose(Pose2{Vec2(-0.1, 0.0), 0.0}, 0.5);
  EXPECT_NEAR((straight.position - Vec2(-0.05, 0.0)).norm(), 0.0, 1e-15);
}

TEST(Deskew, AWallSweptWhileTurningLandsWhereItIs) {
  // Turning at 2 rad/s while driving at 0.5 m/s, 10 Hz: the wall x = 3 of the start frame.
  const PolygonWorld world({Prism{{{3.0, -20.0}, {3.2, -20.0}, {3.2, 20.0}, {3.0, 20.0}}, 0.0, 3.0}});
  LidarConfig c;
  c.channels = 1;
  c.elevation_min = c.elevation_max = 0.0;
  c.horizontal_rays = 1024;
  c.range_noise = 0.0;
  const double duration = 0.1;
  std::vector<Pose2> poses;
  for (int k = 0; k <= 100; ++k) poses.push_back(arc(0.5, 2.0, duration * k / 100.0));
  Rng rng(1);
  const LidarScan s = Lidar(c).sweep(world, {}, {}, poses, duration, rng);
  const Eigen::VectorXd fraction =
      Eigen::Map<const Eigen::VectorXd>(s.time.data(), static_cast<Eigen::Index>(s.time.size())) / duration;
  const Pose2 end = poses.back();
  const PointsXYZ fixed = deskew(s.points, fraction, relative(end, Pose2{}));
  double raw_error = 0.0, fixed_error = 0.0;
  int wall = 0;
  for (Eigen::Index i = 0; i < fixed.rows(); ++i) {
    auto world_x = [&](const PointsXYZ& p) {
      return end.position.x() + std::cos(end.yaw) * p(i, 0) - std::sin(end.yaw) * p(i, 1);
    };
    if (world_x(fixed) < 1.0 || s.kind[static_cast<std::size_t>(i)] == HitKind::Nothing) continue;
    fixed_error = std::max(fixed_error, std::abs(world_x(fixed) - 3.0));
    raw_error = std::max(raw_error, std::abs(world_x(s.points) - 3.0));
    ++wall;
  }
  ASSERT_GT(wall, 200);
  EXPECT_LT(fixed_error, 1e-3);  // the sweep's poses are 1 ms apart, interpolated linearly
  EXPECT_GT(raw_error, 0.3);     // taken as one instant, the wall bends by tens of centimetres
}

TEST(Deskew, BadInputIsRefused) {
  PointsXYZ p(2, 3);
  p.setZero();
  EXPECT_THROW(deskew(p, Eigen::VectorXd::Zero(1), Pose2{}), std::invalid_argument);
  EXPECT_THROW(deskew(p, Eigen::Vector2d(0.0, 1.5), Pose2{}), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
