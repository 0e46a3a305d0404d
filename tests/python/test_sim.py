"""The simulator, the runner, the metrics, the episode outputs and the navigator."""

import json
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib import image
from PIL import Image

import memnav
from memnav import _core
from memnav.config import MemnavConfig
from memnav.sim.methods import KNOWN_METHODS, method_config
from memnav.eval.episode_outputs import write_episode
from memnav.eval.metrics import (count_people_events, encounters_of, episode_metrics, robot_approach_speeds,
                                 summarize)
from memnav.io.ros_map import RosMap, write_ros_map
from memnav.sim.people import Walker
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld
from memnav.sim.scenarios import Human, load_world


@pytest.fixture(scope="module")
def hospital():
    return SimWorld.builtin("hospital")


def walled_room(path, origin=(0.0, 0.0, 0.0), middle_wall=False):
    """A 10 x 6 m room as a ROS map (5 cm cells), optionally split by a wall at x = 5 m."""
    occ = np.zeros((120, 200), dtype=np.int16)
    occ[:3] = occ[-3:] = 100
    occ[:, :3] = occ[:, -3:] = 100
    if middle_wall:
        occ[:, 100:103] = 100
    write_ros_map(RosMap(occ, 0.05, origin), path)
    return path


def short(timeout, **sim):
    return MemnavConfig.from_dict({"sim": {"timeout": timeout, **sim}})


def low():
    """bench/short_robot.yaml: a 0.5 m robot that drives under desk tops and shelf bodies."""
    return MemnavConfig.from_yaml(Path(__file__).parents[2] / "bench" / "short_robot.yaml")


def test_builtin_worlds_load_from_the_package(hospital):
    assert hospital.geometry.num_prisms > 400
    assert set(hospital.scenarios) == {"H1", "H2", "H3", "H4", "H5", "H6"}
    assert all(len(s.humans) == 20 for s in hospital.scenarios.values())
    # Package data, never ../shared.
    from pathlib import Path
    assert Path(memnav.__file__).parent in load_world("hospital").folder.parents


def test_lidar_in_the_hospital_sees_floor_walls_and_people(hospital):
    sc = hospital.scenario("H6")
    lidar = _core.Lidar(MemnavConfig().sim.lidar_config())
    person = _core.Cylinder(np.array([sc.start[0], sc.start[1] + 2.0]), 0.3, 1.7, 5)
    scan = lidar.scan(hospital.geometry, [person], np.array(sc.start[:2]), sc.start[2], _core.Rng(0))
    kinds = np.bincount(np.asarray(scan.kind), minlength=3)
    assert kinds[int(_core.HitKind.FLOOR)] > 0 and kinds[int(_core.HitKind.STATIC)] > 1000
    ahead = np.asarray(scan.kind) == int(_core.HitKind.PERSON)
    assert ahead.sum() > 10
    # The person stands 2 m straight ahead (the robot faces +y): its hits are 1.7 m out.
    assert np.allclose(np.linalg.norm(scan.points[ahead, :2], axis=1).min(), 1.7, atol=0.05)


def steady_walk():
    """People who turn in no time at a steady pace."""
    return MemnavConfig().replace("sim.person_turn_time", 0.0).replace("sim.person_speed_variation", 0.0) \
        .sim.person_walk_config()


def test_walker_follows_its_loop_at_its_speed():
    w = Walker(Human(np.array([[0.0, 0.0], [4.0, 0.0]]), 1.0, 0.3), 0, 0.0, steady_walk())
    p0, v0 = w.state(0.0)
    p1, _ = w.state(1.0)
    assert np.allclose(p0, [0, 0]) and np.allclose(v0, [1, 0]) and np.allclose(p1, [1, 0])
    p5, v5 = w.state(5.0)  # back and forth: 4 m out, 1 m back
    assert np.allclose(p5, [3, 0]) and np.allclose(v5, [-1, 0])
    assert np.allclose(w.state(8.0)[0], [0, 0])


