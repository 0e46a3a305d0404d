"""Distance fields (paper Sec. II-B, III-D): GPDFs for obstacle boundaries, circles for
people, and the FieldSet of one perception cycle.

Queries take one point ``(2,)`` or a batch ``(m, 2)`` in the world frame [m] and return
the distance [m], its gradient (dimensionless, ``(2,)`` or ``(m, 2)``) and its Hessian
[1/m] (``(2, 2)`` or ``(m, 2, 2)``).
"""

from __future__ import annotations

import numpy as np

from . import _core
from .config import FieldsConfig
from .geometry import as_tracks

__all__ = ["Gpdf", "CircleField", "FieldSet", "FieldKind"]

FieldKind = _core.FieldKind


def _as_queries(q):
    a = np.asarray(q, dtype=np.float64)
    if a.shape == (2,):
        return a, True
    if a.ndim == 2 and a.shape[1] == 2:
        return np.ascontiguousarray(a), False
    raise ValueError(f"query points must have shape (2,) or (m, 2), got {a.shape}")


class _FieldQueries:
    """Single and batch queries over a C++ field held in ``self.core``."""

    core: _core.DistanceField

    def distance(self, q):
        """Distance [m] at one point (float) or a batch ((m,) array)."""
        a, single = _as_queries(q)
        return self.core.distance(a) if single else self.core.distance_gradient_batch(a)[0]

    def gradient(self, q):
        """Gradient of the distance, (2,) or (m, 2)."""
        a, single = _as_queries(q)
        return self.core.evaluate(a).gradient if single else self.core.distance_gradient_batch(a)[1]

    def hessian(self, q):
        """Hessian of the distance [1/m], (2, 2) or (m, 2, 2)."""
        a, single = _as_queries(q)
        return self.core.evaluate(a).hessian if single else self.core.evaluate_batch(a)[2]

    def normal(self, q):
        """Unit vector along the gradient, (2,) or (m, 2)."""
        a, single = _as_queries(q)
        if single:
            return self.core.normal(a)
        return np.array([self.core.normal(p) for p in a]).reshape(-1, 2)

    def clearance(self, q):
        """A lower bound on the Euclidean distance to the obstacle [m], at one point (float)
        or a batch ((m,) array): the distance itself for a circle; for a GPDF, from its
        nearest training point (the barriers' d with ``control.barrier_distance: clearance``)."""
        a, single = _as_queries(q)
        if single:
            return self.core.clearance(a).distance
        return np.array([self.core.clearance(p).distance for p in a])

    def evaluate(self, q):
        """(distance, gradient, Hessian) together, for one point or a batch."""
        a, single = _as_queries(q)
        if single:
            v = self.core.evaluate(a)
            return v.distance, v.gradient, v.hessian
        return self.core.evaluate_batch(a)


class Gpdf(_FieldQueries):
    """Gaussian process distance field of a boundary point set.

    Args:
        points: (n, 2) boundary points [m, world]; coincident points are removed.
        length_scale: kernel length scale L [m].
        noise: sigma_o^2 added to the kernel diagonal (kernel values are <= 1).
        offset: added to the distance [m].
        min_separation: points closer than this [m] count as coincident.
    """

    def __init__(self, points, length_scale: float = 0.2, noise: float = 1e-6, offset: float = 0.0,
                 min_separation: float = 1e-9):
        p = np.asarray(points, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 2:
            raise ValueError(f"points must have shape (n, 2), got {p.shape}")
        cfg = _core.GpdfConfig()
        cfg.length_scale, cfg.noise, cfg.offset, cfg.min_separation = length_scale, noise, offset, min_separation
        self.core = _core.Gpdf(np.ascontiguousarray(p), cfg)

    @property
    def points(self) -> np.ndarray:
        """Training points after coincident ones were removed [m]."""
        return self.core.points

    @property
    def weights(self) -> np.ndarray:
        """The solution w of (K + sigma_o^2 I) w = 1."""
        return self.core.weights

    @property
    def largest_gap(self) -> float:
        """The largest distance from a training point to its nearest neighbour [m]: the
        clearance assumes the boundary runs between neighbouring points."""
        return self.core.largest_gap

    @property
    def report(self) -> _core.GpdfFitReport:
        """points_in, points_used, attempts and the jitter the fit needed."""
        return self.core.report


class CircleField(_FieldQueries):
    """Distance |q - center| - radius to a disc [m]."""

    def __init__(self, center, radius: float):
        self.core = _core.CircleField(np.asarray(center, dtype=np.float64), float(radius))


class FieldSet:
    """The fields of one cycle: one GPDF per environment set and per large dynamic set,
    one circle per other track. Each entry has ``kind``, ``id``, ``velocity`` [m/s],
    ``field``, ``points`` or ``center``/``radius`` [m], and ``boundary_length`` [m]."""

    def __init__(self, core: _core.FieldSet):
        self.core = core

    @classmethod
    def from_scene(cls, scene: _core.Scene, tracks=None, config: FieldsConfig | None = None,
                   previous: "FieldSet | None" = None) -> "FieldSet":
        """Fields for ``scene``; GPDFs whose boundary did not change since ``previous``
        are reused rather than refitted."""
        cfg = (config or FieldsConfig()).to_core()
        return cls(_core.FieldSet.from_scene(scene, as_tracks(tracks), cfg, previous.core if previous else None))

    @property
    def entries(self):
        return self.core.entries

    @property
    def stats(self):
        """fitted, reused and circles counts of this cycle."""
        return self.core.stats

    def __len__(self) -> int:
        return len(self.core)
