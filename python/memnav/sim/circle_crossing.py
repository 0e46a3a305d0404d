"""CrowdNav's test protocol (Chen et al. 2019, "Crowd-Robot Interaction") as a world of
memnav's simulator: open space, the robot crossing a circle from (0, -r) to (0, r), facing
its goal, while people placed around the circle walk to the points opposite their starts by
ORCA, blind to the robot (``memnav.sim.orca_crowd``).

The placement follows CrowdNav's ``circle_crossing`` rule: each person at a uniform angle on
the circle, moved by a uniform offset of up to half the preferred speed (in metres) in x and
in y, and drawn again while that start is nearer than both radii plus the discomfort
distance to another agent's start or goal (the robot's included); their goal is the
opposite point. The draws are memnav's
own (``numpy.random.default_rng(seed)``), so the cases are not CrowdNav's 500 but come from
the same distribution.

The protocol's settings over memnav's (``CROWDNAV_SETTINGS``): CrowdNav's robot radius, its
25 s time limit, the goal reached within the robot radius, and the first contact with a
person ends the episode as a collision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _core
from ..io.ros_map import RosMap
from .orca_crowd import OrcaCrowd, OrcaPerson
from .scenarios import Scenario
from .world import SimWorld

__all__ = ["CircleCrossing", "CROWDNAV_SETTINGS", "CROWDNAV_WORLD", "crowdnav_world"]

CROWDNAV_WORLD = "crowdnav"
CROWDNAV_SETTINGS = {"robot.radius": 0.3, "sim.timeout": 25.0, "sim.goal_tolerance": 0.3,
                     "sim.person_contact_ends_episode": True}
_MAP_HALF_WIDTH = 10.0  # m of open floor around the circle's centre, for pictures and SPL
_MAP_RESOLUTION = 0.1   # m


@dataclass(frozen=True)
class CircleCrossing:
    """The crowd of one circle-crossing episode: ``humans`` people of ``human_radius`` [m]
    on a circle of ``circle_radius`` [m] about the origin, walking at ``human_speed``
    [m/s]; ``discomfort_distance`` [m] is the spacing added between agents when they are
    placed. The defaults are CrowdNav's test protocol."""

    humans: int = 5
    circle_radius: float = 4.0
    human_radius: float = 0.3
    human_speed: float = 1.0
    discomfort_distance: float = 0.2

    def robot_start_and_goal(self) -> tuple[tuple[float, float, float], tuple[float, float]]:
        """The robot's start pose (x, y [m], yaw [rad]) and goal (x, y) [m]."""
        return (0.0, -self.circle_radius, math.pi / 2), (0.0, self.circle_radius)

    def placements(self, seed: int, robot_radius: float) -> tuple[np.ndarray, np.ndarray]:
        """Starts and goals (humans, 2) [m] of the people of episode ``seed``."""
        rng = np.random.default_rng(seed)
        start, goal = self.robot_start_and_goal()
        placed = [(np.array(start[:2]), np.array(goal), robot_radius)]  # (start, goal, radius) of each agent
        for _ in range(self.humans):
            placed.append(self._place_one(rng, placed))
        people = placed[1:]
        return np.array([s for s, _, _ in people]).reshape(-1, 2), np.array([g for _, g, _ in people]).reshape(-1, 2)

    def _place_one(self, rng, placed: list, tries: int = 10000) -> tuple:
        for _ in range(tries):
            angle = rng.uniform(0.0, 2.0 * math.pi)
            noise = (rng.uniform(size=2) - 0.5) * self.human_speed
            start = self.circle_radius * np.array([math.cos(angle), math.sin(angle)]) + noise
            if all(min(np.linalg.norm(start - s), np.linalg.norm(start - g)) >= self.human_radius + r +
                   self.discomfort_distance for s, g, r in placed):
                return start, -start, self.human_radius
        raise ValueError(f"circle crossing: no room for {self.humans} people of radius {self.human_radius} m on a "
                         f"circle of {self.circle_radius} m")

    def people(self, seed: int, robot_radius: float, dt: float) -> list[OrcaPerson]:
        """The people of episode ``seed``, stepped every ``dt`` [s]."""
        starts, goals = self.placements(seed, robot_radius)
        return OrcaCrowd(starts, goals, self.human_speed, self.human_radius, dt).people()


def crowdnav_world(crowd: CircleCrossing = CircleCrossing()) -> SimWorld:
    """Open floor with the one scenario ``circle_crossing``, whose people are ``crowd``."""
    cells = int(round(2 * _MAP_HALF_WIDTH / _MAP_RESOLUTION))
    truth = RosMap(np.zeros((cells, cells), dtype=np.int8), _MAP_RESOLUTION, (-_MAP_HALF_WIDTH, -_MAP_HALF_WIDTH, 0.0))
    start, goal = crowd.robot_start_and_goal()
    scenario = Scenario(id="circle_crossing", start=start, goal=goal,
                        description=f"CrowdNav's circle crossing: {crowd.humans} people on a {crowd.circle_radius:g} m "
                                    "circle walk across it by ORCA, blind to the robot",
                        reference_path=np.array([start[:2], goal]), humans=(), raw={}, crowd=crowd)
    return SimWorld(CROWDNAV_WORLD, truth, _core.PolygonWorld([]), [], {scenario.id: scenario})
