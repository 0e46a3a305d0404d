#include <gtest/gtest.h>

#include <cmath>

#include "memnav/mapping/occupancy_grid.hpp"
#include "memnav/mapping/occupancy_grid_pcl.hpp"
#include "box_scan.hpp"
#include "planar_scan.hpp"

namespace memnav {
namespace {

using test::Disc;
using test::planar_scan;
using test::Segment;
using test::sensor_pose;

PointsXYZ single_point(double x, double y) {
  PointsXYZ p(1, 3);
  p << x, y, 0.0;
  return p;
}

TEST(OccupancyGrid, RayClearsCellsAndMarksEndpoint) {
  GridConfig config;
  config.num_beams = 360;
  config.min_scan_points = 0;  // one return is a whole scan here, not a blinded sensor
  OccupancyGrid grid(config);
  // One return 2 m ahead (bearing 0.5 degrees keeps it inside a single beam).
  const double a = 0.5 * M_PI / 180.0;
  grid.integrate(single_point(2.0 * std::cos(a), 2.0 * std::sin(a)), sensor_pose({0.02, 0.02}), {});
  const Eigen::Vector2i end = grid.cell_of({0.02 + 2.0 * std::cos(a), 0.02 + 2.0 * std::sin(a)});
  EXPECT_FLOAT_EQ(grid.logodds(end.x(), end.y()), config.l_occ);
  EXPECT_TRUE(grid.occupied(end.x(), end.y()));
  for (int cx = 0; cx < end.x(); ++cx) {
    EXPECT_FLOAT_EQ(grid.logodds(cx, 0), config.l_free) << "cell " << cx;
  }
  // Beams with no return clear out to max range along their centre bearing (179.5 deg).
  const Vec2 back(std::cos(M_PI - a), std::sin(M_PI - a));
  const Eigen::Vector2i behind = grid.cell_of(Vec2(0.02, 0.02) + 9.5 * back);
  EXPECT_FLOAT_EQ(grid.logodds(behind.x(), behind.y()), config.l_free);
  const Eigen::Vector2i beyond = grid.cell_of(Vec2(0.02, 0.02) + 10.5 * back);
  EXPECT_FLOAT_EQ(grid.logodds(beyond.x(), beyond.y()), config.l_init);
}

TEST(OccupancyGrid, ReturnsAtMaxRangeAreNoReturnsAndClearTheWay) {
  // A driver reports a beam that saw nothing as a return at its range_max: a ring of such
  // readings, one per beam, at exactly grid.max_range (and a few beyond it).
  GridConfig config;
  config.num_beams = 360;
  OccupancyGrid grid(config);
  PointsXYZ ring(720, 3);
  for (int i = 0; i < 720; ++i) {
    const double a = -M_PI + (i + 0.5) * M_PI / 360.0;
    const double r = i % 7 == 0 ? config.max_range + 0.5 : config.max_range;
    ring.row(i) << r * std::cos(a), r * std::sin(a), 0.0;
  }
  const IntegrateStats stats = grid.integrate(ring, sensor_pose({0.0, 0.0}), {});
  EXPECT_EQ(stats.cells_occupied, 0u);
  EXPECT_EQ(stats.scan.beams_hit, 0u);
  EXPECT_GT(stats.cells_free, 1000u);
  EXPECT_EQ(stats.scan.no_return, 720u);
  // They clear along their beam's centre, 0.5 degrees up.
  const Eigen::Vector2i mid = grid.cell_of(5.0 * Vec2(std::cos(M_PI / 360.0), std::sin(M_PI / 360.0)));
  EXPECT_FLOAT_EQ(grid.logodds(mid.x(), mid.y()), config.l_free);
  // A return 5 cm inside max_range is a return.
  const double a = 0.5 * M_PI / 180.0;
  const double r = config.max_range - 0.05;
  const PointsXYZ inside = single_point(r * std::cos(a), r * std::sin(a));
  EXPECT_EQ(grid.integrate(inside, sensor_pose({0.0, 0.0}), {}).cells_occupied, 1u);
}

TEST(OccupancyGrid, RepeatedHitsSaturateAtLmaxAndFreesAtLmin) {
  GridConfig config;
  config.num_beams = 360;
  OccupancyGrid grid(config);
  const double a = 0.5 * M_PI / 180.0;
  const PointsXYZ hit = single_point(3.0 * std::cos(a), 3.0 * std::sin(a));
  const Eigen::Vector2i end = grid.cell_of({3.0 * std::cos(a) + 0.01, 3.0 * std::sin(a) + 0.01});
  float previous = config.l_init;
  for (int k = 0; k < 20; ++k) {
    grid.integrate(hit, sensor_pose({0.01, 0.01}), {});
    const float l = grid.logodds(end.x(), end.y());
    EXPECT_GE(l, previous);
    EXPECT_LE(l, config.l_max);
    previous = l;
  }
  EXPECT_FLOAT_EQ(previous, config.l_max);
  EXPECT_FLOAT_EQ(grid.logodds(end.x() - 10, end.y()), config.l_min);
  grid.set_logodds(0, 0, 1e6f);
  EXPECT_FLOAT_EQ(grid.logodds(0, 0), config.l_max);
}

TEST(OccupancyGrid, OneUpdatePerCellPerScan) {
  // Many beams pass through the cells next to the sensor; each cell still gets one l_free.
  OccupancyGrid grid;
  grid.integrate(planar_scan({0, 0}, {{{-3, -3}, {-3, 3}}, {{3, -3}, {3, 3}}, {{-3, 3}, {3, 3}}, {{-3, -3}, {3, -3}}}, {}),
                 sensor_pose({0.01, 0.01}), {});
  EXPECT_FLOAT_EQ(grid.logodds(1, 0), grid.config().l_free);
  EXPECT_FLOAT_EQ(grid.logodds(0, 0), grid.config().l_free);
}

TEST(OccupancyGrid, VacateClearsPathOfWalkingDiscAndKeepsWalls) {
  // A corridor 2 m wide along x; a person of radius 0.3 walks down it close to the north
  // wall while the robot watches from one end. The track's disc (0.45 m) reaches the wall.
  const std::vector<Segment> walls = {{{-1, -1.01}, {12, -1.01}}, {{-1, 1.01}, {12, 1.01}}};
  const Vec2 robot(-0.5, 0.0);
  OccupancyGrid grid, reference;
  std::vector<Vec2> path;
  for (int step = 0; step <= 50; ++step) {
    const Vec2 person(1.0 + 0.16 * step, 0.6);
    path.push_back(person);
    const Tracks tracks = {Track{7, person, {1.6, 0.0}, 0.45}};
    grid.integrate(planar_scan(robot, walls, {{person, 0.3}}), sensor_pose(robot), tracks);
    reference.integrate(planar_scan(robot, walls, {}), sensor_pose(robot), {});
  }
  // The person walked out of view; the last scan comes with no track.
  grid.integrate(planar_scan(robot, walls, {}), sensor_pose(robot), {});
  reference.integrate(planar_scan(robot, walls, {}), sensor_pose(robot), {});

  for (const Vec2& p : path) {
    for (double dy = -0.3; dy <= 0.3; dy += 0.05) {
      const Eigen::Vector2i c = grid.cell_of(p + Vec2(0.0, dy));
      EXPECT_FALSE(grid.occupied(c.x(), c.y())) << "ghost cell at x=" << p.x() << " dy=" << dy;
    }
  }
  // Every wall cell the empty corridor shows as occupied is still occupied.
  int wall_cells = 0;
  for (int cx = grid.cell_of({-1.0, 0}).x(); cx <= grid.cell_of({12.0, 0}).x(); ++cx) {
    for (const double y : {-1.01, 1.01}) {
      const int cy = grid.cell_of({0.0, y}).y();
      if (!reference.occupied(cx, cy)) continue;
      ++wall_cells;
      EXPECT_TRUE(grid.occupied(cx, cy)) << "wall cell " << cx << "," << cy << " lost";
    }
  }
  EXPECT_GT(wall_cells, 80);
}

TEST(OccupancyGrid, VacateResetsAStandingPersonAtOnceRayTracingAloneDoesNot) {
  // A person stands 2 m ahead for ten scans, then walks away. Ray tracing alone needs many
  // scans to clear the saturated cells of the person's near side; the vacate reset clears
  // them in the first scan without the track.
  const Vec2 robot(0.0, 0.0);
  const Vec2 person(2.0, 0.0);
  const Eigen::Vector2i near_side = OccupancyGrid().cell_of({1.701, 0.003});
  OccupancyGrid plain, with_tracks;
  const Tracks standing = {Track{1, person, {0, 0}, 0.35}};
  for (int k = 0; k < 10; ++k) {
    plain.integrate(planar_scan(robot, {}, {{person, 0.3}}), sensor_pose(robot), {});
    with_tracks.integrate(planar_scan(robot, {}, {{person, 0.3}}), sensor_pose(robot), standing);
  }
  ASSERT_TRUE(plain.occupied(near_side.x(), near_side.y()));
  ASSERT_TRUE(with_tracks.occupied(near_side.x(), near_side.y()));

  plain.integrate(planar_scan(robot, {}, {}), sensor_pose(robot), {});
  EXPECT_TRUE(plain.occupied(near_side.x(), near_side.y())) << "one pass should not clear a saturated cell";
  const IntegrateStats stats = with_tracks.integrate(planar_scan(robot, {}, {}), sensor_pose(robot), {});
  EXPECT_GT(stats.cells_vacated, 0u);
  EXPECT_FALSE(with_tracks.occupied(near_side.x(), near_side.y()));
  EXPECT_FLOAT_EQ(with_tracks.logodds(near_side.x(), near_side.y()), with_tracks.config().l_min);
}

TEST(OccupancyGrid, VacateResetsTheCellsAPersonsReturnsMarkedOutsideTheirDisc) {
  // A person 4.5 m ahead, tracked 6 cm off (the track's error): the returns off their near
  // surface land outside the track's disc. Under the column rule the rays prove nothing free
  // that far, so only the vacate reset can take those cells back; those of the rim lose
  // only their occupancy, so that a wall there comes back at its next return.
  const Vec2 person(4.52, 0.01), track_at = person + Vec2(0.06, 0.0);
  const double radius = 0.3;
  const Vec2 surface = person - Vec2(radius, 0.0);
  const Tracks present = {Track{1, track_at, {0, 0}, radius}};
  GridConfig config;  // the column rule, and a margin of 0.15 m
  ASSERT_GT(config.z_slabs, 1);
  OccupancyGrid grid(config);
  // A wall cell that will lie in the rim, on the far side, and that no return marks while
  // the person is there. The person was tracked before they came to it.
  const Eigen::Vector2i wall = grid.cell_of(track_at + Vec2(0.0, radius + 0.1));
  grid.set_logodds(wall.x(), wall.y(), 3.0f);
  grid.integrate(single_point(5.0, -3.0), sensor_pose({0, 0}), {Track{1, track_at - Vec2(0.0, 1.0), {0, 0}, radius}},
                 /*empty_beams_clear=*/false);
  // Scans of that one return, whose other beams, which no ray covered, do not clear.
  for (int k = 0; k < 3; ++k) {
    grid.integrate(single_point(surface.x(), surface.y()), sensor_pose({0, 0}), present, /*empty_beams_clear=*/false);
  }
  const Eigen::Vector2i c = grid.cell_of(surface);
  ASSERT_GT((Vec2((c.x() + 0.5) * config.resolution, (c.y() + 0.5) * config.resolution) - track_at).norm(), radius);
  ASSERT_TRUE(grid.occupied(c.x(), c.y()));
  // The person has gone; a scan of one return elsewhere.
  grid.integrate(single_point(5.0, -3.0), sensor_pose({0, 0}), {}, /*empty_beams_clear=*/false);
  EXPECT_FALSE(grid.occupied(c.x(), c.y()));
  EXPECT_FLOAT_EQ(grid.logodds(c.x(), c.y()), config.l_init);
  EXPECT_FLOAT_EQ(grid.logodds(wall.x(), wall.y()), 3.0f);  // no return of the person's marked it
  // Had the surface cell been a wall beside the person, one return marks it again.
  grid.integrate(single_point(surface.x(), surface.y()), sensor_pose({0, 0}), {});
  EXPECT_TRUE(grid.occupied(c.x(), c.y()));
  // The paper's reset takes the disc alone: the surface cell stays a wall.
  GridConfig disc_alone;
  disc_alone.vacate_margin = 0.0;
  OccupancyGrid paper(disc_alone);
  for (int k = 0; k < 3; ++k) paper.integrate(single_point(surface.x(), surface.y()), sensor_pose({0, 0}), present);
  paper.integrate(single_point(5.0, -3.0), sensor_pose({0, 0}), {}, /*empty_beams_clear=*/false);
  EXPECT_TRUE(paper.occupied(c.x(), c.y()));
}

TEST(OccupancyGrid, TheCellsMarkedBeforeATrackIsPublishedAreTakenBackWithIt) {
  // The tracker publishes a person from their second detection: the first scan marks their
  // surface without a track. The person then walks away from the robot, 4.5 m off, where
  // the column rule proves nothing free, and their new track's rim holds that cell.
  const double radius = 0.3;
  const Vec2 first(4.52, 0.01), surface = first - Vec2(radius, 0.0);
  OccupancyGrid grid;
  grid.integrate(single_point(surface.x(), surface.y()), sensor_pose({0, 0}), {}, /*empty_beams_clear=*/false);
  grid.integrate(single_point(surface.x(), surface.y()), sensor_pose({0, 0}), {}, false);
  const Eigen::Vector2i c = grid.cell_of(surface);
  ASSERT_TRUE(grid.occupied(c.x(), c.y()));
  const Vec2 later = first + Vec2(0.1, 0.0);  // a scan later the cell lies in the new track's rim
  ASSERT_GT((grid.cell_center(c.x(), c.y()) - later).norm(), radius);
  ASSERT_LT((grid.cell_center(c.x(), c.y()) - later).norm(), radius + grid.config().vacate_margin);
  grid.integrate(single_point(5.0, -3.0), sensor_pose({0, 0}), {Track{7, later, {1.0, 0.0}, radius}}, false);
  grid.integrate(single_point(5.0, -3.0), sensor_pose({0, 0}), {Track{7, later + Vec2(1.0, 0.0), {1.0, 0.0}, radius}},
                 false);
  EXPECT_FALSE(grid.occupied(c.x(), c.y()));
  EXPECT_FLOAT_EQ(grid.logodds(c.x(), c.y()), grid.config().l_init);
}

TEST(OccupancyGrid, HitInAJustVacatedCellCountsFromLinit) {
  // A track leaves a cell that the same scan sees occupied (a wall the person stood at):
  // the cell is occupied right away instead of climbing from l_min.
  GridConfig config;
  config.num_beams = 360;
  OccupancyGrid grid(config);
  const double a = 0.5 * M_PI / 180.0;
  const Vec2 wall(2.0 * std::cos(a), 2.0 * std::sin(a));
  grid.integrate(single_point(wall.x(), wall.y()), sensor_pose({0, 0}), {Track{1, wall, {0, 0}, 0.3}});
  grid.integrate(single_point(wall.x(), wall.y()), sensor_pose({0, 0}), {});
  const Eigen::Vector2i c = grid.cell_of(wall);
  EXPECT_FLOAT_EQ(grid.logodds(c.x(), c.y()), config.l_init + config.l_occ);
  EXPECT_TRUE(grid.occupied(c.x(), c.y()));
}

TEST(OccupancyGrid, GrowsByTilesWhenTheSensorLeavesTheFirstTile) {
  GridConfig config;
  config.max_range = 2.0;
  config.min_scan_points = 0;  // empty scans that still clear
  OccupancyGrid grid(config);
  const std::vector<Segment> none;
  grid.integrate(planar_scan({0, 0}, none, {}), sensor_pose({0.1, 0.1}), {});
  const std::size_t first = grid.num_tiles();
  const CellBox before = grid.allocated_bounds();
  EXPECT_GT(first, 0u);
  EXPECT_LE(first, 9u);  // a 2 m disc spans at most 3 x 3 tiles of 3.2 m
  // 20 m away: new tiles, old ones kept.
  grid.integrate(planar_scan({0, 0}, none, {}), sensor_pose({20.0, 0.1}), {});
  EXPECT_GT(grid.num_tiles(), first);
  const CellBox after = grid.allocated_bounds();
  EXPECT_EQ(after.x_min, before.x_min);
  EXPECT_GT(after.x_max, before.x_max + static_cast<int>(17.0 / config.resolution));
  EXPECT_FLOAT_EQ(grid.logodds(2, 2), config.l_free);  // memory of the first place
  EXPECT_EQ(grid.memory_bytes() > grid.num_tiles() * sizeof(OccupancyGrid::Tile), true);
  // Negative coordinates allocate too (the tile index must floor, not truncate).
  grid.integrate(planar_scan({0, 0}, none, {}), sensor_pose({-30.0, -30.0}), {});
  EXPECT_FLOAT_EQ(grid.logodds(grid.cell_of({-30.5, -30.5}).x(), grid.cell_of({-30.5, -30.5}).y()), config.l_free);
}

TEST(OccupancyGrid, RegionRoundTripAndUnknownFill) {
  OccupancyGrid grid;
  grid.set_logodds(-3, 5, 2.0f);
  grid.set_logodds(70, -1, -1.0f);
  const CellBox box{-5, -2, 72, 6};
  std::vector<float> values(box.area());
  grid.read_region(box, values.data(), -99.0f);
  auto at = [&](int cx, int cy) { return values[box.offset(cx, cy)]; };
  EXPECT_FLOAT_EQ(at(-3, 5), 2.0f);
  EXPECT_FLOAT_EQ(at(70, -1), -1.0f);
  EXPECT_FLOAT_EQ(at(-4, 5), 0.0f);    // allocated tile, untouched cell
  OccupancyGrid copy;
  copy.write_region(box, values.data());
  EXPECT_FLOAT_EQ(copy.logodds(-3, 5), 2.0f);
  EXPECT_FLOAT_EQ(copy.logodds(70, -1), -1.0f);
}

TEST(OccupancyGrid, PclCloudGivesTheSameGridAsAnArray) {
  const std::vector<Segment> room = {{{-2, -2}, {-2, 2}}, {{2, -2}, {2, 2}}, {{-2, 2}, {2, 2}}, {{-2, -2}, {2, -2}}};
  const PointsXYZ points = planar_scan({0.3, 0.1}, room, {{{1.0, 0.5}, 0.3}});
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    cloud.push_back(pcl::PointXYZ(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)),
                                  static_cast<float>(points(i, 2))));
  }
  OccupancyGrid from_array, from_cloud;
  const IntegrateStats a = from_array.integrate(points, sensor_pose({0.3, 0.1}), {});
  const IntegrateStats b = integrate_cloud(from_cloud, cloud, sensor_pose({0.3, 0.1}), {});
  EXPECT_EQ(a.cells_free, b.cells_free);
  EXPECT_EQ(a.cells_occupied, b.cells_occupied);
  for (int cy = -45; cy <= 45; ++cy) {
    for (int cx = -45; cx <= 45; ++cx) ASSERT_EQ(from_array.logodds(cx, cy), from_cloud.logodds(cx, cy));
  }
}

