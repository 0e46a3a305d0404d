"""An episode run after other episodes in one process equals the same episode run in a
fresh process, to the last digit: nothing of an episode outlives it (the bench's workers
run many episodes each). One case, not a guarantee: a process's memory layout can still
change a result (docs/reliability.md, "Determinism")."""

import subprocess
import sys

import numpy as np
import pytest

from memnav.config import MemnavConfig
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld

# The episode compared, and what runs before it in the same process: another scenario
# with the other perception, and another method.
EPISODE = ("hospital", "H2", "memnav", 0, "lidar")
BEFORE = [("hospital", "H1", "memnav", 0, "sim-truth"), ("warehouse", "W1", "mcbf", 1, "lidar")]

_RUN = """
import sys, numpy as np
from memnav.config import MemnavConfig
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld
world, scenario, method, seed, perception = sys.argv[1:6]
ep = run_episode(SimWorld.builtin(world), scenario, method, int(seed), MemnavConfig(), perception=perception)
np.savez(sys.argv[6], states=ep.states, commands=ep.commands)
"""


def _run_here(world, scenario, method, seed, perception):
    return run_episode(SimWorld.builtin(world), scenario, method, seed, MemnavConfig(), perception=perception)


@pytest.mark.slow
def test_an_episode_after_others_in_one_process_equals_it_in_a_fresh_process(tmp_path):
    fresh_file = tmp_path / "fresh.npz"
    subprocess.run([sys.executable, "-c", _RUN, *map(str, EPISODE), str(fresh_file)], check=True)
    fresh = np.load(fresh_file)
    for episode in BEFORE:
        _run_here(*episode)
    after = _run_here(*EPISODE)
    assert after.states.shape == fresh["states"].shape
    np.testing.assert_array_equal(after.states, fresh["states"])
    np.testing.assert_array_equal(after.commands, fresh["commands"])
