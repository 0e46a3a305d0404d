"""The optimal control problem of the MPC-CBF baseline (reference [mpc_cbf_ellipse_lidar]),
solved with IPOPT through CasADi.

Over a horizon of N states x_0 .. x_{N-1} (x, y [m], yaw [rad]) and N - 1 commands
u_i = (v [m/s], omega [rad/s]) at a step T [s]:

    minimise  sum_{i<N} w_s (x_i - r_i)^T Q_i (x_i - r_i) + sum_{i<N-1} u_i^T R u_i
              + w_t (x_{N-1} - r_{N-1})^T Q_t (x_{N-1} - r_{N-1})
    s.t.      x_{i+1} = x_i + T (v_i cos yaw_i, v_i sin yaw_i, omega_i)   (forward-Euler unicycle)
              u_lo_i <= u_i <= u_hi_i,  |u_{i+1} - u_i| <= T (accel_max, alpha_max)
              h_j(x_{i+1}, e_{j,i+1}) >= (1 - gamma) h_j(x_i, e_{j,i})   for each ellipse j, i < N - 1

with Q_i = diag(q_p + i dq_p, q_p + i dq_p, q_h + i dq_h), r_i the reference states and
the ellipse distance h(x, e) = b (sqrt((p - c)^T M (p - c)) - 1) - d_safe, M the ellipse's
shape matrix (semi-axes a >= b), p the robot's position and d_safe the robot's radius plus
a margin. One NLP is built per number of ellipses and kept; a solve only sets its
parameters and starts from the given guess.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .. import _core

__all__ = ["EllipseMpc", "MpcSolution", "ellipse_parameters", "import_casadi"]

# Per ellipse and step: centre cx, cy [m], shape matrix M11, M12, M22 [1/m^2], semi-minor axis b [m].
ELLIPSE_PARAMETERS = 6


def import_casadi():
    """casadi, or an ImportError that names the extra to install."""
    try:
        import casadi
    except ImportError as e:
        raise ImportError("the mpc-cbf controller needs CasADi (with IPOPT): pip install 'memnav[baselines]'") from e
    return casadi


@dataclass
class MpcSolution:
    """One solve: ``states`` (N, 3) x_0 .. x_{N-1}, ``commands`` (N - 1, 2); ``success``
    whether IPOPT converged (to its tolerance or its acceptable level); ``status`` the
    ``_core.QpStatus`` it maps to and ``return_status`` IPOPT's own word; ``cost``,
    ``iterations``, ``solve_ms`` [ms] and ``active`` (how many CBF rows hold with a
    non-zero multiplier); ``barrier_rows`` the CBF rows' values
    h(x_{i+1}) - (1 - gamma) h(x_i), (ellipses, N - 1)."""

    states: np.ndarray
    commands: np.ndarray
    success: bool
    status: object
    return_status: str
    cost: float
    iterations: int
    solve_ms: float
    active: int
    barrier_rows: np.ndarray


# IPOPT's return_status -> the QpStatus memnav reports (anything else: PRIMAL_INFEASIBLE).
_STATUS = {
    "Solve_Succeeded": _core.QpStatus.SOLVED,
    "Solved_To_Acceptable_Level": _core.QpStatus.SOLVED_INACCURATE,
    "Maximum_Iterations_Exceeded": _core.QpStatus.MAX_ITERATIONS,
    "Maximum_CpuTime_Exceeded": _core.QpStatus.MAX_ITERATIONS,
    "Maximum_WallTime_Exceeded": _core.QpStatus.MAX_ITERATIONS,
}


def ellipse_parameters(centres, a, b, theta) -> np.ndarray:
    """(K, 6) parameters of an ellipse at K steps (see ELLIPSE_PARAMETERS) from centres
    (K, 2) [m], semi-axes a, b (K,) [m] and heading theta [rad] (scalar or (K,))."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c, s = np.cos(theta) * np.ones_like(a), np.sin(theta) * np.ones_like(a)
    m11 = c**2 / a**2 + s**2 / b**2
    m12 = c * s * (1.0 / a**2 - 1.0 / b**2)
    m22 = s**2 / a**2 + c**2 / b**2
    return np.column_stack([np.asarray(centres, dtype=float), m11, m12, m22, b])


