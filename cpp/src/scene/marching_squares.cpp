#include "memnav/scene/marching_squares.hpp"

#include <stdexcept>

#include "memnav/core/raster.hpp"

namespace memnav {

namespace {

// Square corners: bit 0 bottom-left, 1 bottom-right, 2 top-right, 3 top-left.
// Square edges: 0 bottom, 1 right, 2 top, 3 left.
enum Edge : std::int8_t { kB = 0, kR = 1, kT = 2, kL = 3, kNone = -1 };

// For each case, up to two directed segments (from edge, to edge) with the set corners on
// the left. Saddles 5 and 10 cut off the unset corners, which joins the diagonal.
constexpr std::int8_t kSegments[16][4] = {
    {kNone, kNone, kNone, kNone},  // 0
    {kB, kL, kNone, kNone},        // 1  bl
    {kR, kB, kNone, kNone},        // 2  br
    {kR, kL, kNone, kNone},        // 3  bl br
    {kT, kR, kNone, kNone},        // 4  tr
    {kB, kR, kT, kL},              // 5  bl tr (saddle)
    {kT, kB, kNone, kNone},        // 6  br tr
    {kT, kL, kNone, kNone},        // 7  bl br tr
    {kL, kT, kNone, kNone},        // 8  tl
    {kB, kT, kNone, kNone},        // 9  bl tl
    {kL, kB, kR, kT},              // 10 br tl (saddle)
    {kR, kT, kNone, kNone},        // 11 bl br tl
    {kL, kR, kNone, kNone},        // 12 tr tl
    {kB, kR, kNone, kNone},        // 13 bl tr tl
    {kL, kB, kNone, kNone},        // 14 br tr tl
    {kNone, kNone, kNone, kNone},  // 15
};

}  // namespace

std::vector<Contour> marching_squares(const std::uint8_t* mask, int width, int height) {
  if (width < 0 || height < 0) throw std::invalid_argument("marching_squares: negative size");
  std::vector<Contour> loops;
  if (width == 0 || height == 0) return loops;

  // Padded copy with a ring of unset cells, so every boundary closes inside the image.
  const int pw = width + 2;
  const int ph = height + 2;
  std::vector<std::uint8_t> padded(raster_size(pw, ph), 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      padded[raster_offset(x + 1, y + 1, pw)] = mask[raster_offset(x, y, width)] != 0;
    }
  }

  // Vertex ids: 2*(j*pw + i) for the horizontal edge (i,j)-(i+1,j), +1 for the vertical
  // edge (i,j)-(i,j+1), in padded sample coordinates.
  auto edge_id = [pw](int i, int j, int edge) {
    switch (edge) {
      case kB: return 2 * (j * pw + i);
      case kT: return 2 * ((j + 1) * pw + i);
      case kL: return 2 * (j * pw + i) + 1;
      default: return 2 * (j * pw + i + 1) + 1;  // kR
    }
  };
  // Per vertex id, the next vertex along its loop: -1 for none, and once traced.
  std::vector<int> next(2 * padded.size(), -1);
  auto next_of = [&next](int id) -> int& { return next[static_cast<std::size_t>(id)]; };
  std::vector<int> starts;
  for (int j = 0; j + 1 < ph; ++j) {
    const std::uint8_t* row0 = &padded[raster_offset(0, j, pw)];
    const std::uint8_t* row1 = row0 + pw;
    for (int i = 0; i + 1 < pw; ++i) {
      const int code = row0[i] | (row0[i + 1] << 1) | (row1[i + 1] << 2) | (row1[i] << 3);
      if (code == 0 || code == 15) continue;
      for (int s = 0; s < 4 && kSegments[code][s] != kNone; s += 2) {
        const int from = edge_id(i, j, kSegments[code][s]);
        next_of(from) = edge_id(i, j, kSegments[code][s + 1]);
        starts.push_back(from);
      }
    }
  }

  auto vertex = [pw](int id) {
    const int cell = id / 2;
    const double i = cell % pw;
    const double j = cell / pw;
    // Back to unpadded cell coordinates (padded sample (1, 1) is cell (0, 0)).
    return (id % 2 == 0) ? Vec2(i + 0.5 - 1.0, j - 1.0) : Vec2(i - 1.0, j + 0.5 - 1.0);
  };
  for (const int start : starts) {
    if (next_of(start) < 0) continue;  // already part of a loop
    Contour loop;
    int id = start;
    while (id >= 0 && next_of(id) >= 0) {
      loop.push_back(vertex(id));
      const int following = next_of(id);
      next_of(id) = -1;
      id = following;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double loop_length(const Contour& loop) {
  double length = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    length += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  }
  return length;
}

}  // namespace memnav
