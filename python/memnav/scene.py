"""Obstacle boundary point sets from the grid (paper Sec. III-D).

One :class:`SceneExtractor` per robot: it keeps the configuration and reusable buffers.
Each call crops the occupied cells within ``r_proc`` of the robot, clusters them with
DBSCAN (``eps`` from the robot's size), traces each cluster's boundary with marching
squares, splits the boundary points near tracked people into dynamic sets and resamples
every set to exactly ``n_s`` points.

A class rather than a function because the buffers are reused and, later, the field step
keys on ``boundary_hash`` to skip refitting a cluster that did not change.
"""

from __future__ import annotations

import numpy as np

from . import _core
from .config import RobotConfig, SceneConfig
from .geometry import as_tracks
from .mapping import OccupancyGrid

__all__ = ["SceneExtractor", "Scene", "ObstacleSet"]

Scene = _core.Scene
ObstacleSet = _core.ObstacleSet


class SceneExtractor:
    """Grid + robot position + tracks -> environment and dynamic point sets (world frame, m).

    The returned :class:`Scene` has ``environment`` and ``dynamic`` lists of
    :class:`ObstacleSet`; each set carries ``points`` (n_s x 2, resampled), ``boundary`` (the
    contour points before resampling), ``boundary_length`` [m], ``cluster``, ``track_id``
    (dynamic sets: the nearest track) and ``boundary_hash``. ``contours`` holds every
    cluster's closed boundary loops for display.
    """

    def __init__(self, config: SceneConfig | None = None, robot: RobotConfig | None = None):
        self.config = config if config is not None else SceneConfig()
        self.robot = robot if robot is not None else RobotConfig()
        self._extractor = _core.SceneExtractor(self.config.to_core(self.robot))

    @property
    def eps(self) -> float:
        """The DBSCAN radius in use [m]."""
        return self._extractor.config.eps

    def extract(self, grid: OccupancyGrid, robot_xy, tracks=None) -> Scene:
        """The scene around ``robot_xy`` (x, y) [m, world] with people ``tracks``."""
        xy = np.asarray(robot_xy, dtype=np.float64)
        if xy.shape != (2,) or not np.all(np.isfinite(xy)):
            raise ValueError(f"robot_xy must be two finite numbers (x, y) in metres, got {robot_xy!r}")
        return self._extractor.extract(grid.core, xy, as_tracks(tracks))
