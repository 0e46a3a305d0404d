#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "memnav/mapping/beam_scan.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

namespace memnav {
namespace {

TEST(FastAtan2, MatchesStdAtan2) {
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double a = -M_PI + 2.0 * M_PI * i / 20000.0;
    for (const double r : {1e-3, 1.0, 37.0}) {
      const float y = static_cast<float>(r * std::sin(a));
      const float x = static_cast<float>(r * std::cos(a));
      worst = std::max(worst, static_cast<double>(std::abs(fast_atan2(y, x) - std::atan2(y, x))));
    }
  }
  EXPECT_LT(worst, 2e-5);
  EXPECT_EQ(fast_atan2(0.0f, 0.0f), 0.0f);
}

TEST(BeamScan, KeepsNearestReturnPerBeamAndCountsDrops) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Sensor 0.5 m above the world origin, looking along +x.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1.0, 2.0, 0.5);
  // Bearings 0.5 and 90.5 degrees lie in the middle of 1-degree beams 180 and 270.
  const double c = std::cos(0.5 * M_PI / 180.0), s = std::sin(0.5 * M_PI / 180.0);
  const double pts[][3] = {
      {3.0 * c, 3.0 * s, 0.0},  // beam 180, 3 m
      {2.0 * c, 2.0 * s, 0.2},  // same beam, nearer: kept
      {nan, 0.0, 0.0},    // non-finite
      {1.0, inf, 0.0},    // non-finite
      {2.0, 0.0, -0.45},  // world z = 0.05: below the band
      {2.0, 0.0, 1.5},    // world z = 2.0: above the band
      {0.1, 0.0, 0.0},    // closer than min_range
      {-4.0 * s, 4.0 * c, 0.0},  // beam 270, 4 m
  };
  BeamScanConfig config = GridConfig{}.beam_config();
  config.num_beams = 360;
  const BeamScan scan = project_to_beams(&pts[0][0], 8, 3, pose, config);
  EXPECT_EQ(scan.stats.points_in, 8u);
  EXPECT_EQ(scan.stats.non_finite, 2u);
  EXPECT_EQ(scan.stats.out_of_band, 2u);
  EXPECT_EQ(scan.stats.too_close, 1u);
  EXPECT_EQ(scan.stats.used, 3u);
  EXPECT_EQ(scan.stats.beams_hit, 2u);
  EXPECT_EQ(scan.stats.beams_clear, 358u);
  const Beam& forward = scan.beams[180];
  EXPECT_NEAR(forward.range, 2.0f, 1e-6);
  EXPECT_NEAR(forward.end_x, 1.0 + 2.0 * c, 1e-6);
  EXPECT_NEAR(forward.end_y, 2.0 + 2.0 * s, 1e-6);
  EXPECT_NEAR(scan.beams[270].range, 4.0f, 1e-6);
  EXPECT_EQ(scan.origin, Vec2(1.0, 2.0));
}

TEST(BeamScan, RotatedSensorBinsInWorldBearing) {
  // Sensor yawed by +90 degrees: its +x axis points along world +y.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation().z() = 0.5;
  const double pts[][3] = {{2.5, 0.5, 0.0}};  // world (-0.5, 2.5): bearing 101 degrees
  BeamScanConfig config = GridConfig{}.beam_config();
  config.num_beams = 4;
  const BeamScan scan = project_to_beams(&pts[0][0], 1, 3, pose, config);
  // Beams of 90 degrees: [-pi,-pi/2), [-pi/2,0), [0,pi/2), [pi/2,pi).
  ASSERT_TRUE(scan.beams[3].has_return());
  EXPECT_NEAR(scan.beams[3].end_x, -0.5f, 1e-6);
  EXPECT_NEAR(scan.beams[3].end_y, 2.5f, 1e-6);
  EXPECT_EQ(scan.stats.beams_hit, 1u);
}

TEST(BeamScan, ReturnBeyondMaxRangeOnlyClears) {
  const double pts[][3] = {{15.0, 0.0, 0.5}};
  BeamScanConfig config = GridConfig{}.beam_config();
  config.max_range = 10.0;
  const BeamScan scan = project_to_beams(&pts[0][0], 1, 3, Eigen::Isometry3d::Identity(), config);
  EXPECT_EQ(scan.stats.beams_hit, 0u);
  EXPECT_EQ(scan.stats.beams_clear, static_cast<std::size_t>(config.num_beams));
}

}  // namespace
}  // namespace memnav