TEST(OccupancyGrid, ASensorOrATrackBeyondTheGridsReachIsRefusedAndChangesNothing) {
  // Found by fuzzing the navigator: a sensor 1e300 m out overflowed the cell index and
  // asked for the memory of a scan window there.
  OccupancyGrid grid;
  grid.integrate(single_point(2.0, 0.01), sensor_pose({0, 0}), {});
  const Eigen::Vector2i wall = grid.cell_of({2.0, 0.01});
  const float before = grid.logodds(wall.x(), wall.y());
  for (const double far : {1e300, -1e9, std::nan("")}) {
    EXPECT_THROW(grid.integrate(single_point(2.0, 0.01), sensor_pose({far, 0.0}), {}), std::invalid_argument) << far;
    EXPECT_THROW(grid.integrate(single_point(2.0, 0.01), sensor_pose({0.0, 0.0}), {Track{1, {0.0, far}, {0, 0}, 0.3}}),
                 std::invalid_argument)
        << far;
  }
  EXPECT_THROW(grid.integrate(single_point(2.0, 0.01), sensor_pose({0, 0}), {Track{1, {1.0, 1.0}, {0, 0}, 1e300}}),
               std::invalid_argument);
  EXPECT_FLOAT_EQ(grid.logodds(wall.x(), wall.y()), before);
  EXPECT_GT(grid.reach(), 5e7);  // at 0.05 m: about 53,700 km
  grid.integrate(single_point(2.0, 0.01), sensor_pose({1e6, 0.0}), {});  // far, but within reach
}

