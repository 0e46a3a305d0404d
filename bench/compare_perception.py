"""People-perception settings against each other on the same sensor data.

    .venv/bin/python bench/compare_perception.py [--scenarios H1,H3,H6] [--seeds 2] [--jobs 2]
        [--set KEY=VALUE ...] --variant NAME:KEY=VALUE,KEY=VALUE [--variant ...]

The episodes run the memnav method with ``--perception fusion`` at the defaults (with
``--set`` over them, e.g. the simulator's people); that perception steers. Each
``--variant`` is the same configuration with its own overrides (an empty list: the
defaults again) and is fed the episodes' own scans and camera masks
(``run_episode(perception_variants=...)``), so its score differs from the others' by what its
settings do, not by where it would have driven. Precision, recall and position RMSE of the
published tracks over all the scans of all the episodes (``memnav.eval.detection_score``).
"""

from __future__ import annotations

import argparse
from multiprocessing import get_context

from tqdm import tqdm

from memnav.eval.detection_score import pooled

from setting_overrides import overrides_of


def parse_variant(spec: str) -> tuple[str, dict]:
    name, _, body = spec.partition(":")
    return name, overrides_of([x for x in body.split(",") if x])


def _one(task):
    scenario, seed, base, variants, timeout = task
    from memnav.config import MemnavConfig
    from memnav.sim.runner import run_episode
    from memnav.sim.world import SimWorld

    config = MemnavConfig().with_overrides({**base, "sim.timeout": timeout})
    ep = run_episode(SimWorld.builtin("hospital" if scenario.startswith("H") else "warehouse"), scenario, seed=seed,
                     perception="fusion", config=config,
                     perception_variants={name: config.with_overrides(o) for name, o in variants})
    return ep.metrics["detection_variants"]


def table(results: list, names: list) -> str:
    rows = ["| variant | precision | recall | position RMSE [m] | true positives | false positives | missed |",
            "|---|---|---|---|---|---|---|"]
    for name in names:
        d = pooled([r[name] for r in results])
        rmse = d["position_rmse"] if d["position_rmse"] is not None else float("nan")
        rows.append(f"| {name} | {d['precision'] or 0.0:.3f} | {d['recall'] or 0.0:.3f} | {rmse:.3f} | "
                    f"{d['true_positives']} | {d['false_positives']} | {d['missed']} |")
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", default="H1,H3,H6")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0, help="episode timeout [s] (default: %(default)s)")
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE", help="overrides of every run")
    ap.add_argument("--variant", action="append", required=True, metavar="NAME:KEY=VALUE,...")
    args = ap.parse_args()
    base = overrides_of(args.set)
    variants = [parse_variant(v) for v in args.variant]
    tasks = [(sc, seed, base, variants, args.timeout) for sc in args.scenarios.split(",") for seed in range(args.seeds)]
    with get_context("spawn").Pool(args.jobs) as pool:
        results = list(tqdm(pool.imap_unordered(_one, tasks), total=len(tasks), desc="episodes"))
    print(f"{len(tasks)} episodes ({args.scenarios}, seeds 0-{args.seeds - 1}, {args.timeout:g} s, memnav, fusion"
          f"{', ' + ' '.join(args.set) if args.set else ''}); each variant on the same scans and masks\n")
    print(table(results, [name for name, _ in variants]))


if __name__ == "__main__":
    main()
