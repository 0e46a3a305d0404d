"""The DWA baseline (Nav2's DWB with its default critics) behind the LocalController
interface: its costmap against a brute-force reference, braking at a wall, the BRAKING
outcome when no rollout is legal, and its settings."""

import numpy as np
import pytest

from memnav import _core
from memnav.config import ConfigError, MemnavConfig
from memnav.controllers import CONTROLLERS, SensorView, make_controller
from memnav.mapping import OccupancyGrid
from memnav.sim.methods import METHODS, method_config


def dwa_config(**overrides):
    return MemnavConfig().with_overrides({"control.controller": "dwa", **overrides})


def wall_grid(config, x_cell=40, y_cells=range(-100, 101)):
    grid = OccupancyGrid(config.grid)
    for cy in y_cells:
        grid.core.set_logodds(x_cell, cy, 3.0)
    return grid


def view(grid, xy, stamp=0.0, scan=np.zeros((0, 2))):
    pose = np.eye(4)
    pose[:2, 3] = xy
    return SensorView(stamp, pose, scan, grid, [], None)


def reference_costs(occupied_cells, cells, resolution, radius, inflation_radius, scaling):
    """costmap_2d's inflation at each cell, from the distance in cells to the nearest obstacle
    cell times the resolution, as costmap_2d measures it."""
    d = resolution * np.min(np.linalg.norm(cells[:, None, :] - occupied_cells[None, :, :], axis=2), axis=1)
    cost = np.floor(252 * np.exp(-scaling * (d - radius)))
    cost = np.where(d > inflation_radius, 0, cost)
    cost = np.where(d <= radius, 253, cost)
    return np.where(d < 1e-9, 254, cost)


def test_costmap_matches_a_brute_force_inflation():
    cfg = dwa_config()
    grid = OccupancyGrid(cfg.grid)
    cells = [(3, -2), (4, -2), (-10, 7), (0, 12)]
    for c in cells:
        grid.core.set_logodds(*c, 3.0)
    scan = np.array([[-0.61, 0.42]])  # the obstacle layer: this return is lethal though the memory is free
    ctrl = make_controller(cfg)
    ctrl.observe(view(grid, (0.1, -0.05), scan=scan))
    costmap = ctrl.planner.costmap
    n, res = costmap.width, costmap.resolution
    assert n == round(cfg.dwa.costmap_size / res)
    ox, oy = costmap.origin
    jj, ii = np.mgrid[0:n, 0:n]
    window = np.stack([ox + ii.ravel(), oy + jj.ravel()], axis=1).astype(float)
    occupied = np.array(cells + [tuple(grid.core.cell_of(scan[0]))], dtype=float)
    ref = reference_costs(occupied, window, res, cfg.robot.radius, cfg.dwa.inflation_radius,
                          cfg.dwa.cost_scaling_factor)
    np.testing.assert_array_equal(costmap.costs.ravel(), ref)


def test_drives_at_a_wall_and_stops_short_of_it():
    cfg = dwa_config()
    grid = wall_grid(cfg)  # x = 2.0 m, 10 m long; the goal lies behind it
    ctrl = make_controller(cfg)
    state, applied, dt = _core.UnicycleState(0.0, 0.0, 0.0), _core.Command(0.6, 0.0), cfg.control.dt
    speeds = []
    for k in range(240):
        if k % 2 == 0:
            ctrl.observe(view(grid, (state.x, state.y), k * dt))
        step = ctrl.step((state.x, state.y, state.theta), (applied.v, applied.omega), (4.0, 0.0), k * dt)
        assert step.solver_status is None and step.stage is None
        applied = _core.Command(step.v, step.omega)
        state = _core.unicycle_step(state, applied, dt)
        assert ctrl.planner.costmap.cost_at(np.array([state.x, state.y])) < 253  # never inscribed or lethal
        speeds.append(step.v)
    assert state.x < 2.0 - cfg.robot.radius
    assert max(speeds[-40:]) < 0.6  # slowed down from where it started


def test_no_legal_rollout_is_braking():
    cfg = dwa_config()
    grid = wall_grid(cfg, x_cell=20)  # x = 1.0 m
    ctrl = make_controller(cfg)
    ctrl.observe(view(grid, (0.2, 0.0)))
    step = ctrl.step((0.2, 0.0, 0.0), (1.0, 0.0), (3.0, 0.0), 0.0)
    assert step.outcome == _core.ControlOutcome.BRAKING
    assert step.diagnostics.legal == 0
    assert step.diagnostics.rejected["BaseObstacle"] == step.diagnostics.sampled
    assert step.v == pytest.approx(1.0 - cfg.robot.accel_max * cfg.control.dt)
    # In the open, every rollout is legal.
    ctrl.observe(view(OccupancyGrid(cfg.grid), (0.2, 0.0)))
    assert ctrl.step((0.2, 0.0, 0.0), (0.5, 0.0), (3.0, 0.0), 0.1).outcome == _core.ControlOutcome.NOMINAL


def test_step_before_a_scan_raises():
    ctrl = make_controller(dwa_config())
    with pytest.raises(RuntimeError, match="update_costmap"):
        ctrl.step((0.0, 0.0, 0.0), (0.0, 0.0), (1.0, 0.0), 0.0)


def test_settings_and_method():
    assert "dwa" in CONTROLLERS
    cfg = method_config("dwa", MemnavConfig())
    assert cfg.control.controller == "dwa" and cfg.route.enabled and "dwa" in METHODS  # Nav2: a planner gives DWB its path
    core = cfg.dwa.to_core(cfg.robot, cfg.control)
    assert (core.sim_time, core.v_samples, core.omega_samples) == (1.7, 20, 20)
    assert core.robot_radius == cfg.robot.radius and core.dt == cfg.control.dt
    assert core.limits.v_max == cfg.robot.v_max
    with pytest.raises(ConfigError, match="dwa.sim_time"):
        MemnavConfig().replace("dwa.sim_time", 0.0)
    with pytest.raises(ConfigError, match="dwa.v_samples"):
        MemnavConfig().replace("dwa.v_samples", 0)
    with pytest.raises(ConfigError, match="unknown key 'dwa.sim_tim'"):
        MemnavConfig().replace("dwa.sim_tim", 1.0)
