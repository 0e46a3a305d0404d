"""memnav.Navigator: the one object a robot program scripts against.

It owns the pipeline of the C++ core: the occupancy grid (memory), the scene extractor,
the distance fields, the route planner and the MCBF-QP controller. Perception runs at the
scan rate (``update_scan``), control at its own, faster rate (``control``) on the latest
fields, with the people moved along their velocities to the control time. The route over
the remembered grid is replanned at scans (``route.replan_period``) and whenever the goal
changes; the controller steers to its waypoint.

Example::

    nav = memnav.Navigator(memnav.MemnavConfig.from_yaml("robot.yaml"))
    nav.update_tracks(tracks, stamp)                       # people, world frame
    nav.update_scan(points_xyz, lidar_pose_4x4, stamp)     # sensor frame [m], sensor -> world
    cmd = nav.control((x, y, yaw), (v, omega), goal_xy, stamp)
    cmd.v, cmd.omega, cmd.stage, cmd.status
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import _core
from .config import MemnavConfig
from .control import Controller
from .field import FieldSet
from .geometry import as_pose_matrix, as_tracks
from .mapping import OccupancyGrid
from .scene import SceneExtractor

__all__ = ["Navigator", "NavCommand", "ScanUpdate"]


@dataclass
class NavCommand:
    """One control step's answer: v [m/s], omega [rad/s], the stage and the QP status,
    and the controller's full ``ControlOutput`` as ``diagnostics``; ``step_ms`` is the
    wall time of the whole ``control`` call [ms]; ``waypoint`` the point on the route the
    controller steered to (x, y) [m] (the goal itself with ``route.enabled: false``)."""

    v: float
    omega: float
    stage: _core.Stage
    status: _core.QpStatus
    diagnostics: _core.ControlOutput
    step_ms: float
    waypoint: np.ndarray | None = None


@dataclass
class ScanUpdate:
    """What one scan did: grid statistics, scene sets, fields (fitted / reused), time [ms],
    and the route when this scan replanned it."""

    grid: object
    environment_sets: int
    dynamic_sets: int
    fitted: int
    reused: int
    ms: float
    route: _core.Route | None = None


class Navigator:
    def __init__(self, config: MemnavConfig | None = None):
        self.config = config if config is not None else MemnavConfig()
        self.grid = OccupancyGrid(self.config.grid)
        self.extractor = SceneExtractor(self.config.scene, self.config.robot)
        self.controller = Controller(self.config)
        self.scene = None
        self.fields: FieldSet | None = None
        self._fields_stamp = 0.0
        self._tracks: list = []
        self._tracks_stamp = 0.0
        route = self.config.route
        self.route_planner = _core.RoutePlanner(route.to_core(self.config.robot)) if route.enabled else None
        self._route_goal: np.ndarray | None = None
        self._route_stamp = -np.inf
        self._position: np.ndarray | None = None

    def update_tracks(self, tracks, stamp: float) -> None:
        """The people (``memnav.Track`` or (id, (x, y), (vx, vy), radius) tuples, world
        frame) as estimated at ``stamp`` [s]."""
        self._tracks = as_tracks(tracks)
        self._tracks_stamp = float(stamp)

    @property
    def tracks_stamp(self) -> float:
        """When the tracks in use were estimated [s]."""
        return self._tracks_stamp

    def _tracks_at(self, stamp: float) -> list:
        dt = stamp - self._tracks_stamp
        return [_core.Track(t.id, t.position + dt * t.velocity, t.velocity, t.radius) for t in self._tracks]

    def update_scan(self, points_xyz, sensor_pose, stamp: float) -> ScanUpdate:
        """Integrates one scan ((N, 3) in the sensor frame [m]; ``sensor_pose`` a 4 x 4
        sensor-to-world transform) taken at ``stamp`` [s], then rebuilds the scene and the
        fields around the sensor. Tracks are moved to ``stamp`` first."""
        t0 = time.perf_counter()
        pose = as_pose_matrix(sensor_pose)
        tracks = self._tracks_at(float(stamp))
        stats = self.grid.integrate(points_xyz, pose, tracks=tracks)
        self.scene = self.extractor.extract(self.grid, pose[:2, 3], tracks)
        self.fields = FieldSet.from_scene(self.scene, tracks, self.config.fields, previous=self.fields)
        self._fields_stamp = float(stamp)
        route = None
        if (self._route_goal is not None and
                float(stamp) - self._route_stamp >= self.config.route.replan_period):
            start = self._position if self._position is not None else pose[:2, 3]
            route = self._replan(start, self._route_goal, float(stamp), tracks)
        s = self.fields.core.stats
        return ScanUpdate(stats, len(self.scene.environment), len(self.scene.dynamic), s.fitted, s.reused,
                          (time.perf_counter() - t0) * 1e3, route)

    def _replan(self, start, goal, stamp: float, tracks) -> _core.Route:
        self._route_goal = np.array(goal, dtype=float)
        self._route_stamp = stamp
        return self.route_planner.plan(self.grid.core, np.asarray(start, dtype=float), self._route_goal, tracks)

    @property
    def route(self) -> _core.Route | None:
        """The last route planned (``found``, ``path`` (K, 2) [m], ``length`` [m], ``plan_ms``),
        or None before the first plan or with ``route.enabled: false``."""
        return self.route_planner.route if self.route_planner is not None and self._route_goal is not None else None

    def control(self, pose, velocity, goal, stamp: float) -> NavCommand:
        """The command for the robot at ``pose`` (x [m], y [m], yaw [rad]) that applied
        ``velocity`` (v [m/s], omega [rad/s]) during the last period, toward ``goal``
        (x, y) [m], at ``stamp`` [s]. Raises RuntimeError before the first scan."""
        if self.fields is None:
            raise RuntimeError("Navigator.control() before the first update_scan(): there is nothing to steer by")
        t0 = time.perf_counter()
        goal = np.asarray(goal, dtype=float)
        self._position = np.asarray(pose[:2], dtype=float)
        target = goal
        if self.route_planner is not None:
            if self._route_goal is None or not np.array_equal(goal, self._route_goal):
                self._replan(self._position, goal, float(stamp), self._tracks_at(float(stamp)))
            target = self.route_planner.waypoint(self._position, goal)
        fields = self.fields.core.advanced(float(stamp) - self._fields_stamp)
        out = self.controller.step(pose, velocity, target, fields)
        ms = (time.perf_counter() - t0) * 1e3
        return NavCommand(out.command.v, out.command.omega, out.stage, out.status, out, ms, np.asarray(target))

    def reset(self) -> None:
        """A new episode in a new place: forgets the map, the fields and the tracks."""
        self.__init__(self.config)
