"""The C++ ProxQP wrapper against PyPI osqp (an independent solver) on random QPs shaped
like the controller's: 2-3 variables, box bounds, up to 20 inequality rows."""

import numpy as np
import osqp
import pytest
from scipy import sparse

from memnav import _core


def random_problem(rng, n, m, feasible=True):
    a = rng.normal(size=(n, n))
    h = a @ a.T + 0.5 * np.eye(n)
    g = rng.normal(size=n)
    rows = rng.normal(size=(m, n))
    x0 = rng.uniform(-0.5, 0.5, n)  # a point inside the box that satisfies every row
    lower = rows @ x0 - rng.uniform(0.0, 1.0, m) if feasible else rows @ x0 + 5.0
    if not feasible:
        rows = np.vstack([rows, -rows[:1]])
        lower = np.append(lower, -(rows[0] @ x0) + 5.0)
    return h, g, rows, lower, -np.ones(n), np.ones(n)


def solve_osqp(h, g, rows, lower, lo, hi):
    n = len(g)
    a = sparse.csc_matrix(np.vstack([rows, np.eye(n)]))
    solver = osqp.OSQP()
    solver.setup(P=sparse.csc_matrix(h), q=g, A=a, l=np.concatenate([lower, lo]),
                 u=np.concatenate([np.full(len(lower), np.inf), hi]), eps_abs=1e-10, eps_rel=1e-10,
                 max_iter=200000, polishing=True, verbose=False)
    return solver.solve(raise_error=False)


def core_problem(h, g, rows, lower, lo, hi):
    p = _core.QpProblem()
    p.hessian, p.linear, p.rows, p.row_lower, p.x_lower, p.x_upper = h, g, rows, lower, lo, hi
    return p


@pytest.mark.parametrize("seed", range(30))
def test_proxqp_matches_osqp(seed):
    rng = np.random.default_rng(seed)
    n, m = (2 if seed % 2 else 3), int(rng.integers(1, 21))
    problem = random_problem(rng, n, m)
    ours = _core.solve_qp(core_problem(*problem))
    ref = solve_osqp(*problem)
    assert ours.status == _core.QpStatus.SOLVED
    assert ref.info.status == "solved"
    np.testing.assert_allclose(ours.x, ref.x, atol=1e-6)


@pytest.mark.parametrize("seed", range(5))
def test_infeasible_is_reported_by_both(seed):
    problem = random_problem(np.random.default_rng(100 + seed), 2, 4, feasible=False)
    ours = _core.solve_qp(core_problem(*problem))
    ref = solve_osqp(*problem)
    assert ours.status == _core.QpStatus.PRIMAL_INFEASIBLE
    assert ours.max_violation > 1e-3
    assert "infeasible" in ref.info.status


@pytest.mark.parametrize("seed", range(5))
def test_infeasibility_is_proven_after_one_iteration(seed):
    # ProxQP's first iterate already lies near the least-violation point, whose shortfalls
    # certify infeasibility: one iteration decides it.
    settings = _core.QpSettings()
    settings.max_iterations = 1
    settings.max_inner_iterations = 1
    problem = random_problem(np.random.default_rng(100 + seed), 3, 6, feasible=False)
    assert _core.solve_qp(core_problem(*problem), settings).status == _core.QpStatus.PRIMAL_INFEASIBLE
