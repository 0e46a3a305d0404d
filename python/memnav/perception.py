"""The navigator's own people perception: the C++ LiDAR branch, camera cross-checks and
tracker (``_core.PeoplePerception``), fed with the latest camera masks.

The masks of one set of images are kept with the time and the LiDAR pose they were taken
at. A scan uses them while they are recent (``perception.image_timeout``) and runs on the
LiDAR alone otherwise, switching back by itself when images arrive again. The robot may
have moved since the images: the scan is projected into the cameras where they were, not
where they are now, when the images' LiDAR pose is known.
"""

from __future__ import annotations

import logging

import numpy as np

from . import _core
from .config import PerceptionConfig
from .geometry import as_pose_matrix

__all__ = ["PeoplePerception"]

_log = logging.getLogger(__name__)

# A scan stamped exactly image_timeout after the images still uses them, despite the
# rounding of the stamps' difference [s].
_STAMP_TOLERANCE = 1e-9


class PeoplePerception:
    """People from LiDAR scans and camera masks, in ``config.mode`` "fusion" or "lidar".

    ``set_masks`` keeps one set of masks; ``update`` runs one scan and returns the tracks
    (``memnav.Track``, world frame); ``mode`` says which perception the last scan ran.
    ``core`` is the ``_core.PeoplePerception`` (its ``cross_check``, ``tracker`` and
    ``timing`` describe the last scan).
    """

    def __init__(self, config: PerceptionConfig):
        if config.mode not in ("fusion", "lidar"):
            raise ValueError(f"PeoplePerception runs in perception.mode fusion or lidar, not '{config.mode}'")
        self.config = config
        self.core = _core.PeoplePerception(*config.to_core())
        self._masks: list = []        # _core.InstanceMask, of the images at _images_stamp
        self._cameras: list = []      # _core.PinholeCamera of those images, in the LiDAR frame then
        self._images_stamp = -np.inf  # [s]
        self._images_pose: np.ndarray | None = None  # LiDAR -> world 4 x 4 when the images were taken
        self._mode = config.mode

    @property
    def mode(self) -> str:
        """The perception the last scan ran: "fusion", or "lidar" (configured, or the
        fallback while images are missing); the configured mode before the first scan."""
        return self._mode

    def check_images_stamp(self, stamp: float) -> None:
        """Raises ValueError for images stamped before the last ones [s] (the navigator asks
        before it segments them)."""
        if float(stamp) < self._images_stamp:
            raise ValueError(f"image stamp {stamp} s is older than the last one, {self._images_stamp} s")

    def set_masks(self, masks, cameras, stamp: float, sensor_pose=None) -> None:
        """Keeps the masks (``memnav.vision.Mask``) of images taken at ``stamp`` [s] by
        ``cameras`` (``_core.PinholeCamera``, posed in the LiDAR frame) for the next scans.
        ``sensor_pose``: the LiDAR's 4 x 4 pose in the world when the images were taken, or
        None to project later scans into the cameras where they are at the scan."""
        self.check_images_stamp(stamp)
        self._masks = [m.to_core() for m in masks]
        self._cameras = list(cameras)
        self._images_stamp = float(stamp)
        self._images_pose = as_pose_matrix(sensor_pose) if sensor_pose is not None else None

    def update(self, points: np.ndarray, sensor_pose: np.ndarray, stamp: float, lags: np.ndarray | None = None) -> list:
        """Runs one scan ((N, 3) in the LiDAR frame [m], ``sensor_pose`` LiDAR -> world
        4 x 4) taken at ``stamp`` [s], with the masks when they are recent; returns the
        tracks. ``lags``: per point, how long before ``stamp`` it was taken [s], for a
        de-skewed sweep (``memnav.sweep.point_lags``); None for a scan taken at one instant."""
        use_images = self._images_usable(stamp)
        self._note_mode("fusion" if use_images else "lidar", stamp)
        cameras = self._cameras_for_scan(sensor_pose) if use_images else []
        return self.core.update(points, sensor_pose, cameras, self._masks if use_images else [], stamp,
                                np.empty(0) if lags is None else lags)

    def _images_usable(self, stamp: float) -> bool:
        fresh = stamp - self._images_stamp <= self.config.image_timeout + _STAMP_TOLERANCE
        return self.config.mode == "fusion" and fresh and bool(self._cameras)

    def _note_mode(self, used: str, stamp: float) -> None:
        """Records the perception this scan runs, logging a fusion robot's switch to the
        LiDAR alone and back."""
        if used != self._mode and self.config.mode == "fusion":
            if used == "lidar":
                _log.warning("no images for %.2f s: people perception falls back to the LiDAR alone",
                             stamp - self._images_stamp if np.isfinite(self._images_stamp) else float("inf"))
            else:
                _log.info("images again: people perception back to fusion")
        self._mode = used

    def _cameras_for_scan(self, scan_pose: np.ndarray) -> list:
        """The cameras as seen from the LiDAR at ``scan_pose``: moved by the LiDAR's motion
        since the images, when their pose is known."""
        if self._images_pose is None:
            return self._cameras
        motion = np.linalg.inv(scan_pose) @ self._images_pose  # the LiDAR then, in the LiDAR now
        return [_core.PinholeCamera(c.K, c.width, c.height, motion @ c.camera_to_sensor) for c in self._cameras]
