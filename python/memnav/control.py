"""The stage-adaptive MCBF-QP controller (paper Sec. II-C, III-E) and a kinematic
closed-loop runner over fixed distance fields, for tests and studies without perception."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core

__all__ = ["Controller", "McbfController", "ControllerConfig", "BarrierForm", "Stage", "QpStatus", "ControlOutcome",
           "Episode", "run_kinematic"]

McbfController = _core.McbfController
ControllerConfig = _core.ControllerConfig
BarrierForm = _core.BarrierForm
Stage = _core.Stage
QpStatus = _core.QpStatus
ControlOutcome = _core.ControlOutcome


class Controller:
    """The stage-adaptive MCBF-QP of one robot, configured from a :class:`MemnavConfig`.

    ``step(state, last, goal, fields)`` takes the state (x [m], y [m], theta [rad]), the
    command applied during the last period (v [m/s], omega [rad/s]), the goal (x, y) [m]
    and the cycle's FieldSet (``memnav.FieldSet`` or ``_core.FieldSet``), and returns a
    ``ControlOutput``: ``command``, ``outcome``, ``solver_status``, ``stage``,
    ``guidance.phi``, the rows, the active and conflicting rows, and ``solve_us`` /
    ``total_us`` [us].

    ``outcome`` (a :class:`ControlOutcome`) is what the controller decided: NOMINAL (the QP's
    answer with no row tight: the nominal command held to the admissible box), CONSTRAINED
    (the QP's answer with a CBF, guidance or yield row tight), LEAST_VIOLATION (the safety
    rows are infeasible: the admissible command that violates them least) or BRAKING (no
    acceptable command: the brake within the acceleration limits). ``solver_status`` (a
    :class:`QpStatus`) is what the solver achieved on the step's QP: SOLVED,
    SOLVED_INACCURATE (used only if it meets every row and bound within
    ``qp.feasibility_tol``, else BRAKING), PRIMAL_INFEASIBLE (proven, by the command polygon
    before ProxQP or from its iterate: LEAST_VIOLATION, or BRAKING when the least-violation
    QP has no acceptable answer either) or MAX_ITERATIONS (BRAKING).
    """

    def __init__(self, config=None):
        from .config import MemnavConfig

        cfg = config if config is not None else MemnavConfig()
        self.core = McbfController(cfg.controller_config() if isinstance(cfg, MemnavConfig) else cfg)

    @property
    def config(self) -> ControllerConfig:
        return self.core.config

    def step(self, state, last, goal, fields) -> _core.ControlOutput:
        if not isinstance(state, _core.UnicycleState):
            state = _core.UnicycleState(*map(float, state))
        if not isinstance(last, _core.Command):
            last = _core.Command(*map(float, last))
        core_fields = getattr(fields, "core", fields)
        return self.core.step(state, last, np.asarray(goal, dtype=float), core_fields)

    def reset(self) -> None:
        """Forgets the temporary target and the guidance hysteresis (a new episode)."""
        self.core.reset()


@dataclass
class Episode:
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


def run_kinematic(controller: Controller | McbfController, start, goal, fields_at, duration: float,
                  goal_tolerance: float = 0.2, keep_outputs: bool = False) -> Episode:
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
    return Episode(np.asarray(states), np.asarray(commands).reshape(-1, 2), stages, outcomes, solver_statuses,
                   np.asarray(temporary, dtype=bool), reached, len(commands), outputs)
