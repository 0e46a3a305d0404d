"""The paper's navigation metrics (Sec. IV-A), defined exactly, plus a few more.

- reached: the robot came within ``goal_tolerance`` of the goal before the timeout.
- success: reached without ever entering static geometry (``static_collisions`` 0). The
  paper's simulator has contact physics, so a wall stops a robot there; ours ends the
  episode at the first contact (``sim.contact_ends_episode``), or, with that off, lets the
  disc pass, and a run that went through a wall to its goal would not have reached it in
  Gazebo.
- encounters: events. One starts at the step a person's true centre comes within
  ``encounter_radius`` (3 m) of the robot's true centre, and ends at the first step they
  are more than ``encounter_radius + encounter_hysteresis`` (3.5 m) apart; one person can
  give many encounters in an episode.
- collisions: encounters during which the discs touched (centre distance below the sum of
  the radii); at most one collision per encounter.
- collisions_per_encounter: collisions / encounters, the paper's human collision rate (0
  when there was no encounter); person_collision: at least one collision (its share over
  episodes is CrowdNav's collision rate).
- collisions_robot_approaching (beyond the paper): collisions at whose first contact the
  robot was moving toward the person faster than 0.05 m/s (its velocity over the step
  before, projected on the direction to the person's centre). The simulated people do not
  react, so the rest are people walking into a robot that stood or moved away.
- min_person_distance: smallest distance between the robot's disc and a person's [m]
  (negative while they overlap; None without people); close_fraction: the fraction of
  steps with a person's disc nearer than 0.2 m to the robot's (CrowdNav's discomfort).
- tortuosity: path length over the straight-line distance from the initial to the final
  position (so a failed run that stopped early is measured on what it drove).
- static_collisions: steps at which the robot's disc entered static geometry that reaches
  below its body height, counted once per entry.
- min_clearance: smallest signed distance from the robot's disc to that geometry [m].
- first_static_contact: where and when the robot's disc first entered that geometry
  ({"time" [s], "xy" [m]}), or None.
- end: why the episode ended: "goal", "static_collision" (with ``sim.contact_ends_episode``
  the first contact stops the robot, as a wall would), "person_collision" (with
  ``sim.person_contact_ends_episode``, CrowdNav's protocol: the first contact with a person
  ends the episode) or "timeout".
- timeout: the episode ran out of time short of the goal; time_to_goal [s] (None unless
  a success), path_length [m], control_step_ms (median, p99 of the navigator's control call).
- ghost_cells (beyond the paper, counted by the simulator once a second, see
  ``eval.ghost_cells``): occupied grid cells farther than 0.2 m from all static geometry
  in the grid's band and from where a person stood in the last 2 s: {"max" over the
  episode, "end": the last count}.
- spl (``spl()``, for a caller that knows l, the shortest path length from start to goal
  on the true map for the robot's disc, see ``eval.shortest_path``): success weighted by
  path length (Anderson et al. 2018), S l / max(p, l) with S the success (0 or 1) and p
  the path length.
Over a set of episodes (``summarize``, one cell of the paper's Table I): success rate;
collisions per encounter as the ratio of the summed collisions and encounters (Table I's
"18/215"); CrowdNav's collision rate, the share of episodes with a person collision;
tortuosity averaged over all runs, failures included, as Table I does, with the mean over
the successful runs beside it; time to goal over the successful runs; spl averaged over
all runs when every run has one; the most ghost cells of any run at any count, and the
mean of the runs' last counts. A run that raised (an ``error`` entry, no trajectory)
counts as a failure without encounters and has no tortuosity or close fraction.

- outcome_steps, outcome_fraction: control steps, and their fraction of all steps, per
  controller outcome (nominal, constrained, least_violation, evasive, braking; every key
  present);
  solver_status_steps: control steps per solver status of the step's QP (solved,
  solved_inaccurate, primal_infeasible, max_iterations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core

__all__ = ["episode_metrics", "spl", "summarize", "Encounter", "encounters_of", "count_people_events",
           "robot_approach_speeds", "count_by_name"]

APPROACHING = 0.05  # m/s, a robot closing faster than this at first contact ran into the person
CLOSE = 0.2  # m, disc to disc: nearer is uncomfortably close


@dataclass(frozen=True)
class Encounter:
    """One encounter: ``person`` (column of people_xy), the steps [start, end) it lasted,
    and the step of its first contact (None: no collision)."""

    person: int
    start: int
    end: int
    first_contact: int | None


def _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius):
    """Centre distances (K, P) [m] and where the discs overlap (K, P)."""
    d = np.linalg.norm(people_xy - robot_xy[:, None, :], axis=2)
    return d, d < robot_radius + people_radius[None, :]


def encounters_of(robot_xy: np.ndarray, people_xy: np.ndarray, robot_radius: float, people_radius: np.ndarray,
                  encounter_radius: float, hysteresis: float) -> list[Encounter]:
    """The encounters of an episode, person by person in time order: ``robot_xy`` (K, 2) and
    ``people_xy`` (K, P, 2) true centres per step [m], ``people_radius`` (P,) [m]."""
    if people_xy.size == 0:
        return []
    d, contact = _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius)
    out = []
    for j in range(d.shape[1]):
        start = None
        for k in range(d.shape[0] + 1):
            if start is None and k < d.shape[0] and d[k, j] < encounter_radius:
                start = k
            elif start is not None and (k == d.shape[0] or d[k, j] > encounter_radius + hysteresis):
                touched = np.flatnonzero(contact[start:k, j])
                out.append(Encounter(j, start, k, start + int(touched[0]) if len(touched) else None))
                start = None
    return out


def count_people_events(encounters: list[Encounter]) -> tuple[int, int]:
    """(encounters, collisions): a collision is an encounter with a contact."""
    return len(encounters), sum(e.first_contact is not None for e in encounters)


def robot_approach_speeds(robot_xy: np.ndarray, people_xy: np.ndarray, encounters: list[Encounter],
                          dt: float) -> np.ndarray:
    """For each collision, the robot's speed toward that person's centre at the first contact
    [m/s] (positive: closing), over the step before it."""
    speeds = []
    for e in encounters:
        if e.first_contact is None:
            continue
        if len(robot_xy) < 2:  # a contact at the first record, with no step before it
            speeds.append(0.0)
            continue
        k = max(1, e.first_contact)
        towards = people_xy[k, e.person] - robot_xy[k]
        towards /= max(np.linalg.norm(towards), 1e-12)
        speeds.append(float((robot_xy[k] - robot_xy[k - 1]) @ towards / dt))
    return np.asarray(speeds)


def _disc_distances(robot_xy, people_xy, robot_radius, people_radius) -> np.ndarray:
    """Per step, the smallest distance between the robot's disc and a person's (K,) [m]."""
    d, _ = _distances_and_contacts(robot_xy, people_xy, robot_radius, people_radius)
    return (d - robot_radius - people_radius[None, :]).min(axis=1)


def count_by_name(values, enum) -> dict:
    """Occurrences of each member of the pybind11 ``enum`` among ``values``, keyed by the
    member's lower-case name, every member present."""
    return {name.lower(): sum(v == member for v in values) for name, member in enum.__members__.items()}


