"""Sensor faults: the navigator never drives on a view of the world that has stopped
updating, and refuses stamps that go back in time, leaving its state as it was."""

import logging

import numpy as np
import pytest

import memnav
from memnav import _core
from memnav.config import ConfigError, MemnavConfig
from memnav.io.ros_map import RosMap, read_ros_map, write_ros_map
from memnav.sim.runner import control_steps_per_scan
from memnav.sim.world import SimWorld
from memnav.vision import SimSegmenter

DT = 0.05   # control period [s], the default control.dt
GOAL = (2.5, 0.0)


def drive(nav, scan, walls, t_from, t_to, state, last, scans=True, tracks=False):
    """Runs control periods from ``t_from`` to ``t_to`` [s] on the unicycle ``state``,
    scanning at 10 Hz when ``scans`` (and giving empty tracks with each scan when
    ``tracks``); returns (stamp, command) per period and the state and last command."""
    out = []
    for k in range(int(round(t_from / DT)), int(round(t_to / DT))):
        t = k * DT
        if scans and k % 2 == 0:
            if tracks:
                nav.update_tracks([], t)
            nav.update_scan(scan((state.x, state.y), walls), memnav.pose_matrix(state.x, state.y, 0.5, state.theta), t)
        cmd = nav.control((state.x, state.y, state.theta), (last.v, last.omega), GOAL, t)
        out.append((t, cmd))
        last = _core.Command(cmd.v, cmd.omega)
        state = _core.unicycle_step(state, last, DT)
    return out, state, last


def test_a_lidar_gap_brakes_the_robot_to_a_stop_and_it_drives_on_when_scans_return(scan, room_walls, caplog):
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}})
    nav = memnav.Navigator(cfg)
    state, last = _core.UnicycleState(-2.5, 0.0, 0.0), _core.Command(0.0, 0.0)
    before, state, last = drive(nav, scan, room_walls, 0.0, 1.0, state, last)
    assert all(c.fault is None for _, c in before) and last.v > 0.5  # driving toward the goal
    with caplog.at_level(logging.INFO, logger="memnav.navigator"):
        gap, state, last = drive(nav, scan, room_walls, 1.0, 3.0, state, last, scans=False)
        after, state, last = drive(nav, scan, room_walls, 3.0, 3.5, state, last)

    last_scan = 0.9
    faulty = [(t, c) for t, c in gap if c.fault is not None]
    assert [t for t, _ in gap if t - last_scan > cfg.control.sensor_timeout + 1e-6] == [t for t, _ in faulty]
    assert all(c.outcome == _core.ControlOutcome.BRAKING and "no scan" in c.fault for _, c in faulty)
    # Braking at the deceleration limit: never faster, and stopped within v / a_max + 0.1 s.
    speeds = [c.v for _, c in gap]
    a_max = cfg.robot.accel_max
    assert np.all(np.abs(np.diff(speeds)) <= a_max * DT + 1e-9)
    t_fault = faulty[0][0]
    v_fault = gap[[t for t, _ in gap].index(t_fault) - 1][1].v  # the speed the robot had when it began to brake
    assert v_fault > 0.5
    assert all(c.v == 0.0 and c.omega == 0.0 for t, c in faulty if t >= t_fault + v_fault / a_max + 0.1)
    # Scans again: the controller steers at once, and the robot speeds up toward the goal.
    assert all(c.fault is None and c.outcome != _core.ControlOutcome.BRAKING for _, c in after)
    assert after[-1][1].v > 0.2
    said = [r for r in caplog.records if r.name == "memnav.navigator"]
    assert [r.levelno for r in said] == [logging.WARNING, logging.INFO]  # once each way, not every step


def test_tracks_that_stop_coming_brake_the_robot(scan, room_walls):
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}})
    nav = memnav.Navigator(cfg)
    state, last = _core.UnicycleState(-2.5, 0.0, 0.0), _core.Command(0.0, 0.0)
    _, state, last = drive(nav, scan, room_walls, 0.0, 1.0, state, last, tracks=True)
    # Scans go on, but the people tracker has stopped: the robot is blind to people.
    gap, _, _ = drive(nav, scan, room_walls, 1.0, 2.5, state, last)
    faulty = [t for t, c in gap if c.fault is not None]
    assert faulty and faulty[0] == pytest.approx(0.9 + cfg.control.sensor_timeout + DT)
    assert all("no tracks" in c.fault and c.outcome == _core.ControlOutcome.BRAKING for t, c in gap if t in faulty)
    assert gap[-1][1].v == 0.0


