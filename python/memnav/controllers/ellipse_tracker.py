"""The MPC-CBF baseline's obstacle tracker (reference [mpc_cbf_ellipse_lidar]): each
scan's ellipses are matched to the last scan's (Hungarian assignment on centre distance),
or to a track seen earlier nearby, and each track runs a Kalman filter over its ellipse
(centre with a constant velocity; semi-axes and heading as random walks). The filter
down-weights the centre of an ellipse whose shape keeps changing (a cluster that grows and
shrinks as the robot sees more or less of it). Its predictions over the MPC horizon grow
the semi-axes by the predicted uncertainty.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .ellipses import Ellipse

__all__ = ["EllipseTrack", "EllipseTracker", "EllipsePrediction"]

# Filter state: centre x, y [m], semi-axes a, b [m], heading theta [rad], centre velocity vx, vy [m/s].
_STATE, _MEASURED = 7, 5


def _linear_sum_assignment():
    try:
        from scipy.optimize import linear_sum_assignment
    except ImportError as e:
        raise ImportError("the mpc-cbf controller's ellipse tracker needs scipy: pip install 'memnav[baselines]'") \
            from e
    return linear_sum_assignment


@dataclass
class EllipseTrack:
    """One tracked ellipse: filter state ``x`` (x, y, a, b, theta, vx, vy) and covariance
    ``P`` as of ``stamp`` [s], the last measured ellipse, the recent measured semi-axes and
    the number of measurements."""

    id: int
    x: np.ndarray
    P: np.ndarray
    stamp: float
    last: Ellipse
    axes: deque
    measurements: int = 1

    @property
    def velocity(self) -> np.ndarray:
        """The centre's estimated velocity (vx, vy) [m/s]."""
        return self.x[5:7].copy()


@dataclass(frozen=True)
class EllipsePrediction:
    """A track's ellipse at each of K times: centres (K, 2) [m], semi-axes a, b (K,) [m]
    grown by the predicted uncertainty, and the heading theta [rad] of the estimate."""

    track_id: int
    centres: np.ndarray
    a: np.ndarray
    b: np.ndarray
    theta: float


