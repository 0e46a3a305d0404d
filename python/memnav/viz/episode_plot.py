"""Pictures of one closed-loop episode: the trajectory over the map, a stage timeline,
and an animation of robot, people, LiDAR hits and the zero isolines of the fields."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from .. import _core  # noqa: E402
from ..raster import dilate  # noqa: E402
from .grid_plot import draw_truth  # noqa: E402

__all__ = ["plot_trajectory", "plot_timeline", "plot_cameras", "animate_episode", "STAGE_COLOURS", "OUTCOME_COLOURS"]

# None: a controller without stages (a baseline).
STAGE_COLOURS = {_core.Stage.NORMAL: "tab:green", _core.Stage.NARROW: "tab:orange", _core.Stage.DYNAMIC: "tab:red",
                 None: "tab:gray"}
OUTCOME_COLOURS = {_core.ControlOutcome.NOMINAL: "tab:green", _core.ControlOutcome.CONSTRAINED: "tab:blue",
                   _core.ControlOutcome.LEAST_VIOLATION: "tab:orange", _core.ControlOutcome.EVASIVE: "tab:purple",
                   _core.ControlOutcome.BRAKING: "tab:red"}


def _stage_name(stage) -> str:
    return "no" if stage is None else str(stage).split(".")[-1].lower()


def _truth_image(ax, truth):
    # Light grey walls, so that the remembered occupancy drawn on top stands out.
    draw_truth(ax, truth, unknown=0.85, occupied=0.4)


def _window(ax, xy, pad=3.0):
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)


def plot_trajectory(episode, world, path: str | Path) -> Path:
    """The true map in grey, the remembered occupied cells in black on top, the path
    coloured by stage, the people's paths, start and goal."""
    path = Path(path)
    fig, ax = plt.subplots(figsize=(8, 8))
    _truth_image(ax, world.truth)
    grid = episode.navigator.grid
    dense = grid.to_array()
    occupied = dilate(dense.logodds > grid.config.l_thr)  # cell-thin walls drawn 3 wide
    extent = dense.extent
    overlay = np.zeros(occupied.shape + (4,))
    overlay[occupied] = (0.0, 0.0, 0.0, 0.9)
    ax.imshow(overlay, origin="lower", extent=extent, interpolation="nearest")
    for p in range(episode.people_xy.shape[1]):
        ax.plot(episode.people_xy[:, p, 0], episode.people_xy[:, p, 1], "-", color="tab:purple", lw=0.6, alpha=0.5,
                label="people" if p == 0 else None)
    xy = episode.states[:, :2]
    if len(xy) > 1:
        segments = np.stack([xy[:-1], xy[1:]], axis=1)[: len(episode.stages)]
        colours = [STAGE_COLOURS[s] for s in episode.stages[: len(segments)]]
        ax.add_collection(LineCollection(segments, colors=colours, linewidths=2.0))
    for stage, colour in STAGE_COLOURS.items():
        if stage in episode.stages:
            ax.plot([], [], "-", color=colour, lw=2, label=f"robot, {_stage_name(stage)} stage")
    ax.plot(*xy[0], "o", color="tab:blue", ms=9, label="start")
    ax.plot(*episode.goal, "*", color="tab:red", ms=15, label="goal")
    m = episode.metrics
    ax.set_title(f"{episode.world} {episode.scenario} {episode.method} seed {episode.seed}: "
                 f"{'reached' if m['success'] else 'not reached'}, {m['collisions']}/{m['encounters']} "
                 f"collisions/encounters, tortuosity {m['tortuosity']:.2f}")
    _window(ax, np.vstack([xy, episode.goal[None]]))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _outcome_panel(ax, t, episode):
    """One row per controller outcome, a dot per step; a cross where the solver stopped
    short of eps_abs (solved inaccurate, max iterations), whatever the controller made of it."""
    order = list(OUTCOME_COLOURS)
    outcomes = episode.outcomes[: len(t)]
    ax.scatter(t, [order.index(o) for o in outcomes], c=[OUTCOME_COLOURS[o] for o in outcomes], s=4)
    short = np.array([s in (_core.QpStatus.SOLVED_INACCURATE, _core.QpStatus.MAX_ITERATIONS)
                      for s in episode.solver_statuses[: len(t)]], dtype=bool)
    if short.any():
        ax.plot(t[short], [order.index(o) for o, s in zip(outcomes, short) if s], "kx", ms=4,
                label="solver stopped short of eps_abs")
        ax.legend(loc="upper right", fontsize=8)
    counts = {o: sum(x == o for x in outcomes) for o in order}
    ax.set_yticks(range(len(order)), [f"{str(o).split('.')[-1].lower().replace('_', ' ')} ({counts[o]})"
                                      for o in order])
    ax.set_ylim(-0.5, len(order) - 0.5)
    ax.set_title("control outcome (steps)")