def test_old_tracks_are_not_moved_on_for_ever(scan, room_walls):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    nav.update_tracks([memnav.Track(1, (1.0, 0.0), (1.0, 0.0), 0.3)], 0.0)
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    moved = nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.4).tracks
    assert len(moved) == 1 and moved[0].position == pytest.approx((1.4, 0.0))
    # Two seconds on, the person is not guessed 2 m along: the scan's vacate reset and the
    # fields take no people rather than invented ones (and control brakes).
    assert nav.update_scan(scan((0.0, 0.0), room_walls), here, 2.0).tracks == []


def test_without_a_tracker_external_mode_drives_on_scans_alone(scan, room_walls):
    # A robot that gives no tracks at all has no people perception, by its own choice.
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    state, last = _core.UnicycleState(-2.5, 0.0, 0.0), _core.Command(0.0, 0.0)
    out, _, last = drive(nav, scan, room_walls, 0.0, 1.5, state, last)
    assert all(c.fault is None for _, c in out) and last.v > 0.5


@pytest.mark.parametrize("bad", [0.1, 0.2, float("nan"), float("inf"), "soon"])
def test_a_scan_stamp_that_is_not_after_the_last_is_refused_and_changes_nothing(scan, room_walls, bad):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}}))
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.2)
    grid, fields, tracks = nav.grid.to_array().logodds.copy(), nav.fields, nav.tracks_stamp
    with pytest.raises(ValueError, match="Navigator.update_scan: stamp"):
        nav.update_scan(scan((1.0, 0.0), room_walls), memnav.pose_matrix(1.0, 0.0, 0.5, 0.0), bad)
    np.testing.assert_array_equal(nav.grid.to_array().logodds, grid)
    assert nav.fields is fields and nav.tracks_stamp == tracks
    nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.3)  # and the next good scan is taken


@pytest.mark.parametrize("far", [1e300, -1e9])
def test_a_sensor_beyond_the_grids_reach_is_refused_and_changes_nothing(scan, room_walls, far):
    # Found by fuzzing (scripts/fuzz.sh): a sensor 1e300 m out made the grid ask for the
    # memory of a scan window there (std::bad_alloc).
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}}))
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.2)
    grid, tracks = nav.grid.to_array().logodds.copy(), nav.tracks_stamp
    with pytest.raises(ValueError, match="beyond the grid's reach"):
        nav.update_scan(scan((0.0, 0.0), room_walls), memnav.pose_matrix(far, 0.0, 0.5, 0.0), 0.3)
    np.testing.assert_array_equal(nav.grid.to_array().logodds, grid)
    assert nav.tracks_stamp == tracks
    nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.3)


def test_stamps_that_are_not_finite_or_go_back_are_refused_everywhere(scan, room_walls):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    nav.update_tracks([], 1.0)
    for bad in (float("nan"), float("inf"), 0.5):
        with pytest.raises(ValueError, match="Navigator.update_tracks: stamp"):
            nav.update_tracks([memnav.Track(1, (1.0, 0.0), (0.0, 0.0), 0.3)], bad)
    assert nav.tracks == [] and nav.tracks_stamp == 1.0
    nav.update_tracks([], 1.0)  # the same stamp again: new tracks for the same instant
    nav.update_scan(scan((0.0, 0.0), room_walls), memnav.pose_matrix(0.0, 0.0, 0.5, 0.0), 1.0)
    nav.control((0.0, 0.0, 0.0), (0.0, 0.0), GOAL, 1.05)
    for bad in (float("nan"), float("-inf"), 1.0):
        with pytest.raises(ValueError, match="Navigator.control: stamp"):
            nav.control((0.0, 0.0, 0.0), (0.0, 0.0), GOAL, bad)
    nav.control((0.0, 0.0, 0.0), (0.0, 0.0), GOAL, 1.05)  # a repeated control stamp is no error

    cams = memnav.Navigator(memnav.MemnavConfig(), segmenter=SimSegmenter())
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="Navigator.update_images: stamp"):
            cams.update_images([], [], bad)


