"""The paper's navigation metrics (Sec. IV-A), defined exactly, plus a few more.

- success: the robot came within ``goal_tolerance`` of the goal before the timeout.
- encounters: people whose true centre came within ``encounter_radius`` (3 m) of the
  robot's true centre at some step; each person counts once per episode.
- collisions: people whose disc overlapped the robot's disc at some step (centre distance
  below the sum of the radii); each person counts once per episode.
- human collision rate: collisions / encounters (0 when there was no encounter).
- collisions_robot_approaching (beyond the paper): collisions at whose first contact the
  robot was moving toward the person faster than 0.05 m/s (its velocity over the step
  before, projected on the direction to the person's centre). The simulated people do not
  react, so the rest are people walking into a robot that stood or moved away.
- tortuosity: path length over the straight-line distance from the initial to the final
  position (so a failed run that stopped early is measured on what it drove).
- static_collisions: steps at which the robot's disc entered static geometry that reaches
  below its body height, counted once per entry.
- min_clearance: smallest signed distance from the robot's disc to that geometry [m].
- time_to_goal [s] (None on failure), path_length [m], control_step_ms (median, p99 of the
  navigator's control call).
- outcome_steps, outcome_fraction: control steps, and their fraction of all steps, per
  controller outcome (nominal, constrained, least_violation, braking; every key present);
  solver_status_steps: control steps per solver status of the step's QP (solved,
  solved_inaccurate, primal_infeasible, max_iterations).
"""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = ["episode_metrics", "count_people_events", "robot_approach_speeds", "count_by_name"]

APPROACHING = 0.05  # m/s, a robot closing faster than this at first contact ran into the person


def _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius):
    """Centre distances (K, P) [m] and where the discs overlap (K, P)."""
    d = np.linalg.norm(people_xy - robot_xy[:, None, :], axis=2)
    return d, d < robot_radius + people_radius[None, :]


def count_people_events(robot_xy: np.ndarray, people_xy: np.ndarray, robot_radius: float, people_radius: np.ndarray,
                        encounter_radius: float) -> tuple[int, int]:
    """(encounters, collisions) over an episode: ``robot_xy`` (K, 2), ``people_xy``
    (K, P, 2) true positions per step, ``people_radius`` (P,). Each person counts at most
    once for each."""
    if people_xy.size == 0:
        return 0, 0
    d, contact = _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius)
    return int((d < encounter_radius).any(axis=0).sum()), int(contact.any(axis=0).sum())


def robot_approach_speeds(robot_xy: np.ndarray, people_xy: np.ndarray, robot_radius: float,
                          people_radius: np.ndarray, dt: float) -> np.ndarray:
    """For each person the robot collided with, the robot's speed toward that person's centre
    at the first contact [m/s] (positive: closing), from the step before it."""
    if people_xy.size == 0 or len(robot_xy) < 2:
        return np.zeros(0)
    _, contact = _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius)
    speeds = []
    for j in np.flatnonzero(contact.any(axis=0)):
        k = max(1, int(np.argmax(contact[:, j])))
        towards = people_xy[k, j] - robot_xy[k]
        towards /= max(np.linalg.norm(towards), 1e-12)
        speeds.append(float((robot_xy[k] - robot_xy[k - 1]) @ towards / dt))
    return np.asarray(speeds)


def count_by_name(values, enum) -> dict:
    """Occurrences of each member of the pybind11 ``enum`` among ``values``, keyed by the
    member's lower-case name, every member present."""
    return {name.lower(): sum(v == member for v in values) for name, member in enum.__members__.items()}


def episode_metrics(*, reached: bool, dt: float, steps: int, robot_xy: np.ndarray, people_xy: np.ndarray,
                    people_radius: np.ndarray, robot_radius: float, clearance: np.ndarray, step_ms: np.ndarray,
                    outcomes: list, solver_statuses: list, encounter_radius: float) -> dict:
    """The metrics of one episode from its records (true positions); ``outcomes`` and
    ``solver_statuses`` hold each control step's ``ControlOutcome`` and ``QpStatus``."""
    encounters, collisions = count_people_events(robot_xy, people_xy, robot_radius, people_radius, encounter_radius)
    path = float(np.sum(np.linalg.norm(np.diff(robot_xy, axis=0), axis=1))) if len(robot_xy) > 1 else 0.0
    straight = float(np.linalg.norm(robot_xy[-1] - robot_xy[0])) if len(robot_xy) else 0.0
    inside = clearance < 0.0
    entries = int(inside[0]) + int(np.sum(inside[1:] & ~inside[:-1])) if len(inside) else 0
    outcome_steps = count_by_name(outcomes, _core.ControlOutcome)
    return {
        "success": bool(reached),
        "encounters": encounters,
        "collisions": collisions,
        "collision_rate": collisions / encounters if encounters else 0.0,
        "collisions_robot_approaching": int(np.sum(robot_approach_speeds(robot_xy, people_xy, robot_radius,
                                                                         people_radius, dt) > APPROACHING)),
        "static_collisions": entries,
        "tortuosity": path / straight if straight > 1e-9 else float("inf"),
        "path_length": path,
        "time_to_goal": steps * dt if reached else None,
        "min_clearance": float(clearance.min()) if len(clearance) else None,
        "control_step_ms": {"median": float(np.median(step_ms)) if len(step_ms) else None,
                            "p99": float(np.percentile(step_ms, 99)) if len(step_ms) else None},
        "outcome_steps": outcome_steps,
        "outcome_fraction": {k: n / len(outcomes) if outcomes else 0.0 for k, n in outcome_steps.items()},
        "solver_status_steps": count_by_name(solver_statuses, _core.QpStatus),
        "steps": int(steps),
    }
