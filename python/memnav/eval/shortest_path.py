"""The shortest path from a start to a goal on the true map for a disc of a given radius:
the ``l`` of SPL (success weighted by path length, Anderson et al. 2018).

The map's occupied and unknown pixels are obstacles, as in the scenario files' checks. A
cell is free for the disc when its clearance (distance from its centre to the nearest
obstacle cell's centre less half a cell) is at least the radius. The search is memnav's
route planner (A*, 8-connected, no corner cutting) run on the whole true map at the map's
resolution with every cost but length switched off; its length is the scenario files'
``checks.astar_path_length_m``. An 8-connected path is up to 8 % longer than the
straight runs a robot drives, so the path is then pulled taut: from its start it jumps
to a vertex far along that a straight free segment reaches, and on from there; then each
corner is moved along the search path to where the two segments beside it are shortest
and still free, until nothing changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from ..config import GridConfig
from ..io.ros_map import OCCUPIED, RosMap, ros_map_into_grid
from ..mapping import OccupancyGrid

__all__ = ["ShortestPath", "shortest_path"]

# The most the route planner lets a cell below the radius cost per metre: a route through
# one costs at least half a cell times this more than its length.
_TIGHT_COST = 1e6


@dataclass(frozen=True)
class ShortestPath:
    """``length`` [m] of the taut ``path`` (N, 2) [m]; ``grid_length`` [m] of the
    8-connected search path it was pulled from."""

    length: float
    grid_length: float
    path: np.ndarray


def _planner_over(truth: RosMap, radius: float) -> tuple[_core.RoutePlanner, OccupancyGrid]:
    """A route planner that measures length alone, and the true map as its grid (unknown
    pixels occupied)."""
    blocked = RosMap(np.where(truth.occupancy < 0, OCCUPIED, truth.occupancy).astype(np.int8), truth.resolution,
                     truth.origin)
    grid = OccupancyGrid(GridConfig(resolution=truth.resolution))
    ros_map_into_grid(blocked, grid)
    rc = _core.RouteConfig()
    rc.robot_radius = radius
    rc.resolution = truth.resolution
    rc.tolerance = 0.0        # free from clearance >= radius on
    rc.comfort_weight = 0.0   # no extra cost near walls
    rc.tight_cost = _TIGHT_COST
    rc.unknown_cost = 1.0     # every cell is known here
    rc.probe_radius = 0.0
    rc.margin = 0.0           # the map is the whole world
    return _core.RoutePlanner(rc), grid


def _segment_free(planner: _core.RoutePlanner, a: np.ndarray, b: np.ndarray, radius: float, step: float) -> bool:
    """Whether every point of a -> b, sampled every ``step`` [m], lies in a free cell."""
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
    return all(planner.clearance(p) >= radius for p in a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a))


def _farthest_seen(free, path: np.ndarray, i: int) -> int:
    """A later vertex that vertex ``i`` reaches by a free segment, far along: steps that
    double while the segment stays free, then bisection between the last free and the
    first blocked one. (The next vertex is always reached: the search moves between
    neighbouring free cells without cutting corners.)"""
    last = len(path) - 1
    good, step = i + 1, 1
    while good < last:
        probe = min(good + step, last)
        if not free(path[i], path[probe]):
            bad = probe
            break
        good, step = probe, 2 * step
    else:
        return good
    while bad - good > 1:
        mid = (good + bad) // 2
        good, bad = (mid, bad) if free(path[i], path[mid]) else (good, mid)
    return good


def _greedy_corners(free, path: np.ndarray) -> list[int]:
    """Indices of the path's vertices from the first to the last, each the farthest seen
    from the one before."""
    kept = [0]
    while kept[-1] < len(path) - 1:
        kept.append(_farthest_seen(free, path, kept[-1]))
    return kept


def _tighten(free, path: np.ndarray, kept: list[int]) -> None:
    """Moves each kept vertex to the path vertex between its neighbours that makes the two
    segments beside it shortest while both stay free, or drops it when the neighbours see
    each other, until no vertex moves. A vertex is looked at again only when a neighbour
    has moved (``settled`` holds the (before, vertex, after) triples already best)."""
    settled: set = set()
    changed = True
    while changed:
        changed, i = False, 1
        while i < len(kept) - 1:
            before, after = kept[i - 1], kept[i + 1]
            if (before, kept[i], after) in settled:
                i += 1
                continue
            a, b = path[before], path[after]
            if free(a, b):
                del kept[i]
                changed = True
                continue
            window = np.arange(before + 1, after)
            cost = np.linalg.norm(path[window] - a, axis=1) + np.linalg.norm(path[window] - b, axis=1)
            now = cost[kept[i] - before - 1]
            for j in window[np.argsort(cost, kind="stable")]:
                if cost[j - before - 1] >= now - 1e-9:
                    break
                if free(a, path[j]) and free(path[j], b):
                    kept[i], changed = int(j), True
                    break
            settled.add((before, kept[i], after))
            i += 1


def _pull_taut(planner: _core.RoutePlanner, path: np.ndarray, radius: float, step: float) -> np.ndarray:
    """The path pulled taut through free straight segments, its vertices chosen among the
    search path's."""
    def free(a, b):
        return _segment_free(planner, a, b, radius, step)

    kept = _greedy_corners(free, path)
    _tighten(free, path, kept)
    return path[kept]


def shortest_path(truth: RosMap, start, goal, radius: float) -> ShortestPath:
    """The shortest path [m] from ``start`` to ``goal`` (x, y [m]) for a disc of ``radius``
    [m] on the true map. Raises ValueError when the disc cannot get from one to the other."""
    if not radius > 0:
        raise ValueError(f"shortest path: the radius must be > 0 m, got {radius}")
    start, goal = np.asarray(start, float)[:2], np.asarray(goal, float)
    planner, grid = _planner_over(truth, radius)
    route = planner.plan(grid.core, start, goal, [])
    # A route through a cell below the radius costs _TIGHT_COST per metre there.
    if not route.found or route.cost > route.length + 0.25 * truth.resolution * _TIGHT_COST:
        raise ValueError(f"no path for a disc of radius {radius} m from ({start[0]:.2f}, {start[1]:.2f}) to "
                         f"({goal[0]:.2f}, {goal[1]:.2f}) on the true map")
    path = np.asarray(route.path, float)
    taut = _pull_taut(planner, path, radius, 0.5 * truth.resolution)
    return ShortestPath(float(np.sum(np.linalg.norm(np.diff(taut, axis=0), axis=1))), float(route.length), taut)
