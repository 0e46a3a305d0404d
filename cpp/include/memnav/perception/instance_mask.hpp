#pragma once
// One instance mask from a segmenter (YOLO or the simulator): which camera, which class,
// how confident, and its pixels. The pixel centroid (the paper's (i_c, j_c)) and the
// bounding box are computed once here.

#include <Eigen/Core>

#include "memnav/core/types.hpp"

namespace memnav {

class InstanceMask {
 public:
  using Pixels = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  ///< rows = v, cols = u

  /// Throws std::invalid_argument for a negative camera index or a score outside [0, 1].
  InstanceMask(int camera, Pixels pixels, int class_id = 0, double score = 1.0);

  int camera() const { return camera_; }
  int class_id() const { return class_id_; }
  double score() const { return score_; }
  const Pixels& pixels() const { return pixels_; }
  int area() const { return area_; }              ///< pixels set
  Vec2 centroid() const { return centroid_; }     ///< (u, v) of the mean pixel centre [px]
  int width() const { return area_ > 0 ? u1_ - u0_ + 1 : 0; }  ///< bounding box [px]
  /// Whether the mask reaches the image's left or right edge (the person may go on beyond).
  bool touches_side() const { return area_ > 0 && (u0_ == 0 || u1_ == pixels_.cols() - 1); }
  /// Whether pixel (u, v) (continuous coordinates) is in the mask; false outside it.
  bool contains(const Vec2& uv) const {
    const int u = static_cast<int>(uv.x()), v = static_cast<int>(uv.y());
    return u >= u0_ && u <= u1_ && v >= v0_ && v <= v1_ && pixels_(v, u);
  }

 private:
  int camera_;
  Pixels pixels_;
  int class_id_;
  double score_;
  int area_ = 0;
  Vec2 centroid_ = Vec2::Zero();
  int u0_ = 0, v0_ = 0, u1_ = -1, v1_ = -1;  // bounding box, inclusive; empty when u1 < u0
};

}  // namespace memnav
