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

__all__ = ["Scenario", "STATIC_SCENARIOS", "TRAP_SCENARIOS", "CORRIDOR", "PERSON_RADIUS", "polyline_fields", "min_clearance",
           "room", "run_static", "run_head_on"]


def polyline_fields(polylines, spacing: float = 0.05, n_max: int = 400) -> _core.FieldSet:
    """One environment GPDF per polyline, fitted to points every ``spacing`` along it. Its
    boundary length is that of the contour round it, as the scene extractor measures it:
    twice an open polyline's length (both sides), a closed one's once."""
    fields = _core.FieldSet()
    cfg = _core.GpdfConfig()
    for k, line in enumerate(polylines):
        line = np.asarray(line, float)
        length = float(np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)))
        n = int(min(n_max, max(8, length / spacing)))
        contour = length if np.allclose(line[0], line[-1]) else 2.0 * length
        fields.add_gpdf(_core.FieldKind.ENVIRONMENT, k, boundary_points([line], n), contour, np.zeros(2), cfg)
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
    # A 0.91 m dead-end aisle between two shelves joined by the wall behind them (one
    # outline, as the warehouse's are): start at its closed end facing the wall, goal out.
    "aisle": Scenario([[(0.0, 0.455), (4.0, 0.455), (4.0, -0.455), (0.0, -0.455)]], (3.3, 0.0, 0.0), (-2.5, 0.0), 60.0),
}

# The local traps of the hospital runs, drawn as outlines (the perception's fragmentation and
# cropping left out).
TRAP_SCENARIOS: dict[str, Scenario] = {
    # An L-shaped office (the hospital's west office): its only door, 0.9 m, is in the north
    # wall of an alcove the start cannot see into; the goal is outside, south-east.
    "office": Scenario([[(-2.4, 0.0), (0.0, 0.0), (0.0, -7.0), (-2.5, -7.0), (-2.5, -2.0), (-3.5, -2.0), (-3.5, 0.0),
                         (-3.3, 0.0)]], (-1.6, -4.6, -np.pi / 2), (3.0, -9.0), 120.0),
    # A room across the way, with a door at the near end of its near wall; the goal behind it.
    "room_behind": Scenario([[(-7.2, 12.0), (-12.5, 12.0), (-12.5, 17.0), (-6.0, 17.0), (-6.0, 12.0), (-6.2, 12.0)]],
                            (-3.5, 8.0, np.pi / 2), (-10.5, 18.5), 120.0),
    # A 12 m wall with a 1.4 m door at its far end, met head-on; the goal behind it.
    "long_wall": Scenario([[(6.5, -10.0), (6.5, -21.6)], [(6.5, -23.0), (6.5, -26.0)], [(6.5, -10.0), (11.0, -10.0)]],
                          (5.5, -12.0, -np.pi / 2), (8.4, -17.0), 120.0),
    # A C (the nurses' station) open toward the robot, the goal behind it.
    "c_trap": Scenario([np.stack([3.5 * np.cos(a), 2.8 + 3.5 * np.sin(a)], 1) for a in [np.linspace(0.0, np.pi, 60)]],
                       (0.0, 1.4, np.pi / 2), (0.0, 12.5), 120.0),
}

CORRIDOR = [[(-2.0, -1.5), (14.0, -1.5)], [(-2.0, 1.5), (14.0, 1.5)]]  # 3 m wide
PERSON_RADIUS = 0.3


def run_static(name: str, config: _core.ControllerConfig | None = None, keep_outputs: bool = False):
    """Runs one of STATIC_SCENARIOS or TRAP_SCENARIOS; returns (episode, fields)."""
    sc = STATIC_SCENARIOS[name] if name in STATIC_SCENARIOS else TRAP_SCENARIOS[name]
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