def plot_timeline(episode, path: str | Path) -> Path:
    """Stage (with the temporary target), the controller's outcome per step (nominal,
    constrained, least violation, braking, with the steps where the solver stopped short),
    v and omega, and the control time over the episode."""
    path = Path(path)
    t = np.arange(len(episode.stages)) * episode.dt
    fig, axes = plt.subplots(4, 1, figsize=(10, 7.5), sharex=True)
    order = list(STAGE_COLOURS)
    level = np.array([order.index(s) for s in episode.stages])
    axes[0].scatter(t, level, c=[STAGE_COLOURS[s] for s in episode.stages], s=4)
    axes[0].set_yticks(range(len(order)), [_stage_name(s) for s in order])
    temp = episode.temporary_goal[: len(t)]
    if temp.any():
        axes[0].fill_between(t, -0.4, 2.4, where=temp, color="tab:orange", alpha=0.15, label="temporary target")
        axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title("stage")
    _outcome_panel(axes[1], t, episode)
    axes[2].plot(t, episode.commands[:, 0], lw=1, label="v [m/s]")
    axes[2].plot(t, episode.commands[:, 1], lw=1, label="omega [rad/s]")
    axes[2].legend(loc="upper right", fontsize=8)
    axes[3].plot(t, episode.step_ms, lw=0.8)
    axes[3].set_ylabel("control [ms]")
    axes[3].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _zero_isolines(ax, fields, centre, half=4.0, n=50):
    if fields is None or len(fields.core) == 0:
        return
    xs = np.linspace(centre[0] - half, centre[0] + half, n)
    ys = np.linspace(centre[1] - half, centre[1] + half, n)
    q = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    d = np.full(len(q), np.inf)
    for e in fields.core.entries:
        dist, _ = e.field.distance_gradient_batch(q)
        d = np.minimum(d, dist)
    ax.contour(xs, ys, d.reshape(n, n), levels=[0.0, 0.25], colors=["tab:blue", "tab:cyan"], linewidths=[1.2, 0.6])


def animate_episode(episode, world, path: str | Path, fps: int = 8) -> Path:
    """A GIF of the kept frames: robot (disc and heading), people (true: purple discs;
    tracked: black rings with their id and a 1 s velocity arrow), the LiDAR hits of the
    last scan, the fields' zero isoline (blue) and robot-radius isoline (cyan), the route
    over the remembered grid (green, dashed) and the waypoint the controller steers to."""
    path = Path(path)
    frames = episode.frames
    if not frames:
        raise ValueError("the episode kept no frames: run it with frame_every set")
    fig, ax = plt.subplots(figsize=(6, 6))
    radius = episode.navigator.config.robot.radius

    def draw(i):
        ax.clear()
        f = frames[i]
        x, y, yaw = f["state"]
        _truth_image(ax, world.truth)
        if len(f["hits"]):
            ax.plot(f["hits"][:, 0], f["hits"][:, 1], ".", ms=1, color="tab:gray")
        _zero_isolines(ax, f["fields"], (x, y))
        if f["route"] is not None:
            ax.plot(f["route"][:, 0], f["route"][:, 1], "--", color="tab:green", lw=1.2)
        ax.plot(*f["waypoint"], "P", color="tab:green", ms=9)
        for p in f["people"]:
            ax.add_patch(plt.Circle(p, 0.3, color="tab:purple", alpha=0.7))
        for t in f.get("tracks", []):
            ax.add_patch(plt.Circle(t.position, t.radius, fill=False, color="k", lw=1.0))
            ax.arrow(*t.position, *t.velocity, color="k", width=0.02, head_width=0.12, length_includes_head=True)
            ax.text(t.position[0] + t.radius, t.position[1] + t.radius, str(t.id), fontsize=6, clip_on=True)
        ax.add_patch(plt.Circle((x, y), radius, color=STAGE_COLOURS[f["stage"]]))
        ax.plot([x, x + 0.5 * np.cos(yaw)], [y, y + 0.5 * np.sin(yaw)], "k-", lw=1.5)
        if f["temporary"] is not None:
            ax.plot(*f["temporary"], "D", color="tab:orange", ms=7)
        ax.plot(*episode.goal, "*", color="tab:red", ms=14)
        ax.set_xlim(x - 6, x + 6)
        ax.set_ylim(y - 6, y + 6)
        ax.set_aspect("equal")
        ax.set_title(f"t = {f['t']:.1f} s, {_stage_name(f['stage'])} stage")

    anim = FuncAnimation(fig, draw, frames=len(frames))
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path


def plot_cameras(frames, path: str | Path) -> Path:
    """The cameras' flat-shaded pictures (top row) and their instance masks after the
    noise model (bottom row; one colour per detection, grey for false positives)."""
    path = Path(path)
    fig, axes = plt.subplots(2, len(frames), figsize=(4 * len(frames), 6), squeeze=False)
    palette = plt.get_cmap("tab10")
    for k, f in enumerate(frames):
        axes[0, k].imshow(f.rgb)
        axes[0, k].set_title(f"camera {k}: people {f.truth_ids}")
        overlay = np.full(f.depth.shape + (3,), 0.1)
        for i, (m, pid) in enumerate(zip(f.masks, f.ids)):
            overlay[m] = (0.6, 0.6, 0.6) if pid < 0 else palette(i % 10)[:3]
        axes[1, k].imshow(overlay)
        axes[1, k].set_title(f"masks: ids {f.ids}")
        for ax in axes[:, k]:
            ax.set_xticks([])
            ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
