"""A long run in one process: the built-in scenarios back to back, with people, one
navigator reset between them, until a given simulated time has passed.

    .venv/bin/python bench/soak.py [--minutes 60] [--perception sim-truth] [--out soak.png]

After each episode it records the median and p99 of that episode's control calls, and the
process's resident memory (RSS) once the episode's records are dropped and the navigator
is reset (what stays then is what a leak would grow), and prints a table; the picture
(``--out``) shows both against the simulated time. After the first tenth of the run (the
warm-up: caches, the allocator's arenas) memory counts as flat when the least-squares
line through it rises by at most 5 % of its mean over the rest of the run: from one
episode to the next it moves by more than that, as the allocator keeps or returns what
the last episode's grid and records freed, and a leak shows as the trend. The control time counts as flat when the
last fifth's median is within 25 % of the median over the episodes after warm-up.
"""

from __future__ import annotations

import argparse
import gc
import os
import time
from itertools import count

import numpy as np

from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld

SCENARIOS = [("hospital", s) for s in ("H1", "H2", "H3", "H4", "H5", "H6")] + [("warehouse", "W1"), ("warehouse", "W2")]


def rss_mb() -> float:
    """The process's resident memory [MB], from /proc (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1e6


def soak(minutes: float, perception: str) -> list[dict]:
    """Episodes back to back until ``minutes`` of simulated time; one record per episode."""
    worlds = {name: SimWorld.builtin(name) for name in {w for w, _ in SCENARIOS}}
    records, simulated, navigator, t0 = [], 0.0, None, time.perf_counter()
    for k in count():
        if simulated >= 60.0 * minutes:
            return records
        world, scenario = SCENARIOS[k % len(SCENARIOS)]
        ep = run_episode(worlds[world], scenario, seed=k // len(SCENARIOS), perception=perception,
                         navigator=navigator)
        navigator = ep.navigator
        simulated += ep.metrics["steps"] * ep.dt
        record = {"episode": k, "scenario": scenario, "seed": k // len(SCENARIOS), "simulated_s": simulated,
                  "success": ep.metrics["success"], "control_median_ms": float(np.median(ep.step_ms)),
                  "control_p99_ms": float(np.percentile(ep.step_ms, 99))}
        del ep
        navigator.reset()
        gc.collect()
        records.append(record | {"wall_s": time.perf_counter() - t0, "rss_mb": rss_mb()})
        r = records[-1]
        print(f"| {k} | {scenario} s{r['seed']} | {simulated / 60:.1f} | {r['wall_s']:.0f} | {r['rss_mb']:.1f} | "
              f"{r['control_median_ms']:.3f} / {r['control_p99_ms']:.3f} | {'yes' if r['success'] else 'no'} |",
              flush=True)


def verdict(records: list[dict]) -> str:
    """Whether memory and control time stayed flat after the warm-up (see the docstring)."""
    after = [r for r in records if r["simulated_s"] >= 0.1 * records[-1]["simulated_s"]]
    minutes = np.array([r["simulated_s"] / 60 for r in after])
    rss = np.array([r["rss_mb"] for r in after])
    slope = np.polyfit(minutes, rss, 1)[0] if len(after) > 1 else 0.0
    growth = slope * (minutes[-1] - minutes[0]) / rss.mean()
    control = np.array([r["control_median_ms"] for r in after])
    trend = np.median(control[-max(1, len(control) // 5):]) / np.median(control) - 1.0
    return (f"memory after warm-up {rss.min():.1f}-{rss.max():.1f} MB, mean {rss.mean():.1f} MB, its trend "
            f"{slope:+.3f} MB/min ({100 * growth:+.1f} % over the run): {'flat' if abs(growth) <= 0.05 else 'NOT flat'}; "
            f"control median over the last fifth {100 * trend:+.1f} % against the run: "
            f"{'flat' if abs(trend) <= 0.25 else 'NOT flat'}")


def picture(records: list[dict], path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    minutes = [r["simulated_s"] / 60 for r in records]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(minutes, [r["rss_mb"] for r in records], "o-")
    top.set_ylabel("resident memory [MB]")
    top.set_title("soak: the scenarios back to back, one navigator reset between them")
    bottom.plot(minutes, [r["control_median_ms"] for r in records], "o-", label="median")
    bottom.plot(minutes, [r["control_p99_ms"] for r in records], "s--", label="p99")
    bottom.set_ylabel("control call per episode [ms]")
    bottom.set_xlabel("simulated time [min]")
    bottom.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--minutes", type=float, default=60.0, help="simulated time to run [min]")
    parser.add_argument("--perception", default="sim-truth", choices=["sim-truth", "lidar", "fusion"])
    parser.add_argument("--out", default="soak.png", help="the picture")
    args = parser.parse_args()
    print("| episode | scenario | simulated [min] | wall [s] | RSS [MB] | control median / p99 [ms] | reached |")
    print("|---|---|---|---|---|---|---|")
    records = soak(args.minutes, args.perception)
    picture(records, args.out)
    print(verdict(records))
