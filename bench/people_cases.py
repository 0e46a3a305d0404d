"""What the robot does in the scripted encounters of ``memnav.eval.people_cases``.

    .venv/bin/python bench/people_cases.py [--seeds 10] [--perception lidar] [--method memnav]
        [--set preview.enabled=false ...] [--cases "crossing" ...]

Each case runs over seeds 0..N-1; the table gives, per case, the episodes that reached
the goal, those with a contact with a person (and the contacts), the smallest disc-to-disc
distance over all its episodes [m] and the mean time to goal of the successes [s].
"""

from __future__ import annotations

import argparse

import numpy as np
from tqdm import tqdm

from memnav.config import MemnavConfig
from memnav.eval.people_cases import CASE_SETTINGS, ENCOUNTER_CASES
from memnav.sim.runner import PERCEPTIONS, run_episode

from setting_overrides import add_set_option, overrides_of


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--perception", default="lidar", choices=PERCEPTIONS)
    parser.add_argument("--method", default="memnav")
    parser.add_argument("--cases", nargs="+", default=list(ENCOUNTER_CASES), choices=list(ENCOUNTER_CASES))
    add_set_option(parser)
    args = parser.parse_args()
    overrides = overrides_of(args.set)
    config = MemnavConfig().with_overrides(CASE_SETTINGS).with_overrides(overrides)
    print(f"method {args.method}, perception {args.perception}, seeds 0-{args.seeds - 1}"
          + (f", {overrides}" if overrides else ""))
    print("| case | reached | with contact (contacts) | min distance [m] | time to goal [s] |")
    print("|---|---|---|---|---|")
    for case in args.cases:
        runs = [run_episode(ENCOUNTER_CASES[case], "case", args.method, seed, config, perception=args.perception).metrics
                for seed in tqdm(range(args.seeds), desc=case, leave=False)]
        reached = [m for m in runs if m["success"]]
        touched = [m for m in runs if m["collisions"]]
        times = f"{np.mean([m['time_to_goal'] for m in reached]):.1f}" if reached else "--"
        print(f"| {case} | {len(reached)}/{len(runs)} | {len(touched)} ({sum(m['collisions'] for m in runs)}) | "
              f"{min(m['min_person_distance'] for m in runs):.2f} | {times} |")


if __name__ == "__main__":
    main()
