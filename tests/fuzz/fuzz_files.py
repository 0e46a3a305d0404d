"""Fuzzes the files a user hands memnav with atheris: configuration YAML
(``MemnavConfig.from_yaml``), ROS maps, a YAML beside a PGM image (``read_ros_map``), and
a world's obstacle polygons and scenarios (``SimWorld.from_files``).

    .venv/bin/python tests/fuzz/fuzz_files.py -max_total_time=300 -rss_limit_mb=2048 [corpus folder]

(``scripts/fuzz.sh --files`` runs it.) Each input is one file set, written to a fresh
folder: raw bytes, or a structured file whose fields take awkward values (NaN, huge image
sizes, wrong types, missing keys). A reader may refuse its file with a ValueError
(``ConfigError`` is one) or, for a file the map names but that is not there,
FileNotFoundError; anything else that escapes, a crash, a hang (libFuzzer's ``-timeout``) or
running out of memory (``-rss_limit_mb``) is a failure that atheris reports with the input
that made it.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

import atheris

with atheris.instrument_imports():
    import yaml

    from memnav.config import MemnavConfig, settings
    from memnav.io.ros_map import read_ros_map
    from memnav.sim.world import SimWorld

SPECIAL = (math.nan, math.inf, -math.inf, 0.0, -0.0, 1e-300, 1e300, -1.0, 1e9)
FOLDER = Path(tempfile.mkdtemp(prefix="memnav-fuzz-files-"))
# A small valid map that the obstacle and scenario files are read beside.
VALID_MAP = "image: valid.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
VALID_PGM = b"P5\n4 3\n255\n" + bytes([254] * 12)


def value(fdp: atheris.FuzzedDataProvider):
    """A YAML/JSON value of any kind: numbers (awkward ones among them), text, lists, maps."""
    kind = fdp.ConsumeIntInRange(0, 7)
    if kind == 0:
        return SPECIAL[fdp.ConsumeIntInRange(0, len(SPECIAL) - 1)]
    if kind in (1, 2):
        return fdp.ConsumeFloatInRange(-100.0, 100.0)
    if kind == 3:
        return fdp.ConsumeIntInRange(-10, 10**6)
    if kind == 4:
        return fdp.ConsumeUnicodeNoSurrogates(12)
    if kind == 5:
        return [fdp.ConsumeFloatInRange(-20.0, 20.0) for _ in range(fdp.ConsumeIntInRange(0, 4))]
    if kind == 6:
        return None
    return {fdp.ConsumeUnicodeNoSurrogates(6): fdp.ConsumeFloatInRange(-5.0, 5.0)}


def config_file(fdp: atheris.FuzzedDataProvider) -> bytes:
    if fdp.ConsumeBool():
        return fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, 400))
    keys = [s.name for s in settings()]
    text = {}
    for _ in range(fdp.ConsumeIntInRange(1, 6)):
        key = keys[fdp.ConsumeIntInRange(0, len(keys) - 1)] if fdp.ConsumeBool() \
            else fdp.ConsumeUnicodeNoSurrogates(10) + "." + fdp.ConsumeUnicodeNoSurrogates(6)
        section, _, name = key.partition(".")
        text.setdefault(section, {})[name] = value(fdp)
    return yaml.safe_dump(text).encode()


def map_files(fdp: atheris.FuzzedDataProvider) -> tuple[bytes, bytes]:
    """The map's YAML and its image."""
    meta = {"image": "map.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
            "occupied_thresh": 0.65, "free_thresh": 0.196}
    for _ in range(fdp.ConsumeIntInRange(0, 3)):
        key = list(meta)[fdp.ConsumeIntInRange(0, len(meta) - 1)]
        if fdp.ConsumeIntInRange(0, 5) == 0:
            del meta[key]
        else:
            meta[key] = value(fdp)
    if fdp.ConsumeIntInRange(0, 3) == 0:
        meta["mode"] = ["trinary", "scale", "raw", fdp.ConsumeUnicodeNoSurrogates(5)][fdp.ConsumeIntInRange(0, 3)]
    if fdp.ConsumeIntInRange(0, 7) == 0:
        return fdp.ConsumeBytes(200), fdp.ConsumeBytes(200)
    magic = [b"P5", b"P2", b"P6", b"P4", fdp.ConsumeBytes(2)][fdp.ConsumeIntInRange(0, 4)]
    width = fdp.ConsumeIntInRange(0, 64) if fdp.ConsumeIntInRange(0, 5) else fdp.ConsumeIntInRange(0, 10**9)
    height = fdp.ConsumeIntInRange(0, 64) if fdp.ConsumeIntInRange(0, 5) else fdp.ConsumeIntInRange(0, 10**9)
    maxval = [255, 65535, 0, 1, fdp.ConsumeIntInRange(-5, 70000)][fdp.ConsumeIntInRange(0, 4)]
    header = magic + b"\n" + (b"# a comment\n" if fdp.ConsumeBool() else b"") + f"{width} {height}\n{maxval}\n".encode()
    size = min(width * height * (2 if maxval > 255 else 1), 5000)
    payload = fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, size + 4))
    return yaml.safe_dump(meta).encode(), header + payload


