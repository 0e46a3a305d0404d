#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "memnav/planning/distance_transform.hpp"

namespace memnav {
namespace {

// Brute force: the minimum over all sources of the squared centre distance.
std::vector<float> brute_force(const std::vector<std::uint8_t>& source, int w, int h) {
  std::vector<float> out(source.size(), std::numeric_limits<float>::infinity());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int sy = 0; sy < h; ++sy) {
        for (int sx = 0; sx < w; ++sx) {
          if (!source[sy * w + sx]) continue;
          const float d = float((x - sx) * (x - sx) + (y - sy) * (y - sy));
          out[y * w + x] = std::min(out[y * w + x], d);
        }
      }
    }
  }
  return out;
}

TEST(DistanceTransform, MatchesBruteForceOnRandomRasters) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 23), h = 1 + static_cast<int>(rng() % 19);
    const double density = std::uniform_real_distribution<double>(0.0, 0.3)(rng);
    std::vector<std::uint8_t> source(w * h);
    for (auto& s : source) s = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < density;
    const auto expected = brute_force(source, w, h);
    const auto got = squared_distance_transform(source, w, h);
    for (int i = 0; i < w * h; ++i) {
      if (std::isinf(expected[i])) {
        EXPECT_TRUE(std::isinf(got[i])) << "trial " << trial << " cell " << i;
      } else {
        EXPECT_FLOAT_EQ(got[i], expected[i]) << "trial " << trial << " cell " << i << " (" << w << "x" << h << ")";
      }
    }
  }
}

TEST(DistanceTransform, SingleSourceGivesSquaredEuclideanDistance) {
  const int w = 50, h = 40;
  std::vector<std::uint8_t> source(w * h, 0);
  source[10 * w + 30] = 1;
  const auto d = squared_distance_transform(source, w, h);
  EXPECT_FLOAT_EQ(d[10 * w + 30], 0.0f);
  EXPECT_FLOAT_EQ(d[(10 + 3) * w + (30 + 4)], 25.0f);
  EXPECT_FLOAT_EQ(d[0], float(30 * 30 + 10 * 10));
}

TEST(DistanceTransform, RejectsAMismatchedRaster) {
  EXPECT_THROW(squared_distance_transform(std::vector<std::uint8_t>(5), 2, 3), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
