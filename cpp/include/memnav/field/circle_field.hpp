#pragma once
// Distance to a disc, for people and other small dynamic obstacles (paper Sec. III-D):
// d(q) = |q - c| - r.

#include "memnav/field/distance_field.hpp"

namespace memnav {

class CircleField final : public DistanceField {
 public:
  /// `center` [m, world], `radius` [m] >= 0. Throws std::invalid_argument otherwise.
  CircleField(const Vec2& center, double radius);

  FieldValue evaluate(const Vec2& q) const override;
  double distance(const Vec2& q) const override;
  /// Exact: the centre's distance to the segment, less the radius.
  double distance_bound(const Vec2& a, const Vec2& b) const override;
  void distance_gradient(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance,
                         PointsXY& gradient) const override;
  /// At the centre itself, where no direction exists, +x.
  Vec2 normal(const Vec2& q) const override;

  const Vec2& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  Vec2 center_;
  double radius_;
};

}  // namespace memnav
