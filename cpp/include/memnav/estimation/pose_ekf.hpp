#pragma once
// The robot's planar pose and velocity in the persistent world frame (paper Sec. III-A),
// by an extended Kalman filter over the state (x, y, theta, v, omega). It predicts with
// the unicycle's exact arc at constant (v, omega), whose changes are a random walk
// (accel_std, alpha_std); it is corrected by wheel odometry of a skid-steer base and by
// the pose of a LiDAR-inertial odometry (FAST-LIO2 and the like, about 10 Hz, with a
// covariance). A skid-steer base turns slower than its wheel speeds say: its tracks slip,
// and the effective track width is `slip` times the geometric one (1: a unicycle that does
// not slip). A LIO pose farther from the prediction than the Mahalanobis `gate` allows (a
// relocalisation jump, a bad match) is refused. Without LIO poses the filter dead-reckons
// on the wheels, its pose covariance growing, and a LIO pose within the gate brings it
// back. Python: `_core.PoseEkf`; the simulator's `sim.localisation: ekf` drives the
// navigator on it (memnav.sim.localisation).

#include <Eigen/Core>

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

struct PoseEkfConfig {
  double track_width = 0.5;
  double slip = 1.5;
  double accel_std = 1.0;
  double alpha_std = 3.0;
  double wheel_std = 0.05;
  double gate = 16.27;
  static const Settings<PoseEkfConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<PoseEkfConfig>& PoseEkfConfig::settings() {
  static const auto table = Settings<PoseEkfConfig>("estimation", "PoseEkfConfig")
      .real(MEMNAV_MEMBER(PoseEkfConfig, track_width), "m", Range().gt(0.0).le(10.0),
            "distance between the left and the right wheels (or tracks)")
      .real(MEMNAV_MEMBER(PoseEkfConfig, slip), "", Range().ge(1.0).le(10.0),
            "effective track width over track_width: how much slower a skid-steer base turns than its wheel "
            "speeds say; 1: a unicycle that does not slip. Calibrate it on your base: the wheels' turn rate "
            "(v_right - v_left) / track_width over the true one, on a slow circle")
      .real(MEMNAV_MEMBER(PoseEkfConfig, accel_std), "m/s^2", Range().gt(0.0).le(100.0),
            "random walk of the speed: its change per second, one sigma")
      .real(MEMNAV_MEMBER(PoseEkfConfig, alpha_std), "rad/s^2", Range().gt(0.0).le(100.0),
            "random walk of the turn rate: its change per second, one sigma")
      .real(MEMNAV_MEMBER(PoseEkfConfig, wheel_std), "m/s", Range().gt(0.0).le(10.0),
            "noise of one wheel's speed measurement, one sigma")
      .real(MEMNAV_MEMBER(PoseEkfConfig, gate), "", Range().gt(0.0).le(1e6),
            "a LIO pose whose squared Mahalanobis distance to the prediction exceeds this is refused (16.27: "
            "chi-square of 3 degrees of freedom at 0.999)");
  return table;
}

/// The filter's state: (x [m], y [m], theta [rad], v [m/s], omega [rad/s]) at `stamp` [s].
struct PoseEstimate {
  Eigen::Matrix<double, 5, 1> mean = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Identity();
  double stamp = 0.0;
  Pose2 pose() const { return Pose2{mean.head<2>(), mean[2]}; }
};

/// The state `dt` [s] on along the unicycle's arc at constant (v, omega) (unicycle_step),
/// and its Jacobian.
Eigen::Matrix<double, 5, 1> predict_state(const Eigen::Matrix<double, 5, 1>& x, double dt);
Eigen::Matrix<double, 5, 5> predict_jacobian(const Eigen::Matrix<double, 5, 1>& x, double dt);

class PoseEkf {
 public:
  /// Throws std::invalid_argument for a bad config.
  explicit PoseEkf(const PoseEkfConfig& config = PoseEkfConfig{});

  /// Starts at `pose` at rest, with the pose's covariance `pose_cov` (x, y, theta) and the
  /// velocity's `velocity_cov` (v, omega), at `stamp` [s].
  void reset(const Pose2& pose, const Eigen::Matrix3d& pose_cov, const Eigen::Matrix2d& velocity_cov, double stamp);
  /// Wheel speeds [m/s] measured at `stamp` [s].
  void update_wheels(double v_left, double v_right, double stamp);
  /// A LIO pose with its covariance at `stamp` [s]; false, and the state only predicted to
  /// `stamp`, when the gate refuses it.
  bool update_lio_pose(const Pose2& pose, const Eigen::Matrix3d& covariance, double stamp);
  /// The estimate predicted to `stamp` [s] (the control time), the filter unchanged.
  PoseEstimate at(double stamp) const;
  const PoseEstimate& estimate() const { return state_; }
  /// The squared Mahalanobis distance of the last LIO pose offered to the prediction.
  double last_lio_distance() const { return last_lio_distance_; }

 private:
  // Predicts the state to `stamp`; throws std::invalid_argument for a stamp that is not
  // finite or before the state's.
  void predict_to(double stamp);
  PoseEstimate predicted(double stamp) const;
  template <int M>
  void correct(const Eigen::Matrix<double, M, 5>& H, const Eigen::Matrix<double, M, 1>& innovation,
               const Eigen::Matrix<double, M, M>& noise);

  PoseEkfConfig config_;
  PoseEstimate state_;
  bool started_ = false;
  double last_lio_distance_ = 0.0;
};

}  // namespace memnav
