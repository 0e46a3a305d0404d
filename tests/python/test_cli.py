"""The memnav command."""

import json
import subprocess
import sys

from memnav.cli import main


def test_demo_writes_its_outputs(tmp_path):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--max-scans", "12", "--no-progress"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scans"] == 12
    assert summary["final_clusters"] >= 1
    for name in summary["outputs"]:
        assert (out / name).stat().st_size > 0
    assert (out / "grid.png").read_bytes().startswith(b"\x89PNG")


def test_unknown_scenario_is_one_clear_line_and_nonzero_exit(tmp_path):
    result = subprocess.run([sys.executable, "-m", "memnav.cli", "demo", "--scenario", "H9", "--out", str(tmp_path)],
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