def test_a_walker_turns_round_smoothly_by_default():
    w = Walker(Human(np.array([[0.0, 0.0], [4.0, 0.0]]), 1.3, 0.3), 0, 0.0, MemnavConfig().sim.person_walk_config(),
               seed=5)
    t = np.arange(0.0, 12.0, 0.01)
    v = np.array([w.state(s)[1] for s in t])
    x = np.array([w.state(s)[0][0] for s in t])
    speed = np.linalg.norm(v, axis=1)
    # It stops at each end of the route without reaching past it, and never jumps in velocity.
    assert speed.min() < 0.02 and 0.0 < x.min() and x.max() < 4.0
    assert np.abs(np.diff(v, axis=0)).max() < 0.06
    # Its pace wanders within 10 % between the turns.
    assert 1.3 * 0.9 - 1e-9 <= speed[(x > 1.0) & (x < 3.0)].min() < speed.max() <= 1.3 * 1.1 + 1e-9
    with pytest.raises(ValueError, match="person 2: .*zero length"):
        Walker(Human(np.array([[1.0, 1.0], [1.0, 1.0]]), 1.0, 0.3), 2, 0.0)


def test_a_walker_on_legs_steps_with_the_distance_it_walks(hospital):
    body = MemnavConfig().replace("sim.person_legs", True).sim.person_body_config()
    w = Walker(Human(np.array([[0.0, 0.0], [40.0, 0.0]]), 1.0, 0.3), 3, 0.0, steady_walk())
    assert [c.radius for c in w.cylinders(0.0, 1.7)] == [0.3]
    torso, left, right = w.cylinders(0.25 * body.stride, 1.7, body)  # a quarter cycle: mid-swing
    assert (torso.bottom, torso.height, left.height) == (body.hip_height, 1.7, body.hip_height)
    assert {torso.id, left.id, right.id} == {3}
    assert left.center[0] - torso.center[0] == pytest.approx(body.leg_swing)
    assert right.center[0] - torso.center[0] == pytest.approx(-body.leg_swing)
    # Below the hips a level LiDAR ring sees the legs, not the torso: two arcs, each a leg's width.
    cfg = MemnavConfig().sim.lidar_config()
    cfg.channels, cfg.elevation_min, cfg.elevation_max, cfg.horizontal_rays, cfg.mount_height = 1, 0.0, 0.0, 4096, 0.3
    cfg.dropout_near = cfg.dropout_far = 0.0  # every ray returns: the geometry alone
    scan = _core.Lidar(cfg).scan(_core.PolygonWorld([]), [torso, left, right], np.array([0.25, -3.0]), np.pi / 2,
                                 _core.Rng(0))
    person = np.asarray(scan.kind) == int(_core.HitKind.PERSON)
    bearing = np.sort(np.arctan2(scan.points[person, 1], scan.points[person, 0]))
    gaps = np.diff(bearing) > 1.5 * 2 * np.pi / 4096
    assert person.sum() > 10 and gaps.sum() == 1  # two runs of neighbouring rays
    assert np.all(np.abs(np.linalg.norm(scan.points[person, :2], axis=1) - 3.0) < 0.3)


def test_the_runner_puts_people_on_legs_when_asked(hospital):
    config = MemnavConfig().replace("sim.person_legs", True).replace("sim.timeout", 3.0)
    ep = run_episode(hospital, "H6", seed=0, perception="lidar", config=config)
    assert ep.metrics["detection"]["scans"] > 0


def test_the_body_is_hit_over_its_whole_height():
    # Under a warehouse shelf, between its post frames: the body starts 0.735 m up, so a robot
    # 0.5 m tall (bench/short_robot.yaml) passes beneath it and the default, 1 m tall, is inside it.
    world = SimWorld.builtin("warehouse")
    under_shelf = (5.235, -1.245)
    assert world.clearance(under_shelf, low().robot.height) > MemnavConfig().robot.radius and low().robot.height == 0.5
    assert world.clearance(under_shelf, MemnavConfig().robot.height) < 0.0 and MemnavConfig().robot.height == 1.0


