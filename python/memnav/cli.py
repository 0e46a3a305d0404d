"""The ``memnav`` command."""

from __future__ import annotations

import argparse
import sys

from . import __version__


def _demo(args: argparse.Namespace) -> int:
    from .config import MemnavConfig
    from .mapping_demo import run_mapping_demo

    config = MemnavConfig.from_yaml(args.config) if args.config else MemnavConfig()
    summary = run_mapping_demo(args.out, world=args.world, scenario=args.scenario, config=config,
                               max_scans=args.max_scans, progress=not args.no_progress)
    print(f"{summary['scans']} scans of {summary['points_per_scan']} points: integrate "
          f"{summary['integrate_ms_median']:.2f} ms median, scene {summary['scene_ms_median']:.2f} ms median; "
          f"{summary['tiles']} tiles ({summary['memory_mb']:.1f} MB)")
    print(f"wrote {', '.join(summary['outputs'])} to {args.out}")
    return 0


def _config(args: argparse.Namespace) -> int:
    from .config import describe

    print(describe())
    return 0


def _worlds(args: argparse.Namespace) -> int:
    from .worlds import list_worlds, load_world

    for name in list_worlds():
        world = load_world(name)
        print(name)
        for s in world.scenarios.values():
            print(f"  {s.id}: {s.description}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="memnav", description="Memory-aware multi-sensor navigation.")
    parser.add_argument("--version", action="version", version=f"memnav {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    demo = sub.add_parser("demo", help="map a built-in world from simulated LiDAR scans and write pictures")
    demo.add_argument("--out", default="memnav_demo", help="output folder (default: %(default)s)")
    demo.add_argument("--world", default="hospital", help="built-in world (default: %(default)s)")
    demo.add_argument("--scenario", default="H1", help="scenario id in the world (default: %(default)s)")
    demo.add_argument("--config", help="YAML file of settings over the defaults")
    demo.add_argument("--max-scans", type=int, default=None, help="stop after this many scans")
    demo.add_argument("--no-progress", action="store_true", help="no progress bar")
    demo.set_defaults(run=_demo)

    sub.add_parser("config", help="print every setting with its default, unit and range").set_defaults(run=_config)
    sub.add_parser("worlds", help="list the built-in worlds and their scenarios").set_defaults(run=_worlds)

    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (KeyError, ValueError, FileNotFoundError) as e:
        message = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"memnav: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
