"""People walking their scenario routes at constant speed, ignoring the robot and each
other (as in the paper's experiments). Each starts at a seeded random point of its loop."""

from __future__ import annotations

import numpy as np

from .. import _core
from .scenarios import Human

__all__ = ["Walker", "walkers_for"]


class Walker:
    """Position and velocity [m, m/s] of one person at time t [s] along a closed loop."""

    def __init__(self, human: Human, person_id: int, start_fraction: float):
        pts = human.waypoints
        if len(pts) < 2:
            raise ValueError(f"person {person_id}: a route needs at least 2 waypoints")
        self.loop = np.vstack([pts, pts[:1]])  # closed; a 2-point loop goes back and forth
        seg = np.linalg.norm(np.diff(self.loop, axis=0), axis=1)
        self.cumulative = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = float(self.cumulative[-1])
        if self.length <= 0.0:
            raise ValueError(f"person {person_id}: route of zero length")
        self.speed = human.speed
        self.radius = human.radius
        self.id = person_id
        self.offset = start_fraction * self.length

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s = (self.offset + self.speed * t) % self.length
        k = int(np.searchsorted(self.cumulative, s, side="right") - 1)
        k = min(k, len(self.loop) - 2)
        a, b = self.loop[k], self.loop[k + 1]
        d = b - a
        u = d / max(np.linalg.norm(d), 1e-12)
        return a + u * (s - self.cumulative[k]), u * self.speed

    def cylinders(self, t: float, height: float, body: _core.PersonBodyConfig | None = None) -> list:
        """The person at time t [s] as the sensors see it (``_core.Cylinder``): one cylinder
        of its radius and ``height`` [m], or with a ``body`` its torso and two legs, in step
        with the distance it has walked."""
        p, v = self.state(t)
        if body is None:
            return [_core.Cylinder(p, self.radius, height, self.id)]
        phase = _core.gait_phase(self.offset + self.speed * t, body)
        return _core.person_body(p, self.radius, height, v, phase, self.id, body)


def walkers_for(humans, seed: int, enabled: bool = True) -> list[Walker]:
    """One Walker per human, with start points drawn from ``seed``."""
    if not enabled:
        return []
    rng = np.random.default_rng(seed)
    return [Walker(h, k, float(rng.uniform())) for k, h in enumerate(humans)]
