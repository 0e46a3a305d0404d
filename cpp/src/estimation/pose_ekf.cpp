#include "memnav/estimation/pose_ekf.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "memnav/control/unicycle.hpp"

namespace memnav {

namespace {

using State = Eigen::Matrix<double, 5, 1>;
using Covariance = Eigen::Matrix<double, 5, 5>;

// Below this turn per step [rad] the Jacobian is the straight step's, at the mean heading:
// the arc's divides by omega^2, which cancels catastrophically near 0 (the two differ by
// less than 1e-12 of the step's length here).
constexpr double kStraight = 1e-6;

void require_finite(bool finite, const char* what) {
  if (!finite) throw std::invalid_argument(std::string("PoseEkf: ") + what + " must be finite");
}

}  // namespace

State predict_state(const State& x, double dt) {
  const UnicycleState next = unicycle_step(UnicycleState{x[0], x[1], x[2]}, Command{x[3], x[4]}, dt);
  State out = x;
  out << next.x, next.y, next.theta, x[3], x[4];
  return out;
}

Covariance predict_jacobian(const State& x, double dt) {
  Covariance F = Covariance::Identity();
  const double theta = x[2], v = x[3], w = x[4], turn = w * dt;
  if (std::abs(turn) < kStraight) {
    const double c = std::cos(theta), s = std::sin(theta);
    F(0, 2) = -v * dt * s, F(0, 3) = dt * c, F(0, 4) = -0.5 * v * dt * dt * s;
    F(1, 2) = v * dt * c, F(1, 3) = dt * s, F(1, 4) = 0.5 * v * dt * dt * c;
  } else {
    const double s0 = std::sin(theta), c0 = std::cos(theta);
    const double s1 = std::sin(theta + turn), c1 = std::cos(theta + turn);
    F(0, 2) = v / w * (c1 - c0);
    F(0, 3) = (s1 - s0) / w;
    F(0, 4) = v / w * dt * c1 - v / (w * w) * (s1 - s0);
    F(1, 2) = v / w * (s1 - s0);
    F(1, 3) = -(c1 - c0) / w;
    F(1, 4) = v / w * dt * s1 + v / (w * w) * (c1 - c0);
  }
  F(2, 4) = dt;
  return F;
}

PoseEkf::PoseEkf(const PoseEkfConfig& config) : config_(config) { config_.validate(); }

void PoseEkf::reset(const Pose2& pose, const Eigen::Matrix3d& pose_cov, const Eigen::Matrix2d& velocity_cov,
                    double stamp) {
  require_finite(pose.position.allFinite() && std::isfinite(pose.yaw) && std::isfinite(stamp), "the start pose");
  require_finite(pose_cov.allFinite() && velocity_cov.allFinite(), "the start covariances");
  state_ = PoseEstimate{};
  state_.mean << pose.position, std::remainder(pose.yaw, 2.0 * M_PI), 0.0, 0.0;
  state_.covariance.setZero();
  state_.covariance.topLeftCorner<3, 3>() = pose_cov;
  state_.covariance.bottomRightCorner<2, 2>() = velocity_cov;
  state_.stamp = stamp;
  started_ = true;
}

PoseEstimate PoseEkf::predicted(double stamp) const {
  if (!started_) throw std::logic_error("PoseEkf: reset it with a start pose first");
  require_finite(std::isfinite(stamp), "a stamp");
  if (stamp < state_.stamp) {
    throw std::invalid_argument("PoseEkf: stamp " + std::to_string(stamp) + " s is before the state's, " +
                                std::to_string(state_.stamp) + " s");
  }
  const double dt = stamp - state_.stamp;
  PoseEstimate out = state_;
  const Covariance F = predict_jacobian(state_.mean, dt);
  out.mean = predict_state(state_.mean, dt);
  Covariance Q = Covariance::Zero();
  Q(3, 3) = config_.accel_std * config_.accel_std * dt;
  Q(4, 4) = config_.alpha_std * config_.alpha_std * dt;
  out.covariance = F * state_.covariance * F.transpose() + Q;
  out.stamp = stamp;
  return out;
}

void PoseEkf::predict_to(double stamp) { state_ = predicted(stamp); }

PoseEstimate PoseEkf::at(double stamp) const { return predicted(stamp); }

template <int M>
void PoseEkf::correct(const Eigen::Matrix<double, M, 5>& H, const Eigen::Matrix<double, M, 1>& innovation,
                      const Eigen::Matrix<double, M, M>& noise) {
  const Eigen::Matrix<double, M, M> S = H * state_.covariance * H.transpose() + noise;
  const Eigen::Matrix<double, 5, M> K = state_.covariance * H.transpose() * S.inverse();
  state_.mean += K * innovation;
  state_.mean[2] = std::remainder(state_.mean[2], 2.0 * M_PI);
  // Joseph form: the covariance stays symmetric and positive definite.
  const Covariance I_KH = Covariance::Identity() - K * H;
  state_.covariance = I_KH * state_.covariance * I_KH.transpose() + K * noise * K.transpose();
}

void PoseEkf::update_wheels(double v_left, double v_right, double stamp) {
  require_finite(std::isfinite(v_left) && std::isfinite(v_right), "wheel speeds");
  predict_to(stamp);
  // v = (v_l + v_r) / 2 and omega = (v_r - v_l) / (slip track_width), each wheel with
  // wheel_std of noise.
  const double width = config_.slip * config_.track_width;
  Eigen::Matrix<double, 2, 5> H = Eigen::Matrix<double, 2, 5>::Zero();
  H(0, 3) = 1.0, H(1, 4) = 1.0;
  const Eigen::Vector2d measured(0.5 * (v_left + v_right), (v_right - v_left) / width);
  const double var = config_.wheel_std * config_.wheel_std;
  Eigen::Matrix2d R;
  R << 0.5 * var, 0.0, 0.0, 2.0 * var / (width * width);
  correct<2>(H, measured - H * state_.mean, R);
}

bool PoseEkf::update_lio_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double stamp) {
  require_finite(pose.position.allFinite() && std::isfinite(pose.yaw), "a LIO pose");
  require_finite(covariance.allFinite(), "a LIO covariance");
  predict_to(stamp);
  Eigen::Matrix<double, 3, 5> H = Eigen::Matrix<double, 3, 5>::Zero();
  H.leftCols<3>().setIdentity();
  Eigen::Vector3d innovation(pose.position.x() - state_.mean[0], pose.position.y() - state_.mean[1],
                             std::remainder(pose.yaw - state_.mean[2], 2.0 * M_PI));
  const Eigen::Matrix3d S = H * state_.covariance * H.transpose() + covariance;
  last_lio_distance_ = innovation.dot(S.ldlt().solve(innovation));
  if (!(last_lio_distance_ <= config_.gate)) return false;
  correct<3>(H, innovation, covariance);
  return true;
}

}  // namespace memnav
