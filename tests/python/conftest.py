import numpy as np
import pytest

import memnav


def planar_scan(sensor_xy, walls=(), discs=(), rays=1440, max_range=30.0):
    """Sensor-frame points of a planar scan of segments ((ax, ay), (bx, by)) and discs
    ((cx, cy), r), cast analytically (the Python twin of tests/cpp/planar_scan.hpp)."""
    o = np.asarray(sensor_xy, dtype=float)
    ang = -np.pi + (np.arange(rays) + 0.5) * 2 * np.pi / rays
    d = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    t = np.full(rays, np.inf)
    for a, b in walls:
        a, b = np.asarray(a, float), np.asarray(b, float)
        e = b - a
        denom = d[:, 0] * e[1] - d[:, 1] * e[0]
        w = a - o
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (w[0] * e[1] - w[1] * e[0]) / denom
            u = (w[0] * d[:, 1] - w[1] * d[:, 0]) / denom
        ok = (np.abs(denom) > 1e-12) & (tt > 0) & (u >= 0) & (u <= 1)
        t = np.where(ok, np.minimum(t, tt), t)
    for c, r in discs:
        w = o - np.asarray(c, float)
        b = d @ w
        disc = b * b - (w @ w - r * r)
        with np.errstate(invalid="ignore"):
            tt = -b - np.sqrt(disc)
        ok = (disc >= 0) & (tt > 0)
        t = np.where(ok, np.minimum(t, tt), t)
    keep = t <= max_range
    return np.stack([t[keep] * d[keep, 0], t[keep] * d[keep, 1], np.zeros(keep.sum())], axis=1)


@pytest.fixture
def room_walls():
    # Walls off the cell edges (multiples of 0.05 m), so each return's cell is unambiguous.
    a = 3.01
    return [((-a, -a), (-a, a)), ((a, -a), (a, a)), ((-a, a), (a, a)), ((-a, -a), (a, -a))]


@pytest.fixture
def scan():
    return planar_scan


def sensor_pose(x, y, z=0.5, yaw=0.0):
    return memnav.pose_matrix(x, y, z, yaw)
