"""Simulator and closed-loop benchmarks, one core.

    .venv/bin/python bench/bench_sim.py            # LiDAR and closed-loop step timing
    .venv/bin/python bench/bench_sim.py --perception fusion   # the navigator's own perception (default: sim-truth)

Every scenario and method over seeds is `memnav bench` (docs/bench.md).

LiDAR: one 16 x 1024 scan in the hospital with the scenario's 20 people, at 200 poses along
H1's reference path, the people as single cylinders and as a torso on two legs
(sim.person_legs), and on legs swept over the period while turning (sim.lidar_sweep), with
the cost of de-skewing that sweep; the reference is the same scan from the pure-numpy 2.5-D caster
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


def _turning(pose) -> list:
    """The sensor's poses over one 0.1 s sweep from ``pose`` (x, y, yaw), driving at 0.5 m/s
    and turning at 2 rad/s, at the runner's two control steps."""
    x, y, yaw = pose
    out = [_core.Pose2(np.array([x, y]), yaw)]
    for _ in range(2):
        s = _core.unicycle_step(_core.UnicycleState(*out[-1].position, out[-1].yaw), _core.Command(0.5, 2.0), 0.05)
        out.append(_core.Pose2(np.array([s.x, s.y]), s.theta))
    return out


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
    velocities = [w.state(0.0)[1] for w in walkers for _ in range(3)]
    swept = timed(lambda p: lidar.sweep(world.geometry, legs, velocities, _turning(p), 0.1, rng), poses)
    scan = lidar.sweep(world.geometry, legs, velocities, _turning(poses[0]), 0.1, rng)
    fraction = np.asarray(scan.time) / 0.1
    start = _core.Pose2(np.array([-0.05, 0.0]), -0.2)
    deskew = timed(lambda _: _core.deskew(scan.points, fraction, start), range(200))
    raster = RasterLidar(read_ros_map(load_world("hospital").map_yaml))
    ref = timed(lambda p: raster.scan(*p), poses[:50])
    print("| 16 x 1024 scan, hospital | median [ms] | p99 [ms] | median / ours | target |")
    print("|---|---|---|---|---|")
    print(f"| memnav C++ caster (prisms with heights, 20 people as cylinders) | {np.median(ours):.2f} | "
          f"{np.percentile(ours, 99):.2f} | 1.0x | <= 5 ms |")
    print(f"| memnav C++ caster, the 20 people on two legs each | {np.median(ours_legs):.2f} | "
          f"{np.percentile(ours_legs, 99):.2f} | {np.median(ours_legs) / np.median(ours):.1f}x | <= 2 ms |")
    print(f"| the same swept over 0.1 s, turning at 2 rad/s, the people walking | {np.median(swept):.2f} | "
          f"{np.percentile(swept, 99):.2f} | {np.median(swept) / np.median(ours):.1f}x | |")
    print(f"| de-skewing that sweep (`_core.deskew`) | {np.median(deskew):.2f} | {np.percentile(deskew, 99):.2f} | "
          f"{np.median(deskew) / np.median(ours):.1f}x | |")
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
