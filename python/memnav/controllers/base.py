"""The one interface every local controller of memnav follows, so that the paper's
MCBF-QP and the baselines it is compared with run in the same navigator, on the same
perception, memory and robot limits.

A controller is told about each scan (``observe``, at the sensor rate) and asked for a
command at the control rate (``step``). What a scan gives is a :class:`SensorView`; each
controller reads the parts its method uses (the memory grid, the scan alone, the people's
tracks, memnav's distance fields) and ignores the rest.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .. import _core

__all__ = ["SensorView", "ControlStep", "LocalController"]


@dataclass
class SensorView:
    """One scan as the navigator saw it, world frame.

    ``stamp`` [s]; ``sensor_pose`` the LiDAR's 4 x 4 sensor-to-world pose;
    ``obstacle_xy`` (M, 2) [m] the scan's returns within the grid's height band
    (``grid.z_min`` .. ``grid.z_max``: what the robot's body can hit), this scan alone, no
    memory; ``grid`` the remembered ``memnav.OccupancyGrid``; ``tracks`` the people
    (``_core.Track``) at ``stamp``; ``fields`` memnav's ``FieldSet`` of the scene, or None
    when the controller does not use fields (``LocalController.uses_fields``)."""

    stamp: float
    sensor_pose: np.ndarray
    obstacle_xy: np.ndarray
    grid: object
    tracks: list
    fields: object | None


@dataclass
class ControlStep:
    """One command and what the controller decided.

    ``v`` [m/s], ``omega`` [rad/s]; ``outcome`` a ``_core.ControlOutcome`` (NOMINAL,
    CONSTRAINED, LEAST_VIOLATION, EVASIVE or BRAKING, see ``memnav.control.Controller``);
    ``solver_status`` the ``_core.QpStatus`` of the step's optimisation, or None for a
    controller that solves none (a sampling planner); ``stage`` the MCBF stage, or None for
    a controller without stages; ``temporary_goal`` whether a temporary target replaced
    the goal; ``diagnostics`` the controller's own record of the step."""

    v: float
    omega: float
    outcome: _core.ControlOutcome
    solver_status: _core.QpStatus | None
    stage: _core.Stage | None
    temporary_goal: bool
    diagnostics: object


class LocalController(Protocol):
    """A local controller: ``observe`` each scan, ``step`` each control period.

    ``uses_fields``: whether ``observe`` needs memnav's distance fields in the view (the
    navigator skips the scene and the fields for a controller that does not)."""

    name: str
    uses_fields: bool

    def reset(self) -> None:
        """A new episode: forget everything learned from earlier scans and commands."""

    def observe(self, view: SensorView) -> None:
        """Takes in one scan."""

    def follow(self, route) -> None:
        """The route the navigator's planner just made ((K, 2) [m], robot to goal), each time
        it makes one; a controller that steers to the navigator's waypoint ignores it."""

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        """The command for the robot at ``pose`` (x [m], y [m], yaw [rad]) that applied
        ``velocity`` (v [m/s], omega [rad/s]) during the last period, toward ``target``
        (x, y) [m], at ``stamp`` [s]."""
