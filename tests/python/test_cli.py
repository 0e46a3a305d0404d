"""The memnav command."""

import subprocess
import sys

import yaml

from memnav.cli import main
from memnav.config import MemnavConfig, describe
from memnav.sim.scenarios import list_worlds, load_world


def test_unknown_scenario_is_one_clear_line_and_nonzero_exit(tmp_path):
    result = subprocess.run([sys.executable, "-m", "memnav.cli", "demo", "--scenario", "H9", "--out", str(tmp_path), "--no-progress"],
                            capture_output=True, text=True)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "no scenario 'H9'" in lines[0] and "H1" in lines[0]


def test_worlds_and_config_listings(capsys):
    assert main(["worlds"]) == 0
    lines = capsys.readouterr().out.splitlines()
    expected = []
    for name in list_worlds():
        expected += [name] + [f"  {s.id}: {s.description}" for s in load_world(name).scenarios.values()]
    assert lines == expected and {"hospital", "warehouse"} <= set(lines) and len(lines) == 2 + 8
    assert main(["config"]) == 0
    assert capsys.readouterr().out == describe() + "\n"
    assert main(["config", "--yaml"]) == 0
    assert yaml.safe_load(capsys.readouterr().out) == MemnavConfig().to_dict()
