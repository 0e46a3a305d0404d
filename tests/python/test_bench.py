"""memnav bench: the Table I instrument (plan, backends, episodes.jsonl, tables, paths
figure), the trajectory files and SPL's shortest path on the true map."""

import csv
import json
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from memnav import _core
from memnav.bench import make_plan, run_bench
from memnav.bench.plan import world_sources
from memnav.bench import task as task_module
from memnav.cli import main
from memnav.config import MemnavConfig
from memnav.eval.metrics import spl, summarize
from memnav.eval.shortest_path import shortest_path
from memnav.eval.trajectory_record import metrics_from_trajectory, read_trajectory, write_trajectory
from memnav.io.ros_map import RosMap
from memnav.sim.methods import METHODS
from memnav.sim.scenarios import list_worlds, load_world
from memnav.sim.world import SimWorld

QUICK = ["--timeout", "3", "--perception", "sim-truth", "--no-people", "--seeds", "1", "--no-progress"]
# What differs between two runs of the same episode: wall-clock times.
TIMING = {"wall_s", "control_step_ms", "scan_ms", "route_plan_ms"}


def lines(path):
    return [json.loads(line) for line in Path(path, "episodes.jsonl").read_text().splitlines()]


def without_timing(record):
    return {k: v for k, v in record.items() if k not in TIMING}


def by_key(records):
    return {(r["world"], r["scenario"], r["method"], r["perception"], r["seed"]): r for r in records}


def bench(*args):
    return main(["bench", *args])


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """2 methods x 1 scenario x 1 seed, in a pool of two spawned workers."""
    out = tmp_path_factory.mktemp("smoke")
    assert bench("--methods", "memnav", "mcbf", "--scenarios", "W1", "--jobs", "2", "--out", str(out), *QUICK) == 0
    return out


# ---------------------------------------------------------------- shortest path and SPL

def room(width_m=10.0, height_m=8.0, res=0.05):
    """A walled room, occupancy (rows = y), lower-left corner at the origin."""
    occ = np.zeros((round(height_m / res), round(width_m / res)), np.int8)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    return occ


def test_shortest_path_in_an_empty_room_is_the_straight_line_and_the_search_path_is_octile():
    m = RosMap(room(), 0.05, (0.0, 0.0, 0.0))
    sp = shortest_path(m, (1.0, 1.0), (9.0, 5.0), 0.3)
    assert sp.length == pytest.approx(np.hypot(8.0, 4.0), abs=1e-9)
    # 8-connected: 4 m diagonal, 4 m straight, to within a cell at the ends.
    assert sp.grid_length == pytest.approx(4.0 + 4.0 * np.sqrt(2.0), abs=0.1) and sp.grid_length > sp.length + 0.5


def test_shortest_path_around_a_wall_end_wraps_the_inflated_corner():
    occ = room()
    occ[:120, 100] = 100  # a wall x in [5.00, 5.05], from the floor to y = 6.0
    m = RosMap(occ, 0.05, (0.0, 0.0, 0.0))
    r = 0.3
    start, goal = np.array([2.0, 3.0]), np.array([8.0, 3.0])
    # A cell is free when its centre is r + half a cell from every wall cell's centre: the
    # wall's end is a disc of radius R about the top wall cell's centre C. The taut string
    # goes along the tangent from start, around the disc, and along the tangent to goal.
    c, big_r = np.array([5.025, 5.975]), r + 0.025
    d1, d2 = np.linalg.norm(start - c), np.linalg.norm(goal - c)
    between = np.arccos((start - c) @ (goal - c) / (d1 * d2))
    arc = 2 * np.pi - between - np.arccos(big_r / d1) - np.arccos(big_r / d2)
    expected = np.sqrt(d1 ** 2 - big_r ** 2) + np.sqrt(d2 ** 2 - big_r ** 2) + big_r * arc
    sp = shortest_path(m, start, goal, r)
    # Its corners are cell centres just outside the disc: a little longer, never shorter.
    assert expected - 1e-6 <= sp.length <= expected + 0.08
    assert sp.length < sp.grid_length


