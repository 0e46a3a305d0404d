"""What the controller decides (ControlOutcome) apart from what the solver achieved
(QpStatus): one constructed situation per outcome, and the iteration limit that must not
pass as a command. Robot radius 0.25 m, 20 Hz, default limits (1 m/s^2, 3 rad/s^2)."""

import numpy as np
import pytest

from memnav import _core
from memnav.control import BarrierDistance, ControlOutcome, QpStatus
from memnav.eval.control_scenarios import polyline_fields, run_static

DT = 0.05
GOAL = np.array([5.0, 0.5])
BOXED_IN = [[(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (-0.3, -0.3)]]
WALL_AHEAD = [[(1.0, -3.0), (1.0, 3.0)]]  # across the way, 1 m in front of the robot at the origin


def controller(max_iterations=None):
    """The default controller with its barriers on the GPDF distance, which the situations
    below are set for; ``max_iterations`` caps ProxQP at that many outer iterations and one
    inner iteration each."""
    cfg = _core.ControllerConfig()
    cfg.barrier.distance = BarrierDistance.FIELD
    if max_iterations is not None:
        cfg.qp.max_iterations = max_iterations
        cfg.qp.max_inner_iterations = 1
    return _core.McbfController(cfg)


def step(ctrl, fields, last, goal=GOAL):
    return ctrl.step(_core.UnicycleState(0.0, 0.0, 0.0), _core.Command(*last), goal, fields)


def box_of(last):
    return _core.admissible_commands(_core.UnicycleLimits(), _core.Command(*last), DT)


def brake(last):
    """The admissible command nearest to (0, 0)."""
    b = box_of(last)
    return np.clip(0.0, b.v_lo, b.v_hi), np.clip(0.0, b.omega_lo, b.omega_hi)


def violated(out, command):
    return [i for i, r in enumerate(out.rows) if r.a @ np.asarray(command) < r.b]


def test_open_space_is_nominal():
    last = (0.5, 0.0)
    out = step(controller(), _core.FieldSet(), last)
    assert out.outcome == ControlOutcome.NOMINAL and out.solver_status == QpStatus.SOLVED
    assert not out.rows and not out.active_rows and not out.conflicting_rows
    # The nominal command, held to what the acceleration limits reach in one period.
    b = box_of(last)
    expected = np.clip(out.nominal.v, b.v_lo, b.v_hi), np.clip(out.nominal.omega, b.omega_lo, b.omega_hi)
    assert (out.command.v, out.command.omega) == pytest.approx(expected, abs=1e-7)


def test_a_wall_ahead_is_constrained():
    last = (0.5, 0.0)
    out = step(controller(), polyline_fields(WALL_AHEAD), last)
    assert out.outcome == ControlOutcome.CONSTRAINED and out.solver_status == QpStatus.SOLVED
    assert list(out.active_rows) == [0]  # the wall's CBF row is tight at the command
    row = out.rows[0]
    assert row.a @ np.array([out.command.v, out.command.omega]) == pytest.approx(row.b, abs=1e-6)
    assert out.command.v < box_of(last).v_hi - 0.05  # the row slowed the robot below what it could reach
    assert not out.conflicting_rows


def test_boxed_in_takes_the_least_violation_command():
    last = (0.8, 0.5)
    out = step(controller(), polyline_fields(BOXED_IN), last, goal=np.array([5.0, 0.0]))
    # The command polygon proves the safety rows infeasible before ProxQP runs.
    assert out.outcome == ControlOutcome.LEAST_VIOLATION and out.solver_status == QpStatus.PRIMAL_INFEASIBLE
    assert out.conflicting_rows
    assert list(out.conflicting_rows) == violated(out, (out.command.v, out.command.omega))
    # v moves toward 0 by the deceleration limit in one period; omega stays in its
    # acceleration box and violates the rows no more than braking it would.
    assert out.command.v == pytest.approx(0.8 - 1.0 * DT)
    assert 0.5 - 3.0 * DT - 1e-9 <= out.command.omega <= 0.5 + 3.0 * DT + 1e-9

    def violation(omega):
        return sum(max(0.0, r.b - r.a @ np.array([out.command.v, omega])) ** 2 for r in out.rows)

    assert violation(out.command.omega) <= violation(0.5 - 3.0 * DT) + 1e-12


def test_an_iteration_limit_brakes_instead_of_passing_the_iterate_on():
    # The wall-ahead step whose full solve is CONSTRAINED, with one ProxQP iteration: the
    # solve ends at the limit with an iterate that is no command, and the robot brakes.
    last = (0.5, 0.0)
    out = step(controller(max_iterations=1), polyline_fields(WALL_AHEAD), last)
    assert out.solver_status == QpStatus.MAX_ITERATIONS
    assert out.outcome == ControlOutcome.BRAKING
    assert (out.command.v, out.command.omega) == pytest.approx(brake(last), abs=1e-12)
    assert not out.active_rows
    assert list(out.conflicting_rows) == violated(out, brake(last))


def test_a_failed_least_violation_solve_brakes():
    # Too fast for the wall: no admissible command keeps the row, and with one ProxQP
    # iteration the least-violation QP finds no acceptable answer either.
    last = (0.6, 0.0)
    fields = polyline_fields(WALL_AHEAD)
    full = step(controller(), fields, last)
    assert full.outcome == ControlOutcome.LEAST_VIOLATION and full.solver_status == QpStatus.PRIMAL_INFEASIBLE
    out = step(controller(max_iterations=1), fields, last)
    assert out.outcome == ControlOutcome.BRAKING and out.solver_status == QpStatus.PRIMAL_INFEASIBLE
    assert (out.command.v, out.command.omega) == pytest.approx(brake(last), abs=1e-12)
    assert list(out.conflicting_rows) == [0]


def test_under_an_iteration_limit_every_outcome_follows_from_the_solver_status():
    # A whole U-trap run with two ProxQP iterations of one inner iteration: solved,
    # inaccurate and unconverged solves all occur, and none but an accepted answer becomes
    # the command. An accepted inaccurate answer keeps every safety row within
    # feasibility_tol and stays in the admissible box; every other one brakes.
    cfg = _core.ControllerConfig()
    cfg.qp.max_iterations = 2
    cfg.qp.max_inner_iterations = 1
    tol = cfg.qp.feasibility_tol
    ep, _ = run_static("u_trap", cfg, keep_outputs=True)
    assert ep.reached  # braking now and then only slows it
    seen = set()
    for k, out in enumerate(ep.outputs):
        last = (0.0, 0.0) if k == 0 else tuple(ep.commands[k - 1])
        u = np.array([out.command.v, out.command.omega])
        accepted = out.outcome in (ControlOutcome.NOMINAL, ControlOutcome.CONSTRAINED)
        seen.add((out.solver_status, accepted))
        if out.solver_status == QpStatus.SOLVED:
            assert accepted, f"step {k}"
        elif out.solver_status == QpStatus.SOLVED_INACCURATE and accepted:
            assert all(r.a @ u >= r.b - tol for r in out.rows), f"step {k}"
            b = box_of(last)
            assert b.v_lo - tol <= u[0] <= b.v_hi + tol and b.omega_lo - tol <= u[1] <= b.omega_hi + tol
        elif out.solver_status in (QpStatus.SOLVED_INACCURATE, QpStatus.MAX_ITERATIONS):
            assert out.outcome == ControlOutcome.BRAKING, f"step {k}"
            assert tuple(u) == pytest.approx(brake(last), abs=1e-12), f"step {k}"
        else:
            assert out.outcome in (ControlOutcome.LEAST_VIOLATION, ControlOutcome.BRAKING), f"step {k}"
    assert seen >= {(QpStatus.SOLVED, True), (QpStatus.SOLVED_INACCURATE, True), (QpStatus.SOLVED_INACCURATE, False),
                    (QpStatus.MAX_ITERATIONS, False)}
