"""Control step benchmark: stage selection + guidance + QP with 10 environment
GPDFs of n_s = 100 and 10 walking people (circles), at 400 robot states. Pinned to one core.

    .venv/bin/python bench/bench_control.py [--states 400]

Table 1 is timed inside the C++ step (ControlOutput.total_us and solve_us, no Python).
Table 2 solves the same recorded QPs again from Python with memnav's reused QpSolver and
with two references a user would reach for: a fresh ProxQP dense problem per solve with
proxsuite's defaults (Ruiz equilibration on), and OSQP (setup + solve). All three pay the
same Python call overhead, so the ratios compare the solvers; the last column is the
largest difference of (v, omega) from OSQP's answer.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import osqp
import proxsuite
from scipy import sparse

from memnav import _core
from memnav.eval.metrics import count_by_name


def scene(rng):
    fields = _core.FieldSet()
    cfg = _core.GpdfConfig()
    for k in range(10):
        centre = rng.uniform(-6, 6, 2)
        a = np.linspace(0, 2 * np.pi, 100, endpoint=False)
        rot = np.array([[np.cos(k), -np.sin(k)], [np.sin(k), np.cos(k)]])
        pts = centre + np.stack([0.8 * np.cos(a), 0.4 * np.sin(a)], 1) @ rot
        fields.add_gpdf(_core.FieldKind.ENVIRONMENT, k, pts, 2 * np.pi * 0.6, np.zeros(2), cfg)
    for k in range(10):
        fields.add_circle(_core.Track(100 + k, rng.uniform(-6, 6, 2), rng.uniform(-1, 1, 2), 0.3))
    return fields


def free_states(rng, fields, count):
    """Robot states with at least 0.3 m of clearance to every field, random headings."""
    states = []
    while len(states) < count:
        x, y = rng.uniform(-6, 6, 2)
        if min(e.field.distance(np.array([x, y])) for e in fields.entries) > 0.3:
            states.append(_core.UnicycleState(x, y, rng.uniform(-np.pi, np.pi)))
    return states


def timed(fn, problems):
    out = np.empty(len(problems))
    answers = []
    for i, q in enumerate(problems):
        t0 = time.perf_counter()
        answers.append(fn(q))
        out[i] = (time.perf_counter() - t0) * 1e6
    return out, answers


def proxsuite_fresh(q):
    n, m = q.hessian.shape[0], q.rows.shape[0]
    qp = proxsuite.proxqp.dense.QP(n, 0, m, True)
    qp.settings.eps_abs = 1e-8
    qp.settings.eps_rel = 0.0
    qp.init(q.hessian, q.linear, None, None, q.rows, q.row_lower, np.full(m, 1e20), q.x_lower, q.x_upper)
    qp.solve()
    return qp.results.x


def osqp_solve(q):
    n = q.hessian.shape[0]
    solver = osqp.OSQP()
    solver.setup(P=sparse.csc_matrix(q.hessian), q=q.linear, A=sparse.csc_matrix(np.vstack([q.rows, np.eye(n)])),
                 l=np.concatenate([q.row_lower, q.x_lower]),
                 u=np.concatenate([np.full(len(q.row_lower), np.inf), q.x_upper]),
                 eps_abs=1e-9, eps_rel=1e-9, max_iter=100000, polishing=True, verbose=False)
    return solver.solve(raise_error=False).x


def row(name, us, ours_us):
    return (f"| {name} | {np.median(us):.1f} | {np.percentile(us, 99):.1f} | "
            f"{np.median(us) / np.median(ours_us):.1f}x |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--states", type=int, default=400)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rng = np.random.default_rng(0)
    fields = scene(rng)
    states = free_states(rng, fields, args.states)
    ctrl = _core.McbfController(_core.ControllerConfig())
    goal, last = np.array([8.0, 8.0]), _core.Command(0.5, 0.0)
    for s in states[:50]:  # warm-up: caches, solver workspaces
        ctrl.step(s, last, goal, fields)
    outs = [ctrl.step(s, last, goal, fields) for s in states]
    total = np.array([o.total_us for o in outs])
    qp_us = np.array([o.solve_us for o in outs])
    print(f"Control step, {len(states)} states, 10 GPDFs (n_s 100) + 10 moving circles, one core, C++ timers\n")
    print("| part | median [us] | p99 [us] | target median / p99 [us] |")
    print("|---|---|---|---|")
    print(f"| step (stage + guidance + rows + QP) | {np.median(total):.1f} | {np.percentile(total, 99):.1f} | 100 / 300 |")
    print(f"| QP (feasibility test + presolve + ProxQP + polish) | {np.median(qp_us):.1f} | "
          f"{np.percentile(qp_us, 99):.1f} | 10 / - |")
    # The steps whose QP went to ProxQP: all but those the command polygon found infeasible.
    reached = np.array([o.solve_us for o in outs if o.solver_status != _core.QpStatus.PRIMAL_INFEASIBLE])
    print(f"| QP, only the steps solved by ProxQP ({len(reached)}) | {np.median(reached):.1f} | "
          f"{np.percentile(reached, 99):.1f} | |")
    stages = [str(o.stage).split(".")[-1].lower() for o in outs]
    print(f"\nstages: { {s: stages.count(s) for s in sorted(set(stages))} }; "
          f"outcomes: {count_by_name([o.outcome for o in outs], _core.ControlOutcome)}; "
          f"solver statuses: {count_by_name([o.solver_status for o in outs], _core.QpStatus)}; "
          f"CBF rows per step: median {np.median([len(o.rows) for o in outs]):.0f}, "
          f"yield rows: {sum(len(o.yield_rows) for o in outs)} in all")

    solved = [o.qp for o in outs if o.solver_status == _core.QpStatus.SOLVED]
    solver = _core.QpSolver()
    ours_us, ours = timed(lambda q: solver.solve(q).x, solved)
    ref_p_us, _ = timed(proxsuite_fresh, solved)
    ref_o_us, ref_o = timed(osqp_solve, solved)
    diff = max(float(np.abs(a[:2] - b[:2]).max()) for a, b in zip(ours, ref_o))
    print(f"\nThe {len(solved)} solved QPs again, from Python (call overhead included in all three)\n")
    print("| solver | median [us] | p99 [us] | median / ours |")
    print("|---|---|---|---|")
    print(row("memnav QpSolver (reused)", ours_us, ours_us))
    print(row("proxsuite dense, fresh per solve, defaults", ref_p_us, ours_us))
    print(row("OSQP, setup + solve", ref_o_us, ours_us))
    print(f"\nlargest |(v, omega) - OSQP's| over these QPs: {diff:.1e}")


if __name__ == "__main__":
    main()
