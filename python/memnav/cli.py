"""The ``memnav`` command."""

from __future__ import annotations

import argparse
import sys

from . import __version__
from .sim.methods import KNOWN_METHODS, METHODS
from .sim.runner import PERCEPTIONS


def _load_world(args: argparse.Namespace):
    from .sim.world import SimWorld

    if args.map:
        if not args.scenarios:
            raise ValueError("--map needs --scenarios (a scenarios YAML in the built-in schema)")
        return SimWorld.from_files(args.map, args.obstacles, args.scenarios)
    return SimWorld.builtin(args.world)


def _run_and_write(args: argparse.Namespace, world, scenario: str, config) -> int:
    from .eval.episode_outputs import write_episode
    from .sim.runner import run_episode

    from .sim.cameras import CameraRig

    if args.no_cameras and args.perception == "fusion":
        raise ValueError("--perception fusion needs the cameras: drop --no-cameras or use --perception lidar")
    episode = run_episode(world, scenario, method=args.method, seed=args.seed, config=config,
                          people=not args.no_people, progress=not args.no_progress,
                          frame_every=None if args.no_animation else 0.5,
                          cameras=None if args.no_cameras else CameraRig(config.sim), perception=args.perception)
    written = write_episode(episode, world, args.out, animation=not args.no_animation)
    m = episode.metrics
    contact = m["first_static_contact"]
    verdict = f"success ({m['time_to_goal']:.1f} s)" if m["success"] else \
        "NOT a success (reached through static geometry)" if m["reached"] else \
        (f"NOT reached (stopped by a static collision at ({contact['xy'][0]:.2f}, {contact['xy'][1]:.2f}) m, "
         f"{contact['time']:.1f} s)") if m["end"] == "static_collision" else "NOT reached (timeout)"
    print(f"{world.name} {scenario} {args.method} seed {args.seed}: {verdict}, collisions {m['collisions']}/{m['encounters']} encounters, static collisions "
          f"{m['static_collisions']}, tortuosity {m['tortuosity']:.2f}, min clearance {m['min_clearance']:.2f} m, "
          f"control {m['control_step_ms']['median']:.2f} ms median")
    if "detection" in m:
        d = m["detection"]
        print(f"perception {args.perception}: precision {_ratio(d['precision'])}, recall {_ratio(d['recall'])}, "
              f"position RMSE {_ratio(d['position_rmse'])} m, {d['perception_ms']['median']:.2f} ms median per scan")
    print(f"wrote {', '.join(written)} to {args.out}")
    return 0


def _ratio(x) -> str:
    return "n/a" if x is None else f"{x:.2f}"


def _config_from(args: argparse.Namespace):
    from .config import MemnavConfig

    cfg = MemnavConfig.from_yaml(args.config) if args.config else MemnavConfig()
    if getattr(args, "timeout", None) is not None:
        cfg = cfg.replace("sim.timeout", args.timeout)
    return cfg


def _demo(args: argparse.Namespace) -> int:
    from .sim.world import SimWorld

    return _run_and_write(args, SimWorld.builtin("hospital"), args.scenario, _config_from(args))


def _run(args: argparse.Namespace) -> int:
    return _run_and_write(args, _load_world(args), args.scenario, _config_from(args))


def _whole_number(option: str, text: str | None) -> int | None:
    """The value of ``option`` as an int >= 1 (None stays None); ValueError otherwise."""
    if text is None:
        return None
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise ValueError(f"{option} must be a whole number >= 1, got '{text}'")
    return value


def _bench(args: argparse.Namespace) -> int:
    from .bench import make_plan, run_bench
    from .bench.run import check_backend
    from .bench.tables import cell_summary, cell_text, table_grid

    jobs = _whole_number("--jobs", args.jobs)
    check_backend(args.backend, jobs, args.ray_address)
    if args.suite and args.timeout is not None:
        raise ValueError(f"--suite {args.suite} fixes the time limit of its protocol: drop --timeout")
    # With --map, --scenarios is the scenarios file, then the ids to run from it.
    scenarios = args.scenarios or []
    scenarios_yaml, ids = (scenarios[0] if scenarios else None, scenarios[1:]) if args.map else (None, scenarios)
    plan = make_plan(methods=args.methods, worlds=args.world, scenario_ids=ids, map_yaml=args.map,
                     obstacles=args.obstacles, scenarios_yaml=scenarios_yaml,
                     seeds=_whole_number("--seeds", args.seeds), perception=args.perception,
                     config=_config_from(args), people=not args.no_people, out=args.out, suite=args.suite)
    result = run_bench(plan, args.out, resume=args.resume, jobs=jobs, backend=args.backend,
                       ray_address=args.ray_address, progress=not args.no_progress)
    print(f"ran {result.ran} episodes ({result.succeeded} reached the goal, {result.raised} raised), skipped "
          f"{result.skipped} already in {args.out}/episodes.jsonl")
    grid = table_grid(result.records)
    for row in grid.rows:
        print(f"  {grid.row_label(row)}: {cell_text(cell_summary(grid.of_row(row)))}")
    print(f"wrote {', '.join(result.written)} to {args.out}")
    return 0


def _config(args: argparse.Namespace) -> int:
    from .config import MemnavConfig, describe

    sys.stdout.write(MemnavConfig.defaults_yaml() if args.yaml else describe() + "\n")
    return 0


def _worlds(args: argparse.Namespace) -> int:
    from .sim.scenarios import list_worlds, load_world

    for name in list_worlds():
        world = load_world(name)
        print(name)
        for s in world.scenarios.values():
            print(f"  {s.id}: {s.description}")
    return 0


