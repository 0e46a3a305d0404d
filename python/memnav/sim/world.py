"""A simulated world: the static geometry as prisms with heights (for the LiDAR and for
collision checks), the true map (for pictures) and the scenarios.

Built-in worlds come from the package; a user's building from a ROS map (PGM + YAML),
with optional ``obstacles.json``-style polygons with heights and a scenarios YAML in the
schema of ``data/worlds/README.md``. Without polygons every occupied map cell becomes a
wall prism of ``wall_height``.
"""

from __future__ import annotations

import json
import math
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
            polygons = _read_obstacles(Path(obstacles_json))
        else:
            polygons = _cells_as_prisms(truth, wall_height)
        scenarios = {}
        if scenarios_yaml is not None:
            path = Path(scenarios_yaml)
            if not path.is_file():
                raise FileNotFoundError(f"scenario file not found: {path}")
            try:
                data = yaml.safe_load(path.read_text(encoding="utf-8"))
            except (UnicodeDecodeError, yaml.YAMLError) as e:
                raise ValueError(f"{path}: not a YAML scenarios file ({e})") from None
            scenarios = parse_scenarios(data)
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


def _read_obstacles(path: Path) -> list:
    """The polygons of an obstacles.json file, each (points (N, 2) [m], z_min [m], z_max [m],
    kind). Raises FileNotFoundError for a missing file and ValueError, naming the file and
    the polygon, for one that does not follow the schema."""
    if not path.is_file():
        raise FileNotFoundError(f"obstacle file not found: {path}")
    try:
        data = json.loads(path.read_bytes())
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a JSON file ({e})") from None
    if not isinstance(data, dict) or not isinstance(data.get("polygons"), list):
        raise ValueError(f"{path}: expected a top-level 'polygons' list")
    polygons = []
    for k, entry in enumerate(data["polygons"]):
        try:
            points = np.asarray(entry["points"], dtype=np.float64)
            z_min, z_max = float(entry["z_min"]), float(entry["z_max"])
            kind = str(entry.get("kind", ""))
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError(f"{path}: polygon {k}: missing or bad field {e}") from None
        if points.ndim != 2 or points.shape[0] < 3 or points.shape[1] != 2 or not np.isfinite(points).all():
            raise ValueError(f"{path}: polygon {k}: 'points' must be three or more finite [x, y] pairs [m]")
        if not (math.isfinite(z_min) and math.isfinite(z_max) and z_min <= z_max):
            raise ValueError(f"{path}: polygon {k}: z_min <= z_max must be finite heights [m], got {z_min}, {z_max}")
        polygons.append((points, z_min, z_max, kind))
    return polygons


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
