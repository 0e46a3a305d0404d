"""The benchmark's ``paths.png``, like the paper's scenario figure: one panel per
scenario over its true map, every method's paths (one colour per method, all its seeds),
start and goal. Each panel is framed in ``FRAME_COLOUR``, a colour nothing else in the
figure uses, so that the panels can be told apart in the image itself."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from ..io.ros_map import read_ros_map  # noqa: E402
from ..sim.scenarios import load_world  # noqa: E402
from ..viz.grid_plot import draw_truth  # noqa: E402
from .tables import table_grid  # noqa: E402
from .task import GENERATED_WORLDS  # noqa: E402

__all__ = ["plot_paths", "FRAME_COLOUR"]

FRAME_COLOUR = (1.0, 0.0, 1.0)
_PAD = 2.0  # m of map around the paths, start and goal
_COLUMNS = 4
# Method colours: tab10 without its green and red, which mark start and goal.
_METHOD_COLOURS = ("tab:blue", "tab:orange", "tab:purple", "tab:brown", "tab:cyan", "tab:olive", "tab:gray", "tab:pink")


def _truth_of(record: dict, cache: dict):
    """The true map of the episode's world: its own map file, a world made in code, or the
    built-in world's."""
    if record["world"] in GENERATED_WORLDS and not record["map_yaml"]:
        path = record["world"]
        if path not in cache:
            cache[path] = GENERATED_WORLDS[path]().truth
        return cache[path]
    path = record["map_yaml"] or str(load_world(record["world"]).map_yaml)
    if path not in cache:
        cache[path] = read_ros_map(path)
    return cache[path]


def _frame(ax) -> None:
    for spine in ax.spines.values():
        spine.set_color(FRAME_COLOUR)
        spine.set_linewidth(3.0)
    ax.set_xticks([])
    ax.set_yticks([])


def _panel(ax, runs: list, truth, colours: dict, label_of, out: Path) -> None:
    """One scenario: the map, each episode's path, start and goal, framed."""
    draw_truth(ax, truth, unknown=0.85, occupied=0.35)
    start, goal = np.asarray(runs[0]["start"][:2]), np.asarray(runs[0]["goal"])
    points = [start[None], goal[None]]
    for r in runs:
        if r["npz"] is None:
            continue
        with np.load(out / r["npz"]) as data:
            xy = data["states"][:, :2]
        ax.plot(xy[:, 0], xy[:, 1], "-", color=colours[label_of(r)], lw=1.2, alpha=0.85)
        points.append(xy)
    ax.plot(*start, "o", color="tab:green", ms=8, mec="black")
    ax.plot(*goal, "*", color="tab:red", ms=13, mec="black")
    lo, hi = np.vstack(points).min(axis=0) - _PAD, np.vstack(points).max(axis=0) + _PAD
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_title(f"{runs[0]['world']} {runs[0]['scenario']}", fontsize=10)
    _frame(ax)


def plot_paths(records: list[dict], out_dir: str | Path, path: str | Path) -> Path:
    """paths.png of the episodes.jsonl ``records``, whose trajectory files are under
    ``out_dir``."""
    out, path = Path(out_dir), Path(path)
    grid = table_grid(records)
    labels = [grid.row_label(row) for row in grid.rows]
    colours = {label: _METHOD_COLOURS[k % len(_METHOD_COLOURS)] for k, label in enumerate(labels)}
    label_of = {(r["method"], r["perception"]): grid.row_label((r["method"], r["perception"])) for r in records}
    n = len(grid.cols)
    ncols = min(_COLUMNS, n)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.0 * ncols, 4.4 * nrows + 0.6), squeeze=False)
    maps: dict = {}
    for ax, col in zip(axes.flat, grid.cols):
        runs = [r for row in grid.rows for r in grid.cells.get((row, col), [])]
        _panel(ax, runs, _truth_of(runs[0], maps), colours,
               lambda r: label_of[r["method"], r["perception"]], out)
    for ax in list(axes.flat)[n:]:
        fig.delaxes(ax)
    handles = [Line2D([], [], color=colours[label], lw=2, label=label) for label in labels]
    handles += [Line2D([], [], ls="", marker="o", color="tab:green", mec="black", label="start"),
                Line2D([], [], ls="", marker="*", ms=11, color="tab:red", mec="black", label="goal")]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 8), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.6 / (4.4 * nrows + 0.6), 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
