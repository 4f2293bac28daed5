"""The renewal of the expectation at a funnel's entry (docs/expect.md section 10): a box whose
walk asks for the next funnel in a state free of the box's parameters contributes the integral
of the ratio walked so far plus its probability times the expected rest of the walk from that
state, computed once per state.
"""

from __future__ import annotations

import heapq
import time
from typing import Any

import flint

from ..errors import UndecidedError
from ..numbers.algebraic.pieces import PieceContext
from ..numbers.algebraic.real import is_real
from ..numbers.rational import Q
from .boxes import Box, Piece, refinable
from .enclosures import PREC, ball_lower, ball_upper, to_arb
from .integration import exact_ball
from .walk import FunnelEntry, NeedFunnel, Run, walk_box

__all__ = ["renewal_piece", "rest_expectation", "subdivide"]


def renewal_piece(street: Any, box: Box, entry: FunnelEntry, cfg: dict[str, Any],
                  stats: dict[str, int], evaluate: Any, integrated: Any, unbounded: Any
                  ) -> Piece | None:
    """The piece of ``box`` by the renewal, or ``None`` (the caller makes the box's children,
    as without the renewal).

    Premise (checked, not assumed): ``entry.key`` is not ``None``, i.e. every part of the
    walk's state that the rest of the walk reads is free of the box's parameters, so it is one
    and the same state for every draw of the box (the parametric walk is one computation
    that every draw of the box follows, docs/expect.md section 2).  The rest of the walk
    depends only on that state and on the later funnels' draws, which are independent of the
    box's (fresh per funnel), so with ``L = L_pre + L_rest``:

        E[R ; box] = integral over the box of R_pre  +  P(box) * E[R_rest | state].

    ``E[R_rest | state]`` is the sub-expectation of one representative exact draw ``rho`` of
    the box (the centre of each factor's interval, of the side's rational part for a cut
    factor: inside the box, where the walk's signs are proved), whose walk is re-run from
    ``s`` and must reach the funnel in a state of the same key, minus ``rho``'s exact prefix
    ratio.  The subdivision's functions, passed in (it imports this module): ``evaluate(box,
    cfg, stats)`` (:func:`~exactstreet.expectation.subdivision.evaluate_box`),
    ``integrated(run, box)`` (the integral of a decided box's ratio: a piece, or ``None``
    when its ball is not finite) and ``unbounded(box, why)``."""
    rep = box.pinned + tuple((c, _inside(box, k)) for k, c in enumerate(box.coins))
    rest = rest_expectation(street, rep, entry.key, cfg, stats, cfg["renewal_tol"],
                            (evaluate, unbounded))
    if rest is None:
        return None
    r_lo, r_hi, why = rest
    pre = integrated(Run("reached", entry.prefix, entry.params), box)
    if pre is None or pre.hi is None:
        return None
    if r_hi is None:
        return unbounded(box, f"the rest of the walk after funnel {box.depth + len(box.pinned)}"
                              f": {why}")
    with flint.ctx.workprec(PREC):
        add = box.probability() * to_arb(r_lo).union(to_arb(r_hi))
        lo = pre.lo + ball_lower(add)
        hi = pre.hi + ball_upper(add)
    stats["renewals"] = stats.get("renewals", 0) + 1
    return Piece(box, "renewal", lo, hi,
                 None if pre.ratio_lo is None else pre.ratio_lo + r_lo,
                 None if pre.ratio_hi is None else pre.ratio_hi + r_hi, curve=pre.curve,
                 detail=f"prefix {pre.kind} + P * E[rest] in [{float(r_lo):.9g}, "
                        f"{float(r_hi):.9g}]")


def _inside(box: Box, k: int) -> Any:
    """A rational draw of factor ``k`` strictly inside the box (its side's rational part for
    the cut factor): the signs of the box's walk are proved there."""
    a, b = box.lo[k], box.hi[k]
    if box.cut is not None and box.cut.k == k:
        a, b = box.cut.zone(a, b)
    return (a + b) / 2


