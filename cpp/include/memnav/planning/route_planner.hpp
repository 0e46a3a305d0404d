#pragma once
// Memory-aware route to the goal (beyond the paper).
//
// The paper's guidance is local: phi comes from rollouts along one isoline with the
// straight-line distance to the goal as cost, so a robot that must leave a room away from
// the goal, or whose goal room's door faces away from it, can circle (exit, then re-enter
// because the inside of the room is nearer the goal). The occupancy grid remembers every
// wall seen so far; an A* search over it, optimistic about cells never observed, gives the
// shortest route known to be possibly open. The controller then steers to a waypoint on
// that route, the farthest point within `lookahead` that the robot sees in a straight,
// clear line; the MCBF-QP keeps its role of keeping the robot safe around it.
//
// The search runs on a coarser raster than the grid (`resolution`); a planning cell is
// blocked when any grid cell inside it is occupied, except cells inside a tracked
// person's disc (people are the dynamic fields' job, and they move). Optimism has one
// trap: a stretch of wall the LiDAR cannot see (behind a chair, under a desk) looks like
// a way out that the robot never gets to observe, so it circles in front of it. Cells
// still unknown although the robot has been within probe_radius of them are therefore
// walls, unless only a way through them leads to the goal (a second search crosses them at
// shadow_cost); the planner remembers where the robot has been (every plan's start) for this.
// Only cells within two robot radii of a seen wall are shadows: an unseen stretch of a wall
// lies beside its seen parts, and unproven open floor far from any wall is no wall.
// A door is seen to be free when the robot is near it, so it stays open. Only a position
// from which the sensor could have proved the cell free counts: one at least the grid's
// nearest_proof away (a LiDAR low on a tall robot cannot see the band's top beside itself),
// and the probe reaches probe_radius past that.

#include <cstdint>
#include <utility>
#include <vector>

#include "memnav/core/raster.hpp"
#include "memnav/core/types.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

namespace memnav {

struct RouteConfig {
  double resolution = 0.1;
  double robot_radius = 0.25;  ///< [m]; memnav.config sets it from robot.radius
  double tolerance = 0.1;
  double comfort = 0.5;
  double comfort_weight = 1.0;
  double tight_cost = 50.0;
  double unknown_cost = 1.0;
  double margin = 3.0;
  double lookahead = 3.0;
  double person_clearance = 0.2;
  double probe_radius = 1.5;
  double shadow_cost = 50.0;
  double max_extent = 400.0;
  static const Settings<RouteConfig>& settings();
  void validate() const;
};

inline const Settings<RouteConfig>& RouteConfig::settings() {
  static const auto table = Settings<RouteConfig>("route", "RouteConfig")
      .real(MEMNAV_MEMBER(RouteConfig, resolution), "m", Range().ge(0.02).le(1.0),
            "planning cell side; a multiple of the grid's is best")
      .real(MEMNAV_MEMBER(RouteConfig, tolerance), "m", Range().ge(0.0).le(5.0),
            "cells with clearance >= robot.radius - this are free", "<= robot.radius")
      .real(MEMNAV_MEMBER(RouteConfig, comfort), "m", Range().ge(0.0).le(10.0),
            "clearance beyond the free threshold that still costs extra")
      .real(MEMNAV_MEMBER(RouteConfig, comfort_weight), "", Range().ge(0.0).le(100.0),
            "extra cost per metre where the route hugs a wall")
      .real(MEMNAV_MEMBER(RouteConfig, tight_cost), "", Range().ge(1.0).le(1e6), "cost per metre below the free threshold")
      .real(MEMNAV_MEMBER(RouteConfig, unknown_cost), "", Range().ge(1.0).le(100.0),
            "cost per metre through never-observed cells (1 = optimistic)")
      .real(MEMNAV_MEMBER(RouteConfig, margin), "m", Range().ge(0.0).le(100.0),
            "the search raster extends this far around the explored area")
      .real(MEMNAV_MEMBER(RouteConfig, lookahead), "m", Range().gt(0.0).le(50.0),
            "the waypoint is at most this far along the route")
      .real(MEMNAV_MEMBER(RouteConfig, person_clearance), "m", Range().ge(0.0).le(2.0),
            "occupied cells this far beyond a track's radius are not walls")
      .real(MEMNAV_MEMBER(RouteConfig, probe_radius), "m", Range().ge(0.0).le(10.0),
            "never-observed cells this far past the nearest cell its sensor proves free (the grid's nearest_proof, 0 "
            "without the column rule) from where the robot has been are shadows it could not see into "
            "(route.shadow_cost)")
      .real(MEMNAV_MEMBER(RouteConfig, shadow_cost), "", Range().ge(1.0).le(1e6),
            "cost per metre through a shadow, where only a way through shadows leads to the goal: most are "
            "walls the sensor could not see (behind a desk, under a table), so they are walls to every other "
            "route, but one can hide the only way on (a corridor behind a wall the robot drove along)")
      .real(MEMNAV_MEMBER(RouteConfig, max_extent), "m", Range().gt(0.0).le(10000.0),
            "the largest side of the search raster (start, goal and explored area with the margin); a plan that "
            "needs more is refused: the goal is too far, or the pose wrong (the raster's memory grows with its "
            "square: about 18 bytes per planning cell)");
  return table;
}

struct Route {
  bool found = false;
  std::vector<Vec2> path;  ///< planning cell centres from the start to the goal [m]
  double length = 0.0;     ///< path length [m]
  double cost = 0.0;       ///< weighted length the search minimised [m]
  int expanded = 0;        ///< cells the search closed
  double plan_ms = 0.0;    ///< wall time of plan() [ms]
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const RouteConfig& config = RouteConfig{});

