"""People perception benchmark: the C++ perception on one core, YOLO on all.

    .venv/bin/python bench/bench_perception.py [--repeats 300] [--yolo-repeats 20] [--device cpu]

Perception: one 32 x 1024 scan (32k points) in the hospital with 20 people within 8 m,
four 640 x 480 cameras with the true person masks; the C++ PeoplePerception.update (LiDAR
branch, projection into the four cameras, cross-checks, tracker) timed by its own clock,
repeated on that scan. The reference in the same run is the obvious Python clustering of
the same band points (scipy cKDTree pairs within the tolerance, connected components):
the clustering step alone, which the C++ branch does on binned cells.
YOLO: ``UltralyticsSegmenter`` with YOLO11n-seg built from ultralytics' packaged yaml
(random weights: the time does not depend on them) on one 640 x 480 image.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from memnav import _core
from memnav.config import MemnavConfig, SimConfig
from memnav.geometry import pose_matrix
from memnav.sim.cameras import CameraRig
from memnav.sim.world import SimWorld
from memnav.vision import SimSegmenter

LIDAR_HEIGHT = 0.5


def _in_sight(world, a, b, step=0.1) -> bool:
    n = max(2, int(np.linalg.norm(b - a) / step))
    return all(world.clearance(a + (b - a) * k / n, 1.7) > 0.05 for k in range(1, n))


def scene(seed: int = 0):
    """The hospital's open hall (H2's start) with 20 people in the LiDAR's sight within 8 m."""
    world = SimWorld.builtin("hospital")
    robot = np.array(world.scenario("H2").start[:2])
    rng = np.random.default_rng(seed)
    people = []
    while len(people) < 20:
        p = robot + rng.uniform(-8, 8, 2)
        if world.clearance(p, 1.7) > 0.35 and 0.8 < np.linalg.norm(p - robot) <= 8.0 and \
                all(np.linalg.norm(p - q.center) > 0.7 for q in people) and _in_sight(world, robot, p):
            people.append(_core.Cylinder(p, 0.3, 1.7, len(people)))
    lidar_cfg = MemnavConfig().sim.lidar_config()
    lidar_cfg.channels = 32
    scan = _core.Lidar(lidar_cfg).scan(world.geometry, people, robot, 0.0, _core.Rng(seed))
    rig = CameraRig(SimConfig(camera_width=640, camera_height=480, camera_p_miss=0.0, camera_p_false=0.0,
                              camera_p_bleed=0.0))
    frames = rig.render(world, people, robot[0], robot[1], 0.0, rng)
    masks = [m.to_core() for m in SimSegmenter().segment(frames)]
    return world, robot, people, scan, rig.pinhole_cameras(LIDAR_HEIGHT), masks


def stats(ms) -> tuple:
    ms = np.asarray(ms)
    return float(np.median(ms)), float(np.percentile(ms, 99))


