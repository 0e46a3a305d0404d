"""The simulator: worlds (prisms with heights) and their scenarios, the C++ LiDAR and
cameras, walking people, and the closed-loop runner; and the kinematic closed loop of the
controller alone over given fields. ``RasterLidar`` is the small numpy caster over a 2-D
map, kept as a reference for tests and benchmarks."""

from .cameras import CameraFrame, CameraNoise, CameraRig
from .kinematic import KinematicEpisode, run_kinematic
from .methods import METHODS, method_config
from .people import Walker, walkers_for
from .raster_lidar import RasterLidar
from .runner import Episode, run_episode
from .world import SimWorld

__all__ = ["SimWorld", "run_episode", "Episode", "METHODS", "method_config", "CameraRig", "CameraNoise", "CameraFrame",
           "Walker", "walkers_for", "RasterLidar", "KinematicEpisode", "run_kinematic"]
