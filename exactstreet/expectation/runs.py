"""Long runs: the journal, the time limit, parallel boxes (docs/expect.md section 9), and
:func:`expected_ratio`, the entry point.
"""

from __future__ import annotations

import heapq
import time
from fractions import Fraction
from typing import Any

import flint

from ..errors import InputError
from ..files import strict_json_loads
from ..geometry.shortest_path import shortest_path, shortest_path_length
from ..numbers.algebraic.piece_sign import RANGE_SPLIT_BUDGET, clear_zero_cache
from ..numbers.rational import Q
from ..streets.street import Street, decide_street
from .boxes import INITIAL_LEVEL, Box, Expectation, Piece, refinable
from .enclosures import (
    DEFAULT_TOL,
    FORK_WIDTH,
    ball_upper,
    decimal_up,
    json_field,
    q_text,
    real_to_json,
)
from .subdivision import evaluate_box, unbounded_piece

__all__ = [
    "expected_ratio",
]

# -- long runs: the journal, the time limit, parallel boxes (docs/expect.md section 9) ---------

#: ``"format"`` of a checkpoint file and its version.
_JOURNAL_FORMAT = "exactstreet-expect-checkpoint"
_JOURNAL_VERSION = 1
#: What a checkpoint must match to be resumed: the street and every option that changes a
#: box's result (``tol`` and ``max_pieces`` only say when to stop refining: not included).
_IDENTITY = ("street", "reading", "unit", "initial", "fork_width", "max_fork_runs",
             "max_funnels", "max_moves", "arrival")
#: A checkpoint is rewritten after this many seconds or box evaluations, whichever comes first.
_CHECKPOINT_SECONDS = 10.0
_CHECKPOINT_BOXES = 25
_STATS = ("walks", "splits", "zero_proofs", "refinements", "inconsistent", "monotone",
          "side_rule", "transitions")


def _street_hash(street: Street) -> str:
    """SHA-256 of the street's exact JSON (internal counter-clockwise vertices, ``s``, ``t``):
    the walks depend on exactly these."""
    import hashlib
    import json

    text = json.dumps({"vertices": [[q_text(x), q_text(y)] for x, y in street.polygon.vertices],
                       "s": street.s, "t": street.t}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _box_to_journal(box: Box) -> dict[str, Any]:
    """:meth:`Box.to_json` plus, for a cut with an exact root, ``cut.mu`` (exact form)."""
    out = box.to_json()
    if box.cut is not None and box.cut.mu is not None:
        out["cut"]["mu"] = real_to_json(box.cut.mu)
    return out


def _piece_to_journal(p: Piece) -> dict[str, Any]:
    """A piece as :meth:`Piece.from_json` reads it (exact rationals as strings; the curve's
    floats are for drawing only)."""
    def q(v: Any) -> str | None:
        return None if v is None else q_text(v)

    return {"box": _box_to_journal(p.box), "kind": p.kind, "lo": q_text(p.lo), "hi": q(p.hi),
            "ratio_lo": q(p.ratio_lo), "ratio_hi": q(p.ratio_hi), "runs": int(p.runs),
            "detail": p.detail,
            "curve": None if p.curve is None else [float(p.curve[0]),
                                                  [float(c) for c in p.curve[1]]],
            "exact": None if p.exact is None else real_to_json(p.exact)}


def _item_to_journal(item: Any) -> dict[str, Any]:
    return {"piece": _piece_to_journal(item)} if isinstance(item, Piece) else {
        "box": _box_to_journal(item)}


def _item_from_journal(obj: Any, where: str) -> Any:
    if isinstance(obj, dict) and "piece" in obj:
        return Piece.from_json(obj["piece"], where=where)
    return Box.from_json(json_field(obj, "box", where), where=where)


def _box_key(box: Box) -> str:
    import json

    return json.dumps(_box_to_journal(box), sort_keys=True, separators=(",", ":"))


def _new_stats() -> dict[str, int]:
    return dict.fromkeys(_STATS, 0)


class _Interrupts:
    """Ctrl-C (SIGINT) raises ``KeyboardInterrupt`` at once inside a box evaluation (nothing of
    the loop's state has changed yet) and is deferred to the next safe point otherwise, so the
    state a checkpoint is written from is always consistent.  Installed on the main thread only
    (signals reach no other)."""

    def __init__(self) -> None:
        self.evaluating = False
        self.pending = False
        self._old: Any = None

    def __enter__(self) -> _Interrupts:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.evaluating:
            raise KeyboardInterrupt
        self.pending = True

    def check(self) -> None:
        if self.pending:
            self.pending = False
            raise KeyboardInterrupt

    def __exit__(self, *exc: Any) -> None:
        import signal

        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)


