"""What a benchmark run will do, checked before any episode runs: the methods, worlds,
scenarios and seeds, each scenario's shortest path for SPL, and the episode tasks.

A run is the paper's Table I (built-in worlds or one map, the methods of ``METHODS``) or
a suite: ``crowdnav``, CrowdNav's circle-crossing protocol (``memnav.sim.circle_crossing``;
by default ``memnav`` and the ORCA robot, 500 episodes, ground-truth tracks), whose
settings go over the configuration given.

Every bad input is a ValueError, KeyError or FileNotFoundError naming it (an unknown
method or world with the known ones, a scenario id not in the file with its ids, a
missing map file, a seed count below one)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..config import MemnavConfig
from ..eval.shortest_path import shortest_path
from ..sim.circle_crossing import CROWDNAV_SETTINGS, CROWDNAV_WORLD
from ..sim.methods import KNOWN_METHODS, METHODS, method_config
from ..sim.runner import PERCEPTIONS
from ..sim.scenarios import list_worlds
from .task import EpisodeTask, WorldSource

__all__ = ["BenchPlan", "make_plan", "world_sources", "config_digest", "SUITES"]


@dataclass(frozen=True)
class Suite:
    """A benchmark protocol of its own: its world, default methods, episodes and perception,
    and the settings it fixes over the configuration."""

    world: WorldSource
    methods: tuple
    seeds: int
    perception: str
    settings: dict


SUITES = {"crowdnav": Suite(WorldSource(CROWDNAV_WORLD, generated=True), ("memnav", "orca"), 500, "sim-truth",
                            CROWDNAV_SETTINGS)}


@dataclass(frozen=True)
class BenchPlan:
    """The episode tasks, in the order they are handed out, and the run-wide ``settings``
    every line of episodes.jsonl carries."""

    tasks: tuple
    settings: dict


def config_digest(config: MemnavConfig) -> str:
    """A short fingerprint of every setting, so that lines run under other settings are
    told apart."""
    text = yaml.safe_dump(config.to_dict(), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _check_methods(methods: list[str] | None, default: tuple) -> list[str]:
    methods = list(default) if methods is None else list(dict.fromkeys(methods))
    for m in methods:
        if m not in KNOWN_METHODS:
            raise ValueError(f"unknown method '{m}' (known: {', '.join(KNOWN_METHODS)})")
    if not methods:
        raise ValueError("no method given (known: " + ", ".join(KNOWN_METHODS) + ")")
    return methods


def world_sources(worlds: list[str] | None, map_yaml: str | None, obstacles: str | None,
                  scenarios_yaml: str | None) -> list[WorldSource]:
    """The worlds to run: built-in ones by name ('all' or none given: every one), or one
    ROS map with its scenarios file (and optional obstacles). Missing files raise
    FileNotFoundError, unknown worlds KeyError."""
    if map_yaml is None:
        if obstacles is not None:
            raise ValueError("--obstacles goes with --map")
        names = list_worlds() if not worlds or "all" in worlds else list(dict.fromkeys(worlds))
        unknown = [w for w in names if w not in list_worlds()]
        if unknown:
            raise KeyError(f"unknown world '{unknown[0]}' (known: {', '.join(list_worlds())}, or all)")
        return [WorldSource(w) for w in names]
    if worlds:
        raise ValueError("--world and --map exclude each other: a run is on built-in worlds or on one map")
    if scenarios_yaml is None:
        raise ValueError("--map needs --scenarios FILE.yaml (scenarios in the built-in schema)")
    for name, path in (("map", map_yaml), ("scenario", scenarios_yaml), ("obstacle", obstacles)):
        if path is not None and not Path(path).is_file():
            raise FileNotFoundError(f"{name} file not found: {path}")
    absolute = [str(Path(p).resolve()) if p is not None else None for p in (map_yaml, obstacles, scenarios_yaml)]
    return [WorldSource(Path(map_yaml).stem, *absolute)]


def _scenarios_of(sources: list[WorldSource], ids: list[str] | None) -> list[tuple[WorldSource, str]]:
    """(world, scenario id) pairs: the ids asked for (each in one of the worlds), or every
    scenario of every world."""
    available = [(s, sid) for s in sources for sid in s.load().scenarios]
    if not available:
        raise ValueError(f"no scenarios in {', '.join(s.name for s in sources)}")
    if not ids:
        return available
    known = [sid for _, sid in available]
    for sid in ids:
        if sid not in known:
            raise KeyError(f"no scenario '{sid}' in {', '.join(s.name for s in sources)} (known: {', '.join(known)})")
    return [(s, sid) for s, sid in available if sid in ids]


def _suite_sources(suite: str, *chosen_worlds) -> tuple[Suite, list[WorldSource]]:
    """The suite and its world; ValueError for an unknown suite or one given worlds or scenarios too."""
    if suite not in SUITES:
        raise ValueError(f"unknown suite '{suite}' (known: {', '.join(SUITES)})")
    if any(chosen_worlds):
        raise ValueError(f"--suite {suite} runs its own world: drop --world, --map and --scenarios")
    return SUITES[suite], [SUITES[suite].world]


def make_plan(*, methods: list[str] | None = None, worlds: list[str] | None = None,
              scenario_ids: list[str] | None = None, map_yaml: str | None = None, obstacles: str | None = None,
              scenarios_yaml: str | None = None, seeds: int | None = None, perception: str | None = None,
              config: MemnavConfig | None = None, people: bool = True, out: str | Path = "memnav_bench",
              suite: str | None = None) -> BenchPlan:
    """The plan of a run: every method x scenario x seed 0..seeds-1 (see ``world_sources``
    for the worlds), or the ``suite``'s (see ``SUITES``); ``out`` is the benchmark folder
    the tasks write to. Unset, ``methods`` are every method of Table I (a suite's own),
    ``seeds`` 5 (a suite's episodes) and ``perception`` fusion (a suite's)."""
    config = config if config is not None else MemnavConfig()
    if suite is not None:
        chosen, sources = _suite_sources(suite, worlds, map_yaml, obstacles, scenarios_yaml, scenario_ids)
        config = config.with_overrides(chosen.settings)
        default_methods, default_seeds, default_perception = chosen.methods, chosen.seeds, chosen.perception
    else:
        sources = world_sources(worlds, map_yaml, obstacles, scenarios_yaml)
        default_methods, default_seeds, default_perception = tuple(METHODS), 5, "fusion"
    methods = _check_methods(methods, default_methods)
    seeds = default_seeds if seeds is None else seeds
    perception = default_perception if perception is None else perception
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"the number of seeds must be a whole number >= 1, got {seeds!r}")
    if perception not in PERCEPTIONS:
        raise ValueError(f"unknown perception '{perception}' (known: {', '.join(PERCEPTIONS)})")
    pairs = _scenarios_of(sources, scenario_ids)
    settings = {"people_on": bool(people), "timeout_s": config.sim.timeout, "config_digest": config_digest(config)}
    lengths: dict = {}
    tasks = []
    for source, sid in pairs:
        sc = source.load().scenario(sid)
        for method in methods:
            radius = method_config(method, config).robot.radius
            if (source, sid, radius) not in lengths:
                try:
                    lengths[source, sid, radius] = shortest_path(source.load().truth, sc.start, sc.goal, radius).length
                except ValueError as e:
                    raise ValueError(f"{source.name} {sid}: {e}") from None
            tasks += [EpisodeTask(source, sid, method, perception, seed, bool(people), config,
                                  lengths[source, sid, radius], tuple(sc.start), tuple(sc.goal), settings,
                                  str(Path(out).resolve())) for seed in range(seeds)]
    return BenchPlan(tuple(tasks), settings)
