"""A simulated world: the static geometry as prisms with heights (for the LiDAR and for
collision checks), the true map (for pictures) and the scenarios.

Built-in worlds come from the package; a user's building from a ROS map (PGM + YAML),
with optional ``obstacles.json``-style polygons with heights and a scenarios YAML in the
schema of ``data/worlds/README.md``. Without polygons every occupied map cell becomes a
wall prism of ``wall_height``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from .. import _core
from ..io.ros_map import RosMap, read_ros_map
from .scenarios import Scenario, load_world, parse_scenarios

__all__ = ["SimWorld"]


@dataclass
class SimWorld:
    name: str
    truth: RosMap
    geometry: _core.PolygonWorld
    polygons: list  # [(points (K, 2), z_min, z_max, kind)]
    scenarios: dict[str, Scenario]

    @classmethod
    def builtin(cls, name: str) -> "SimWorld":
        w = load_world(name)
        return cls.from_files(w.map_yaml, w.folder / "obstacles.json", w.folder / "scenarios.yaml", name=name)

    @classmethod
    def from_files(cls, map_yaml, obstacles_json=None, scenarios_yaml=None, name: str | None = None,
                   wall_height: float = 2.5) -> "SimWorld":
        """A world from a ROS map; ``obstacles_json`` (polygons with heights) and
        ``scenarios_yaml`` are optional. Missing files raise FileNotFoundError."""
        map_yaml = Path(map_yaml)
        truth = read_ros_map(map_yaml)
        if obstacles_json is not None:
            path = Path(obstacles_json)
            if not path.is_file():
                raise FileNotFoundError(f"obstacle file not found: {path}")
            data = json.loads(path.read_text())
            polygons = [(np.asarray(p["points"], float), float(p["z_min"]), float(p["z_max"]), p.get("kind", ""))
                        for p in data["polygons"]]
        else:
            polygons = _cells_as_prisms(truth, wall_height)
        scenarios = {}
        if scenarios_yaml is not None:
            path = Path(scenarios_yaml)
            if not path.is_file():
                raise FileNotFoundError(f"scenario file not found: {path}")
            scenarios = parse_scenarios(yaml.safe_load(path.read_text()))
        geometry = _core.PolygonWorld([_core.Prism(p, lo, hi) for p, lo, hi, _ in polygons])
        return cls(name or map_yaml.stem, truth, geometry, polygons, scenarios)

    def scenario(self, scenario_id: str) -> Scenario:
        if scenario_id not in self.scenarios:
            known = ", ".join(self.scenarios) or "none"
            raise KeyError(f"world '{self.name}' has no scenario '{scenario_id}' (known: {known})")
        return self.scenarios[scenario_id]

    def clearance(self, xy, body_height: float, max_distance: float = 5.0) -> float:
        """Signed distance [m] from the point to the static geometry a body of this height
        [m] can hit (prisms starting below it)."""
        return self.geometry.clearance(np.asarray(xy, float), 0.0, body_height, max_distance)


def _cells_as_prisms(truth: RosMap, height: float) -> list:
    """Occupied or unknown cells as boxes, one per horizontal run of cells in a row."""
    blocked = truth.occupancy != 0
    x0, y0, _ = truth.origin
    res = truth.resolution
    out = []
    for r in range(blocked.shape[0]):
        row = blocked[r]
        if not row.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
        for a, b in zip(edges[::2], edges[1::2]):
            xa, xb = x0 + a * res, x0 + b * res
            ya, yb = y0 + r * res, y0 + (r + 1) * res
            out.append((np.array([[xa, ya], [xb, ya], [xb, yb], [xa, yb]]), 0.0, height, "map"))
    return out