def test_a_wall_contact_ends_the_episode(hospital, monkeypatch):
    # A robot that drives straight ahead at full speed, whatever the navigator says.
    import memnav.sim.runner as runner
    monkeypatch.setattr(runner._EpisodeRun, "_held_to_limits", lambda self, cmd: _core.Command(1.0, 0.0))
    config = MemnavConfig().replace("sim.timeout", 30.0)
    through = run_episode(hospital, "H1", seed=0, people=False, perception="sim-truth",
                          config=config.replace("sim.contact_ends_episode", False))
    contact = through.metrics["first_static_contact"]
    assert contact is not None and through.metrics["end"] == "timeout"  # it drove on through the wall
    stopped = run_episode(hospital, "H1", seed=0, people=False, perception="sim-truth", config=config)
    m = stopped.metrics
    assert m["end"] == "static_collision" and not m["success"] and not m["timeout"]
    assert m["first_static_contact"] == contact
    assert len(stopped.states) == round(contact["time"] / stopped.dt) + 1  # stopped at the contact
    assert np.allclose(stopped.states[-1, :2], contact["xy"]) and stopped.clearance[-1] < 0.0
    assert m["static_collisions"] == 1 < through.metrics["static_collisions"]


def test_a_crossing_person_is_one_encounter_and_an_overlap_one_collision():
    k = np.arange(200)
    robot = np.stack([0.02 * k, np.zeros(200)], 1)  # along the x axis to x = 4
    crossing = np.stack([np.full(200, 4.0), -5.0 + 0.05 * k], 1)  # crosses x = 4 when the robot is 2 m short
    through = np.stack([0.02 * k, np.full(200, 0.3)], 1)  # walks beside the robot, overlapping for 200 steps
    people = np.stack([crossing, through], 1)
    events = encounters_of(robot, people, 0.25, np.array([0.3, 0.3]), 3.0, 0.5)
    assert count_people_events(events) == (2, 1)
    # The crossing person: at step 70 hypot(4 - 1.4, -5 + 3.5) = 3.002 m, at step 71 hypot(2.58, -1.45) = 2.960 m.
    assert [(e.person, e.start, e.first_contact) for e in events] == [(0, 71, None), (1, 0, 0)]


def _distance_profile(d):
    """A robot at the origin and one person at the centre distances ``d`` [m] along x."""
    d = np.asarray(d, dtype=float)
    return np.zeros((len(d), 2)), np.stack([d, np.zeros(len(d))], 1)[:, None, :]


def test_encounters_are_events_with_hysteresis_and_collisions_at_most_one_each():
    radius = np.array([0.3])
    # 4 -> 2.9 (starts) -> 3.4 (still on: not beyond 3.5) -> 2.5 -> 3.6 (ends) -> 2.0 (a second one) -> 5.
    robot, person = _distance_profile([4.0, 2.9, 3.4, 2.5, 3.6, 2.0, 5.0])
    events = encounters_of(robot, person, 0.25, radius, 3.0, 0.5)
    assert [(e.start, e.end) for e in events] == [(1, 4), (5, 6)]
    assert count_people_events(events) == (2, 0)
    # Touching twice (0.5 m < 0.25 + 0.3) inside one encounter is one collision, at its first contact.
    robot, person = _distance_profile([2.0, 0.5, 1.0, 0.4, 2.0])
    events = encounters_of(robot, person, 0.25, radius, 3.0, 0.5)
    assert count_people_events(events) == (1, 1) and events[0].first_contact == 1
    # An encounter still open at the end of the episode counts.
    robot, person = _distance_profile([5.0, 2.0, 1.0])
    assert [(e.start, e.end) for e in encounters_of(robot, person, 0.25, radius, 3.0, 0.5)] == [(1, 3)]


