"""Control step benchmark: stage selection + guidance + QP with 10 environment GPDFs of
n_s = 100 and 10 people (circles), at 400 robot states. Prints median and p99 of the
step and of the QP alone (timed inside the C++ step). Pinned to one core.

    .venv/bin/python bench/bench_control.py
"""

from __future__ import annotations

import os

import numpy as np

from memnav import _core


def scene(rng):
    fields = _core.FieldSet()
    cfg = _core.GpdfConfig()
    for k in range(10):
        centre = rng.uniform(-6, 6, 2)
        a = np.linspace(0, 2 * np.pi, 100, endpoint=False)
        pts = centre + np.stack([0.8 * np.cos(a), 0.4 * np.sin(a)], 1) @ np.array([[np.cos(k), -np.sin(k)], [np.sin(k), np.cos(k)]])
        fields.add_gpdf(_core.FieldKind.ENVIRONMENT, k, pts, 2 * np.pi * 0.6, np.zeros(2), cfg)
    for k in range(10):
        fields.add_circle(_core.Track(100 + k, rng.uniform(-6, 6, 2), rng.uniform(-1, 1, 2), 0.3))
    return fields


def main():
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rng = np.random.default_rng(0)
    fields = scene(rng)
    ctrl = _core.McbfController(_core.ControllerConfig())
    total, qp, stages = [], [], []
    for _ in range(400):
        # States with at least 0.3 m of clearance to every field.
        while True:
            x, y = rng.uniform(-6, 6, 2)
            if min(e.field.distance(np.array([x, y])) for e in fields.entries) > 0.3:
                break
        out = ctrl.step(_core.UnicycleState(x, y, rng.uniform(-np.pi, np.pi)), _core.Command(0.5, 0.0),
                        np.array([8.0, 8.0]), fields)
        total.append(out.total_us)
        qp.append(out.solve_us)
        stages.append(str(out.stage).split(".")[-1])
    print("| 10 GPDFs (n_s 100) + 10 circles | median [us] | p99 [us] | target median [us] |")
    print("|---|---|---|---|")
    print(f"| control step (stage + guidance + QP) | {np.median(total):.1f} | {np.percentile(total, 99):.1f} | 100 |")
    print(f"| QP alone | {np.median(qp):.1f} | {np.percentile(qp, 99):.1f} | 10 |")
    print(f"\nstages over the 400 states: { {s: stages.count(s) for s in set(stages)} }")


if __name__ == "__main__":
    main()
