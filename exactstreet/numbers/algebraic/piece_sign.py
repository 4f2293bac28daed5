"""The sign of a parameter-dependent value over its box (piece mode), the identically-zero
test, and the sign on one side of a transition: the rules of :mod:`.pieces`, :mod:`.sides`,
:mod:`.norm` and :mod:`.radical` in their order.
"""

from __future__ import annotations

import math

import flint

from ...errors import UndecidedError
from .norm import DEGENERATE, ROOTS, box_sign_norm, norm_zero_bound, side_sign_norm
from .pieces import (
    PieceContext,
    Side,
    SideUndecided,
    formally_zero,
    grid_of_points,
    mean_value_ball,
    normal_key,
    substitute,
    zero_count_bound,
)
from .radical import rational_sign, side_sign_radical
from .real import (
    PIECE_PRECISIONS,
    ZERO_CACHE,
    ZERO_TEST_MAX_POINTS,
    ForkNeeded,
    Real,
    SignDecision,
    SplitNeeded,
    clear_structure,
    collapse_to_zero,
    eval_ball,
    parameters,
    sign,
    structure_key,
)
from .routes import FORMAL_CACHE, TOWER_CACHE, formal_zero
from .sides import exact_sign_at, monotone_sign, side_sign_cleared, side_sign_rational, slope_over
from .tower import clear_tower

__all__ = [
    "RANGE_SPLIT_BUDGET",
    "clear_zero_cache",
    "cleared_range_sign",
    "range_split_budget",
    "range_split_sign",
    "range_splitting",
]

#: The budget of :func:`range_split_sign` (sub-boxes evaluated per sign) in force, 0: off (the
#: reference).  Set by :func:`range_splitting` (the expectation sets it per box evaluation).
_RANGE_SPLIT = [0]
#: The default budget of the expectation (docs/expect.md section 11).
RANGE_SPLIT_BUDGET = 16
#: The cleared rule (:func:`cleared_range_sign`) gets this many times the budget; 0: not tried.
#: Off by default: on the declined box of t_tower(2) it halved the probability covered per CPU
#: second (docs/expect.md section 11); kept, tested, for the near-pole signs it does decide.
CLEARED_BUDGET_FACTOR = 0


class range_splitting:  # noqa: N801 - a context manager named like a function
    """``with range_splitting(n):`` decide_piece may prove a sign constant by the mean value
    form on up to ``n`` sub-boxes of the box (:func:`range_split_sign`); ``n = 0``: not (the
    reference).  Restores the previous budget on exit."""

    def __init__(self, budget: int) -> None:
        self.budget = int(budget)
        self.old = 0

    def __enter__(self) -> range_splitting:
        self.old = _RANGE_SPLIT[0]
        _RANGE_SPLIT[0] = self.budget
        return self

    def __exit__(self, *exc: object) -> None:
        _RANGE_SPLIT[0] = self.old


def range_split_budget() -> int:
    """The budget of :func:`range_split_sign` in force (0: off)."""
    return _RANGE_SPLIT[0]


def range_split_sign(x: Real, budget: int, prec: int | None = None) -> int | None:
    """The sign of ``x`` on its whole box, proved by the mean value form on the sub-boxes of an
    adaptive bisection (widest parameter first), or ``None``.

    The walk's box is split only when a sign is not shown constant on it; a box is split
    because its combinatorics change, or because the ball and the mean value form overestimate
    the range (nested radicals of the entry point of a later funnel, docs/expect.md section
    11).  The second is decided here at the cost of a few ball evaluations instead of two more
    walks.  Sound: the sub-boxes cover the box; on each, the mean value form ``x(c') +
    sum_i d_i x(B') [-h'_i, h'_i]`` (:func:`~.pieces.mean_value_ball` with the sub-box's
    centre ``c'``, half widths ``h'`` and derivative balls over ``B'``) encloses the range of
    ``x`` on ``B'``; every operation is an arb ball operation on balls containing its
    operands' ranges, and a radicand or divisor whose ball is not positive (non-zero) there
    gives a non-finite ball, never a decision.  All sub-boxes of one non-zero sign give that
    sign on the box.  ``None`` when a sub-box's enclosure has the other sign (the sign is not
    constant: the box must be split as before), or holds 0 when the budget is spent."""
    import flint as _fl

    from .pieces import taylor_series
    from .real import to_arb

    params = parameters(x)
    if not params:
        return None
    prec = PIECE_PRECISIONS[0] if prec is None else prec
    todo = [tuple((p._q.lo, p._q.hi) for p in params)]
    found = 0
    spent = 0
    while todo:
        sub = todo.pop()
        spent += 1
        if spent > budget:
            return None
        with _fl.ctx.workprec(prec):
            balls = {p._q.ident: to_arb(a).union(to_arb(b))
                     for p, (a, b) in zip(params, sub, strict=True)}
            centre = {p._q.ident: to_arb((a + b) / 2)
                      for p, (a, b) in zip(params, sub, strict=True)}
            # the plain ball over the sub-box first (one pass), then the mean value form
            got = taylor_series(x, balls, None, None, 1, prec).coeffs()
            out = got[0] if got else _fl.arb(0)
            if not (out > 0 or out < 0):
                got = taylor_series(x, centre, None, None, 1, prec).coeffs()
                out = got[0] if got else _fl.arb(0)
                for p, (a, b) in zip(params, sub, strict=True):
                    others = {k: v for k, v in balls.items() if k != p._q.ident}
                    d = taylor_series(x, others, p, balls[p._q.ident], 2, prec).coeffs()
                    if len(d) >= 2:
                        out += d[1] * _fl.arb(0, 1) * to_arb((b - a) / 2)
        if out > 0 or out < 0:
            s = 1 if out > 0 else -1
            if found and s != found:
                return None
            found = s
            continue
        k = max(range(len(sub)), key=lambda i: (sub[i][1] - sub[i][0], -i))
        a, b = sub[k]
        mid = (a + b) / 2
        todo.append(sub[:k] + ((mid, b),) + sub[k + 1:])
        todo.append(sub[:k] + ((a, mid),) + sub[k + 1:])
    return found or None


