"""The MPC-CBF baseline of the paper's Table I (reference [mpc_cbf_ellipse_lidar], public
code jianzhuozhuTHU/MPC-D-CBF) as a :class:`LocalController`.

Each scan: the returns of that scan alone (no memory) become ellipses
(``ellipses.scan_ellipses``), which the ellipse tracker follows with a Kalman filter
(``ellipse_tracker``). Every ``mpc_cbf.replan_period``: the tracks measured at the last
scan (from their second measurement on) are predicted over the horizon, those the robot has
already passed are left out, and the MPC (``ellipse_mpc``) plans along a straight
reference path to the target with a discrete CBF row per ellipse and step. The robot
follows the plan's command for the time elapsed since it was solved.

When IPOPT does not converge (infeasible, or out of iterations or CPU time), the previous
plan is kept and followed on in time, as the baseline does; its commands past the plan's
end are zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .base import ControlStep, SensorView
from .ellipse_mpc import EllipseMpc, MpcSolution, ellipse_parameters
from .ellipse_tracker import EllipsePrediction, EllipseTracker
from .ellipses import scan_ellipses

__all__ = ["MpcCbfLocalController", "MpcCbfStep", "Plan"]


@dataclass(frozen=True)
class Plan:
    """A solved plan: ``stamp`` [s] it starts at, ``commands`` (N - 1, 2) one per MPC step
    and ``states`` (N, 3) the states it predicts."""

    stamp: float
    commands: np.ndarray
    states: np.ndarray


@dataclass
class MpcCbfStep:
    """The controller's record of a step: the ``solution`` of this step's solve (None when
    the step followed the plan without solving), the ellipse ``predictions`` that entered
    it, the ``plan`` followed (None before the first converged solve) and whether it is a
    plan kept from an earlier step because this solve failed (``kept_previous``)."""

    solution: MpcSolution | None
    predictions: list
    plan: Plan | None
    kept_previous: bool


class MpcCbfLocalController:
    name = "mpc-cbf"
    uses_fields = False

    def __init__(self, config):
        self.settings = config.mpc_cbf
        self.robot = config.robot
        self.control_dt = config.control.dt
        self.limits = config.robot.to_core_limits()
        self.mpc = EllipseMpc(self.settings, self.robot.radius + self.settings.margin, self.robot.accel_max,
                              self.robot.alpha_max)
        self.tracker = EllipseTracker(self.settings)
        self.reset()

    def reset(self) -> None:
        self.tracker.reset()
        self._tracks: list = []          # the tracks measured at the last scan, from their second measurement
        self._plan: Plan | None = None
        self._record = MpcCbfStep(None, [], None, False)
        self._outcome = _core.ControlOutcome.BRAKING
        self._solved_at = -np.inf        # [s] of the last solve
        self._path: np.ndarray | None = None    # (K, 2) [m] the straight reference path
        self._path_target: np.ndarray | None = None

    def observe(self, view: SensorView) -> None:
        ellipses = scan_ellipses(view.obstacle_xy, view.sensor_pose[:2, 3], self.settings)
        self._tracks = [t for t in self.tracker.update(ellipses, view.stamp) if t.measurements >= 2]

    def follow(self, route) -> None:
        pass  # MPC-CBF tracks its own straight reference to the target it is given

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"pose must be three finite numbers (x [m], y [m], yaw [rad]), got {pose!r}")
        status = None
        if stamp - self._solved_at >= self.settings.replan_period - 1e-9:
            status = self._replan(pose, velocity, np.asarray(target, dtype=float), float(stamp))
        else:
            self._record = MpcCbfStep(None, self._record.predictions, self._plan, self._record.kept_previous)
        v, omega, within = self._plan_command(stamp)
        outcome = self._outcome if within else _core.ControlOutcome.BRAKING
        return ControlStep(v, omega, outcome, status, None, False, self._record)

    def _replan(self, pose: np.ndarray, velocity, target: np.ndarray, stamp: float):
        """One MPC solve at ``stamp``; returns its QpStatus."""
        reference = self._reference(pose, target)
        times = stamp + self.settings.step * np.arange(self.settings.horizon)
        predictions = [p for p in (self.tracker.predict(t, times) for t in self._tracks)
                       if not _passed(p, reference[-1, :2], pose[:2])]
        ellipses = [ellipse_parameters(p.centres, p.a, p.b, p.theta) for p in predictions]
        u_lo, u_hi = self._bounds(pose, velocity)
        guess_states, guess_commands = self._guess(pose, stamp, u_lo, u_hi)
        solution = self.mpc.solve(pose, reference, ellipses, u_lo, u_hi, guess_states, guess_commands)
        self._solved_at = stamp
        if solution.success:
            self._plan = Plan(stamp, solution.commands, solution.states)
            self._outcome = _core.ControlOutcome.CONSTRAINED if solution.active else _core.ControlOutcome.NOMINAL
        else:
            self._outcome = _core.ControlOutcome.LEAST_VIOLATION
        self._record = MpcCbfStep(solution, predictions, self._plan, not solution.success)
        return solution.status

    def _plan_command(self, stamp: float) -> tuple:
        """(v, omega, within): the plan's command for the MPC step ``stamp`` falls in, and
        whether the plan reaches that far (else zero)."""
        if self._plan is None:
            return 0.0, 0.0, False
        k = int(np.floor((stamp - self._plan.stamp) / self.settings.step + 1e-9))
        if k >= len(self._plan.commands):
            return 0.0, 0.0, False
        v, omega = self._plan.commands[k]
        return float(v), float(omega), True

    def _reference(self, pose: np.ndarray, target: np.ndarray) -> np.ndarray:
        """(N, 3) reference states: the points of the straight path (from where the robot
        was when it got this target) from the one nearest the robot on, with the heading
        of the path, unwrapped near the robot's yaw."""
        if self._path_target is None or not np.array_equal(target, self._path_target):
            self._path = _straight_path(pose[:2], target, self.settings.reference_spacing)
            self._path_target = target.copy()
        path, N = self._path, self.settings.horizon
        nearest = int(np.argmin(np.linalg.norm(path - pose[:2], axis=1)))
        points = path[np.minimum(nearest + np.arange(N), len(path) - 1)]
        steps = np.diff(points, axis=0)
        heading = np.full(N, pose[2])
        for i, (dx, dy) in enumerate(steps):
            heading[i] = np.arctan2(dy, dx) if dx or dy else heading[i - 1] if i else pose[2]
        heading[-1] = heading[-2]
        heading = pose[2] + np.angle(np.exp(1j * (heading - pose[2])))
        return np.column_stack([points, heading])

    def _bounds(self, pose: np.ndarray, velocity) -> tuple:
        """(N - 1, 2) lower and upper command bounds: v >= v_floor far from the path's end
        (>= -v_floor near it) within the robot's limits, and the first command within what
        the robot's accelerations reach in one control period from ``velocity``."""
        s, r, n = self.settings, self.robot, self.settings.horizon - 1
        near = np.linalg.norm(self._path[-1] - pose[:2]) <= s.near_goal
        v_lo = max(r.v_min, -s.v_floor if near else s.v_floor)
        lo = np.tile([min(v_lo, r.v_max), -r.omega_max], (n, 1))
        hi = np.tile([r.v_max, r.omega_max], (n, 1))
        box = _core.admissible_commands(self.limits, _core.Command(float(velocity[0]), float(velocity[1])),
                                        self.control_dt)
        reach_lo, reach_hi = np.array([box.v_lo, box.omega_lo]), np.array([box.v_hi, box.omega_hi])
        lo[0], hi[0] = np.clip(lo[0], reach_lo, reach_hi), np.clip(hi[0], reach_lo, reach_hi)
        return lo, hi

    def _guess(self, pose: np.ndarray, stamp: float, u_lo: np.ndarray, u_hi: np.ndarray) -> tuple:
        """IPOPT's starting point: the last plan moved on to ``stamp`` (its last entries
        repeated), or standing still at ``pose`` before there is one."""
        N = self.settings.horizon
        if self._plan is None:
            return np.tile(pose, (N, 1)), np.clip(np.zeros((N - 1, 2)), u_lo, u_hi)
        k = int(np.floor((stamp - self._plan.stamp) / self.settings.step + 1e-9))
        commands = self._plan.commands[np.minimum(k + np.arange(N - 1), N - 2)]
        states = self._plan.states[np.minimum(k + np.arange(N), N - 1)]
        return states, np.clip(commands, u_lo, u_hi)


def _straight_path(start: np.ndarray, end: np.ndarray, spacing: float) -> np.ndarray:
    """(K, 2) points from ``start`` to ``end`` [m], ``spacing`` apart, ``end`` the last."""
    length = float(np.linalg.norm(end - start))
    s = np.append(np.arange(0.0, length, spacing), length)
    direction = (end - start) / length if length > 0.0 else np.zeros(2)
    return start + s[:, None] * direction


def _passed(p: EllipsePrediction, reference_end: np.ndarray, position: np.ndarray) -> bool:
    """Whether the robot has passed the ellipse (the baseline leaves such ellipses out):
    where the line from the ellipse's centre (now) to the reference's last point leaves the
    ellipse, the robot and that point lie on the same side."""
    centre = p.centres[0]
    out = reference_end - centre
    dist = float(np.linalg.norm(out))
    if dist == 0.0:
        return False
    phi = np.arctan2(out[1], out[0]) - p.theta
    a, b = p.a[0], p.b[0]
    radius = a * b / np.hypot(b * np.cos(phi), a * np.sin(phi))
    exit_point = centre + radius * out / dist
    return float(np.dot(reference_end - exit_point, position - exit_point)) > 0.0
