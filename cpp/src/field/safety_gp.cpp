#include "memnav/field/safety_gp.hpp"

#include <cmath>
#include <stdexcept>

#include "memnav/field/gpdf.hpp"

namespace memnav {

std::vector<Eigen::Index> thin_in_order(const Eigen::Ref<const PointsXY>& points, double spacing) {
  std::vector<Eigen::Index> kept;
  const double spacing2 = spacing * spacing;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    bool far = true;
    for (const Eigen::Index j : kept) {
      if ((points.row(i) - points.row(j)).squaredNorm() <= spacing2) {
        far = false;
        break;
      }
    }
    if (far) kept.push_back(i);
  }
  return kept;
}

SafetyGp::SafetyGp(const SafetyGpConfig& config) : config_(config) { config_.validate(); }

SafetyGp::SafetyGp(const Eigen::Ref<const PointsXY>& returns, const SafetyGpConfig& config) : config_(config) {
  config_.validate();
  if (!returns.allFinite()) throw std::invalid_argument("SafetyGp: returns must be finite");
  const std::vector<Eigen::Index> kept = thin_in_order(returns, config_.min_spacing);
  const auto n = static_cast<Eigen::Index>(kept.size());
  points_.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) points_.row(i) = returns.row(kept[static_cast<std::size_t>(i)]);
  if (n == 0) return;

  const double inv_2l2 = 0.5 / (config_.length_scale * config_.length_scale);
  const double sf2 = config_.signal_std * config_.signal_std;
  Eigen::MatrixXd kernel(n, n);  // lower triangle read by the solve
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      kernel(i, j) = sf2 * std::exp(-(points_.row(i) - points_.row(j)).squaredNorm() * inv_2l2);
    }
  }
  // Every target is the same, so one solve against the ones vector gives the weights.
  GpdfFitReport report;
  weights_ = (config_.obstacle - config_.prior) *
             solve_with_jitter(kernel, config_.noise_std * config_.noise_std, report);
}

SafetyValue SafetyGp::evaluate(const Vec2& q) const {
  SafetyValue out;
  out.value = config_.prior;
  if (empty()) return out;
  const double inv_l2 = 1.0 / (config_.length_scale * config_.length_scale);
  const double sf2 = config_.signal_std * config_.signal_std;
  for (Eigen::Index i = 0; i < points_.rows(); ++i) {
    const Vec2 to_point = points_.row(i).transpose() - q;
    const double wk = weights_[i] * sf2 * std::exp(-0.5 * to_point.squaredNorm() * inv_l2);
    out.value += wk;
    out.gradient += wk * inv_l2 * to_point;  // d/dq exp(-|p - q|^2 / 2l^2) = k (p - q) / l^2
  }
  return out;
}

}  // namespace memnav
