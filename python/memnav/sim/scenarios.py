"""The scenarios the simulator runs (a start, a goal and the people's routes, from a
scenarios YAML) and the worlds that ship with memnav: AWS RoboMaker hospital and small
warehouse.

Each world folder holds a ROS map (``map.yaml`` + ``map.pgm``), ``obstacles.json``
(polygons with heights) and ``scenarios.yaml``; ``data/worlds/README.md`` documents them.
They are package data, so nothing is read from outside the installed package.
"""

from __future__ import annotations

import math

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

__all__ = ["World", "Scenario", "Human", "list_worlds", "load_world", "parse_scenarios"]


@dataclass(frozen=True)
class Human:
    """A person walking a closed loop of waypoints [m] at ``speed`` [m/s]; a two-point
    loop walks back and forth."""

    waypoints: np.ndarray  # (K, 2)
    speed: float
    radius: float


@dataclass(frozen=True)
class Scenario:
    """A start pose, a goal, a reference path and the people, in the world frame [m, rad].

    The people walk the routes of ``humans``, or, where ``crowd`` is set, they are the
    crowd's (an object whose ``people(seed, robot_radius, dt)`` gives the walkers of an
    episode, e.g. ``memnav.sim.circle_crossing.CircleCrossing``)."""

    id: str
    start: tuple[float, float, float]
    goal: tuple[float, float]
    description: str
    reference_path: np.ndarray  # (K, 2) A* waypoints [m]
    humans: tuple  # of Human
    raw: dict  # the scenario's full YAML entry (checks, ...)
    crowd: object | None = None


@dataclass(frozen=True)
class World:
    name: str
    folder: Path
    scenarios: dict[str, Scenario]

    @property
    def map_yaml(self) -> Path:
        return self.folder / "map.yaml"

    def scenario(self, scenario_id: str) -> Scenario:
        if scenario_id not in self.scenarios:
            known = ", ".join(self.scenarios)
            raise KeyError(f"world '{self.name}' has no scenario '{scenario_id}' (known: {known})")
        return self.scenarios[scenario_id]


def _worlds_root() -> Path:
    return Path(str(resources.files("memnav").joinpath("data", "worlds")))


def list_worlds() -> list[str]:
    return sorted(p.name for p in _worlds_root().iterdir() if (p / "map.yaml").is_file())


def load_world(name: str) -> World:
    """A packaged world by name (``hospital`` or ``warehouse``)."""
    folder = _worlds_root() / name
    if not (folder / "map.yaml").is_file():
        raise KeyError(f"unknown world '{name}' (known: {', '.join(list_worlds())})")
    return World(name, folder, parse_scenarios(yaml.safe_load((folder / "scenarios.yaml").read_text())))


def parse_scenarios(data) -> dict[str, Scenario]:
    """Scenarios from the parsed YAML (schema of data/worlds/README.md); a missing or bad
    field (a position that is not finite, a speed below 0) raises ValueError naming the
    scenario."""
    if not isinstance(data, dict) or not isinstance(data.get("scenarios"), list):
        raise ValueError("scenarios file: expected a top-level 'scenarios' list")
    scenarios = {}
    for k, entry in enumerate(data["scenarios"]):
        if not isinstance(entry, dict):
            raise ValueError(f"scenario #{k}: expected a mapping, got {entry!r}")
        sid = str(entry.get("id", f"#{k}"))
        try:
            scenarios[sid] = _scenario(sid, entry)
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ValueError(f"scenario '{sid}': missing or bad field {e}") from None
    return scenarios


def _finite(values, what: str) -> tuple:
    out = tuple(float(v) for v in values)
    if not all(math.isfinite(v) for v in out):
        raise ValueError(f"{what} must be finite, got {out}")
    return out


def _human(entry: dict) -> Human:
    waypoints = np.asarray(entry["waypoints"], dtype=np.float64).reshape(-1, 2)
    speed, radius = float(entry["speed"]), float(entry.get("radius", 0.3))
    if not (len(waypoints) and np.isfinite(waypoints).all()):
        raise ValueError(f"a person's waypoints must be finite [x, y] pairs, got {entry['waypoints']!r}")
    if not (math.isfinite(speed) and speed >= 0.0 and math.isfinite(radius) and radius > 0.0):
        raise ValueError(f"a person's speed (>= 0) and radius (> 0) must be finite, got {speed}, {radius}")
    return Human(waypoints, speed, radius)


def _scenario(sid: str, entry: dict) -> Scenario:
    s, g = entry["start"], entry["goal"]
    return Scenario(
        id=sid,
        start=_finite((s["x"], s["y"], s.get("yaw", 0.0)), "start (x, y, yaw)"),
        goal=_finite((g["x"], g["y"]), "goal (x, y)"),
        description=str(entry.get("description", "")),
        reference_path=np.asarray(entry.get("astar_waypoints", []), dtype=np.float64).reshape(-1, 2),
        humans=tuple(_human(h) for h in entry.get("humans", [])),
        raw=entry,
    )
