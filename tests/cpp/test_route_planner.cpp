#include <gtest/gtest.h>

#include <string>

#include <stdexcept>

#include <limits>

#include <algorithm>
#include <cmath>

#include "box_scan.hpp"
#include "memnav/planning/route_planner.hpp"

namespace memnav {
namespace {

// A grid that has seen the box [x0, x1] x [y0, y1] as free floor.
void observe_free(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  const Eigen::Vector2i a = grid.cell_of({x0, y0}), b = grid.cell_of({x1, y1});
  for (int cy = a.y(); cy <= b.y(); ++cy) {
    for (int cx = a.x(); cx <= b.x(); ++cx) grid.set_logodds(cx, cy, -2.0f);
  }
}

// A wall of grid cells along a -> b, one cell thick.
void wall(OccupancyGrid& grid, const Vec2& a, const Vec2& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * grid.resolution()))) + 1;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2i c = grid.cell_of(a + (b - a) * (double(i) / n));
    grid.set_logodds(c.x(), c.y(), 3.5f);
  }
}

// Smallest clearance of the route's points from the grid's occupied cells [m].
double route_clearance(const OccupancyGrid& grid, const Route& route) {
  double best = 1e9;
  for (const Vec2& p : route.path) {
    const Eigen::Vector2i c = grid.cell_of(p);
    for (int dy = -20; dy <= 20; ++dy) {
      for (int dx = -20; dx <= 20; ++dx) {
        if (grid.occupied(c.x() + dx, c.y() + dy)) {
          best = std::min(best, (grid.cell_center(c.x() + dx, c.y() + dy) - p).norm());
        }
      }
    }
  }
  return best;
}

TEST(RoutePlanner, OpenFloorGivesTheStraightLine) {
  OccupancyGrid grid;
  observe_free(grid, -1, -1, 6, 1);
  RoutePlanner planner;
  const Route& r = planner.plan(grid, {0, 0}, {5, 0}, {});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length, 5.0, 0.05);
  EXPECT_LT((planner.waypoint({0, 0}, {5, 0}) - Vec2(3.0, 0.0)).norm(), 0.15) << "lookahead 3 m along the line";
  EXPECT_EQ(planner.waypoint({3, 0}, {5, 0}), Vec2(5, 0)) << "the goal in sight and within the lookahead";
}

TEST(RoutePlanner, GoesThroughTheDoorOfAWall) {
  OccupancyGrid grid;
  observe_free(grid, -3, -6, 3, 6);
  // A wall along y = 0 from x = -3 to 3 with a 1 m door centred at x = 2.
  wall(grid, {-3, 0}, {1.5, 0});
  wall(grid, {2.5, 0}, {3, 0});
  // Close the sides so the door is the only way.
  wall(grid, {-3, -6}, {-3, 6});
  wall(grid, {3, -6}, {3, 6});
  RoutePlanner planner;
  const Route& r = planner.plan(grid, {-2, -2}, {-2, 2}, {});
  ASSERT_TRUE(r.found);
  bool through_door = false;
  for (const Vec2& p : r.path) through_door |= std::abs(p.y()) < 0.06 && p.x() > 1.5 && p.x() < 2.5;
  EXPECT_TRUE(through_door);
  // Shortest way: two legs to the door and back, about 2 * hypot(4, 2) = 8.9 m.
  EXPECT_GT(r.length, 8.5);
  EXPECT_LT(r.length, 9.8);
  EXPECT_GT(route_clearance(grid, r), 0.3) << "keeps off the walls by more than the robot radius";
}

TEST(RoutePlanner, LeavesARoomWhoseDoorFacesAwayFromTheGoal) {
  // The circling case of the local guidance: a 4 x 4 m room with its door on the side
  // opposite the goal. The route (and so the first waypoint) heads for the door.
  OccupancyGrid grid;
  observe_free(grid, -2, -2, 2, 2);
  wall(grid, {-2, -2}, {2, -2});
  wall(grid, {-2, 2}, {2, 2});
  wall(grid, {2, -2}, {2, 2});                   // east wall, towards the goal, closed
  wall(grid, {-2, -2}, {-2, -0.5});              // west wall with a 1 m door
  wall(grid, {-2, 0.5}, {-2, 2});
  RoutePlanner planner;
  const Vec2 goal(8, 0);
  const Route& r = planner.plan(grid, {1, 0}, goal, {});
  ASSERT_TRUE(r.found);
  const Vec2 w = planner.waypoint({1, 0}, goal);
  EXPECT_LT(w.x(), 0.0) << "the waypoint leads west, to the door, not east to the goal";
  EXPECT_GT(r.length, 12.0);
}

