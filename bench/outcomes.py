"""How each method's episodes of a memnav bench folder ended, one row per method.

    .venv/bin/python bench/outcomes.py out/table_fusion

Success, the episodes that a static contact ended, timeouts, CrowdNav's collision rate
(the share of episodes with at least one person collision), SPL (over all episodes) and
the mean time to goal of the successes [s], from the folder's episodes.jsonl.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np


def outcome_rows(records: list) -> list:
    methods = list(dict.fromkeys(r["method"] for r in records))
    rows = ["| method | success | ended at a static contact | timeout | CrowdNav collision rate | SPL | time to goal [s] |",
            "|---|---|---|---|---|---|---|"]
    for m in methods:
        runs = [r for r in records if r["method"] == m]
        times = [r["time_to_goal"] for r in runs if r["success"] and r.get("time_to_goal") is not None]
        rows.append(f"| {m} | {sum(bool(r['success']) for r in runs)}/{len(runs)} | "
                    f"{sum(r.get('end') == 'static_collision' for r in runs)} | "
                    f"{sum(r.get('end') == 'timeout' for r in runs)} | "
                    f"{np.mean([bool(r.get('person_collision')) for r in runs]):.2f} | "
                    f"{np.mean([r.get('spl') or 0.0 for r in runs]):.2f} | "
                    f"{np.mean(times) if times else float('nan'):.1f} |")
    return rows


def main() -> None:
    if len(sys.argv) != 2:
        raise SystemExit(__doc__.strip().splitlines()[2].strip())
    path = Path(sys.argv[1]) / "episodes.jsonl"
    records = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    print("\n".join(outcome_rows(records)))


if __name__ == "__main__":
    main()
