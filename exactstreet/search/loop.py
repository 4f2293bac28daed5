"""The search loop: hand batches of candidate indices to an executor, record every result as it
arrives, stop on the budget, the deadline, a signal or a fault, and summarise.

Based on: :mod:`.candidates` (the stream is a function of ``(seed, index)``), :mod:`.store`
(journal and files), :mod:`.executors`.

Rules the loop keeps:

* **determinism** — with ``budget`` the indices ``0 .. budget - 1`` are evaluated whatever the
  executor and worker count; results are ordered by index; a canonical form keeps the file of
  its smallest index; the one result that depends on the machine is a candidate's
  ``undecided: budget`` when it needs about ``candidate_budget`` CPU seconds
  (``docs/search.md``, "Determinism");
* **scheduling** — at most ``workers + 1`` tasks are in flight (one queued behind the busy
  workers), and a new one is submitted as soon as one finishes, so a worker that frees up gets
  the next small batch at once and a worker pinned by a long candidate holds no queue; the
  per-candidate budget bounds how long a worker can be pinned;
* **nothing lost** — each result is on disk (files, then an fsynced journal line) before it is
  counted; an interrupted or failed run leaves a journal that ``resume`` continues;
* **worker death** — the batches in flight when a worker died are retried one at a time; a
  batch that kills its worker again is recorded as failed and the run is incomplete;
* **signals** — SIGINT/SIGTERM stop the loop (batches in flight are abandoned and run again
  on resume); a second signal interrupts at once.
"""

from __future__ import annotations

import signal
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from ..errors import InputError
from .objectives import check_search_claim
from .store import RunStore, StoreError
from .worker import Task, is_budgeted

__all__ = ["DEFAULT_CANDIDATE_BUDGET", "SearchConfig", "SearchSummary", "run_search"]

#: ``--candidate-budget`` when not given: CPU seconds per candidate.  The median candidate of
#: ``det-ratio-9`` takes about 0.7 s of CPU; some undecided zig-zags took 36 s and 169 s and
#: pinned a worker for most of a run (issue 18).
DEFAULT_CANDIDATE_BUDGET = 10.0


@dataclass(frozen=True)
class SearchConfig:
    """What to search: ``claim``, the stream ``seed``, at most ``budget`` candidates and/or
    ``time_limit`` seconds (at least one), ``batch`` indices per task."""

    claim: str
    seed: int = 0
    budget: int | None = None
    time_limit: float | None = None
    batch: int = 1
    climb_steps: int = 24
    minimise_budget: int = 150
    #: CPU seconds a candidate may take before it is recorded ``undecided: budget`` (``None``:
    #: no limit; the CLI's default is :data:`DEFAULT_CANDIDATE_BUDGET`)
    candidate_budget: float | None = None

    def header(self) -> dict[str, Any]:
        return {"claim": self.claim, "seed": self.seed, "batch": self.batch,
                "climb_steps": self.climb_steps, "minimise_budget": self.minimise_budget,
                "budget": self.budget, "candidate_budget": self.candidate_budget}


@dataclass
class SearchSummary:
    """The closing figures of a run (counts over every index done, resumed ones included)."""

    claim: str
    evaluated: int = 0
    holds: int = 0
    refuted: int = 0
    undecided: int = 0
    written: int = 0
    failed: int = 0
    #: undecided candidates abandoned after the per-candidate budget (counted in ``undecided``)
    budgeted: int = 0
    seconds: float = 0.0
    #: ``"complete"``, ``"time"`` (deadline reached), ``"interrupted"``, ``"incomplete"``
    #: (failed batches or a store error)
    ending: str = "complete"
    signal: int | None = None
    error: str | None = None
    files: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    origins: dict[str, int] = field(default_factory=dict)
    #: the searched indices' span, e.g. "0-99"
    span: str = ""
    #: the largest margin reached (claims with one): ``(tier, decimal text, index)``
    best_margin: tuple[int, str, int] | None = None
    #: why candidates were left undecided: reason (in full) -> their indices, ascending
    undecided_reasons: dict[str, list[int]] = field(default_factory=dict)


def _batches(cfg: SearchConfig, done: set[int], failed: set[int]) -> Iterator[list[int]]:
    """Consecutive indices not done yet (failed ones are tried again), ``cfg.batch`` at a time;
    endless without a budget."""
    i = 0
    cur: list[int] = []
    while cfg.budget is None or i < cfg.budget:
        if i not in done:
            cur.append(i)
            if len(cur) == cfg.batch:
                yield cur
                cur = []
        i += 1
    if cur:
        yield cur


