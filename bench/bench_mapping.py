"""Mapping benchmarks: integrate(), scene extraction, and cost/memory against explored area.

Prints markdown tables (median, p99, ratio to the reference measured in the same run).
Pinned to one core. Run from the repository root after scripts/setup.sh:

    .venv/bin/python bench/bench_mapping.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import memnav
from memnav.config import GridConfig
from memnav.io import load_ros_map, read_ros_map
from memnav.reference.grid_numpy import NumpyGrid
from memnav.sim import RasterLidar
from memnav.sim.scenarios import load_world


def timed(fn, repeats: int) -> np.ndarray:
    """Wall time of each call [ms]."""
    out = np.empty(repeats)
    for i in range(repeats):
        t0 = time.perf_counter()
        fn(i)
        out[i] = (time.perf_counter() - t0) * 1e3
    return out


def row(name, samples_ms, target_ms=None, reference_ms=None):
    med, p99 = np.median(samples_ms), np.percentile(samples_ms, 99)
    target = f"{target_ms:g}" if target_ms else "-"
    verdict = ("yes" if med <= target_ms else "NO") if target_ms else "-"
    ref = f"{np.median(reference_ms) / med:.0f}x" if reference_ms is not None else "-"
    return f"| {name} | {med:.3f} | {p99:.3f} | {target} | {verdict} | {ref} |"


HEADER = ["| case | median [ms] | p99 [ms] | target [ms] | met | reference / ours |", "|---|---|---|---|---|---|"]


def hospital_scans(n_scans: int, channels: int = 32, rays: int = 1024):
    """32 x 1024 scans along scenario H1's reference path, with 4 mm range noise."""
    world = load_world("hospital")
    truth = read_ros_map(world.map_yaml)
    lidar = RasterLidar(truth, channels=channels, horizontal_rays=rays, range_noise=0.004, seed=3,
                        vertical_fov=(np.radians(-22.5), np.radians(22.5)))
    from memnav.geometry import sample_path

    poses = sample_path(world.scenario("H1").reference_path, 0.1)
    poses = poses[np.linspace(0, len(poses) - 1, n_scans).astype(int)]
    scans = [lidar.scan(*p) for p in poses]
    sensors = [memnav.pose_matrix(p[0], p[1], 0.5, p[2]) for p in poses]
    return scans, sensors


# The grid's two clearing rules: the planar rule of a robot 0.5 m tall
# (bench/short_robot.yaml), and the defaults' column rule, 4 slabs to 1 m.
RULES = {"planar rule": {"z_max": 0.7, "z_slabs": 1}, "column rule, 4 slabs to 1 m": {}}