def _episode_options(p, out_default: str) -> None:
    """The options of one episode, shared by demo and run."""
    p.add_argument("--out", default=out_default, help="output folder (default: %(default)s)")
    p.add_argument("--method", default="memnav", choices=list(KNOWN_METHODS),
                   help="; ".join(f"{name}: {text}" for name, (text, _) in KNOWN_METHODS.items())
                   + " (default: %(default)s)")
    p.add_argument("--perception", default="fusion", choices=list(PERCEPTIONS),
                   help="how the robot finds people: LiDAR + camera masks, LiDAR alone, or ground truth "
                        "(default: %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="people's start points and sensor noise (default: 0)")
    p.add_argument("--config", help="YAML file of settings over the defaults")
    p.add_argument("--timeout", type=float, help="seconds before the episode fails (default: sim.timeout)")
    p.add_argument("--no-people", action="store_true", help="remove the people (static sanity check)")
    p.add_argument("--no-animation", action="store_true", help="skip animation.gif")
    p.add_argument("--no-cameras", action="store_true", help="do not render the four cameras (faster)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _add_demo_and_run(sub) -> None:
    demo = sub.add_parser("demo", help="drive a built-in hospital scenario among people and write pictures")
    demo.add_argument("--scenario", default="H6", help="hospital scenario id (default: %(default)s)")
    _episode_options(demo, "memnav_demo")
    demo.set_defaults(run=_demo)

    run = sub.add_parser("run", help="run one scenario and write metrics.json and pictures")
    run.add_argument("--world", default="hospital", help="built-in world (default: %(default)s); see `memnav worlds`")
    run.add_argument("--scenario", required=True, help="scenario id, e.g. H3 or W1")
    run.add_argument("--map", help="a ROS map YAML of your own building, instead of --world")
    run.add_argument("--scenarios", help="scenarios YAML for --map (schema of the built-in worlds)")
    run.add_argument("--obstacles", help="optional polygons with heights for --map (obstacles.json schema)")
    _episode_options(run, "memnav_run")
    run.set_defaults(run=_run)


def _add_bench(sub) -> None:
    from .bench.plan import SUITES

    bench = sub.add_parser("bench", help="the paper's Table I: methods x scenarios x seeds, in parallel, to "
                                         "episodes.jsonl, table.md, table.csv and paths.png; or a suite's protocol")
    bench.add_argument("--suite", choices=list(SUITES),
                       help="crowdnav: CrowdNav's circle-crossing protocol in open space (its own world, settings "
                            "and time limit; default methods " + ", ".join(SUITES["crowdnav"].methods) +
                            f", {SUITES['crowdnav'].seeds} episodes, {SUITES['crowdnav'].perception} perception), "
                            "to crowdnav.md as well")
    bench.add_argument("--methods", nargs="+", metavar="M",
                       help="methods to compare (default: all of Table I: " + ", ".join(METHODS) + "; also: " +
                            ", ".join(m for m in KNOWN_METHODS if m not in METHODS) + ")")
    bench.add_argument("--world", action="append", metavar="W",
                       help="a built-in world, or all (repeat for several; default: all)")
    bench.add_argument("--scenarios", nargs="+", metavar="S",
                       help="scenario ids to run (default: every scenario of the worlds); with --map: the "
                            "scenarios YAML, then optionally the ids to run from it")
    bench.add_argument("--map", help="a ROS map YAML of your own building, instead of --world")
    bench.add_argument("--obstacles", help="optional polygons with heights for --map (obstacles.json schema)")
    bench.add_argument("--seeds", metavar="N",
                       help="seeds 0..N-1 per method and scenario (default: 5, or the suite's episodes)")
    bench.add_argument("--perception", choices=list(PERCEPTIONS),
                       help="how the robot finds people (default: fusion, or the suite's; fusion renders the "
                            "cameras)")
    bench.add_argument("--jobs", metavar="N",
                       help="episodes at once (default: 1 locally; with Ray as many as the cluster runs)")
    bench.add_argument("--backend", default="local", metavar="local|ray",
                       help="local: a process pool here, or ray: Ray tasks (pip install 'memnav[bench-ray]') "
                            "(default: %(default)s)")
    bench.add_argument("--ray-address", metavar="ADDR", help="the Ray cluster to use (default: start one here)")
    bench.add_argument("--out", default="memnav_bench", metavar="DIR", help="output folder (default: %(default)s)")
    bench.add_argument("--resume", action="store_true",
                       help="add the episodes missing from OUT/episodes.jsonl, keeping those already there")
    bench.add_argument("--timeout", type=float, help="seconds before an episode fails (default: sim.timeout)")
    bench.add_argument("--config", help="YAML file of settings over the defaults")
    bench.add_argument("--no-people", action="store_true", help="remove the people (static sanity check)")
    bench.add_argument("--no-progress", action="store_true", help="no progress bar")
    bench.set_defaults(run=_bench)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="memnav", description="Memory-aware multi-sensor navigation.")
    parser.add_argument("--version", action="version", version=f"memnav {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    _add_demo_and_run(sub)
    _add_bench(sub)
    p = sub.add_parser("config", help="print every setting with its default, unit and range")
    p.add_argument("--yaml", action="store_true", help="print the defaults as a commented YAML file instead")
    p.set_defaults(run=_config)
    sub.add_parser("worlds", help="list the built-in worlds and their scenarios").set_defaults(run=_worlds)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except (KeyError, ValueError, FileNotFoundError, RuntimeError) as e:
        message = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"memnav: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