def _people_metrics(robot_xy, people_xy, people_radius, robot_radius, dt, encounter_radius, hysteresis) -> dict:
    events = encounters_of(robot_xy, people_xy, robot_radius, people_radius, encounter_radius, hysteresis)
    encounters, collisions = count_people_events(events)
    nearest = _disc_distances(robot_xy, people_xy, robot_radius, people_radius) if people_xy.size else np.zeros(0)
    return {
        "encounters": encounters,
        "collisions": collisions,
        "collisions_per_encounter": collisions / encounters if encounters else 0.0,
        "person_collision": collisions > 0,
        "collisions_robot_approaching": int(np.sum(robot_approach_speeds(robot_xy, people_xy, events, dt)
                                                   > APPROACHING)),
        "min_person_distance": float(nearest.min()) if len(nearest) else None,
        "close_fraction": float(np.mean(nearest < CLOSE)) if len(nearest) else 0.0,
    }


def _path_metrics(robot_xy: np.ndarray, clearance: np.ndarray, dt: float) -> dict:
    path = float(np.sum(np.linalg.norm(np.diff(robot_xy, axis=0), axis=1))) if len(robot_xy) > 1 else 0.0
    straight = float(np.linalg.norm(robot_xy[-1] - robot_xy[0])) if len(robot_xy) else 0.0
    inside = clearance < 0.0
    first = int(np.argmax(inside)) if inside.any() else None
    return {
        "static_collisions": int(inside[0]) + int(np.sum(inside[1:] & ~inside[:-1])) if len(inside) else 0,
        "first_static_contact": None if first is None else {"time": first * dt, "xy": robot_xy[first].tolist()},
        # A robot that never moved made no detour; one that came back to its start, an endless one.
        "tortuosity": 1.0 if path == 0.0 else path / straight if straight > 1e-9 else float("inf"),
        "path_length": path,
        "min_clearance": float(clearance.min()) if len(clearance) else None,
    }


