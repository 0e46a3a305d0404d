"""The controller's closed-loop scenarios: obstacles as polylines of known
geometry, turned into GPDFs, and a person walking head-on down a corridor. Used by the
tests and by ``bench/control_scenarios.py``, which prints the tables of docs/control.md.

All lengths in metres, times in seconds, angles in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from ..reference.shapes import boundary_points, true_distance
from ..sim.kinematic import KinematicEpisode, run_kinematic

__all__ = ["Scenario", "STATIC_SCENARIOS", "CORRIDOR", "PERSON_RADIUS", "polyline_fields", "min_clearance",
           "room", "run_static", "run_head_on"]


def polyline_fields(polylines, spacing: float = 0.05, n_max: int = 400) -> _core.FieldSet:
    """One environment GPDF per polyline, fitted to points every ``spacing`` along it."""
    fields = _core.FieldSet()
    cfg = _core.GpdfConfig()
    for k, line in enumerate(polylines):
        line = np.asarray(line, float)
        length = float(np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)))
        n = int(min(n_max, max(8, length / spacing)))
        fields.add_gpdf(_core.FieldKind.ENVIRONMENT, k, boundary_points([line], n), length, np.zeros(2), cfg)
    return fields


def min_clearance(episode: KinematicEpisode, polylines, robot_radius: float = 0.25) -> float:
    """Smallest true distance from the robot centre to any outline, minus the radius [m]."""
    return min(true_distance([np.asarray(l, float)], episode.states[:, :2]).min() for l in polylines) - robot_radius


def room(x0: float, y0: float, size: float, door: float = 1.0):
    """A square room as one polyline, with a door gap centred on its east side."""
    x1, y1 = x0 + size, y0 + size
    c = y0 + size / 2
    return [[(x1, c + door / 2), (x1, y1), (x0, y1), (x0, y0), (x1, y0), (x1, c - door / 2)]]


@dataclass(frozen=True)
class Scenario:
    polylines: list
    start: tuple  # (x, y, theta)
    goal: tuple   # (x, y)
    duration: float


_ROOM = room(-2.0, -2.0, 4.0)
STATIC_SCENARIOS: dict[str, Scenario] = {
    # A concave U across the straight line to the goal.
    "u_trap": Scenario([[(3.0, 2.0), (5.0, 2.0), (5.0, -2.0), (3.0, -2.0)]], (0.0, 0.0, 0.0), (8.0, 0.0), 60.0),
    # A wall across the way with a 1.0 m door off the straight line (two clusters).
    "door": Scenario([[(4.0, -6.0), (4.0, 1.0)], [(4.0, 2.0), (4.0, 8.0)]], (0.0, 0.0, 0.0), (8.0, 1.5), 60.0),
    # Start inside a 4 x 4 m room with one door, facing away from it; goal outside, behind it.
    "confined": Scenario(_ROOM, (-0.5, 0.0, np.pi), (-6.0, 0.0), 90.0),
    # Goal inside that room.
    "goal_in_room": Scenario(_ROOM, (5.0, 3.0, np.pi), (-0.5, 0.5), 90.0),
}

CORRIDOR = [[(-2.0, -1.5), (14.0, -1.5)], [(-2.0, 1.5), (14.0, 1.5)]]  # 3 m wide
PERSON_RADIUS = 0.3


def run_static(name: str, config: _core.ControllerConfig | None = None, keep_outputs: bool = False):
    """Runs one of STATIC_SCENARIOS; returns (episode, fields)."""
    sc = STATIC_SCENARIOS[name]
    fields = polyline_fields(sc.polylines)
    ctrl = _core.McbfController(config if config is not None else _core.ControllerConfig())
    return run_kinematic(ctrl, sc.start, sc.goal, lambda t: fields, sc.duration, keep_outputs=keep_outputs), fields


def run_head_on(offset: float, speed: float, config: _core.ControllerConfig | None = None):
    """A person (radius PERSON_RADIUS) starts 10 m ahead, ``offset`` to the side of the
    robot's line, and walks straight at it down CORRIDOR at ``speed`` without reacting.
    Returns (episode, closest centre distance, walls)."""
    walls = polyline_fields(CORRIDOR)
    start = np.array([10.0, offset])
    velocity = np.array([-speed, 0.0])

    def fields_at(t):
        f = _core.FieldSet(walls)
        f.add_circle(_core.Track(1, start + velocity * t, velocity, PERSON_RADIUS))
        return f

    cfg = config if config is not None else _core.ControllerConfig()
    ep = run_kinematic(_core.McbfController(cfg), (0.0, 0.0, 0.0), (12.0, 0.0), fields_at, 40.0)
    times = np.arange(len(ep.states)) * cfg.dt
    centre = float(np.hypot(*(ep.states[:, :2] - (start + velocity * times[:, None])).T).min())
    return ep, centre, walls
