"""One benchmark episode as a task a worker process (or a Ray task) runs on its own: the
task names the world, scenario, method, perception and seed; the worker runs the episode,
writes its trajectory file and returns the episode's line of ``episodes.jsonl`` (a
JSON-able dict). The episode's navigator cannot be pickled, so nothing but that dict
comes back. An episode that raises comes back as a failed episode carrying the error."""

from __future__ import annotations

import functools
import logging
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from ..config import MemnavConfig
from ..eval.metrics import spl
from ..eval.trajectory_record import write_trajectory
from ..sim.circle_crossing import CROWDNAV_WORLD, crowdnav_world
from ..sim.methods import method_config
from ..sim.runner import run_episode
from ..sim.world import SimWorld

__all__ = ["WorldSource", "EpisodeTask", "run_task", "failed_record", "episode_key", "GENERATED_WORLDS"]

# Worlds made in code, by name: a suite's open floor.
GENERATED_WORLDS = {CROWDNAV_WORLD: crowdnav_world}


@dataclass(frozen=True)
class WorldSource:
    """Where a world comes from: a built-in world's ``name``, a ROS ``map_yaml`` with
    optional ``obstacles`` polygons and a ``scenarios`` file (absolute paths; ``name`` is
    the map's file stem, as ``SimWorld.from_files`` names it), or, ``generated``, the world
    of ``GENERATED_WORLDS`` that ``name`` names."""

    name: str
    map_yaml: str | None = None
    obstacles: str | None = None
    scenarios: str | None = None
    generated: bool = False

    def load(self) -> SimWorld:
        return _load_world(self)


@functools.lru_cache(maxsize=4)
def _load_world(source: WorldSource) -> SimWorld:
    """The world, loaded once per process."""
    if source.generated:
        return GENERATED_WORLDS[source.name]()
    if source.map_yaml is None:
        return SimWorld.builtin(source.name)
    return SimWorld.from_files(source.map_yaml, source.obstacles, source.scenarios)


@dataclass(frozen=True)
class EpisodeTask:
    """One episode to run, the settings its line records, and where its trajectory goes.

    ``shortest_path_length`` [m] is the l of SPL for the scenario and the method's robot;
    ``settings`` are the run-wide values each line carries (people on or off, timeout,
    configuration digest); ``out`` is the benchmark folder."""

    source: WorldSource
    scenario: str
    method: str
    perception: str
    seed: int
    people: bool
    config: MemnavConfig
    shortest_path_length: float
    start: tuple
    goal: tuple
    settings: dict
    out: str

    @property
    def key(self) -> tuple:
        return (self.source.name, self.scenario, self.method, self.perception, self.seed)

    @property
    def npz(self) -> str:
        """The trajectory file, relative to the benchmark folder."""
        return f"episodes/{self.source.name}_{self.scenario}_{self.method}_{self.perception}_s{self.seed}.npz"

    def identity(self) -> dict:
        """The fields that name the episode and its settings in its line."""
        return {"world": self.source.name, "scenario": self.scenario, "method": self.method,
                "perception": self.perception, "seed": self.seed, **self.settings,
                "map_yaml": self.source.map_yaml, "start": list(self.start), "goal": list(self.goal),
                "shortest_path_length": self.shortest_path_length}


def episode_key(record: dict) -> tuple:
    """(world, scenario, method, perception, seed) of a line of episodes.jsonl."""
    return (record["world"], record["scenario"], record["method"], record["perception"], int(record["seed"]))


def failed_record(task: EpisodeTask, error: str, details: str = "") -> dict:
    """The line of an episode that raised: a failure with no trajectory."""
    return {**task.identity(), "success": False, "end": "error", "timeout": False, "error": error, "traceback": details,
            "encounters": 0, "collisions": 0, "collisions_per_encounter": 0.0, "person_collision": False,
            "static_collisions": 0, "first_static_contact": None, "tortuosity": None, "path_length": None, "time_to_goal": None,
            "min_person_distance": None, "close_fraction": None, "min_clearance": None, "ghost_cells": None,
            "control_step_ms": {"median": None, "p99": None}, "steps": 0, "spl": 0.0, "npz": None}


def run_task(task: EpisodeTask) -> dict:
    """Runs the episode, writes its trajectory file and returns its line."""
    # The line records what the navigator's log says (each step's outcome); the warnings of
    # many episodes at once would bury the progress bar.
    logging.getLogger("memnav.navigator").setLevel(logging.ERROR)
    t0 = time.perf_counter()
    try:
        world = task.source.load()
        episode = run_episode(world, task.scenario, method=task.method, seed=task.seed, config=task.config,
                              people=task.people, perception=task.perception)
        write_trajectory(Path(task.out) / task.npz, episode, method_config(task.method, task.config), task.start,
                         task.shortest_path_length)
        m = episode.metrics
        record = {**task.identity(), **m, "spl": spl(m["success"], task.shortest_path_length, m["path_length"]),
                  "npz": task.npz}
    except Exception as e:  # an episode that raises is a failed episode, recorded, never dropped
        record = failed_record(task, f"{type(e).__name__}: {e}", traceback.format_exc())
    record["wall_s"] = time.perf_counter() - t0
    return record
