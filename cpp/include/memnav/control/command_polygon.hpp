#pragma once
// The set of commands that satisfy every CBF row: the admissible box cut by the half-planes
// a u >= b, a convex polygon in (v, omega). Deciding whether it is empty is exact and takes
// well under a microsecond, where an interior-point or proximal QP solver needs hundreds
// of iterations to prove a small problem infeasible.

#include <vector>

#include "memnav/control/barrier.hpp"
#include "memnav/control/unicycle.hpp"

namespace memnav {

/// Vertices (v, omega) of box ∩ {u : a_i u >= b_i - tolerance}, counter-clockwise; empty
/// when no admissible command satisfies every row. `tolerance` [m/s] keeps a set that is
/// feasible up to rounding (a segment or a point) from being reported empty.
std::vector<Eigen::Vector2d> feasible_commands(const CommandBox& box, const std::vector<CbfRow>& rows,
                                               double tolerance = 1e-9);

}  // namespace memnav
