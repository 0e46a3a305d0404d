"""Poses and tracks as memnav's C++ core wants them, built from what users have at hand.

Frames follow REP-103: x forward, y left, z up; the world frame is the robot's start pose
with z up. Angles in radians, lengths in metres.
"""

from __future__ import annotations

import numpy as np

from . import _core

Track = _core.Track

__all__ = ["Track", "pose_matrix", "as_pose_matrix", "as_tracks", "as_points_xyz", "sample_path"]


_EYE3 = np.eye(3)
_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def pose_matrix(x: float, y: float, z: float = 0.0, yaw: float = 0.0, pitch: float = 0.0,
                roll: float = 0.0) -> np.ndarray:
    """4x4 homogeneous transform from a child frame (e.g. the LiDAR) into the world.

    Translation in metres; rotation as intrinsic yaw-pitch-roll (Z, then Y, then X) in radians.
    """
    cy, sy = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cr, sr = np.cos(roll), np.sin(roll)
    m = np.eye(4)
    m[:3, :3] = np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])
    m[:3, 3] = (x, y, z)
    return m


def as_pose_matrix(pose, name: str = "sensor_pose") -> np.ndarray:
    """Checks a 4x4 rigid transform and returns it as float64."""
    m = np.asarray(pose, dtype=np.float64)
    if m.shape != (4, 4):
        raise ValueError(f"{name} must be a 4x4 homogeneous transform (see memnav.pose_matrix), got shape {m.shape}")
    if not np.all(np.isfinite(m)):
        raise ValueError(f"{name} contains NaN or Inf")
    r = m[:3, :3]
    # Plain max-abs checks: np.allclose costs more than the rest of a scan's set-up.
    if np.abs(r @ r.T - _EYE3).max() > 1e-6 or np.abs(m[3] - _LAST_ROW).max() > 1e-12:
        raise ValueError(f"{name} is not a rigid transform: the rotation block must be orthonormal, the last row 0 0 0 1")
    return m


def as_points_xyz(points, name: str = "points") -> np.ndarray:
    """An (N, 3) float64 C-contiguous view or copy of the points, in metres."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1 and p.size == 0:
        p = p.reshape(0, 3)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {p.shape}")
    return np.ascontiguousarray(p)


def as_tracks(tracks) -> list:
    """Tracks from None, a sequence of :class:`Track`, or an array.

    Array rows are ``(x, y, radius)`` or ``(x, y, vx, vy, radius)`` in m and m/s; ids are
    the row numbers.
    """
    if tracks is None:
        return []
    if not isinstance(tracks, np.ndarray):
        items = list(tracks)
        if all(isinstance(t, Track) for t in items):
            return [_checked(t) for t in items]
        try:
            tracks = np.asarray(items, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError("tracks must be memnav.Track objects or rows of numbers (x, y, r) / (x, y, vx, vy, r)") from None
    a = np.asarray(tracks, dtype=np.float64)
    if a.size == 0:
        return []
    if a.ndim != 2 or a.shape[1] not in (3, 5):
        raise ValueError(f"tracks as an array must have shape (K, 3) [x, y, r] or (K, 5) [x, y, vx, vy, r], got {a.shape}")
    vel = a[:, 2:4] if a.shape[1] == 5 else np.zeros((len(a), 2))
    return [_checked(Track(i, a[i, :2], vel[i], float(a[i, -1]))) for i in range(len(a))]


def _checked(track: Track) -> Track:
    """``track``, or ValueError naming the track and the part of it that is wrong."""
    for name, values in (("position", track.position), ("velocity", track.velocity), ("radius", [track.radius])):
        if not np.all(np.isfinite(values)):
            raise ValueError(f"track {track.id}: {name} must be finite, got {np.asarray(values).tolist()}")
    if track.radius < 0:
        raise ValueError(f"track {track.id}: radius must be >= 0, got {track.radius}")
    return track


def sample_path(waypoints: np.ndarray, step: float) -> np.ndarray:
    """Poses (x, y, yaw) every ``step`` metres along a polyline; yaw follows the segment."""
    poses = []
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        d = b - a
        length = float(np.hypot(*d))
        if length == 0:
            continue
        yaw = float(np.arctan2(d[1], d[0]))
        for s in np.arange(0.0, length, step):
            p = a + d * (s / length)
            poses.append((p[0], p[1], yaw))
    last = waypoints[-1]
    poses.append((last[0], last[1], poses[-1][2] if poses else 0.0))
    return np.asarray(poses)
