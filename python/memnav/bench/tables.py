"""The paper's Table I from the lines of episodes.jsonl: ``table.md`` (rows = methods,
columns = scenarios, each cell "success % / collisions/encounters (%) / tortuosity", and
a Summary column pooled over all of a method's episodes) and ``table.csv`` (every number
of ``eval.metrics.summarize`` per method x scenario and per method, with the timeout
share and the control step times)."""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..eval.metrics import summarize
from ..sim.methods import KNOWN_METHODS

__all__ = ["TableGrid", "table_grid", "cell_summary", "cell_text", "write_table_md", "write_table_csv"]

LEGEND = """\
- **Succ. %**: the share of episodes in which the robot came within `sim.goal_tolerance` of the goal before the
  timeout without ever entering static geometry (by default the first static contact ends the episode, as a wall
  stops a robot; with `sim.contact_ends_episode: false` the disc drives on, and table.csv also gives the share that
  reached the goal at all).
- **Coll./Enc. (%)**: collisions / encounters summed over the cell's episodes (their ratio in percent). An
  encounter starts when a person's true centre comes within `sim.encounter_radius` (3 m) of the robot's and ends
  beyond that radius plus `sim.encounter_hysteresis`; a collision is an encounter during which the discs touched.
- **Tort.**: path length over the straight-line distance from the initial to the final position, averaged over all
  the cell's episodes, failures included, as in the paper.
- **Summary**: the same over all of a method's episodes, pooled.
- An episode that raised counts as a failure with no encounters and no tortuosity; "k raised" says how many did.
- table.csv has more per cell: SPL (success weighted by the shortest path on the true map over the path driven),
  the timeout share, time to goal and tortuosity of the successes, CrowdNav's collision rate, the smallest
  person distance, the close fraction, the ghost cells (occupied cells that no static geometry and no person of the
  last 2 s explain: the most in any episode, and the mean at the episodes' ends), and the median and worst p99 of
  the episodes' control step times.
"""


def _natural(text: str) -> list:
    """Sort key that puts H2 before H10."""
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", text)]


@dataclass(frozen=True)
class TableGrid:
    """``rows`` (method, perception) in KNOWN_METHODS order, ``cols`` (world, scenario), and the
    episodes of each (row, col) that has any."""

    rows: list
    cols: list
    cells: dict

    def row_label(self, row: tuple) -> str:
        """The method, with the perception when the rows have several."""
        return row[0] if len({p for _, p in self.rows}) == 1 else f"{row[0]} ({row[1]})"

    def of_row(self, row: tuple) -> list:
        return [r for col in self.cols for r in self.cells.get((row, col), [])]


def table_grid(records: list[dict]) -> TableGrid:
    order = {m: k for k, m in enumerate(KNOWN_METHODS)}
    cells: dict = {}
    for r in records:
        cells.setdefault(((r["method"], r["perception"]), (r["world"], r["scenario"])), []).append(r)
    rows = sorted({row for row, _ in cells}, key=lambda rp: (order.get(rp[0], len(order)), rp[0], rp[1]))
    cols = sorted({col for _, col in cells}, key=lambda c: (c[0], _natural(c[1])))
    return TableGrid(rows, cols, cells)


def cell_summary(records: list[dict]) -> dict:
    """``summarize`` of the episodes, with the timeout share and the control step times
    (median of the episodes' medians, largest of their p99s) [ms]."""
    s = summarize(records)
    medians = [r["control_step_ms"]["median"] for r in records if r["control_step_ms"]["median"] is not None]
    p99s = [r["control_step_ms"]["p99"] for r in records if r["control_step_ms"]["p99"] is not None]
    return {**s, "timeout_share": s["timeouts"] / s["runs"],
            "control_step_ms_median": float(np.median(medians)) if medians else None,
            "control_step_ms_p99": max(p99s) if p99s else None}


def cell_text(s: dict) -> str:
    """"succ% / coll/enc (pct) / tortuosity" as Table I writes a cell."""
    collisions = f"{s['collisions']}/{s['encounters']}"
    if s["encounters"]:
        collisions += f" ({100 * s['collisions_per_encounter']:.1f})"
    tortuosity = "--" if s["tortuosity"] is None else f"{s['tortuosity']:.2f}"
    text = f"{100 * s['success_rate']:.1f} / {collisions} / {tortuosity}"
    return text + (f" ({s['errors']} raised)" if s["errors"] else "")


def _ranges(values: list[int]) -> str:
    """0, 1, 2, 5 -> "0-2, 5"."""
    out, values = [], sorted(set(values))
    start = prev = values[0]
    for v in values[1:] + [None]:
        if v is not None and v == prev + 1:
            prev = v
            continue
        out.append(f"{start}-{prev}" if prev > start else f"{start}")
        if v is not None:
            start = prev = v
    return ", ".join(out)


def _header(records: list[dict]) -> str:
    perceptions = ", ".join(sorted({r["perception"] for r in records}))
    seeds = sorted({int(r["seed"]) for r in records})
    people = ", ".join(sorted({"on" if r["people_on"] else "off" for r in records}))
    timeouts = ", ".join(f"{t:g} s" for t in sorted({r["timeout_s"] for r in records}))
    raised = sum("error" in r for r in records)
    return (f"perception: {perceptions}; seeds: {_ranges(seeds)}; people: {people}; "
            f"timeout: {timeouts}; episodes: {len(records)}" + (f", {raised} raised" if raised else ""))


def write_table_md(records: list[dict], path: str | Path) -> Path:
    """Table I over ``records`` (episodes.jsonl lines) in markdown."""
    grid = table_grid(records)
    head = ["Method"] + [f"{w} {s}" for w, s in grid.cols] + ["Summary"]
    lines = ["# memnav bench: Table I", "", _header(records), "",
             "Each cell: Succ. % / Coll./Enc. (%) / Tort.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in grid.rows:
        cells = [cell_text(cell_summary(grid.cells[row, col])) if (row, col) in grid.cells else ""
                 for col in grid.cols]
        lines.append("| " + " | ".join([grid.row_label(row), *cells, cell_text(cell_summary(grid.of_row(row)))]) + " |")
    path = Path(path)
    path.write_text("\n".join(lines) + "\n\n" + LEGEND)
    return path


CSV_FIELDS = ["method", "perception", "world", "scenario", "runs", "successes", "success_rate", "reached_rate", "timeouts",
              "timeout_share", "errors", "encounters", "collisions", "collisions_per_encounter", "collision_rate",
              "static_collisions", "tortuosity", "tortuosity_of_successes", "time_to_goal_of_successes", "spl",
              "min_person_distance", "close_fraction", "ghost_cells_max", "ghost_cells_end", "control_step_ms_median",
              "control_step_ms_p99"]


def write_table_csv(records: list[dict], path: str | Path) -> Path:
    """One row per method x scenario with episodes, then the method's summary row
    (world and scenario "all"); empty fields are undefined values."""
    grid = table_grid(records)
    path = Path(path)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for row in grid.rows:
            parts = [(col, grid.cells[row, col]) for col in grid.cols if (row, col) in grid.cells]
            for (world, scenario), runs in parts + [(("all", "all"), grid.of_row(row))]:
                s = cell_summary(runs)
                writer.writerow({"method": row[0], "perception": row[1], "world": world, "scenario": scenario,
                                 **{k: ("" if s[k] is None else s[k]) for k in CSV_FIELDS[4:]}})
    return path