def test_episode_metrics_on_a_hand_made_run():
    # The robot drives 4 m along x, 1 m per step of 0.1 s; a person stands at (2, 0.7).
    robot = np.stack([np.linspace(0.0, 4.0, 5), np.zeros(5)], 1)
    person = np.tile([2.0, 0.7], (5, 1))[:, None, :]
    m = episode_metrics(reached=True, dt=0.1, steps=4, robot_xy=robot, people_xy=person, people_radius=np.array([0.3]),
                        robot_radius=0.25, clearance=np.array([1.0, 0.5, -0.1, -0.2, 0.3]), step_ms=np.ones(4),
                        outcomes=[], solver_statuses=[], encounter_radius=3.0, encounter_hysteresis=0.5)
    # Centre distances: hypot(2, 0.7) = 2.12, hypot(1, 0.7) = 1.22, 0.7, 1.22, 2.12: one encounter, never touching
    # (0.7 > 0.55); the discs' gap is 0.7 - 0.55 = 0.15 m at the closest, under 0.2 m on one step of five.
    assert (m["encounters"], m["collisions"], m["person_collision"]) == (1, 0, False)
    assert m["collisions_per_encounter"] == 0.0
    assert m["min_person_distance"] == pytest.approx(0.15) and m["close_fraction"] == pytest.approx(0.2)
    assert m["path_length"] == pytest.approx(4.0) and m["tortuosity"] == pytest.approx(1.0)
    assert m["static_collisions"] == 1 and m["min_clearance"] == pytest.approx(-0.2)
    # It reached the goal through a wall (clearance below 0 on two steps): no success, as in a simulator with
    # contact, and no time to goal.
    assert m["reached"] and not m["success"] and not m["timeout"] and m["time_to_goal"] is None
    clean = episode_metrics(reached=True, dt=0.1, steps=4, robot_xy=robot, people_xy=person,
                            people_radius=np.array([0.3]), robot_radius=0.25, clearance=np.full(5, 0.4),
                            step_ms=np.ones(4), outcomes=[], solver_statuses=[], encounter_radius=3.0,
                            encounter_hysteresis=0.5)
    assert clean["success"] and clean["static_collisions"] == 0 and clean["time_to_goal"] == pytest.approx(0.4)
    # The same run with the person at (2.5, 0): centre distances 2.5, 1.5, 0.5, 0.5, 1.5, so the discs touch on
    # two steps of one encounter; a failed run reports a timeout and no time.
    touching = np.tile([2.5, 0.0], (5, 1))[:, None, :]
    m = episode_metrics(reached=False, dt=0.1, steps=4, robot_xy=robot, people_xy=touching,
                        people_radius=np.array([0.3]), robot_radius=0.25, clearance=np.ones(5), step_ms=np.ones(4),
                        outcomes=[], solver_statuses=[], encounter_radius=3.0, encounter_hysteresis=0.5)
    assert (m["encounters"], m["collisions"], m["collisions_per_encounter"], m["person_collision"]) == (1, 1, 1.0, True)
    assert m["collisions_robot_approaching"] == 1  # at the first contact it drove at 10 m/s toward the person
    assert m["timeout"] and m["time_to_goal"] is None
    parked = episode_metrics(reached=False, dt=0.1, steps=4, robot_xy=np.zeros((5, 2)), people_xy=np.zeros((5, 0, 2)),
                             people_radius=np.zeros(0), robot_radius=0.25, clearance=np.ones(5), step_ms=np.ones(4),
                             outcomes=[], solver_statuses=[], encounter_radius=3.0, encounter_hysteresis=0.5)
    assert parked["tortuosity"] == 1.0 and parked["encounters"] == 0 and parked["min_person_distance"] is None