def test_no_path_for_a_disc_wider_than_the_gap():
    occ = room()
    occ[:, 100] = 100
    occ[70:80, 100] = 0  # a 0.5 m gap in a wall across the room
    m = RosMap(occ, 0.05, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="no path for a disc of radius 0.3 m"):
        shortest_path(m, (2.0, 3.75), (8.0, 3.75), 0.3)
    assert shortest_path(m, (2.0, 3.75), (8.0, 3.75), 0.2).length == pytest.approx(6.0, abs=1e-6)
    occ[70:80, 100] = 100
    with pytest.raises(ValueError, match="no path"):
        shortest_path(RosMap(occ, 0.05, (0.0, 0.0, 0.0)), (2.0, 3.75), (8.0, 3.75), 0.2)
    with pytest.raises(ValueError, match="radius"):
        shortest_path(m, (2.0, 3.75), (8.0, 3.75), 0.0)


def test_shortest_path_agrees_with_the_scenario_files_checks():
    for name in ("hospital", "warehouse"):
        world = SimWorld.builtin(name)
        for sc in world.scenarios.values():
            checks = sc.raw["checks"]
            sp = shortest_path(world.truth, sc.start, sc.goal, 0.3)  # the checks' robot radius
            # The same 8-connected search over the same clearance: the same length, to a cell or two.
            assert sp.grid_length == pytest.approx(checks["astar_path_length_m"], abs=0.15), sc.id
            # Pulled taut it is shorter, by at most the 8 % an 8-connected path can add, and
            # never shorter than the straight line.
            assert checks["straight_line_distance_m"] - 0.01 <= sp.length <= sp.grid_length + 1e-9, sc.id
            assert sp.length >= sp.grid_length / 1.0824 - 0.05, sc.id


def test_spl_and_its_mean():
    assert spl(True, 10.0, 12.5) == pytest.approx(0.8)
    assert spl(True, 10.0, 9.8) == 1.0  # stopped within the goal tolerance, short of l
    assert spl(False, 10.0, 3.0) == 0.0
    with pytest.raises(ValueError):
        spl(True, 0.0, 1.0)

    def run(success, tort, spl_value=None, error=False, ghosts=1):
        r = {"success": success, "timeout": not success and not error, "encounters": 2, "collisions": 1,
             "person_collision": True, "static_collisions": 0, "tortuosity": tort, "time_to_goal": 10.0,
             "min_person_distance": 0.1, "close_fraction": 0.2, "ghost_cells": {"max": ghosts, "end": 1}}
        if error:
            r.update(error="RuntimeError: boom", encounters=0, collisions=0, person_collision=False,
                     tortuosity=None, time_to_goal=None, min_person_distance=None, close_fraction=None,
                     ghost_cells=None)
        if spl_value is not None:
            r["spl"] = spl_value
        return r

    t = summarize([run(True, 1.5, 0.8), run(False, 3.5, 0.0, ghosts=3), run(False, None, 0.0, error=True)])
    assert t["spl"] == pytest.approx(0.8 / 3) and t["errors"] == 1 and t["runs"] == 3
    assert t["tortuosity"] == pytest.approx(2.5) and t["close_fraction"] == pytest.approx(0.2)
    assert (t["encounters"], t["collisions"], t["timeouts"]) == (4, 2, 1)
    assert (t["ghost_cells_max"], t["ghost_cells_end"]) == (3, 1.0)  # the run that raised counted none
    assert summarize([run(True, 1.5)])["spl"] is None  # episodes without l have no SPL


# ---------------------------------------------------------------- the run and its outputs

