"""One episode's true trajectories in a compressed ``.npz``, enough to recompute its
navigation metrics without the simulator.

Arrays (world frame, SI units): ``states`` (K, 3) the robot's true x, y, yaw at each
control step (before its command; the last is where it stopped or the timeout caught
it), ``people_xy`` (K, P, 2) every person's true centre at those steps, ``people_radius``
(P,), ``clearance`` (K,) of the robot's disc to the static geometry, ``commands`` (S, 2)
the applied v, omega (S steps ran), ``step_ms`` (S,) the control call's wall time,
``outcomes`` and ``solver_statuses`` (S,) the codes of ``_core.ControlOutcome`` and
``_core.QpStatus`` (-1: none, for a controller that solves no QP), and the scalars
``robot_radius``, ``dt``, ``goal_tolerance``, ``encounter_radius``,
``encounter_hysteresis`` and ``shortest_path_length`` (the l of SPL), with ``start``
(x, y, yaw) and ``goal`` (x, y).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .. import _core
from .metrics import episode_metrics, spl

__all__ = ["write_trajectory", "read_trajectory", "metrics_from_trajectory"]

_NONE = -1  # the code of a missing outcome or solver status


def _codes(members: list) -> np.ndarray:
    return np.array([_NONE if m is None else int(m) for m in members], dtype=np.int8)


def _members(codes: np.ndarray, enum) -> list:
    return [None if c == _NONE else enum(int(c)) for c in codes]


def write_trajectory(path: str | Path, episode, config, start, shortest_path_length: float) -> Path:
    """Writes ``episode`` (a ``sim.runner.Episode`` run with ``config``, from ``start``) to
    ``path``, whole or not at all (a temporary file renamed into place)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".partial.npz")
    sim = config.sim
    np.savez_compressed(
        tmp, states=episode.states, people_xy=episode.people_xy, people_radius=episode.people_radius,
        clearance=episode.clearance, commands=episode.commands, step_ms=episode.step_ms,
        outcomes=_codes(episode.outcomes), solver_statuses=_codes(episode.solver_statuses),
        robot_radius=config.robot.radius, dt=episode.dt, goal_tolerance=sim.goal_tolerance,
        encounter_radius=sim.encounter_radius, encounter_hysteresis=sim.encounter_hysteresis,
        shortest_path_length=shortest_path_length, start=np.asarray(start, float), goal=episode.goal)
    os.replace(tmp, path)
    return path


def read_trajectory(path: str | Path) -> dict:
    """The arrays of a trajectory file; 0-d arrays as Python floats."""
    with np.load(path) as data:
        return {k: (data[k].item() if data[k].ndim == 0 else data[k]) for k in data.files}


def metrics_from_trajectory(path: str | Path) -> dict:
    """``episode_metrics`` and ``spl`` recomputed from a trajectory file: reached when the
    last state is within the goal tolerance, as the runner decides."""
    t = read_trajectory(path)
    reached = bool(np.linalg.norm(t["states"][-1, :2] - t["goal"]) < t["goal_tolerance"])
    metrics = episode_metrics(
        reached=reached, dt=t["dt"], steps=len(t["commands"]), robot_xy=t["states"][:, :2], people_xy=t["people_xy"],
        people_radius=t["people_radius"], robot_radius=t["robot_radius"], clearance=t["clearance"],
        step_ms=t["step_ms"], outcomes=_members(t["outcomes"], _core.ControlOutcome),
        solver_statuses=_members(t["solver_statuses"], _core.QpStatus),
        encounter_radius=t["encounter_radius"], encounter_hysteresis=t["encounter_hysteresis"])
    metrics["spl"] = spl(reached, t["shortest_path_length"], metrics["path_length"])
    return metrics
