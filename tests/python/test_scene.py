"""Scene extraction through the Python API, on grids built from scans."""

import numpy as np
import pytest

import memnav
from conftest import planar_scan, sensor_pose


def build_grid(walls, discs=(), robot=(0.0, 0.0), scans=3, tracks=None):
    grid = memnav.OccupancyGrid()
    for _ in range(scans):
        grid.integrate(planar_scan(robot, walls, discs), sensor_pose(*robot), tracks)
    return grid


def test_room_with_a_person_gives_environment_and_dynamic_sets(room_walls):
    person = ((1.5, -1.0), 0.3)
    tracks = [memnav.Track(5, person[0], (0.4, 0.0), 0.3)]
    grid = build_grid(room_walls, [person], tracks=tracks)
    extractor = memnav.SceneExtractor(memnav.SceneConfig(n_s=120))
    assert extractor.eps == pytest.approx(0.5)  # 2 x robot radius
    scene = extractor.extract(grid, (0.0, 0.0), tracks)
    assert len(scene.environment) == 1  # the room's walls, open where the person shadows them
    assert [s.track_id for s in scene.dynamic] == [5]
    for s in scene.environment + scene.dynamic:
        assert s.points.shape == (120, 2)
        assert np.all(np.isfinite(s.points))
    # Dynamic points are within r_dyn of the track; environment points are not.
    d_dyn = np.hypot(*(scene.dynamic[0].boundary - person[0]).T)
    assert d_dyn.max() <= 0.5 + 1e-9
    for s in scene.environment:
        assert np.hypot(*(s.boundary - person[0]).T).min() > 0.5
    # Contours are closed loops in metres around the structure.
    assert len(scene.contours) == len(scene.contour_cluster) >= 2


def test_without_tracks_the_person_is_an_environment_cluster(room_walls):
    grid = build_grid(room_walls, [((1.5, -1.0), 0.3)])
    scene = memnav.SceneExtractor().extract(grid, (0.0, 0.0))
    assert len(scene.environment) == 2 and not scene.dynamic


def test_r_proc_crops_and_extraction_is_deterministic(room_walls):
    grid = build_grid(room_walls)
    small = memnav.SceneExtractor(memnav.SceneConfig(r_proc=2.0)).extract(grid, (0.0, 0.0))
    assert small.stats.occupied_cells == 0
    big = memnav.SceneExtractor()
    a, b = big.extract(grid, (0.0, 0.0)), big.extract(grid, (0.0, 0.0))
    assert a.stats.occupied_cells > 0
    np.testing.assert_array_equal(a.environment[0].points, b.environment[0].points)
    for s in a.environment:
        assert np.hypot(*s.boundary.T).max() <= 5.0 + grid.resolution


def test_boundary_points_are_distinct_on_a_cluttered_map():
    from memnav.io import load_ros_map
    from memnav.sim.scenarios import load_world

    grid = load_ros_map(load_world("hospital").map_yaml)
    scene = memnav.SceneExtractor().extract(grid, (-8.5, -12.0))
    assert scene.stats.clusters >= 3
    for s in scene.environment:
        assert len(np.unique(s.boundary, axis=0)) == len(s.boundary)
        assert s.points.shape == (200, 2)


def test_bad_robot_position_is_rejected(room_walls):
    with pytest.raises(ValueError, match="robot_xy"):
        memnav.SceneExtractor().extract(build_grid(room_walls), (np.nan, 0.0))
