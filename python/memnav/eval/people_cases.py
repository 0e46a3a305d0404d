"""Encounters with people in a 3 m corridor, one scripted case each: a person head-on at
0.8, 1.2 and 1.5 m/s, crossing at right angles, overtaking from behind, a group of three
abreast, and a person who stops in a doorway and walks on. The robot drives from (0, 0)
to (18, 0) along the corridor (x from -2 to 22 m, y from -1.5 to 1.5 m); the people follow
their scripted paths (times and positions), blind to the robot. An episode's seed moves
the people's paths by up to 0.2 m sideways (all together) and changes each one's pace by
up to 5 %. The people are single cylinders of 0.3 m radius (with ``sim.person_legs``
false, their gait does not matter to these cases).

``ENCOUNTER_CASES`` maps each case's name to its ``SimWorld`` (scenario ``case``);
``bench/people_cases.py`` runs them and prints what the robot did.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _core
from ..io.ros_map import RosMap
from ..sim.scenarios import Scenario
from ..sim.world import SimWorld

__all__ = ["ENCOUNTER_CASES", "ScriptedPerson", "Script", "corridor", "CASE_SETTINGS"]

LENGTH, WIDTH = 24.0, 3.0
START, GOAL = (0.0, 0.0, 0.0), (18.0, 0.0)
# The cases' settings over a configuration: time enough to wait, people as cylinders.
CASE_SETTINGS = {"sim.timeout": 60.0, "sim.person_legs": False}


class ScriptedPerson:
    """A person along ``path`` [(t [s], x [m], y [m]), ...], linear in between, standing
    before the first and after the last."""

    def __init__(self, path, person_id, radius=0.3):
        self.path = np.asarray(path, float)
        self.id, self.radius, self.speed = person_id, radius, 1.0

    def state(self, t):
        times, xy = self.path[:, 0], self.path[:, 1:]
        k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
        t0, t1 = times[k], times[k + 1]
        if not t0 <= t <= t1:
            return (xy[0] if t < t0 else xy[-1]).copy(), np.zeros(2)
        velocity = (xy[k + 1] - xy[k]) / (t1 - t0)
        return xy[k] + velocity * (t - t0), velocity

    def cylinders(self, t, height, body=None):
        return [_core.Cylinder(self.state(t)[0], self.radius, height, self.id)]


@dataclasses.dataclass(frozen=True)
class Script:
    """People's paths for one case; ``people`` gives them for an episode's seed."""

    paths: tuple  # each ((t, x, y), ...)

    def people(self, seed, robot_radius, dt):
        rng = np.random.default_rng(seed)
        sideways = rng.uniform(-0.2, 0.2)
        out = []
        for k, path in enumerate(self.paths):
            p = np.asarray(path, float)
            p[:, 0] *= 1.0 + rng.uniform(-0.05, 0.05)  # pace
            p[:, 2] += sideways
            out.append(ScriptedPerson(p, k))
        return out


def _box(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def corridor(script, door_at=None, door_width=1.2):
    """The corridor with its walls (2.5 m high), optionally a wall across it at x = door_at
    [m] with a centred door ``door_width`` [m] wide, and one scenario, ``case``, whose
    people are ``script``'s."""
    walls = [_box(-2.0, -WIDTH / 2 - 0.2, LENGTH - 2.0, -WIDTH / 2), _box(-2.0, WIDTH / 2, LENGTH - 2.0, WIDTH / 2 + 0.2),
             _box(-2.2, -WIDTH / 2 - 0.2, -2.0, WIDTH / 2 + 0.2),
             _box(LENGTH - 2.0, -WIDTH / 2 - 0.2, LENGTH - 1.8, WIDTH / 2 + 0.2)]
    if door_at is not None:
        walls += [_box(door_at, -WIDTH / 2, door_at + 0.2, -door_width / 2),
                  _box(door_at, door_width / 2, door_at + 0.2, WIDTH / 2)]
    res = 0.05
    cols, rows = int((LENGTH + 1.0) / res), int((WIDTH + 1.0) / res)
    origin = (-2.5, -WIDTH / 2 - 0.5)
    occupancy = np.zeros((rows, cols), np.int8)
    xs, ys = origin[0] + (np.arange(cols) + 0.5) * res, origin[1] + (np.arange(rows) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    for w in walls:
        (x0, y0), (x1, y1) = w.min(axis=0), w.max(axis=0)
        occupancy[(gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)] = 100
    scenario = Scenario(id="case", start=START, goal=GOAL, description="", reference_path=np.array([START[:2], GOAL]),
                        humans=(), raw={}, crowd=script)
    geometry = _core.PolygonWorld([_core.Prism(w, 0.0, 2.5) for w in walls])
    return SimWorld("corridor", RosMap(occupancy, res, (*origin, 0.0)), geometry,
                    [(w, 0.0, 2.5, "wall") for w in walls], {"case": scenario})


def head_on(speed):
    """A person walking the corridor's middle toward the robot from 16 m ahead."""
    return Script((((0.0, 16.0, 0.0), (18.0 / speed, -2.0, 0.0)),))


ENCOUNTER_CASES = {
    "head-on 0.8 m/s": corridor(head_on(0.8)),
    "head-on 1.2 m/s": corridor(head_on(1.2)),
    "head-on 1.5 m/s": corridor(head_on(1.5)),
    # Across the corridor at right angles at 1 m/s: on the robot's line at x = 5 when the
    # robot, at full speed from its start, would be there.
    "crossing": corridor(Script((((4.1, 5.0, -1.4), (6.9, 5.0, 1.4)),))),
    # Sets off behind the robot 3 s after it, at 1.6 m/s on its line, catches it up about
    # 6 s later and walks on past its goal.
    "overtaking": corridor(Script((((3.0, -1.9, 0.0), (17.625, 21.5, 0.0)),))),
    # Three abreast, 0.65 m apart, toward the robot at 1 m/s, leaving 0.9 m free on its left.
    "group of three": corridor(Script(tuple(((0.0, 14.0, y), (16.0, -2.0, y)) for y in (-1.0, -0.35, 0.3)))),
    # Through the door at x = 8 toward the robot, stops in it for 4 s, then walks on.
    "stops in a doorway": corridor(Script((((0.0, 11.0, 0.0), (3.0, 8.1, 0.0), (7.0, 8.1, 0.0),
                                            (17.0, -1.9, 0.0)),)), door_at=8.0),
}
