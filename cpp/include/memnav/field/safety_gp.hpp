#pragma once
// The per-scan Gaussian-process safety function of the circulation-embedded CBF
// (Keyumarsi et al., the paper's CE-CBF baseline): a GP regression of a safety value s(q)
// that is `obstacle` (-1) at the scan's returns and relaxes to the prior mean `prior` (1)
// away from them,
//
//   s(q) = prior + k(q, X) (K + sigma_y^2 I)^-1 (obstacle - prior) 1,
//   k(p, q) = sigma_f^2 exp(-|p - q|^2 / (2 l^2))   (squared exponential),
//
// with X the returns thinned greedily, in scan order, to points more than `min_spacing`
// apart. Only points are observed (all targets equal), so s is a smoothed occupancy, not a
// distance: it saturates at `prior` a few length scales from the nearest return, and its
// zero level lies about 1.3 l from an isolated return. It differs from the GPDF
// (gpdf.hpp): a squared-exponential kernel instead of the exponential one, the posterior
// mean itself instead of its log-transform, and a prior mean of 1 instead of 0.

#include <cstddef>
#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"

namespace memnav {

struct SafetyGpConfig {
  double length_scale = 0.14;
  double signal_std = 1.0;
  double noise_std = 1e-2;
  double min_spacing = 0.05;
  double prior = 1.0;
  double obstacle = -1.0;
  static const Settings<SafetyGpConfig>& settings();
  void validate() const;
};

inline const Settings<SafetyGpConfig>& SafetyGpConfig::settings() {
  static const auto table = Settings<SafetyGpConfig>("ce_cbf", "SafetyGpConfig", "gp_")
      .real(MEMNAV_MEMBER(SafetyGpConfig, length_scale), "m", Range().gt(0.0).le(10.0),
            "l of the squared-exponential kernel (CE-CBF code: 0.14)")
      .real(MEMNAV_MEMBER(SafetyGpConfig, signal_std), "", Range().gt(0.0).le(100.0),
            "sigma_f, the kernel's signal standard deviation (CE-CBF code: 1)")
      .real(MEMNAV_MEMBER(SafetyGpConfig, noise_std), "", Range().ge(0.0).le(10.0),
            "sigma_y, the observation noise standard deviation (CE-CBF code: 1e-2)")
      .real(MEMNAV_MEMBER(SafetyGpConfig, min_spacing), "m", Range().ge(0.0).le(1.0),
            "a return within this distance of a kept one is not used (CE-CBF code: 0.05)")
      .real(MEMNAV_MEMBER(SafetyGpConfig, prior), "", Range().ge(-100.0).le(100.0),
            "prior mean of the safety value: free space (CE-CBF code: 1)")
      .real(MEMNAV_MEMBER(SafetyGpConfig, obstacle), "", Range().ge(-100.0).le(100.0),
            "safety value observed at every return (CE-CBF code: -1)", "< ce_cbf.gp_prior");
  return table;
}

inline void SafetyGpConfig::validate() const {
  settings().check(*this);
  if (!(obstacle < prior)) settings().fail(&SafetyGpConfig::obstacle, *this);
}

/// The safety value and its gradient at one point.
struct SafetyValue {
  double value = 0.0;            ///< s(q)
  Vec2 gradient = Vec2::Zero();  ///< ds/dq [1/m]
};

class SafetyGp {
 public:
  /// No returns: s is the prior everywhere.
  explicit SafetyGp(const SafetyGpConfig& config = SafetyGpConfig{});
  /// Fits to `returns` [m, world], in scan order (the thinning keeps the first of close
  /// returns). Throws std::invalid_argument for non-finite points or a bad config.
  SafetyGp(const Eigen::Ref<const PointsXY>& returns, const SafetyGpConfig& config);

  SafetyValue evaluate(const Vec2& q) const;

  bool empty() const { return size() == 0; }
  std::size_t size() const { return static_cast<std::size_t>(weights_.size()); }
  /// The training points after thinning [m].
  const PointsXY& points() const { return points_; }
  /// (K + sigma_y^2 I)^-1 (obstacle - prior) 1.
  const Eigen::VectorXd& weights() const { return weights_; }
  const SafetyGpConfig& config() const { return config_; }

 private:
  SafetyGpConfig config_;
  PointsXY points_;
  Eigen::VectorXd weights_;
};

/// Indices of the returns kept by greedy thinning: in order, a point is kept when it lies
/// farther than `spacing` [m] from every point kept before it.
std::vector<Eigen::Index> thin_in_order(const Eigen::Ref<const PointsXY>& points, double spacing);

}  // namespace memnav