def test_summaries_count_failures_and_pool_encounters():
    def run(success, enc, coll, tort, ttg=None, near=None):
        return {"success": success, "timeout": not success, "encounters": enc, "collisions": coll,
                "person_collision": coll > 0, "static_collisions": 0, "tortuosity": tort, "time_to_goal": ttg,
                "min_person_distance": near, "close_fraction": 0.1 if near is not None else 0.0}

    runs = [run(True, 10, 1, 1.5, 40.0, 0.1), run(True, 4, 0, 2.5, 60.0, 0.5), run(False, 6, 2, 8.0, near=-0.05)]
    t = summarize(runs)
    assert (t["runs"], t["successes"], t["timeouts"]) == (3, 2, 1) and t["success_rate"] == pytest.approx(2 / 3)
    assert (t["collisions"], t["encounters"]) == (3, 20) and t["collisions_per_encounter"] == pytest.approx(0.15)
    assert t["collision_rate"] == pytest.approx(2 / 3)  # two of the three runs touched someone
    assert t["tortuosity"] == pytest.approx(4.0) and t["tortuosity_of_successes"] == pytest.approx(2.0)
    assert t["time_to_goal_of_successes"] == pytest.approx(50.0) and t["min_person_distance"] == pytest.approx(-0.05)
    failed = summarize([run(False, 0, 0, 3.0)])
    assert failed["tortuosity_of_successes"] is None and failed["collisions_per_encounter"] == 0.0
    with pytest.raises(ValueError):
        summarize([])


def test_who_closed_in_at_a_collision():
    dt = 0.05
    k = np.arange(100)
    driving = np.stack([0.05 * k, np.zeros(100)], 1)          # 1 m/s along x
    standing = np.tile([3.0, 0.0], (100, 1))                   # in the robot's way

    def speeds(robot, person):
        events = encounters_of(robot, person[:, None, :], 0.25, np.array([0.3]), 3.0, 0.5)
        return robot_approach_speeds(robot, person[:, None, :], events, dt)

    assert speeds(driving, standing) == pytest.approx([1.0])
    parked = np.zeros((100, 2))
    walker = np.stack([3.0 - 0.05 * k, np.zeros(100)], 1)     # walks into the parked robot
    assert speeds(parked, walker) == pytest.approx([0.0])
    backing = np.stack([-0.02 * k, np.zeros(100)], 1)          # backs away at 0.4 m/s, caught
    assert speeds(backing, walker)[0] < 0.0


@pytest.mark.slow
def test_same_seed_same_trajectory(hospital):
    a = run_episode(hospital, "H6", seed=3, config=short(6.0))
    b = run_episode(hospital, "H6", seed=3, config=short(6.0))
    c = run_episode(hospital, "H6", seed=4, config=short(6.0))
    assert np.array_equal(a.states, b.states) and np.array_equal(a.people_xy, b.people_xy)
    assert not np.array_equal(a.people_xy, c.people_xy)


@pytest.mark.slow
@pytest.mark.parametrize("world_name,scenario", [("hospital", s) for s in ("H1", "H2", "H3", "H4", "H5", "H6")] +
                         [("warehouse", "W1"), ("warehouse", "W2")])
def test_static_sanity_memnav_reaches_the_goal_without_people(world_name, scenario):
    ep = run_episode(SimWorld.builtin(world_name), scenario, people=False, config=short(120.0))
    m = ep.metrics
    assert m["success"], f"stopped at {ep.states[-1].round(2)}"
    assert m["static_collisions"] == 0 and m["min_clearance"] > 0.0
    # The map came from the LiDAR alone: the grid holds what the robot saw, not the building.
    assert ep.navigator.grid.num_tiles < 400


@pytest.mark.slow
def test_a_robot_1_m_tall_keeps_off_the_desks_of_h2(hospital):
    # The default body, up to the camera mount, and the grid's column rule. The 0.5 m robot's
    # way through H2 passes under geometry a 1 m body would hit (0.19 m deep).
    ep = run_episode(hospital, "H2", people=False, perception="sim-truth", config=short(120.0))
    m = ep.metrics
    assert m["success"] and m["static_collisions"] == 0, f"stopped at {ep.states[-1].round(2)}"
    assert ep.clearance.min() > 0.0  # over the whole 1 m body