TEST(OccupancyGrid, ASensorPoseWhoseRotationIsNoRotationIsRefusedAndChangesNothing) {
  // Found by fuzzing: a NaN in the rotation reached a float-to-int conversion as a NaN bearing.
  OccupancyGrid grid;
  grid.integrate(single_point(2.0, 0.01), sensor_pose({0, 0}), {});
  const Eigen::Vector2i wall = grid.cell_of({2.0, 0.01});
  const float before = grid.logodds(wall.x(), wall.y());
  Eigen::Isometry3d nan_rotation = sensor_pose({0, 0});
  nan_rotation.linear()(0, 1) = std::nan("");
  Eigen::Isometry3d scaled = sensor_pose({0, 0});
  scaled.linear() *= 2.0;
  for (const Eigen::Isometry3d& pose : {nan_rotation, scaled}) {
    EXPECT_THROW(grid.integrate(single_point(2.0, 0.01), pose, {}), std::invalid_argument);
  }
  EXPECT_FLOAT_EQ(grid.logodds(wall.x(), wall.y()), before);
  Eigen::Isometry3d rounded = sensor_pose({0, 0});  // a rotation from float data
  rounded.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix().cast<float>().cast<double>();
  grid.integrate(single_point(2.0, 0.01), rounded, {});
}

