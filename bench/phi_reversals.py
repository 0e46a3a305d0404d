"""How often the guidance direction phi reverses from one control cycle to the next, by stage.

    .venv/bin/python bench/phi_reversals.py [--scenarios H1 H3] [--method memnav] [--seed 0] [--set KEY=VALUE ...]
    .venv/bin/python bench/phi_reversals.py --set guidance.narrow_level=0.1

Each scenario runs without people (sim-truth). A reversal is a cycle whose phi points more
than 90 degrees away from the previous cycle's, both defined; the table also gives the
cycles in which the robot drove backwards.
"""

from __future__ import annotations

import argparse
import collections

import numpy as np

from memnav.config import MemnavConfig
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld

from controller_probe import ControllerProbe, probed
from setting_overrides import add_set_option, overrides_of


class _Recorded(ControllerProbe):
    """A controller whose steps' stage, phi and speed are kept."""

    def __init__(self, inner, steps: list):
        super().__init__(inner)
        self.steps = steps

    def step(self, pose, velocity, target, stamp):
        out = self.inner.step(pose, velocity, target, stamp)
        g = out.diagnostics.guidance
        self.steps.append((str(out.stage).split(".")[-1].lower(), np.asarray(g.phi) if g.defined else None, out.v))
        return out


def reversals(world: SimWorld, scenario: str, method: str, seed: int, config: MemnavConfig) -> tuple[bool, dict]:
    """Whether the goal was reached, and per stage: (cycles, phi reversals, cycles driving backwards)."""
    steps: list = []
    with probed(lambda controller: _Recorded(controller, steps)):
        ep = run_episode(world, scenario, method=method, seed=seed, people=False, perception="sim-truth", config=config)
    out = collections.defaultdict(lambda: [0, 0, 0])
    for (_, phi0, _), (stage, phi1, v) in zip(steps, steps[1:]):
        row = out[stage]
        row[0] += 1
        row[1] += phi0 is not None and phi1 is not None and float(phi0 @ phi1) < 0.0
        row[2] += v < -1e-3
    return ep.metrics["success"], dict(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=["H1", "H3"])
    ap.add_argument("--method", default="memnav")
    ap.add_argument("--seed", type=int, default=0)
    add_set_option(ap)
    args = ap.parse_args()
    config = MemnavConfig().with_overrides(overrides_of(args.set))
    print(f"{args.method}, seed {args.seed}, no people, sim-truth{', ' + ' '.join(args.set) if args.set else ''}\n")
    print("| scenario | reached | stage | cycles | phi reversals | driving backwards |")
    print("|---|---|---|---|---|---|")
    for sc in args.scenarios:
        world = SimWorld.builtin("hospital" if sc.startswith("H") else "warehouse")
        reached, table = reversals(world, sc, args.method, args.seed, config)
        for stage, (cycles, flips, back) in sorted(table.items()):
            print(f"| {sc} | {reached} | {stage} | {cycles} | {flips} ({flips / cycles:.0%}) | {back} |")


if __name__ == "__main__":
    main()
