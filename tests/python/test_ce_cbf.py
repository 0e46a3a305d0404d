"""The CE-CBF baseline behind the controller interface: its settings, the scan it uses,
the nominal command without returns, and its QP against osqp (an independent solver)."""

import numpy as np
import osqp
import pytest
from scipy import sparse

from memnav import _core
from memnav.config import ConfigError, MemnavConfig
from memnav.controllers import CONTROLLERS
from memnav.geometry import pose_matrix
from memnav.navigator import Navigator
from memnav.sim.methods import METHODS, method_config


def ce_cbf_config():
    return method_config("ce-cbf", MemnavConfig().replace("perception.mode", "external"))


def test_the_method_runs_the_ce_cbf_controller_without_fields():
    cfg = ce_cbf_config()
    assert "ce-cbf" in METHODS and cfg.control.controller == "ce-cbf"
    nav = Navigator(cfg)
    assert isinstance(nav.controller, CONTROLLERS["ce-cbf"]) and not nav.controller.uses_fields
    nav.update_scan(np.zeros((0, 3)), pose_matrix(0.0, 0.0, 0.3, 0.0), 0.0)
    assert nav.fields is None
    cmd = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (3.0, 0.0), 0.05)
    # No returns: the nominal command, no QP; straight ahead, speeding up at the acceleration limit.
    assert cmd.outcome == _core.ControlOutcome.NOMINAL and cmd.solver_status is None
    assert cmd.v == pytest.approx(cfg.robot.accel_max * cfg.control.dt) and cmd.omega == pytest.approx(0.0)


def test_the_core_config_takes_the_robot_and_the_section():
    cfg = ce_cbf_config().replace("robot.radius", 0.3).replace("ce_cbf.sensing_range", 0.8)
    core = cfg.ce_cbf_config()
    assert core.robot_radius == 0.3 and core.sensing_range == 0.8 and core.dt == cfg.control.dt
    assert core.limits.v_max == cfg.robot.v_max and core.gp.length_scale == cfg.ce_cbf.gp_length_scale


def test_only_returns_within_the_sensing_range_train_the_gp():
    cfg = ce_cbf_config()
    nav = Navigator(cfg)
    r = cfg.ce_cbf.sensing_range
    # Sensor at (1, 0), 0.3 m up, facing +x: returns 0.2 m, r - 0.01 m and 2 m ahead, in the height band.
    z = 0.5 * (cfg.grid.z_min + cfg.grid.z_max) - 0.3
    points = np.array([[0.2, 0.0, z], [0.0, r - 0.01, z], [2.0, 0.0, z], [np.nan, 0.0, z]])
    nav.update_scan(points[:3], pose_matrix(1.0, 0.0, 0.3, 0.0), 0.0)
    scan = nav.controller.last_scan
    assert (scan.returns, scan.in_range, scan.points) == (3, 2, 2)
    np.testing.assert_allclose(nav.controller.controller.gp.points, [[1.2, 0.0], [1.0, r - 0.01]], atol=1e-12)
    # Non-finite returns are dropped and counted.
    assert nav.controller.controller.observe(points[:, :2].copy(), np.array([1.0, 0.0])).dropped == 1


@pytest.mark.parametrize("key,value", [("ce_cbf.sensing_range", -1.0), ("ce_cbf.gp_length_scale", 0.0),
                                       ("ce_cbf.speed_ratio", 1.5),
                                       ("ce_cbf.gp_obstacle", 2.0), ("ce_cbf.a_c", float("nan"))])
def test_bad_settings_name_the_key(key, value):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        MemnavConfig().replace(key, value)


def solve_osqp(qp):
    a = sparse.csc_matrix(np.vstack([qp.rows, np.eye(2)]))
    solver = osqp.OSQP()
    solver.setup(P=sparse.csc_matrix(qp.hessian), q=qp.linear, A=a, l=np.concatenate([qp.row_lower, qp.x_lower]),
                 u=np.concatenate([np.full(len(qp.row_lower), np.inf), qp.x_upper]), eps_abs=1e-10, eps_rel=1e-10,
                 max_iter=200000, polishing=True, verbose=False)
    return solver.solve(raise_error=False)


@pytest.mark.parametrize("seed", range(8))
def test_the_qp_answer_matches_osqp(seed):
    rng = np.random.default_rng(seed)
    ctrl = _core.CeCbfController(ce_cbf_config().ce_cbf_config())
    # A short wall 0.3-0.45 m ahead of a robot at the origin, at a random angle.
    angle = rng.uniform(-np.pi, np.pi)
    along = np.linspace(-0.2, 0.2, 9)[:, None] * np.array([-np.sin(angle), np.cos(angle)])
    wall = rng.uniform(0.3, 0.45) * np.array([np.cos(angle), np.sin(angle)]) + along
    ctrl.observe(np.ascontiguousarray(wall), np.zeros(2))
    goal = 3.0 * np.array([np.cos(angle + rng.uniform(-1, 1)), np.sin(angle + rng.uniform(-1, 1))])
    out = ctrl.step(_core.UnicycleState(0.0, 0.0, angle + rng.uniform(-1, 1)), _core.Command(0.0, 0.0), goal)
    assert out.solver_status == _core.QpStatus.SOLVED
    ref = solve_osqp(out.qp)
    assert ref.info.status == "solved"
    np.testing.assert_allclose(out.u, ref.x, atol=1e-6)
