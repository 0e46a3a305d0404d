"""memnav.Navigator: the one object a robot program scripts against.

It owns the pipeline of the C++ core: the occupancy grid (memory), the scene extractor,
the distance fields and the MCBF-QP controller. Perception runs at the scan rate
(``update_scan``), control at its own, faster rate (``control``) on the latest fields,
with the people moved along their velocities to the control time.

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
    wall time of the whole ``control`` call."""

    v: float
    omega: float
    stage: _core.Stage
    status: _core.QpStatus
    diagnostics: _core.ControlOutput
    step_ms: float


@dataclass
class ScanUpdate:
    """What one scan did: grid statistics, scene sets, fields (fitted / reused), time [ms]."""

    grid: object
    environment_sets: int
    dynamic_sets: int
    fitted: int
    reused: int
    ms: float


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
        s = self.fields.core.stats
        return ScanUpdate(stats, len(self.scene.environment), len(self.scene.dynamic), s.fitted, s.reused,
                          (time.perf_counter() - t0) * 1e3)

    def control(self, pose, velocity, goal, stamp: float) -> NavCommand:
        """The command for the robot at ``pose`` (x [m], y [m], yaw [rad]) that applied
        ``velocity`` (v [m/s], omega [rad/s]) during the last period, toward ``goal``
        (x, y) [m], at ``stamp`` [s]. Raises RuntimeError before the first scan."""
        if self.fields is None:
            raise RuntimeError("Navigator.control() before the first update_scan(): there is nothing to steer by")
        t0 = time.perf_counter()
        fields = self.fields.core.advanced(float(stamp) - self._fields_stamp)
        out = self.controller.step(pose, velocity, np.asarray(goal, dtype=float), fields)
        ms = (time.perf_counter() - t0) * 1e3
        return NavCommand(out.command.v, out.command.omega, out.stage, out.status, out, ms)

    def reset(self) -> None:
        """A new episode in a new place: forgets the map, the fields and the tracks."""
        self.__init__(self.config)
