#pragma once
// Fits of one 2-D cluster: a total-least-squares line and a geometric circle. The LiDAR
// branch compares their residuals to tell walls (lines) from people (small circles).

#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

struct LineFit {
  Vec2 centroid = Vec2::Zero();
  Vec2 direction = Vec2::UnitX();  ///< unit vector along the line
  double rms = 0.0;                ///< root-mean-square orthogonal distance [m]
  double length = 0.0;             ///< extent of the points along the line [m]
};

struct CircleFit {
  bool valid = false;     ///< false for fewer than 3 points or collinear points
  Vec2 center = Vec2::Zero();
  double radius = 0.0;    ///< [m]
  double rms = 0.0;       ///< root-mean-square of |p - c| - r [m]
};

/// Orthogonal (total) least squares: the principal axis of the points' covariance.
LineFit fit_line(const std::vector<Vec2>& points);

/// The circle minimising the geometric distances: an algebraic (Kasa) fit as the start,
/// then Gauss-Newton steps. An arc of a half circle, what a LiDAR sees of a person, is
/// enough; the algebraic fit alone shrinks the radius on such arcs.
CircleFit fit_circle(const std::vector<Vec2>& points, int iterations = 10);

/// The centre of a circle of known `radius` through the points (Gauss-Newton on the
/// distances from `start`): a person's position from the few points of an arc too short,
/// or too merged with a wall, for a free circle fit.
CircleFit fit_circle_of_radius(const std::vector<Vec2>& points, double radius, const Vec2& start,
                               int iterations = 10);

}  // namespace memnav
