"""Ellipses around the obstacles of one scan, as the MPC-CBF baseline sees them
(reference [mpc_cbf_ellipse_lidar]): the scan's returns become a square local grid around
the robot, DBSCAN clusters its occupied cells, and each cluster small enough to be an
object (not a wall) gets its minimum-area enclosing ellipse.

The fit is Khachiyan's minimum-volume enclosing ellipsoid algorithm with the
Todd-Yildirim away steps, run on the convex hull of the cluster's cell centres (the hull
has the same enclosing ellipses as the cluster, and far fewer points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core

__all__ = ["Ellipse", "min_area_ellipse", "convex_hull", "scan_ellipses"]


@dataclass(frozen=True)
class Ellipse:
    """An ellipse in the world frame: centre (``cx``, ``cy``) [m], semi-axes
    ``a >= b > 0`` [m], ``theta`` [rad] the direction of the ``a`` axis in (-pi/2, pi/2]."""

    cx: float
    cy: float
    a: float
    b: float
    theta: float

    def shape_matrix(self) -> np.ndarray:
        """The 2 x 2 matrix M with the ellipse {p : (p - c)^T M (p - c) <= 1} [1/m^2]."""
        rot = _rotation(self.theta)
        return rot @ np.diag([1.0 / self.a**2, 1.0 / self.b**2]) @ rot.T

    def level(self, points) -> np.ndarray:
        """(p - c)^T M (p - c) of each of the (K, 2) ``points`` [m]: <= 1 inside."""
        d = np.atleast_2d(np.asarray(points, dtype=float)) - (self.cx, self.cy)
        return np.einsum("ki,ij,kj->k", d, self.shape_matrix(), d)

    @property
    def area(self) -> float:
        """[m^2]"""
        return float(np.pi * self.a * self.b)


def _rotation(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def convex_hull(points) -> np.ndarray:
    """The vertices of the convex hull of (K, 2) ``points``, counter-clockwise, without
    collinear points (Andrew's monotone chain); fewer than 3 vertices when the points are
    collinear."""
    pts = np.unique(np.asarray(points, dtype=float), axis=0)  # sorted by x, then y
    if len(pts) < 3:
        return pts

    def chain(ordered):
        out: list = []
        for x, y in ordered:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (y - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (x - out[-2][0])) <= 0.0:
                out.pop()
            out.append((x, y))
        return out[:-1]

    ordered = pts.tolist()
    return np.array(chain(ordered) + chain(ordered[::-1]))


def min_area_ellipse(points, tolerance: float = 1e-3, min_semi_axis: float = 0.1,
                     max_iterations: int = 10000) -> Ellipse:
    """The minimum-area ellipse enclosing (K, 2) ``points`` [m].

    Khachiyan's algorithm (with away steps) stops when no point lies further out than
    ``(1 + tolerance)`` of the lifted ellipsoid's bound; the ellipse is then scaled so that
    every point is inside it, so its area is within about ``tolerance`` of the minimum.
    Collinear points (a straight run of cells) have no enclosing ellipse of positive area:
    they get the segment's ellipse, semi-minor axis ``min_semi_axis`` and semi-major axis
    half the segment, at least ``2 * min_semi_axis`` (the baseline's fallback, with its
    grid resolution as ``min_semi_axis``). Raises ValueError for no points or bad numbers."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) == 0 or not np.all(np.isfinite(pts)):
        raise ValueError(f"points must be a non-empty (K, 2) array of finite metres, got shape {pts.shape}")
    if not tolerance > 0.0 or not min_semi_axis > 0.0:
        raise ValueError(f"tolerance ({tolerance}) and min_semi_axis ({min_semi_axis}) must be positive")
    hull = convex_hull(pts)
    if len(hull) < 3 or _polygon_area(hull) <= 1e-9 * np.ptp(hull, axis=0).max() ** 2:  # collinear
        return _segment_ellipse(pts, min_semi_axis)
    centre, shape = _khachiyan(hull, tolerance, max_iterations)
    d = hull - centre
    shape = shape / np.max(np.einsum("ki,ij,kj->k", d, shape, d))  # every point inside
    return _ellipse_of(centre, shape)


def _polygon_area(vertices: np.ndarray) -> float:
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _khachiyan(hull: np.ndarray, tolerance: float, max_iterations: int) -> tuple:
    """Centre and shape matrix of the (near) minimum-area ellipse around ``hull``: the
    weights u on the points solve the dual of the minimum-volume problem of the points
    lifted to (x, y, 1); the Todd-Yildirim away step moves weight off points that are
    well inside (Todd and Yildirim 2007)."""
    n, dim = len(hull), 2
    lifted = np.hstack([hull, np.ones((n, 1))]).T  # 3 x n
    u = _extreme_point_weights(hull)
    for _ in range(max_iterations):
        g = np.einsum("ik,ij,jk->k", lifted, np.linalg.inv((lifted * u) @ lifted.T), lifted)
        far = int(np.argmax(g))
        near = int(np.argmin(np.where(u > 0.0, g, np.inf)))
        up, down = g[far] / (dim + 1) - 1.0, 1.0 - g[near] / (dim + 1)
        if up <= tolerance and down <= tolerance:
            break
        if up >= down:
            step = (g[far] - dim - 1) / ((dim + 1) * (g[far] - 1.0))
            u *= 1.0 - step
            u[far] += step
        else:  # away step, no further than emptying the point's weight
            drop = u[near] / (1.0 - u[near])
            step = min((dim + 1 - g[near]) / ((dim + 1) * (g[near] - 1.0)), drop)
            u *= 1.0 + step
            u[near] = 0.0 if step == drop else u[near] - step
    centre = hull.T @ u
    scatter = hull.T @ (u[:, None] * hull) - np.outer(centre, centre)
    return centre, np.linalg.inv(scatter) / dim


def _extreme_point_weights(hull: np.ndarray) -> np.ndarray:
    """The starting weights of Kumar and Yildirim: equal on the extreme points along the
    hull's longest radius and across it (far fewer iterations than uniform weights)."""
    d = hull - hull.mean(axis=0)
    along = d[np.argmax(np.einsum("ki,ki->k", d, d))]
    u = np.zeros(len(hull))
    for direction in (along, np.array([-along[1], along[0]])):
        p = hull @ direction
        u[np.argmax(p)] = u[np.argmin(p)] = 1.0
    return u / u.sum()


def _ellipse_of(centre: np.ndarray, shape: np.ndarray) -> Ellipse:
    eigval, eigvec = np.linalg.eigh(shape)  # ascending: the first is the major axis
    return Ellipse(float(centre[0]), float(centre[1]), float(1.0 / np.sqrt(eigval[0])),
                   float(1.0 / np.sqrt(eigval[1])), _axis_angle(eigvec[:, 0]))


def _segment_ellipse(points: np.ndarray, min_semi_axis: float) -> Ellipse:
    """The thin ellipse along collinear ``points``: between the two that are furthest apart."""
    q = points[np.argmax(np.linalg.norm(points - points[0], axis=1))]
    p = points[np.argmax(np.linalg.norm(points - q, axis=1))]
    half = 0.5 * float(np.linalg.norm(q - p))
    theta = _axis_angle(q - p) if half > 0.0 else 0.0
    centre = 0.5 * (p + q)
    return Ellipse(float(centre[0]), float(centre[1]), max(half, 2.0 * min_semi_axis), min_semi_axis, theta)


def _axis_angle(direction: np.ndarray) -> float:
    """The angle of an undirected axis, in (-pi/2, pi/2]."""
    theta = float(np.arctan2(direction[1], direction[0]))
    return theta - np.pi if theta > np.pi / 2 else theta + np.pi if theta <= -np.pi / 2 else theta


def scan_ellipses(obstacle_xy, centre_xy, settings) -> list:
    """The ellipses of one scan: the (M, 2) returns ``obstacle_xy`` [m, world] inside the
    square local grid (side ``settings.grid_size``, cells ``settings.grid_resolution``)
    centred on ``centre_xy``, clustered by DBSCAN over the occupied cells
    (``dbscan_eps`` [m], ``dbscan_min_points``); a cluster of more than
    ``max_cluster_cells`` cells, or wider than ``max_cluster_extent`` [m] along x or y,
    is left out (walls), and so is an ellipse with a semi-axis over ``max_semi_axis``."""
    res = settings.grid_resolution
    cells = int(round(settings.grid_size / res))
    origin = np.asarray(centre_xy, dtype=float) - 0.5 * cells * res
    labels = _cluster_cells(np.asarray(obstacle_xy, dtype=float), origin, cells, settings)
    out = []
    for k in range(int(labels.max()) + 1 if labels.size else 0):
        rows, cols = np.nonzero(labels == k)
        too_wide = max(np.ptp(rows), np.ptp(cols)) > settings.max_cluster_extent / res
        if len(rows) > settings.max_cluster_cells or too_wide:
            continue
        centres = origin + (np.column_stack([cols, rows]) + 0.5) * res
        e = min_area_ellipse(centres, settings.ellipse_tolerance, min_semi_axis=res)
        if e.a <= settings.max_semi_axis:
            out.append(e)
    return out


def _cluster_cells(xy: np.ndarray, origin: np.ndarray, cells: int, settings) -> np.ndarray:
    """The DBSCAN label image (rows y, columns x; -1 noise, -2 empty) of the returns in the grid."""
    idx = np.floor((xy - origin) / settings.grid_resolution).astype(np.int64) if len(xy) else np.zeros((0, 2), int)
    inside = np.all((idx >= 0) & (idx < cells), axis=1)
    mask = np.zeros((cells, cells), dtype=np.uint8)
    mask[idx[inside, 1], idx[inside, 0]] = 1
    labels, _, _ = _core.grid_dbscan(mask, settings.dbscan_eps / settings.grid_resolution,
                                     settings.dbscan_min_points)
    return labels