TEST(OccupancyGrid, ASensorFarAboveAnyMapIsRefused) {
  // Found by fuzzing: a sensor 3e9 m up overflowed a slab index (under UBSan). Points near
  // float's maximum, which overflowed the rotation into NaN bearings, are in the fuzz corpus.
  OccupancyGrid grid;
  EXPECT_THROW(grid.integrate(single_point(2.0, 0.01), sensor_pose({0, 0}, 3e9), {}), std::invalid_argument);
  grid.integrate(single_point(2.0, 0.01), sensor_pose({0, 0}, 30.0), {});  // a drone's height is fine
}

TEST(OccupancyGrid, RejectsBadConfigAndTracks) {
  GridConfig config;
  config.l_free = 0.3;
  try {
    OccupancyGrid grid(config);
    FAIL() << "accepted l_free > 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grid.l_free = 0.3"), std::string::npos) << e.what();
  }
  OccupancyGrid grid;
  const Tracks bad = {Track{3, {std::nan(""), 0.0}, {0, 0}, 0.3}};
  EXPECT_THROW(grid.update_tracks(bad), std::invalid_argument);
}

}  // namespace
}  // namespace memnav

namespace memnav {
namespace {

PointsXYZ ring(double radius, int n) {
  PointsXYZ p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = (i + 0.5) * 2.0 * M_PI / n;
    p.row(i) << radius * std::cos(a), radius * std::sin(a), 0.0;
  }
  return p;
}

// A grid that has seen walls all round at 2 m; `wall` gets one of their cells.
OccupancyGrid walled_in(const GridConfig& config, Eigen::Vector2i* wall) {
  OccupancyGrid grid(config);
  for (int k = 0; k < 5; ++k) grid.integrate(ring(2.0, 2000), sensor_pose({0.01, 0.01}), {});
  *wall = grid.cell_of({0.01 + 2.0 * std::cos(0.3), 0.01 + 2.0 * std::sin(0.3)});
  return grid;
}

TEST(OccupancyGrid, ABlockedSensorClearsNothing) {
  // Scans in which something stands over the sensor (every return nearer than min_range,
  // as from inside a person's cylinder): the walls stay.
  GridConfig config;
  Eigen::Vector2i wall;
  OccupancyGrid grid = walled_in(config, &wall);
  ASSERT_TRUE(grid.occupied(wall.x(), wall.y()));
  IntegrateStats stats;
  for (int k = 0; k < 20; ++k) stats = grid.integrate(ring(0.1, 2000), sensor_pose({0.01, 0.01}), {});
  EXPECT_EQ(stats.scan.beams_blocked, static_cast<std::size_t>(config.num_beams));
  EXPECT_EQ(stats.cells_free, 0u);
  EXPECT_TRUE(grid.occupied(wall.x(), wall.y()));
}

TEST(OccupancyGrid, ABlindedSensorClearsNothingButOneSeeingOnlyFloorClears) {
  Eigen::Vector2i wall;
  OccupancyGrid grid = walled_in(GridConfig{}, &wall);
  ASSERT_TRUE(grid.occupied(wall.x(), wall.y()));
  // No return at all (a person's cylinder around the LiDAR drops every return below its
  // minimum range before the driver reports it): blinded, the walls stay.
  IntegrateStats stats;
  for (int k = 0; k < 20; ++k) stats = grid.integrate(PointsXYZ(0, 3), sensor_pose({0.01, 0.01}), {});
  EXPECT_TRUE(stats.scan.blinded);
  EXPECT_EQ(stats.cells_free, 0u);
  EXPECT_TRUE(grid.occupied(wall.x(), wall.y()));
  // Floor returns all round and nothing in the band: the sensor sees open space, which
  // clears where its rays crossed the band (the slabs above the sensor, which no ray of
  // this scan reached, take no part).
  const PointsXYZ floor = test::floor_rings(-M_PI, M_PI, 1000);
  for (int k = 0; k < 20; ++k) stats = grid.integrate(floor, sensor_pose({0.01, 0.01}), {});
  EXPECT_FALSE(stats.scan.blinded);
  EXPECT_GT(stats.scan.seeing, 1000u);
  EXPECT_FALSE(grid.occupied(wall.x(), wall.y()));
}

// `n` planar returns `radius` [m] from the sensor, evenly over bearings [from, to) [rad].
PointsXYZ arc(double radius, double from, double to, int n) {
  PointsXYZ p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = from + (to - from) * i / n;
    p.row(i) << radius * std::cos(a), radius * std::sin(a), 0.0;
  }
  return p;
}

