"""The grid's integrate() written again in numpy, from the paper's description and the
grid's overhang rule, with scikit-image's Bresenham (``skimage.draw.line``). It shares no
code with the C++ core and serves as its correctness check and its benchmark reference.
Needs the ``test`` extra."""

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
        """One scan: ``points_xyz`` (N, 3) in the sensor frame [m], ``sensor_pose`` the 4x4
        sensor-to-world transform."""
        cfg = self.config
        p = np.asarray(points_xyz, dtype=np.float64)
        p = p[np.isfinite(p).all(axis=1)]
        world = p @ sensor_pose[:3, :3].T + sensor_pose[:3, 3]
        origin = sensor_pose[:3, 3]
        d = world[:, :2] - origin[:2]
        r = np.hypot(d[:, 0], d[:, 1])
        n = cfg.num_beams
        beam = np.clip(((np.arctan2(d[:, 1], d[:, 0]) + np.pi) / (2 * np.pi / n)).astype(int), 0, n - 1)
        # A point at max_range along its ray, or beyond, is a ray that returned nothing.
        returned = np.linalg.norm(world - origin, axis=1) < cfg.max_range - 1e-3
        in_band = (world[:, 2] >= cfg.z_min) & (world[:, 2] <= cfg.z_max) & returned
        far = r >= cfg.min_range
        returns = in_band & far
        blocked = np.zeros(n, bool)
        blocked[beam[in_band & ~far]] = True
        seen = np.zeros(n, bool)
        seen[beam] = True
        nearest = _nearest_per_beam(beam[returns], r[returns], np.flatnonzero(returns))
        slab_hits = _slab_hits(cfg, world[returns], r[returns], beam[returns])
        proven = _clear_intervals(cfg, world[far, 2], r[far], beam[far], origin[2], seen)
        blinded = far.sum() < cfg.min_scan_points and ((~far).sum() > far.sum() or len(r) == 0)

        free, hit = [], []
        for b in range(n):
            i = nearest.get(b)
            if i is None and (blocked[b] or blinded):
                continue
            is_hit = i is not None
            if not is_hit and not proven[b]:
                continue
            reach = min(cfg.max_range, proven[b][-1][1]) if proven[b] else cfg.max_range
            cells, end = self._trace(b, i, is_hit, world, origin[:2], reach)
            centre = (cells + 0.5) * cfg.resolution - origin[:2]
            s = np.hypot(centre[:, 0], centre[:, 1])
            clear = np.zeros(len(cells), bool)
            for lo, hi in proven[b]:
                clear |= (s >= lo) & (s < hi)
            if is_hit:
                clear[-1] = False
                hit.append(end)
            free.append(cells[clear])
            hit.extend(slab_hits.get(b, []))
        self._apply(free, hit)

    def _trace(self, b, i, is_hit, world, origin, reach):
        """The cells from the sensor to beam ``b``'s end, in order, and its end cell."""
        from skimage.draw import line

        res = self.config.resolution
        if is_hit:
            end = world[i, :2]
        else:
            bearing = -np.pi + (b + 0.5) * 2 * np.pi / self.config.num_beams
            end = origin + reach * np.array([np.cos(bearing), np.sin(bearing)])
        sx, sy = np.floor(origin / res).astype(int)
        ex, ey = np.floor(end / res).astype(int)
        rr, cc = line(sy, sx, ey, ex)
        return np.stack([cc, rr], axis=1), (ex, ey)

    def _apply(self, free: list, hit: list) -> None:
        cfg = self.config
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


def _nearest_per_beam(beam: np.ndarray, r: np.ndarray, index: np.ndarray) -> dict:
    """Beam -> index (into the scan) of its nearest return."""
    order = np.lexsort((r, beam))
    first = order[np.r_[True, beam[order][1:] != beam[order][:-1]]] if len(order) else order
    return {int(beam[k]): int(index[k]) for k in first}


def _slab_hits(cfg: GridConfig, world: np.ndarray, r: np.ndarray, beam: np.ndarray) -> dict:
    """Beam -> the cells of its nearest return in each height slab (the column rule; none
    under the planar rule)."""
    if cfg.z_slabs == 1:
        return {}
    slab = np.minimum(cfg.z_slabs - 1, ((world[:, 2] - cfg.z_min) * cfg.z_slabs / (cfg.z_max - cfg.z_min)).astype(int))
    out: dict = {}
    for k in _nearest_per_beam(beam * cfg.z_slabs + slab, r, np.arange(len(r))).values():
        out.setdefault(int(beam[k]), []).append(tuple(np.floor(world[k, :2] / cfg.resolution).astype(int)))
    return out


def _clear_intervals(cfg: GridConfig, z: np.ndarray, r: np.ndarray, beam: np.ndarray, sensor_z: float,
                     seen: np.ndarray) -> list:
    """Per beam, the planar ranges [(lo, hi), ...] [m] where its rays crossed every height
    slab that some ray of the scan crossed; [(0, inf)] under the planar rule and for beams
    no point fell into, [] where a slab was never crossed."""
    n, slabs = cfg.num_beams, cfg.z_slabs
    if slabs == 1:
        return [[(0.0, np.inf)]] * n
    height = (cfg.z_max - cfg.z_min) / slabs
    dz = z - sensor_z
    level = np.abs(dz) < 1e-6
    slab_of_sensor = np.floor((sensor_z - cfg.z_min) / height)
    spans = []  # per slab: (beam, lo, hi) of every ray that crossed it
    for k in range(slabs):
        bottom = cfg.z_min + k * height
        with np.errstate(divide="ignore", invalid="ignore"):
            a, b = (bottom - sensor_z) * r / dz, (bottom + height - sensor_z) * r / dz
        lo = np.where(level, 0.0, np.maximum(0.0, np.minimum(a, b)))
        hi = np.where(level, r, np.minimum(r, np.maximum(a, b)))
        crossed = np.where(level, slab_of_sensor == k, lo < hi)
        spans.append((beam[crossed], lo[crossed], hi[crossed]))
    observable = [k for k in range(slabs) if len(spans[k][0])]
    out = []
    for b in range(n):
        if not seen[b]:
            out.append([(0.0, np.inf)])
            continue
        result = [(0.0, np.inf)]
        for k in observable:
            mine = spans[k][0] == b
            result = _intersection(result, _union(spans[k][1][mine], spans[k][2][mine]))
        out.append(result)
    return out


def _union(lo: np.ndarray, hi: np.ndarray) -> list:
    merged: list = []
    for a, b in sorted(zip(lo, hi)):
        if merged and a <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(merged[-1][1], b))
        else:
            merged.append((a, b))
    return merged


def _intersection(x: list, y: list) -> list:
    out, i, j = [], 0, 0
    while i < len(x) and j < len(y):
        lo, hi = max(x[i][0], y[j][0]), min(x[i][1], y[j][1])
        if lo < hi:
            out.append((lo, hi))
        if x[i][1] < y[j][1]:
            i += 1
        else:
            j += 1
    return out
