"""Closed-loop scenario tables of docs/control.md: each barrier form on each barrier
distance, with and without stage adaptation, on the static scenarios, and the head-on
person with and without yield rows. Kinematic unicycle at 20 Hz, radius 0.25 m, GPDFs of
the outlines.

    .venv/bin/python bench/control_scenarios.py
"""

from __future__ import annotations

import numpy as np
from tqdm import tqdm

from memnav import _core
from memnav.control import BarrierDistance, BarrierForm, ControlOutcome
from memnav.eval.control_scenarios import CORRIDOR, STATIC_SCENARIOS, min_clearance, run_head_on, run_static


def config(form, stages=True, yielding=True, distance=BarrierDistance.FIELD):
    cfg = _core.ControllerConfig()
    cfg.barrier.form = form
    cfg.barrier.distance = distance
    cfg.use_stages = stages
    cfg.yielding.enabled = yielding
    return cfg


def fallback_steps(ep):
    """Steps that took the least-violation command or braked."""
    return sum(o in (ControlOutcome.LEAST_VIOLATION, ControlOutcome.BRAKING) for o in ep.outcomes)


def static_table():
    print("| distance | form | stages | " + " | ".join(STATIC_SCENARIOS) + " |")
    print("|---|---|---|" + "---|" * len(STATIC_SCENARIOS))
    runs = [(d, f, s) for d in (BarrierDistance.FIELD, BarrierDistance.CLEARANCE)
            for f in (BarrierForm.LOOK_AHEAD, BarrierForm.HEADING_AUGMENTED) for s in (True, False)]
    for distance, form, stages in tqdm(runs, desc="static scenarios", leave=False):
        cells = []
        for name, sc in STATIC_SCENARIOS.items():
            ep, _ = run_static(name, config(form, stages, distance=distance))
            clearance = min_clearance(ep, sc.polylines)
            cells.append(f"ok {ep.steps * 0.05:.1f} s, {clearance:+.2f} m" if ep.reached else "fail")
        label = "look-ahead" if form == BarrierForm.LOOK_AHEAD else "heading-augmented"
        kind = "GPDF" if distance == BarrierDistance.FIELD else "clearance"
        print(f"| {kind} | {label} | {'on' if stages else 'off'} | " + " | ".join(cells) + " |")


def head_on_table():
    print("\n| person offset [m] | speed [m/s] | yield rows | reached, time | closest centre distance [m] "
          "(needs > 0.55) | wall clearance [m] | least-violation + braking steps |")
    print("|---|---|---|---|---|---|---|")
    cases = [(o, v, y) for y in (True, False) for o in (0.0, 0.1, -0.3) for v in (0.8, 1.2, 1.5)]
    for offset, speed, yielding in tqdm(cases, desc="head-on", leave=False):
        ep, centre, _ = run_head_on(offset, speed, config(BarrierForm.HEADING_AUGMENTED, yielding=yielding))
        reached = f"yes, {ep.steps * 0.05:.1f} s" if ep.reached else "no"
        print(f"| {offset:+.1f} | {speed} | {'on' if yielding else 'off'} | {reached} | {centre:.2f} | "
              f"{min_clearance(ep, CORRIDOR):+.2f} | {fallback_steps(ep)} |")


if __name__ == "__main__":
    static_table()
    head_on_table()
