"""The MPC-CBF baseline: the ellipse fit (enclosing, minimal against a brute-force search),
the scan's clusters and walls, the ellipse Kalman tracker, the MPC's plan (its constraints,
and the same NLP solved by SLSQP), and keeping the previous plan when IPOPT fails."""

import importlib.util
import sys

import numpy as np
import pytest

from memnav import _core
from memnav.config import MemnavConfig
from memnav.controllers.base import SensorView
from memnav.controllers.ellipse_tracker import EllipseTracker
from memnav.controllers.ellipses import Ellipse, min_area_ellipse, scan_ellipses
from memnav.geometry import pose_matrix

needs_casadi = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                  reason="casadi (memnav[baselines]) is not installed")
needs_scipy = pytest.mark.skipif(importlib.util.find_spec("scipy") is None, reason="scipy is not installed")


def _ellipse_points(cx, cy, a, b, theta, n=40):
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    c, s = np.cos(theta), np.sin(theta)
    local = np.column_stack([a * np.cos(t), b * np.sin(t)])
    return local @ np.array([[c, s], [-s, c]]) + (cx, cy)


# --- ellipse fit ---------------------------------------------------------------------------

def test_fit_of_points_on_an_ellipse_is_that_ellipse():
    e = min_area_ellipse(_ellipse_points(1.0, -2.0, 2.0, 0.7, 0.4), tolerance=1e-7)
    np.testing.assert_allclose([e.cx, e.cy, e.a, e.b, e.theta], [1.0, -2.0, 2.0, 0.7, 0.4], atol=1e-5)


def _smallest_enclosing_area(points, centre, theta, ratio):
    """Area of the smallest ellipse with this centre, heading and axis ratio a / b that
    encloses ``points`` (vectorised over candidates)."""
    d = points[None, :, :] - centre[:, None, :]
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    u, v = c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]
    b2 = np.max(u**2 / ratio[:, None] ** 2 + v**2, axis=1)  # b^2 of the enclosing one
    return np.pi * ratio * b2


@needs_scipy
def test_fit_encloses_every_point_and_no_enclosing_ellipse_found_by_search_is_smaller():
    from scipy.optimize import minimize

    rng = np.random.default_rng(3)
    points = rng.uniform(0, 1, (30, 2)) * [1.2, 0.5] @ np.array([[1.0, 0.3], [0.0, 1.0]]) + [2.0, 1.0]
    e = min_area_ellipse(points, tolerance=1e-6)
    assert np.all(e.level(points) <= 1.0 + 1e-9)
    # Brute force: random candidates (centre, heading, ratio), each scaled to enclose, then polished.
    k = 100000
    cand = np.column_stack([rng.uniform(1.5, 4.0, k), rng.uniform(0.5, 2.0, k), rng.uniform(0, np.pi, k),
                            np.exp(rng.uniform(0.0, np.log(6.0), k))])
    areas = _smallest_enclosing_area(points, cand[:, :2], cand[:, 2], cand[:, 3])

    def area(z):
        return _smallest_enclosing_area(points, z[None, :2], z[2:3], np.abs(z[3:4]) + 1e-9)[0]

    best = min(minimize(area, cand[i], method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-12,
                                                                       "maxiter": 20000}).fun
               for i in np.argsort(areas)[:5])
    assert e.area <= best * (1.0 + 1e-5)
    assert e.area >= best * (1.0 - 1e-3)  # the search does find the same minimum


def test_default_tolerance_stays_within_its_area_bound():
    rng = np.random.default_rng(0)
    points = rng.normal(size=(60, 2)) * [0.4, 0.15]
    loose, tight = min_area_ellipse(points), min_area_ellipse(points, tolerance=1e-8)
    assert np.all(loose.level(points) <= 1.0 + 1e-9)
    assert tight.area <= loose.area <= tight.area * 1.002


def test_collinear_points_get_the_thin_segment_ellipse():
    points = np.column_stack([np.arange(8) * 0.1, 1.0 - np.arange(8) * 0.1])
    e = min_area_ellipse(points, min_semi_axis=0.1)
    assert e.b == 0.1 and e.a == pytest.approx(0.35 * np.sqrt(2.0))
    assert e.theta == pytest.approx(-np.pi / 4) and (e.cx, e.cy) == pytest.approx((0.35, 0.65))
    assert np.all(e.level(points) <= 1.0 + 1e-9)


@pytest.mark.parametrize("points", [np.zeros((0, 2)), np.zeros((3, 3)), [[0.0, np.nan]]])
def test_fit_rejects_bad_points(points):
    with pytest.raises(ValueError, match="points"):
        min_area_ellipse(points)


