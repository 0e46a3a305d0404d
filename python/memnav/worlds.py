"""The worlds that ship with memnav: AWS RoboMaker hospital and small warehouse.

Each world folder holds a ROS map (``map.yaml`` + ``map.pgm``), ``obstacles.json``
(polygons with heights) and ``scenarios.yaml``; ``data/worlds/README.md`` documents them.
They are package data, so nothing is read from outside the installed package.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

__all__ = ["World", "Scenario", "list_worlds", "load_world"]


@dataclass(frozen=True)
class Scenario:
    """A start pose, a goal and a reference path, in the world frame [m, rad]."""

    id: str
    start: tuple[float, float, float]
    goal: tuple[float, float]
    description: str
    reference_path: np.ndarray  # (K, 2) A* waypoints [m]
    raw: dict  # the scenario's full YAML entry (humans, checks, ...)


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
    data = yaml.safe_load((folder / "scenarios.yaml").read_text())
    scenarios = {}
    for entry in data.get("scenarios", []):
        s = entry["start"]
        g = entry["goal"]
        scenarios[entry["id"]] = Scenario(
            id=entry["id"],
            start=(float(s["x"]), float(s["y"]), float(s.get("yaw", 0.0))),
            goal=(float(g["x"]), float(g["y"])),
            description=entry.get("description", ""),
            reference_path=np.asarray(entry.get("astar_waypoints", []), dtype=np.float64).reshape(-1, 2),
            raw=entry,
        )
    return World(name, folder, scenarios)