TEST(OccupancyGrid, FewReturnsAreOpenSpaceUnlessMoreStandNearerThanMinRange) {
  // A planar LiDAR in a hall: ten returns from a pillar 4 m away, nothing else within range.
  // Open space, not a blinded sensor: the beams without a return clear (the wall the robot
  // remembers at 2 m, which this scan does not see, goes).
  Eigen::Vector2i wall;
  OccupancyGrid grid = walled_in(GridConfig{}, &wall);
  ASSERT_TRUE(grid.occupied(wall.x(), wall.y()));
  const PointsXYZ pillar = arc(4.0, -2.0, -1.9, 10);
  IntegrateStats stats;
  for (int k = 0; k < 20; ++k) stats = grid.integrate(pillar, sensor_pose({0.01, 0.01}), {});
  EXPECT_FALSE(stats.scan.blinded);
  EXPECT_EQ(stats.scan.seeing, 10u);
  EXPECT_FALSE(grid.occupied(wall.x(), wall.y()));
  // The same ten returns beside a hundred nearer than min_range (something over the
  // sensor hides the rest): blinded, the wall stays.
  grid = walled_in(GridConfig{}, &wall);
  PointsXYZ covered(110, 3);
  covered << pillar, arc(0.1, -M_PI, M_PI, 100);
  for (int k = 0; k < 20; ++k) stats = grid.integrate(covered, sensor_pose({0.01, 0.01}), {});
  EXPECT_TRUE(stats.scan.blinded);
  EXPECT_EQ(stats.scan.covering, 100u);
  EXPECT_TRUE(grid.occupied(wall.x(), wall.y()));
}

