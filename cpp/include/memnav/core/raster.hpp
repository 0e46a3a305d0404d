#pragma once
// Row-major rasters (images, grids, windows) kept in flat buffers: the cell (x, y) of a
// raster `width` cells wide sits at y * width + x. Cell coordinates are int, as the grid
// code computes them (they can be negative before they are clipped); these two helpers
// are where a size, or a cell known to lie in the raster, becomes a std::size_t.

#include <cstddef>

namespace memnav {

/// Cells of a `width` x `height` raster (neither negative).
inline std::size_t raster_size(int width, int height) { return static_cast<std::size_t>(width) * height; }

/// Offset of the cell (x, y), 0 <= x < width and y >= 0, in a raster `width` cells wide.
inline std::size_t raster_offset(int x, int y, int width) { return static_cast<std::size_t>(y) * width + x; }

}  // namespace memnav