def test_smoke_writes_the_table_the_csv_and_the_figure(smoke):
    records = lines(smoke)
    assert sorted((r["method"], r["scenario"], r["seed"]) for r in records) == [("mcbf", "W1", 0), ("memnav", "W1", 0)]
    for r in records:
        assert r["perception"] == "sim-truth" and r["people_on"] is False and r["timeout_s"] == 3.0
        assert "error" not in r and r["steps"] == 60 and r["timeout"] and r["spl"] == 0.0
        assert r["shortest_path_length"] > np.hypot(5.9 + 3.0, -0.33 - 8.6)  # W1's start and goal
        assert Path(smoke, r["npz"]).is_file()
    md = Path(smoke, "table.md").read_text()
    assert "perception: sim-truth" in md and "people: off" in md and "timeout: 3 s" in md and "seeds: 0;" in md
    table = [line for line in md.splitlines() if line.startswith("| ")]
    assert table[0] == "| Method | warehouse W1 | Summary |"
    assert [row.split(" | ")[0] for row in table[1:]] == ["| memnav", "| mcbf"]
    for row, r in zip(table[1:], [by_key(records)[("warehouse", "W1", m, "sim-truth", 0)] for m in ("memnav", "mcbf")]):
        cell = f"0.0 / 0/0 / {r['tortuosity']:.2f}"
        assert row == f"| {r['method']} | {cell} | {cell} |"
    assert "Coll./Enc." in md and "Tort." in md and "Summary" in md  # the legend
    with open(smoke / "table.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["method"], r["scenario"]) for r in rows] == [("memnav", "W1"), ("memnav", "all"), ("mcbf", "W1"),
                                                           ("mcbf", "all")]
    assert {"spl", "timeout_share", "min_person_distance", "close_fraction", "control_step_ms_median",
            "control_step_ms_p99", "collision_rate", "tortuosity_of_successes", "ghost_cells_max"} <= set(rows[0])
    assert rows[0]["ghost_cells_max"] == "0"  # no people, a known world: nothing unexplained
    assert float(rows[0]["timeout_share"]) == 1.0 and float(rows[0]["spl"]) == 0.0 and rows[0]["runs"] == "1"
    assert Path(smoke, "paths.png").stat().st_size > 0


def test_the_pool_gives_the_same_episodes_as_a_serial_run(smoke, tmp_path):
    assert bench("--methods", "memnav", "mcbf", "--scenarios", "W1", "--out", str(tmp_path), *QUICK) == 0
    pooled, serial = by_key(lines(smoke)), by_key(lines(tmp_path))
    assert pooled.keys() == serial.keys()
    for key in pooled:
        assert without_timing(pooled[key]) == without_timing(serial[key])


def test_resume_adds_nothing_when_all_is_done(smoke, capsys):
    before = (smoke / "episodes.jsonl").read_bytes()
    assert bench("--methods", "memnav", "mcbf", "--scenarios", "W1", "--out", str(smoke), "--resume", "--jobs", "2",
                 *QUICK) == 0
    assert "ran 0 episodes" in capsys.readouterr().out
    assert (smoke / "episodes.jsonl").read_bytes() == before


def test_resume_appends_the_missing_episodes_only(tmp_path):
    args = ["--methods", "mcbf", "--scenarios", "W1", "--out", str(tmp_path), *QUICK]
    assert bench(*args) == 0
    first = (tmp_path / "episodes.jsonl").read_bytes()
    assert bench(*args, "--seeds", "2", "--resume") == 0  # the later --seeds wins
    after = (tmp_path / "episodes.jsonl").read_bytes()
    assert after.startswith(first)
    assert [r["seed"] for r in lines(tmp_path)] == [0, 1]
    assert "| mcbf | " in (tmp_path / "table.md").read_text() and "seeds: 0-1;" in (tmp_path / "table.md").read_text()


def test_worlds_are_built_in_names_repeated_or_all():
    assert [w.name for w in world_sources(None, None, None, None)] == list_worlds() == ["hospital", "warehouse"]
    assert [w.name for w in world_sources(["warehouse", "all"], None, None, None)] == list_worlds()
    plan = make_plan(methods=["mcbf", "memnav", "mcbf"], worlds=["warehouse", "warehouse"], seeds=2,
                     perception="lidar")
    assert [t.key for t in plan.tasks] == [("warehouse", s, m, "lidar", k) for s in ("W1", "W2")
                                           for m in ("mcbf", "memnav") for k in (0, 1)]
    assert plan.tasks[0].npz == "episodes/warehouse_W1_mcbf_lidar_s0.npz"


def one_line_error(capsys, *args):
    code = bench(*args)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("memnav: error: "), err
    return err[0]