@pytest.mark.slow
def test_a_robot_1_m_tall_drives_the_warehouse_aisles():
    # It cannot drive under the shelf bodies (0.735 m up): W1's goal lies at the dead end of,
    # and W2's start at the closed end of, a 0.91-0.94 m aisle between two of them, 0.2 m a
    # side for its 0.5 m width; the body is collided over its whole height. With that little
    # room one run in ten grazes a shelf (by a millimetre, on which run depends on the CPU's
    # vector width: the loop is chaotic), so the claim is over seeds 0-4 of both.
    world, config = SimWorld.builtin("warehouse"), short(120.0)
    ends = {(scenario, seed): run_episode(world, scenario, seed=seed, people=False, perception="sim-truth",
                                          config=config).metrics["end"]
            for scenario in ("W1", "W2") for seed in range(5)}
    assert sum(end == "goal" for end in ends.values()) >= 8, ends
    assert all(end in ("goal", "static_collision") for end in ends.values()), ends  # no timeout


def test_track_delay_and_noise_reach_the_navigator(hospital):
    ep = run_episode(hospital, "H6", seed=0, perception="sim-truth",
                     config=short(2.0, track_delay=0.3, track_noise=0.05, localisation_noise_xy=0.02))
    last_scan = (len(ep.scan_ms) - 1) * 0.1
    assert ep.navigator.tracks_stamp == pytest.approx(last_scan - 0.3)
    exact = run_episode(hospital, "H6", seed=0, perception="sim-truth", config=short(2.0))
    assert exact.navigator.tracks_stamp == pytest.approx(last_scan)
    assert not np.array_equal(ep.states, exact.states)  # the noise changes what the robot does


def test_metrics_agree_with_the_episode_records(hospital):
    ep = run_episode(hospital, "H6", seed=0, config=short(5.0))
    m, xy = ep.metrics, ep.states[:, :2]
    assert (m["world"], m["scenario"], m["method"], m["seed"], m["people"]) == ("hospital", "H6", "memnav", 0, 20)
    assert not m["success"] and m["time_to_goal"] is None  # 5 s is not enough for H6
    assert m["steps"] == len(ep.commands) == len(ep.states) == 100
    path = np.sum(np.hypot(*np.diff(xy, axis=0).T))
    assert path > 0.5 and m["path_length"] == pytest.approx(path)
    assert m["tortuosity"] == pytest.approx(path / np.linalg.norm(xy[-1] - xy[0]))
    assert m["min_clearance"] == pytest.approx(ep.clearance.min()) and m["static_collisions"] == 0
    distances = np.linalg.norm(ep.people_xy - xy[:, None, :], axis=2)  # (K, P) centre to centre [m]
    # Every person who came within 3 m gave at least one encounter; everyone touched, at least one collision.
    assert m["encounters"] >= np.count_nonzero((distances < 3.0).any(axis=0)) > 0
    touched = np.count_nonzero((distances < 0.25 + ep.people_radius).any(axis=0))
    assert touched <= m["collisions"] <= m["encounters"]
    gaps = distances - 0.25 - ep.people_radius
    assert m["min_person_distance"] == pytest.approx(gaps.min())
    assert m["close_fraction"] == pytest.approx(np.mean(gaps.min(axis=1) < 0.2))
    assert m["control_step_ms"]["median"] == pytest.approx(np.median(ep.step_ms))
    assert m["scan_ms"]["median"] == pytest.approx(np.median(ep.scan_ms)) and len(ep.scan_ms) == 50  # 10 Hz
    # Every control step has exactly one outcome and one solver status.
    assert set(m["outcome_steps"]) == {"nominal", "constrained", "least_violation", "evasive", "braking"}
    assert sum(m["outcome_steps"].values()) == m["steps"] == sum(m["solver_status_steps"].values())
    assert m["outcome_steps"] == {k.lower(): sum(o == v for o in ep.outcomes)
                                  for k, v in _core.ControlOutcome.__members__.items()}
    assert sum(m["outcome_fraction"].values()) == pytest.approx(1.0)
    # Ghost cells were counted, the last count being the end's.
    assert m["ghost_cells"]["max"] >= m["ghost_cells"]["end"] >= 0
    assert json.loads(json.dumps(m)) == m