TEST(OccupancyGrid, BeamsNoRayCoveredClearNothingWhenAskedFor) {
  // Floor returns over half the circle only (bearings below 0), as a de-skewed sweep leaves
  // a sector uncovered: asked for, only the covered half clears; by default the empty beams
  // of the other half clear to max_range as well.
  const PointsXYZ half = test::floor_rings(-M_PI, 0.0, 1000);
  auto wall_at = [](double bearing) {
    return Vec2(0.01 + 2.0 * std::cos(bearing), 0.01 + 2.0 * std::sin(bearing));
  };
  for (const bool empty_beams_clear : {false, true}) {
    Eigen::Vector2i unused;
    OccupancyGrid grid = walled_in(GridConfig{}, &unused);
    const Eigen::Vector2i covered = grid.cell_of(wall_at(-0.3 - M_PI / 2));
    const Eigen::Vector2i uncovered = grid.cell_of(wall_at(0.3 + M_PI / 2));
    ASSERT_TRUE(grid.occupied(covered.x(), covered.y()) && grid.occupied(uncovered.x(), uncovered.y()));
    IntegrateStats stats;
    for (int k = 0; k < 20; ++k) stats = grid.integrate(half, sensor_pose({0.01, 0.01}), {}, empty_beams_clear);
    EXPECT_FALSE(grid.occupied(covered.x(), covered.y()));
    EXPECT_EQ(grid.occupied(uncovered.x(), uncovered.y()), !empty_beams_clear);
    const std::size_t half_beams = static_cast<std::size_t>(GridConfig{}.num_beams / 2);
    EXPECT_EQ(stats.scan.beams_unseen, empty_beams_clear ? 0u : half_beams);
  }
}

