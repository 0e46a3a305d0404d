"""CrowdNav's protocol in memnav: the circle-crossing placement, the ORCA people, the ORCA
robot, the first person contact ending an episode, and ``memnav bench --suite crowdnav``."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from memnav.bench import make_plan, run_bench
from memnav.bench.crowdnav_table import crowdnav_summary
from memnav.cli import main
from memnav.config import MemnavConfig
from memnav.sim.circle_crossing import CROWDNAV_SETTINGS, CircleCrossing, crowdnav_world
from memnav.sim.orca_crowd import OrcaCrowd
from memnav.sim.runner import run_episode

pytest.importorskip("pyrvo")

CROWDNAV = MemnavConfig().with_overrides(CROWDNAV_SETTINGS)


@dataclasses.dataclass(frozen=True)
class FixedCrowd:
    """People from given starts to given goals, the same in every episode."""

    starts: tuple
    goals: tuple
    speed: float = 1.0
    radius: float = 0.3

    def people(self, seed, robot_radius, dt):
        return OrcaCrowd(self.starts, self.goals, self.speed, self.radius, dt).people()


def world_with(crowd):
    """The open CrowdNav floor with its scenario's people replaced by ``crowd``."""
    world = crowdnav_world()
    scenario = dataclasses.replace(world.scenarios["circle_crossing"], crowd=crowd)
    return dataclasses.replace(world, scenarios={scenario.id: scenario})


# ---------------------------------------------------------------- placement and people

def test_circle_crossing_places_people_apart_on_the_circle_with_opposite_goals():
    crowd = CircleCrossing()
    for seed in range(50):
        starts, goals = crowd.placements(seed, robot_radius=0.3)
        assert starts.shape == (crowd.humans, 2)
        np.testing.assert_array_equal(goals, -starts)
        # On the circle, moved at most half a metre in x and in y.
        assert np.all(np.abs(np.linalg.norm(starts, axis=1) - 4.0) <= 0.5 * np.sqrt(2) + 1e-12)
        robot_start, robot_goal = crowd.robot_start_and_goal()
        spacing = 0.3 + 0.3 + 0.2
        for i, s in enumerate(starts):
            assert np.linalg.norm(s - robot_start[:2]) >= spacing and np.linalg.norm(s - robot_goal) >= spacing
            for j in range(i):
                assert np.linalg.norm(s - starts[j]) >= spacing and np.linalg.norm(s - goals[j]) >= spacing
    a, b = crowd.placements(7, 0.3), crowd.placements(7, 0.3)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.allclose(crowd.placements(8, 0.3)[0], a[0])


def test_orca_people_pass_each_other_head_on_and_stop_at_their_goals():
    crowd = OrcaCrowd([(-3.0, 0.0), (3.0, 0.05)], [(3.0, 0.0), (-3.0, 0.05)], speed=1.0, radius=0.3, dt=0.05)
    a, b = crowd.people()
    gaps = []
    for k in range(240):  # 12 s
        (pa, _), (pb, _) = a.state(k * 0.05), b.state(k * 0.05)
        gaps.append(np.linalg.norm(pa - pb))
    assert min(gaps) >= 0.6 - 1e-3  # the discs never overlap
    assert min(gaps) < 1.0          # they did meet
    np.testing.assert_allclose(pa, (3.0, 0.0), atol=0.05)
    np.testing.assert_allclose(pb, (-3.0, 0.05), atol=0.05)
    assert np.linalg.norm(a.state(12.0)[1]) < 0.05
    with pytest.raises(ValueError, match="already at"):
        a.state(1.0)


# ---------------------------------------------------------------- the episode

def test_a_person_contact_ends_the_episode_as_a_collision():
    world = world_with(FixedCrowd(((0.0, -3.6),), ((0.0, -3.6),)))  # standing 0.4 m from the robot's start
    episode = run_episode(world, "circle_crossing", "memnav", 0, CROWDNAV, perception="sim-truth")
    m = episode.metrics
    assert m["end"] == "person_collision" and not m["success"] and not m["timeout"]
    assert m["collisions"] == 1 and m["steps"] == 0
    # Without the protocol's rule, the same contact does not end the episode.
    apart = run_episode(world, "circle_crossing", "memnav", 0,
                        CROWDNAV.replace("sim.person_contact_ends_episode", False).replace("sim.timeout", 1.0),
                        perception="sim-truth")
    assert apart.metrics["end"] == "timeout" and apart.metrics["steps"] == 20