TEST(RoutePlanner, IsOptimisticAboutCellsNeverSeen) {
  OccupancyGrid grid;
  observe_free(grid, -2, -2, 2, 2);  // only the robot's surroundings are known
  RoutePlanner planner;
  const Route& r = planner.plan(grid, {0, 0}, {10, 0}, {});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length, 10.0, 0.05);
}

TEST(RoutePlanner, UnknownCostPrefersSeenFloor) {
  // Two ways round a wall: 1 m shorter through unseen space, or through observed floor.
  OccupancyGrid grid;
  observe_free(grid, -1, -3, 6, 0.5);
  wall(grid, {2.5, -2}, {2.5, 6});
  RouteConfig config;
  config.unknown_cost = 1.0;
  RoutePlanner optimistic(config);
  const Route& a = optimistic.plan(grid, {0, 0}, {5, 0}, {});
  ASSERT_TRUE(a.found);
  const double a_length = a.length;
  config.unknown_cost = 3.0;
  RoutePlanner cautious(config);
  const Route& b = cautious.plan(grid, {0, 0}, {5, 0}, {});
  ASSERT_TRUE(b.found);
  EXPECT_GE(b.length, a_length - 1e-9);
  EXPECT_GT(b.cost, a_length);
}

TEST(RoutePlanner, AGoalWalledInByWhatWasSeenHasNoRoute) {
  OccupancyGrid grid;
  observe_free(grid, -1, -1, 8, 3);
  wall(grid, {4, -1}, {6, -1});
  wall(grid, {4, 1}, {6, 1});
  wall(grid, {4, -1}, {4, 1});
  wall(grid, {6, -1}, {6, 1});
  RoutePlanner planner;
  EXPECT_FALSE(planner.plan(grid, {0, 0}, {5, 0}, {}).found);
  EXPECT_EQ(planner.waypoint({0, 0}, {5, 0}), Vec2(5, 0)) << "no route: steer to the goal itself";
}

TEST(RoutePlanner, PeopleAreNotWalls) {
  OccupancyGrid grid;
  observe_free(grid, -1, -1, 6, 1);
  wall(grid, {-1, -0.6}, {6, -0.6});
  wall(grid, {-1, 0.6}, {6, 0.6});
  // A person's returns fill the corridor at x = 3.
  for (double y = -0.6; y <= 0.6; y += 0.05) {
    const Eigen::Vector2i c = grid.cell_of({3.0, y});
    grid.set_logodds(c.x(), c.y(), 3.5f);
  }
  RouteConfig config;
  config.probe_radius = 0.0;  // the corridor's open ends are near the start
  RoutePlanner planner(config);
  const Route& around = planner.plan(grid, {0, 0}, {5, 0}, {});
  ASSERT_TRUE(around.found);
  EXPECT_GT(around.length, 7.0) << "untracked returns are a wall: round the corridor's ends";
  Track person;
  person.position = {3.0, 0.0};
  person.radius = 0.4;
  const Route& r = planner.plan(grid, {0, 0}, {5, 0}, {person});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length, 5.0, 0.1);
}

TEST(RoutePlanner, WaypointStopsAtTheCorner) {
  // An L-shaped corridor: east 4 m, then north. The straight line from the start to the
  // waypoint must stay clear, so the waypoint cannot cut the corner.
  OccupancyGrid grid;
  observe_free(grid, -1, -1, 5, 6);
  wall(grid, {-1, -1}, {5, -1});
  wall(grid, {5, -1}, {5, 6});
  wall(grid, {-1, 1}, {3, 1});
  wall(grid, {3, 1}, {3, 6});
  RouteConfig config;
  config.lookahead = 8.0;
  RoutePlanner planner(config);
  const Vec2 goal(4, 5);
  ASSERT_TRUE(planner.plan(grid, {0, 0}, goal, {}).found);
  const Vec2 w = planner.waypoint({0, 0}, goal);
  EXPECT_GT(w.x(), 2.5) << "as far as the corner";
  // The sight line to it passes the inner corner (3, 1) on the corridor's side.
  const Vec2 corner(3, 1);
  const double t = std::clamp((corner - Vec2::Zero()).dot(w) / w.squaredNorm(), 0.0, 1.0);
  const Vec2 closest = t * w;
  EXPECT_LT(closest.y(), corner.y());
  EXPECT_GT((closest - corner).norm(), 0.1);
  EXPECT_GT(planner.clearance(w), 0.15);
}