#: A worker process's street and configuration (set by :func:`_worker_init`).
_WORKER: dict[str, Any] = {}


def _worker_init(street: Street, cfg: dict[str, Any]) -> None:
    """Set up a worker of the box pool: Ctrl-C is the parent's to handle (it ends its workers
    by their process ids), the shortest path is recomputed here (an exact constant is not sent
    across the process boundary)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    _WORKER.update(street=street, cfg={**cfg, "sp": sp})


def _worker_evaluate(box_json: dict[str, Any]) -> tuple[Any, dict[str, int]]:
    """:func:`evaluate_box` of one box in a worker; what crosses back is the journal's JSON form
    (exact rationals as strings, exact constants as expression DAGs) and the counters."""
    stats = _new_stats()
    out = evaluate_box(_WORKER["street"], Box.from_json(box_json), _WORKER["cfg"], stats)
    if isinstance(out, Piece):
        return ("piece", _piece_to_journal(out)), stats
    return ("list", [_item_to_journal(i) for i in out]), stats


class _Boxes:
    """Evaluates boxes for the loop of :func:`expected_ratio`: the box on top of the stack, here
    (``jobs == 1``); or, with a process pool of ``jobs`` workers, every box of the stack as a
    worker is free (top first), and, when workers are left over, the halves of the widest
    refinable pieces ahead of need (speculation).  A result replaces its box *in place* on the
    stack, and pieces leave the stack from the top only, so the pieces come out in the order of
    ``jobs = 1`` whatever the order the workers finish in; a speculative result is used when
    the loop creates the same box, else dropped (its walks counted as ``speculative_walks``)."""

    def __init__(self, street: Street, cfg: dict[str, Any], stats: dict[str, int],
                 jobs: int) -> None:
        self.street, self.cfg, self.stats, self.jobs = street, cfg, stats, jobs
        self.pool: Any = None
        #: boxes of the stack being evaluated: id(box) -> (box, future)
        self.mine: dict[int, tuple[Box, Any]] = {}
        #: speculative evaluations: box key -> future
        self.ahead: dict[str, Any] = {}

    def _submit(self, box: Box) -> Any:
        if self.pool is None:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
            cfg = {k: v for k, v in self.cfg.items() if k != "sp"}
            self.pool = ProcessPoolExecutor(self.jobs, mp_context=ctx, initializer=_worker_init,
                                            initargs=(self.street, cfg))
        return self.pool.submit(_worker_evaluate, _box_to_journal(box))

    def next(self, todo: list[Any], spare: Any) -> list[tuple[Box, Any]]:
        """At least one ``(box, result)`` for boxes of ``todo`` (``evaluate_box``'s result: a piece
        or a list of boxes and pieces); ``spare(n)``: boxes worth starting ahead of need."""
        if self.jobs == 1:
            return [(todo[-1], evaluate_box(self.street, todo[-1], self.cfg, self.stats))]
        from concurrent.futures import FIRST_COMPLETED, wait

        running = sum(1 for f in [*(f for _, f in self.mine.values()), *self.ahead.values()]
                      if not f.done())
        for b in reversed(todo):
            if not isinstance(b, Box) or id(b) in self.mine:
                continue
            fut = self.ahead.pop(_box_key(b), None)
            if fut is None:
                if running >= self.jobs and self.mine:
                    break
                fut = self._submit(b)
                running += 1
            self.mine[id(b)] = (b, fut)
        if running < self.jobs:
            for b in spare(self.jobs - running):
                k = _box_key(b)
                if k not in self.ahead and running < self.jobs:
                    self.ahead[k] = self._submit(b)
                    running += 1
        wait([f for _, f in self.mine.values()], return_when=FIRST_COMPLETED)
        out = []
        for k, (b, f) in list(self.mine.items()):
            if f.done():
                del self.mine[k]
                out.append((b, self._result(f)))
        return out

    def _result(self, fut: Any) -> Piece | list[Any]:
        (tag, got), counts = fut.result()
        for name, v in counts.items():
            self.stats[name] = self.stats.get(name, 0) + v
        where = "a worker's result"
        if tag == "piece":
            return Piece.from_json(got, where=where)
        return [_item_from_journal(i, where) for i in got]

    def close(self) -> None:
        """Drop the results not used (counting their walks) and end the workers: by their
        process ids when some are still busy (an interrupted or finished run exits at once)."""
        pool, self.pool = self.pool, None
        if pool is None:
            return
        futs = [*(f for _, f in self.mine.values()), *self.ahead.values()]
        self.mine.clear()
        self.ahead.clear()
        for fut in futs:
            if fut.done() and not fut.cancelled() and fut.exception() is None:
                self.stats["speculative_walks"] = (self.stats.get("speculative_walks", 0)
                                                   + fut.result()[1]["walks"])
        busy = any(not f.done() for f in futs)
        procs = list((getattr(pool, "_processes", None) or {}).values()) if busy else []
        pool.shutdown(wait=not busy, cancel_futures=True)
        for proc in procs:
            if proc.is_alive():
                proc.terminate()
        for proc in procs:
            proc.join(5)


class _Subdivision:
    """The state of the loop of :func:`expected_ratio`, which is what a checkpoint holds: the
    finished pieces (``alive``, in creation order), the stack of items still to evaluate
    (``todo``: boxes and pieces of the current expansion: the initial sweep, or the halves of
    the piece being refined, ``parent``), and the heap of refinable pieces by width."""

    def __init__(self) -> None:
        self.pieces: list[Piece] = []
        self.alive: set[int] = set()
        self.heap: list[tuple[Any, int]] = []
        self.todo: list[Any] = [Box()]
        self.phase = "sweep"
        self.parent: int | None = None
        self.first_child = 0

    def add(self, p: Piece) -> None:
        self.pieces.append(p)
        i = len(self.pieces) - 1
        self.alive.add(i)
        if p.hi is not None and p.width > 0 and refinable(p):
            heapq.heappush(self.heap, (-p.width, i))

    def spare(self, limit: int) -> list[Box]:
        """The halves of the next pieces the refinement would halve (for the pool to start)."""
        out: list[Box] = []
        for _, i in heapq.nsmallest(limit, self.heap):
            b = self.pieces[i].box
            out.extend(b.halves(b.widest()))
        return out[:limit]

    def alive_pieces(self) -> list[Piece]:
        return [self.pieces[k] for k in sorted(self.alive)]

    def to_json(self, identity: dict[str, Any], stats: dict[str, int]) -> dict[str, Any]:
        order = sorted(self.alive)
        refining = None
        if self.parent is not None:
            refining = {"piece": _piece_to_journal(self.pieces[self.parent]),
                        "at": sum(1 for k in order if k < self.parent),
                        "children": sum(1 for k in order if k >= self.first_child)}
        return {"format": _JOURNAL_FORMAT, "version": _JOURNAL_VERSION, "identity": identity,
                "phase": self.phase, "stats": stats,
                "pieces": [_piece_to_journal(self.pieces[k]) for k in order],
                "refining": refining,
                "pending": [_item_to_journal(i) for i in self.todo]}

    @classmethod
    def from_json(cls, obj: Any, where: str) -> _Subdivision:
        sub = cls()
        phase = json_field(obj, "phase", where, str)
        if phase not in ("sweep", "refine"):
            raise InputError(f"{where}: unknown phase {phase!r}", field="phase")
        sub.phase = phase
        pieces = [Piece.from_json(p, where=f"{where}: pieces[{i}]")
                  for i, p in enumerate(json_field(obj, "pieces", where, list))]
        sub.todo = [_item_from_journal(it, f"{where}: pending[{i}]")
                    for i, it in enumerate(json_field(obj, "pending", where, list))]
        ref = json_field(obj, "refining", where)
        at = children = None
        if ref is not None:
            at = json_field(ref, "at", f"{where}: refining", int)
            children = json_field(ref, "children", f"{where}: refining", int)
            if not (0 <= at <= len(pieces) and 0 <= children <= len(pieces) - at):
                raise InputError(f"{where}: refining.at/children out of range", field="refining")
        for i, p in enumerate(pieces):
            if i == at:
                sub.pieces.append(Piece.from_json(json_field(ref, "piece", f"{where}: refining"),
                                                  where=f"{where}: refining"))
                sub.parent = i
            sub.add(p)
        if at is not None and at == len(pieces):
            sub.pieces.append(Piece.from_json(json_field(ref, "piece", f"{where}: refining"),
                                              where=f"{where}: refining"))
            sub.parent = at
        if children is not None:
            sub.first_child = len(sub.pieces) - children
        return sub


def _read_journal(path: Any, identity: dict[str, Any]) -> tuple[_Subdivision, dict[str, int]]:
    """The state and counters of the checkpoint at ``path`` (InputError naming the key for a
    corrupt file, naming the option for one of another street or other options)."""
    where = str(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{where}: cannot read the checkpoint ({exc})", field="checkpoint") \
            from None
    try:
        obj = strict_json_loads(text)  # a repeated key would silently keep its last value
    except ValueError as exc:
        raise InputError(f"{where}: not a JSON checkpoint ({exc})", field="checkpoint") \
            from None
    if json_field(obj, "format", where) != _JOURNAL_FORMAT:
        raise InputError(f"{where}: not an exactstreet expect checkpoint", field="format")
    if json_field(obj, "version", where) != _JOURNAL_VERSION:
        raise InputError(f"{where}: checkpoint version {obj['version']!r}, expected "
                         f"{_JOURNAL_VERSION}", field="version")
    theirs = json_field(obj, "identity", where, dict)
    for key in _IDENTITY:
        got = json_field(theirs, key, f"{where}: identity")
        if got != identity[key]:
            what = "the street (its exact JSON's SHA-256)" if key == "street" else key
            raise InputError(f"{where}: the checkpoint is of another run: {what} is {got!r} "
                             f"there, {identity[key]!r} here; resume with the same street and "
                             f"options, or use another checkpoint file", field=key)
    stats = json_field(obj, "stats", where, dict)
    if not all(isinstance(v, int) for v in stats.values()):
        raise InputError(f"{where}: 'stats' must hold integers", field="stats")
    return _Subdivision.from_json(obj, where), stats


def expected_ratio(street: Street, /, *, reading: str = "oracle", unit: Any = 1,
                   tol: Any = None, max_pieces: int = 4000, max_funnels: int = 3,
                   initial: int = INITIAL_LEVEL, fork_width: Any = None,
                   max_fork_runs: int = 128, max_moves: int = 200,
                   stop: Any = None, checkpoint: Any = None, deadline_seconds: Any = None,
                   jobs: int = 1, progress: Any = None, arrival: str = "rules",
                   renewal: bool = True, range_split: bool = True) -> Expectation:
    """The proved enclosure of ``E[R]``, ``R = path length / shortest path``, for the randomized
    strategy with ``reading`` on ``street`` (step unit ``unit``; ``arrival``: the strategy's rule
    at a reached gap vertex, docs/policies.md "Arrival").

    Boxes are refined, widest contribution first, until the enclosure is at most ``tol`` wide,
    ``max_pieces`` boxes are reached, or ``stop(lo, hi)`` (if given) returns true.  Time: one
    exact walk per box and fork branch (see the module docstring).

    Long runs (docs/expect.md section 9):

    * ``checkpoint``: a file path.  If the file exists the run resumes from it (its finished
      pieces are reused without walking again, its pending boxes evaluated); the state is
      rewritten atomically (temporary file and rename: never half-written) every few seconds
      or boxes, at the end, and when the run is interrupted: then ``KeyboardInterrupt`` is
      re-raised with a message naming the file.  A file of another street or other options
      (``reading``, ``unit``, ``initial``, ``fork_width``, ``max_fork_runs``, ``max_funnels``,
      ``max_moves``; not ``tol``, ``max_pieces``) or a corrupt one is an
      :class:`~exactstreet.errors.InputError` naming the field or key.
    * ``deadline_seconds``: when the time is up no further box is evaluated; each box not yet
      evaluated is reported as an unbounded piece (``kind == "undecided"``, ``lo`` its
      probability since ``R >= 1``, detail ``"not evaluated: time limit"``), or, in the
      refinement phase, the piece being refined stands for its unfinished halves; the
      enclosure stays proved.  ``stats["time_limit"]`` is then 1 and a checkpoint keeps those
      boxes *pending*, so a resume continues.
    * ``jobs``: with more than one, a process pool of ``jobs`` workers evaluates the boxes the
      loop will ask for next ahead of need (the next boxes on the stack; the halves of the
      widest refinable pieces).  The loop consumes the results in the order of ``jobs = 1``,
      so the subdivision, the pieces and the exact ends are those of ``jobs = 1`` and
      ``stats`` (summed from the workers) too, except ``speculative_walks`` (work started
      ahead and not used).  The one caveat: the identically-zero proofs kept by
      :mod:`~exactstreet.numbers.algebraic` are per process, and a proof found in one walk may save
      a later walk a grid test; a box whose decision depended on that could in principle
      split differently, never with a different proof status (the enclosure is proved in
      every case).  The same holds for a resumed run, which starts with an empty cache.
    * ``range_split``: a sign the ball and the mean value form do not show constant over a
      box is tried on up to ``RANGE_SPLIT_BUDGET`` sub-boxes (the mean value form on each)
      before the box is split (docs/expect.md section 11); ``False``: the reference.
    * ``progress(evaluated, pieces)``: called after each box evaluation (at a point where the
      state is consistent: a ``KeyboardInterrupt`` raised there is an ordinary interrupt).

    ``stats`` counts this call's work; ``stats["resumed_pieces"]`` and
    ``stats["earlier_walks"]`` what a checkpoint brought.

    Raises :class:`~exactstreet.errors.InputError` when ``street`` is not a street for its
    ``s``, ``t`` (the paper's claims are about streets only), ``tol`` is not positive,
    ``deadline_seconds`` is negative or ``jobs`` below 1.
    """
    tol = DEFAULT_TOL if tol is None else Q(tol) if not isinstance(tol, str) else Q(Fraction(tol))
    fork_width = FORK_WIDTH if fork_width is None else fork_width
    if tol <= 0:
        raise InputError(f"tol must be positive, got {tol}", field="tol")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"jobs must be an integer >= 1, got {jobs!r}", field="jobs")
    if deadline_seconds is not None and not (float(deadline_seconds) >= 0):
        raise InputError(f"deadline_seconds must be >= 0, got {deadline_seconds!r}",
                         field="deadline_seconds")
    if not decide_street(street).street:
        raise InputError("the polygon is not a street for its s, t: the expected ratio is "
                         "about streets only", field="street")
    t0 = time.perf_counter()
    deadline = None if deadline_seconds is None else t0 + float(deadline_seconds)
    clear_zero_cache()  # memory only: the proofs it keeps hold for any street
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    cfg = {"reading": reading, "unit": unit, "sp": sp, "max_moves": max_moves,
           "max_funnels": max_funnels, "initial": initial, "fork_width": Q(fork_width),
           "max_fork_runs": max_fork_runs, "arrival": arrival, "renewal": bool(renewal),
           # the renewal's sub-expectations (docs/expect.md section 10): their rests sum to at
           # most tol/4 whatever the weights (probabilities summing to 1); memo per process
           "renewal_tol": tol / 4, "renewal_max_pieces": max_pieces, "memo": {},
           "deadline": deadline,
           # signs proved constant on sub-boxes of the walk's box (docs/expect.md section 11);
           # not in the identity: like the renewal it changes the subdivision, never what a
           # piece proves, so a journal of either mode resumes in the other
           "range_split": RANGE_SPLIT_BUDGET if range_split else 0}
    stats = _new_stats()
    identity = {"street": _street_hash(street), "reading": str(reading), "unit": q_text(unit),
                "initial": int(initial), "fork_width": q_text(fork_width),
                "max_fork_runs": int(max_fork_runs), "max_funnels": int(max_funnels),
                "max_moves": int(max_moves), "arrival": str(arrival)}
    earlier = _new_stats()
    sub = _Subdivision()
    if checkpoint is not None:
        import os

        if os.path.exists(checkpoint):
            sub, earlier = _read_journal(checkpoint, identity)
            stats["resumed_pieces"] = len(sub.alive)
            stats["earlier_walks"] = int(earlier.get("walks", 0))

    def journal() -> None:
        if checkpoint is None:
            return
        import json

        from ..files import write_atomic

        total = dict(earlier)
        for k, v in stats.items():
            if k not in ("resumed_pieces", "earlier_walks"):
                total[k] = total.get(k, 0) + int(v)
        write_atomic(checkpoint, json.dumps(sub.to_json(identity, total),
                                            separators=(",", ":")) + "\n")

    def bounded_width() -> Any:
        return sum((sub.pieces[k].hi - sub.pieces[k].lo for k in sub.alive
                    if sub.pieces[k].hi is not None), Q(0))

    def ends() -> tuple[Any, Any | None]:
        lo = sum((sub.pieces[k].lo for k in sub.alive), Q(0))
        if any(sub.pieces[k].hi is None for k in sub.alive):
            return lo, None
        return lo, sum((sub.pieces[k].hi for k in sub.alive), Q(0))

    boxes = _Boxes(street, cfg, stats, jobs)
    why = ""
    stopped = None
    evaluated = 0
    last_write = (time.perf_counter(), 0)

    def run(intr: _Interrupts) -> tuple[str, str | None]:
        nonlocal evaluated, last_write
        while True:
            # the current expansion: the initial sweep, or the halves of the piece refined
            while sub.todo:
                item = sub.todo[-1]
                if isinstance(item, Piece):
                    sub.todo.pop()
                    sub.add(item)
                    continue
                if deadline is not None and time.perf_counter() >= deadline:
                    return "", "time limit"
                intr.evaluating = True
                try:
                    done = boxes.next(sub.todo, sub.spare)
                finally:
                    intr.evaluating = False
                # a box is replaced by its result (in place: the order of the pieces is that
                # of one job) only now: an interrupt inside an evaluation leaves it pending
                for box, out in done:
                    j = next(j for j in range(len(sub.todo) - 1, -1, -1) if sub.todo[j] is box)
                    sub.todo[j:j + 1] = [out] if isinstance(out, Piece) else out[::-1]
                    evaluated += 1
                    if progress is not None:
                        progress(evaluated, len(sub.alive))
                intr.check()
                now = time.perf_counter()
                if (now - last_write[0] >= _CHECKPOINT_SECONDS
                        or evaluated - last_write[1] >= _CHECKPOINT_BOXES):
                    journal()
                    last_write = (now, evaluated)
            sub.phase, sub.parent = "refine", None
            # refinement: halve the bounded piece of widest contribution until the bounded part
            # of the enclosure is narrow enough (unbounded boxes cannot be narrowed: reported)
            if bounded_width() <= tol or (stop and stop(*ends())):
                return "", None
            if not sub.heap or len(sub.alive) >= max_pieces:
                return (f"stopped at {len(sub.alive)} pieces (max_pieces {max_pieces})"
                        if sub.heap else "no piece can be refined further"), None
            if deadline is not None and time.perf_counter() >= deadline:
                return "", "time limit"
            _, i = heapq.heappop(sub.heap)
            p = sub.pieces[i]
            sub.alive.discard(i)
            sub.parent, sub.first_child = i, len(sub.pieces)
            sub.todo = list(p.box.halves(p.box.widest()))
            stats["refinements"] += 1
            intr.check()

    try:
        with _Interrupts() as intr:
            why, stopped = run(intr)
        journal()
    except KeyboardInterrupt:
        journal()
        where = ("" if checkpoint is None else
                 f"; {len(sub.alive)} pieces and "
                 f"{sum(isinstance(b, Box) for b in sub.todo)} pending boxes are in the "
                 f"checkpoint {checkpoint}")
        raise KeyboardInterrupt(f"interrupted after {evaluated} box evaluations{where}") \
            from None
    except BaseException:
        journal()  # what was found so far is kept; the error itself is the caller's
        raise
    finally:
        boxes.close()
    final = sub.alive_pieces()
    if stopped == "time limit":
        stats["time_limit"] = 1
        if sub.parent is not None and sub.todo:
            # the piece being refined stands for its unfinished halves (still proved)
            keep = {k for k in sub.alive if k < sub.first_child} | {sub.parent}
            final = [sub.pieces[k] for k in sorted(keep)]
        else:
            for item in reversed(sub.todo):
                if isinstance(item, Piece):
                    final.append(item)
                else:
                    final.append(unbounded_piece(item, "not evaluated: time limit"))
                    stats["time_limit_boxes"] = stats.get("time_limit_boxes", 0) + 1
    lo = sum((p.lo for p in final), Q(0))
    hi = None if any(p.hi is None for p in final) else sum((p.hi for p in final), Q(0))
    unbounded = [p for p in final if p.hi is None]
    if unbounded:
        mass = ball_upper(sum((p.box.probability() for p in unbounded), flint.arb(0)))
        why = (f"{len(unbounded)} box(es) of total probability <= {decimal_up(mass, 12)}"
               f" are not bounded above: {unbounded[0].detail}")
    elif hi - lo > tol and not why and not stopped:
        why = "stopped early"
    if stopped == "time limit":
        why = f"stopped at the time limit ({float(deadline_seconds):g} s)" + (
            f"; {why}" if why else "")
    exact = final[0].exact if len(final) == 1 and final[0].kind == "exact" else None
    return Expectation(street, reading, Q(unit), tol, lo, hi, exact, final, sp,
                       stats["walks"], time.perf_counter() - t0, why, stats)
