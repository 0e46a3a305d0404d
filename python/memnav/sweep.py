"""A LiDAR sweep taken while the robot moves, and its de-skewing.

A spinning LiDAR takes one revolution over its whole period (0.1 s at 10 Hz), and a driver
delivers each return in the sensor frame of the instant it was taken. Turning at 2 rad/s
the sensor turns 11 degrees over one sweep, which bends a wall 5 m away by up to a metre.
``Navigator.update_scan(..., sweep=Sweep(...))`` moves every return into the sensor frame
of the scan's stamp (the sweep's end) first, with the sensor moving at a constant planar
twist from the sweep's start pose to its end pose (``_core.deskew``; the exact path of a
unicycle that holds its command over the sweep). Roll and pitch are taken to stay as they
are at the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _core
from .geometry import as_pose_matrix

__all__ = ["Sweep", "deskewed"]


@dataclass(frozen=True)
class Sweep:
    """When each return of a scan was taken and where the sensor was when the sweep began.

    ``point_stamps``: (N,) [s], one per point, on the clock of the scan's stamp;
    ``start_pose``: the 4 x 4 sensor-to-world transform at ``start_stamp`` [s], the
    sweep's start (the time of its first return, or earlier)."""

    point_stamps: np.ndarray
    start_pose: np.ndarray
    start_stamp: float


def deskewed(points: np.ndarray, sensor_pose: np.ndarray, stamp: float, sweep: Sweep) -> np.ndarray:
    """``points`` ((N, 3), each in the sensor frame at its own stamp) in the sensor frame of
    ``sensor_pose`` at ``stamp``. Raises ValueError for stamps outside the sweep or a
    count that does not match the points."""
    start = as_pose_matrix(sweep.start_pose, "sweep.start_pose")
    times = np.asarray(sweep.point_stamps, dtype=np.float64).reshape(-1)
    duration = float(stamp) - float(sweep.start_stamp)
    if times.shape[0] != points.shape[0]:
        raise ValueError(f"sweep.point_stamps has {times.shape[0]} stamps for {points.shape[0]} points")
    if not duration > 0.0:
        raise ValueError(f"sweep.start_stamp ({sweep.start_stamp}) must be before the scan's stamp ({stamp})")
    fraction = (times - float(sweep.start_stamp)) / duration
    if fraction.size and not (np.isfinite(fraction).all() and fraction.min() >= -1e-9 and fraction.max() <= 1 + 1e-9):
        raise ValueError(f"sweep.point_stamps must lie between sweep.start_stamp ({sweep.start_stamp}) and the "
                         f"scan's stamp ({stamp}); they span {times.min()} to {times.max()}")
    relative = np.linalg.inv(sensor_pose) @ start
    start_in_end = _core.Pose2(relative[:2, 3].copy(), math.atan2(relative[1, 0], relative[0, 0]))
    return _core.deskew(points, np.clip(fraction, 0.0, 1.0), start_in_end)


def point_lags(stamp: float, sweep: Sweep) -> np.ndarray:
    """How long before ``stamp`` [s] each return of ``sweep`` was taken (N,) [s], at least
    0; the people perception fits a person across the sweep's seam by it. Call it after
    ``deskewed``, which checks the stamps."""
    return np.maximum(float(stamp) - np.asarray(sweep.point_stamps, dtype=np.float64).reshape(-1), 0.0)
