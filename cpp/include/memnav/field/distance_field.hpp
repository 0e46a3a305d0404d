#pragma once
// The interface the controller sees obstacles through: a distance and its derivatives.

#include <Eigen/Core>
#include <limits>

#include "memnav/core/types.hpp"

namespace memnav {

/// Distance [m], gradient [1] and Hessian [1/m] at one query point.
struct FieldValue {
  double distance = 0.0;
  Vec2 gradient = Vec2::Zero();
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
};

/// A differentiable distance field over the world xy plane (metres).
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  /// Distance, gradient and Hessian together (cheaper than three calls).
  virtual FieldValue evaluate(const Vec2& q) const = 0;
  /// evaluate()'s distance and gradient, bit for bit, without the Hessian (left zero): for
  /// the callers that need only those, at less cost.
  virtual FieldValue first_order(const Vec2& q) const {
    FieldValue v = evaluate(q);
    v.hessian.setZero();
    return v;
  }
  virtual double distance(const Vec2& q) const = 0;
  /// The clearance: a lower bound on the Euclidean distance [m] from q to the obstacle the
  /// field stands for, with its gradient and Hessian. A field whose distance is exact
  /// returns evaluate(); the GPDF, whose distance underestimates by a shape-dependent
  /// amount, bounds it from its nearest point.
  virtual FieldValue clearance(const Vec2& q) const { return evaluate(q); }
  /// A lower bound on distance() at every point of the segment from a to b [m], at the cost
  /// of about one distance() call: a caller that needs to know whether the segment comes
  /// within some distance skips the samples of every piece whose bound is above it. A field
  /// that knows no bound returns -inf.
  virtual double distance_bound(const Vec2& a, const Vec2& b) const {
    (void)a, (void)b;
    return -std::numeric_limits<double>::infinity();
  }
  /// Distance and gradient for each row of `queries`.
  virtual void distance_gradient(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance,
                                 PointsXY& gradient) const = 0;

  /// evaluate() for each row of `queries`; `hessian` row k holds H(q_k) row-major
  /// (xx, xy, yx, yy).
  void evaluate_batch(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance, PointsXY& gradient,
                      Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& hessian) const {
    distance.resize(queries.rows());
    gradient.resize(queries.rows(), 2);
    hessian.resize(queries.rows(), 4);
    for (Eigen::Index k = 0; k < queries.rows(); ++k) {
      const FieldValue v = evaluate(queries.row(k).transpose());
      distance[k] = v.distance;
      gradient.row(k) = v.gradient.transpose();
      hessian.row(k) << v.hessian(0, 0), v.hessian(0, 1), v.hessian(1, 0), v.hessian(1, 1);
    }
  }

  Vec2 gradient(const Vec2& q) const { return first_order(q).gradient; }
  Eigen::Matrix2d hessian(const Vec2& q) const { return evaluate(q).hessian; }
  /// Unit vector along the gradient (away from the obstacle).
  virtual Vec2 normal(const Vec2& q) const = 0;
};

}  // namespace memnav