def reference_clustering_ms(points_world: np.ndarray, tolerance: float, cell: float | None = None) -> float:
    """scipy: pairs within the tolerance (cKDTree), connected components; on the points,
    or with ``cell`` on the means of the points binned into floor cells first."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    t0 = time.perf_counter()
    xy = points_world[:, :2]
    if cell is not None:
        keys, inverse = np.unique(np.floor(xy / cell).astype(np.int64), axis=0, return_inverse=True)
        sums = np.zeros((len(keys), 2))
        np.add.at(sums, inverse.ravel(), xy)
        xy = sums / np.bincount(inverse.ravel())[:, None]
    pairs = cKDTree(xy).query_pairs(tolerance, output_type="ndarray")
    n = len(xy)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    connected_components(graph, directed=False)
    return (time.perf_counter() - t0) * 1e3


def perception_table(repeats: int) -> None:
    _, robot, people, scan, cameras, masks = scene()
    cfg = MemnavConfig().perception
    pose = pose_matrix(robot[0], robot[1], LIDAR_HEIGHT, 0.0)
    points = np.ascontiguousarray(scan.points)
    perception = _core.PeoplePerception(*cfg.to_core())
    rows = {"lidar": [], "cross": [], "tracker": [], "total": [], "reference": [], "reference_cells": []}
    world_pts = points @ pose[:3, :3].T + pose[:3, 3]
    band = world_pts[(world_pts[:, 2] >= cfg.z_min) & (world_pts[:, 2] <= cfg.z_max)]
    for k in tqdm(range(repeats), desc="perception", leave=False):
        perception.update(points, pose, cameras, masks, 0.1 * k)
        t = perception.timing
        rows["lidar"].append(t.lidar_ms)
        rows["cross"].append(t.cross_check_ms)
        rows["tracker"].append(t.tracker_ms)
        rows["total"].append(t.total_ms)
        if k < 10:
            rows["reference"].append(reference_clustering_ms(band, cfg.cluster_tolerance))
        if k < max(20, repeats // 10):
            rows["reference_cells"].append(reference_clustering_ms(band, cfg.cluster_tolerance, cfg.cell))
    det = perception.cross_check.detections
    found = sum(any(np.linalg.norm(d.position - p.center) < 0.3 for d in det) for p in people)
    person_hits = np.asarray(scan.object)[np.asarray(scan.kind) == int(_core.HitKind.PERSON)]
    seen = sum(np.count_nonzero(person_hits == p.id) >= cfg.min_cluster_cells for p in people)
    print(f"\nscan: {len(points)} points, {len(band)} in the band, {len(perception.lidar.clusters)} clusters, "
          f"{len(masks)} masks in 4 cameras of 640 x 480; {len(det)} detections: {found} of the {seen} people the LiDAR sees (of 20), "
          f"{len(perception.tracker.published())} tracks")
    ref_median = stats(rows["reference_cells"])[0]
    print("| step | median [ms] | p99 [ms] | reference (binned) / memnav, median |")
    print("|---|---|---|---|")
    for name, label in (("lidar", "LiDAR branch (band, binning, clustering, fits)"),
                        ("cross", "projection into 4 cameras + cross-checks"), ("tracker", "tracker"),
                        ("total", "**total (target <= 2 ms)**")):
        med, p99 = stats(rows[name])
        ratio = f"{ref_median / med:.1f}x" if name in ("lidar", "total") else ""
        print(f"| {label} | {med:.3f} | {p99:.3f} | {ratio} |")
    for name, label in (("reference_cells", "reference: scipy, binned into cells, then cKDTree pairs + components"),
                        ("reference", "reference: scipy cKDTree pairs + components on the points (10 runs)")):
        med, p99 = stats(rows[name])
        print(f"| {label} | {med:.3f} | {p99:.3f} | |")


def yolo_table(repeats: int, device: str) -> None:
    import torch

    from memnav.vision import UltralyticsSegmenter
    from memnav.vision.ultralytics_segmenter import import_ultralytics

    folder = Path(tempfile.mkdtemp(prefix="memnav-bench-yolo-"))
    YOLO = import_ultralytics(folder)  # ultralytics sets torch to cpu_count - 1 threads on import
    torch.manual_seed(0)
    path = folder / "untrained-yolo11n-seg.pt"
    YOLO("yolo11n-seg.yaml", task="segment").save(str(path))
    seg = UltralyticsSegmenter(weights=path, device=device)
    image = np.random.default_rng(0).integers(0, 255, (480, 640, 3), dtype=np.uint8)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print("\n| segmenter | median [ms] | p99 [ms] |")
    print("|---|---|---|")
    for threads in sorted({1, cores}):
        torch.set_num_threads(threads)
        seg.segment([image])  # warm-up: the first call builds the predictor
        ms = []
        for _ in tqdm(range(repeats), desc=f"yolo, {threads} threads", leave=False):
            seg.segment([image])
            ms.append(seg.last_ms)
        med, p99 = stats(ms)
        print(f"| YOLO11n-seg, 640 x 480, {device}, torch {torch.__version__}, {threads} thread(s) | {med:.1f} | "
              f"{p99:.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=300)
    ap.add_argument("--yolo-repeats", type=int, default=20)
    ap.add_argument("--device", default="cpu")
    args = ap.parse_args()
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if cores:
        os.sched_setaffinity(0, {sorted(cores)[0]})  # the perception target is for one core
    perception_table(args.repeats)
    if cores:
        os.sched_setaffinity(0, cores)  # YOLO with every core torch finds
    yolo_table(args.yolo_repeats, args.device)


if __name__ == "__main__":
    main()
