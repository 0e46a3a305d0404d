#include "memnav/mapping/deskew.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace memnav {

namespace {

// V(theta) of the SE(2) exponential: the translation of a twist applied for unit time is
// V(theta) times its linear velocity, theta its rotation.
Eigen::Matrix2d twist_translation(double theta) {
  double a = 1.0, b = 0.0;  // sin(theta) / theta and (1 - cos(theta)) / theta
  if (std::abs(theta) > 1e-9) {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  } else {
    b = 0.5 * theta;
  }
  Eigen::Matrix2d v;
  v << a, -b, b, a;
  return v;
}

Eigen::Matrix2d rotation(double yaw) {
  Eigen::Matrix2d r;
  r << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return r;
}

// The sweep's motion from its start to its end as a twist in the start frame: the motion is
// the inverse of `start`, its rotation -start.yaw.
struct SweepTwist {
  explicit SweepTwist(const Pose2& start)
      : start(start),
        turn(-start.yaw),
        velocity(twist_translation(turn).inverse() * (rotation(-start.yaw) * (-start.position))) {}

  // The twist scaled by `fraction`, applied from the start pose.
  Pose2 at(double fraction) const {
    const Vec2 step = twist_translation(fraction * turn) * (fraction * velocity);
    return Pose2{start.position + rotation(start.yaw) * step, start.yaw + fraction * turn};
  }

  Pose2 start;
  double turn;
  Vec2 velocity;
};

}  // namespace

Pose2 sweep_pose(const Pose2& start, double fraction) { return SweepTwist(start).at(fraction); }

PointsXYZ deskew(const Eigen::Ref<const PointsXYZ>& points, const Eigen::Ref<const Eigen::VectorXd>& fraction,
                 const Pose2& start) {
  if (fraction.size() != points.rows()) {
    throw std::invalid_argument("deskew: " + std::to_string(fraction.size()) + " times for " +
                                std::to_string(points.rows()) + " points");
  }
  const SweepTwist twist(start);
  PointsXYZ out(points.rows(), 3);
  double last = -1.0;
  Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  Vec2 t = Vec2::Zero();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double f = fraction[i];
    if (!(f >= 0.0 && f <= 1.0)) {
      throw std::invalid_argument("deskew: point " + std::to_string(i) + " has sweep fraction " + std::to_string(f) +
                                  ", outside [0, 1]");
    }
    if (f != last) {  // the points of one bearing share their instant
      const Pose2 pose = twist.at(f);
      r = rotation(pose.yaw);
      t = pose.position;
      last = f;
    }
    out.row(i).head<2>() = (r * points.row(i).head<2>().transpose() + t).transpose();
    out(i, 2) = points(i, 2);
  }
  return out;
}

}  // namespace memnav
