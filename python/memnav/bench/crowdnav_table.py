"""``crowdnav.md``: the episodes of the ``crowdnav`` suite in the layout of CrowdNav's table
(Chen et al. 2019), beside the results it published.

CrowdNav's metrics, per method and perception, over all its episodes:
- success, collision, timeout: shares of the episodes that reached the goal, that ended at
  the first contact with a person, and that ran out of time (they sum to 1);
- time [s]: the mean navigation time of the successes;
- danger: the fraction of all control steps, pooled over the episodes, with a person's disc
  nearer than 0.2 m to the robot's (CrowdNav's "frequency of being in danger");
- collisions per encounter: the paper's metric, for comparison with Table I.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..sim.circle_crossing import CROWDNAV_SETTINGS, CROWDNAV_WORLD, CircleCrossing
from .tables import table_grid

__all__ = ["crowdnav_summary", "write_crowdnav_md", "PUBLISHED"]

# CrowdNav's published test results with the robot invisible to the people (Chen et al. 2019,
# Table I; holonomic robot, 0.25 s steps): method -> (success, collision).
PUBLISHED = {"ORCA": (0.43, 0.57), "SARL": (0.99, 0.01), "LM-SARL": (1.00, 0.00)}


def crowdnav_summary(records: list[dict]) -> dict:
    """CrowdNav's metrics over the episodes (see the module docstring)."""
    runs = len(records)
    ends = [r["end"] for r in records]
    times = [r["time_to_goal"] for r in records if r["success"]]
    steps = np.array([r["steps"] for r in records], dtype=float)
    close = np.array([r["close_fraction"] or 0.0 for r in records], dtype=float)
    encounters = sum(r["encounters"] for r in records)
    return {"episodes": runs,
            "success": sum(bool(r["success"]) for r in records) / runs,
            "collision": sum(e == "person_collision" for e in ends) / runs,
            "timeout": sum(e == "timeout" for e in ends) / runs,
            "other": sum(e not in ("goal", "person_collision", "timeout") for e in ends),
            "time": float(np.mean(times)) if times else None,
            "danger": float(np.sum(close * steps) / np.sum(steps)) if steps.sum() else 0.0,
            "collisions_per_encounter": sum(r["collisions"] for r in records) / encounters if encounters else 0.0}


def _row(label: str, s: dict) -> str:
    time = "--" if s["time"] is None else f"{s['time']:.2f}"
    other = f" ({s['other']} other ends)" if s["other"] else ""
    return (f"| {label} | {s['episodes']} | {s['success']:.3f} | {s['collision']:.3f} | {s['timeout']:.3f}{other} | "
            f"{time} | {s['danger']:.3f} | {100 * s['collisions_per_encounter']:.1f} |")


def write_crowdnav_md(records: list[dict], path: str | Path) -> Path:
    """The table of the suite's episodes among ``records`` (episodes.jsonl lines), with the
    published rows below it."""
    grid = table_grid([r for r in records if r["world"] == CROWDNAV_WORLD])
    crowd = CircleCrossing()
    lines = ["# memnav bench --suite crowdnav", "",
             f"CrowdNav's circle crossing: {crowd.humans} people on a {crowd.circle_radius:g} m circle, ORCA among "
             f"themselves, blind to the robot; {CROWDNAV_SETTINGS['sim.timeout']:g} s limit; robot radius "
             f"{CROWDNAV_SETTINGS['robot.radius']:g} m; memnav's unicycle under its velocity and acceleration limits "
             "at the control rate.", "",
             "| method | episodes | success | collision | timeout | time [s] | danger | coll./enc. (%) |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [_row(grid.row_label(row), crowdnav_summary(grid.of_row(row))) for row in grid.rows]
    lines += ["", "Published (Chen et al. 2019, Table I, robot invisible; a holonomic robot at 0.25 s steps):", "",
              "| method | success | collision |", "|---|---|---|"]
    lines += [f"| {name} | {success:.2f} | {collision:.2f} |" for name, (success, collision) in PUBLISHED.items()]
    path = Path(path)
    path.write_text("\n".join(lines) + "\n\n" + __doc__.split("\n\n", 1)[1])
    return path
