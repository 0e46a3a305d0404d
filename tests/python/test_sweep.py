"""A scan swept while the robot turns, de-skewed by the navigator."""

import numpy as np
import pytest

import memnav
from memnav import _core
from memnav.config import MemnavConfig
from memnav.sweep import Sweep, deskewed

WALL = _core.PolygonWorld([_core.Prism(np.array([[3.0, -30.0], [3.2, -30.0], [3.2, 30.0], [3.0, 30.0]]), 0.0, 3.0)])
PERIOD = 0.1  # s, a 10 Hz LiDAR


def turning_sweep(omega=2.0, v=0.5, steps=3):
    """The default LiDAR (without range noise) swept over one period from the origin while
    driving at v [m/s] and turning at omega [rad/s], through the poses of `steps` control
    instants, as the runner gives them; and the sensor's end pose."""
    sim = MemnavConfig().replace("sim.lidar_range_noise", 0.0).sim
    states = [_core.UnicycleState(0.0, 0.0, 0.0)]
    for _ in range(steps - 1):
        states.append(_core.unicycle_step(states[-1], _core.Command(v, omega), PERIOD / (steps - 1)))
    poses = [_core.Pose2(np.array([s.x, s.y]), s.theta) for s in states]
    scan = _core.Lidar(sim.lidar_config()).sweep(WALL, [], [], poses, PERIOD, _core.Rng(0))
    end = memnav.pose_matrix(states[-1].x, states[-1].y, sim.lidar_height, states[-1].theta)
    start = memnav.pose_matrix(0.0, 0.0, sim.lidar_height, 0.0)
    return scan, Sweep(np.asarray(scan.time), start, 0.0), end


def wall_error(points, end_pose, kind):
    """Largest distance [m] of the returns (``kind`` per point) that hit the wall's face
    from the plane x = 3."""
    world = points @ end_pose[:3, :3].T + end_pose[:3, 3]
    returned = np.asarray(kind) != int(_core.HitKind.NOTHING)
    on_wall = (world[:, 0] > 2.0) & (world[:, 2] > 0.05) & returned  # off the floor
    assert on_wall.sum() > 1000
    return np.abs(world[on_wall, 0] - 3.0).max()


def test_a_wall_seen_while_turning_at_2_rad_s_lands_within_2_cm_of_where_it_is():
    scan, sweep, end = turning_sweep()
    assert wall_error(deskewed(scan.points, end, PERIOD, sweep), end, scan.kind) < 0.02
    # Taken as one instant at the sweep's end, the same returns lie up to metres off.
    assert wall_error(scan.points, end, scan.kind) > 0.3


def test_the_navigator_maps_the_de_skewed_wall():
    scan, sweep, end = turning_sweep()

    def occupied_off_the_wall(sweep_given):
        nav = memnav.Navigator(MemnavConfig().replace("perception.mode", "external"))
        nav.update_scan(scan.points, end, PERIOD, sweep=sweep_given)
        grid = nav.grid.to_array()
        xs = grid.origin[0] + (np.nonzero(grid.logodds > 0)[1] + 0.5) * grid.resolution
        return np.count_nonzero((xs < 2.8) | (xs > 3.4)), xs.size

    off, total = occupied_off_the_wall(sweep)
    assert total > 50 and off == 0
    assert occupied_off_the_wall(None)[0] > 20


def test_a_bad_sweep_is_a_clear_error():
    scan, sweep, end = turning_sweep()
    with pytest.raises(ValueError, match="stamps for"):
        deskewed(scan.points[:10], end, PERIOD, sweep)
    with pytest.raises(ValueError, match="between"):
        deskewed(scan.points, end, PERIOD, Sweep(sweep.point_stamps + 1.0, sweep.start_pose, 0.0))
    with pytest.raises(ValueError, match="before"):
        deskewed(scan.points, end, 0.0, sweep)


def test_the_navigator_tracks_a_person_walking_through_the_sweeps_seam():
    # The sweep starts and ends straight behind the robot, at rest here. A person walking up
    # behind it at 1.6 m/s is seen half at the sweep's start and half 0.16 m nearer at its
    # end; the navigator hands the perception each return's lag, and the person is tracked
    # where they are at every scan's stamp.
    sim = MemnavConfig().sim
    lidar = _core.Lidar(sim.lidar_config())
    pose = memnav.pose_matrix(0.0, 0.0, sim.lidar_height, 0.0)
    body_config = sim.person_body_config()
    nav = memnav.Navigator(MemnavConfig().replace("perception.mode", "lidar"))
    velocity = np.array([1.6, 0.0])
    errors = []
    for k in range(20):
        stamp = PERIOD * (k + 1)
        centre = np.array([-4.5, 0.05]) + velocity * stamp
        body = _core.person_body(centre, 0.3, 1.7, velocity, 2.0 * stamp, 1, body_config)
        scan = lidar.sweep(WALL, body, [velocity] * len(body), [_core.Pose2(np.zeros(2), 0.0)], PERIOD,
                           _core.Rng(k))
        update = nav.update_scan(scan.points, pose, stamp, sweep=Sweep(np.asarray(scan.time) + stamp - PERIOD,
                                                                       pose, stamp - PERIOD))
        if k >= 5:  # published from the confirm_hits-th detection on
            errors.append(min((np.linalg.norm(np.asarray(t.position) - centre) for t in update.tracks), default=np.inf))
    assert max(errors) < 0.2
