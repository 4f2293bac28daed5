"""Counterexample search: the second front door beside checking a given street (layer 9).

``run_search(SearchConfig(claim, seed=, budget=, time_limit=), executor, out)`` evaluates the
candidate stream of :mod:`.candidates` (a pure function of ``(seed, index)``) on an executor of
:mod:`.executors` (local process pool, dask, ray), minimises and de-duplicates every
counterexample (:mod:`.minimise`), certifies it (:mod:`.worker`) and writes it at once
(:mod:`.store`: an fsynced journal and atomic files, resumable).  The command line is
``exactstreet search`` (:mod:`exactstreet.cli.search`); ``docs/search.md`` describes the
output.  :mod:`.reaper` ends a local ray instance's processes when the search process dies.
"""

from .executors import EXECUTORS, DaskExecutor, LocalExecutor, RayExecutor, make_executor
from .loop import DEFAULT_CANDIDATE_BUDGET, SearchConfig, SearchSummary, run_search
from .store import CheckpointError, Disk, RunStore, StoreError
from .worker import Task, evaluate_batch

__all__ = ["DEFAULT_CANDIDATE_BUDGET", "EXECUTORS", "CheckpointError", "DaskExecutor", "Disk",
           "LocalExecutor", "RayExecutor", "RunStore", "SearchConfig", "SearchSummary",
           "StoreError", "Task", "evaluate_batch", "make_executor", "run_search"]