def episode_metrics(*, reached: bool, dt: float, steps: int, robot_xy: np.ndarray, people_xy: np.ndarray,
                    people_radius: np.ndarray, robot_radius: float, clearance: np.ndarray, step_ms: np.ndarray,
                    outcomes: list, solver_statuses: list, encounter_radius: float,
                    encounter_hysteresis: float, stopped_by_contact: bool = False,
                    stopped_by_person: bool = False) -> dict:
    """The metrics of one episode from its records (true positions): ``robot_xy`` (K, 2),
    ``people_xy`` (K, P, 2) and ``people_radius`` (P,) [m], ``clearance`` (K,) [m],
    ``step_ms`` [ms]; ``outcomes`` and ``solver_statuses`` hold each control step's
    ``ControlOutcome`` and ``QpStatus``; ``stopped_by_contact``: the episode ended at its
    first static contact; ``stopped_by_person``: at its first contact with a person."""
    outcome_steps = count_by_name(outcomes, _core.ControlOutcome)
    path = _path_metrics(robot_xy, clearance, dt)
    success = bool(reached) and path["static_collisions"] == 0
    end = "goal" if reached else "static_collision" if stopped_by_contact else \
        "person_collision" if stopped_by_person else "timeout"
    return {
        "success": success,
        "reached": bool(reached),
        "end": end,
        "timeout": end == "timeout",
        **_people_metrics(robot_xy, people_xy, people_radius, robot_radius, dt, encounter_radius,
                          encounter_hysteresis),
        **path,
        "time_to_goal": steps * dt if success else None,
        "control_step_ms": {"median": float(np.median(step_ms)) if len(step_ms) else None,
                            "p99": float(np.percentile(step_ms, 99)) if len(step_ms) else None},
        "outcome_steps": outcome_steps,
        "outcome_fraction": {k: n / len(outcomes) if outcomes else 0.0 for k, n in outcome_steps.items()},
        "solver_status_steps": count_by_name(solver_statuses, _core.QpStatus),
        "steps": int(steps),
    }


def spl(success: bool, shortest: float, path_length: float) -> float:
    """Success weighted by path length: ``shortest`` [m] over the longer of it and the
    driven ``path_length`` [m] on success, else 0."""
    if not shortest > 0:
        raise ValueError(f"spl: the shortest path length must be > 0 m, got {shortest}")
    return shortest / max(path_length, shortest) if success else 0.0


def _mean_or_none(values: list):
    return float(np.mean(values)) if values else None


def summarize(runs: list[dict]) -> dict:
    """The metrics of a set of episodes (``episode_metrics`` dicts), failures included."""
    if not runs:
        raise ValueError("summarize needs at least one episode")
    ok = [m for m in runs if m["success"]]
    tortuous = [m["tortuosity"] for m in runs if m["tortuosity"] is not None]
    spls = [m.get("spl") for m in runs]
    encounters, collisions = sum(m["encounters"] for m in runs), sum(m["collisions"] for m in runs)
    nearest = [m["min_person_distance"] for m in runs if m["min_person_distance"] is not None]
    counted = [m["ghost_cells"] for m in runs if m.get("ghost_cells")]
    return {
        "runs": len(runs),
        "successes": len(ok),
        "success_rate": len(ok) / len(runs),
        "reached_rate": sum(bool(m.get("reached")) for m in runs) / len(runs),
        "timeouts": sum(m["timeout"] for m in runs),
        "encounters": encounters,
        "collisions": collisions,
        "collisions_per_encounter": collisions / encounters if encounters else 0.0,
        "collision_rate": sum(m["person_collision"] for m in runs) / len(runs),
        "static_collisions": sum(m["static_collisions"] for m in runs),
        "errors": sum("error" in m for m in runs),
        "tortuosity": _mean_or_none(tortuous),
        "tortuosity_of_successes": _mean_or_none([m["tortuosity"] for m in ok]),
        "time_to_goal_of_successes": _mean_or_none([m["time_to_goal"] for m in ok]),
        "spl": None if None in spls else float(np.mean(spls)),
        "min_person_distance": min(nearest) if nearest else None,
        "close_fraction": _mean_or_none([m["close_fraction"] for m in runs if m["close_fraction"] is not None]),
        "ghost_cells_max": max(ghosts["max"] for ghosts in counted) if counted else None,
        "ghost_cells_end": _mean_or_none([ghosts["end"] for ghosts in counted]),
    }
