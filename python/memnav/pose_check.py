"""Whether a scan's sensor pose can be trusted enough to build the memory on.

A scan integrated at a wrong pose draws its walls where there are none, and the memory
keeps them. Two things make a pose untrusted:

- the caller says so (``Navigator.update_scan(..., pose_ok=False)``: the localisation
  lost track, its covariance is too large);
- it jumped: it moved farther from the last trusted scan's pose than the robot can drive
  in the time between them (the larger of ``robot.v_max`` and ``-robot.v_min``, and
  ``robot.omega_max``, times that time, plus ``control.pose_jump_distance`` and
  ``control.pose_jump_angle``).

A jump that holds, ``control.pose_settle_scans`` scans in a row that agree with each
other at the new place, is a new frame (the localisation corrected itself): it is
trusted from then on, and the memory built in the old frame has to start again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["PoseCheck", "PoseVerdict"]


@dataclass(frozen=True)
class PoseVerdict:
    """``trusted``: the scan may be integrated; ``reason``: why not (None when trusted);
    ``new_frame``: trusted as the first pose of a jump that held, so the memory of the old
    frame must go."""

    trusted: bool
    reason: str | None = None
    new_frame: bool = False


@dataclass
class _Pose:
    xy: np.ndarray  # [m]
    yaw: float      # [rad]
    stamp: float    # [s]


class PoseCheck:
    """Judges each scan's sensor pose against the last trusted one (module docstring)."""

    def __init__(self, config):
        self.config = config
        self._trusted: _Pose | None = None
        self._jumped: _Pose | None = None  # the last pose of a jump not yet settled
        self._jump_scans = 0               # scans in a row that agree with it

    def judge(self, pose: np.ndarray, stamp: float, pose_ok: bool = True) -> PoseVerdict:
        """The verdict on a scan at ``pose`` (4 x 4 sensor-to-world) and ``stamp`` [s]."""
        if not pose_ok:
            return PoseVerdict(False, "the caller flags the pose as bad (pose_ok=False)")
        here = _Pose(pose[:2, 3].copy(), math.atan2(pose[1, 0], pose[0, 0]), stamp)
        if self._trusted is None or self._reachable(self._trusted, here):
            self._trusted, self._jumped, self._jump_scans = here, None, 0
            return PoseVerdict(True)
        self._jump_scans = self._jump_scans + 1 if self._jumped is not None and self._reachable(self._jumped, here) \
            else 1
        self._jumped = here
        if self._jump_scans >= self.config.control.pose_settle_scans:
            self._trusted, self._jumped, self._jump_scans = here, None, 0
            return PoseVerdict(True, new_frame=True)
        moved = float(np.linalg.norm(here.xy - self._trusted.xy))
        turned = abs(_wrapped(here.yaw - self._trusted.yaw))
        return PoseVerdict(False, f"the pose jumped {moved:.2f} m and {math.degrees(turned):.0f} degrees in "
                                  f"{stamp - self._trusted.stamp:.2f} s since the last trusted scan")

    def _reachable(self, before: _Pose, after: _Pose) -> bool:
        """Whether the robot can have driven from ``before`` to ``after`` in the time between."""
        c, r = self.config.control, self.config.robot
        dt = max(after.stamp - before.stamp, 0.0)
        moved = float(np.linalg.norm(after.xy - before.xy))
        turned = abs(_wrapped(after.yaw - before.yaw))
        return (moved <= max(r.v_max, -r.v_min) * dt + c.pose_jump_distance
                and turned <= r.omega_max * dt + c.pose_jump_angle)


def _wrapped(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)
