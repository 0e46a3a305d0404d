"""End-to-end check of the people perception: every hospital scenario, 5 seeds,
the memnav method (run_episode's default) with --perception fusion, lidar and sim-truth.

    .venv/bin/python bench/eval_perception.py [--seeds 5] [--jobs 2] [--perceptions lidar fusion] [--config FILE]
        [--set KEY=VALUE ...]
    .venv/bin/python bench/eval_perception.py --set sim.person_legs=false perception.leg_gap_max=0   # cylinders
    .venv/bin/python bench/eval_perception.py --from-bench out/table_fusion out/table_truth [--method memnav]

Per scenario: detection precision, recall and position / velocity RMSE of the published
tracks against the truth (memnav.eval.detection_score), and success, collisions per encounter
and tortuosity next to the same runs with ground-truth tracks. With ``--from-bench`` nothing
runs: the table is made of the hospital episodes of ``--method`` in ``memnav bench`` folders
(their episodes.jsonl), whatever perception each ran.
"""

from __future__ import annotations

import argparse
import json
import os
from multiprocessing import Pool

import numpy as np
from tqdm import tqdm

from memnav.eval.detection_score import pooled

from setting_overrides import add_set_option, overrides_of

PERCEPTIONS = ("fusion", "lidar", "sim-truth")


def _one(task):
    scenario, seed, perception, config_file, overrides = task
    from memnav.config import MemnavConfig
    from memnav.sim.runner import run_episode
    from memnav.sim.world import SimWorld

    config = (MemnavConfig.from_yaml(config_file) if config_file else MemnavConfig()).with_overrides(overrides)
    m = run_episode(SimWorld.builtin("hospital"), scenario, seed=seed, perception=perception, config=config).metrics
    keep = ("success", "collisions", "encounters", "static_collisions", "tortuosity", "time_to_goal", "detection")
    return scenario, seed, perception, {k: m.get(k) for k in keep}


def _fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def table(results: list) -> str:
    rows = ["| scenario | perception | precision | recall | position RMSE [m] | velocity RMSE [m/s] | success | "
            "collisions / encounters | static collisions | tortuosity (median, reached) |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    scenarios = sorted({r[0] for r in results})
    for sc in scenarios + ["all"]:
        for perception in PERCEPTIONS:
            runs = [r[3] for r in results if (sc == "all" or r[0] == sc) and r[2] == perception]
            if not runs:
                continue
            det = [r["detection"] for r in runs if r.get("detection")]
            score = pooled(det) if det else {"precision": None, "recall": None, "position_rmse": None,
                                             "velocity_rmse": None}
            tort = [r["tortuosity"] for r in runs if r["success"]]
            rows.append(f"| {sc} | {perception} | {_fmt(score['precision'])} | {_fmt(score['recall'])} | "
                        f"{_fmt(score['position_rmse'], 3)} | {_fmt(score['velocity_rmse'])} | "
                        f"{sum(r['success'] for r in runs)}/{len(runs)} | "
                        f"{sum(r['collisions'] for r in runs)}/{sum(r['encounters'] for r in runs)} | "
                        f"{sum(r['static_collisions'] for r in runs)} | "
                        f"{_fmt(float(np.median(tort)) if tort else None)} |")
    return "\n".join(rows)


def from_bench(folders: list, method: str) -> list:
    """The results of ``method``'s hospital episodes in the bench folders, as ``_one`` gives them."""
    keep = ("success", "collisions", "encounters", "static_collisions", "tortuosity", "time_to_goal", "detection")
    out = []
    for folder in folders:
        with open(os.path.join(folder, "episodes.jsonl")) as f:
            for line in f:
                r = json.loads(line)
                if r["method"] == method and r["world"] == "hospital":
                    out.append((r["scenario"], r["seed"], r["perception"], {k: r.get(k) for k in keep}))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenarios", default="H1,H2,H3,H4,H5,H6")
    ap.add_argument("--perceptions", nargs="+", default=list(PERCEPTIONS), choices=PERCEPTIONS)
    ap.add_argument("--config", help="YAML file of settings over the defaults (--set applies over it)")
    add_set_option(ap)
    ap.add_argument("--json", help="also write the raw results here")
    ap.add_argument("--from-bench", nargs="+", metavar="DIR", help="table these memnav bench folders instead of running")
    ap.add_argument("--method", default="memnav", help="with --from-bench: whose episodes (default: %(default)s)")
    args = ap.parse_args()
    if args.from_bench:
        print(table(from_bench(args.from_bench, args.method)))
        return
    overrides = overrides_of(args.set)
    tasks = [(sc, seed, p, args.config, overrides) for sc in args.scenarios.split(",") for seed in range(args.seeds)
             for p in args.perceptions]
    tasks.sort(key=lambda t: t[2] != "fusion")  # the slow ones first, so the pool ends together
    with Pool(args.jobs) as pool:
        results = list(tqdm(pool.imap_unordered(_one, tasks), total=len(tasks), desc="episodes"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    print(table(results))


if __name__ == "__main__":
    main()
