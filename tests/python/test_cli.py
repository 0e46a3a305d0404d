"""The memnav command."""

import subprocess
import sys

from memnav.cli import main


def test_unknown_scenario_is_one_clear_line_and_nonzero_exit(tmp_path):
    result = subprocess.run([sys.executable, "-m", "memnav.cli", "demo", "--scenario", "H9", "--out", str(tmp_path), "--no-progress"],
                            capture_output=True, text=True)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "no scenario 'H9'" in lines[0] and "H1" in lines[0]


def test_worlds_and_config_listings(capsys):
    assert main(["worlds"]) == 0
    text = capsys.readouterr().out
    assert "hospital" in text and "W2" in text
    assert main(["config"]) == 0
    assert "grid.l_thr" in capsys.readouterr().out
