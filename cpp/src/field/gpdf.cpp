#include "memnav/field/gpdf.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "memnav/core/point_sets.hpp"

namespace memnav {

namespace {

// Below this distance to a training point [m] a term's direction u = (q - p) / r is not
// resolved; the term then contributes to the distance but not to the direction.
constexpr double kMinRange = 1e-9;
// Largest accepted |(K + sigma^2 I) w - 1| entry of a fit.
constexpr double kMaxResidual = 1e-8;

}  // namespace

namespace {

// Work matrices of the fit, kept per thread: allocating ~100 kB per fit and freeing it
// again makes glibc hand the pages back and fault them in anew, which costs more than the
// fit itself at n_s = 100.
struct FitScratch {
  Eigen::ArrayXd packed;
  Eigen::MatrixXd kernel;
  Eigen::MatrixXd factor;
};
thread_local FitScratch scratch;

// The largest distance from a point to its nearest neighbour, from the packed lower
// triangle of the distance matrix (column j holds r_jj = 0, then r_(j+1)j ... r_(n-1)j).
double largest_nearest_neighbour_distance(const Eigen::ArrayXd& packed, Eigen::Index n) {
  if (n < 2) return 0.0;
  Eigen::ArrayXd nearest = Eigen::ArrayXd::Constant(n, std::numeric_limits<double>::infinity());
  for (Eigen::Index j = 0, at = 0; j + 1 < n; at += n - j, ++j) {
    const auto below = packed.segment(at + 1, n - j - 1);
    nearest[j] = std::min(nearest[j], below.minCoeff());
    nearest.tail(n - j - 1) = nearest.tail(n - j - 1).min(below);
  }
  return nearest.maxCoeff();
}

}  // namespace

Eigen::VectorXd solve_with_jitter(const Eigen::MatrixXd& kernel, double noise, GpdfFitReport& report) {
  const Eigen::Index n = kernel.rows();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd& factor = scratch.factor;
  double extra = 0.0;
  for (report.attempts = 1;; ++report.attempts) {
    factor.resize(n, n);
    factor.triangularView<Eigen::Lower>() = kernel;
    factor.diagonal().array() += noise + extra;
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(factor);  // in place
    if (llt.info() == Eigen::Success) {
      Eigen::VectorXd w = llt.solve(ones);
      // A factorisation that succeeds on a numerically singular K returns huge weights
      // that no longer solve the system; the residual tells.
      const double residual =
          (kernel.selfadjointView<Eigen::Lower>() * w + (noise + extra) * w - ones).lpNorm<Eigen::Infinity>();
      if (w.allFinite() && residual <= kMaxResidual) {
        report.jitter = extra;
        return w;
      }
    }
    // Near-duplicate points make K singular in floating point: add a growing diagonal.
    extra = extra == 0.0 ? 1e-10 : extra * 10.0;
    if (extra > 1e-2) throw std::runtime_error("Gpdf: kernel matrix is not positive definite even with jitter 1e-2");
  }
}

struct Gpdf::Terms {
  Eigen::ArrayXd dx, dy, r, a, inv_r;
  double shift = 0.0;  // log-sum-exp shift, <= r_min
  double sum = 0.0;    // sum of a: the latent mean over exp(-shift / L)
};

double Gpdf::log_sum_exp_shift(double qx, double qy, const Eigen::ArrayXd& r) const {
  // The distance to the points' bounding box is a lower bound on r_min, so no exp
  // overflows, and it is at most the box diagonal below r_min (checked in the
  // constructor), so the nearest term cannot underflow. It costs no pass over the points;
  // for sets too large for that bound, r_min itself.
  if (!box_shift_) return r.minCoeff();
  return std::hypot(std::max({box_min_.x() - qx, 0.0, qx - box_max_.x()}),
                    std::max({box_min_.y() - qy, 0.0, qy - box_max_.y()}));
}

// One set of per-point arrays per thread, reused by every single-point query.
Gpdf::Terms& Gpdf::query_scratch() {
  thread_local Terms terms;
  return terms;
}

Gpdf::Gpdf(const Eigen::Ref<const PointsXY>& points, const GpdfConfig& config) : config_(config) {
  config_.validate();
  if (points.rows() == 0) throw std::invalid_argument("Gpdf: no points to fit");
  if (!points.allFinite()) throw std::invalid_argument("Gpdf: points contain NaN or Inf");
  if (points.cwiseAbs().maxCoeff() > kMaxCoordinate) {
    throw std::invalid_argument("Gpdf: a point lies " + std::to_string(points.cwiseAbs().maxCoeff()) +
                                " m from the origin in x or y, beyond the 1e8 m any map frame reaches");
  }
  if (points.rows() > kGpdfMaxPoints) {
    throw std::invalid_argument("Gpdf: " + std::to_string(points.rows()) + " points, more than the " +
                                std::to_string(kGpdfMaxPoints) +
                                " a fit takes (it holds n^2 doubles and costs n^3 / 3 flops); resample them first, "
                                "as the scene does to scene.n_s");
  }
  const PointsXY unique = remove_coincident(points, config_.min_separation);
  report_.points_in = static_cast<std::size_t>(points.rows());
  report_.points_used = static_cast<std::size_t>(unique.rows());
  px_ = unique.col(0).array();
  py_ = unique.col(1).array();
  const Eigen::Index n = unique.rows();
  box_min_ = Vec2(px_.minCoeff(), py_.minCoeff());
  box_max_ = Vec2(px_.maxCoeff(), py_.maxCoeff());
  // Queries shift the log-sum-exp by the distance to this box, which lies at most the box
  // diagonal below r_min; that is safe while exp(-diagonal / L) stays far from underflow.
  box_shift_ = (box_max_ - box_min_).norm() <= 600.0 * config_.length_scale;

  // Lower triangle of K. Distances go into one packed array first so that the exp, the
  // costly part, runs over a single long vector rather than ever shorter column tails.
  const double inv_l = 1.0 / config_.length_scale;
  Eigen::ArrayXd& packed = scratch.packed;
  packed.resize(n * (n + 1) / 2);
  for (Eigen::Index j = 0, at = 0; j < n; at += n - j, ++j) {
    const Eigen::Index m = n - j;
    packed.segment(at, m) = ((px_.tail(m) - px_[j]).square() + (py_.tail(m) - py_[j]).square()).sqrt();
  }
  largest_gap_ = largest_nearest_neighbour_distance(packed, n);
  packed = (-inv_l * packed).exp();
  Eigen::MatrixXd& kernel = scratch.kernel;
  kernel.resize(n, n);
  for (Eigen::Index j = 0, at = 0; j < n; at += n - j, ++j) kernel.col(j).tail(n - j) = packed.segment(at, n - j).matrix();
  weights_ = solve_with_jitter(kernel, config_.noise, report_);
}

PointsXY Gpdf::points() const {
  PointsXY out(px_.size(), 2);
  out.col(0) = px_.matrix();
  out.col(1) = py_.matrix();
  return out;
}

void Gpdf::compute_terms(const Vec2& q, Terms& t, bool derivatives) const {
  const double inv_l = 1.0 / config_.length_scale;
  t.dx = q.x() - px_;
  t.dy = q.y() - py_;
  t.r = (t.dx.square() + t.dy.square()).sqrt();
  t.shift = log_sum_exp_shift(q.x(), q.y(), t.r);
  t.a = weights_.array() * (inv_l * (t.shift - t.r)).exp();
  t.sum = t.a.sum();
  if (derivatives) t.inv_r = (t.r > kMinRange).select(t.r.inverse(), 0.0);
}

double Gpdf::distance(const Vec2& q) const {
  Terms& t = query_scratch();
  compute_terms(q, t, /*derivatives=*/false);
  // Negative weights can make the latent mean non-positive far from a set that has
  // interior points; the nearest-point distance is then the only sound answer.
  if (!(t.sum > 0.0)) return t.r.minCoeff() + config_.offset;
  return t.shift - config_.length_scale * std::log(t.sum) + config_.offset;
}

FieldValue Gpdf::clearance(const Vec2& q) const {
  Eigen::Index nearest = 0;
  const double r2_min = ((q.x() - px_).square() + (q.y() - py_).square()).minCoeff(&nearest);
  const Vec2 from(q.x() - px_[nearest], q.y() - py_[nearest]);
  const double half_gap = 0.5 * largest_gap_;
  const double c = std::sqrt(std::max(r2_min - half_gap * half_gap, 0.0));
  FieldValue v;
  v.distance = c + config_.offset;
  if (c > kMinRange) {
    v.gradient = from / c;
  } else {
    const double r = std::sqrt(r2_min);
    v.gradient = r > kMinRange ? Vec2(from / r) : Vec2::UnitX();
  }
  return v;
}

double Gpdf::distance_bound(const Vec2& a, const Vec2& b) const {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const Eigen::ArrayXd t = length2 > 0.0
      ? Eigen::ArrayXd((((px_ - a.x()) * ab.x() + (py_ - a.y()) * ab.y()) / length2).max(0.0).min(1.0))
      : Eigen::ArrayXd::Zero(px_.size());
  const Eigen::ArrayXd reach = ((px_ - a.x() - t * ab.x()).square() + (py_ - a.y() - t * ab.y()).square()).sqrt();
  const double nearest = reach.minCoeff();
  // Shifted by the nearest reach, as in a query, so that no term underflows.
  const double sum = (weights_.array().max(0.0) * ((nearest - reach) / config_.length_scale).exp()).sum();
  const double from_terms = sum > 0.0 ? nearest - config_.length_scale * std::log(sum)
                                      : std::numeric_limits<double>::infinity();
  return std::min(from_terms, nearest) + config_.offset;
}

FieldValue Gpdf::evaluate(const Vec2& q) const { return evaluate_at(q, true); }

FieldValue Gpdf::first_order(const Vec2& q) const { return evaluate_at(q, false); }

FieldValue Gpdf::evaluate_at(const Vec2& q, bool with_hessian) const {
  Terms& t = query_scratch();
  compute_terms(q, t, /*derivatives=*/true);
  FieldValue v;
  if (!(t.sum > 0.0)) {
    Eigen::Index nearest = 0;
    const double r_min = t.r.minCoeff(&nearest);
    const double inv = t.inv_r[nearest];
    const Vec2 u(t.dx[nearest] * inv, t.dy[nearest] * inv);
    v.distance = r_min + config_.offset;
    v.gradient = u;
    if (with_hessian) v.hessian = (Eigen::Matrix2d::Identity() - u * u.transpose()) * inv;
    return v;
  }
  const double l = config_.length_scale;
  const double inv_s = 1.0 / t.sum;
  v.distance = t.shift - l * std::log(t.sum) + config_.offset;
  // grad d = sum a_i u_i / S, with u_i = (q - p_i) / r_i; the per-point expressions are
  // reduced as they are formed, into no array of their own (the rollouts' hot path).
  v.gradient = Vec2((t.a * (t.dx * t.inv_r)).sum(), (t.a * (t.dy * t.inv_r)).sum()) * inv_s;
  if (!with_hessian) return v;
  // H = M / S + g g^T / L, M = sum a_i [(-1/L - 1/r_i) u_i u_i^T + I / r_i]
  const auto ux = t.dx * t.inv_r;
  const auto uy = t.dy * t.inv_r;
  const auto c = t.a * (-1.0 / l - t.inv_r);
  const double mxx = (c * ux.square()).sum() + (t.a * t.inv_r).sum();
  const double myy = (c * uy.square()).sum() + (t.a * t.inv_r).sum();
  const double mxy = (c * ux * uy).sum();
  v.hessian << mxx, mxy, mxy, myy;
  v.hessian = v.hessian * inv_s + v.gradient * v.gradient.transpose() / l;
  return v;
}

void Gpdf::distance_gradient(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance,
                             PointsXY& gradient) const {
  const Eigen::Index m = queries.rows();
  distance.resize(m);
  gradient.resize(m, 2);
  const double l = config_.length_scale;
  const double inv_l = 1.0 / l;
  Eigen::ArrayXd r(px_.size()), a(px_.size());
  for (Eigen::Index k = 0; k < m; ++k) {
    const double qx = queries(k, 0);
    const double qy = queries(k, 1);
    // The controller's hot path: a few fused passes, each vectorised by Eigen.
    r = ((qx - px_).square() + (qy - py_).square()).sqrt();
    const double shift = log_sum_exp_shift(qx, qy, r);
    a = weights_.array() * (inv_l * (shift - r)).exp();
    const double sum = a.sum();
    if (!(sum > 0.0)) {
      Eigen::Index nearest = 0;
      const double r_min = r.minCoeff(&nearest);
      distance[k] = r_min + config_.offset;
      const double inv = r_min > kMinRange ? 1.0 / r_min : 0.0;
      gradient.row(k) << (qx - px_[nearest]) * inv, (qy - py_[nearest]) * inv;
      continue;
    }
    // a_i (q - p_i) / r_i; at a training point q - p_i is exactly 0, so clamping r only
    // avoids 0 / 0.
    a /= r.max(kMinRange);
    distance[k] = shift - l * std::log(sum) + config_.offset;
    gradient.row(k) << (a * (qx - px_)).sum() / sum, (a * (qy - py_)).sum() / sum;
  }
}

Vec2 Gpdf::normal(const Vec2& q) const {
  const Vec2 g = first_order(q).gradient;
  const double norm = g.norm();
  if (norm > 1e-12) return g / norm;
  // The query sits on a training point (or where the directions cancel exactly): take the
  // direction from the nearest point that is not at the query.
  Terms& t = query_scratch();
  compute_terms(q, t, /*derivatives=*/false);
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < t.r.size(); ++i) {
    if (t.r[i] > kMinRange && (best < 0 || t.r[i] < t.r[best])) best = i;
  }
  if (best < 0) return Vec2::UnitX();  // a single training point, queried at the point itself
  return Vec2(t.dx[best], t.dy[best]) / t.r[best];
}

}  // namespace memnav
