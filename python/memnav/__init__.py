"""memnav: memory-aware multi-sensor navigation (LiDAR + RGB perception, persistent
occupancy memory, GPDF distance fields, stage-adaptive MCBF-QP control).

Units are SI (m, s, rad); frames follow REP-103 with the world frame at the robot's start.
"""

from importlib.metadata import PackageNotFoundError, version

from . import _core
from .config import (ConfigError, ControlConfig, FieldsConfig, GridConfig, MemnavConfig, PerceptionConfig,
                     RobotConfig, SceneConfig)
from .control import Controller
from .field import CircleField, FieldKind, FieldSet, Gpdf
from .geometry import Track, pose_matrix
from .mapping import GridArray, OccupancyGrid
from .navigator import NavCommand, Navigator
from .perception import PeoplePerception
from .scene import SceneExtractor
from .sweep import Sweep

PinholeCamera = _core.PinholeCamera  # K 3 x 3 [px], width, height [px], camera -> LiDAR 4 x 4

try:
    __version__ = version("memnav")
except PackageNotFoundError:  # running from a source tree without an install
    __version__ = "0.0.0"

__all__ = [
    "ConfigError", "ControlConfig", "FieldsConfig", "GridConfig", "MemnavConfig", "PerceptionConfig", "RobotConfig",
    "SceneConfig", "PinholeCamera",
    "Controller", "CircleField", "FieldKind", "FieldSet", "Gpdf",
    "Track", "pose_matrix", "GridArray", "OccupancyGrid", "Navigator", "NavCommand", "PeoplePerception",
    "SceneExtractor", "Sweep", "_core",
]
