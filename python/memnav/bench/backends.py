"""Where the episodes run: in this process, in a local pool of worker processes, or as
Ray tasks. Each backend yields the episodes' lines as they finish (in any order); an
episode's seed is in its task, so which worker ran it changes nothing. A worker that dies
gives its episode a failed line."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Iterator

from .task import EpisodeTask, failed_record, run_task

__all__ = ["BACKENDS", "run_local", "run_ray", "import_ray"]

BACKENDS = ("local", "ray")


def run_local(tasks: list[EpisodeTask], jobs: int) -> Iterator[dict]:
    """The tasks here (``jobs`` 1) or in up to ``jobs`` spawned worker processes (which import
    the caller's main module: it needs an ``if __name__ == "__main__"`` guard)."""
    workers = min(jobs, len(tasks))
    if workers <= 1:
        for task in tasks:
            yield run_task(task)
        return
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        pending = {pool.submit(run_task, task): task for task in tasks}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                task = pending.pop(future)
                error = future.exception()
                yield future.result() if error is None else failed_record(task, f"worker died: {error!r}")
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def import_ray():
    """The ray module; RuntimeError saying how to install it when it is missing."""
    try:
        import ray
    except ImportError:
        raise RuntimeError("--backend ray needs Ray: pip install 'memnav[bench-ray]' (ray>=2.9)") from None
    return ray


def run_ray(tasks: list[EpisodeTask], jobs: int | None, address: str | None) -> Iterator[dict]:
    """The tasks as Ray tasks of one CPU each, on the cluster at ``address`` (None: a Ray
    instance started here, with ``jobs`` CPUs). At most ``jobs`` run at once (None: as
    many as the cluster schedules). memnav must be importable on every node."""
    ray = import_ray()
    try:
        ray.init(address=address, num_cpus=jobs if address is None else None, include_dashboard=False,
                 log_to_driver=False)
    except Exception as e:  # Ray's own errors: no cluster there, a bad address, ...
        where = f"the Ray cluster at {address}" if address else "a local Ray instance"
        raise RuntimeError(f"could not start or reach {where}: {type(e).__name__}: {e}") from None
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(run_task)
        queue = list(tasks)
        pending: dict = {}
        while queue or pending:
            while queue and (jobs is None or len(pending) < jobs):
                task = queue.pop(0)
                pending[remote.remote(task)] = task
            (ref,), _ = ray.wait(list(pending), num_returns=1)
            task = pending.pop(ref)
            try:
                record = ray.get(ref)
            except Exception as e:  # the worker died or could not run the task at all
                record = failed_record(task, f"Ray task failed: {type(e).__name__}: {e}")
            yield record
    finally:
        ray.shutdown()
