#pragma once
// Gaussian process distance field (paper Sec. II-B and III-D; Le Gentil et al.).
//
// The latent field o(q) = k(q, P) (K + sigma_o^2 I)^-1 1 with the exponential kernel
// k(p, q) = exp(-|p - q| / L) is 1 on the boundary points and decays away from them; its
// log inverse d(q) = -L ln o(q) + offset approximates the Euclidean distance to the set.
// Everything is float64, and d is evaluated as s - L ln sum_i w_i exp(-(r_i - s)/L) with a
// shift s close below r_min, so it stays finite kilometres away, where o(q) underflows.

#include <cstddef>

#include "memnav/core/settings.hpp"
#include "memnav/field/distance_field.hpp"

namespace memnav {

/// The most points one GPDF is fitted to: the scene's largest n_s. Its fit holds n^2
/// doubles (800 MB here) and costs n^3 / 3 flops; more is refused, not attempted.
constexpr Eigen::Index kGpdfMaxPoints = 10000;

struct GpdfConfig {
  double length_scale = 0.2;
  double noise = 1e-6;
  double offset = 0.0;
  double min_separation = 1e-9;
  static const Settings<GpdfConfig>& settings();
  /// Throws std::invalid_argument naming the first bad key, its value and the allowed range.
  void validate() const { settings().check(*this); }
};

inline const Settings<GpdfConfig>& GpdfConfig::settings() {
  static const auto table = Settings<GpdfConfig>("fields", "GpdfConfig")
      .real(MEMNAV_MEMBER(GpdfConfig, length_scale), "m", Range().gt(0.0).le(100.0), "GPDF kernel length scale L")
      .real(MEMNAV_MEMBER(GpdfConfig, noise), "", Range().ge(0.0).le(1.0),
            "GPDF sigma_o^2 on the kernel diagonal (kernel values are <= 1)")
      .real(MEMNAV_MEMBER(GpdfConfig, offset), "m", Range().ge(-100.0).le(100.0), "added to every GPDF distance")
      .real(MEMNAV_MEMBER(GpdfConfig, min_separation), "m", Range().ge(1e-15).le(0.1),
            "GPDF points closer than this are one point");
  return table;
}

/// How the fit went.
struct GpdfFitReport {
  std::size_t points_in = 0;     ///< points given
  std::size_t points_used = 0;   ///< after removing coincident points
  int attempts = 1;              ///< Cholesky factorisations tried
  double jitter = 0.0;           ///< extra diagonal needed beyond sigma_o^2 (0 when the first try worked)
};

/// Solves (K + noise I) w = 1 by Cholesky, reading K's lower triangle (K without the noise). If the
/// factorisation fails or its residual exceeds 1e-8, retries with an extra diagonal of
/// 1e-10, growing tenfold up to 1e-2 (then throws std::runtime_error); `report` gets the
/// attempts and the extra diagonal used.
Eigen::VectorXd solve_with_jitter(const Eigen::MatrixXd& kernel, double noise, GpdfFitReport& report);

class Gpdf final : public DistanceField {
 public:
  /// Fits the field to boundary points [m, world]. Throws std::invalid_argument for an
  /// empty or non-finite set, std::runtime_error if no jitter up to 1e-2 makes K positive
  /// definite.
  explicit Gpdf(const Eigen::Ref<const PointsXY>& points, const GpdfConfig& config = GpdfConfig{});

  FieldValue evaluate(const Vec2& q) const override;
  FieldValue first_order(const Vec2& q) const override;
  double distance(const Vec2& q) const override;
  void distance_gradient(const Eigen::Ref<const PointsXY>& queries, Eigen::VectorXd& distance,
                         PointsXY& gradient) const override;
  /// From the nearest training point p at r_min, assuming the boundary runs between
  /// neighbouring points: c = sqrt(r_min^2 - (gap / 2)^2) + offset, gap = largest_gap().
  /// The nearest point of a segment between two points lies within gap / 2 of one of them,
  /// so c never exceeds the distance to that polyline. Gradient (q - p) / c (within gap / 2
  /// of p, where c = offset, the direction from p). The Hessian is zero: c is a minimum over
  /// points, and the curvature of its pieces, 1 / c, is the sampling's, not the
  /// boundary's; along a wall the nearest point moves on and the normal stays.
  FieldValue clearance(const Vec2& q) const override;
  /// With D_i the distance from training point i to the segment, every r_i on it is at
  /// least D_i and every term's weight at most max(w_i, 0), so the latent mean there is at
  /// most sum max(w_i, 0) exp(-D_i / L): d >= -L ln of that + offset. Where the latent mean
  /// is not positive, d is r_min + offset >= min D_i + offset; the bound is the smaller.
  double distance_bound(const Vec2& a, const Vec2& b) const override;
  /// The largest distance from a training point to its nearest neighbour [m].
  double largest_gap() const { return largest_gap_; }
  /// The gradient's direction. At or next to a training point, where the terms that give
  /// the direction vanish, it falls back to the direction from the nearest other point.
  Vec2 normal(const Vec2& q) const override;

  const GpdfConfig& config() const { return config_; }
  const GpdfFitReport& report() const { return report_; }
  /// The training points after coincident ones were removed [m].
  PointsXY points() const;
  const Eigen::VectorXd& weights() const { return weights_; }
  std::size_t size() const { return static_cast<std::size_t>(weights_.size()); }

 private:
  struct Terms;  // per-point quantities of one query
  // The per-point terms at q; with `derivatives` also 1 / r_i, which only the gradient needs.
  void compute_terms(const Vec2& q, Terms& t, bool derivatives) const;
  FieldValue evaluate_at(const Vec2& q, bool with_hessian) const;
  static Terms& query_scratch();
  double log_sum_exp_shift(double qx, double qy, const Eigen::ArrayXd& r) const;

  GpdfConfig config_;
  GpdfFitReport report_;
  Eigen::ArrayXd px_, py_;  ///< training points, one array per coordinate for vectorised loops
  Eigen::VectorXd weights_;
  Vec2 box_min_, box_max_;  ///< bounding box of the points [m]
  bool box_shift_ = true;   ///< whether the box gives a safe log-sum-exp shift
  double largest_gap_ = 0.0;  ///< see largest_gap()
};

}  // namespace memnav