def test_each_method_is_its_settings_over_the_configuration():
    base = MemnavConfig().replace("robot.radius", 0.3)
    full, paper, ablation = (method_config(m, base) for m in ("memnav", "mcbf", "cbf"))
    assert full == base and full.route.enabled and full.yielding.enabled and full.control.use_modulation
    assert full.preview.enabled
    assert not paper.route.enabled and not paper.yielding.enabled and paper.control.use_modulation
    assert not paper.preview.enabled
    assert ablation == paper.replace("control.use_modulation", False)
    assert paper.robot.radius == 0.3  # the user's settings stay
    known = ", ".join(KNOWN_METHODS)
    with pytest.raises(ValueError, match=rf"unknown method 'teleport' \(known: {known}\)"):
        method_config("teleport", base)


def test_bad_scenarios_are_clear_errors(hospital, tmp_path):
    with pytest.raises(KeyError, match="no scenario 'H9'"):
        run_episode(hospital, "H9")
    with pytest.raises(ValueError, match="method"):
        run_episode(hospital, "H6", method="teleport")
    # A user's own map, the goal inside a wall.
    walled_room(tmp_path / "room.yaml", middle_wall=True)
    scen = {"scenarios": [{"id": "A", "start": {"x": 2.0, "y": 3.0, "yaw": 0.0}, "goal": {"x": 5.05, "y": 3.0}}]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(scen))
    world = SimWorld.from_files(tmp_path / "room.yaml", scenarios_yaml=tmp_path / "s.yaml")
    with pytest.raises(ValueError, match="goal .* from an obstacle"):
        run_episode(world, "A")
    with pytest.raises(FileNotFoundError):
        SimWorld.from_files(tmp_path / "room.yaml", scenarios_yaml=tmp_path / "missing.yaml")


@pytest.mark.slow
def test_own_map_without_polygons_runs(tmp_path):
    walled_room(tmp_path / "room.yaml", origin=(-1.0, -1.0, 0.0))
    scen = {"scenarios": [{"id": "A", "start": {"x": 1.0, "y": 2.0, "yaw": 0.0}, "goal": {"x": 6.0, "y": 3.0},
                           "humans": [{"waypoints": [[6.0, 1.0], [6.0, 4.0]], "speed": 0.8}]}]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(scen))
    world = SimWorld.from_files(tmp_path / "room.yaml", scenarios_yaml=tmp_path / "s.yaml")
    ep = run_episode(world, "A", config=short(30.0))
    assert ep.metrics["success"] and ep.metrics["static_collisions"] == 0


def test_navigator_needs_a_scan_and_moves_people_to_the_control_time():
    nav = memnav.Navigator(memnav.MemnavConfig.from_dict({"perception": {"mode": "external"}}))
    with pytest.raises(RuntimeError, match="before the first update_scan"):
        nav.control((0, 0, 0), (0, 0), (5, 0), 0.0)
    nav.update_tracks([memnav.Track(1, (3.0, 0.0), (-1.0, 0.0), 0.3)], 0.0)
    nav.update_scan(np.zeros((0, 3)), memnav.pose_matrix(0, 0, 0.5, 0), 0.0)
    t0 = time.perf_counter()
    cmd = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (5.0, 0.0), 0.4)
    call_ms = (time.perf_counter() - t0) * 1e3
    circles = [r for r in cmd.diagnostics.rows]
    assert circles and abs(circles[0].h - (2.6 - 0.3 - 0.25 - 0.05)) < 0.1  # the person is 2.6 m away at t = 0.4
    # step_ms [ms] is the whole call: it holds the controller's own step [us] and fits in the caller's timing.
    assert cmd.diagnostics.total_us * 1e-3 <= cmd.step_ms <= call_ms


