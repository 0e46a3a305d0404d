#pragma once
// Boundary contours of a binary mask by marching squares (Maple 2003).

#include <cstdint>
#include <vector>

#include "memnav/core/types.hpp"

namespace memnav {

using Contour = std::vector<Vec2>;

/// Closed boundary loops of the non-zero cells of a row-major `width` x `height` mask.
///
/// Coordinates are in cell units with cell (i, j) centred at (i, j); every vertex is the
/// midpoint between the centre of a set cell and that of an unset neighbour, so the loops
/// run along the cell edges' midpoints and interior cells give no vertex. Cells outside
/// the image count as unset. A loop keeps the set cells on its left: outer boundaries run
/// counter-clockwise, holes clockwise. Diagonal contacts are joined (8-connectivity, as
/// in the clustering). The first vertex of each loop is not repeated at its end.
std::vector<Contour> marching_squares(const std::uint8_t* mask, int width, int height);

/// Perimeter of a closed loop, in the loop's units.
double loop_length(const Contour& loop);

}  // namespace memnav