// The grid of a robot 1 m tall under the column rule (the defaults, with `slabs` slabs).
GridConfig tall_robot(int slabs = 4) {
  GridConfig config;
  config.z_max = 1.0;
  config.z_slabs = slabs;
  return config;
}

// A 16-ring LiDAR of +-15 degrees, 0.5 m up, as the simulator's.
std::vector<double> sixteen_rings() { return test::ring_elevations(16, -15.0 * M_PI / 180.0, 15.0 * M_PI / 180.0); }

Eigen::Isometry3d pose_at(const Vec3& sensor) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = sensor;
  return pose;
}

TEST(OccupancyGrid, AShelfBoardSeenFromBelowIsKept) {
  // A board 0.70-0.76 m up (x in [1, 1.3]), below the robot's 1 m top, a wall behind it.
  const std::vector<test::Box> scene = {{{1.0, -0.6, 0.70}, {1.3, 0.6, 0.76}}, {{5.0, -5.0, 0.0}, {5.1, 5.0, 2.5}}};
  for (const int slabs : {4, 1}) {
    OccupancyGrid grid(tall_robot(slabs));
    // Approaching, the upper rings meet the board's front face and underside: it is seen.
    for (const double x : {-3.0, -2.5, -2.0, -1.5, -1.0}) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 sensor(x, 0.01, 0.5);
        grid.integrate(test::box_scan(sensor, scene, sixteen_rings()), pose_at(sensor), {});
      }
    }
    const Eigen::Vector2i edge = grid.cell_of({1.02, 0.01});
    ASSERT_TRUE(grid.occupied(edge.x(), edge.y())) << slabs << " slabs";
    // 0.5 m from its edge the rays pass under the front of the board: the lowest of them
    // proves the floor free, but no ray reaches the heights above the board there.
    for (int k = 0; k < 30; ++k) {
      const Vec3 sensor(0.5, 0.01, 0.5);
      grid.integrate(test::box_scan(sensor, scene, sixteen_rings()), pose_at(sensor), {});
    }
    // The planar rule clears up to each beam's nearest return, the board's underside 0.75 m
    // away, and so erases the board's front; the column rule keeps it.
    EXPECT_EQ(grid.occupied(edge.x(), edge.y()), slabs > 1) << slabs << " slabs";
    // Beside the board, open floor the rays saw at every height is cleared.
    const Eigen::Vector2i open = grid.cell_of({2.5, 2.0});
    EXPECT_LT(grid.logodds(open.x(), open.y()), 0.0f) << slabs << " slabs";
  }
}

