"""``memnav bench``: the paper's Table I, every method on every scenario over several
seeds, run in parallel (a local process pool or Ray).

- ``plan``: what a run does, checked before any episode runs (``make_plan``);
- ``task``: one episode as a task a worker runs (``run_task``), returning its JSON line;
- ``backends``: in this process, a spawned process pool, or Ray tasks;
- ``store``: ``episodes.jsonl``, append only, the key to resume;
- ``tables``: ``table.md`` and ``table.csv``; ``paths_figure``: ``paths.png``;
- ``run``: the run itself (``run_bench``).

Each episode's true trajectories go to ``episodes/*.npz`` (``eval.trajectory_record``);
SPL's shortest path is ``eval.shortest_path``.
"""

from .plan import BenchPlan, make_plan
from .run import BenchResult, run_bench, write_outputs

__all__ = ["BenchPlan", "make_plan", "BenchResult", "run_bench", "write_outputs"]