def test_bad_inputs_are_one_line_errors_before_anything_runs(tmp_path, capsys):
    out = str(tmp_path / "out")
    common = ["--out", out, *QUICK]
    line = one_line_error(capsys, "--methods", "memnav", "nosuch", "--scenarios", "W1", *common)
    assert "unknown method 'nosuch'" in line and all(m in line for m in METHODS)
    line = one_line_error(capsys, "--scenarios", "W9", *common)
    assert "no scenario 'W9'" in line and "H1" in line and "W2" in line
    line = one_line_error(capsys, "--world", "moon", *common)
    assert "unknown world 'moon'" in line and "hospital" in line
    assert "map file not found" in one_line_error(capsys, "--map", str(tmp_path / "none.yaml"), "--scenarios",
                                                  str(tmp_path / "s.yaml"), *common)
    for value in ("0", "x", "-2"):
        assert f"--seeds must be a whole number >= 1, got '{value}'" in one_line_error(
            capsys, "--scenarios", "W1", "--out", out, "--seeds", value, "--no-progress")
        assert f"--jobs must be a whole number >= 1, got '{value}'" in one_line_error(
            capsys, "--scenarios", "W1", "--jobs", value, *common)
    assert "--ray-address goes with --backend ray" in one_line_error(capsys, "--ray-address", "auto", *common)
    assert "unknown backend 'spark'" in one_line_error(capsys, "--backend", "spark", *common)
    assert "--map needs --scenarios" in one_line_error(capsys, "--map", str(load_world("warehouse").map_yaml), *common)
    assert not Path(out).exists()  # nothing ran, nothing was written


def test_ray_missing_or_unreachable_is_a_one_line_error(tmp_path, capsys, monkeypatch):
    out = str(tmp_path / "out")
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails as if not installed
    line = one_line_error(capsys, "--scenarios", "W1", "--backend", "ray", "--out", out, *QUICK)
    assert "--backend ray needs Ray: pip install 'memnav[bench-ray]'" in line
    assert not Path(out).exists()


def test_a_custom_map_runs_and_names_the_ids_of_its_file(tmp_path, capsys):
    folder = load_world("warehouse").folder
    files = ["--map", str(folder / "map.yaml"), "--obstacles", str(folder / "obstacles.json")]
    line = one_line_error(capsys, *files, "--scenarios", str(folder / "scenarios.yaml"), "H1", "--out",
                          str(tmp_path), *QUICK)
    assert "no scenario 'H1'" in line and "(known: W1, W2)" in line
    assert bench(*files, "--scenarios", str(folder / "scenarios.yaml"), "W2", "--methods", "mcbf", "--timeout", "1",
                 "--out", str(tmp_path), *QUICK[2:]) == 0
    (r,) = lines(tmp_path)
    assert (r["world"], r["scenario"], r["map_yaml"]) == ("map", "W2", str((folder / "map.yaml").resolve()))
    assert "map W2" in (tmp_path / "table.md").read_text()


def test_a_full_folder_needs_resume_and_keeps_its_episodes(smoke, tmp_path, capsys):
    before = (smoke / "episodes.jsonl").read_bytes()
    line = one_line_error(capsys, "--methods", "memnav", "--scenarios", "W1", "--out", str(smoke), *QUICK)
    assert "already holds 2 episodes" in line and "--resume" in line
    line = one_line_error(capsys, "--methods", "memnav", "--scenarios", "W1", "--out", str(smoke), "--resume",
                          *QUICK, "--timeout", "4")
    assert "timeout [s] 3.0, this run has 4.0" in line
    assert (smoke / "episodes.jsonl").read_bytes() == before


def test_an_episode_that_raises_is_recorded_as_a_failure(tmp_path, monkeypatch):
    real = task_module.run_episode

    def flaky(world, scenario, method, **kwargs):
        if method == "mcbf":
            raise RuntimeError("the controller fell over")
        return real(world, scenario, method, **kwargs)

    monkeypatch.setattr(task_module, "run_episode", flaky)
    cfg = MemnavConfig().replace("sim.timeout", 1.0)
    plan = make_plan(methods=["memnav", "mcbf"], scenario_ids=["W1"], seeds=1, perception="sim-truth", config=cfg,
                     people=False, out=tmp_path)
    result = run_bench(plan, tmp_path, progress=False)
    assert (result.ran, result.raised) == (2, 1)
    failed = by_key(lines(tmp_path))[("warehouse", "W1", "mcbf", "sim-truth", 0)]
    assert failed["error"] == "RuntimeError: the controller fell over" and "flaky" in failed["traceback"]
    assert failed["success"] is False and failed["npz"] is None and failed["tortuosity"] is None
    md = (tmp_path / "table.md").read_text()
    assert "| mcbf | 0.0 / 0/0 / -- (1 raised) |" in md and "1 raised" in md.splitlines()[2]


