// The pose EKF: its motion Jacobian against finite differences, dead reckoning on a slipping
// skid-steer base, LIO poses that correct the drift, a dropout whose covariance grows and
// recovers, and the gate that refuses a relocalisation jump.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "memnav/control/unicycle.hpp"
#include "memnav/estimation/pose_ekf.hpp"

namespace memnav {
namespace {

using State = Eigen::Matrix<double, 5, 1>;

TEST(PoseEkf, TheMotionJacobianMatchesFiniteDifferences) {
  for (const double omega : {0.0, 1e-12, 0.7, -2.0}) {
    State x;
    x << 1.0, -2.0, 0.4, 0.8, omega;
    // A step large enough that the arc near omega = 0 does not cancel, small for the truncation.
    const double dt = 0.1, h = 1e-4;
    const Eigen::Matrix<double, 5, 5> F = predict_jacobian(x, dt);
    for (int j = 0; j < 5; ++j) {
      State lo = x, hi = x;
      lo[j] -= h, hi[j] += h;
      const State diff = (predict_state(hi, dt) - predict_state(lo, dt)) / (2.0 * h);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(F(i, j), diff[i], 1e-6) << "omega " << omega << ", d" << i << "/d" << j;
    }
  }
}

// A skid-steer base driving an arc at (v, omega) whose wheels read what a base of
// `slip` times the track width would need, with Gaussian noise; LIO poses every 0.1 s
// with 2 cm and 0.01 rad of noise, except in [dropout_from, dropout_to).
struct Drive {
  PoseEkfConfig config;
  double v = 0.8, omega = 0.4, slip = 1.4;
  double dropout_from = 1e9, dropout_to = 1e9;
};

struct DriveResult {
  double worst_error = 0.0;        // [m] over the run, after the first second
  double error_at_end = 0.0;       // [m]
  double sigma_before_dropout = 0.0, sigma_at_dropout_end = 0.0;  // position sigma [m]
};

DriveResult drive(const Drive& d, double duration) {
  PoseEkf ekf(d.config);
  ekf.reset(Pose2{Vec2::Zero(), 0.0}, Eigen::Matrix3d::Identity() * 1e-4, Eigen::Matrix2d::Identity(), 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> wheel(0.0, d.config.wheel_std), pos(0.0, 0.02), yaw(0.0, 0.01);
  UnicycleState truth{0.0, 0.0, 0.0};
  const double half = 0.5 * d.slip * d.config.track_width * d.omega;
  DriveResult out;
  const auto sigma = [&] { return std::sqrt(ekf.estimate().covariance.topLeftCorner<2, 2>().trace()); };
  for (int k = 1; k * 0.01 <= duration + 1e-9; ++k) {
    const double t = 0.01 * k;
    truth = unicycle_step(truth, Command{d.v, d.omega}, 0.01);
    ekf.update_wheels(d.v - half + wheel(rng), d.v + half + wheel(rng), t);
    const bool lio_due = k % 10 == 0 && (t < d.dropout_from || t >= d.dropout_to);
    if (lio_due) {
      Eigen::Matrix3d cov = Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal();
      EXPECT_TRUE(ekf.update_lio_pose(Pose2{Vec2(truth.x + pos(rng), truth.y + pos(rng)), truth.theta + yaw(rng)},
                                      cov, t));
    }
    if (std::abs(t - d.dropout_from) < 5e-3) out.sigma_before_dropout = sigma();
    if (std::abs(t - d.dropout_to + 0.01) < 5e-3) out.sigma_at_dropout_end = sigma();
    const double error = (ekf.estimate().mean.head<2>() - Vec2(truth.x, truth.y)).norm();
    if (t > 1.0) out.worst_error = std::max(out.worst_error, error);
    out.error_at_end = error;
  }
  return out;
}

TEST(PoseEkf, WithLioPosesItFollowsASlippingSkidSteerBase) {
  Drive d;
  d.config.slip = 1.4;
  EXPECT_LT(drive(d, 10.0).worst_error, 0.05);
}

TEST(PoseEkf, OnWheelsAloneTheSlipFactorKeepsTheArc) {
  // No LIO at all after the start: dead reckoning over 5 s. With the slip the base has, the
  // estimate stays on the arc; taken as a unicycle (slip 1), it turns 1.4 times too fast.
  Drive d;
  d.dropout_from = 0.0;
  d.config.slip = 1.4;
  const double with_slip = drive(d, 5.0).error_at_end;
  d.config.slip = 1.0;
  const double as_unicycle = drive(d, 5.0).error_at_end;
  EXPECT_LT(with_slip, 0.1);
  EXPECT_GT(as_unicycle, 5.0 * with_slip);
}

TEST(PoseEkf, ALioDropoutGrowsTheCovarianceAndTheReturnRecovers) {
  Drive d;
  d.config.slip = 1.4;
  d.config.wheel_std = 0.3;                   // a base whose tracks slip unevenly
  d.dropout_from = 3.0, d.dropout_to = 6.0;  // three seconds without LIO
  const DriveResult r = drive(d, 9.0);
  EXPECT_GT(r.sigma_at_dropout_end, 3.0 * r.sigma_before_dropout);
  EXPECT_LT(r.error_at_end, 0.05);
}

TEST(PoseEkf, TheGateRefusesAJumpAndTakesAPoseWithinIt) {
  PoseEkf ekf;
  ekf.reset(Pose2{Vec2(1.0, 2.0), 0.3}, Eigen::Matrix3d::Identity() * 1e-4, Eigen::Matrix2d::Identity() * 1e-4, 0.0);
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-4;
  const PoseEstimate before = ekf.at(0.1);
  EXPECT_FALSE(ekf.update_lio_pose(Pose2{Vec2(1.5, 2.0), 0.3}, cov, 0.1));  // a 0.5 m relocalisation jump
  EXPECT_GT(ekf.last_lio_distance(), PoseEkfConfig{}.gate);
  EXPECT_TRUE(ekf.estimate().mean.isApprox(before.mean));  // only predicted
  EXPECT_TRUE(ekf.update_lio_pose(Pose2{Vec2(1.01, 2.0), 0.3}, cov, 0.2));
  EXPECT_GT(ekf.estimate().mean[0], 1.0);
}

TEST(PoseEkf, PredictingToTheControlTimeLeavesTheFilterAsItWas) {
  PoseEkf ekf;
  ekf.reset(Pose2{Vec2::Zero(), 0.0}, Eigen::Matrix3d::Identity() * 1e-4, Eigen::Matrix2d::Identity() * 1e-2, 0.0);
  ekf.update_wheels(1.0, 1.0, 0.05);
  const PoseEstimate now = ekf.estimate();
  const PoseEstimate ahead = ekf.at(0.15);
  EXPECT_NEAR(ahead.mean[0] - now.mean[0], 0.1 * now.mean[3], 1e-12);
  EXPECT_GT(ahead.covariance(0, 0), now.covariance(0, 0));
  EXPECT_EQ(ekf.estimate().stamp, now.stamp);
}

TEST(PoseEkf, BadInputIsRefused) {
  PoseEkf ekf;
  EXPECT_THROW(ekf.update_wheels(1.0, 1.0, 0.1), std::logic_error);  // not started
  ekf.reset(Pose2{Vec2::Zero(), 0.0}, Eigen::Matrix3d::Identity(), Eigen::Matrix2d::Identity(), 1.0);
  EXPECT_THROW(ekf.update_wheels(1.0, 1.0, 0.5), std::invalid_argument);  // back in time
  EXPECT_THROW(ekf.update_wheels(std::nan(""), 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(ekf.update_lio_pose(Pose2{Vec2::Zero(), 0.0}, Eigen::Matrix3d::Identity(), std::nan("")),
               std::invalid_argument);
  PoseEkfConfig bad;
  bad.slip = 0.5;
  EXPECT_THROW(PoseEkf{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