# --- the scan's ellipses -------------------------------------------------------------------

def test_scan_ellipses_enclose_their_clusters_and_skip_walls():
    s = MemnavConfig().mpc_cbf
    person = _ellipse_points(2.0, 1.0, 0.25, 0.25, 0.0, n=30)[:15]  # the half a LiDAR sees
    box = np.array([[x, y] for x in np.arange(-3.0, -2.2, 0.05) for y in (-1.0, -0.6)])
    wall = np.column_stack([np.arange(-5.0, 5.0, 0.05), np.full(200, 4.0)])  # 10 m: no ellipse
    ellipses = scan_ellipses(np.vstack([person, box, wall]), (0.0, 0.0), s)
    assert len(ellipses) == 2
    for points in (person, box):
        cells = (np.floor((points - (-7.0)) / 0.1) + 0.5) * 0.1 - 7.0  # the cell centres the fit sees
        (e,) = [e for e in ellipses if np.hypot(e.cx - points[:, 0].mean(), e.cy - points[:, 1].mean()) < 0.5]
        assert np.all(e.level(cells) <= 1.0 + 1e-9)
        assert e.area < 2.0 * np.ptp(cells[:, 0] + 0.2) * np.ptp(cells[:, 1] + 0.2)


def test_scan_ellipses_of_an_empty_scan_are_none():
    assert scan_ellipses(np.zeros((0, 2)), (3.0, 4.0), MemnavConfig().mpc_cbf) == []


# --- tracker -------------------------------------------------------------------------------

@needs_scipy
def test_tracker_converges_to_a_constant_velocity_and_predicts_along_it():
    tracker = EllipseTracker(MemnavConfig().mpc_cbf)
    rng = np.random.default_rng(1)
    velocity = np.array([0.6, -0.3])
    for k in range(60):
        c = np.array([1.0, 2.0]) + velocity * 0.1 * k + rng.normal(0.0, 0.01, 2)
        other = Ellipse(-3.0, -3.0, 0.4, 0.2, 0.1)  # standing still, listed first half the time
        mover = Ellipse(c[0], c[1], 0.3, 0.25, 0.5)
        tracks = tracker.update([other, mover] if k % 2 else [mover, other], 0.1 * k)
    mover_track, other_track = (tracks[1], tracks[0]) if k % 2 else (tracks[0], tracks[1])
    assert len(tracker.tracks) == 2 and mover_track.measurements == 60
    np.testing.assert_allclose(mover_track.velocity, velocity, atol=0.03)
    np.testing.assert_allclose(other_track.velocity, [0.0, 0.0], atol=0.01)
    p = tracker.predict(mover_track, 5.9 + np.array([0.0, 1.0, 2.0]))
    np.testing.assert_allclose(p.centres[2] - p.centres[0], 2.0 * mover_track.velocity, atol=1e-12)
    assert np.all(np.diff(p.a) > 0.0) and p.a[0] > 0.3 and p.b[0] > 0.25  # grown by the uncertainty
    with pytest.raises(ValueError, match="before"):
        tracker.predict(mover_track, [5.0])


def test_centre_noise_grows_log_linearly_with_the_shape_spread():
    from collections import deque

    from memnav.controllers.ellipse_tracker import _position_var_gain

    s = MemnavConfig().mpc_cbf
    assert _position_var_gain(deque([(0.6, 0.3)] * 10), s) == 1.0           # steady: trusted fully
    assert _position_var_gain(deque([(0.6, 0.3)]), s) == 1.0                # 0.001 added, still below 0.005
    alternating = deque([(0.6, 0.2), (0.6, 0.6)] * 5)                     # var(b) = 0.04: v = 0.04^1.3
    k = np.log10(0.04**1.3 / 0.005) / np.log10(0.05 / 0.005)
    assert _position_var_gain(alternating, s) == pytest.approx(3000.0**k)  # about 48
    assert _position_var_gain(deque([(0.2, 0.2), (2.0, 2.0)] * 5), s) == pytest.approx(3000.0)


def test_missing_casadi_names_the_extra(monkeypatch):
    from memnav.controllers.ellipse_mpc import import_casadi

    monkeypatch.setitem(sys.modules, "casadi", None)
    with pytest.raises(ImportError, match=r"memnav\[baselines\]"):
        import_casadi()


# --- the MPC -------------------------------------------------------------------------------

