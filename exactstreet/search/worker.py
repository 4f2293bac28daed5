"""What a worker does with a batch of candidate indices: draw, climb, decide, minimise, certify.

A task and its result are plain JSON-able data (no geometry objects cross process or machine
boundaries), and a result depends only on ``(claim, seed, index, options)``: that is what makes
the local pool, dask and ray interchangeable (:mod:`.executors`).  The one exception is the
per-candidate budget (``Task.candidate_budget``, ``--candidate-budget``): a candidate whose
evaluation uses more CPU seconds than that is abandoned and recorded ``undecided: budget``
(:func:`budget_result`); whether a candidate close to the budget makes it depends on the
machine, so that is the one result not fixed by the seed (``docs/search.md``, "Determinism").

The budget is enforced inside the worker, the same way for every executor: a watchdog thread
reads the CPU clock of the thread evaluating the candidate (``pthread_getcpuclockid``; the wall
clock where that is missing) and, past the budget, raises :class:`CandidateBudgetExceeded` in
it (``PyThreadState_SetAsyncExc``).  That exception derives from ``BaseException``, so no
``except Exception`` in the pipeline swallows it.  It is delivered between two bytecodes: a
long call into C code (python-flint) finishes first.  The pipeline's caches only ever hold
finished values (a memo is stored after it is computed), so an abandoned evaluation leaves the
worker's state as it found it, and the worker goes on with the next candidate.  A refutation
is never thrown away for time: once the candidate is refuted the watchdog is disarmed, and
minimising and certifying run to the end (bounded by ``minimise_budget`` evaluations).

Based on: ``docs/claims.md`` (a verdict is holds / refuted with a certificate / undecided with
why); :func:`exactstreet.claims.decide`; :mod:`exactstreet.certificates.certificate` when present
(else the instance, parameters and exact verdict, marked ``"kind": "verdict"``).
"""

from __future__ import annotations

import ctypes
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..claims.verdicts import CLAIMS
from ..claims.walks import Decision, WalkParams
from ..errors import UndecidedError
from ..numbers.algebraic.real import to_decimal
from ..registry import decide
from ..streets.builders import StreetInstance, instance_to_json
from .candidates import OBJECTIVES, build_street, climb, draw_candidate, params_to_json, rng_for
from .families import FAMILIES
from .minimise import canonical_key, minimise
from .objectives import decider, margin, promising

__all__ = ["BUDGET_REASON", "CandidateBudgetExceeded", "Task", "budget_result",
           "certificate_dict", "evaluate_batch", "evaluate_index", "is_budgeted"]

#: how the ``detail`` of a candidate abandoned for its budget starts (``undecided: budget``)
BUDGET_REASON = "undecided: budget"


@dataclass(frozen=True)
class Task:
    """A batch of consecutive indices of one search."""

    claim: str
    seed: int
    indices: tuple[int, ...]
    climb_steps: int = 24
    minimise_budget: int = 150
    #: CPU seconds one candidate may use before it is abandoned (``None``: no limit)
    candidate_budget: float | None = None


class CandidateBudgetExceeded(BaseException):  # noqa: N818 (not an error: a verdict's reason)
    """Raised inside a worker's evaluating thread when its candidate ran past the budget."""


def _async_raise(tid: int, exc: type[BaseException] | None) -> None:
    """Raise ``exc`` in thread ``tid`` at its next bytecode (``None``: withdraw a pending one)."""
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(tid),
                                               ctypes.py_object(exc) if exc else None)


def _cpu_clock(tid: int) -> Callable[[], float]:
    """A clock of the CPU time of thread ``tid`` (the wall clock where there is none)."""
    try:
        cid = time.pthread_getcpuclockid(tid)
        time.clock_gettime(cid)
    except (AttributeError, OSError):
        return time.monotonic
    return lambda: time.clock_gettime(cid)


