"""How well the people perception did against the simulator's ground truth, scan by scan:
precision, recall and position / velocity RMSE of the published tracks.

At each scan the tracks are matched one-to-one to the true people (optimal assignment on
distance, pairs farther than ``match_radius`` not allowed). A matched track is a true
positive, an unmatched one a false positive; a person the LiDAR saw (``visible``) and no
track matched is a false negative. A track kept on a person hidden behind another is
therefore not a false positive, and a hidden person nobody tracks is not a miss.
"""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = ["DetectionScore", "pooled"]


class DetectionScore:
    """Accumulates scans; ``summary()`` gives the totals. ``match_radius`` [m]."""

    def __init__(self, match_radius: float = 0.5):
        self.match_radius = float(match_radius)
        self.tp = self.fp = self.fn = self.visible = self.scans = 0
        self._sq_pos: list = []
        self._sq_vel: list = []

    def add(self, truth_xy, truth_v, visible, tracks) -> None:
        """One scan: true centres (P, 2) [m] and velocities (P, 2) [m/s], which people the
        LiDAR saw (P,) bool, and the published tracks (``memnav.Track``)."""
        truth_xy = np.asarray(truth_xy, dtype=float).reshape(-1, 2)
        truth_v = np.asarray(truth_v, dtype=float).reshape(-1, 2)
        visible = np.asarray(visible, dtype=bool).reshape(-1)
        self.scans += 1
        self.visible += int(visible.sum())
        matched_people = np.zeros(len(truth_xy), dtype=bool)
        if tracks and len(truth_xy):
            pos = np.array([t.position for t in tracks])
            dist = np.linalg.norm(pos[:, None, :] - truth_xy[None, :, :], axis=2)
            forbidden = 1e9
            cost = np.where(dist <= self.match_radius, dist, forbidden)
            for i, j in enumerate(_core.optimal_assignment(cost, forbidden)):
                if j < 0:
                    self.fp += 1
                    continue
                self.tp += 1
                matched_people[j] = True
                self._sq_pos.append(dist[i, j] ** 2)
                self._sq_vel.append(float(np.sum((tracks[i].velocity - truth_v[j]) ** 2)))
        else:
            self.fp += len(tracks)
        self.fn += int(np.sum(visible & ~matched_people))

    def summary(self) -> dict:
        def ratio(a, b):
            return a / b if b else None

        return {"precision": ratio(self.tp, self.tp + self.fp), "recall": ratio(self.visible - self.fn, self.visible),
                "position_rmse": float(np.sqrt(np.mean(self._sq_pos))) if self._sq_pos else None,
                "velocity_rmse": float(np.sqrt(np.mean(self._sq_vel))) if self._sq_vel else None,
                "true_positives": self.tp, "false_positives": self.fp, "missed": self.fn,
                "visible": self.visible, "scans": self.scans}


def pooled(summaries: list) -> dict:
    """Several runs' ``DetectionScore.summary()`` as one: the counts summed, precision and
    recall of the sums, the RMSEs over all the true positives (None where undefined)."""
    tp = sum(d["true_positives"] for d in summaries)
    fp = sum(d["false_positives"] for d in summaries)
    visible = sum(d["visible"] for d in summaries)
    missed = sum(d["missed"] for d in summaries)

    def rmse(key):
        vals = [(d[key], d["true_positives"]) for d in summaries if d[key] is not None]
        n = sum(k for _, k in vals)
        return float(np.sqrt(sum(v * v * k for v, k in vals) / n)) if n else None

    return {"precision": tp / (tp + fp) if tp + fp else None, "recall": (visible - missed) / visible if visible else None,
            "position_rmse": rmse("position_rmse"), "velocity_rmse": rmse("velocity_rmse"),
            "true_positives": tp, "false_positives": fp, "missed": missed, "visible": visible}
