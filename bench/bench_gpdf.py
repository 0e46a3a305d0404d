"""GPDF benchmarks: C++ (through memnav's Python API) against the JAX reference (jit,
float64, warmed up), on the same inputs in the same run. Pinned to one core.

    .venv/bin/python bench/bench_gpdf.py [--quick]

The C++ core alone (no Python) is timed by build/cpp/cpp/apps/memnav_bench_gpdf, which
also reports the Cholesky floor.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import memnav
from memnav.reference import gpdf_jax


def ellipse(n: int) -> np.ndarray:
    a = 2 * np.pi * np.arange(n) / n
    return np.stack([1.5 * np.cos(a), 0.8 * np.sin(a)], axis=1)


def timed(fn, repeats: int) -> np.ndarray:
    out = np.empty(repeats)
    for i in range(repeats):
        t0 = time.perf_counter()
        fn()
        out[i] = (time.perf_counter() - t0) * 1e6
    return out


def fmt(samples: np.ndarray) -> str:
    return f"{np.median(samples):.2f} | {np.percentile(samples, 99):.2f}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    repeats = 300 if args.quick else 2000
    import jax

    block = jax.block_until_ready
    print(f"memnav {memnav.__version__}, jax {jax.__version__} (CPU, float64, jit), one core\n")

    print("| fit | C++ median [us] | C++ p99 [us] | JAX median [us] | JAX p99 [us] | JAX / C++ |")
    print("|---|---|---|---|---|---|")
    for n in (50, 100, 200, 400):
        pts = ellipse(n)
        jpts = jax.numpy.asarray(pts)
        block(gpdf_jax._solve(jpts, 0.2, 1e-6))
        reps = repeats if n <= 200 else repeats // 5
        ours = timed(lambda: memnav.Gpdf(pts), reps)
        ref = timed(lambda: block(gpdf_jax._solve(jpts, 0.2, 1e-6)), reps)
        print(f"| n_s = {n} | {fmt(ours)} | {fmt(ref)} | {np.median(ref) / np.median(ours):.1f}x |")

    print("\n| distance + gradient, n_s = 100 | C++ median [us/query] | C++ p99 | JAX median [us/query] | JAX p99 | JAX / C++ |")
    print("|---|---|---|---|---|---|")
    pts = ellipse(100)
    field = memnav.Gpdf(pts)
    ref = gpdf_jax.fit(field.points)
    rng = np.random.default_rng(0)
    for m in (1, 400):
        q = rng.uniform(-4, 4, (m, 2))
        jq = jax.numpy.asarray(q)
        block(gpdf_jax.distance_and_gradient(ref, jq))
        if m == 1:
            ours = timed(lambda: field.core.distance_gradient_batch(q), repeats * 5)
        else:
            ours = timed(lambda: field.core.distance_gradient_batch(q), repeats) / m
        theirs = timed(lambda: block(gpdf_jax.distance_and_gradient(ref, jq)), repeats) / m
        label = "single query" if m == 1 else f"batch of {m}, per query"
        print(f"| {label} | {fmt(ours)} | {fmt(theirs)} | {np.median(theirs) / np.median(ours):.1f}x |")

    print("\n| cycle: fit 10 fields of n_s = 100, then 40 distance+gradient queries on each (400) "
          "| C++ median [us] | C++ p99 | JAX median [us] | JAX p99 | JAX / C++ |")
    print("|---|---|---|---|---|---|")
    sets = [ellipse(100) + rng.uniform(-5, 5, 2) for _ in range(10)]
    queries = [rng.uniform(-6, 6, (40, 2)) for _ in range(10)]
    jsets = [jax.numpy.asarray(s) for s in sets]
    jqueries = [jax.numpy.asarray(q) for q in queries]

    def cycle_cpp():
        for s, q in zip(sets, queries):
            memnav.Gpdf(s).core.distance_gradient_batch(q)

    def cycle_jax():
        out = []
        for s, q in zip(jsets, jqueries):
            w = gpdf_jax._solve(s, 0.2, 1e-6)
            out.append(gpdf_jax.distance_and_gradient(gpdf_jax.GpdfJax(s, w, 0.2, 0.0), q))
        block(out)

    cycle_jax()
    ours = timed(cycle_cpp, repeats // 2)
    theirs = timed(cycle_jax, repeats // 2)
    print(f"| 10 fits + 400 queries | {fmt(ours)} | {fmt(theirs)} | {np.median(theirs) / np.median(ours):.1f}x |")


if __name__ == "__main__":
    main()
