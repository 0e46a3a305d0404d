"""The occupancy grid through its Python API."""

import numpy as np
import pytest

import memnav
from conftest import planar_scan, sensor_pose


def test_integrate_marks_walls_and_clears_free_space(room_walls):
    grid = memnav.OccupancyGrid()
    stats = grid.integrate(planar_scan((0.3, 0.1), room_walls), sensor_pose(0.3, 0.1))
    assert stats.scan.beams_hit == grid.config.num_beams
    assert stats.cells_occupied > 0 and stats.cells_free > stats.cells_occupied
    assert grid.occupied(3.01, 0.0) and grid.occupied(-3.01, 1.0)
    assert not grid.occupied(1.0, 1.0)
    assert grid.logodds(1.0, 1.0) == pytest.approx(grid.config.l_free)
    assert grid.logodds(10.0, 10.0) == grid.config.l_init  # never seen


def test_nan_and_inf_points_are_dropped_and_counted(room_walls):
    points = planar_scan((0.0, 0.0), room_walls)
    bad = points.copy()
    bad[::10, 0] = np.nan
    bad[5::10, 2] = np.inf
    bad[7::10, 1] = -np.inf
    n_bad = int(np.count_nonzero(~np.isfinite(bad).all(axis=1)))
    clean = memnav.OccupancyGrid()
    dirty = memnav.OccupancyGrid()
    clean.integrate(points[np.isfinite(bad).all(axis=1)], sensor_pose(0, 0))
    stats = dirty.integrate(bad, sensor_pose(0, 0))
    assert stats.scan.non_finite == n_bad
    assert stats.scan.points_in == len(bad)
    np.testing.assert_array_equal(clean.to_array().logodds, dirty.to_array().logodds)


def test_an_empty_scan_is_a_blinded_sensor_unless_told_otherwise():
    grid = memnav.OccupancyGrid()
    for empty in (np.zeros((0, 3)), []):
        stats = grid.integrate(empty, sensor_pose(0, 0))
        assert stats.scan.points_in == 0 and stats.scan.blinded
        assert stats.cells_free == 0 and stats.cells_occupied == 0
    # With min_scan_points = 0 an empty scan is open space: it clears out to max range.
    grid = memnav.OccupancyGrid(memnav.GridConfig(min_scan_points=0))
    stats = grid.integrate(np.zeros((0, 3)), sensor_pose(0, 0))
    assert not stats.scan.blinded and stats.scan.beams_clear == grid.config.num_beams
    assert grid.logodds(5.0, 0.01) < 0
    assert grid.logodds(11.0, 0.01) == grid.config.l_init


def test_height_band_drops_floor_and_ceiling_in_world_frame():
    # The sensor is tilted down 10 degrees: a point at 3 m straight ahead in the sensor
    # frame lies 0.52 m below the sensor, i.e. at world z ~ 0 (the floor).
    pose = memnav.pose_matrix(0, 0, 0.5, yaw=0.0, pitch=np.radians(10))
    points = np.array([[3.0, 0.0, 0.0], [3.0, 0.0, 0.6], [3.0, 0.0, 2.5]])
    stats = memnav.OccupancyGrid().integrate(points, pose)
    assert stats.scan.out_of_band == 2
    assert stats.scan.used == 1


def test_tracks_in_every_accepted_form_vacate_the_same_cells():
    person = (2.0, 0.0)
    grids = []
    for tracks in ([memnav.Track(1, person, (0.0, 0.0), 0.35)], np.array([[2.0, 0.0, 0.35]]),
                   [[2.0, 0.0, 0.0, 0.0, 0.35]]):
        grid = memnav.OccupancyGrid()
        for _ in range(5):
            grid.integrate(planar_scan((0, 0), discs=[(person, 0.3)]), sensor_pose(0, 0), tracks)
        assert grid.occupied(1.71, 0.003)
        stats = grid.integrate(planar_scan((0, 0)), sensor_pose(0, 0), None)
        assert stats.cells_vacated > 0
        assert not grid.occupied(1.71, 0.003)
        grids.append(grid.to_array().logodds)
    np.testing.assert_array_equal(grids[0], grids[1])
    np.testing.assert_array_equal(grids[0], grids[2])


@pytest.mark.parametrize("tracks, message", [
    (np.array([[1.0, np.nan, 0.3]]), "track 0: position must be finite"),
    (np.array([[1.0, 0.0, -0.3]]), "track 0: radius must be >= 0"),
    (np.zeros((2, 4)), "shape"),
    (["person"], "Track"),
])
def test_bad_tracks_are_rejected(tracks, message):
    with pytest.raises((ValueError, TypeError), match=message):
        memnav.OccupancyGrid().integrate(np.zeros((0, 3)), sensor_pose(0, 0), tracks)


@pytest.mark.parametrize("points, pose, message", [
    (np.zeros((4, 2)), np.eye(4), r"shape \(N, 3\)"),
    (np.zeros((4, 3)), np.eye(3), "4x4"),
    (np.zeros((4, 3)), np.diag([2.0, 1.0, 1.0, 1.0]), "rigid"),
    (np.zeros((4, 3)), np.full((4, 4), np.nan), "NaN"),
])
def test_bad_scan_input_is_rejected(points, pose, message):
    with pytest.raises(ValueError, match=message):
        memnav.OccupancyGrid().integrate(points, pose)


def test_grid_grows_in_tiles_and_keeps_what_it_saw():
    grid = memnav.OccupancyGrid(memnav.GridConfig(max_range=3.0, min_scan_points=0))  # empty scans clear
    assert grid.num_tiles == 0 and grid.bounds().empty
    grid.integrate(np.zeros((0, 3)), sensor_pose(0.1, 0.1))
    first = grid.num_tiles
    grid.integrate(np.zeros((0, 3)), sensor_pose(40.0, -25.0))
    assert grid.num_tiles > first
    assert grid.logodds(1.0, 1.0) < 0 and grid.logodds(41.0, -25.0) < 0
    dense = grid.to_array()
    assert dense.logodds.shape[1] * grid.resolution > 40.0
    assert not dense.known.all()  # tiles between the two places were never allocated
    assert grid.memory_bytes >= grid.num_tiles * 64 * 64 * 4


def test_write_array_round_trip():
    grid = memnav.OccupancyGrid()
    values = np.full((3, 4), np.nan, dtype=np.float32)
    values[1, 2] = 2.5
    values[0, 0] = -9.0  # clamped to l_min
    grid.write_array(values, x_min=-70, y_min=5)
    assert grid.core.logodds(-68, 6) == pytest.approx(2.5)
    assert grid.core.logodds(-70, 5) == pytest.approx(grid.config.l_min)
    assert grid.num_tiles == 1  # both cells lie in tile (-2, 0); NaN entries allocate nothing