// A closed box seen from inside, a 0.8 m stretch of its north wall (y = 1, x in [2, 2.8])
// never seen.
void box_with_unseen_gap(OccupancyGrid& grid) {
  observe_free(grid, -1, -1, 6, 0.9);
  wall(grid, {-1, 1}, {2, 1});
  wall(grid, {2.8, 1}, {6, 1});
  wall(grid, {-1, -1}, {6, -1});
  wall(grid, {-1, -1}, {-1, 1});
  wall(grid, {6, -1}, {6, 1});
}

// Whether a fresh planner's route from `start` crosses a shadow: it costs five times what
// the same route costs a planner without shadows (the cost factors of seen floor are at
// most 1 + comfort_weight = 2 on these routes, a shadow's 50).
bool crosses_shadow(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal) {
  RouteConfig optimistic;
  optimistic.probe_radius = 0.0;
  const Route seen = RoutePlanner(optimistic).plan(grid, start, goal, {});
  const Route probed = RoutePlanner().plan(grid, start, goal, {});
  EXPECT_TRUE(seen.found && probed.found) << "a shadow is costly, never a wall";
  return probed.cost > 5.0 * seen.cost;
}

TEST(RoutePlanner, AShadowTheRobotWasNearIsCrossedOnlyWhereNoSeenWayLeadsOn) {
  const Vec2 goal(2.4, 3);
  auto make = [](bool gap_seen, bool door) {
    OccupancyGrid grid;
    box_with_unseen_gap(grid);
    if (gap_seen) observe_free(grid, 2.05, 0.9, 2.75, 3);
    if (door) {  // a door seen open in the east wall, and seen floor from it round to the goal
      observe_free(grid, 5.95, -0.45, 8, 0.45);
      observe_free(grid, 6.1, -1, 8, 4);
      observe_free(grid, 1.5, 1.8, 8, 4);
    }
    return grid;
  };
  const OccupancyGrid hidden = make(false, true);
  RoutePlanner planner;
  const Route first = planner.plan(hidden, {0, 0}, goal, {});
  ASSERT_TRUE(first.found);
  EXPECT_LT(first.length, 5.0) << "far from the gap: it may be a way out, and the short one";
  const Route near = planner.plan(hidden, {2.4, 0}, goal, {});
  ASSERT_TRUE(near.found);
  EXPECT_GT(near.length, 9.0) << "been within 1.5 m and not seen: a shadow, so the door";
  EXPECT_GT(planner.plan(hidden, {0, 0}, goal, {}).length, 9.0) << "the planner remembers where the robot was";

  const OccupancyGrid closed = make(false, false);
  EXPECT_FALSE(crosses_shadow(closed, {0, 0}, goal));
  EXPECT_TRUE(crosses_shadow(closed, {2.4, 0}, goal)) << "no other way: through the shadow, at its cost";
  EXPECT_FALSE(crosses_shadow(make(true, false), {2.4, 0}, goal)) << "a door seen to be open stays open";
}

