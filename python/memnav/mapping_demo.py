"""The mapping example: drive a packaged scenario's reference path with a simulated 3-D
LiDAR, build the grid from the scans alone, extract the scene, and write pictures.

It stands in for ``memnav demo`` until the closed-loop navigator exists.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from .config import MemnavConfig
from .geometry import pose_matrix
from .io.ros_map import read_ros_map, save_ros_map
from .mapping import OccupancyGrid
from .scene import SceneExtractor
from .sim.raster_lidar import RasterLidar
from .viz.grid_plot import plot_grid
from .worlds import load_world

__all__ = ["sample_path", "run_mapping_demo"]


def sample_path(waypoints: np.ndarray, step: float) -> np.ndarray:
    """Poses (x, y, yaw) every ``step`` metres along a polyline; yaw follows the segment."""
    poses = []
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        d = b - a
        length = float(np.hypot(*d))
        if length == 0:
            continue
        yaw = float(np.arctan2(d[1], d[0]))
        for s in np.arange(0.0, length, step):
            p = a + d * (s / length)
            poses.append((p[0], p[1], yaw))
    last = waypoints[-1]
    poses.append((last[0], last[1], poses[-1][2] if poses else 0.0))
    return np.asarray(poses)


def run_mapping_demo(out_dir: str | Path, world: str = "hospital", scenario: str = "H1",
                     config: MemnavConfig | None = None, speed: float = 1.0, scan_rate: float = 10.0,
                     max_scans: int | None = None, progress: bool = True) -> dict:
    """Runs the example and returns its summary (also written to ``summary.json``).

    speed [m/s] and scan_rate [Hz] set the spacing of the scans along the path.
    """
    cfg = config if config is not None else MemnavConfig()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    w = load_world(world)
    sc = w.scenario(scenario)
    truth = read_ros_map(w.map_yaml)
    lidar = RasterLidar(truth, mount_height=0.5)
    grid = OccupancyGrid(cfg.grid)
    extractor = SceneExtractor(cfg.scene, cfg.robot)

    poses = sample_path(sc.reference_path, speed / scan_rate)
    if max_scans is not None:
        poses = poses[:max_scans]
    integrate_ms, scene_ms = [], []
    scene = None
    for x, y, yaw in tqdm(poses, desc=f"mapping {world} {scenario}", unit="scan", disable=not progress):
        points = lidar.scan(x, y, yaw)
        t0 = time.perf_counter()
        grid.integrate(points, pose_matrix(x, y, lidar.mount_height, yaw))
        t1 = time.perf_counter()
        scene = extractor.extract(grid, (x, y))
        t2 = time.perf_counter()
        integrate_ms.append((t1 - t0) * 1e3)
        scene_ms.append((t2 - t1) * 1e3)

    final = poses[-1]
    plot_grid(grid, out / "grid.png", truth=truth, trajectory=poses[:, :2], scene=scene, robot_xy=final[:2],
              r_proc=cfg.scene.r_proc, title=f"remembered grid after {len(poses)} scans")
    save_ros_map(grid, out / "map.yaml")
    summary = {
        "world": world,
        "scenario": scenario,
        "scans": int(len(poses)),
        "points_per_scan": int(len(lidar.elevations) * len(lidar.bearings)),
        "integrate_ms_median": float(np.median(integrate_ms)),
        "integrate_ms_p99": float(np.percentile(integrate_ms, 99)),
        "scene_ms_median": float(np.median(scene_ms)),
        "tiles": grid.num_tiles,
        "memory_mb": grid.memory_bytes / 1e6,
        "final_environment_sets": len(scene.environment) if scene else 0,
        "final_clusters": int(scene.stats.clusters) if scene else 0,
        "outputs": ["grid.png", "map.yaml", "map.pgm", "summary.json"],
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary
