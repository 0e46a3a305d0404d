"""How fast `memnav bench` runs a table, against a plain serial loop, in one run.

    .venv/bin/python bench/bench_table.py                      # 2 methods x 2 scenarios x 1 seed, fusion
    .venv/bin/python bench/bench_table.py --jobs 4 --ray       # also 4 workers, and the Ray backend
    .venv/bin/python bench/bench_table.py --methods memnav mcbf cbf --scenarios H1 H6 W1 --seeds 2
    .venv/bin/python bench/bench_table.py --methods all --scenarios all --seeds 5 --perception sim-truth \
        --timeout 120 --no-serial-bench                        # the whole table, as docs/bench.md has it

The same episodes (``memnav.bench.make_plan``) run four ways: a plain loop over
``run_episode`` in this process (the reference), ``run_bench`` serially (its own cost:
trajectory files, episodes.jsonl, tables and figure), ``run_bench`` with a process pool
of ``--jobs`` workers (``--no-serial-bench`` leaves out the serial ``run_bench``, which on
a whole table only repeats the loop's hours), and with ``--ray`` as tasks on a local Ray instance of that many
CPUs. Each table-run also starts the workers and writes the outputs, so its wall time is
what a user waits. The episodes must come out the same every way (the seeds are in the
tasks); the script says whether they do.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time

from memnav.bench import make_plan, run_bench
from memnav.config import MemnavConfig
from memnav.sim.runner import run_episode

TIMING = {"wall_s", "control_step_ms", "scan_ms", "route_plan_ms", "perception_ms"}


def serial_loop(plan) -> tuple[float, dict]:
    """The plan's episodes one after the other with nothing else: wall time [s] and metrics by key."""
    t0 = time.perf_counter()
    out = {}
    for task in plan.tasks:
        episode = run_episode(task.source.load(), task.scenario, method=task.method, seed=task.seed,
                              config=task.config, people=task.people, perception=task.perception)
        out[task.key] = episode.metrics
    return time.perf_counter() - t0, out


def table_run(plan, out: str, **kwargs) -> tuple[float, dict]:
    """``run_bench`` into a fresh folder: wall time [s] and lines by key."""
    t0 = time.perf_counter()
    result = run_bench(plan, out, progress=False, **kwargs)
    return time.perf_counter() - t0, {(r["world"], r["scenario"], r["method"], r["perception"], r["seed"]): r
                                      for r in result.records}


def untimed(metrics: dict, keys) -> dict:
    """The ``keys`` of ``metrics`` (nested dicts too) without the wall-clock times."""
    return {k: untimed(metrics[k], metrics[k]) if isinstance(metrics[k], dict) else metrics[k]
            for k in keys if k not in TIMING}


def same_value(a, b) -> bool:
    """Equal, with NaN equal to NaN (a metric undefined in both)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_value(a[k], b[k]) for k in a)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def differing(reference: dict, other: dict) -> list:
    """The episodes whose metrics, wall-clock times aside, differ from the reference's (or
    that one side lacks), each with the names of the metrics that differ."""
    out = [(key, ["missing"]) for key in reference.keys() ^ other.keys()]
    for key in reference.keys() & other.keys():
        ref, oth = untimed(reference[key], reference[key]), untimed(other[key], reference[key])
        names = [k for k in ref if not same_value(ref[k], oth.get(k))]
        if names:
            out.append((key, names))
    return sorted(out, key=str)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--methods", nargs="+", default=["memnav", "mcbf"], help="method names, or all")
    parser.add_argument("--scenarios", nargs="+", default=["H6", "W1"], help="scenario ids, or all")
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--perception", default="fusion")
    parser.add_argument("--timeout", type=float, default=20.0, help="episode timeout [s] (default: %(default)s)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--ray", action="store_true", help="also the Ray backend on a local instance")
    parser.add_argument("--no-serial-bench", action="store_true", help="leave out memnav bench --jobs 1")
    args = parser.parse_args()
    methods = None if args.methods == ["all"] else args.methods  # make_plan's None: every one
    scenarios = None if args.scenarios == ["all"] else args.scenarios
    config = MemnavConfig().replace("sim.timeout", args.timeout)
    with tempfile.TemporaryDirectory() as tmp:
        plan = make_plan(methods=methods, scenario_ids=scenarios, seeds=args.seeds,
                         perception=args.perception, config=config, out=tmp)
        n = len(plan.tasks)
        names = (lambda attr: " ".join(dict.fromkeys(getattr(t, attr) for t in plan.tasks)))
        print(f"{n} episodes: {names('method')} x {names('scenario')} x {args.seeds} seed(s), "
              f"--perception {args.perception}, --timeout {args.timeout:g} s, {os.cpu_count()} CPUs, load average "
              f"{os.getloadavg()[0]:.1f}\n")
        loop_s, reference = serial_loop(plan)
        rows = [("serial loop over run_episode", loop_s, True)]
        runs = [] if args.no_serial_bench else [("memnav bench --jobs 1", {"jobs": 1})]
        runs.append((f"memnav bench --jobs {args.jobs}", {"jobs": args.jobs}))
        if args.ray:
            runs.append((f"memnav bench --backend ray --jobs {args.jobs}", {"jobs": args.jobs, "backend": "ray"}))
        for k, (name, kwargs) in enumerate(runs):
            out = os.path.join(tmp, f"run{k}")
            plan_k = make_plan(methods=methods, scenario_ids=scenarios, seeds=args.seeds,
                               perception=args.perception, config=config, out=out)
            wall, lines = table_run(plan_k, out, **kwargs)
            diff = differing(reference, lines)
            rows.append((name, wall, not diff))
            for key, names in diff[:10]:
                print(f"{name}: {key} differs from the serial loop in {', '.join(names)}")
    load = os.getloadavg()[0]
    shared = " (more than the CPUs: other work shared them)" if load > os.cpu_count() else ""
    print(f"load average at the end: {load:.1f}{shared}\n")
    print("| run | episodes | wall [s] | episodes / s | speed-up over the serial loop | same episodes |")
    print("|---|---|---|---|---|---|")
    for name, wall, same in rows:
        print(f"| {name} | {n} | {wall:.1f} | {n / wall:.2f} | {loop_s / wall:.2f}x | {'yes' if same else 'NO'} |")


if __name__ == "__main__":
    main()