def world_files(fdp: atheris.FuzzedDataProvider) -> tuple[bytes, bytes]:
    """The world's obstacles.json and scenarios.yaml."""
    if fdp.ConsumeIntInRange(0, 3) == 0:
        return fdp.ConsumeBytes(200), fdp.ConsumeBytes(200)
    polygons = [{"points": [[value(fdp), value(fdp)] for _ in range(fdp.ConsumeIntInRange(0, 5))],
                 "z_min": value(fdp), "z_max": value(fdp)} for _ in range(fdp.ConsumeIntInRange(0, 3))]
    obstacles = {"polygons": polygons} if fdp.ConsumeIntInRange(0, 5) else value(fdp)
    scenario = {"id": value(fdp), "start": {"x": value(fdp), "y": value(fdp)}, "goal": {"x": value(fdp), "y": value(fdp)},
                "humans": [{"waypoints": [[value(fdp), value(fdp)]], "speed": value(fdp)}]}
    if fdp.ConsumeIntInRange(0, 5) == 0:
        scenario[["id", "start", "goal", "humans"][fdp.ConsumeIntInRange(0, 3)]] = value(fdp)
    entries = [scenario if fdp.ConsumeIntInRange(0, 5) else value(fdp) for _ in range(fdp.ConsumeIntInRange(1, 2))]
    scenarios = {"scenarios": entries} if fdp.ConsumeIntInRange(0, 5) else value(fdp)
    return json.dumps(obstacles).encode(), yaml.safe_dump(scenarios).encode()


def read(fdp: atheris.FuzzedDataProvider) -> None:
    kind = fdp.ConsumeIntInRange(0, 2)
    if kind == 0:
        (FOLDER / "memnav.yaml").write_bytes(config_file(fdp))
        MemnavConfig.from_yaml(FOLDER / "memnav.yaml")
    elif kind == 1:
        meta, image = map_files(fdp)
        (FOLDER / "map.yaml").write_bytes(meta)
        (FOLDER / "map.pgm").write_bytes(image)
        read_ros_map(FOLDER / "map.yaml")
    else:
        obstacles, scenarios = world_files(fdp)
        (FOLDER / "valid.yaml").write_text(VALID_MAP)
        (FOLDER / "valid.pgm").write_bytes(VALID_PGM)
        (FOLDER / "obstacles.json").write_bytes(obstacles)
        (FOLDER / "scenarios.yaml").write_bytes(scenarios)
        SimWorld.from_files(FOLDER / "valid.yaml", FOLDER / "obstacles.json", FOLDER / "scenarios.yaml")


def TestOneInput(data: bytes) -> None:
    try:
        read(atheris.FuzzedDataProvider(data))
    except (ValueError, FileNotFoundError):
        pass  # a refused file, with a message


if __name__ == "__main__":
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()