  /// Plans from `start` to `goal` [m] over what `grid` remembers, and remembers `start` as
  /// visited. Without a route (the goal enclosed by walls already seen) found = false.
  const Route& plan(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal, const Tracks& tracks);

  /// The point to steer to from `position` along the last route: the farthest route point
  /// within `lookahead` of arc length (counted from the route point nearest `position`)
  /// reached by a clear straight line; the goal itself once the route is done. Returns
  /// `goal` when there is no route.
  Vec2 waypoint(const Vec2& position, const Vec2& goal) const;

  const Route& route() const { return route_; }
  const RouteConfig& config() const { return config_; }
  /// Clearance [m] of the planning cell containing `xy` in the last plan's raster
  /// (+inf outside it or with no obstacle in it).
  double clearance(const Vec2& xy) const;

 private:
  bool in_raster(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  /// Row-major index of the cell (ix, iy), which is in the raster.
  std::size_t index_of(int ix, int iy) const { return raster_offset(ix, iy, width_); }
  Eigen::Vector2i cell_of(const Vec2& xy) const;
  Vec2 center_of(int ix, int iy) const;
  /// Clearance from which a cell is free of the tight cost [m].
  double free_floor() const { return config_.robot_radius - config_.tolerance; }
  /// The corners [m] of the explored area, the start and the goal, with the margin.
  std::pair<Vec2, Vec2> raster_bounds(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal) const;
  /// Sizes the raster to raster_bounds, aligned to the resolution; fills known_ and
  /// shadow_; returns the wall cells.
  std::vector<std::uint8_t> build_raster(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal,
                                         const Tracks& tracks);
  /// A* from start to goal over the raster; fills route_ when the goal is reached.
  void search(std::vector<std::uint8_t>& occupied, const Vec2& start, const Vec2& goal);
  /// Fills clearance_: each planning cell's distance to the nearest of `occupied` [m].
  void measure_clearance(const std::vector<std::uint8_t>& occupied);
  /// Marks in shadow_ the never-observed cells between `blind` and `blind` + probe_radius
  /// [m] from a visited position and within 2 robot_radius of one of `walls`.
  void mark_shadows(const std::vector<std::uint8_t>& walls, double blind);
  void remember_position(const Vec2& position);
  /// Whether every planning cell the segment a -> b crosses has clearance >= floor.
  bool segment_clear(const Vec2& a, const Vec2& b, double floor) const;

  RouteConfig config_;
  Route route_;
  std::vector<double> arc_;  ///< arc length of each route point from the start [m]
  // Raster of the last plan.
  Vec2 origin_ = Vec2::Zero();  ///< corner of cell (0, 0) [m]
  int width_ = 0, height_ = 0;
  std::vector<float> clearance_;       ///< [m]
  std::vector<std::uint8_t> known_;    ///< 1 when some grid cell inside was observed
  std::vector<std::uint8_t> shadow_;   ///< 1 for a never-observed cell the robot could have seen (mark_shadows)
  std::vector<Vec2> visited_;          ///< plan starts, thinned to 2 cells apart [m]
  // Search scratch, reused.
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<std::uint8_t> closed_;
};

}  // namespace memnav