TEST(RoutePlanner, UnprovenOpenFloorFarFromAnyWallIsNoShadow) {
  // Open floor seen free but for a 1 m band across it that no scan proved (under the column
  // rule, where the upward rings return nothing), 1 m beside every place the robot stood
  // (x = 0, y in [-20, 20]); no wall near.
  auto floor_with_band = [](bool wall_beside) {
    OccupancyGrid grid;
    observe_free(grid, -4, -20, 8, 20);
    for (int cy = grid.cell_of({1.0, -20.0}).y(); cy <= grid.cell_of({2.0, 20.0}).y(); ++cy) {
      for (int cx = grid.cell_of({1.0, -20.0}).x(); cx <= grid.cell_of({2.0, 20.0}).x(); ++cx) {
        grid.set_logodds(cx, cy, static_cast<float>(grid.config().l_init));
      }
    }
    if (wall_beside) wall(grid, {1.6, -20}, {1.6, 20});  // a wall through the band
    return grid;
  };
  auto crossing_cost = [](const OccupancyGrid& grid, const Vec2& goal) {
    RoutePlanner planner;
    for (double y = -20.0; y <= 20.0; y += 0.5) planner.plan(grid, {0.0, y}, {-3.0, y}, {});
    return planner.plan(grid, {0.0, 0.0}, goal, {}).cost;
  };
  EXPECT_LT(crossing_cost(floor_with_band(false), {5.0, 0.0}), 6.0) << "straight across: no shadow";
  // Beside a wall, the band's cells within two robot radii of it are shadows.
  EXPECT_GT(crossing_cost(floor_with_band(true), {1.3, 0.0}), 10.0) << "the goal in a shadow, 1.3 m off";
}

TEST(RoutePlanner, CellsNearerThanTheSensorCanProveAreNoShadows) {
  // The same box, in a grid whose scans prove the band free only from 0.65 m
  // out (floor returns of a LiDAR 0.5 m up, far away from the box) under the column rule.
  GridConfig tall;
  tall.z_max = 1.0;
  tall.z_slabs = 4;
  OccupancyGrid grid(tall);
  const Vec3 far_away(50.0, 50.0, 0.5);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = far_away;
  grid.integrate(test::floor_rings(-M_PI, M_PI, 720), pose, {});
  ASSERT_GT(grid.nearest_proof(), 0.6);
  ASSERT_LT(grid.nearest_proof(), 0.7);
  box_with_unseen_gap(grid);
  // A goal just past the gap, 0.6 m from where the robot stands: it could not have seen
  // the gap or the goal from there, so both may still be open.
  const Vec2 goal(2.4, 1.1);
  EXPECT_FALSE(crosses_shadow(grid, {2.4, 0.5}, goal));
  // From 1.2 m below the gap it could have seen both: a shadow.
  EXPECT_TRUE(crosses_shadow(grid, {2.4, -0.2}, goal));
  // And from 1.85 m: past the 1.5 m of probe_radius, but within it of the nearest cell
  // the sensor proves free, as far as it sees the floor from there.
  EXPECT_TRUE(crosses_shadow(grid, {2.4, -0.75}, goal));
}

TEST(RoutePlanner, RefusesANonFiniteOrTooFarPlanAndKeepsItsRoute) {
  OccupancyGrid grid;
  observe_free(grid, -1.0, -1.0, 6.0, 1.0);
  RoutePlanner planner;
  ASSERT_TRUE(planner.plan(grid, {0.0, 0.0}, {5.0, 0.0}, {}).found);
  const double length = planner.route().length;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planner.plan(grid, {nan, 0.0}, {5.0, 0.0}, {}), std::invalid_argument);
  EXPECT_THROW(planner.plan(grid, {0.0, 0.0}, {5.0, std::numeric_limits<double>::infinity()}, {}),
               std::invalid_argument);
  // 1e8 m away: refused at once, before any raster is allocated; so is 1 km at the default 400 m.
  EXPECT_THROW(planner.plan(grid, {0.0, 0.0}, {1e8, 0.0}, {}), std::invalid_argument);
  try {
    planner.plan(grid, {0.0, 0.0}, {1000.0, 0.0}, {});
    ADD_FAILURE() << "a 1 km plan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("route.max_extent = 400"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(planner.route().found);
  EXPECT_EQ(planner.route().length, length);
  RouteConfig wide;
  wide.max_extent = 1100.0;
  EXPECT_TRUE(RoutePlanner(wide).plan(grid, {0.0, 0.0}, {1000.0, 0.0}, {}).found);
}

TEST(RoutePlanner, RejectsBadConfig) {
  RouteConfig config;
  config.resolution = 0.0;
  EXPECT_THROW(RoutePlanner{config}, std::invalid_argument);
  config = RouteConfig{};
  config.tolerance = 1.0;
  EXPECT_THROW(RoutePlanner{config}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