def _mpc_problem(horizon=12):
    """A short-horizon MPC, a straight reference along +x, and one ellipse on it."""
    from memnav.controllers.ellipse_mpc import EllipseMpc, ellipse_parameters

    s = MemnavConfig().with_overrides({"mpc_cbf.horizon": horizon}).mpc_cbf
    mpc = EllipseMpc(s, safe_distance=0.5, accel_max=1.0, alpha_max=3.0)
    N = horizon
    x0 = np.array([0.0, 0.0, 0.0])
    reference = np.column_stack([0.1 * np.arange(N) + 0.1, np.zeros(N), np.zeros(N)])
    obstacle = Ellipse(1.8, 0.1, 0.3, 0.2, 0.3)
    centres = np.tile([obstacle.cx, obstacle.cy], (N, 1)) + np.outer(0.1 * np.arange(N), [0.0, 0.2])  # moving
    ellipses = [ellipse_parameters(centres, np.full(N, obstacle.a), np.full(N, obstacle.b), obstacle.theta)]
    u_lo = np.tile([0.1, -2.0], (N - 1, 1))
    u_hi = np.tile([1.0, 2.0], (N - 1, 1))
    u_lo[0], u_hi[0] = [0.45, -0.15], [0.55, 0.15]  # the first command within one period's acceleration
    guess = (np.tile(x0, (N, 1)), np.clip(np.zeros((N - 1, 2)), u_lo, u_hi))
    return mpc, s, x0, reference, obstacle, centres, ellipses, u_lo, u_hi, guess


def _cost(s, states, commands, reference):
    """The objective as the module documents it, written out again."""
    N = len(states)
    e = states - reference
    q = np.column_stack([s.q_position + s.q_position_growth * np.arange(N)] * 2
                        + [s.q_heading + s.q_heading_growth * np.arange(N)])
    terminal = s.q_position * (e[-1, 0] ** 2 + e[-1, 1] ** 2) + s.q_heading * e[-1, 2] ** 2
    return (s.stage_weight * np.sum(q * e**2) + np.sum(s.r_v * commands[:, 0] ** 2 + s.r_omega * commands[:, 1] ** 2)
            + s.terminal_weight * terminal)


def _barrier_rows(s, states, obstacle, centres, safe=0.5):
    """h(x_{i+1}) - (1 - gamma) h(x_i), h from the ellipse's level set (Ellipse.level)."""
    d = states[:, :2] - centres
    level = np.einsum("ki,ij,kj->k", d, obstacle.shape_matrix(), d)
    h = obstacle.b * (np.sqrt(level) - 1.0) - safe
    return h[1:] - (1.0 - s.gamma) * h[:-1]


def _euler(states, commands, T):
    x = states[:-1]
    return x + T * np.column_stack([commands[:, 0] * np.cos(x[:, 2]), commands[:, 0] * np.sin(x[:, 2]),
                                    commands[:, 1]])


@needs_casadi
def test_plan_satisfies_dynamics_bounds_rates_and_every_cbf_row():
    mpc, s, x0, reference, obstacle, centres, ellipses, u_lo, u_hi, guess = _mpc_problem()
    sol = mpc.solve(x0, reference, ellipses, u_lo, u_hi, *guess)
    assert sol.success and sol.status in (_core.QpStatus.SOLVED, _core.QpStatus.SOLVED_INACCURATE)
    X, U = sol.states, sol.commands
    np.testing.assert_allclose(X[0], x0)
    np.testing.assert_allclose(X[1:], _euler(X, U, s.step), atol=1e-8)
    assert np.all(U >= u_lo - 1e-8) and np.all(U <= u_hi + 1e-8)
    assert np.all(np.abs(np.diff(U, axis=0)) <= s.step * np.array([1.0, 3.0]) + 1e-8)
    rows = _barrier_rows(s, X, obstacle, centres)
    assert np.all(rows >= -1e-7)
    np.testing.assert_allclose(sol.barrier_rows[0], rows, atol=1e-9)
    assert sol.active > 0 and np.min(rows) < 1e-6  # the ellipse shapes the plan
    assert sol.cost == pytest.approx(_cost(s, X, U, reference), rel=1e-9)
    assert np.any(np.abs(X[:, 1]) > 0.1)  # it steers round the ellipse


