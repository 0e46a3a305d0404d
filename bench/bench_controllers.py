"""Control step cost of every method of Table I, in one run.

    .venv/bin/python bench/bench_controllers.py [--scenarios H6 W1] [--timeout 30] [--methods mcbf cbf]
        [--set preview.enabled=false ...]

Each method (``memnav.sim.methods.METHODS``) drives the same scenarios with people (seed
0, ground-truth tracks, so that the perception's cost stays out) for up to ``--timeout``
seconds of simulated time. Its controller's ``step`` (one control period) and
``observe`` (one scan) are timed from Python around the call, so every method pays the
same binding overhead; the table gives the median and p99 [us] over all the steps, and
the median's ratio to the paper's MCBF-QP (``mcbf``) measured in the same run. Beside
them, where the controller is C++, the step as the C++ controller times itself
(``total_us`` or ``step_us`` of its output): what a C++ control loop pays.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from memnav.config import MemnavConfig
from memnav.sim.methods import METHODS
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld

from controller_probe import ControllerProbe, probed
from setting_overrides import add_set_option, overrides_of


class _Timed(ControllerProbe):
    """A controller whose step and observe calls are timed [us]."""

    def __init__(self, inner, steps: list, observes: list, inside: list):
        super().__init__(inner)
        self.steps, self.observes, self.inside = steps, observes, inside

    def observe(self, view):
        t0 = time.perf_counter()
        self.inner.observe(view)
        self.observes.append((time.perf_counter() - t0) * 1e6)

    def step(self, pose, velocity, target, stamp):
        t0 = time.perf_counter()
        out = self.inner.step(pose, velocity, target, stamp)
        self.steps.append((time.perf_counter() - t0) * 1e6)
        own = getattr(out.diagnostics, "total_us", getattr(out.diagnostics, "step_us", None))
        if own is not None:
            self.inside.append(own)
        return out


def time_method(method: str, scenarios: list, timeout: float, overrides: dict) -> tuple[list, list, list]:
    steps, observes, inside = [], [], []
    config = MemnavConfig().with_overrides(overrides).replace("sim.timeout", timeout)
    with probed(lambda controller: _Timed(controller, steps, observes, inside)):
        for world, scenario in scenarios:
            run_episode(world, scenario, method=method, seed=0, config=config, perception="sim-truth")
    return steps, observes, inside


def percentiles(values: list) -> str:
    """'median | p99' [us], or dashes where the controller does not time itself."""
    if not values:
        return "- | -"
    return " | ".join(f"{x:.0f}" if x >= 10 else f"{x:.1f}" for x in (np.median(values), np.percentile(values, 99)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=["H6", "W1"])
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS),
                    help="methods to time; mcbf is always among them, as the ratios' reference")
    add_set_option(ap)
    args = ap.parse_args()
    overrides = overrides_of(args.set)
    worlds = {"H": SimWorld.builtin("hospital"), "W": SimWorld.builtin("warehouse")}
    scenarios = [(worlds[s[0]], s) for s in args.scenarios]
    methods = [m for m in METHODS if m in args.methods or m == "mcbf"]
    rows = {m: time_method(m, scenarios, args.timeout, overrides) for m in methods}
    base = np.median(rows["mcbf"][0])
    print(f"control step per method, {', '.join(args.scenarios)} with people, seed 0, sim-truth, "
          f"up to {args.timeout:g} s each" + (f", {overrides}" if overrides else "") + "\n")
    print("| method | steps | step median [us] | step p99 [us] | median / mcbf | C++ step median [us] | C++ step p99 [us] "
          "| observe median [us] | observe p99 [us] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for m, (steps, observes, inside) in rows.items():
        print(f"| {m} | {len(steps)} | {percentiles(steps)} | {np.median(steps) / base:.2f} | {percentiles(inside)} | "
              f"{percentiles(observes)} |")


if __name__ == "__main__":
    main()