@pytest.mark.parametrize("overrides, message", [
    ({"sim.sensor_rate": 3.0}, "must divide the control rate"),
    ({"sim.sensor_rate": 40.0}, "must divide the control rate"),
    ({"sim.sensor_rate": 2.0}, "shorter than control.sensor_timeout"),
    ({"sim.track_delay": 0.4}, "shorter than control.sensor_timeout"),
])
def test_the_simulator_refuses_timing_it_cannot_keep(overrides, message):
    with pytest.raises(ConfigError, match=message):
        control_steps_per_scan(memnav.MemnavConfig().with_overrides(overrides))
    assert control_steps_per_scan(memnav.MemnavConfig()) == 2
    assert control_steps_per_scan(memnav.MemnavConfig().with_overrides({"sim.sensor_rate": 20.0})) == 1


@pytest.mark.parametrize("track, message", [
    (memnav.Track(4, (float("nan"), 0.0), (0.0, 0.0), 0.3), r"track 4: position must be finite"),
    (memnav.Track(4, (0.0, 0.0), (float("nan"), 0.0), 0.3), r"track 4: velocity must be finite"),
    (memnav.Track(4, (0.0, 0.0), (0.0, float("inf")), 0.3), r"track 4: velocity must be finite"),
    (memnav.Track(4, (0.0, 0.0), (0.0, 0.0), float("nan")), r"track 4: radius must be finite"),
    (memnav.Track(4, (0.0, 0.0), (0.0, 0.0), -0.1), r"track 4: radius must be >= 0"),
])
def test_a_bad_track_is_refused_where_it_comes_in_naming_what_is_wrong(track, message):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    with pytest.raises(ValueError, match=message):
        nav.update_tracks([track], 0.0)
    assert nav.tracks == []
    with pytest.raises(ValueError, match=message):
        memnav.SceneExtractor().extract(memnav.OccupancyGrid(), (0.0, 0.0), [track])
    row = [*track.position, *track.velocity, track.radius]
    with pytest.raises(ValueError, match=message.replace("4", "0")):
        memnav.geometry.as_tracks(np.array([row]))


def _squeeze():
    from memnav.eval.control_scenarios import polyline_fields
    walls = [[(-3.0, -0.27), (8.0, -0.27)], [(-3.0, 0.27), (8.0, 0.27)]]
    return walls, polyline_fields(walls)


def test_an_infeasible_storm_never_drifts_the_robot_into_the_walls():
    # Between two walls nearer than its margins (0.02 m of clearance a side) no command meets
    # the paper's rows on the GPDF distance, which reads the walls nearer than they are, step
    # after step. The least-violation command holds the walls' rows first: the robot backs
    # out along the corridor, within its limits, nearer to neither.
    from memnav.eval.control_scenarios import min_clearance
    from memnav.sim.kinematic import run_kinematic

    walls, fields = _squeeze()
    config = _core.ControllerConfig()
    config.barrier.distance = _core.BarrierDistance.FIELD
    config.barrier.stopping_rows = False
    ep = run_kinematic(_core.McbfController(config), (0.0, 0.0, 0.0), (6.0, 0.0), lambda t: fields, 8.0)
    infeasible = np.array([s == _core.QpStatus.PRIMAL_INFEASIBLE for s in ep.solver_statuses])
    assert infeasible[:90].all()  # a storm of at least 90 steps from the start
    assert min_clearance(ep, walls) >= 0.27 - config.barrier.robot_radius - 1e-3
    between = ep.states[:, 0] >= -3.0  # until it is out of the corridor
    assert not between[-1] and np.abs(ep.states[between, 1]).max() < 0.01
    limits = config.limits
    assert np.all(np.abs(ep.commands[:, 0]) <= max(limits.v_max, -limits.v_min) + 1e-9)
    assert np.all(np.abs(ep.commands[:, 1]) <= limits.omega_max + 1e-9)
    assert np.all(np.abs(np.diff(ep.commands[:, 0])) <= limits.accel_max * config.dt + 1e-9)


def test_the_same_squeeze_is_driven_through_on_the_clearance():
    # With the default rows (the clearance, a lower bound on the true distance) the corridor,
    # 0.04 m wider than the robot, is passable, and the robot drives it to the goal untouched.
    from memnav.eval.control_scenarios import min_clearance
    from memnav.sim.kinematic import run_kinematic

    walls, fields = _squeeze()
    ep = run_kinematic(_core.McbfController(_core.ControllerConfig()), (0.0, 0.0, 0.0), (6.0, 0.0),
                       lambda t: fields, 8.0)
    assert np.linalg.norm(ep.states[-1, :2] - (6.0, 0.0)) < 0.3
    assert min_clearance(ep, walls) > 0.27 - _core.ControllerConfig().barrier.robot_radius - 0.01


