"""An ORCA robot (van den Berg et al. 2011) as a :class:`LocalController`: the reference row
of CrowdNav's protocol, where a robot driven by ORCA crosses a crowd that does not see it.

Each control period an RVO2 simulator (``pyrvo``) is built with the robot and the people
of the navigator's tracks, moved on along their velocities to the control time. The robot
prefers the velocity toward the target at ``robot.v_max`` (slowing within a metre of it, see
``memnav.rvo.preferred_velocity``); each person is taken to keep their velocity.
ORCA assumes that the others share the avoidance, which blind people do not. The velocity it
picks for the robot is holonomic, and the unicycle follows it: it turns toward it at
``orca.heading_gain`` per radian of heading error and drives at its speed times the cosine
of that error (not backwards). The robot's limits are then held by the simulator, as for
every method.

It ignores static geometry and keeps no memory: it belongs in open space, as in CrowdNav.
``outcome``: NOMINAL when ORCA kept the preferred velocity, CONSTRAINED when it changed it;
``solver_status`` and ``stage`` are None; ``diagnostics`` is the holonomic velocity (2,)
[m/s] ORCA picked.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _core
from ..rvo import OrcaAgentParams, add_agent, import_pyrvo, preferred_velocity
from .base import ControlStep, SensorView

__all__ = ["OrcaLocalController"]


class OrcaLocalController:
    name = "orca"
    uses_fields = False

    def __init__(self, config):
        self.pyrvo = import_pyrvo()
        self.settings, self.robot, self.dt = config.orca, config.robot, config.control.dt
        self.params = OrcaAgentParams(neighbor_dist=self.settings.neighbor_dist,
                                      max_neighbors=self.settings.max_neighbors,
                                      time_horizon=self.settings.time_horizon,
                                      time_horizon_obst=self.settings.time_horizon)
        self.reset()

    def reset(self) -> None:
        self.tracks: list = []
        self.track_stamp = 0.0

    def observe(self, view: SensorView) -> None:
        self.tracks, self.track_stamp = list(view.tracks), float(view.stamp)

    def follow(self, route) -> None:
        pass

    def step(self, pose, velocity, target, stamp: float) -> ControlStep:
        x, y, yaw = map(float, pose)
        preferred = preferred_velocity((x, y), target, self.robot.v_max)
        chosen = self._orca_velocity(np.array([x, y]), float(velocity[0]) * np.array([math.cos(yaw), math.sin(yaw)]),
                                     preferred, float(stamp))
        v, omega = self._unicycle(chosen, yaw)
        changed = np.linalg.norm(chosen - preferred) > 1e-3
        outcome = _core.ControlOutcome.CONSTRAINED if changed else _core.ControlOutcome.NOMINAL
        return ControlStep(v, omega, outcome, None, None, False, chosen)

    def _orca_velocity(self, position: np.ndarray, velocity: np.ndarray, preferred: np.ndarray,
                       stamp: float) -> np.ndarray:
        """The robot's velocity [m/s] that ORCA picks among the tracks, moved on to ``stamp``."""
        sim = self.pyrvo.RVOSimulator()
        sim.set_time_step(self.dt)
        robot = add_agent(sim, self.params, position, velocity, self.robot.radius + self.settings.safety_space,
                          self.robot.v_max)
        sim.set_agent_pref_velocity(robot, tuple(map(float, preferred)))
        ahead = max(0.0, stamp - self.track_stamp)
        for track in self.tracks:
            v = np.asarray(track.velocity, float)
            person = add_agent(sim, self.params, np.asarray(track.position, float) + v * ahead, v,
                               float(track.radius), max(float(np.linalg.norm(v)), 1e-3))
            sim.set_agent_pref_velocity(person, tuple(map(float, v)))
        sim.do_step()
        return np.array(sim.get_agent_velocity(robot).to_tuple(), dtype=float)

    def _unicycle(self, chosen: np.ndarray, yaw: float) -> tuple[float, float]:
        """(v [m/s], omega [rad/s]) that follow the holonomic velocity ``chosen`` from heading ``yaw``."""
        speed = float(np.linalg.norm(chosen))
        if speed < 1e-6:
            return 0.0, 0.0
        error = math.remainder(math.atan2(chosen[1], chosen[0]) - yaw, 2.0 * math.pi)
        omega = min(max(self.settings.heading_gain * error, -self.robot.omega_max), self.robot.omega_max)
        return speed * max(math.cos(error), 0.0), omega
