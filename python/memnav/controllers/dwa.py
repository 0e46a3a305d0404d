"""The dynamic window approach (Fox, Burgard and Thrun 1997), a baseline of the paper's
Table I, as Nav2's DWB local planner runs it with its default critics, as a
:class:`LocalController` over the C++ planner (``_core.DwaPlanner``).

At each scan the local costmap is rebuilt around the robot: a ``dwa.costmap_size`` square of
the remembered grid (``view.grid``), the scan's returns (``view.obstacle_xy``) marked on top,
inflated as Nav2's inflation layer does (lethal on an obstacle cell, inscribed within
``robot.radius``, exponential decay out to ``dwa.inflation_radius``). At each control period
the 20 x 20 commands of the dynamic window (what the robot reaches within ``control.dt``
under its acceleration limits) are rolled out for ``dwa.sim_time`` and scored by the critics
RotateToGoal, Oscillation, BaseObstacle, GoalAlign, PathAlign, PathDist and GoalDist against a
straight global plan from the robot to the target, made anew every ``dwa.replan_period``; the
legal rollout of least score gives the command. It uses no people tracks and no distance fields.
With a route (``route.enabled``, the Nav2 setup of a global planner over the same memory) the
critics follow the route the navigator's planner made, each new one handed over as Nav2's
planner server hands DWB a path, instead of the straight plan.

``outcome``: NOMINAL when every rollout was legal, CONSTRAINED when the critics ruled some
out (the best of the rest), BRAKING when none was legal: DWB fails and the robot stops, the
brake within the acceleration limits. ``solver_status`` and ``stage`` are None (no solver,
no stages); ``diagnostics`` is the step's ``_core.DwaOutput`` (the chosen rollout, its critic
scores, how many rollouts were legal, ``total_us``).
"""

from __future__ import annotations

import numpy as np

from .. import _core
from .base import ControlStep, SensorView

__all__ = ["DwaLocalController"]


class DwaLocalController:
    name = "dwa"
    uses_fields = False

    def __init__(self, config):
        self.planner = _core.DwaPlanner(config.dwa.to_core(config.robot, config.control))
        self.reset()

    def reset(self) -> None:
        self.planner.reset()

    def observe(self, view: SensorView) -> None:
        grid = getattr(view.grid, "core", view.grid)
        scan = np.ascontiguousarray(view.obstacle_xy, dtype=float).reshape(-1, 2)
        self.planner.update_costmap(grid, scan, np.asarray(view.sensor_pose, dtype=float)[:2, 3])

    def follow(self, route) -> None:
        self.planner.follow(np.ascontiguousarray(route, dtype=float).reshape(-1, 2))

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        out = self.planner.step(_core.UnicycleState(*map(float, pose)), _core.Command(*map(float, velocity)),
                                np.asarray(target, dtype=float), float(stamp))
        return ControlStep(out.command.v, out.command.omega, out.outcome, None, None, False, out)
