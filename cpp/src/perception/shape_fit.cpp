#include "memnav/perception/shape_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace memnav {

namespace {
// Root-mean-square of |p - center| - radius over the points [m].
double rms_off_circle(const std::vector<Vec2>& points, const Vec2& center, double radius) {
  double sq = 0.0;
  for (const Vec2& p : points) {
    const double d = (p - center).norm() - radius;
    sq += d * d;
  }
  return std::sqrt(sq / static_cast<double>(points.size()));
}
}  // namespace

LineFit fit_line(const std::vector<Vec2>& points) {
  LineFit out;
  if (points.empty()) return out;
  for (const Vec2& p : points) out.centroid += p;
  out.centroid /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec2& p : points) {
    const Vec2 d = p - out.centroid;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);  // eigenvalues ascending
  out.direction = eig.eigenvectors().col(1);
  out.rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec2& p : points) {
    const double s = (p - out.centroid).dot(out.direction);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  out.length = hi - lo;
  return out;
}

CircleFit fit_circle(const std::vector<Vec2>& points, int iterations) {
  CircleFit out;
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < 3) return out;
  // Kasa: x^2 + y^2 = 2 a x + 2 b y + c, linear in (a, b, c); centred for conditioning.
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : points) mean += p;
  mean /= static_cast<double>(n);
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 d = points[static_cast<std::size_t>(i)] - mean;
    A.row(i) << 2.0 * d.x(), 2.0 * d.y(), 1.0;
    rhs(i) = d.squaredNorm();
  }
  const Eigen::Matrix3d normal = A.transpose() * A;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  if (ldlt.info() != Eigen::Success || std::abs(ldlt.vectorD().minCoeff()) < 1e-12 * normal.trace()) return out;
  const Eigen::Vector3d sol = ldlt.solve(A.transpose() * rhs);
  Vec2 c = sol.head<2>();
  double r2 = sol(2) + c.squaredNorm();
  if (!(r2 > 0.0) || !std::isfinite(r2)) return out;
  double r = std::sqrt(r2);
  // Gauss-Newton on e_i = |p_i - c| - r over (cx, cy, r).
  Eigen::MatrixXd J(n, 3);
  Eigen::VectorXd e(n);
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec2 d = (points[static_cast<std::size_t>(i)] - mean) - c;
      const double dist = std::max(d.norm(), 1e-12);
      e(i) = dist - r;
      J.row(i) << -d.x() / dist, -d.y() / dist, -1.0;
    }
    const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * e);
    if (!step.allFinite()) break;
    c += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-9) break;
  }
  if (!(r > 0.0) || !std::isfinite(r)) return out;
  out.valid = true;
  out.center = c + mean;
  out.radius = r;
  out.rms = rms_off_circle(points, out.center, r);
  return out;
}

CircleFit fit_circle_of_radius(const std::vector<Vec2>& points, double radius, const Vec2& start, int iterations) {
  CircleFit out;
  if (points.empty()) return out;
  Vec2 c = start;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    Vec2 Jte = Vec2::Zero();
    for (const Vec2& p : points) {
      const Vec2 d = c - p;
      const double dist = std::max(d.norm(), 1e-12);
      const Vec2 j = d / dist;  // d(|c - p| - r)/dc
      JtJ += j * j.transpose();
      Jte += j * (dist - radius);
    }
    const Vec2 step = JtJ.ldlt().solve(-Jte);
    if (!step.allFinite()) break;
    c += step;
    if (step.norm() < 1e-9) break;
  }
  out.valid = c.allFinite();
  out.center = c;
  out.radius = radius;
  out.rms = rms_off_circle(points, c, radius);
  return out;
}

}  // namespace memnav