def rest_expectation(street: Any, rep: tuple[tuple[int, Any], ...], key: str | None,
                     cfg: dict[str, Any], stats: dict[str, int], tol: Any, fns: Any
                     ) -> tuple[Any, Any, str] | None:
    """``E[R_rest | state]`` enclosed as ``(lo, hi, why)`` (``hi = None``: unbounded, ``why``
    says why), the state that of ``key``; ``None`` when the representative ``rep`` does not
    reach the next funnel in that state.  Computed once per key and tolerance (``cfg["memo"]``,
    this process only; a resumed run computes it again)."""
    memo = cfg["memo"]
    got = memo.get(key)
    if got is not None and got[0] <= tol:
        stats["renewal_reused"] = stats.get("renewal_reused", 0) + 1
        return got[1]
    root = Box(pinned=rep)
    try:
        with PieceContext(fork=False):
            walk_box(street, root, cfg["reading"], cfg["unit"], cfg["sp"], cfg["max_moves"],
                     arrival=cfg.get("arrival", "rules"))
        stats["renewal_mismatch"] = stats.get("renewal_mismatch", 0) + 1
        return None
    except NeedFunnel as exc:
        if exc.entry is None or exc.entry.key != key:
            stats["renewal_mismatch"] = stats.get("renewal_mismatch", 0) + 1
            return None
        prefix = exc.entry.prefix
    except UndecidedError:
        stats["renewal_mismatch"] = stats.get("renewal_mismatch", 0) + 1
        return None
    stats["sub_expectations"] = stats.get("sub_expectations", 0) + 1
    sub_cfg = {**cfg, "renewal_tol": tol / 4}
    lo, hi, why, n = subdivide(street, root, sub_cfg, stats, tol, *fns)
    stats["renewal_pieces"] = stats.get("renewal_pieces", 0) + n
    pb = exact_ball(prefix) if is_real(prefix) else to_arb(prefix)
    out = (lo - ball_upper(pb), None if hi is None else hi - ball_lower(pb), why)
    memo[key] = (tol, out)
    return out


def subdivide(street: Any, root: Box, cfg: dict[str, Any], stats: dict[str, int], tol: Any,
              evaluate_box: Any, unbounded_piece: Any) -> tuple[Any, Any, str, int]:
    """The enclosure ``(lo, hi, why, pieces)`` of ``E[R]`` given the root box's pinned draws:
    the sweep and the refinement of :func:`~exactstreet.expectation.runs.expected_ratio`
    (widest contribution first, until the bounded width is at most ``tol``, ``cfg
    ["renewal_max_pieces"]`` pieces or ``cfg["deadline"]``), in this process, no journal."""
    deadline = cfg.get("deadline")
    pieces: list[Piece] = []
    heap: list[tuple[Any, int]] = []

    def sweep(todo: list[Any]) -> None:
        while todo:
            item = todo.pop()
            if isinstance(item, Piece):
                pieces.append(item)
                if item.hi is not None and item.width > 0 and refinable(item):
                    heapq.heappush(heap, (-item.width, len(pieces) - 1))
                continue
            if deadline is not None and time.perf_counter() >= deadline:
                todo.append(unbounded_piece(item, "not evaluated: time limit"))
                continue
            out = evaluate_box(street, item, cfg, stats)
            todo.extend([out] if isinstance(out, Piece) else out[::-1])

    sweep([root])
    alive = set(range(len(pieces)))
    why = ""
    while True:
        width = sum((pieces[k].hi - pieces[k].lo for k in alive if pieces[k].hi is not None),
                    Q(0))
        if width <= tol:
            break
        if not heap or len(alive) >= cfg["renewal_max_pieces"]:
            why = "max_pieces" if heap else "no piece can be refined further"
            break
        if deadline is not None and time.perf_counter() >= deadline:
            why = "time limit"
            break
        _, i = heapq.heappop(heap)
        alive.discard(i)
        start = len(pieces)
        b = pieces[i].box
        sweep(list(b.halves(b.widest()))[::-1])
        alive.update(range(start, len(pieces)))
    lo = sum((pieces[k].lo for k in alive), Q(0))
    unb = [pieces[k] for k in alive if pieces[k].hi is None]
    hi = None if unb else sum((pieces[k].hi for k in alive), Q(0))
    if unb:
        why = unb[0].detail
    return lo, hi, why, len(alive)