def bench_integrate(repeats: int, scans: list, sensors: list, rule: str):
    cfg = GridConfig(**RULES[rule])
    grid = memnav.OccupancyGrid(cfg)
    for s, p in zip(scans, sensors):  # warm: tiles allocated, caches primed
        grid.integrate(s, p)
    ours = timed(lambda i: grid.integrate(scans[i % len(scans)], sensors[i % len(sensors)]), repeats)
    ref_grid = NumpyGrid(cfg, -600, -900, 1200, 1200)
    ref = timed(lambda i: ref_grid.integrate(scans[i % len(scans)], sensors[i % len(sensors)]), max(5, repeats // 100))
    points = np.median([len(s) for s in scans])
    return row(f"integrate, {rule}, 32x1024 scan of the hospital ({points:.0f} returns), 0.05 m", ours, 1.0, ref)


def bench_scene(repeats: int):
    from skimage import measure
    from sklearn.cluster import DBSCAN

    world = load_world("hospital")
    grid = load_ros_map(world.map_yaml)  # the full map: every piece of furniture, as cluttered as it gets
    extractor = memnav.SceneExtractor(memnav.SceneConfig(r_proc=5.0))
    robots = [(-8.5, -12.0), (-9.0, 4.0), (9.5, -20.0), (0.0, -4.0)]  # wards with beds, a room, the centre block
    ours = timed(lambda i: extractor.extract(grid, robots[i % len(robots)]), repeats)
    scene = extractor.extract(grid, robots[0])

    def reference(i):
        x, y = robots[i % len(robots)]
        cx, cy = grid.cell_of(x, y)
        reach = 101
        box = memnav._core.CellBox(cx - reach, cy - reach, cx + reach, cy + reach)
        occ = grid.to_array(box).logodds > grid.config.l_thr
        yy, xx = np.mgrid[0:occ.shape[0], 0:occ.shape[1]]
        occ &= np.hypot(xx - reach, yy - reach) * grid.resolution <= 5.0
        pts = np.argwhere(occ)
        labels = DBSCAN(eps=extractor.eps / grid.resolution, min_samples=3).fit(pts).labels_
        for k in range(labels.max() + 1):
            mask = np.zeros_like(occ)
            mask[tuple(pts[labels == k].T)] = True
            measure.find_contours(np.pad(mask.astype(float), 1), 0.5)

    ref = timed(reference, max(4, repeats // 50))
    name = (f"scene, r_proc 5 m, hospital wards ({scene.stats.occupied_cells} occupied cells, "
            f"{scene.stats.clusters} clusters)")
    return row(name, ours, 1.0, ref) + "\n" + "(scene reference: scikit-learn DBSCAN + scikit-image contours, no split or resampling)"


def synthetic_room_scan(rng, rays=1024, channels=32):
    """Returns at 2-9 m around the sensor, in the height band: a room-like scan."""
    bearings = np.linspace(-np.pi, np.pi, rays, endpoint=False)
    walls = 2.0 + 7.0 * (0.5 + 0.5 * np.sin(3 * bearings + rng.uniform(0, 6)))
    r = np.tile(walls, channels)
    z = np.repeat(np.linspace(-0.3, 0.9, channels), rays)
    b = np.tile(bearings, channels)
    return np.stack([r * np.cos(b), r * np.sin(b), z], axis=1)


def bench_area(repeats: int):
    """Explore squares of 20 and 200 m by scanning on an 8 m lattice, then time the same
    update at the centre of each, alternating between the two grids so that machine noise
    falls on both alike."""
    rng = np.random.default_rng(0)
    probe = synthetic_room_scan(rng)
    sensor = memnav.pose_matrix(0.3, 0.2, 0.5, 0.0)
    grids = {}
    for side in (20.0, 200.0):
        grid = memnav.OccupancyGrid()
        xs = np.arange(-side / 2 + 4.0, side / 2 - 3.9, 8.0)
        for x in xs:
            for y in xs:
                grid.integrate(synthetic_room_scan(rng), memnav.pose_matrix(x, y, 0.5, rng.uniform(-np.pi, np.pi)))
        grids[side] = grid
    costs = {side: np.empty(repeats) for side in grids}
    for i in range(repeats):
        for side, grid in grids.items():
            t0 = time.perf_counter()
            grid.integrate(probe, sensor)
            costs[side][i] = (time.perf_counter() - t0) * 1e3
    lines = []
    for side, grid in grids.items():
        allocated = grid.num_tiles * _core_tile_side(grid) ** 2
        cost = costs[side]
        lines.append(f"| {side:.0f} x {side:.0f} m | {np.median(cost):.3f} | {np.percentile(cost, 99):.3f} | "
                     f"{grid.num_tiles} | {allocated:.0f} | {grid.memory_bytes / 1e6:.1f} | "
                     f"{grid.memory_bytes / allocated:.0f} |")
    ratio_cost = np.median(costs[200.0]) / np.median(costs[20.0])
    ratio_mem = grids[200.0].memory_bytes / grids[20.0].memory_bytes
    return "\n".join([
        "| explored square | update median [ms] | p99 [ms] | tiles | allocated [m^2] | memory [MB] | bytes per m^2 |",
        "|---|---|---|---|---|---|---|", *lines, "",
        f"update cost 200 m / 20 m: {ratio_cost:.2f} (target 0.8 to 1.2); memory 200 m / 20 m: {ratio_mem:.0f} "
        "(scans reach 10 m past the lattice, so the allocated areas are about (20+20)^2 and (200+20)^2 m^2)"])


def _core_tile_side(grid) -> float:
    """Tile side [m]."""
    return memnav._core.OccupancyGrid.tile_size * grid.resolution


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    repeats = 200 if args.quick else 1000
    print(f"memnav {memnav.__version__}, {platform.processor() or platform.machine()}, one core, {repeats} repeats\n")
    print("\n".join(HEADER))
    scans, sensors = hospital_scans(40)
    for rule in RULES:
        print(bench_integrate(repeats, scans, sensors, rule))
    print(bench_scene(repeats // 2))
    print()
    print(bench_area(repeats // 2))


if __name__ == "__main__":
    main()
