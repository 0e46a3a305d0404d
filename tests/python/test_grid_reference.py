"""The C++ integrate() against the independent numpy + scikit-image implementation."""

import numpy as np
import pytest

import memnav
from memnav.io import read_ros_map
from memnav.reference.grid_numpy import NumpyGrid
from memnav.sim import RasterLidar
from memnav.sim.scenarios import load_world


# The planar rule of a robot 0.5 m tall (bench/short_robot.yaml), and the defaults' column rule.
RULES = {"planar": {"z_max": 0.7, "z_slabs": 1}, "column": {}}


def no_return_points(max_range: float, bearings: int = 720) -> np.ndarray:
    """Rays that saw nothing, reported at ``max_range`` [m] along them (some beyond): rings
    0.5 degrees below and above level, whose points lie in the band, and two steeper ones."""
    b = -np.pi + (np.arange(bearings) + 0.5) * 2 * np.pi / bearings
    rays = []
    for elevation in np.radians([-0.5, 0.5, 5.0, 20.0]):
        d = np.stack([np.cos(elevation) * np.cos(b), np.cos(elevation) * np.sin(b), np.full_like(b, np.sin(elevation))], 1)
        reach = np.where(np.arange(bearings) % 5 == 0, 1.2 * max_range, max_range)
        rays.append(d * reach[:, None])
    return np.concatenate(rays)


@pytest.mark.parametrize("no_returns", [False, True])
@pytest.mark.parametrize("rule", RULES)
@pytest.mark.parametrize("pose", [(-1.6, -4.6, -1.57), (0.5, 0.4, 0.3), (4.0, -9.0, 2.0)])
def test_cpp_grid_matches_numpy_reference_on_hospital_scans(pose, rule, no_returns):
    truth = read_ros_map(load_world("hospital").map_yaml)
    # Range noise moves returns off the cell edges, where float32 and float64 could disagree.
    lidar = RasterLidar(truth, channels=8, range_noise=0.004, seed=1)
    cfg = memnav.GridConfig(**RULES[rule])
    grid = memnav.OccupancyGrid(cfg)
    x, y, yaw = pose
    cx, cy = grid.cell_of(x, y)
    half = int(cfg.max_range / cfg.resolution) + 4
    ref = NumpyGrid(cfg, cx - half, cy - half, 2 * half + 1, 2 * half + 1)
    for k in range(3):
        sensor = memnav.pose_matrix(x + 0.1 * k, y, 0.5, yaw)
        points = lidar.scan(x + 0.1 * k, y, yaw)
        if no_returns:
            points = np.concatenate([points, no_return_points(cfg.max_range)])
        grid.integrate(points, sensor)
        ref.integrate(points, sensor)
    box = memnav._core.CellBox(ref.x0, ref.y0, ref.x0 + ref.cells.shape[1] - 1, ref.y0 + ref.cells.shape[0] - 1)
    ours = grid.to_array(box).logodds
    touched = (ours != cfg.l_init) | (ref.cells != cfg.l_init)
    agree = np.isclose(ours, ref.cells, atol=1e-5) & touched
    # Bins of points within ~1e-5 rad of a beam edge and Bresenham tie-breaks may differ.
    assert agree.sum() >= 0.999 * touched.sum()
    occ_ours = ours > cfg.l_thr
    occ_ref = ref.cells > cfg.l_thr
    assert (occ_ours == occ_ref).mean() > 0.9999
    assert occ_ref.sum() > 100
