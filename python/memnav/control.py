"""The stage-adaptive MCBF-QP controller (paper Sec. II-C, III-E): the C++ controller's
bindings and its Python face, configured from a :class:`MemnavConfig`. The kinematic
closed loop over fixed fields is ``memnav.sim.kinematic``."""

from __future__ import annotations

import numpy as np

from . import _core

__all__ = ["Controller", "McbfController", "ControllerConfig", "BarrierForm", "BarrierDistance", "Stage", "QpStatus",
           "ControlOutcome"]

McbfController = _core.McbfController
ControllerConfig = _core.ControllerConfig
BarrierForm = _core.BarrierForm
BarrierDistance = _core.BarrierDistance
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
    rows are infeasible: the admissible command that violates them least), EVASIVE (they are
    infeasible and a person's row is among those that command violates: the first command
    of the motion that keeps the largest margin to the people's predicted discs,
    ``preview.evasion``) or BRAKING (no acceptable command: the brake within the
    acceleration limits). ``solver_status`` (a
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
