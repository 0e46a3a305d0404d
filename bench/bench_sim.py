"""Simulator and closed-loop benchmarks, one core.

    .venv/bin/python bench/bench_sim.py            # LiDAR and closed-loop step timing
    .venv/bin/python bench/bench_sim.py --perception fusion   # the navigator's own perception (default: sim-truth)

Every scenario and method over seeds is `memnav bench` (docs/bench.md).

LiDAR: one 16 x 1024 scan in the hospital with the scenario's 20 people, at 200 poses along
H1's reference path, the people as single cylinders and as a torso on two legs
(sim.person_legs); the reference is the same scan from the pure-numpy 2.5-D caster
(memnav.sim.RasterLidar, walls only, no people or heights) measured in the same run.
Closed loop: every 20 Hz step of scenario H6 with people (control, plus LiDAR, grid, scene
and fields every second step), as wall time per simulated second.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from memnav import _core
from memnav.config import MemnavConfig
from memnav.io.ros_map import read_ros_map
from memnav.geometry import sample_path
from memnav.sim.people import walkers_for
from memnav.sim.raster_lidar import RasterLidar
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld
from memnav.sim.scenarios import load_world


def timed(fn, items):
    out = []
    for it in items:
        t0 = time.perf_counter()
        fn(it)
        out.append((time.perf_counter() - t0) * 1e3)
    return np.asarray(out)


def lidar_table():
    world = SimWorld.builtin("hospital")
    sc = world.scenario("H1")
    path = sample_path(sc.reference_path, 0.1)
    poses = path[::max(1, len(path) // 200)][:200]
    walkers = walkers_for(sc.humans, 0)
    sim = MemnavConfig().replace("sim.person_legs", True).sim
    cylinders = [c for w in walkers for c in w.cylinders(0.0, sim.person_height)]
    legs = [c for w in walkers for c in w.cylinders(0.0, sim.person_height, sim.person_body_config())]
    lidar = _core.Lidar(_core.LidarConfig())
    rng = _core.Rng(0)
    ours = timed(lambda p: lidar.scan(world.geometry, cylinders, np.array(p[:2]), p[2], rng), poses)
    ours_legs = timed(lambda p: lidar.scan(world.geometry, legs, np.array(p[:2]), p[2], rng), poses)
    raster = RasterLidar(read_ros_map(load_world("hospital").map_yaml))
    ref = timed(lambda p: raster.scan(*p), poses[:50])
    print("| 16 x 1024 scan, hospital | median [ms] | p99 [ms] | median / ours | target |")
    print("|---|---|---|---|---|")
    print(f"| memnav C++ caster (prisms with heights, 20 people as cylinders) | {np.median(ours):.2f} | "
          f"{np.percentile(ours, 99):.2f} | 1.0x | <= 5 ms |")
    print(f"| memnav C++ caster, the 20 people on two legs each | {np.median(ours_legs):.2f} | "
          f"{np.percentile(ours_legs, 99):.2f} | {np.median(ours_legs) / np.median(ours):.1f}x | <= 2 ms |")
    print(f"| numpy 2.5-D raster caster (walls only) | {np.median(ref):.2f} | {np.percentile(ref, 99):.2f} | "
          f"{np.median(ref) / np.median(ours):.1f}x | |")


def loop_table(perception):
    world = SimWorld.builtin("hospital")
    t0 = time.perf_counter()
    ep = run_episode(world, "H6", seed=0, perception=perception)
    wall = time.perf_counter() - t0
    sim_time = ep.metrics["steps"] * ep.dt
    per_step = wall / max(1, ep.metrics["steps"]) * 1e3
    print(f"\n| closed loop, hospital H6 with 20 people, --perception {perception} | value |")
    print("|---|---|")
    print(f"| whole step (control; LiDAR + grid + scene + fields every 2nd step), mean | {per_step:.2f} ms (target <= 5) |")
    print(f"| control call, median / p99 | {ep.metrics['control_step_ms']['median']:.3f} / "
          f"{ep.metrics['control_step_ms']['p99']:.3f} ms |")
    print(f"| perception update (grid, scene, fields, route plan), median / p99 | "
          f"{ep.metrics['scan_ms']['median']:.2f} / {ep.metrics['scan_ms']['p99']:.2f} ms |")
    print(f"| of which the route plan (every 0.5 s), median / p99 | {ep.metrics['route_plan_ms']['median']:.2f} / "
          f"{ep.metrics['route_plan_ms']['p99']:.2f} ms |")
    print(f"| simulated / wall time | {sim_time:.1f} s / {wall:.1f} s = {sim_time / wall:.1f}x real time (target >= 5x) |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--perception", default="sim-truth", choices=["sim-truth", "lidar", "fusion"],
                        help="how the navigator gets the people (default: %(default)s, as in docs/sim.md)")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    lidar_table()
    loop_table(args.perception)
