"""Ghost cells: obstacles in the robot's memory where the world has none.

A ghost cell is an occupied cell of the occupancy grid whose centre lies farther than
``distance`` [m] (``sim.ghost_cell_distance``, 0.2) from all static geometry in the grid's
height band, and farther than a person's radius plus ``distance`` from where any person's
true centre was within a window the caller gives (the runner's: the last
``sim.ghost_cell_after`` seconds, 2): a person's returns that the vacate reset did not
take back, a person become a wall. Cells near a person who is passing are not counted;
once the person has been gone for the whole window, every one of their cells counts.

The static distance of each cell is asked of the world once and kept: the world does not
change within an episode.
"""

from __future__ import annotations

import numpy as np

from ..mapping import OccupancyGrid

__all__ = ["GhostCells"]


class GhostCells:
    """Counts the ghost cells of a grid against the true world and the people's recent
    positions.

    ``geometry``: the world's ``_core.PolygonWorld``; ``z_min``, ``z_max`` [m]: the grid's
    height band (prisms outside it explain no cell).
    """

    def __init__(self, geometry, z_min: float, z_max: float, distance: float = 0.2):
        if not distance > 0.0:
            raise ValueError(f"ghost cells: distance ({distance}) must be > 0")
        self.geometry, self.z_min, self.z_max, self.distance = geometry, float(z_min), float(z_max), float(distance)
        # Cells asked about so far, as sorted keys, and whether static geometry explains each.
        self._keys = np.zeros(0, dtype=np.int64)
        self._explained = np.zeros(0, dtype=bool)

    def count(self, grid: OccupancyGrid, recent_people: np.ndarray, radii: np.ndarray) -> int:
        """The ghost cells of ``grid`` now. ``recent_people`` (K, P, 2): the people's true
        centres [m] at the steps of the window (the last ``sim.ghost_cell_after`` seconds);
        ``radii`` (P,) [m]."""
        cells = self._occupied_cells(grid)
        if len(cells) == 0:
            return 0
        centres = (cells + 0.5) * grid.resolution
        ghosts = centres[~self._static_explains(cells, centres)]
        people = np.asarray(recent_people, dtype=float)
        if len(ghosts) and people.size:
            steps, persons = people.shape[:2]
            reach = np.tile(np.asarray(radii, dtype=float) + self.distance, steps)  # per (step, person)
            d = np.linalg.norm(ghosts[:, None, :] - people.reshape(steps * persons, 2)[None, :, :], axis=2)
            ghosts = ghosts[~(d < reach[None, :]).any(axis=1)]
        return int(len(ghosts))

    def _occupied_cells(self, grid: OccupancyGrid) -> np.ndarray:
        """(N, 2) integer cell indices (cx, cy) of the occupied cells."""
        a = grid.to_array()
        rows, cols = np.nonzero(a.known & (a.logodds > grid.config.l_thr))
        return np.stack([cols + a.x_min, rows + a.y_min], axis=1)

    def _static_explains(self, cells: np.ndarray, centres: np.ndarray) -> np.ndarray:
        """Per cell, whether static geometry in the band lies within ``distance`` of its
        centre; the world is asked only about cells it was not asked about before."""
        keys = (cells[:, 0].astype(np.int64) << 32) + (cells[:, 1].astype(np.int64) & 0xFFFFFFFF)
        new = ~np.isin(keys, self._keys)
        if new.any():
            near = np.array([self.geometry.clearance(c, self.z_min, self.z_max, self.distance + 0.1) <= self.distance
                             for c in centres[new]])
            keys_all = np.concatenate([self._keys, keys[new]])
            order = np.argsort(keys_all, kind="stable")
            self._keys, self._explained = keys_all[order], np.concatenate([self._explained, near])[order]
        return self._explained[np.searchsorted(self._keys, keys)]
