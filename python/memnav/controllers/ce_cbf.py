"""The circulation-embedded CBF-QP (Keyumarsi et al.; the paper's CE-CBF baseline) as a
:class:`LocalController`: a GP safety function of the current scan alone (no memory, no
tracker: people are scan returns like any other), refitted at each scan, and a CBF row
and a circulation row on a single integrator at a look-ahead point, solved each control
period (``memnav._core.CeCbfController``; settings in the ``ce_cbf`` section)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .base import ControlStep, SensorView

__all__ = ["CeCbfLocalController"]


class CeCbfLocalController:
    name = "ce-cbf"
    uses_fields = False

    def __init__(self, config):
        self.controller = _core.CeCbfController(config.ce_cbf_config())
        self.last_scan: _core.CeCbfScan | None = None

    def reset(self) -> None:
        self.controller.reset()
        self.last_scan = None

    def observe(self, view: SensorView) -> None:
        sensor_xy = np.asarray(view.sensor_pose, dtype=float)[:2, 3]
        self.last_scan = self.controller.observe(np.ascontiguousarray(view.obstacle_xy, dtype=float), sensor_xy)

    def follow(self, route) -> None:
        pass  # CE-CBF has no global plan: it steers to the target it is given

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        out = self.controller.step(_core.UnicycleState(*map(float, pose[:3])),
                                   _core.Command(float(velocity[0]), float(velocity[1])),
                                   np.asarray(target, dtype=float))
        return ControlStep(out.command.v, out.command.omega, out.outcome, out.solver_status, None, False, out)
