#pragma once
// Exact Euclidean distance transform of a binary raster (Felzenszwalb and Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): two passes of the 1-D lower envelope
// of parabolas, O(cells) whatever the obstacle layout.

#include <cstdint>
#include <vector>

namespace memnav {

/// Squared distance, in cells, from every cell to the nearest cell with `source[i] != 0`;
/// `width` x `height`, row-major (row 0 first). With no source cell every entry is
/// +infinity.
std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& source, int width, int height);

}  // namespace memnav