@pytest.mark.slow
def test_episode_outputs_hold_what_the_episode_holds(hospital, tmp_path):
    ep = run_episode(hospital, "H6", config=short(3.0), frame_every=0.5)
    written = write_episode(ep, hospital, tmp_path)
    assert written == ["metrics.json", "trajectory.png", "timeline.png", "memory.png", "cameras.png", "animation.gif"]
    assert json.loads((tmp_path / "metrics.json").read_text()) == ep.metrics
    # Pixel sizes from the figure sizes [in] and dpi of memnav.viz; memory.png has the true map beside the grid.
    for name, (height, width) in {"trajectory.png": (880, 880), "timeline.png": (825, 1100),
                                  "memory.png": (770, 1540), "cameras.png": (540, 4 * 360)}.items():
        assert image.imread(tmp_path / name).shape[:2] == (height, width), name
    with Image.open(tmp_path / "animation.gif") as gif:
        assert gif.size == (600, 600) and gif.n_frames == len(ep.frames) == 6


@pytest.mark.slow
def test_memnav_run_and_demo_write_the_runs_they_were_asked_for(tmp_path):
    from memnav.cli import main
    from memnav.sim.cameras import CameraRig

    assert main(["demo", "--out", str(tmp_path / "d"), "--timeout", "4", "--no-progress"]) == 0
    demo = json.loads((tmp_path / "d" / "metrics.json").read_text())
    assert (demo["world"], demo["scenario"], demo["seed"], demo["steps"]) == ("hospital", "H6", 0, 80)
    with Image.open(tmp_path / "d" / "animation.gif") as gif:
        assert gif.n_frames == 8  # a frame every 0.5 s of the 4 s
    assert main(["run", "--world", "warehouse", "--scenario", "W1", "--seed", "2", "--timeout", "3",
                 "--no-animation", "--no-progress", "--out", str(tmp_path / "r")]) == 0
    m = json.loads((tmp_path / "r" / "metrics.json").read_text())
    assert not (tmp_path / "r" / "animation.gif").exists()
    same = run_episode(SimWorld.builtin("warehouse"), "W1", seed=2, config=short(3.0), cameras=CameraRig()).metrics
    timings = ("control_step_ms", "scan_ms", "route_plan_ms")
    assert {k: v for k, v in m.items() if k not in timings + ("detection",)} == \
        {k: v for k, v in same.items() if k not in timings + ("detection",)}
    assert {k: v for k, v in m["detection"].items() if k != "perception_ms"} == \
        {k: v for k, v in same["detection"].items() if k != "perception_ms"}
    assert main(["run", "--world", "hospital", "--scenario", "H9", "--out", str(tmp_path / "x")]) == 2
    assert main(["run", "--map", str(tmp_path / "nope.yaml"), "--scenarios", "s.yaml", "--scenario", "A"]) == 2


def test_the_navigator_steers_to_the_route_waypoint_and_without_a_route_to_the_goal(hospital):
    # H1 starts in an office, the goal 10 m away behind its walls: the waypoints are on the
    # route, never the goal itself.
    goal = np.asarray(hospital.scenarios["H1"].goal, dtype=float)
    ep = run_episode(hospital, "H1", people=False, config=short(3.0), frame_every=0.5)
    route = ep.navigator.route
    assert route is not None and route.found
    assert route.length > np.linalg.norm(goal - route.path[0])
    assert all(np.linalg.norm(f["waypoint"] - goal) > 1.0 for f in ep.frames)
    plain = MemnavConfig.from_dict({"sim": {"timeout": 1.0}, "route": {"enabled": False}})
    ep = run_episode(hospital, "H1", people=False, config=plain, frame_every=0.5)
    assert ep.navigator.route is None
    assert all(np.array_equal(f["waypoint"], goal) for f in ep.frames)


def test_a_navigator_reset_and_reused_drives_the_episode_a_new_one_drives(hospital):
    cfg = MemnavConfig().replace("sim.timeout", 10.0)
    first = run_episode(hospital, "H2", seed=0, perception="sim-truth", config=cfg)
    again = run_episode(hospital, "H2", seed=0, perception="sim-truth", config=cfg, navigator=first.navigator)
    assert again.navigator is first.navigator
    assert first.metrics["steps"] == again.metrics["steps"] == 200
    assert np.array_equal(first.states, again.states)
    with pytest.raises(ValueError, match="configuration is not the episode's"):
        run_episode(hospital, "H2", seed=0, perception="lidar", config=cfg, navigator=first.navigator)
