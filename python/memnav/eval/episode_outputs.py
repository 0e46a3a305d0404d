"""Writes one episode's results to a folder: metrics.json, trajectory.png, timeline.png,
memory.png, animation.gif and, when the cameras ran, cameras.png."""

from __future__ import annotations

import json
from pathlib import Path

from ..viz.episode_plot import animate_episode, plot_cameras, plot_timeline, plot_trajectory
from ..viz.grid_plot import plot_grid

__all__ = ["write_episode"]


def write_episode(episode, world, out_dir: str | Path, animation: bool = True) -> list[str]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "metrics.json").write_text(json.dumps(episode.metrics, indent=2))
    plot_trajectory(episode, world, out / "trajectory.png")
    plot_timeline(episode, out / "timeline.png")
    nav = episode.navigator
    plot_grid(nav.grid, out / "memory.png", truth=world.truth, trajectory=episode.states[:, :2], scene=nav.scene,
              robot_xy=episode.states[-1, :2], r_proc=nav.config.scene.r_proc,
              title=f"what the robot remembers after {len(episode.scan_ms)} scans")
    written = ["metrics.json", "trajectory.png", "timeline.png", "memory.png"]
    if episode.camera_snapshot:
        plot_cameras(episode.camera_snapshot, out / "cameras.png")
        written.append("cameras.png")
    if animation and episode.frames:
        animate_episode(episode, world, out / "animation.gif")
        written.append("animation.gif")
    return written