def _said(caplog):
    return [(r.levelno, r.getMessage()) for r in caplog.records if r.name == "memnav.navigator"]


def test_a_blinded_lidar_and_a_goal_without_a_route_are_said_once_each_way(scan, room_walls, caplog):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}}))
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    with caplog.at_level(logging.INFO, logger="memnav.navigator"):
        for t in (0.0, 0.1):  # nothing comes back: something covers the sensor
            assert nav.update_scan(np.zeros((0, 3)), here, t).grid.scan.blinded
        nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.2)
        # A goal outside the closed room has no route; one inside has.
        for t in (0.25, 0.3):
            nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (5.0, 0.0), t)
            nav.update_scan(scan((0.0, 0.0), room_walls), here, t + 0.02)
        assert not nav.route.found
        nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (1.0, 0.0), 0.35)
    said = _said(caplog)
    assert [level for level, _ in said] == [logging.WARNING, logging.INFO, logging.WARNING, logging.INFO]
    assert "blinded" in said[0][1] and "no route to the goal [5.0, 0.0]" in said[2][1]


def test_a_long_fallback_is_said_once_not_at_every_step(scan, caplog):
    # Between walls nearer than the robot's margins no command meets the safety rows.
    walls = [((-3.0, -0.27), (8.0, -0.27)), ((-3.0, 0.27), (8.0, 0.27))]
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"},
                                                          "route": {"enabled": False}}))
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    with caplog.at_level(logging.INFO, logger="memnav.navigator"):
        for k in range(40):
            if k % 2 == 0:
                nav.update_scan(scan((0.0, 0.0), walls), here, k * DT)
            cmd = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (6.0, 0.0), k * DT)
            assert cmd.outcome == _core.ControlOutcome.LEAST_VIOLATION
            if k == 18:
                assert _said(caplog) == []  # 0.9 s: not yet
    said = _said(caplog)
    assert len(said) == 1 and said[0][0] == logging.WARNING and "for 1.0 s" in said[0][1]


def test_a_crowd_of_tracks_beyond_the_cap_keeps_the_nearest(scan, room_walls, caplog):
    # 10^5 tracks once took 12.6 s per cycle.
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}})
    nav = memnav.Navigator(cfg)
    here = memnav.pose_matrix(0.0, 0.0, 0.5, 0.0)
    nav.update_tracks([], 0.0)
    nav.update_scan(scan((0.0, 0.0), room_walls), here, 0.0)
    nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 0.0), 0.0)
    rng = np.random.default_rng(0)
    crowd = [memnav.Track(i, rng.uniform(-500.0, 500.0, 2), (0.0, 0.0), 0.3) for i in range(100000)]
    crowd[77777] = memnav.Track(77777, (1.5, 0.5), (0.0, 0.0), 0.3)  # one near the robot
    cap = cfg.perception.max_tracks
    with caplog.at_level(logging.INFO, logger="memnav.navigator"):
        nav.update_tracks(crowd, 0.1)
        nearest = nav.tracks
        nav.update_tracks(crowd[:5], 0.2)
    assert len(nearest) == cap and 77777 in {t.id for t in nearest}
    ranges = sorted(np.hypot(*t.position) for t in crowd)  # the robot stood at the origin
    assert max(np.hypot(*t.position) for t in nearest) == pytest.approx(ranges[cap - 1])
    assert len(nav.tracks) == 5
    said = _said(caplog)
    assert [level for level, _ in said] == [logging.WARNING, logging.INFO] and "100000 tracks" in said[0][1]


def _scan_at(nav, scan, walls, true_xy, claimed_xy, t, pose_ok=True):
    """A scan taken at ``true_xy`` that the localisation places at ``claimed_xy``."""
    return nav.update_scan(scan(true_xy, walls), memnav.pose_matrix(*claimed_xy, 0.5, 0.0), t, pose_ok=pose_ok)


def _grid_snapshot(nav):
    g = nav.grid.to_array()
    return g.logodds.copy(), g.x_min, g.y_min