class _Watchdog:
    """Arms a budget of ``seconds`` CPU seconds over the calling thread (module docstring).

    ``disarm()`` makes the rest of the evaluation exempt.  The state changes under a lock, and
    leaving the ``with`` withdraws an exception fired but not delivered yet, so the exception
    can only surface inside the ``with`` block (or its exit), where the caller catches it."""

    _active: _Watchdog | None = None

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds
        self.tid = threading.get_ident()
        self.clock = _cpu_clock(self.tid)
        self._lock = threading.Lock()
        self._state = "armed"  # "armed" -> "fired" | "off"
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True,
                                        name="exactstreet-candidate-budget")

    def __enter__(self) -> _Watchdog:
        self._t0 = self.clock()
        _Watchdog._active = self
        self._thread.start()
        return self

    def _watch(self) -> None:
        step = min(0.05, self.seconds / 10)
        while not self._stop.wait(step):
            if self.clock() - self._t0 >= self.seconds:
                with self._lock:
                    if self._state == "armed":
                        self._state = "fired"
                        _async_raise(self.tid, CandidateBudgetExceeded)
                return

    def disarm(self) -> None:
        with self._lock:
            if self._state == "fired":
                _async_raise(self.tid, None)  # not delivered yet: the refutation stands
            self._state = "off"
        self._stop.set()

    def __exit__(self, *exc: Any) -> None:
        _Watchdog._active = None
        self._stop.set()
        with self._lock:
            if self._state == "fired":
                _async_raise(self.tid, None)  # fired, not delivered: withdrawn (it ran over)
            self._state = "off"
        self._thread.join()


def _disarm_budget() -> None:
    dog = _Watchdog._active
    if dog is not None and dog.tid == threading.get_ident():
        dog.disarm()


def budget_result(task: Task, index: int, origin: str | None) -> dict[str, Any]:
    """The record of candidate ``index`` abandoned after ``task.candidate_budget`` CPU seconds:
    ``undecided``, its detail starting with :data:`BUDGET_REASON`, the budget in ``budget``."""
    b = f"{task.candidate_budget:g}"
    if float(b) != task.candidate_budget:  # the exact value (a retry compares with it)
        b = repr(float(task.candidate_budget))
    return {"index": index, "status": "undecided", "origin": origin or "?", "evaluations": 0,
            "budget": b,
            "detail": f"{BUDGET_REASON}: candidate {index} of seed {task.seed} used more than "
                      f"{b} s of CPU time (--candidate-budget {b}); --resume --retry-budgeted "
                      f"with a larger --candidate-budget evaluates it again"}


def is_budgeted(result: dict[str, Any]) -> bool:
    """Whether a journaled result is a candidate abandoned for its budget."""
    return "budget" in result and str(result.get("detail", "")).startswith(BUDGET_REASON)


def _verdict_json(d: Decision) -> dict[str, Any]:
    v = d.verdict
    return {"claim": v.claim, "status": v.status, "detail": v.detail, "figures": dict(v.figures)}


def certificate_dict(street: Any, claim: str, params: WalkParams, d: Decision) -> dict[str, Any]:
    """The certificate of a refutation: :func:`exactstreet.certificates.certificate.certificate_for`
    when that module exists, else the exact verdict (re-checkable with ``exactstreet walk``).

    ``det-ratio-9-additive`` is certified as itself (the checker re-derives ``9 SP + 2uF``).
    ``det-ratio-9-min-scale`` is not one the checker knows: its certificate is the walk's
    ``det-ratio-9`` entry (refuted too, since
    either refutation makes the ratio exceed 9; the checker re-walks it and re-derives the
    path, the shortest path and the ratio), with the corrected claim's verdict under
    ``extra``, marked as not re-derived by the checker (the funnel count and depths)."""
    try:
        from ..certificates.certificate import CERTIFIABLE, certificate_for
    except ImportError:
        return {"kind": "verdict", "claim": claim, "params": params_to_json(params),
                "verdict": _verdict_json(d)}
    if claim in CLAIMS or claim in CERTIFIABLE:
        return certificate_for(street, [(claim, params, d)])
    base = decide(street, "det-ratio-9", params)
    return certificate_for(street, [("det-ratio-9", params, base)], extra={
        "corrected_claim": claim, "verdict": _verdict_json(d),
        "checked": "the checker re-derives the det-ratio-9 entry (walk, path, shortest path, "
                   "ratio); this corrected claim's own terms (the number of funnels, their "
                   "depths) are exactstreet's, not re-derived by the checker"})


