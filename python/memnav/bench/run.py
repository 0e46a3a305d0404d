"""A benchmark run: the plan's episodes not yet in ``episodes.jsonl`` run on a backend
under one progress bar, each line appended as it finishes; then ``table.md``,
``table.csv`` and ``paths.png`` (and a suite's ``crowdnav.md``) are made again from every
line of the file."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from .paths_figure import plot_paths
from .backends import BACKENDS, import_ray, run_local, run_ray
from .crowdnav_table import write_crowdnav_md
from ..sim.circle_crossing import CROWDNAV_WORLD
from .plan import BenchPlan
from .store import EpisodeStore
from .tables import write_table_csv, write_table_md

__all__ = ["BenchResult", "run_bench", "write_outputs", "check_backend"]


@dataclass(frozen=True)
class BenchResult:
    """What a run did: episodes ``ran`` now, ``skipped`` (already in the file), how many of
    those run now ``raised`` and ``succeeded``, every line of the file afterwards, and the
    output files ``written`` from them."""

    ran: int
    skipped: int
    raised: int
    succeeded: int
    records: list
    written: list


def check_backend(backend: str, jobs: int | None, ray_address: str | None) -> None:
    """ValueError for a bad backend or job count, RuntimeError when Ray is asked for and
    missing: all before any episode runs."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend '{backend}' (known: {', '.join(BACKENDS)})")
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise ValueError(f"the number of jobs must be a whole number >= 1, got {jobs!r}")
    if ray_address is not None and backend != "ray":
        raise ValueError("--ray-address goes with --backend ray")
    if backend == "ray":
        import_ray()


def write_outputs(records: list[dict], out: str | Path) -> list[str]:
    """table.md, table.csv and paths.png in ``out`` from the episodes.jsonl lines, and
    crowdnav.md when some are of the crowdnav suite."""
    out = Path(out)
    write_table_md(records, out / "table.md")
    write_table_csv(records, out / "table.csv")
    plot_paths(records, out, out / "paths.png")
    written = ["table.md", "table.csv", "paths.png"]
    if any(r["world"] == CROWDNAV_WORLD for r in records):
        write_crowdnav_md(records, out / "crowdnav.md")
        written.append("crowdnav.md")
    return written


def run_bench(plan: BenchPlan, out: str | Path, *, resume: bool = False, jobs: int | None = None,
              backend: str = "local", ray_address: str | None = None, progress: bool = True) -> BenchResult:
    """Runs the plan's missing episodes into ``out`` (see the module docstring). ``jobs``:
    episodes at once (local default 1; Ray default: as many as the cluster runs). Without
    ``resume`` a folder whose episodes.jsonl holds episodes is a ValueError."""
    check_backend(backend, jobs, ray_address)
    out = Path(out)
    store = EpisodeStore(out / "episodes.jsonl")
    done = store.check_can_add(resume, plan.settings)
    todo = [t for t in plan.tasks if t.key not in done]
    (out / "episodes").mkdir(parents=True, exist_ok=True)
    results = run_ray(todo, jobs, ray_address) if backend == "ray" else run_local(todo, jobs or 1)
    finished = raised = succeeded = 0
    with tqdm(total=len(plan.tasks), initial=len(plan.tasks) - len(todo), desc="episodes", unit="ep",
              disable=not progress) as bar:
        for record in results:
            store.append(record)
            finished += 1
            raised += "error" in record
            succeeded += bool(record["success"])
            bar.set_postfix_str(f"{succeeded}/{finished} reached" + (f", {raised} raised" if raised else ""),
                                refresh=False)
            bar.update(1)
    records = store.records()
    written = write_outputs(records, out) if records else []
    return BenchResult(len(todo), len(plan.tasks) - len(todo), raised, succeeded, records, written)
