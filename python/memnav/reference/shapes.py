"""Standard obstacle outlines with exact Euclidean distances, for measuring GPDF bias."""

from __future__ import annotations

import numpy as np

__all__ = ["SHAPES", "boundary_points", "true_distance"]

# Each shape is a list of closed or open polylines [m].
SHAPES: dict[str, list[np.ndarray]] = {
    "wall 3.2 m": [np.array([[-1.6, 0.0], [1.6, 0.0]])],
    "two parallel walls 3.2 m, 1 m apart": [np.array([[-1.6, -0.5], [1.6, -0.5]]), np.array([[-1.6, 0.5], [1.6, 0.5]])],
    "L 2 x 2 m": [np.array([[2.0, 0.0], [0.0, 0.0], [0.0, 2.0]])],
    "box 1 x 1 m": [np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5]])],
    "circle r 0.5 m": [np.stack([0.5 * np.cos(a), 0.5 * np.sin(a)], 1) for a in [np.linspace(0, 2 * np.pi, 721)]],
}


def _segments(shape):
    return [(line[i], line[i + 1]) for line in shape for i in range(len(line) - 1)]


def boundary_points(shape, n: int) -> np.ndarray:
    """About n points evenly spaced by arc length along the polylines, ends included (as a
    contour reaches an obstacle's ends); n is shared out by polyline length."""
    lengths = [np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)) for line in shape]
    total = sum(lengths)
    out = []
    for line, length in zip(shape, lengths):
        closed = np.allclose(line[0], line[-1])
        k = max(2, int(round(n * length / total)))
        seg = np.linalg.norm(np.diff(line, axis=0), axis=1)
        edges = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.linspace(0.0, length, k, endpoint=not closed)
        idx = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, len(seg) - 1)
        t = (s - edges[idx]) / seg[idx]
        out.append(line[idx] + (line[idx + 1] - line[idx]) * t[:, None])
    return np.concatenate(out)


def true_distance(shape, queries: np.ndarray) -> np.ndarray:
    """Exact distance [m] from each query to the polylines."""
    q = np.atleast_2d(queries)
    best = np.full(len(q), np.inf)
    for a, b in _segments(shape):
        ab = b - a
        t = np.clip(((q - a) @ ab) / (ab @ ab), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(q - (a + t[:, None] * ab), axis=1))
    return best
