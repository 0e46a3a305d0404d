"""Scripted encounters with a person in a 3 m corridor (memnav.eval.people_cases): over 10
seeds (paths moved sideways by up to 0.2 m, paces changed by up to 5 %), the robot reaches
its goal and never touches the person, on ground-truth tracks and with its own LiDAR
perception (swept scans: the overtaking person comes through the sweep's seam behind the
robot).

The group and doorway cases, and the crossing with the LiDAR, are not here: they still
end in contact on some seeds (docs/people.md, "Scripted encounters in a corridor")."""

import pytest

from memnav.config import MemnavConfig
from memnav.eval.people_cases import CASE_SETTINGS, ENCOUNTER_CASES
from memnav.sim.runner import run_episode

SEEDS = range(10)


HEAD_ON = ["head-on 0.8 m/s", "head-on 1.2 m/s", "head-on 1.5 m/s"]


@pytest.mark.slow
@pytest.mark.parametrize("case, perception", [(c, "sim-truth") for c in HEAD_ON + ["crossing", "overtaking"]]
                         + [(c, "lidar") for c in HEAD_ON + ["overtaking"]])
def test_the_robot_passes_the_person_without_contact_on_every_seed(case, perception):
    config = MemnavConfig().with_overrides(CASE_SETTINGS)
    for seed in SEEDS:
        m = run_episode(ENCOUNTER_CASES[case], "case", "memnav", seed, config, perception=perception).metrics
        assert m["success"], f"{case}, seed {seed}: {m['end']}"
        assert m["collisions"] == 0, f"{case}, seed {seed}: {m['collisions']} contacts"
        assert m["min_person_distance"] > 0.0, f"{case}, seed {seed}"
