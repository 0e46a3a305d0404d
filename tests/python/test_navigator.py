"""The Navigator's own state: what reset() forgets, and when the route is planned."""

import numpy as np
import pytest

import memnav
from memnav.vision import SimSegmenter

PERSON = ((1.5, -1.0), 0.3)  # a disc the LiDAR alone takes for a person: centre [m], radius [m]


def drive(nav, scan, walls, goal, steps=8):
    """Scans at 10 Hz, each followed by a control call, along the x axis toward ``goal``;
    returns what each step gave (sets, fits, tracks, command, waypoint)."""
    out = []
    for k in range(steps):
        t, x = 0.1 * k, 0.05 * k
        update = nav.update_scan(scan((x, 0.0), walls, discs=[PERSON]), memnav.pose_matrix(x, 0.0, 0.5, 0.0), t)
        cmd = nav.control((x, 0.0, 0.0), (0.3, 0.0), goal, t + 0.05)
        out.append((update.environment_sets, update.fitted, len(update.tracks), update.perception,
                    cmd.v, cmd.omega, *cmd.waypoint))
    return out


def test_reset_gives_a_fresh_navigator_with_the_same_config_and_segmenter(scan, room_walls):
    cfg = memnav.MemnavConfig()
    segmenter = SimSegmenter()
    fresh = drive(memnav.Navigator(cfg, segmenter=segmenter), scan, room_walls, (2.0, 1.0))
    assert fresh[-1][2] == 1  # the disc became a track: the perception has state to forget

    nav = memnav.Navigator(cfg, segmenter=segmenter)
    drive(nav, scan, room_walls, (-2.0, -1.0))  # an episode with another goal
    nav.reset()
    assert nav.config is cfg and nav.segmenter is segmenter
    assert nav.fields is None and nav.scene is None and nav.route is None and nav.tracks == []
    assert nav.grid.num_tiles == 0 and nav.perception_mode == "fusion"
    with pytest.raises(RuntimeError, match="before the first update_scan"):
        nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.0)
    again = drive(nav, scan, room_walls, (2.0, 1.0))
    assert [row[:4] for row in again] == [row[:4] for row in fresh]
    np.testing.assert_allclose([row[4:] for row in again], [row[4:] for row in fresh], atol=1e-9)


def test_the_route_is_planned_for_a_new_goal_at_once_and_replanned_only_at_scans(scan, room_walls):
    cfg = memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}, "route": {"replan_period": 0.5}})
    nav = memnav.Navigator(cfg)
    nav.update_tracks([], 0.0)
    here, there = (0.0, 0.0), (0.5, 0.0)
    a, b = np.array([2.0, 1.0]), np.array([-2.0, -1.0])

    def scan_at(xy, t):
        nav.update_tracks([], t)  # no one there, as an external tracker says before each scan
        return nav.update_scan(scan(xy, room_walls), memnav.pose_matrix(*xy, 0.5, 0.0), t).route

    assert scan_at(here, 0.0) is None  # no goal yet
    nav.control((*here, 0.0), (0.0, 0.0), a, 0.05)  # a new goal: planned from here
    assert nav.route.path[0] == pytest.approx(here, abs=0.1) and nav.route.path[-1] == pytest.approx(a, abs=0.1)
    assert scan_at(here, 0.3) is None  # within the replan period
    nav.control((*there, 0.0), (0.0, 0.0), a, 0.6)  # the same goal, period over: a control call does not replan
    assert nav.route.path[0] == pytest.approx(here, abs=0.1)
    replanned = scan_at(there, 0.6)  # a scan does, from where the robot last was
    assert replanned is not None and replanned.path[0] == pytest.approx(there, abs=0.1)
    assert nav.route.path[0] == pytest.approx(there, abs=0.1)
    nav.control((*there, 0.0), (0.0, 0.0), b, 0.65)  # a new goal at once, within the period
    assert nav.route.path[-1] == pytest.approx(b, abs=0.1)


def test_a_bad_control_call_is_refused_and_leaves_the_navigator_as_it_was(scan, room_walls):
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    nav.update_tracks([], 0.0)
    nav.update_scan(scan((0.0, 0.0), room_walls), memnav.pose_matrix(0.0, 0.0, 0.5, 0.0), 0.0)
    good = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.05)
    route = np.array(nav.route.path)
    nan = float("nan")
    for pose, velocity, goal, stamp, what in [((nan, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.1, "pose"),
                                              ((0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.1, "pose"),
                                              ((0.0, 0.0, 0.0), (0.0, float("inf")), (2.0, 1.0), 0.1, "velocity"),
                                              ((0.0, 0.0, 0.0), (0.0, 0.0), (nan, 1.0), 0.1, "goal"),
                                              ((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), nan, "stamp")]:
        with pytest.raises(ValueError, match=what):
            nav.control(pose, velocity, goal, stamp)
    # A goal a hundred million metres away is refused by the planner at once, not searched for.
    with pytest.raises(ValueError, match="route.max_extent"):
        nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (1e8, 0.0), 0.1)
    # The next scan and call go on from the state before the bad calls: the refused calls'
    # stamps (0.1 s) did not move the last call's (0.05 s).
    assert nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.05).fault is None
    nav.update_tracks([], 0.6)
    nav.update_scan(scan((0.0, 0.0), room_walls), memnav.pose_matrix(0.0, 0.0, 0.5, 0.0), 0.6)
    np.testing.assert_array_equal(np.array(nav.route.path)[-1], route[-1])
    again = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (2.0, 1.0), 0.65)
    assert np.isfinite([again.v, again.omega]).all() and again.waypoint == pytest.approx(good.waypoint, abs=0.2)
