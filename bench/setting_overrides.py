"""The ``--set KEY=VALUE ...`` option of the benchmark scripts: dotted settings keys of
``memnav.MemnavConfig`` over the defaults, each value read as YAML (``false``, ``0.2``)."""

from __future__ import annotations

import yaml


def add_set_option(parser) -> None:
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="settings over the defaults")


def overrides_of(items: list[str]) -> dict:
    """{"section.key": value} from "section.key=value" items; ValueError for an item without "="."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--set takes KEY=VALUE, got '{item}'")
        out[key] = yaml.safe_load(value)
    return out
