"""Ghost cells: occupied cells that no static geometry explains, once the people near them
have been gone long enough."""

import numpy as np
import pytest

from memnav import _core
from memnav.config import GridConfig
from memnav.eval.ghost_cells import GhostCells
from memnav.mapping import OccupancyGrid

# A 1 x 1 m box from (2, 0) to (3, 1), 2 m tall, and a desk top (0.72-0.75 m) from (5, 0).
WORLD = _core.PolygonWorld([_core.Prism(np.array([[2.0, 0.0], [3.0, 0.0], [3.0, 1.0], [2.0, 1.0]]), 0.0, 2.0),
                            _core.Prism(np.array([[5.0, 0.0], [6.0, 0.0], [6.0, 1.0], [5.0, 1.0]]), 0.72, 0.75)])


def grid_with(occupied_xy):
    """A grid whose cells at these points [m] are occupied, and nothing else."""
    grid = OccupancyGrid(GridConfig())
    for x, y in occupied_xy:
        cx, cy = grid.cell_of(x, y)
        grid.write_array(np.array([[grid.config.l_max]]), cx, cy)
    return grid


def test_a_cell_is_a_ghost_when_no_wall_in_the_band_and_no_recent_person_explains_it():
    ghosts = GhostCells(WORLD, z_min=0.1, z_max=0.7, distance=0.2)
    no_people = np.zeros((0, 0, 2))
    # On the box's face, and 0.15 m out from it: walls. 1.5 m from it: a ghost.
    assert ghosts.count(grid_with([(1.98, 0.5), (1.85, 0.5)]), no_people, np.zeros(0)) == 0
    assert ghosts.count(grid_with([(1.98, 0.5), (0.5, 0.5)]), no_people, np.zeros(0)) == 1
    # Under the desk top, which is above this band: a ghost; in a band that reaches it, a wall.
    assert ghosts.count(grid_with([(5.5, 0.5)]), no_people, np.zeros(0)) == 1
    assert GhostCells(WORLD, 0.1, 1.0).count(grid_with([(5.5, 0.5)]), no_people, np.zeros(0)) == 0


def test_a_persons_cells_count_once_they_have_been_gone_for_the_whole_window():
    ghosts = GhostCells(WORLD, z_min=0.1, z_max=0.7)
    grid = grid_with([(0.5, 0.5), (0.5, -1.0)])
    radius = np.array([0.3])
    # The person stood at (0.5, 0.45) at some step of the window: the cell 5 cm away is theirs,
    # the one 1.45 m away is a ghost.
    window = np.array([[[0.5, 0.45]], [[0.9, 0.45]], [[1.3, 0.45]]])
    assert ghosts.count(grid, window, radius) == 1
    # Once every step of the window (the caller's last 2 s) has them at least radius + 0.2 m
    # away, both count.
    assert ghosts.count(grid, window[1:] + [0.3, 0.0], radius) == 2
    with pytest.raises(ValueError, match="distance"):
        GhostCells(WORLD, 0.1, 0.7, distance=0.0)