TEST(OccupancyGrid, APersonsRemnantInOpenSpaceIsClearedByTheRaysThatSawNothing) {
  // A person without a track marks their front (x = 1.5). Then they are gone. A wall 4 m
  // behind the robot, as other people do, makes some ray of every scan cross the band's top
  // slab, so the column rule asks each beam for a ray across it: over open floor only a
  // ray that saw nothing gives one.
  const test::Box person{{1.5, -0.15, 0.0}, {1.8, 0.15, 1.7}};
  const test::Box wall_behind{{-4.1, -5.0, 0.0}, {-4.0, 5.0, 2.5}};
  const Vec3 sensor(0.0, 0.01, 0.5);
  for (const bool no_returns : {true, false}) {
    const GridConfig config = tall_robot();
    OccupancyGrid grid(config);
    // Rays that saw nothing at the grid's max_range: the level rings' reach the band there.
    auto scan = [&](const std::vector<test::Box>& boxes) {
      return test::box_scan(sensor, boxes, sixteen_rings(), 1440, config.max_range, no_returns);
    };
    for (int k = 0; k < 3; ++k) grid.integrate(scan({person, wall_behind}), pose_at(sensor), {});
    const Eigen::Vector2i face = grid.cell_of({1.52, 0.01});
    ASSERT_TRUE(grid.occupied(face.x(), face.y())) << no_returns;
    IntegrateStats stats;
    for (int k = 0; k < 10; ++k) stats = grid.integrate(scan({wall_behind}), pose_at(sensor), {});
    ASSERT_GT(stats.cells_occupied, 0u);  // the wall behind
    EXPECT_EQ(grid.occupied(face.x(), face.y()), !no_returns) << no_returns;
    if (no_returns) {
      EXPECT_LT(grid.logodds(face.x(), face.y()), 0.0f);
      EXPECT_GT(stats.scan.no_return, 0u);
      // They mark nothing: no cell short of the wall behind is occupied, none at max_range
      // where the level rings' points lie in the band.
      int occupied = 0;
      const Eigen::Vector2i lo = grid.cell_of({-3.9, -config.max_range}), hi = grid.cell_of({config.max_range, config.max_range});
      for (int cy = lo.y(); cy <= hi.y(); ++cy) {
        for (int cx = lo.x(); cx <= hi.x(); ++cx) occupied += grid.occupied(cx, cy);
      }
      EXPECT_EQ(occupied, 0);
    }
  }
}

TEST(OccupancyGrid, ADoorwayUnderALintelClears) {
  // A wall at x = 3 with a 1.2 m door, its lintel from 2.0 m up (above the band), and a wall
  // behind. The doorway's cells were once occupied (a closed door, say).
  const std::vector<test::Box> scene = {{{3.0, -5.0, 0.0}, {3.1, -0.6, 2.5}},
                                        {{3.0, 0.6, 0.0}, {3.1, 5.0, 2.5}},
                                        {{3.0, -0.6, 2.0}, {3.1, 0.6, 2.5}},
                                        {{8.0, -5.0, 0.0}, {8.1, 5.0, 2.5}}};
  OccupancyGrid grid(tall_robot());
  const Eigen::Vector2i door = grid.cell_of({3.05, 0.01});
  grid.set_logodds(door.x(), door.y(), 3.0f);
  for (int k = 0; k < 10; ++k) {
    const Vec3 sensor(0.0, 0.01, 0.5);
    grid.integrate(test::box_scan(sensor, scene, sixteen_rings()), pose_at(sensor), {});
  }
  EXPECT_FALSE(grid.occupied(door.x(), door.y()));
  EXPECT_LT(grid.logodds(door.x(), door.y()), 0.0f);
  // The jambs stay.
  const Eigen::Vector2i jamb = grid.cell_of({3.05, 1.0});
  EXPECT_TRUE(grid.occupied(jamb.x(), jamb.y()));
}

}  // namespace
}  // namespace memnav
