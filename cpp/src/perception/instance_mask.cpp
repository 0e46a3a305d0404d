#include "memnav/perception/instance_mask.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace memnav {

InstanceMask::InstanceMask(int camera, Pixels pixels, int class_id, double score)
    : camera_(camera), pixels_(std::move(pixels)), class_id_(class_id), score_(score) {
  if (camera < 0) throw std::invalid_argument("mask camera index must be >= 0, got " + std::to_string(camera));
  if (!(score >= 0.0 && score <= 1.0)) throw std::invalid_argument("mask score must be in [0, 1]");
  double su = 0.0, sv = 0.0;
  u0_ = static_cast<int>(pixels_.cols());
  v0_ = static_cast<int>(pixels_.rows());
  for (Eigen::Index v = 0; v < pixels_.rows(); ++v) {
    const bool* row = pixels_.data() + v * pixels_.cols();
    for (Eigen::Index u = 0; u < pixels_.cols(); ++u) {
      if (!row[u]) continue;
      ++area_;
      su += static_cast<double>(u) + 0.5;
      sv += static_cast<double>(v) + 0.5;
      u0_ = std::min(u0_, static_cast<int>(u));
      u1_ = std::max(u1_, static_cast<int>(u));
      v0_ = std::min(v0_, static_cast<int>(v));
      v1_ = std::max(v1_, static_cast<int>(v));
    }
  }
  if (area_ > 0) centroid_ = Vec2(su / area_, sv / area_);
}

}  // namespace memnav