@dataclass
class EllipseTracker:
    """``settings``: the ``mpc_cbf`` section (the ``kf_*``, ``match_distance`` and
    ``history_distance`` keys)."""

    settings: object
    tracks: dict = field(default_factory=dict)   # id -> EllipseTrack, every track ever started
    _last_ids: list = field(default_factory=list)  # the tracks measured at the last scan
    _next_id: int = 0

    def reset(self) -> None:
        self.tracks.clear()
        self._last_ids = []
        self._next_id = 0

    def update(self, ellipses: list, stamp: float) -> list:
        """Takes in one scan's ellipses, measured at ``stamp`` [s]; returns the tracks they
        were assigned to, in the same order."""
        ids = self._associate(ellipses)
        out = []
        for track_id, e in zip(ids, ellipses):
            if track_id in self.tracks:
                self._correct(self.tracks[track_id], e, stamp)
            else:
                self.tracks[track_id] = self._start(track_id, e, stamp)
            out.append(self.tracks[track_id])
        self._last_ids = ids
        return out

    def _associate(self, ellipses: list) -> list:
        """A track id per ellipse: the last scan's track it is assigned to (Hungarian, on
        centre distance) when within ``match_distance``, else the nearest earlier track
        within ``history_distance`` not taken this scan, else a new id."""
        s = self.settings
        ids: list = [None] * len(ellipses)
        if ellipses and self._last_ids:
            cost = np.array([[_distance(e, self.tracks[t].last) for t in self._last_ids] for e in ellipses])
            rows, cols = _linear_sum_assignment()(cost)
            for r, c in zip(rows, cols):
                if cost[r, c] < s.match_distance:
                    ids[r] = self._last_ids[c]
        for k, e in enumerate(ellipses):
            if ids[k] is None:
                taken = set(i for i in ids if i is not None)
                near = [(_distance(e, t.last), t.id) for t in self.tracks.values() if t.id not in taken]
                best = min(near, default=(np.inf, None))
                ids[k] = best[1] if best[0] < s.history_distance else self._new_id()
        return ids

    def _new_id(self) -> int:
        self._next_id += 1
        return self._next_id - 1

    def _start(self, track_id: int, e: Ellipse, stamp: float) -> EllipseTrack:
        s = self.settings
        x = np.array([e.cx, e.cy, e.a, e.b, e.theta, 0.0, 0.0])
        return EllipseTrack(track_id, x, s.kf_initial_var * np.eye(_STATE), stamp, e,
                            deque([(e.a, e.b)], maxlen=s.kf_shape_window))

    def _correct(self, track: EllipseTrack, e: Ellipse, stamp: float) -> None:
        """One Kalman step: predict to ``stamp``, then update with ``e``."""
        s = self.settings
        track.x, track.P = _predict(track.x, track.P, stamp - track.stamp, s)
        track.axes.append((e.a, e.b))
        z = np.array([e.cx, e.cy, e.a, e.b, _nearest_axis_angle(e.theta, track.x[4])])
        r = np.diag([s.kf_position_var, s.kf_position_var, s.kf_axes_var, s.kf_axes_var, s.kf_heading_var])
        r[:2, :2] *= _position_var_gain(track.axes, s)
        p_h = track.P[:, :_MEASURED]
        gain = np.linalg.solve(track.P[:_MEASURED, :_MEASURED] + r, p_h.T).T
        track.x = track.x + gain @ (z - track.x[:_MEASURED])
        track.P = track.P - gain @ p_h.T
        track.P = 0.5 * (track.P + track.P.T)
        track.stamp, track.last = stamp, e
        track.measurements += 1

    def predict(self, track: EllipseTrack, times) -> EllipsePrediction:
        """The track's ellipse at each of ``times`` [s] (not before its stamp): the filter's
        mean, with both semi-axes grown by ``kf_confidence`` x (the larger standard
        deviation of the centre coordinates + the larger one of the semi-axes)."""
        s = self.settings
        x, P, t = track.x, track.P, track.stamp
        centres, a, b = [], [], []
        for when in np.asarray(times, dtype=float):
            if when < t - 1e-9:
                raise ValueError(f"prediction time {when} s is before the track's stamp {t} s")
            x, P = _predict(x, P, max(when - t, 0.0), s)
            t = max(when, t)
            sd = np.sqrt(np.diag(P))
            grow = s.kf_confidence * (max(sd[0], sd[1]) + max(sd[2], sd[3]))
            centres.append(x[:2])
            a.append(x[2] + grow)
            b.append(x[3] + grow)
        return EllipsePrediction(track.id, np.asarray(centres), np.asarray(a), np.asarray(b), float(track.x[4]))


def _predict(x: np.ndarray, P: np.ndarray, dt: float, s) -> tuple:
    """The filter moved by ``dt`` [s]: the centre along its velocity, the process noise
    ``kf_process_var`` per ``kf_period``."""
    A = np.eye(_STATE)
    A[0, 5] = A[1, 6] = dt
    return A @ x, A @ P @ A.T + (dt / s.kf_period) * s.kf_process_var * np.eye(_STATE)


def _position_var_gain(axes: deque, s) -> float:
    """How much less the centre measurement is trusted when the shape is unsteady: the
    spread of the recent semi-axes, v = trace(cov)^1.3 (plus 0.0005 per missing sample
    below 3), clamped to [lo, lo x span] (kf_shape_var_lo, kf_shape_var_span) and mapped
    log-linearly to a gain in [1, kf_position_gain_max]."""
    samples = np.asarray(axes)
    spread = float(np.trace(np.cov(samples.T, bias=True))) if len(samples) > 1 else 0.0
    v = spread**1.3 + 0.0005 * max(3 - len(samples), 0)
    v = min(max(v, s.kf_shape_var_lo), s.kf_shape_var_lo * s.kf_shape_var_span)
    k = np.log10(v / s.kf_shape_var_lo) / np.log10(s.kf_shape_var_span)
    return float(s.kf_position_gain_max**k)


def _nearest_axis_angle(theta: float, reference: float) -> float:
    """``theta`` plus the multiple of pi that brings it nearest ``reference`` (an ellipse's
    axis has no direction)."""
    return float(theta + np.pi * np.round((reference - theta) / np.pi))


def _distance(e: Ellipse, f: Ellipse) -> float:
    return float(np.hypot(e.cx - f.cx, e.cy - f.cy))
