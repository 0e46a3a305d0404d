"""The paper's stage-adaptive MCBF-QP (and its CBF ablation, ``control.use_modulation:
false``) as a :class:`LocalController`: it steers by memnav's distance fields, moved
along the people's velocities to the control time."""

from __future__ import annotations

from ..control import Controller
from .base import ControlStep, SensorView

__all__ = ["McbfLocalController"]


class McbfLocalController:
    name = "mcbf"
    uses_fields = True

    def __init__(self, config):
        self.controller = Controller(config)
        self.reset()

    def reset(self) -> None:
        self.controller.reset()
        self._fields = None
        self._fields_stamp = 0.0  # [s] when the fields were built

    def observe(self, view: SensorView) -> None:
        self._fields, self._fields_stamp = view.fields, view.stamp

    def follow(self, route) -> None:
        pass  # the MCBF steers to the route's waypoint, which the navigator gives as the target

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        fields = self._fields.core.advanced(stamp - self._fields_stamp)
        out = self.controller.step(pose, velocity, target, fields)
        command = out.command
        return ControlStep(command.v, command.omega, out.outcome, out.solver_status, out.stage,
                           out.decision.temporary_goal, out)
