"""A kinematic closed loop over given distance fields: the unicycle driven by the
controller alone, without perception, mapping or a simulated world. The controller's
closed-loop scenarios (``memnav.eval.control_scenarios``) run on it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _core
from ..control import Controller

__all__ = ["KinematicEpisode", "run_kinematic"]


@dataclass
class KinematicEpisode:
    """One closed-loop run: states (K, 3) [m, m, rad], commands (K, 2) [m/s, rad/s],
    stages, control outcomes (``ControlOutcome``) and solver statuses (``QpStatus``) per
    step, temporary goals and per-step diagnostics."""

    states: np.ndarray
    commands: np.ndarray
    stages: list
    outcomes: list
    solver_statuses: list
    temporary_goal: np.ndarray
    reached: bool
    steps: int
    outputs: list = field(repr=False, default_factory=list)

    @property
    def path_length(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.states[:, :2], axis=0), axis=1)))


def run_kinematic(controller: Controller | _core.McbfController, start, goal, fields_at, duration: float,
                  goal_tolerance: float = 0.2, keep_outputs: bool = False) -> KinematicEpisode:
    """Drives the unicycle from ``start`` (x, y, theta) to ``goal`` (x, y) for at most
    ``duration`` seconds at the controller's rate. ``fields_at(t)`` returns the FieldSet
    (a ``_core.FieldSet``) at time t [s], so moving people can be rebuilt each step."""
    dt = controller.config.dt
    state = _core.UnicycleState(*start)
    last = _core.Command(0.0, 0.0)
    goal = np.asarray(goal, dtype=float)
    states, commands, stages, outcomes, solver_statuses, temporary, outputs = [], [], [], [], [], [], []
    reached = False
    steps = int(round(duration / dt))
    for k in range(steps):
        states.append((state.x, state.y, state.theta))
        if np.hypot(state.x - goal[0], state.y - goal[1]) < goal_tolerance:
            reached = True
            break
        out = controller.step(state, last, goal, fields_at(k * dt))
        commands.append((out.command.v, out.command.omega))
        stages.append(out.stage)
        outcomes.append(out.outcome)
        solver_statuses.append(out.solver_status)
        temporary.append(out.decision.temporary_goal)
        if keep_outputs:
            outputs.append(out)
        last = out.command
        state = _core.unicycle_step(state, out.command, dt)
    return KinematicEpisode(np.asarray(states), np.asarray(commands).reshape(-1, 2), stages, outcomes, solver_statuses,
                            np.asarray(temporary, dtype=bool), reached, len(commands), outputs)