def cleared_range_sign(x: Real, budget: int) -> int | None:
    """The sign of ``x = N/D`` on its box with the quotients of every parameter cleared
    (:func:`~.sides._cleared`): ``sign N`` by :func:`range_split_sign` times ``sign D``.

    For a value near a pole just outside the box (a crossing parameter of two nearly parallel
    lines: on ``t_tower(2)`` an abscissa near 70 compared with 9), the quotient's ball blows up
    on every sub-box while ``N`` has no quotient of the parameters and stays tame.  ``D`` is a
    product of cleared numerators of ``x``'s divisors, each decided non-zero on the whole box
    when its node was built (only outside forks and one-sided walks: the caller checks), so
    ``D`` is non-zero on the connected box and its sign is its exact sign at the box's centre.
    ``None`` when not proved."""
    from .sides import cleared_all

    try:
        n, d = cleared_all(x)
        if type(n) is not Real or not n._dep:
            return None
        sn = range_split_sign(n, budget)
        if sn is None:
            return None
        centre = [(p, (p._q.lo + p._q.hi) / 2) for p in parameters(x)]
        sd = sign(substitute(d, centre)) if type(d) is Real and d._dep else sign(d)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return sn * sd if sd else None


def decide_piece(x: Real) -> SignDecision:
    """The sign of a parameter-dependent ``x``, constant over its box (section comment)."""
    ctx = PieceContext._active
    for prec in PIECE_PRECISIONS:
        ball = eval_ball(x, prec)
        if ball > 0 or ball < 0:
            x._sign = 1 if ball > 0 else -1
            if ctx is not None:
                ctx.stats["ball"] += 1
            return SignDecision(x._sign, "ball", prec)
        # a ball whose radius comes from the parameters' widths does not shrink with more
        # bits (nor one whose divisor's ball holds 0): go on only while precision matters
        if not ball.is_finite() or ball.rad() > flint.arb(2) ** (-prec // 2):
            break
    mv = mean_value_ball(x, PIECE_PRECISIONS[0])
    if mv > 0 or mv < 0:
        x._sign = 1 if mv > 0 else -1
        if ctx is not None:
            ctx.stats["ball"] += 1
        return SignDecision(x._sign, "mean-value", PIECE_PRECISIONS[0])
    if _RANGE_SPLIT[0] > 0 and len(parameters(x)) >= 2:
        # signs of two or more factors only (the entry point of a later funnel and its own
        # factor): a sign of one factor has the monotone and side rules below, and trying
        # sub-boxes first made those walks slower (docs/expect.md section 11)
        got = range_split_sign(x, _RANGE_SPLIT[0])
        if (got is None and CLEARED_BUDGET_FACTOR and ctx is not None and not ctx.forked
                and ctx.side is None):
            got = cleared_range_sign(x, CLEARED_BUDGET_FACTOR * _RANGE_SPLIT[0])
        if got is not None:
            x._sign = got
            if ctx is not None:
                ctx.stats["ball"] += 1
                ctx.stats["range_split"] += 1
            return SignDecision(got, "range-split", PIECE_PRECISIONS[0])
    zero: bool | None = None
    grid_tried = False
    side = ctx.side if ctx is not None else None
    mono = monotone_sign(x)
    if mono is None and (ctx is None or not ctx.forked):
        # not after a fork or a side's pivot: these rules need every radicand and divisor
        # decided on the whole box
        mono = box_sign_norm(x)
        if mono is DEGENERATE:
            mono = None
            zero = _identically_zero(x, ctx, cached=False)
            if zero:
                collapse_to_zero(x)
                if ctx is not None:
                    ctx.stats["zero"] += 1
                return SignDecision(0, "zero-grid", 0)
            grid_tried = True
        if mono is None:
            mono = rational_sign(x)
    if mono is not None:
        if mono[0] is not None:
            x._sign = mono[0]
            if ctx is not None:
                ctx.stats["monotone"] += 1
            return SignDecision(x._sign, "monotone", 0)
        zero = False  # strictly monotone: not identically zero
    if zero is None and (formally_zero(x) or formal_zero(x, params=True)):
        # an identity of the ring: valid on the whole box, in any fork branch
        collapse_to_zero(x)
        if ctx is not None:
            ctx.stats["zero"] += 1
        return SignDecision(0, "zero-formal", 0)
    if zero is None and not grid_tried and (ctx is None or not ctx.forked or side is not None):
        zero = _identically_zero(x, ctx)
        if zero:
            collapse_to_zero(x)
            if ctx is not None:
                ctx.stats["zero"] += 1
            return SignDecision(0, "zero-grid", 0)
    if side is not None and (ctx.pivot is not None or ctx.used >= len(ctx.choices)):
        # beyond the pivot: the sign on the side is proved, or the side walk fails (a plain
        # one-sided walk) or forks on it (a forked one, ``side_fork``)
        key, s0 = normal_key(x, ctx.intern)
        got = ctx.forced_sign(x, key, s0)
        if got is not None:
            return got
        if parameters(x) == (side.param,):
            try:
                s = decide_side(x, side, ctx.pivot)
            except SideUndecided:
                if not ctx.side_fork:
                    raise
            else:
                ctx.stats["side"] += 1
                x._sign = s
                return SignDecision(s, "side", 0)
        elif not ctx.side_fork:
            ctx.stats["split"] += 1
            raise SplitNeeded(x, parameters(x))
        got = ctx.next_choice(x, key, s0)
        if got is not None:
            return got
        # zero False: a non-zero point of the side (the grid lies in its rational part), and x
        # is analytic on the open side, so its zeros there have measure zero
        raise ForkNeeded(x, (-1, 1) if zero is False else (-1, 0, 1))
    if ctx is not None and ctx.fork:
        # one choice per distinct expression: the same value rebuilt (or a rational multiple
        # of it) takes the sign already chosen, so a branch never contradicts itself there
        key, s0 = normal_key(x, ctx.intern)
        got = ctx.forced_sign(x, key, s0) or ctx.next_choice(x, key, s0)
        if got is not None:
            return got
        outcomes = (-1, 1) if (zero is False and not ctx.forked) else (-1, 0, 1)
        raise ForkNeeded(x, outcomes)
    if ctx is not None:
        ctx.stats["split"] += 1
    exc = SplitNeeded(x, parameters(x))
    # proved: one parameter, strictly monotone (or its cleared numerator), opposite end signs
    exc.transition = mono == (None,)
    raise exc


def _identically_zero(x: Real, ctx: PieceContext | None, cached: bool = True) -> bool | None:
    """``True``: ``x`` vanishes on its whole box (proved on a grid, docs/expect.md);
    ``False``: it does not (a grid point where it is not zero); ``None``: not shown either way
    (more than :data:`ZERO_TEST_MAX_POINTS` points needed, or an exact sign undecided).
    ``cached=False`` skips the reuse of earlier proofs: the grid's exact signs collapse
    constant sub-expressions that ``x`` shares, so a reused proof leaves ``x``'s later balls a
    little wider, and a run's pieces would depend on which boxes came before (a resumed run or
    a worker process would differ in the last bits)."""
    import itertools

    params = parameters(x)
    counts = [zero_count_bound(x, p) + 1 for p in params]
    if len(params) == 1 and counts[0] > ZERO_TEST_MAX_POINTS:
        # the degree bound is a Bezout product; the norm's degree is often far smaller
        tight = norm_zero_bound(x, params[0])
        if tight is not None:
            counts = [min(counts[0], tight + 1)]
    total = math.prod(counts)
    # the grid's first point (all midpoints) is tested in any case: a non-zero value there
    # proves x is not identically zero, whatever the bound
    side = ctx.side if ctx is not None else None
    # in a one-sided walk the cut parameter's grid lies in the side's rational part, where
    # every node of x is defined and analytic (docs/expect.md section 5)
    infos = [p._q._replace(lo=side.zone[0], hi=side.zone[1])
             if side is not None and p._q.ident == side.param._q.ident else p._q
             for p in params]
    key = structure_key(x)
    for known in ZERO_CACHE.get(key, ()) if cached else ():
        # the same expression (structure, parameters by name) was proved identically zero on
        # a box overlapping this one in positive length: it vanishes on the overlap, and x is
        # real-analytic on its (connected) box, so it vanishes on all of it (identity theorem)
        if all(info.name == k[0] and max(info.lo, k[1]) < min(info.hi, k[2])
               for info, k in zip(infos, known, strict=True)):
            return True
    grids = [grid_of_points(info, c if total <= ZERO_TEST_MAX_POINTS else 1)
             for info, c in zip(infos, counts, strict=True)]
    for point in itertools.product(*grids):
        if ctx is not None:
            ctx.stats["grid_points"] += 1
        try:
            v = substitute(x, zip(params, point, strict=True))
            s = sign(v)
        except (UndecidedError, ZeroDivisionError, ValueError):
            return None
        if s != 0:
            return False
    if total > ZERO_TEST_MAX_POINTS:
        return None
    known_boxes = ZERO_CACHE.setdefault(key, [])
    if len(known_boxes) < 64:
        known_boxes.append(tuple((i.name, i.lo, i.hi) for i in infos))
    return True


def clear_zero_cache() -> None:
    """Forget the identically-zero proofs kept across walks (memory only: they stay true)."""
    ZERO_CACHE.clear()
    clear_structure()  # and the sign decisions by structure key
    FORMAL_CACHE.clear()
    TOWER_CACHE.clear()
    clear_tower()
    # keyed by structure keys, which are re-used once STRUCTURE is cleared: a stale entry
    # would give one pivot another's root
    ROOTS.clear()


def decide_side(x: Real, side: Side, pivot: Real | None = None, cap: int | None = None
                ) -> int:
    """The sign of ``x`` (a function of the cut parameter alone) on the open side, or
    :class:`SideUndecided`.

    Proof (docs/expect.md section 5).  Let ``J`` be the side with its sliver (``[lo, beta]``
    or ``[alpha, hi]``), ``e`` the side's outer (rational) end and ``f`` the other end of ``J``.
    If :func:`slope_over` proves ``x`` differentiable on ``J`` with ``x' != 0``, ``x`` is
    strictly monotone on ``J``: equal signs at ``e`` and ``f`` (or ``x(f) = 0``) give the sign
    on all of the side; ``x(e) = 0`` gives the sign of ``x'`` times the direction from ``e``
    into the side.  If the signs at ``e`` and ``f`` are opposite, the root ``r`` of ``x`` lies
    in ``J``; with ``m*`` exact, ``x(m*) = 0`` means ``r = m*`` and ``x(m) = x'(xi)(m - m*)``
    has the sign ``s * sign(x')`` on the side; ``x(m*)`` of the sign of ``x(e)`` means ``r`` is
    beyond ``m*``: the sign of ``x(e)``.  Anything else (a second transition inside the side,
    or ``r`` and ``m*`` not separated) is not decided."""
    p = side.param
    info = p._q
    lo, hi = (info.lo, side.beta) if side.s < 0 else (side.alpha, info.hi)
    e, f = (lo, hi) if side.s < 0 else (hi, lo)
    d = slope_over(x, p, lo, hi)
    if d is None or not (d > 0 or d < 0):
        got = side_sign_cleared(x, side)
        if got is not None:
            return got
        if side.mu is not None:
            got = side_sign_rational(x, side)
            if got is not None:
                return got
        elif pivot is not None:
            got = _side_sign_by_pivot(x, side, pivot, cap)
            if got is not None:
                return got
        raise SideUndecided(x, "not proved monotone on the side")
    ds = 1 if d > 0 else -1
    s_e, s_f = exact_sign_at(x, p, e), exact_sign_at(x, p, f)
    if s_e is None or s_f is None:
        raise SideUndecided(x, "an end sign is undecided")
    if s_e == 0:
        return ds * (1 if side.s < 0 else -1)
    if s_e == s_f or s_f == 0:
        return s_e
    if side.mu is not None:
        s_mu = exact_sign_at(x, p, side.mu)
        if s_mu == 0:
            return side.s * ds
        if s_mu == s_e:
            return s_e
    elif pivot is not None:
        got = _side_sign_by_pivot(x, side, pivot, cap)
        if got is not None:
            return got
    raise SideUndecided(x, "a root on the side not proved equal to the transition")


def _side_sign_by_pivot(x: Real, side: Side, pivot: Real, cap: int | None) -> int | None:
    """The side rules that know ``m*`` only as the pivot's root: the integer norm rule, then
    the one-radical rules (:func:`side_sign_radical`); ``None`` when neither proves it."""
    got = side_sign_norm(x, side, pivot)
    return got if got is not None else side_sign_radical(x, side, pivot, cap)
