// The simulated camera: a person's mask at the pixels a pinhole projection predicts, and
// hidden behind a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "memnav/sim/camera.hpp"

namespace memnav {
namespace {

int person_pixels(const CameraImage& img, int id, int* u_min, int* u_max, int* v_min, int* v_max) {
  int n = 0;
  *u_min = *v_min = 1 << 30;
  *u_max = *v_max = -1;
  for (int v = 0; v < img.kind.rows(); ++v) {
    for (int u = 0; u < img.kind.cols(); ++u) {
      if (img.kind(v, u) != static_cast<int>(HitKind::Person) || img.object(v, u) != id) continue;
      ++n;
      *u_min = std::min(*u_min, u), *u_max = std::max(*u_max, u);
      *v_min = std::min(*v_min, v), *v_max = std::max(*v_max, v);
    }
  }
  return n;
}

TEST(Camera, PersonProjectsWherePinholeGeometrySays) {
  CameraConfig cfg;  // 320 x 240, 90 deg, 1 m up, f = 160 px
  const Camera cam(cfg);
  const double f = cfg.focal();
  ASSERT_NEAR(f, 160.0, 1e-9);
  // Person (r = 0.3, 1.7 m tall) 4 m ahead and 1 m to the left of the optical axis.
  const std::vector<Cylinder> people = {Cylinder{Vec2(4.0, 1.0), 0.3, 1.7, 3}};
  const CameraImage img = cam.render(PolygonWorld({}), people, Vec2::Zero(), 0.0);
  int u0, u1, v0, v1;
  ASSERT_GT(person_pixels(img, 3, &u0, &u1, &v0, &v1), 100);
  // Left of centre: u = cx - f * y / x for the cylinder's silhouette.
  const double u_centre = 160.0 - f * 1.0 / 4.0;
  EXPECT_NEAR(0.5 * (u0 + u1 + 1), u_centre, 2.0);
  EXPECT_NEAR(u1 - u0 + 1, 2.0 * f * 0.3 / std::sqrt(4.0 * 4.0 + 1.0) * std::sqrt(1.0 + 1.0 / 16.0), 3.0);
  // Top at 1.7 m and bottom at the floor, seen from 1 m up at the front surface (depth ~3.7 m).
  EXPECT_NEAR(v0, 120.0 - f * 0.7 / 3.7, 3.0);
  EXPECT_NEAR(v1 + 1, 120.0 + f * 1.0 / 3.7, 3.0);
  // Depth along the optical axis at the silhouette centre: about 4 - 0.3 m.
  EXPECT_NEAR(img.depth(120, static_cast<int>(u_centre)), 3.7, 0.05);
  // The floor below, nothing above the horizon with no walls.
  EXPECT_EQ(img.kind(239, 0), static_cast<int>(HitKind::Floor));
  EXPECT_EQ(img.kind(0, 0), static_cast<int>(HitKind::Nothing));
}

TEST(Camera, PersonBehindAWallIsHiddenAndBesideItIsSeen) {
  const PolygonWorld world({Prism{{{2.0, -0.5}, {2.2, -0.5}, {2.2, 0.5}, {2.0, 0.5}}, 0.0, 2.5}});
  CameraConfig cfg;
  const Camera cam(cfg);
  int u0, u1, v0, v1;
  const CameraImage hidden = cam.render(world, {Cylinder{Vec2(5.0, 0.0), 0.3, 1.7, 1}}, Vec2::Zero(), 0.0);
  EXPECT_EQ(person_pixels(hidden, 1, &u0, &u1, &v0, &v1), 0);
  EXPECT_EQ(hidden.kind(120, 160), static_cast<int>(HitKind::Static));
  const CameraImage seen = cam.render(world, {Cylinder{Vec2(5.0, 3.0), 0.3, 1.7, 1}}, Vec2::Zero(), 0.0);
  EXPECT_GT(person_pixels(seen, 1, &u0, &u1, &v0, &v1), 50);
  // The rear camera (yaw offset pi) does not see a person ahead.
  cfg.yaw_offset = M_PI;
  const CameraImage rear = Camera(cfg).render(world, {Cylinder{Vec2(5.0, 3.0), 0.3, 1.7, 1}}, Vec2::Zero(), 0.0);
  EXPECT_EQ(person_pixels(rear, 1, &u0, &u1, &v0, &v1), 0);
}

TEST(Camera, ThePeopleColumnsGiveEveryPersonPixelOfTheWholePictureAndTheirBoxes) {
  // Two people, one half behind a wall's end, one on legs farther off, and a wall that
  // fills the columns between them.
  const PolygonWorld world({Prism{{{3.0, -1.0}, {3.2, -1.0}, {3.2, 0.2}, {3.0, 0.2}}, 0.0, 2.5}});
  const std::vector<Cylinder> people{{{5.0, 0.3}, 0.3, 1.7, 4, 0.0},
                                     {{6.0, -3.1}, 0.09, 0.85, 7, 0.0}, {{6.0, -2.9}, 0.09, 0.85, 7, 0.0},
                                     {{6.0, -3.0}, 0.2, 1.7, 7, 0.85}};
  const Camera cam{CameraConfig{}};
  const CameraImage all = cam.render(world, people, Vec2::Zero(), 0.1);
  const CameraImage some = cam.render(world, people, Vec2::Zero(), 0.1, CameraColumns::WithPeople);
  const int person = static_cast<int>(HitKind::Person);
  int static_in_all = 0, static_in_some = 0;
  for (int v = 0; v < all.kind.rows(); ++v) {
    for (int u = 0; u < all.kind.cols(); ++u) {
      ASSERT_EQ(all.kind(v, u) == person, some.kind(v, u) == person) << v << ", " << u;
      if (all.kind(v, u) == person) ASSERT_EQ(all.object(v, u), some.object(v, u));
      static_in_all += all.kind(v, u) == static_cast<int>(HitKind::Static);
      static_in_some += some.kind(v, u) == static_cast<int>(HitKind::Static);
    }
  }
  EXPECT_LT(static_in_some, static_in_all / 2);  // most of the wall's columns were not cast
  ASSERT_EQ(all.people.size(), 2u);
  ASSERT_EQ(some.people.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const PersonPixels& p = all.people[k];
    int u0, u1, v0, v1;
    EXPECT_EQ(p.count, person_pixels(all, p.id, &u0, &u1, &v0, &v1));
    EXPECT_EQ(std::vector<int>({p.top, p.bottom, p.left, p.right}), std::vector<int>({v0, v1 + 1, u0, u1 + 1}));
    const PersonPixels& q = some.people[k];
    EXPECT_EQ(std::vector<int>({p.id, p.top, p.bottom, p.left, p.right, p.count}),
              std::vector<int>({q.id, q.top, q.bottom, q.left, q.right, q.count}));
  }
  EXPECT_EQ(all.people[0].id, 4);
  EXPECT_EQ(all.people[1].id, 7);
}

TEST(RayFan, AMonotonicFanGivesTheHitsOfTheSameRaysTriedOneByOne) {
  // A desk (0.7-0.75 m), a shelf body above the floor (0.735-1.8 m), a wall, a person on
  // legs and one whole; the fan looks across all of them. Sorted elevations take the
  // bisected runs of rays, the same elevations shuffled try every ray.
  const PolygonWorld world({Prism{{{2.0, -0.5}, {2.8, -0.5}, {2.8, 0.5}, {2.0, 0.5}}, 0.7, 0.75},
                            Prism{{{4.0, -1.0}, {4.6, -1.0}, {4.6, 1.0}, {4.0, 1.0}}, 0.735, 1.8},
                            Prism{{{7.0, -3.0}, {7.3, -3.0}, {7.3, 3.0}, {7.0, 3.0}}, 0.0, 2.5}});
  const std::vector<Cylinder> people{{{3.4, 0.1}, 0.09, 0.85, 1, 0.0}, {{3.4, -0.1}, 0.09, 0.85, 1, 0.0},
                                     {{3.4, 0.0}, 0.2, 1.7, 1, 0.85}, {{5.5, 0.3}, 0.3, 1.7, 2, 0.0}};
  std::vector<double> sorted_tan, max_range;
  for (int v = 0; v < 240; ++v) sorted_tan.push_back(0.8 - 1.6 * v / 239.0), max_range.push_back(20.0);
  std::vector<std::size_t> order(sorted_tan.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = (i * 97) % order.size();  // 97 is prime to 240
  std::vector<double> shuffled_tan;
  for (const std::size_t i : order) shuffled_tan.push_back(sorted_tan[i]);
  int kinds_seen[4] = {0, 0, 0, 0};
  for (int k = 0; k < 41; ++k) {
    const double bearing = -0.4 + 0.02 * k;
    const Vec2 dir(std::cos(bearing), std::sin(bearing));
    std::vector<FanHit> fast, slow;
    cast_fan(world, people, Vec2::Zero(), 1.0, dir, sorted_tan, max_range, fast);
    cast_fan(world, people, Vec2::Zero(), 1.0, dir, shuffled_tan, max_range, slow);
    for (std::size_t j = 0; j < order.size(); ++j) {
      const FanHit& a = fast[order[j]];
      const FanHit& b = slow[j];
      ASSERT_EQ(a.kind, b.kind) << "bearing " << bearing << " ray " << order[j];
      ASSERT_EQ(a.object, b.object);
      ASSERT_EQ(a.horizontal, b.horizontal);
      ++kinds_seen[static_cast<int>(a.kind)];
    }
  }
  for (const int seen : kinds_seen) EXPECT_GT(seen, 0);  // floor, static, person and nothing all met
}

}  // namespace
}  // namespace memnav