@pytest.mark.parametrize("method", ["orca", "memnav"])
def test_the_robot_goes_around_a_standing_person_to_its_goal(method):
    world = world_with(FixedCrowd(((0.1, 0.0),), ((0.1, 0.0),)))  # on the straight way across
    m = run_episode(world, "circle_crossing", method, 0, CROWDNAV, perception="sim-truth").metrics
    assert m["end"] == "goal" and m["success"]
    assert m["min_person_distance"] > 0.0 and m["collisions"] == 0  # around it: the straight way passes 0.1 m off


def test_the_orca_robot_gives_way_to_a_person_walking_at_it():
    world = world_with(FixedCrowd(((0.0, 3.0),), ((0.0, -5.0),)))  # head-on, blind to the robot
    episode = run_episode(world, "circle_crossing", "orca", 0, CROWDNAV, perception="sim-truth")
    m = episode.metrics
    assert m["end"] == "goal" and m["collisions"] == 0 and m["encounters"] == 1
    assert np.abs(episode.states[:, 0]).max() > 0.3  # it stepped aside; the person walked straight on
    np.testing.assert_allclose(episode.people_xy[:, 0, 0], 0.0, atol=1e-6)


# ---------------------------------------------------------------- the suite

@pytest.mark.slow
def test_people_leave_no_ghost_cells_in_open_space_on_memnavs_own_lidar():
    # CrowdNav's crossing, seeds 0-9, memnav's own LiDAR perception: once a person has been
    # gone for 2 s, their cells are gone from the grid in nearly every episode (over the
    # protocol's 500 episodes 85 % end with none, 0.9 cells on average; docs/people.md), and
    # what stays is a few cells. With the rays that return nothing left out and the paper's
    # disc alone, their returns stay.
    world = crowdnav_world()
    paper_grid = CROWDNAV.replace("sim.lidar_no_return_points", False).replace("grid.vacate_margin", 0.0)

    def ghosts_at_the_end(config):
        return [run_episode(world, "circle_crossing", "memnav", seed, config, perception="lidar")
                .metrics["ghost_cells"]["end"] for seed in range(10)]

    ours = ghosts_at_the_end(CROWDNAV)
    assert sum(g == 0 for g in ours) >= 8 and sum(ours) <= 15, ours
    assert min(ghosts_at_the_end(paper_grid)) >= 20


def test_crowdnav_summary_on_hand_made_episodes():
    def line(end, steps, close, time=None):
        return {"end": end, "success": end == "goal", "steps": steps, "close_fraction": close,
                "time_to_goal": time, "encounters": 2, "collisions": int(end == "person_collision")}

    s = crowdnav_summary([line("goal", 200, 0.1, 10.0), line("goal", 300, 0.0, 15.0),
                          line("person_collision", 100, 0.5), line("timeout", 400, 0.0)])
    assert s["episodes"] == 4 and s["other"] == 0
    assert (s["success"], s["collision"], s["timeout"]) == (0.5, 0.25, 0.25)
    assert s["time"] == pytest.approx(12.5)
    assert s["danger"] == pytest.approx((20 + 50) / 1000)  # steps pooled, not episodes averaged
    assert s["collisions_per_encounter"] == pytest.approx(1 / 8)


def test_the_suite_runs_its_protocol_and_writes_the_crowdnav_table(tmp_path):
    plan = make_plan(suite="crowdnav", seeds=2, out=tmp_path)
    assert {t.method for t in plan.tasks} == {"memnav", "orca"} and len(plan.tasks) == 4
    assert {t.perception for t in plan.tasks} == {"sim-truth"}
    assert plan.settings["timeout_s"] == 25.0
    assert plan.tasks[0].config.robot.radius == 0.3 and plan.tasks[0].config.sim.person_contact_ends_episode
    result = run_bench(plan, tmp_path, progress=False)
    assert result.ran == 4 and result.raised == 0 and "crowdnav.md" in result.written
    records = [json.loads(line) for line in (tmp_path / "episodes.jsonl").read_text().splitlines()]
    assert all(r["people"] == 5 and r["end"] in ("goal", "person_collision", "timeout") for r in records)
    table = (tmp_path / "crowdnav.md").read_text()
    assert "| memnav | 2 |" in table and "| orca | 2 |" in table and "| SARL | 0.99 | 0.01 |" in table
    assert (tmp_path / "paths.png").stat().st_size > 0


def test_the_suite_refuses_worlds_and_a_timeout_of_its_own(tmp_path, capsys):
    for extra in (["--world", "hospital"], ["--scenarios", "H1"], ["--timeout", "10"]):
        assert main(["bench", "--suite", "crowdnav", "--out", str(tmp_path / "x"), "--no-progress", *extra]) == 2
        assert "memnav: error: " in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown suite 'crowdsim'"):
        make_plan(suite="crowdsim")
    assert not Path(tmp_path / "x").exists()
