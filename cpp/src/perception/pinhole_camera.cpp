#include "memnav/perception/pinhole_camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace memnav {

PinholeCamera::PinholeCamera(const Eigen::Matrix3d& K, int width, int height, const Eigen::Matrix4d& camera_to_sensor)
    : K_(K), width_(width), height_(height), camera_to_sensor_(camera_to_sensor) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("camera image size must be positive, got " + std::to_string(width) + " x " +
                                std::to_string(height));
  if (!K.allFinite() || !(K(0, 0) > 0.0) || !(K(1, 1) > 0.0) || K(1, 0) != 0.0 || K(2, 0) != 0.0 ||
      K(2, 1) != 0.0 || K(2, 2) != 1.0)
    throw std::invalid_argument("camera K must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0");
  const Eigen::Matrix3d Rc = camera_to_sensor.topLeftCorner<3, 3>();
  if (!camera_to_sensor.allFinite() || (Rc.transpose() * Rc - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      Rc.determinant() < 0.0 || camera_to_sensor.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw std::invalid_argument("camera_to_sensor must be a rigid 4 x 4 transform (rotation and translation)");
  sensor_to_camera_R_ = Rc.transpose();
  sensor_to_camera_t_ = -sensor_to_camera_R_ * camera_to_sensor.topRightCorner<3, 1>();
}

std::optional<Vec2> PinholeCamera::pixel(double x, double y, double z) const {
  if (!(z > kNearClip)) return std::nullopt;
  const double inv_z = 1.0 / z;
  const double u = (K_(0, 0) * x + K_(0, 1) * y) * inv_z + K_(0, 2);
  if (!(u >= 0.0 && u < width_)) return std::nullopt;
  const double v = K_(1, 1) * y * inv_z + K_(1, 2);
  if (!(v >= 0.0 && v < height_)) return std::nullopt;
  return Vec2(u, v);
}

std::optional<Vec2> PinholeCamera::project(const Vec3& point_sensor) const {
  const Vec3 q = sensor_to_camera_R_ * point_sensor + sensor_to_camera_t_;
  return pixel(q.x(), q.y(), q.z());
}

void PinholeCamera::project(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3>>& points_sensor,
                            Eigen::Matrix<double, Eigen::Dynamic, 2>& uv, std::vector<std::uint8_t>& inside) const {
  const Eigen::Index n = points_sensor.rows();
  const Eigen::VectorXd x = (points_sensor * sensor_to_camera_R_.row(0).transpose()).array() + sensor_to_camera_t_.x();
  const Eigen::VectorXd y = (points_sensor * sensor_to_camera_R_.row(1).transpose()).array() + sensor_to_camera_t_.y();
  const Eigen::VectorXd z = (points_sensor * sensor_to_camera_R_.row(2).transpose()).array() + sensor_to_camera_t_.z();
  uv.resize(n, 2);
  inside.assign(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto p = pixel(x(i), y(i), z(i));
    if (!p) continue;
    uv.row(i) = p->transpose();
    inside[static_cast<std::size_t>(i)] = 1;
  }
}

}  // namespace memnav
