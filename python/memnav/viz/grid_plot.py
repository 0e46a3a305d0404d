"""Pictures of the occupancy grid and the extracted scene."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..io.ros_map import RosMap  # noqa: E402
from ..mapping import OccupancyGrid  # noqa: E402
from ..raster import dilate  # noqa: E402

__all__ = ["plot_grid", "draw_truth"]


def draw_truth(ax, truth: RosMap, unknown: float = 0.8, occupied: float = 0.0) -> None:
    """The true map in grey levels: free white, occupied at ``occupied``, unknown at ``unknown``."""
    h, w = truth.shape
    x0, y0, _ = truth.origin
    img = np.where(truth.occupancy < 0, unknown, 1.0 - (1.0 - occupied) * truth.occupancy / 100.0)
    ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", interpolation="nearest",
              extent=(x0, x0 + w * truth.resolution, y0, y0 + h * truth.resolution))


def _shade_image(grid: OccupancyGrid):
    """RGB image of the grid: free cells white to grey by log-odds, occupied cells black,
    cells never observed (unallocated, or still at l_init) light blue."""
    cfg = grid.config
    dense = grid.to_array()
    l = dense.logodds.astype(np.float64)
    shade = np.where(l < 0, 0.5 + 0.5 * np.clip(l / cfg.l_min, 0, 1), 0.5 - 0.5 * np.clip(l / cfg.l_max, 0, 1))
    rgb = np.repeat(shade[..., None], 3, axis=2)
    rgb[~dense.known | (dense.logodds == cfg.l_init)] = (0.78, 0.83, 0.92)
    rgb[dilate(l > cfg.l_thr)] = 0.0  # walls are a cell thin: drawn 3 wide to survive the scale
    return rgb, dense.extent


def plot_grid(grid: OccupancyGrid, path: str | Path, *, truth: RosMap | None = None, trajectory=None,
              scene=None, robot_xy=None, r_proc: float | None = None, title: str = "") -> Path:
    """Writes a PNG of what the grid remembers, side by side with the true map if given.

    trajectory: (K, 2) robot positions [m]; scene: a Scene whose contours are drawn, with
    environment sets in blue and dynamic sets in red; r_proc: processing radius [m] drawn
    around ``robot_xy``.
    """
    path = Path(path)
    panels = 2 if truth is not None else 1
    fig, axes = plt.subplots(1, panels, figsize=(7 * panels, 7), squeeze=False)
    rgb, extent = _shade_image(grid)
    ax_grid = axes[0, -1]
    ax_grid.imshow(rgb, origin="lower", extent=extent, interpolation="nearest")
    ax_grid.set_title(title or f"remembered grid ({grid.num_tiles} tiles, {grid.memory_bytes / 1e6:.1f} MB)")
    if truth is not None:
        draw_truth(axes[0, 0], truth)
        axes[0, 0].set_title("true map")
    for ax in axes[0]:
        if trajectory is not None and len(trajectory):
            t = np.asarray(trajectory)
            ax.plot(t[:, 0], t[:, 1], "-", color="tab:green", lw=1.5, label="robot path")
            ax.plot(t[0, 0], t[0, 1], "o", color="tab:green")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
    if scene is not None:
        palette = plt.get_cmap("tab10")
        for k, s in enumerate(scene.environment):
            colour = palette([0, 1, 2, 4, 5, 6, 8, 9][s.cluster % 8])
            ax_grid.plot(s.points[:, 0], s.points[:, 1], ".", ms=3, color=colour,
                         label="environment sets (one colour per cluster)" if k == 0 else None)
        for k, s in enumerate(scene.dynamic):
            ax_grid.plot(s.points[:, 0], s.points[:, 1], "x", ms=3, color="tab:red",
                         label="dynamic sets" if k == 0 else None)
    if robot_xy is not None:
        ax_grid.plot(robot_xy[0], robot_xy[1], "*", color="tab:orange", ms=12, label="robot")
        if r_proc:
            ax_grid.add_patch(plt.Circle(robot_xy, r_proc, fill=False, ls="--", color="tab:orange"))
    if trajectory is not None and len(trajectory):
        t = np.asarray(trajectory)
        pad = 3.0
        ax_grid.set_xlim(t[:, 0].min() - pad - 8, t[:, 0].max() + pad + 8)
        ax_grid.set_ylim(t[:, 1].min() - pad - 8, t[:, 1].max() + pad + 8)
        if truth is not None:
            axes[0, 0].set_xlim(ax_grid.get_xlim())
            axes[0, 0].set_ylim(ax_grid.get_ylim())
    ax_grid.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
