#include "memnav/field/circle_field.hpp"

#include <algorithm>
#include <stdexcept>

namespace memnav {

namespace {
// Closer to the centre than this [m], the direction is taken as +x and the Hessian's
// 1 / |q - c| is capped.
constexpr double kMinRange = 1e-9;
}  // namespace

CircleField::CircleField(const Vec2& center, double radius) : center_(center), radius_(radius) {
  if (!center.allFinite()) throw std::invalid_argument("CircleField: centre is not finite");
  if (!(radius >= 0.0) || !std::isfinite(radius)) throw std::invalid_argument("CircleField: radius must be finite and >= 0");
}

double CircleField::distance(const Vec2& q) const { return (q - center_).norm() - radius_; }

double CircleField::distance_bound(const Vec2& a, const Vec2& b) const {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((center_ - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return distance(a + t * ab);
}

Vec2 CircleField::normal(const Vec2& q) const {
  const Vec2 d = q - center_;
  const double r = d.norm();
  return r > kMinRange ? Vec2(d / r) : Vec2(Vec2::UnitX());
}

FieldValue CircleField::evaluate(const Vec2& q) const {
  const Vec2 d = q - center_;
  const double r = d.norm();
  const Vec2 u = normal(q);
  FieldValue v;
  v.distance = r - radius_;
  v.gradient = u;
  v.hessian = (Eigen::Matrix2d::Identity() - u * u.transpose()) / std::max(r, kMinRange);
  return v;
}

void CircleField::distance_gradient(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance,
                                    PointsXY& gradient) const {
  distance.resize(queries.rows());
  gradient.resize(queries.rows(), 2);
  for (Eigen::Index k = 0; k < queries.rows(); ++k) {
    const Vec2 q = queries.row(k).transpose();
    distance[k] = (q - center_).norm() - radius_;
    gradient.row(k) = normal(q).transpose();
  }
}

}  // namespace memnav