class _Signals:
    """SIGINT/SIGTERM set a flag the loop polls; a second one raises ``KeyboardInterrupt``."""

    def __init__(self) -> None:
        self.received: int | None = None
        self._old: dict[int, Any] = {}

    def __enter__(self) -> _Signals:
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._old[sig] = signal.signal(sig, self._handle)
            except ValueError:  # not the main thread: no handlers (the caller stops us)
                pass
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.received is not None:
            raise KeyboardInterrupt
        self.received = signum

    def __exit__(self, *exc: Any) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


def _summarise(store: RunStore, s: SearchSummary) -> None:
    s.evaluated = len(store.done)
    for r in store.done.values():
        st = r.get("status")
        if st == "holds":
            s.holds += 1
        elif st == "refuted":
            s.refuted += 1
        else:
            s.undecided += 1
            s.budgeted += is_budgeted(r)
            why = str(r.get("detail") or f"status {st!r}, no reason recorded")
            s.undecided_reasons.setdefault(why, []).append(int(r["index"]))
        o = str(r.get("origin", "?"))
        s.origins[o] = s.origins.get(o, 0) + 1
        m = r.get("margin")
        if m is not None:
            # for the report only: the certified decimal texts, compared as decimals
            key = (int(m[0]), Fraction(m[1]))
            if s.best_margin is None or key > (s.best_margin[0], Fraction(s.best_margin[1])):
                s.best_margin = (int(m[0]), str(m[1]), int(r["index"]))
    for indices in s.undecided_reasons.values():
        indices.sort()
    s.written = len(store.kept)
    s.failed = len(store.failed)
    if store.done:
        s.span = f"{min(store.done)}-{max(store.done)}"


def run_search(cfg: SearchConfig, executor: Any, out: str | Path, *, resume: bool = False,
               retry_budgeted: bool = False, store: RunStore | None = None,
               progress: Callable[[SearchSummary, int, float], None] | None = None,
               poll: float = 0.2) -> SearchSummary:
    """Run the search ``cfg`` on ``executor``, checkpointing in ``out``.

    Returns the summary (the executor is closed).  Raises :class:`InputError` for an unknown
    claim, a bad budget, an existing run without ``resume``, a checkpoint that cannot be read
    or does not match ``cfg`` (claim, seed, batch, climb and minimise settings).
    ``progress(summary_so_far, in_flight, elapsed)`` is called after every result.

    On ``resume`` the candidates recorded ``undecided: budget`` are kept (done); with
    ``retry_budgeted`` those whose budget was smaller than ``cfg.candidate_budget`` (all of
    them if it is ``None``) are withdrawn (a ``void`` journal line each) and evaluated again.
    """
    check_search_claim(cfg.claim)
    if cfg.budget is None and cfg.time_limit is None:
        raise InputError("give --budget N and/or --time S", field="--budget")
    if cfg.budget is not None and cfg.budget < 0:
        raise InputError(f"--budget must be at least 0, got {cfg.budget}", field="--budget")
    if cfg.time_limit is not None and cfg.time_limit <= 0:
        raise InputError(f"--time must be positive, got {cfg.time_limit}", field="--time")
    if cfg.batch < 1:
        raise InputError(f"--batch must be at least 1, got {cfg.batch}", field="--batch")
    if cfg.candidate_budget is not None and not 0 < cfg.candidate_budget < float("inf"):
        raise InputError(f"--candidate-budget must be a positive number of seconds, got "
                         f"{cfg.candidate_budget}", field="--candidate-budget")
    if retry_budgeted and not resume:
        raise InputError("--retry-budgeted goes with --resume (it evaluates again the "
                         "candidates a run recorded 'undecided: budget')",
                         field="--retry-budgeted")
    st = store or RunStore(Path(out))
    st.out = Path(out)
    summary = SearchSummary(cfg.claim)
    try:
        if resume:
            st.load()
            assert st.header is not None
            mine = cfg.header()
            for key in ("claim", "seed", "batch", "climb_steps", "minimise_budget"):
                if st.header.get(key) != mine[key]:
                    raise InputError(f"{st.journal}: the run there has {key} = "
                                     f"{st.header.get(key)!r}, this one {mine[key]!r}; "
                                     f"resume with the same settings", field=f"--{key}")
            # only now, with the settings known to match, is the journal written to
            summary.notes += st.repair()
            if retry_budgeted:
                summary.notes += _withdraw_budgeted(st, cfg.candidate_budget)
        else:
            st.create(cfg.header())
    except BaseException:
        executor.close(abandon=True)
        raise
    t0 = time.monotonic()
    deadline = None if cfg.time_limit is None else t0 + cfg.time_limit
    pending = _batches(cfg, set(st.done), set(st.failed))
    in_flight: dict[Any, tuple[list[int], int]] = {}  # handle -> (indices, attempt)
    suspects: deque[tuple[list[int], int]] = deque()
    exhausted = False
    abandon = False

    def task(indices: list[int]) -> Task:
        return Task(cfg.claim, cfg.seed, tuple(indices), cfg.climb_steps, cfg.minimise_budget,
                    cfg.candidate_budget)

    def report() -> None:
        if progress is not None:
            live = SearchSummary(cfg.claim)
            _summarise(st, live)
            progress(live, len(in_flight), time.monotonic() - t0)

    with _Signals() as sigs:
        try:
            while True:
                if sigs.received is not None:
                    summary.ending, summary.signal, abandon = "interrupted", sigs.received, True
                    break
                now = time.monotonic()
                out_of_time = deadline is not None and now >= deadline
                # fill the pipeline: suspects alone, one at a time; else one task per worker
                # and one queued, so that whichever worker frees up first takes the next
                if suspects:
                    if not in_flight:
                        idx, attempt = suspects.popleft()
                        in_flight[executor.submit(task(idx))] = (idx, attempt)
                elif not out_of_time and not exhausted:
                    while len(in_flight) < max(1, executor.workers) + 1:
                        idx_next = next(pending, None)
                        if idx_next is None:
                            exhausted = True
                            break
                        in_flight[executor.submit(task(idx_next))] = (idx_next, 0)
                if not in_flight:
                    if out_of_time and not exhausted:
                        summary.ending = "time"
                    break
                if out_of_time and now >= deadline + _grace(cfg.time_limit):
                    summary.ending, abandon = "time", True
                    break
                for h in executor.wait(list(in_flight), poll):
                    if h not in in_flight:  # dropped by a pool reset just above
                        continue
                    idx, attempt = in_flight.pop(h)
                    kind, value = executor.outcome(h)
                    if kind == "ok":
                        summary.files += st.record(idx, sorted(value, key=lambda r: r["index"]))
                        report()
                    elif kind == "died" and attempt == 0:
                        # which batch killed the worker is not known: it runs again alone; a
                        # broken local pool fails every batch in flight, so they all do
                        suspects.append((idx, 1))
                        if executor.name == "local":
                            suspects.extend((i2, 1) for i2, _ in in_flight.values())
                            in_flight.clear()
                            executor.reset()
                    else:
                        why = value if kind == "error" else f"{value} (twice; run alone)"
                        st.record_failed(idx, why)
                        summary.notes.append(f"candidates {idx[0]}-{idx[-1]} failed: {why}")
                        if kind == "died":
                            executor.reset()
        except StoreError as exc:
            summary.ending, summary.error, abandon = "incomplete", str(exc), True
        finally:
            executor.close(abandon=abandon or bool(in_flight))
    summary.seconds = time.monotonic() - t0
    _summarise(st, summary)
    if summary.ending == "complete" and st.failed:
        summary.ending = "incomplete"
    return summary


