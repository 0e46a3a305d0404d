"""People walking their scenario routes, ignoring the robot and each other (as in the
paper's experiments), or a scenario's own crowd (``people_of``). Each walker starts at a
seeded random point of its loop; how it turns at the waypoints and how its pace wanders
are ``sim.person_turn_time`` and ``sim.person_speed_*`` (memnav/sim/person_walk.hpp)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .scenarios import Human

__all__ = ["Walker", "walkers_for", "people_of"]


class Walker:
    """Position and velocity [m, m/s] of one person at time t [s] along a closed loop (a
    two-point loop goes back and forth). ``walk`` (default: the default settings) shapes its
    turns and pace; ``seed`` draws the phases of its pace."""

    def __init__(self, human: Human, person_id: int, start_fraction: float,
                 walk: _core.PersonWalkConfig | None = None, seed: int = 0):
        try:
            self.route = _core.PersonWalk([np.asarray(p, dtype=float) for p in human.waypoints], human.speed,
                                          start_fraction, walk if walk is not None else _core.PersonWalkConfig(),
                                          seed)
        except ValueError as e:
            raise ValueError(f"person {person_id}: {e}") from None
        self.speed = human.speed
        self.radius = human.radius
        self.id = person_id
        self.offset = start_fraction * self.route.length

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s = self.route.at(t)
        return s.position, s.velocity

    def cylinders(self, t: float, height: float, body: _core.PersonBodyConfig | None = None) -> list:
        """The person at time t [s] as the sensors see it (``_core.Cylinder``): one cylinder
        of its radius and ``height`` [m], or with a ``body`` its torso and two legs, facing
        the way it walks and in step with the distance it has walked."""
        s = self.route.at(t)
        if body is None:
            return [_core.Cylinder(s.position, self.radius, height, self.id)]
        phase = _core.gait_phase(self.offset + s.distance, body)
        facing_velocity = s.facing * float(np.linalg.norm(s.velocity))
        return _core.person_body(s.position, self.radius, height, facing_velocity, phase, self.id, body)


def walkers_for(humans, seed: int, enabled: bool = True, walk: _core.PersonWalkConfig | None = None) -> list[Walker]:
    """One Walker per human, with start points and pace phases drawn from ``seed``."""
    if not enabled:
        return []
    rng = np.random.default_rng(seed)
    starts = [float(rng.uniform()) for _ in humans]
    return [Walker(h, k, start, walk, seed=(int(seed) * 1000003 + k) % 2**64) for k, (h, start) in enumerate(zip(humans, starts))]


def people_of(scenario, seed: int, enabled: bool, walk: _core.PersonWalkConfig, robot_radius: float,
              dt: float) -> list:
    """The people of one episode of ``scenario``: its crowd's, stepped every ``dt`` [s], or
    one Walker per route (``walkers_for``); none when not ``enabled``."""
    if not enabled:
        return []
    if scenario.crowd is not None:
        return scenario.crowd.people(seed, robot_radius, dt)
    return walkers_for(scenario.humans, seed, walk=walk)