class EllipseMpc:
    """``settings``: the ``mpc_cbf`` section; ``safe_distance`` d_safe [m]; ``accel_max``
    [m/s^2] and ``alpha_max`` [rad/s^2] the robot's acceleration limits."""

    def __init__(self, settings, safe_distance: float, accel_max: float, alpha_max: float):
        self.ca = import_casadi()
        self.settings = settings
        self.safe_distance = float(safe_distance)
        self.rate_limit = settings.step * np.array([accel_max, alpha_max])
        self.N = settings.horizon
        self._problems: dict = {}  # ellipse count -> (solver, lbg, ubg)

    def solve(self, x0, reference, ellipses, u_lo, u_hi, guess_states, guess_commands) -> MpcSolution:
        """The plan from state ``x0`` (3,) along ``reference`` (N, 3), around ``ellipses``
        (a list of (N, 6) arrays, see ``ellipse_parameters``), with command bounds
        ``u_lo``, ``u_hi`` (N - 1, 2), starting IPOPT from ``guess_states`` (N, 3) and
        ``guess_commands`` (N - 1, 2)."""
        N = self.N
        solver, lbg, ubg = self._problem(len(ellipses))
        p = np.concatenate([np.ravel(x0), np.ravel(reference)] + [np.ravel(e) for e in ellipses])
        z0 = np.concatenate([np.ravel(guess_commands), np.ravel(guess_states[1:])])
        inf = np.full(3 * (N - 1), np.inf)
        lbx = np.concatenate([np.ravel(u_lo), -inf])
        ubx = np.concatenate([np.ravel(u_hi), inf])
        t0 = time.perf_counter()
        out = solver(x0=z0, p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        solve_ms = (time.perf_counter() - t0) * 1e3
        return self._solution(solver, out, x0, len(ellipses), solve_ms)

    def _solution(self, solver, out, x0, count: int, solve_ms: float) -> MpcSolution:
        N = self.N
        stats = solver.stats()
        z = np.asarray(out["x"]).ravel()
        commands = z[:2 * (N - 1)].reshape(N - 1, 2)
        states = np.vstack([np.ravel(x0), z[2 * (N - 1):].reshape(N - 1, 3)])
        rows = np.asarray(out["g"]).ravel()[self._barrier_offset():].reshape(count, N - 1)
        lam = np.asarray(out["lam_g"]).ravel()[self._barrier_offset():]
        word = stats["return_status"]
        return MpcSolution(states, commands, bool(stats["success"]), _STATUS.get(word, _core.QpStatus.PRIMAL_INFEASIBLE),
                           word, float(out["f"]), int(stats["iter_count"]), solve_ms,
                           int(np.sum(np.abs(lam) > 1e-6)), rows)

    def _barrier_offset(self) -> int:
        return 3 * (self.N - 1) + 2 * (self.N - 2)

    def _problem(self, count: int):
        if count not in self._problems:
            self._problems[count] = self._build(count)
        return self._problems[count]

    def _build(self, count: int):
        """The NLP with ``count`` ellipses: IPOPT over z = (u_0 .. u_{N-2}, x_1 .. x_{N-1})."""
        ca, s, N = self.ca, self.settings, self.N
        U = ca.SX.sym("u", 2, N - 1)
        X1 = ca.SX.sym("x", 3, N - 1)
        x0 = ca.SX.sym("x0", 3)
        ref = ca.SX.sym("ref", 3, N)
        ell = ca.SX.sym("ell", ELLIPSE_PARAMETERS, N * count)
        X = ca.horzcat(x0, X1)
        g_dyn = [X[:, i + 1] - X[:, i] - s.step * ca.vertcat(U[0, i] * ca.cos(X[2, i]), U[0, i] * ca.sin(X[2, i]),
                                                             U[1, i]) for i in range(N - 1)]
        g_rate = [U[:, i + 1] - U[:, i] for i in range(N - 2)]
        g_cbf = [self._barrier(X[:, i + 1], ell[:, j * N + i + 1]) - (1.0 - s.gamma) * self._barrier(X[:, i],
                 ell[:, j * N + i]) for j in range(count) for i in range(N - 1)]
        nlp = {"x": ca.vertcat(ca.vec(U), ca.vec(X1)), "p": ca.vertcat(x0, ca.vec(ref), ca.vec(ell)),
               "f": self._objective(X, U, ref), "g": ca.vertcat(*g_dyn, *g_rate, *g_cbf)}
        options = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": s.ipopt_max_iter, "max_cpu_time": s.ipopt_max_cpu_time,
            "acceptable_tol": s.ipopt_acceptable_tol, "acceptable_obj_change_tol": s.ipopt_acceptable_tol}}
        solver = ca.nlpsol(f"mpc_cbf_{count}", "ipopt", nlp, options)
        rate = np.tile(self.rate_limit, N - 2)
        lbg = np.concatenate([np.zeros(3 * (N - 1)), -rate, np.zeros(count * (N - 1))])
        ubg = np.concatenate([np.zeros(3 * (N - 1)), rate, np.full(count * (N - 1), np.inf)])
        return solver, lbg, ubg

    def _objective(self, X, U, ref):
        ca, s, N = self.ca, self.settings, self.N
        cost = 0
        for i in range(N):
            q = ca.DM([s.q_position + i * s.q_position_growth] * 2 + [s.q_heading + i * s.q_heading_growth])
            cost += s.stage_weight * ca.sumsqr(ca.sqrt(q) * (X[:, i] - ref[:, i]))
        r = ca.DM([s.r_v, s.r_omega])
        for i in range(N - 1):
            cost += ca.sumsqr(ca.sqrt(r) * U[:, i])
        q_t = ca.DM([s.q_position, s.q_position, s.q_heading])
        return cost + s.terminal_weight * ca.sumsqr(ca.sqrt(q_t) * (X[:, N - 1] - ref[:, N - 1]))

    def _barrier(self, x, e):
        """h(x, e) [m]: -d_safe on the ellipse's boundary, growing outwards as the distance
        to it along the minor axis (and as b / a times the distance along the major axis)."""
        ca = self.ca
        dx, dy = x[0] - e[0], x[1] - e[1]
        return e[5] * (ca.sqrt(e[2] * dx**2 + 2.0 * e[3] * dx * dy + e[4] * dy**2) - 1.0) - self.safe_distance
