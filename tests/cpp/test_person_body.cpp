// The simulated person's body: legs below the hips that swing with the gait, a torso above.
#include <gtest/gtest.h>

#include <cmath>

#include "memnav/sim/lidar.hpp"
#include "memnav/sim/person_body.hpp"

namespace memnav {
namespace {

// The person returns of a level ring at `height` [m] from the origin, as bearings [rad],
// and the arcs they form (runs of neighbouring rays).
int person_arcs(const std::vector<Cylinder>& body, double height, std::vector<double>* bearings = nullptr) {
  LidarConfig c;
  c.channels = 1;
  c.elevation_min = c.elevation_max = 0.0;
  c.horizontal_rays = 8192;
  c.range_noise = 0.0;
  c.dropout_near = c.dropout_far = 0.0;  // every ray returns: the geometry alone
  c.mount_height = height;
  const Lidar lidar(c);
  Rng rng(1);
  const LidarScan s = lidar.scan(PolygonWorld({}), body, Vec2::Zero(), 0.0, rng);
  std::vector<int> rays;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    if (s.kind[static_cast<std::size_t>(i)] != HitKind::Person) continue;
    const double b = std::atan2(s.points(i, 1), s.points(i, 0));
    rays.push_back(static_cast<int>(std::lround((b + M_PI) / (2.0 * M_PI / 8192) - 0.5)));
    if (bearings) bearings->push_back(b);
  }
  int arcs = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) arcs += k == 0 || rays[k] != rays[k - 1] + 1;
  return arcs;
}

TEST(PersonBody, TwoLegArcsBelowTheHipsOneTorsoArcAbove) {
  // Walking across the line of sight, 3 m ahead, mid-stride: the legs stand apart.
  const PersonBodyConfig config;
  const auto body = person_body(Vec2(3.0, 0.0), 0.3, 1.7, Vec2(0.0, 1.2), M_PI / 2, 4, config);
  ASSERT_EQ(body.size(), 3u);
  for (const Cylinder& part : body) EXPECT_EQ(part.id, 4);
  EXPECT_EQ(person_arcs(body, 0.3), 2);
  std::vector<double> torso;
  EXPECT_EQ(person_arcs(body, 1.2, &torso), 1);
  // The torso arc spans the person's radius seen from 3 m: 2 asin(0.3 / 3).
  EXPECT_NEAR(torso.back() - torso.front(), 2.0 * std::asin(0.3 / 3.0), 2e-3);
}

TEST(PersonBody, LegsSwingWithTheGaitAndStandTogetherAtRest) {
  const PersonBodyConfig config;
  const Vec2 c(1.0, 2.0);
  const Vec2 v(1.0, 0.0);
  auto along = [&](double phase, const Vec2& velocity) {
    const auto body = person_body(c, 0.3, 1.7, velocity, phase, 0, config);
    return std::pair{(body[1].center - c).x(), (body[2].center - c).x()};
  };
  // Mid-swing the legs are leg_swing ahead and behind; half a cycle later they have traded places.
  EXPECT_NEAR(along(M_PI / 2, v).first, config.leg_swing, 1e-12);
  EXPECT_NEAR(along(M_PI / 2, v).second, -config.leg_swing, 1e-12);
  EXPECT_NEAR(along(3 * M_PI / 2, v).first, -config.leg_swing, 1e-12);
  // One stride walked is one gait cycle.
  EXPECT_NEAR(gait_phase(config.stride, config), 2.0 * M_PI, 1e-12);
  // Standing: side by side, hip_width apart.
  const auto standing = person_body(c, 0.3, 1.7, Vec2::Zero(), M_PI / 2, 0, config);
  EXPECT_NEAR((standing[1].center - standing[2].center).norm(), config.hip_width, 1e-12);
  EXPECT_NEAR((standing[1].center - c).x(), 0.0, 1e-12);
  // Every leg stays inside the person's disc, which the collision metrics use.
  for (double phase = 0.0; phase < 2.0 * M_PI; phase += 0.1) {
    for (const Cylinder& leg : {person_body(c, 0.3, 1.7, v, phase, 0, config)[1],
                                person_body(c, 0.3, 1.7, v, phase, 0, config)[2]}) {
      EXPECT_LE((leg.center - c).norm() + leg.radius, 0.3 + 1e-12);
    }
  }
  PersonBodyConfig tall_hips;
  tall_hips.hip_height = 1.8;
  EXPECT_THROW(person_body(c, 0.3, 1.7, v, 0.0, 0, tall_hips), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