def test_a_localisation_jump_is_kept_out_of_the_memory_and_slows_the_robot(scan, room_walls, caplog):
    # A room, the robot driving toward its goal; then for 0.3 s the localisation places
    # the scans 1 m off (the robot has not moved so far), then right again.
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}})
    nav = memnav.Navigator(cfg)
    state, last = _core.UnicycleState(-2.5, 0.0, 0.0), _core.Command(0.0, 0.0)
    _, state, last = drive(nav, scan, room_walls, 0.0, 1.0, state, last)
    assert last.v > 0.5
    before = _grid_snapshot(nav)
    cap, a_max = cfg.control.untrusted_pose_speed, cfg.robot.accel_max
    commands = []
    with caplog.at_level(logging.INFO, logger="memnav.navigator"):
        for k in range(20, 26):
            t = k * DT
            if k % 2 == 0:
                update = _scan_at(nav, scan, room_walls, (state.x, state.y), (state.x, state.y + 1.0), t)
                assert update.untrusted_pose is not None and "the pose jumped 1.0" in update.untrusted_pose
            cmd = nav.control((state.x, state.y, state.theta), (last.v, last.omega), GOAL, t)
            commands.append(cmd)
            assert "speed held" in cmd.fault
            assert abs(cmd.v - last.v) <= a_max * DT + 1e-9  # slowed at the deceleration limit, no jump in speed
            last = _core.Command(cmd.v, cmd.omega)
            state = _core.unicycle_step(state, last, DT)
        after_jump = _grid_snapshot(nav)
        back, state, last = drive(nav, scan, room_walls, 1.3, 1.6, state, last)
    # Nothing of the misplaced scans entered the memory.
    assert after_jump[1:] == before[1:]
    np.testing.assert_array_equal(after_jump[0], before[0])
    # The speed came down toward the cap; the pose is trusted again at once when it agrees.
    assert commands[-1].v <= max(cap, commands[0].v - a_max * DT * (len(commands) - 1)) + 1e-9
    assert all(c.fault is None for _, c in back)
    said = [r.getMessage() for r in caplog.records if r.name == "memnav.navigator"]
    assert len([m for m in said if "kept out of the memory" in m]) == 1 and "the pose is trusted again" in said


def test_a_jump_that_holds_starts_the_memory_again_in_the_new_frame(scan, room_walls, caplog):
    # The robot stands at (-1, 0); the localisation moves it to (0, 0.8) and stays there:
    # after control.pose_settle_scans scans there the new frame is taken, and the grid holds
    # only what was seen in it (no second, shifted room).
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}})
    nav = memnav.Navigator(cfg)
    true_xy, t = (-1.0, 0.0), 0.0
    for _ in range(3):
        assert _scan_at(nav, scan, room_walls, true_xy, true_xy, t).untrusted_pose is None
        t += 0.1
    assert nav.grid.occupied(-3.02, 0.0)  # the west wall, where it is
    settle = cfg.control.pose_settle_scans
    with caplog.at_level(logging.WARNING, logger="memnav.navigator"):
        for k in range(settle):
            update = _scan_at(nav, scan, room_walls, true_xy, (0.0, 0.8), t)
            assert (update.untrusted_pose is None) == (k == settle - 1)
            t += 0.1
    assert any("starts again in the new frame" in r.getMessage() for r in caplog.records)
    # In the new frame the west wall is drawn 1 m east and 0.8 m north of where it was;
    # the old one is gone with the old frame.
    assert nav.grid.occupied(-2.02, 0.8)
    assert not nav.grid.occupied(-3.02, 0.0)


def test_a_pose_the_caller_flags_as_bad_is_kept_out_and_after_the_timeout_the_robot_stops(scan, room_walls):
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}})
    nav = memnav.Navigator(cfg)
    state, last = _core.UnicycleState(-2.5, 0.0, 0.0), _core.Command(0.0, 0.0)
    _, state, last = drive(nav, scan, room_walls, 0.0, 1.0, state, last)
    before = _grid_snapshot(nav)
    faults = []
    for k in range(20, 50):
        t = k * DT
        if k % 2 == 0:
            update = _scan_at(nav, scan, room_walls, (state.x, state.y), (state.x, state.y), t, pose_ok=False)
            assert "pose_ok=False" in update.untrusted_pose
        cmd = nav.control((state.x, state.y, state.theta), (last.v, last.omega), GOAL, t)
        faults.append((t, cmd))
        last = _core.Command(cmd.v, cmd.omega)
        state = _core.unicycle_step(state, last, DT)
    np.testing.assert_array_equal(_grid_snapshot(nav)[0], before[0])
    timeout = cfg.control.sensor_timeout
    held = [c for t, c in faults if t - 0.9 <= timeout + 1e-6]
    stale = [c for t, c in faults if t - 0.9 > timeout + 1e-6]
    assert all("speed held" in c.fault for c in held)
    assert all(c.outcome == _core.ControlOutcome.BRAKING and "no scan" in c.fault for c in stale)
    assert stale[-1].v == 0.0


