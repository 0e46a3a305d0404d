"""``episodes.jsonl``: one JSON line per finished episode, only ever appended to.

A run adds to a file that already holds episodes only when resuming, and then only
under the settings those episodes ran with (people on or off, timeout, configuration);
episodes already in it are skipped, by (world, scenario, method, perception, seed)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from .task import episode_key

__all__ = ["EpisodeStore"]

_SETTING_NAMES = {"people_on": "people on", "timeout_s": "timeout [s]", "config_digest": "configuration digest"}


def _plain(value):
    """NumPy scalars and arrays as the Python values json writes."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-able: {type(value).__name__}")


class EpisodeStore:
    """The episodes.jsonl at ``path``."""

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def records(self) -> list[dict]:
        """Every line, in file order ([] when there is no file). A line that does not parse
        raises ValueError with its number."""
        if not self.path.is_file():
            return []
        out = []
        with self.path.open() as f:
            for number, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError as e:
                    raise ValueError(f"{self.path} line {number} is not a JSON episode ({e.msg}); an interrupted "
                                     "write leaves such a line: remove it and run again with --resume") from None
        return out

    def check_can_add(self, resume: bool, settings: dict) -> set:
        """The keys of the episodes already in the file. Without ``resume`` a file that
        holds episodes is a ValueError naming --resume; with it, episodes run under other
        ``settings`` are."""
        records = self.records()
        if records and not resume:
            raise ValueError(f"{self.path} already holds {len(records)} episodes: pass --resume to add the missing "
                             "ones, or choose another --out")
        for record in records:
            for name, value in settings.items():
                if record.get(name) != value:
                    raise ValueError(f"{self.path} holds episodes run with {_SETTING_NAMES[name]} "
                                     f"{record.get(name)!r}, this run has {value!r}: resume with the same settings, "
                                     "or choose another --out")
        return {episode_key(r) for r in records}

    def append(self, record: dict) -> None:
        """Adds one line and makes it durable before returning."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        line = json.dumps(record, default=_plain)
        with self.path.open("a") as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())
