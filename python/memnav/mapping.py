"""The persistent occupancy grid (paper Sec. III-C), over numpy arrays.

Cells are squares of ``config.resolution`` metres; cell ``(i, j)`` covers
``[i*res, (i+1)*res) x [j*res, (j+1)*res)`` in the world frame. The grid has no bounds:
it allocates tiles of 64 x 64 cells as scans reach new ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from .config import GridConfig
from .geometry import as_points_xyz, as_pose_matrix, as_tracks

__all__ = ["OccupancyGrid", "GridArray"]


@dataclass(frozen=True)
class GridArray:
    """A dense copy of part of the grid.

    ``logodds[r, c]`` is the cell ``(x_min + c, y_min + r)``: row 0 is the lowest y, as in
    the world frame (flip it for an image). ``known`` is False where the tile was never
    allocated. ``origin`` is the world position [m] of the lower-left corner of cell
    ``(x_min, y_min)``.
    """

    logodds: np.ndarray
    known: np.ndarray
    x_min: int
    y_min: int
    resolution: float

    @property
    def origin(self) -> tuple[float, float]:
        return (self.x_min * self.resolution, self.y_min * self.resolution)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) in metres, for matplotlib's imshow."""
        h, w = self.logodds.shape
        x0, y0 = self.origin
        return (x0, x0 + w * self.resolution, y0, y0 + h * self.resolution)


class OccupancyGrid:
    """Binary Bayes log-odds occupancy grid with ray tracing and the vacate reset.

    >>> grid = OccupancyGrid()
    >>> stats = grid.integrate(points_xyz, pose_matrix(x, y, 0.5, yaw), tracks)
    """

    def __init__(self, config: GridConfig | None = None):
        self.config = config if config is not None else GridConfig()
        self._grid = _core.OccupancyGrid(self.config.to_core())

    @property
    def core(self) -> _core.OccupancyGrid:
        """The C++ grid, for other parts of the core (e.g. the scene extractor)."""
        return self._grid

    @property
    def resolution(self) -> float:
        """Cell side [m]."""
        return self.config.resolution

    def integrate(self, points_xyz, sensor_pose, tracks=None, empty_beams_clear: bool = True) -> _core.IntegrateStats:
        """Integrates one LiDAR scan.

        Args:
            points_xyz: (N, 3) points in the sensor frame [m]. NaN/Inf rows are dropped and
                counted; an empty array is fine.
            sensor_pose: 4x4 transform sensor -> world (see :func:`memnav.pose_matrix`).
            tracks: people at the scan time: ``Track`` objects or an array of rows
                ``(x, y, r)`` / ``(x, y, vx, vy, r)`` in the world frame [m, m/s]. Cells inside
                last call's discs and outside all of these are reset to ``l_min``.
            empty_beams_clear: a beam without a return clears up to ``max_range``; False:
                only where some point, at any height, fell into it. A de-skewed sweep taken
                while the robot turned against the spin leaves a sector no ray covered.

        Returns:
            Counts of dropped points, beams and updated cells.
        """
        points = as_points_xyz(points_xyz, "points_xyz")
        pose = as_pose_matrix(sensor_pose)
        return self._grid.integrate(points, pose, as_tracks(tracks), empty_beams_clear)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """Index of the cell containing the world point (x, y) [m]."""
        c = self._grid.cell_of(np.array([x, y], dtype=np.float64))
        return int(c[0]), int(c[1])

    def logodds(self, x: float, y: float) -> float:
        """Log-odds of the cell containing (x, y) [m]; ``l_init`` where never observed."""
        return self._grid.logodds(*self.cell_of(x, y))

    def occupied(self, x: float, y: float) -> bool:
        """Whether the cell containing (x, y) [m] is occupied (log-odds > ``l_thr``)."""
        return self._grid.occupied(*self.cell_of(x, y))

    def bounds(self) -> _core.CellBox:
        """The cells covered by allocated tiles (empty for a new grid)."""
        return self._grid.allocated_bounds()

    def to_array(self, box: _core.CellBox | None = None) -> GridArray:
        """Dense copy of ``box`` (default: everything allocated)."""
        box = box if box is not None else self.bounds()
        if box.empty:
            return GridArray(np.zeros((0, 0), np.float32), np.zeros((0, 0), bool), 0, 0, self.resolution)
        values = self._grid.read_region(box, np.nan)
        known = ~np.isnan(values)
        values[~known] = self.config.l_init
        return GridArray(values, known, box.x_min, box.y_min, self.resolution)

    def write_array(self, logodds: np.ndarray, x_min: int, y_min: int) -> None:
        """Writes log-odds with row 0 at cell row ``y_min``; NaN entries are left alone."""
        a = np.asarray(logodds, dtype=np.float32)
        if a.ndim != 2:
            raise ValueError(f"logodds must be 2-D, got shape {a.shape}")
        if a.size:
            box = _core.CellBox(x_min, y_min, x_min + a.shape[1] - 1, y_min + a.shape[0] - 1)
            self._grid.write_region(box, a)

    @property
    def num_tiles(self) -> int:
        return self._grid.num_tiles

    @property
    def memory_bytes(self) -> int:
        """Bytes held by the tiles and their index."""
        return self._grid.memory_bytes

    def clear(self) -> None:
        """Forgets everything."""
        self._grid.clear()
