#include "memnav/planning/distance_transform.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "memnav/core/raster.hpp"

namespace memnav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// In place 1-D transform of f (n samples, `stride` apart): out[q] = min_p (q - p)^2 + f[p].
// v holds the parabola apexes of the lower envelope, z the boundaries between them.
void transform_line(float* f, int n, std::size_t stride, std::vector<float>& line, std::vector<int>& v,
                    std::vector<float>& z) {
  line.resize(n);
  v.resize(n);
  z.resize(n + 1);
  for (int i = 0; i < n; ++i) line[i] = f[i * stride];
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (line[q] == kInf) continue;  // no parabola: inf + q^2 never wins
    while (k >= 0) {
      const int p = v[k];
      const float s = ((line[q] + float(q) * q) - (line[p] + float(p) * p)) / (2.0f * (q - p));
      if (s > z[k]) {
        ++k;
        v[k] = q;
        z[k] = s;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
    }
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // the line has no finite sample: it stays +inf
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const float d = float(q - v[j]);
    f[q * stride] = d * d + line[v[j]];
  }
}

}  // namespace

std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& source, int width, int height) {
  if (width < 0 || height < 0 || source.size() != raster_size(width, height)) {
    throw std::invalid_argument("squared_distance_transform: source has " + std::to_string(source.size()) +
                                " cells, expected width * height = " + std::to_string(std::max(width, 0) * std::max(height, 0)));
  }
  std::vector<float> d(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) d[i] = source[i] ? 0.0f : kInf;
  std::vector<float> line;
  std::vector<int> v;
  std::vector<float> z;
  const auto column_stride = static_cast<std::size_t>(width);
  for (int x = 0; x < width; ++x) transform_line(d.data() + x, height, column_stride, line, v, z);
  for (int y = 0; y < height; ++y) transform_line(d.data() + raster_offset(0, y, width), width, 1, line, v, z);
  return d;
}

}  // namespace memnav
