"""The simulated robot's pose estimate, as a robot's own sensors would give it.

``sim.localisation``:
- ``truth``: the true pose, plus Gaussian noise of ``sim.localisation_noise_*`` (default 0).
- ``ekf``: the pose EKF (``_core.PoseEkf``, settings section ``estimation``) predicted to
  the control time, fed by
  - a LiDAR-inertial odometry (FAST-LIO2 and the like) at ``sim.lio_rate``: the true pose
    plus a drift that walks at random (``sim.lio_drift_*`` per square root of a second),
    plus noise (``sim.lio_noise_*``), reported with that noise as its covariance. It drops
    out now and then for 1-3 s (``sim.lio_dropouts`` per minute, ``sim.lio_dropout_min`` to
    ``_max``), and now and then relocalises wrongly: its poses sit ``sim.lio_jump`` [m] off
    in a random direction for ``sim.lio_jump_duration`` (``sim.lio_jumps`` per minute), then
    come back.
  - wheel odometry of a skid-steer base at ``sim.wheel_rate``: the speeds its left and
    right wheels turn at for the robot's true motion, with tracks that slip by
    ``sim.wheel_slip`` (their effective track width over ``estimation.track_width``), plus
    noise (``sim.wheel_noise``).

Each draws from its own random stream (from the episode's seed), so the LiDAR, the people
and the cameras draw what they draw with ``truth``."""

from __future__ import annotations

import math

import numpy as np

from .. import _core
from ..config import MemnavConfig

__all__ = ["Localisation", "EkfLocalisation", "localisation_for"]


class Localisation:
    """The truth, with the noise of ``sim.localisation_noise_*``."""

    def __init__(self, cfg: MemnavConfig, rng: np.random.Generator):
        self.sim, self.rng = cfg.sim, rng

    def pose(self, t: float, state: _core.UnicycleState, last: _core.Command) -> tuple:
        """The pose the navigator is given at time t [s] (x, y [m], yaw [rad]); ``state`` is
        the true state at t, reached under the command ``last`` over the period before."""
        sim = self.sim
        dx, dy = self.rng.normal(0.0, sim.localisation_noise_xy, 2) if sim.localisation_noise_xy else (0.0, 0.0)
        dyaw = self.rng.normal(0.0, sim.localisation_noise_yaw) if sim.localisation_noise_yaw else 0.0
        return (state.x + dx, state.y + dy, state.theta + dyaw)


class _SimulatedLio:
    """Poses of a LiDAR-inertial odometry: truth, drift, noise, dropouts and jumps."""

    def __init__(self, sim, rng: np.random.Generator):
        self.sim, self.rng = sim, rng
        self.period = 1.0 / sim.lio_rate
        self.next_stamp = 0.0
        self.drift = np.zeros(3)  # x, y [m], yaw [rad]
        self.dropout_until = -math.inf
        self.jump = np.zeros(3)   # the offset of a wrong relocalisation, while it lasts
        self.jump_until = -math.inf
        self.covariance = np.diag([sim.lio_noise_xy ** 2] * 2 + [sim.lio_noise_yaw ** 2]) + np.eye(3) * 1e-12

    def due(self, t: float) -> bool:
        return t + 1e-9 >= self.next_stamp

    def measure(self, t: float, state: _core.UnicycleState):
        """The LIO pose at t [s] as a Pose2, or None while it has dropped out."""
        sim = self.sim
        self.next_stamp = t + self.period
        self._walk(t)
        if t < self.dropout_until:
            return None
        if self.rng.random() < sim.lio_dropouts / 60.0 * self.period:
            self.dropout_until = t + self.rng.uniform(sim.lio_dropout_min, sim.lio_dropout_max)
            return None
        noise = self.rng.normal(0.0, 1.0, 3) * np.array([sim.lio_noise_xy, sim.lio_noise_xy, sim.lio_noise_yaw])
        offset = self.drift + (self.jump if t < self.jump_until else 0.0)
        x, y, yaw = np.array([state.x, state.y, state.theta]) + offset + noise
        return _core.Pose2(np.array([x, y]), float(yaw))

    def _walk(self, t: float) -> None:
        """The drift over one period up to t, and a wrong relocalisation starting at t."""
        sim = self.sim
        step = np.array([sim.lio_drift_xy, sim.lio_drift_xy, sim.lio_drift_yaw]) * math.sqrt(self.period)
        self.drift += self.rng.normal(0.0, 1.0, 3) * step
        if t >= self.jump_until and self.rng.random() < sim.lio_jumps / 60.0 * self.period:
            bearing = self.rng.uniform(-math.pi, math.pi)
            self.jump = np.array([sim.lio_jump * math.cos(bearing), sim.lio_jump * math.sin(bearing), 0.0])
            self.jump_until = t + sim.lio_jump_duration


class EkfLocalisation(Localisation):
    """The pose EKF predicted to the control time, fed by the simulated LIO and wheels."""

    def __init__(self, cfg: MemnavConfig, seed: int, start: tuple):
        super().__init__(cfg, np.random.default_rng([int(seed), 4099]))
        self.estimation = cfg.estimation
        self.ekf = _core.PoseEkf(cfg.estimation.to_core())
        start_cov = np.diag([self.sim.lio_noise_xy ** 2] * 2 + [self.sim.lio_noise_yaw ** 2]) + np.eye(3) * 1e-8
        self.ekf.reset(_core.Pose2(np.array(start[:2], dtype=float), float(start[2])), start_cov,
                       np.eye(2) * 1e-4, 0.0)
        self.lio = _SimulatedLio(self.sim, self.rng)
        self.wheel_readings = 0  # taken so far; the n-th at n / sim.wheel_rate
        self.refused = 0  # LIO poses the EKF's gate refused

    def pose(self, t: float, state: _core.UnicycleState, last: _core.Command) -> tuple:
        self._wheels_until(t, last)
        if self.lio.due(t):
            seen = self.lio.measure(t, state)
            if seen is not None and not self.ekf.update_lio_pose(seen, self.lio.covariance, t):
                self.refused += 1
        x, y, yaw = self.ekf.at(t).mean[:3]
        return (float(x), float(y), float(yaw))

    def _wheels_until(self, t: float, last: _core.Command) -> None:
        """The wheel readings of the period that ends at t: the robot drove ``last`` all of it."""
        sim = self.sim
        half = 0.5 * sim.wheel_slip * self.estimation.track_width * last.omega
        while (stamp := (self.wheel_readings + 1) / sim.wheel_rate) <= t:
            noise = self.rng.normal(0.0, sim.wheel_noise, 2) if sim.wheel_noise else (0.0, 0.0)
            self.ekf.update_wheels(last.v - half + noise[0], last.v + half + noise[1], stamp)
            self.wheel_readings += 1


def localisation_for(cfg: MemnavConfig, seed: int, start: tuple, rng: np.random.Generator) -> Localisation:
    """The localisation ``sim.localisation`` names; ``rng`` is the episode's stream for the
    truth's noise."""
    if cfg.sim.localisation == "ekf":
        return EkfLocalisation(cfg, seed, start)
    return Localisation(cfg, rng)
