"""The subdivision: evaluate a box, split, fork or integrate a transition (docs/expect.md).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import flint

from ..errors import UndecidedError
from ..numbers.algebraic.pieces import PieceContext, SideUndecided, taylor
from ..numbers.algebraic.real import ForkNeeded, SplitNeeded, is_real, param, parameters
from ..numbers.algebraic.sides import exact_root
from ..numbers.rational import Q
from ..policies.strategy import LostTarget
from ..streets.street import Street
from .boxes import EARLY_TRANSITION_WIDTHS, Box, Cut, Piece
from .enclosures import PREC, ball_lower, ball_upper, to_arb
from .integration import exact_ball, integrate, ratio_range, rational_if_exact
from .walk import Inconsistent, NeedFunnel, Run, walk_box

# -- the subdivision ---------------------------------------------------------------------------


def evaluate_box(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]
                 ) -> Piece | list[Any]:
    """The piece of ``box``, or what to evaluate instead: boxes (a split, the next funnel, the
    two sides of a transition) and pieces.  ``cfg["range_split"]``: the budget of sub-boxes
    on which a sign may be proved constant before the box is split (docs/expect.md section
    11; 0 or absent: the reference, every such sign splits the box)."""
    from ..numbers.algebraic.piece_sign import range_splitting

    with range_splitting(cfg.get("range_split", 0)):
        return _evaluate_box(street, box, cfg, stats)


def _evaluate_box(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]
                  ) -> Piece | list[Any]:
    stats["walks"] += 1
    try:
        with PieceContext(fork=False) as ctx:
            try:
                run = walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"],
                               cfg["max_moves"], arrival=cfg.get("arrival", "rules"))
            finally:
                # counted for every walk, also one that splits or asks for the next funnel
                if ctx.stats["range_split"]:
                    stats["range_split"] = stats.get("range_split", 0) + ctx.stats[
                        "range_split"]
        stats["zero_proofs"] += ctx.stats["zero"]
        stats["monotone"] += ctx.stats["monotone"]
        stats["side_rule"] += ctx.stats["side"]
    except (SideUndecided, Inconsistent) as exc:
        if _side_forkable(box, cfg):
            return _forked(street, box, cfg, stats)
        return unbounded_piece(box, f"one-sided walk: {exc}")
    except NeedFunnel as exc:
        if box.depth + len(box.pinned) >= cfg["max_funnels"]:
            return [unbounded_piece(box, f"more than {cfg['max_funnels']} funnels")]
        if cfg.get("renewal") and box.depth > 0 and exc.entry is not None:
            # the renewal (docs/expect.md section 10): the next funnel's entry state is free of
            # the box's parameters, so the rest of the walk is integrated once for that state
            entry = exc.entry
            if entry.key is None or entry.odd:
                stats["renewal_declined"] = stats.get("renewal_declined", 0) + 1
            else:
                from .renewal import renewal_piece

                got = renewal_piece(street, box, entry, cfg, stats, evaluate_box, _integrated,
                                    unbounded_piece)
                if got is not None:
                    return got
        n = 1 << cfg["initial"]
        return [box.extend(coin, 1 + Q(i, n), 1 + Q(i + 1, n))
                for coin in (0, 1) for i in range(n)]
    except SplitNeeded as exc:
        stats["splits"] += 1
        names = {m._q.name for m in exc.params}
        among = tuple(k for k, name in enumerate(_box_params(box)) if name in names) or None
        k = box.widest(among)
        if box.cut is not None and (k == box.cut.k or box.hi[k] - box.lo[k] <= cfg["fork_width"]):
            if _side_forkable(box, cfg):
                return _forked(street, box, cfg, stats)
            return unbounded_piece(box, f"a sign of a one-sided box stays undecided: {exc}")
        width = box.hi[k] - box.lo[k]
        if width <= cfg["fork_width"]:
            sides = _transition(street, box, cfg, stats)
            if sides is not None:
                return sides
            if width > cfg["fork_width"] * _DEEP_SPLIT and _constant_candidate(exc.expr):
                # the sign looks constant (equal exact signs at both ends and the centre) but
                # balls overestimate it (a large value with a larger slope near a pole just
                # outside the box): halving decides it by the mean value form, a fork would not
                stats["deep_splits"] = stats.get("deep_splits", 0) + 1
                return list(box.halves(k))
            return _forked(street, box, cfg, stats)
        if exc.transition and box.cut is None and width in EARLY_TRANSITION_WIDTHS:
            # a proved single root: the one-sided walks may already succeed on this wider box
            # (saving the bisection down to fork_width); if not, the box is halved as usual
            sides = _transition(street, box, cfg, stats)
            if sides is not None:
                return sides
        return list(box.halves(k))
    except Exception as exc:
        if box.cut is None:
            raise
        # a one-sided walk's signs are all proved, so the exact walk of a draw of the side
        # runs the same computation; an internal error here is reported, never absorbed
        return unbounded_piece(box, f"one-sided walk raised {type(exc).__name__}: {exc}")
    if run.outcome != "reached":
        return unbounded_piece(box, run.detail)
    if box.depth == 0:
        r = rational_if_exact(run.ratio)
        if not is_real(r):
            return Piece(box, "exact", r, r, r, r, exact=r)
        ball = exact_ball(r)
        return Piece(box, "exact", ball_lower(ball), ball_upper(ball), ball_lower(ball),
                     ball_upper(ball), exact=r)
    got = _integrated(run, box)
    if got is not None:
        return got
    if box.cut is not None:
        return unbounded_piece(box, "a one-sided box's integral is not finite")
    return _forked(street, box, cfg, stats) if box.width() <= cfg["fork_width"] else list(
        box.halves(box.widest()))


def _integrated(run: Run, box: Box) -> Piece | None:
    """The piece of a decided box of depth >= 1 whose walk gave ``run.ratio``: its Taylor
    integral (a side of a transition in the innermost factor: :func:`_integrate_side`);
    ``None`` when the integral's ball is not finite (not for a side, whose failure is an
    unbounded piece)."""
    if box.cut is not None and box.cut.k == box.depth - 1:
        return _integrate_side(run, box)
    ball, curve = integrate(run.ratio, box, run.params)
    rng = ratio_range(run.ratio, run.params)
    if not ball.is_finite():
        return None
    return Piece(box, "taylor", ball_lower(ball), ball_upper(ball),
                 ball_lower(rng) if rng.is_finite() else None,
                 ball_upper(rng) if rng.is_finite() else None, curve=curve)


#: Boxes are halved below ``fork_width`` down to ``fork_width * _DEEP_SPLIT`` when the undecided
#: sign looks constant (:func:`_constant_candidate`).
_DEEP_SPLIT = Q(1, 1 << 12)


def _constant_candidate(g: Any) -> bool:
    """Whether ``g``, a function of one parameter, has the same non-zero exact sign at both ends
    and the centre of its interval: a heuristic for *where to split* only (every sign used is
    still proved on the smaller boxes)."""
    from ..numbers.algebraic.sides import exact_sign_at

    ps = parameters(g)
    if len(ps) != 1:
        return False
    info = ps[0]._q
    signs = {exact_sign_at(g, ps[0], v) for v in (info.lo, (info.lo + info.hi) / 2, info.hi)}
    return len(signs) == 1 and signs != {0} and signs != {None}


def _integrate_side(run: Run, box: Box) -> Piece:
    """One side of a transition in the innermost factor: the Taylor integral over the side's
    rational part (``[lo, alpha]`` or ``[beta, hi]``) plus the sliver between it and ``m*``,
    whose contribution lies in ``[0, P(alpha <= m <= beta) * sup R]``, ``R`` bounded by its ball
    over the side and the sliver (docs/expect.md section 5)."""
    c = box.cut
    assert c is not None
    a, b = box.lo[-1], box.hi[-1]
    z0, z1 = c.zone(a, b)
    m = run.params[-1]
    plain = Box(box.coins, box.lo[:-1] + (z0,), box.hi[:-1] + (z1,))
    with flint.ctx.workprec(PREC):
        if z1 > z0:
            ball, curve = integrate(run.ratio, plain, run.params)
        else:
            ball, curve = flint.arb(0), (0.0, [])
        j0, j1 = (a, c.beta) if c.s < 0 else (c.alpha, b)
        rng = (taylor(run.ratio, m, (j0, j1), 1, prec=PREC).coeffs()[0]
               if is_real(run.ratio) else to_arb(run.ratio))
        sliver = Box(box.coins, box.lo[:-1] + (c.alpha,), box.hi[:-1] + (c.beta,)).probability()
        if not (ball.is_finite() and rng.is_finite() and sliver.is_finite()):
            return unbounded_piece(box, "a one-sided box's integral or ratio ball is not finite")
        lo = ball_lower(ball)
        hi = ball_upper(ball) + ball_upper(to_arb(ball_upper(rng)) * to_arb(ball_upper(sliver)))
    return Piece(box, "transition", lo, hi, ball_lower(rng), ball_upper(rng), curve=curve,
                 detail=f"side {c.s:+d} of the root of {c.pivot}")


def _isolate(g: Any, p: Any, a: Any, b: Any, bits: int = 200) -> tuple[Any, Any]:
    """Rationals ``alpha <= m* <= beta`` around the only root ``m*`` of ``g`` in ``[a, b]``
    (``g`` proved strictly monotone there with opposite end signs), ``beta - alpha <= 2^-bits``
    when the iteration converges.  Interval Newton: for the root ``r`` and any ``c``,
    ``g(c) = g'(xi)(c - r)``, so ``r in c - g(c)/g'([lo, hi])``; intersected with the current
    interval it stays an enclosure; a step that does not halve the width bisects instead
    (on the exact sign at the midpoint)."""
    from ..numbers.algebraic.sides import exact_sign_at, slope_over

    lo, hi = Q(a), Q(b)
    s_lo = exact_sign_at(g, p, lo)
    prec = bits + 64
    for _ in range(60):
        if hi - lo <= Q(1, 1 << bits):
            break
        width = hi - lo
        c = (lo + hi) / 2
        with flint.ctx.workprec(prec):
            d = slope_over(g, p, lo, hi, prec)
            gc = taylor(g, p, c, 1, prec=prec).coeffs()
            gc = gc[0] if gc else flint.arb(0)
            if d is not None and (d > 0 or d < 0) and gc.is_finite():
                step = to_arb(c) - gc / d
                if step.is_finite():
                    n_lo, n_hi = max(lo, ball_lower(step)), min(hi, ball_upper(step))
                    if n_lo <= n_hi and n_hi - n_lo <= width / 2:
                        lo, hi = n_lo, n_hi
                        continue
        sc = exact_sign_at(g, p, c)
        if sc is None:
            break
        if sc == 0:
            return c, c
        lo, hi = (c, hi) if sc == s_lo else (lo, c)
    return lo, hi


def _transition(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]
                ) -> list[Any] | None:
    """The two one-sided boxes of a transition box, or ``None`` (then the box is forked).

    The first undecided sign of the box's walk (the *pivot* ``g``) must be a function of one
    factor ``m_k`` that the monotone rule proves strictly monotone over ``[lo_k, hi_k]`` with
    opposite exact signs at the ends: ``g`` has exactly one root ``m*`` there, and every draw
    with ``m_k != m*`` (almost every draw) lies on one side.  Each side's walk takes the
    pivot's sign and decides the later signs of ``m_k`` alone by the side rule
    (:func:`~exactstreet.numbers.algebraic.piece_sign.decide_side`); both must succeed, else
    ``None``."""
    from ..numbers.algebraic.radical import rational_numerator, rational_sign
    from ..numbers.algebraic.sides import exact_sign_at, monotone_sign

    if box.cut is not None or box.depth == 0:
        return None
    stats["walks"] += 1
    try:
        with PieceContext(fork=True):
            walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"], cfg["max_moves"],
                     arrival=cfg.get("arrival", "rules"))
        return None
    except ForkNeeded as exc:
        g = exc.expr
    except Exception:  # noqa: BLE001 - no pivot: the fork handles (or reports) the box
        return None
    ps = parameters(g)
    if len(ps) != 1:
        return None
    # the root is that of g itself (strictly monotone) or of its cleared numerator N (g = N/D,
    # D != 0 on the box: the rational rule of algebraic)
    if monotone_sign(g) == (None,):
        root_of = g
    elif rational_sign(g) == (None,):
        nd = rational_numerator(g)
        assert nd is not None
        root_of = nd[0]
    else:
        return None
    names = _box_params(box)
    k = names.index(ps[0]._q.name)
    a, b = box.lo[k], box.hi[k]
    alpha, beta = _isolate(root_of, ps[0], a, b)
    mu = exact_root(root_of, ps[0], a, b)
    # the pivot's sign on each side, exactly at a rational point of it: -1 on the left for an
    # increasing pivot, +1 for a decreasing one (g = N/D changes sign only at N's root inside)
    left = exact_sign_at(g, ps[0], (a + alpha) / 2)
    right = exact_sign_at(g, ps[0], (beta + b) / 2)
    if left is None or right is None or left * right != -1:
        return None
    out: list[Any] = []
    for s in (-1, 1):
        side = replace(box, cut=Cut(k, s, alpha, beta, mu, g.summary(60),
                                    left if s < 0 else right))
        try:
            got = evaluate_box(street, side, cfg, stats)
        except Exception:  # noqa: BLE001 - a side that fails is not used: the box is forked
            return None
        items = [got] if isinstance(got, Piece) else got
        if any(isinstance(i, Piece) and i.hi is None for i in items):
            return None
        out.extend(items)
    stats["transitions"] += 1
    return out


def _box_params(box: Box) -> list[Any]:
    # parameters are fresh per run; SplitNeeded names them by name m1, m2, ...
    return [f"m{k + 1}" for k in range(box.depth)]


def unbounded_piece(box: Box, why: str) -> Piece:
    with flint.ctx.workprec(PREC):
        lo = ball_lower(box.probability())  # R >= 1: the walk is a path from s to t
    return Piece(box, "undecided", max(lo, Q(0)), None, detail=why)


def _side_forkable(box: Box, cfg: dict[str, Any]) -> bool:
    """Whether a one-sided box whose walk failed is forked on the signs its side rule cannot
    prove (a *forked side*): only at ``fork_width`` in the cut factor, where halving has
    stopped; a wider side is given up so that its transition box is halved instead."""
    c = box.cut
    return c is not None and box.hi[c.k] - box.lo[c.k] <= cfg["fork_width"]


def _forked(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]) -> Piece:
    """Bound the box over every sign outcome of its undecided predicates (docs/expect.md,
    "forks"): each branch is one walk with the parameters over the whole box; the branches a
    draw of the box can take are among them, so the ratio lies in the hull of their balls.

    A one-sided box (``box.cut``) is a *forked side*: the pivot keeps its side's sign and every
    sign the side rule proves stays proved; only the others fork, and the ratio balls are taken
    over the side with its sliver (the nodes of the branch are defined there, not beyond m*)."""
    stack: list[tuple[tuple[int, ...], tuple[tuple[int, Any], ...]]] = [((), ())]
    lo_r: Any = None
    hi_r: Any = None
    runs = 0
    while stack:
        choices, extra = stack.pop()
        runs += 1
        stats["walks"] += 1
        if runs > cfg["max_fork_runs"]:
            return unbounded_piece(box, f"more than {cfg['max_fork_runs']} fork branches")
        try:
            with PieceContext(fork=True, choices=choices, side_fork=box.cut is not None):
                run = walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"],
                               cfg["max_moves"], extra, arrival=cfg.get("arrival", "rules"))
        except ForkNeeded as exc:
            stack.extend((choices + (o,), extra) for o in exc.outcomes)
            continue
        except NeedFunnel:
            if box.depth + len(box.pinned) + len(extra) >= cfg["max_funnels"]:
                return unbounded_piece(box, f"more than {cfg['max_funnels']} funnels")
            # a later funnel inside a fork: its factor ranges over all of [1, 2), either coin
            stack.extend((choices, extra + ((coin, param(f"m{box.depth + len(extra) + 1}",
                                                          1, 2)),)) for coin in (0, 1))
            continue
        except (UndecidedError, LostTarget):
            raise
        except Exception:  # noqa: BLE001 - see below
            # the branch's signs are inconsistent (no draw follows it): a draw whose true signs
            # are the branch's choices runs the very same computation as the exact walk, which
            # raises no internal error (docs/expect.md, "forks": the premise is stated there)
            stats["inconsistent"] += 1
            continue
        if run.outcome != "reached":
            return unbounded_piece(box, run.detail)
        rng = ratio_range(run.ratio, run.params, box.cut)
        if not rng.is_finite():
            return unbounded_piece(box, "a fork branch's ratio ball is not finite")
        lo_r = rng if lo_r is None else lo_r.union(rng)
        hi_r = lo_r
    if lo_r is None:
        return unbounded_piece(box, "every fork branch was inconsistent (the premise of the forks "
                               "fails: see docs/expect.md)")
    with flint.ctx.workprec(PREC):
        prob = box.probability()
        lo = ball_lower(to_arb(ball_lower(lo_r)) * prob)
        hi = ball_upper(to_arb(ball_upper(hi_r)) * prob)
    return Piece(box, "forked", lo, hi, ball_lower(lo_r), ball_upper(hi_r), runs=runs)