def _withdraw_budgeted(st: RunStore, budget: float | None) -> list[str]:
    """Withdraw the candidates recorded ``undecided: budget`` under a budget smaller than
    ``budget`` (``None``: no limit), so that this run evaluates them again."""
    redo, kept = [], []
    for i, r in sorted(st.done.items()):
        if is_budgeted(r):
            (redo if budget is None or Fraction(str(r["budget"])) < Fraction(str(budget))
             else kept).append(i)
    notes = []
    if redo:
        st.withdraw(redo, f"--retry-budgeted: recorded 'undecided: budget', evaluated again "
                          f"with --candidate-budget {'none' if budget is None else f'{budget:g}'}")
        notes.append(f"--retry-budgeted: {len(redo)} candidate{'s' * (len(redo) != 1)} "
                     f"recorded 'undecided: budget' evaluated again ({_span(redo)})")
    if kept:
        notes.append(f"--retry-budgeted: {len(kept)} budgeted candidate"
                     f"{'s' * (len(kept) != 1)} kept: their budget was not smaller than "
                     f"this run's; give a larger --candidate-budget ({_span(kept)})")
    if not redo and not kept:
        notes.append("--retry-budgeted: no candidate was recorded 'undecided: budget'")
    return notes


def _span(indices: list[int], shown: int = 5) -> str:
    more = f" and {len(indices) - shown} more" if len(indices) > shown else ""
    return "candidates " + ", ".join(map(str, indices[:shown])) + more


def _grace(time_limit: float | None) -> float:
    """How long past the deadline batches in flight may finish (they are re-run on resume)."""
    return 0.0 if time_limit is None else min(30.0, 0.25 * time_limit)