def test_an_untrusted_pose_never_takes_the_command_past_the_velocity_limits(scan, room_walls):
    # Found by the fuzzer: the robot reports -1.2 m/s (beyond robot.v_min, -1) while the
    # pose is flagged bad; the held speed came from it at the deceleration limit, -1.15 m/s.
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "lidar"}})
    nav = memnav.Navigator(cfg)
    _scan_at(nav, scan, room_walls, (-1.0, 0.0), (-1.0, 0.0), 0.0)
    _scan_at(nav, scan, room_walls, (-1.0, 0.0), (-1.0, 0.0), 0.1, pose_ok=False)
    cmd = nav.control((-1.0, 0.0, 0.0), (-1.2, -2.5), GOAL, 0.15)
    assert "speed held" in cmd.fault
    assert cfg.robot.v_min <= cmd.v <= cfg.robot.v_max


# Found by fuzzing the files a user hands memnav (tests/fuzz/fuzz_files.py): each escaped as
# a TypeError, AttributeError or a YAML reader's error instead of a ValueError naming the file.
@pytest.mark.parametrize("text, message", [
    ("11: 3\n", "unknown section '11'"),
    ("grid:\n  7: 1\n", "unknown key 'grid.7'"),
])
def test_a_config_file_with_a_number_for_a_key_is_refused_naming_it(tmp_path, text, message):
    (tmp_path / "memnav.yaml").write_text(text)
    with pytest.raises(ConfigError, match=message):
        MemnavConfig.from_yaml(tmp_path / "memnav.yaml")


def test_a_map_yaml_that_is_no_text_is_refused_naming_the_file(tmp_path):
    (tmp_path / "map.yaml").write_bytes(b"\x00\x00*\x00\x10")
    with pytest.raises(ValueError, match="map.yaml: not valid YAML"):
        read_ros_map(tmp_path / "map.yaml")
    (tmp_path / "map.yaml").write_bytes(b"\xff\xfe image")
    with pytest.raises(ValueError, match="map.yaml: not a text file"):
        read_ros_map(tmp_path / "map.yaml")


@pytest.mark.parametrize("obstacles, scenarios, message", [
    ("\ne", None, "not a JSON file"),
    ("3.5", None, "expected a top-level 'polygons' list"),
    ('{"polygons": [{"points": [[0, 0], [1, 0]], "z_min": 0, "z_max": 1}]}', None, "polygon 0: 'points' must be"),
    ('{"polygons": [{"points": [[0, 0], [1, 0], [1, 1]], "z_min": 1, "z_max": NaN}]}', None, "polygon 0: z_min <= z_max"),
    (None, "scenarios: [5]\n", "scenario #0: expected a mapping"),
    (None, "scenarios:\n- {id: A, start: {x: .nan, y: 0}, goal: {x: 1, y: 1}}\n", "scenario 'A': .*start"),
    (None, "scenarios:\n- {id: [1], start: {x: 0, y: 0}, goal: {x: 1, y: 1}, humans: [{waypoints: [[0, 0]], speed: -1}]}\n",
     r"scenario '\[1\]': .*speed"),
    (None, "scenarios: [\x00]\n", "not a YAML scenarios file"),
])
def test_a_world_file_off_its_schema_is_refused_naming_the_file_and_the_entry(tmp_path, obstacles, scenarios, message):
    write_ros_map(RosMap(np.zeros((3, 4), dtype=np.int8), 0.1), tmp_path / "map.yaml")
    obstacles_path = scenarios_path = None
    if obstacles is not None:
        obstacles_path = tmp_path / "obstacles.json"
        obstacles_path.write_text(obstacles)
    if scenarios is not None:
        scenarios_path = tmp_path / "scenarios.yaml"
        scenarios_path.write_text(scenarios)
    with pytest.raises(ValueError, match=message):
        SimWorld.from_files(tmp_path / "map.yaml", obstacles_path, scenarios_path)