def test_trajectory_files_recompute_the_metrics_of_their_lines(tmp_path):
    cfg = MemnavConfig().replace("sim.timeout", 6.0)
    plan = make_plan(methods=["memnav"], worlds=["hospital"], scenario_ids=["H6"], seeds=1, perception="sim-truth",
                     config=cfg, people=True, out=tmp_path)
    run_bench(plan, tmp_path, progress=False)
    (line,) = lines(tmp_path)
    assert line["encounters"] > 0 and line["people"] == 20  # people pass by in these 6 s
    t = read_trajectory(tmp_path / line["npz"])
    k = len(t["states"])
    assert t["states"].shape == (k, 3) and t["people_xy"].shape == (k, 20, 2) and t["people_radius"].shape == (20,)
    assert t["robot_radius"] == cfg.robot.radius and t["dt"] == cfg.control.dt
    assert np.allclose(t["start"], line["start"]) and np.allclose(t["goal"], line["goal"])
    again = metrics_from_trajectory(tmp_path / line["npz"])
    for key, value in again.items():
        if key == "control_step_ms":
            continue  # recomputed from the recorded times, so equal, but a timing
        assert line[key] == (pytest.approx(value) if isinstance(value, float) else value), key
    assert again["control_step_ms"] == pytest.approx(line["control_step_ms"])


def test_a_trajectory_file_of_a_controller_without_a_solver(tmp_path):
    # 5 m along x at 1 m/s to the goal, past a person standing 0.3 m off the line; a
    # sampling controller (no QP: no solver status) that braked for the last 40 steps.
    k = 101
    states = np.column_stack([np.linspace(0.0, 5.0, k), np.zeros(k), np.zeros(k)])
    nominal, braking = _core.ControlOutcome.NOMINAL, _core.ControlOutcome.BRAKING
    episode = SimpleNamespace(states=states, people_xy=np.tile([[[2.5, 0.3]]], (k, 1, 1)),
                              people_radius=np.array([0.3]), clearance=np.full(k, 1.0),
                              commands=np.tile([1.0, 0.0], (k - 1, 1)), step_ms=np.full(k - 1, 0.5),
                              outcomes=[nominal] * 60 + [braking] * 40, solver_statuses=[None] * (k - 1), dt=0.05,
                              goal=np.array([5.0, 0.0]))
    path = write_trajectory(tmp_path / "e.npz", episode, MemnavConfig(), (0.0, 0.0, 0.0), 4.0)
    m = metrics_from_trajectory(path)
    assert m["success"] and m["time_to_goal"] == pytest.approx(5.0) and m["path_length"] == pytest.approx(5.0)
    assert (m["encounters"], m["collisions"]) == (1, 1) and m["spl"] == pytest.approx(0.8)
    assert (m["outcome_steps"]["nominal"], m["outcome_steps"]["braking"]) == (60, 40)
    assert sum(m["solver_status_steps"].values()) == 0
    assert list(read_trajectory(path)["solver_statuses"]) == [-1] * (k - 1)


def test_paths_png_has_one_framed_panel_per_scenario(tmp_path):
    ndimage = pytest.importorskip("scipy.ndimage")
    from matplotlib.image import imread

    from memnav.bench.paths_figure import FRAME_COLOUR

    assert bench("--methods", "mcbf", "--scenarios", "W1", "W2", "H6", "--timeout", "1", "--out", str(tmp_path),
                 *QUICK[2:]) == 0
    image = imread(tmp_path / "paths.png")[..., :3]
    frame = np.all(np.abs(image - np.asarray(FRAME_COLOUR)) < 0.05, axis=2)
    labels, n = ndimage.label(frame, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())[1:]
    assert np.sum(sizes > 200) == 3


@pytest.mark.slow  # a local Ray instance starts in about 3 s, its workers import memnav: 8-10 s in all
def test_the_ray_backend_gives_the_local_episodes(smoke, tmp_path):
    pytest.importorskip("ray")
    t0 = time.perf_counter()
    assert bench("--methods", "memnav", "mcbf", "--scenarios", "W1", "--backend", "ray", "--jobs", "2", "--out",
                 str(tmp_path), *QUICK) == 0
    print(f"ray run: {time.perf_counter() - t0:.1f} s")
    local, remote = by_key(lines(smoke)), by_key(lines(tmp_path))
    assert local.keys() == remote.keys()
    for key in local:
        assert without_timing(local[key]) == without_timing(remote[key])
