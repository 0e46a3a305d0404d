"""The grid's integrate() written again in numpy, from the paper's description, with
scikit-image's Bresenham (``skimage.draw.line``). It shares no code with the C++ core and
serves as its correctness check and its benchmark reference. Needs the ``test`` extra."""

from __future__ import annotations

import numpy as np

from ..config import GridConfig


class NumpyGrid:
    """A dense log-odds grid of fixed bounds: ``cells[y - y0, x - x0]``."""

    def __init__(self, config: GridConfig, x0: int, y0: int, width: int, height: int):
        self.config = config
        self.x0, self.y0 = x0, y0
        self.cells = np.full((height, width), config.l_init, dtype=np.float64)

    def integrate(self, points_xyz: np.ndarray, sensor_pose: np.ndarray) -> None:
        from skimage.draw import line

        cfg = self.config
        p = np.asarray(points_xyz, dtype=np.float64)
        p = p[np.isfinite(p).all(axis=1)]
        world = p @ sensor_pose[:3, :3].T + sensor_pose[:3, 3]
        world = world[(world[:, 2] >= cfg.z_min) & (world[:, 2] <= cfg.z_max)]
        origin = sensor_pose[:2, 3]
        d = world[:, :2] - origin
        r = np.hypot(d[:, 0], d[:, 1])
        keep = r >= cfg.min_range
        world, d, r = world[keep], d[keep], r[keep]
        n = cfg.num_beams
        beam = np.clip(((np.arctan2(d[:, 1], d[:, 0]) + np.pi) / (2 * np.pi / n)).astype(int), 0, n - 1)
        order = np.lexsort((r, beam))
        first = order[np.r_[True, beam[order][1:] != beam[order][:-1]]] if len(order) else order
        nearest = {int(beam[i]): i for i in first}

        res = cfg.resolution
        sx, sy = np.floor(origin / res).astype(int)
        free, hit = [], []
        for b in range(n):
            i = nearest.get(b)
            if i is not None and r[i] <= cfg.max_range:
                end = world[i, :2]
                is_hit = True
            else:
                if i is not None:
                    bearing = np.arctan2(d[i, 1], d[i, 0])
                else:
                    bearing = -np.pi + (b + 0.5) * 2 * np.pi / n
                end = origin + cfg.max_range * np.array([np.cos(bearing), np.sin(bearing)])
                is_hit = False
            ex, ey = np.floor(end / res).astype(int)
            rr, cc = line(sy, sx, ey, ex)
            if is_hit:
                free.append(np.stack([cc[:-1], rr[:-1]], axis=1))
                hit.append((ex, ey))
            else:
                free.append(np.stack([cc, rr], axis=1))
        hit_cells = np.unique(np.asarray(hit, dtype=int).reshape(-1, 2), axis=0)
        free_cells = np.unique(np.concatenate(free), axis=0) if free else np.zeros((0, 2), int)
        if len(hit_cells):
            # A return wins over a pass-through in the same scan.
            def key(c):
                return c[:, 0].astype(np.int64) * (1 << 32) + c[:, 1]
            free_cells = free_cells[~np.isin(key(free_cells), key(hit_cells))]
        for cells, delta in ((free_cells, cfg.l_free), (hit_cells, cfg.l_occ)):
            iy, ix = cells[:, 1] - self.y0, cells[:, 0] - self.x0
            self.cells[iy, ix] = np.clip(self.cells[iy, ix] + delta, cfg.l_min, cfg.l_max)