def _refutes(claim: str) -> Callable[[StreetInstance, WalkParams], bool]:
    decide_it = decider(claim)

    def refutes(inst: StreetInstance, params: WalkParams) -> bool:
        street = build_street(inst)
        if street is None:
            return False
        try:
            return decide_it(street, params).verdict.status == "refuted"
        except UndecidedError:
            return False
    return refutes


def evaluate_index(task: Task, index: int, /) -> dict[str, Any]:
    """The result of one candidate (a JSON-able dict; keys in ``docs/search.md``), without the
    per-candidate budget (:func:`evaluate_batch` applies it)."""
    return _evaluate_into(task, index, {"index": index, "evaluations": 0})


def _evaluate_into(task: Task, index: int, out: dict[str, Any]) -> dict[str, Any]:
    cand = draw_candidate(task.claim, task.seed, index)
    if cand is None:
        out.update(status="undecided", origin="none", detail="no street drawn")
        return out
    out["origin"] = cand.origin
    street = build_street(cand.instance)
    assert street is not None  # draw_candidate returns streets only
    decide_it = decider(task.claim)
    try:
        d = decide_it(street, cand.params)
        out["evaluations"] = 1
        # the corridor families climb a third as long: their walks are long (many metric
        # steps) and their ratios stay near 1; the funnel family and the parametric ones
        # (several funnels in a row) are where the margins grow
        full = cand.origin == "spike-funnel" or cand.origin in FAMILIES
        steps = task.climb_steps if full else task.climb_steps // 3
        if task.claim in OBJECTIVES and steps > 0 and promising(
                margin(task.claim, d, cand.params)):
            cand, d, n = climb(task.claim, cand, d, rng_for(task.seed, index, "climb"),
                               steps=steps)
            out["evaluations"] += n
    except UndecidedError as exc:
        out.update(status="undecided", detail=f"undecided: {exc}")
        return out
    out.update(status=d.verdict.status, detail=d.verdict.detail, figures=dict(d.verdict.figures))
    m = margin(task.claim, d, cand.params)
    if m is not None:
        # how close the best candidate of this index came (docs/search.md, "Objectives"):
        # certified decimal text, for the summary only; decisions use the exact value
        out["margin"] = [m[0], to_decimal(m[1], 9)]
    if d.verdict.status != "refuted":
        return out
    _disarm_budget()  # a refutation is kept, however long minimising it takes
    inst, params, n = minimise(cand.instance, cand.params, _refutes(task.claim),
                               budget=task.minimise_budget)
    out["evaluations"] += n
    street = build_street(inst)
    assert street is not None  # minimise keeps only refuting streets
    d = decide_it(street, params)
    assert d.verdict.status == "refuted"
    out.update(detail=d.verdict.detail, figures=dict(d.verdict.figures))
    out["counterexample"] = {
        "key": canonical_key(task.claim, inst, params),
        "instance": instance_to_json(inst),
        "params": params_to_json(params),
        "verdict": _verdict_json(d),
        "certificate": certificate_dict(street, task.claim, params, d),
        "found": {"instance": instance_to_json(cand.instance),
                  "params": params_to_json(cand.params)},
    }
    return out


def evaluate_batch(task: Task, /) -> list[dict[str, Any]]:
    """Results of every index of ``task``, in index order.  An unexpected exception in one
    candidate is that candidate's ``undecided`` result (``"error"`` set): a search reports bugs
    it runs into instead of dying on them.  With ``task.candidate_budget`` each candidate runs
    under the budget (module docstring): one that runs past it is :func:`budget_result`."""
    out = []
    for i in task.indices:
        partial: dict[str, Any] = {"index": i, "evaluations": 0}
        try:
            if task.candidate_budget is None:
                out.append(_evaluate_into(task, i, partial))
            else:
                try:
                    with _Watchdog(task.candidate_budget):
                        r = _evaluate_into(task, i, partial)
                except CandidateBudgetExceeded:
                    r = budget_result(task, i, partial.get("origin"))
                out.append(r)
        except Exception as exc:  # a bug found by the search is a finding, kept and reported
            out.append({"index": i, "status": "undecided", "origin": "error",
                        "evaluations": 0,
                        "detail": f"internal error: {type(exc).__name__}: {exc}",
                        "error": True})
    return out