@needs_casadi
@needs_scipy
def test_slsqp_on_the_same_nlp_finds_the_same_plan():
    from scipy.optimize import minimize

    mpc, s, x0, reference, obstacle, centres, ellipses, u_lo, u_hi, guess = _mpc_problem()
    sol = mpc.solve(x0, reference, ellipses, u_lo, u_hi, *guess)
    n = len(u_lo)

    def split(z):
        return np.vstack([x0, z[2 * n:].reshape(n, 3)]), z[:2 * n].reshape(n, 2)

    def dynamics(z):
        X, U = split(z)
        return (X[1:] - _euler(X, U, s.step)).ravel()

    def inequalities(z):
        X, U = split(z)
        limit, change = s.step * np.array([1.0, 3.0]), np.diff(U, axis=0)
        return np.concatenate([(limit - change).ravel(), (limit + change).ravel(),
                               _barrier_rows(s, X, obstacle, centres)])

    z0 = np.concatenate([guess[1].ravel(), guess[0][1:].ravel()])
    bounds = list(zip(u_lo.ravel(), u_hi.ravel())) + [(None, None)] * (3 * n)
    ref = minimize(lambda z: _cost(s, *split(z), reference), z0, method="SLSQP", bounds=bounds,
                   constraints=[{"type": "eq", "fun": dynamics}, {"type": "ineq", "fun": inequalities}],
                   options={"maxiter": 500, "ftol": 1e-12})
    assert ref.success, ref.message
    X, U = split(ref.x)
    np.testing.assert_allclose(sol.commands, U, atol=2e-3)
    np.testing.assert_allclose(sol.states, X, atol=2e-3)
    assert sol.cost == pytest.approx(ref.fun, rel=1e-4)


def _ring_view(stamp, robot_xy, radius=1.0):
    """A scan whose returns ring the robot (an ellipse the robot is inside)."""
    t = np.linspace(0.0, 2 * np.pi, 120, endpoint=False)
    ring = np.column_stack([radius * np.cos(t), radius * np.sin(t)])
    return SensorView(stamp, pose_matrix(robot_xy[0], robot_xy[1], 0.4), ring, None, [], None)


@needs_casadi
@needs_scipy
def test_a_failed_solve_keeps_the_previous_plan_and_then_brakes_past_its_end():
    from memnav.controllers.mpc_cbf import MpcCbfLocalController

    ctrl = MpcCbfLocalController(MemnavConfig())
    pose, target = (0.3, 0.0, 0.0), (5.0, 0.0)
    ctrl.observe(SensorView(0.0, pose_matrix(0.3, 0.0, 0.4), np.zeros((0, 2)), None, [], None))
    first = ctrl.step(pose, (0.0, 0.0), target, 0.0)
    assert first.outcome == _core.ControlOutcome.NOMINAL and first.solver_status == _core.QpStatus.SOLVED
    plan = first.diagnostics.plan
    assert first.v == plan.commands[0, 0] and first.v == pytest.approx(0.05)  # one period of acceleration
    held = ctrl.step(pose, (first.v, first.omega), target, 0.02)  # before the replan period: no solve
    assert held.solver_status is None and held.v == first.v
    for stamp in (0.05, 0.1):  # the ring is tracked from its second scan on
        ctrl.observe(_ring_view(stamp, pose[:2]))
    failed = ctrl.step(pose, (first.v, first.omega), target, 0.1)
    record = failed.diagnostics
    assert not record.solution.success and record.kept_previous and record.plan is plan
    assert failed.solver_status != _core.QpStatus.SOLVED and len(record.predictions) == 1
    assert failed.outcome == _core.ControlOutcome.LEAST_VIOLATION
    assert (failed.v, failed.omega) == tuple(plan.commands[1])  # the old plan, one MPC step on
    late = ctrl.step(pose, (failed.v, failed.omega), target, 0.1 + 0.1 * len(plan.commands))
    assert late.outcome == _core.ControlOutcome.BRAKING and (late.v, late.omega) == (0.0, 0.0)


@needs_casadi
@needs_scipy
def test_the_navigator_runs_mpc_cbf_on_the_current_scan(scan):
    from memnav.navigator import Navigator

    cfg = MemnavConfig().with_overrides({"control.controller": "mpc-cbf", "perception.mode": "external",
                                         "route.enabled": False})
    nav = Navigator(cfg)
    assert nav.fields is None and not nav.controller.uses_fields
    pillar = [((2.0, 0.1), 0.3)]
    for k, stamp in enumerate((0.0, 0.1)):
        nav.update_scan(scan((0.0, 0.0), discs=pillar), pose_matrix(0.0, 0.0, 0.4), stamp)
    cmd = nav.control((0.0, 0.0, 0.0), (0.0, 0.0), (5.0, 0.0), 0.1)
    assert np.isfinite([cmd.v, cmd.omega]).all() and cmd.stage is None
    assert len(cmd.diagnostics.predictions) == 1 and cmd.diagnostics.solution.success


@needs_casadi
def test_step_rejects_a_bad_pose():
    from memnav.controllers.mpc_cbf import MpcCbfLocalController

    with pytest.raises(ValueError, match="pose"):
        MpcCbfLocalController(MemnavConfig()).step((0.0, np.nan, 0.0), (0.0, 0.0), (1.0, 0.0), 0.0)
