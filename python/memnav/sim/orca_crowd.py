"""People who walk to their own goals by ORCA (van den Berg et al. 2011) among themselves and
do not see the robot, as in CrowdNav's test protocol (Chen et al. 2019): the reciprocal
velocity obstacles of the RVO2 library (``memnav.rvo``).

Each control period every person prefers the velocity toward their goal at their preferred
speed, slowing within 1 m of it (the preferred speed is the remaining distance per second
there, so a person comes to rest at their goal), and RVO2 picks the collision-free velocity
nearest that preference among the other people. The robot is not an agent of the crowd: the
people walk into it as into empty space.
"""

from __future__ import annotations

import numpy as np

from .. import _core
from ..rvo import OrcaAgentParams, add_agent, import_pyrvo, preferred_velocity

__all__ = ["OrcaCrowd", "OrcaPerson"]


class OrcaCrowd:
    """People at ``starts`` (P, 2) [m] walking to ``goals`` (P, 2) [m] at ``speed`` [m/s],
    each a disc of ``radius`` [m], stepped by RVO2 every ``dt`` [s]. They start at rest.

    The crowd moves forward in time only: ``advance_to(t)`` steps it to the last period at or
    before ``t`` [s]; an earlier ``t`` raises ValueError."""

    def __init__(self, starts, goals, speed: float, radius: float, dt: float,
                 params: OrcaAgentParams = OrcaAgentParams()):
        self.starts = np.asarray(starts, dtype=float).reshape(-1, 2)
        self.goals = np.asarray(goals, dtype=float).reshape(-1, 2)
        if len(self.starts) != len(self.goals):
            raise ValueError(f"OrcaCrowd: {len(self.starts)} starts but {len(self.goals)} goals")
        if not dt > 0.0:
            raise ValueError(f"OrcaCrowd: the time step must be > 0 s, got {dt}")
        self.speed, self.radius, self.dt = float(speed), float(radius), float(dt)
        self.sim = import_pyrvo().RVOSimulator()
        self.sim.set_time_step(self.dt)
        for start in self.starts:
            add_agent(self.sim, params, start, (0.0, 0.0), self.radius, self.speed)
        self.steps = 0
        self.positions = self.starts.copy()
        self.velocities = np.zeros_like(self.starts)
        self.walked = np.zeros(len(self.starts))               # distance along each one's path [m]
        self.facing = self._initial_facing()

    def _initial_facing(self) -> np.ndarray:
        """Unit vectors toward the goals (the x axis for a person already at theirs)."""
        to_goal = self.goals - self.starts
        norm = np.linalg.norm(to_goal, axis=1, keepdims=True)
        return np.where(norm > 1e-9, to_goal / np.maximum(norm, 1e-9), np.array([1.0, 0.0]))

    def advance_to(self, t: float) -> None:
        target = int(np.floor(t / self.dt + 1e-6))
        if target < self.steps:
            raise ValueError(f"OrcaCrowd: asked for t = {t} s, but it is already at {self.steps * self.dt} s")
        while self.steps < target:
            self._step()

    def _step(self) -> None:
        for i, (p, g) in enumerate(zip(self.positions, self.goals)):
            self.sim.set_agent_pref_velocity(i, tuple(preferred_velocity(p, g, self.speed)))
        self.sim.do_step()
        before = self.positions
        self.positions = np.array([self.sim.get_agent_position(i).to_tuple() for i in range(len(before))],
                                  dtype=float).reshape(-1, 2)
        self.velocities = np.array([self.sim.get_agent_velocity(i).to_tuple() for i in range(len(before))],
                                   dtype=float).reshape(-1, 2)
        self.walked += np.linalg.norm(self.positions - before, axis=1)
        speed = np.linalg.norm(self.velocities, axis=1, keepdims=True)
        self.facing = np.where(speed > 1e-3, self.velocities / np.maximum(speed, 1e-9), self.facing)
        self.steps += 1

    def people(self, first_id: int = 0) -> list["OrcaPerson"]:
        """One person per agent, with ids from ``first_id``, as the runner's walkers."""
        return [OrcaPerson(self, i, first_id + i) for i in range(len(self.starts))]


class OrcaPerson:
    """One person of an :class:`OrcaCrowd`, with the interface of ``memnav.sim.people.Walker``
    (``state``, ``cylinders``, ``radius``, ``speed``, ``id``)."""

    def __init__(self, crowd: OrcaCrowd, index: int, person_id: int):
        self.crowd, self.index, self.id = crowd, index, person_id
        self.radius, self.speed = crowd.radius, crowd.speed

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and velocity [m/s] at t [s] (not earlier than the crowd's last step)."""
        self.crowd.advance_to(t)
        return self.crowd.positions[self.index].copy(), self.crowd.velocities[self.index].copy()

    def cylinders(self, t: float, height: float, body: _core.PersonBodyConfig | None = None) -> list:
        """The person at t as the sensors see it (see ``Walker.cylinders``)."""
        position, velocity = self.state(t)
        if body is None:
            return [_core.Cylinder(position, self.radius, height, self.id)]
        phase = _core.gait_phase(float(self.crowd.walked[self.index]), body)
        facing_velocity = self.crowd.facing[self.index] * float(np.linalg.norm(velocity))
        return _core.person_body(position, self.radius, height, facing_velocity, phase, self.id, body)
