"""Monotone signs and one-sided walks (docs/expect.md sections 2 and 5): signs of a
parameter-dependent value on one side of a transition root.
"""

from __future__ import annotations

from typing import Any

from ...errors import UndecidedError
from ..rational import Q
from .pieces import Side, substitute
from .real import (
    ADD,
    DIV,
    LEAF,
    MUL,
    NEG,
    PARAM,
    ROOT,
    SUB,
    Real,
    as_number,
    eval_ball,
    parameters,
    postorder,
    sign,
    sqrt,
    to_arb,
)

__all__ = [
    "exact_root",
]

# -- monotone signs and one-sided walks (docs/expect.md sections 2 and 5) ---------------------


def slope_over(x: Real, p: Real, lo: Any, hi: Any, prec: int = 128) -> Any:
    got = range_over(x, p, lo, hi, prec)
    return None if got is None else got[1]


def range_over(x: Real, p: Real, lo: Any, hi: Any, prec: int = 128) -> Any:
    """A ball of ``dx/dp`` over ``p in [lo, hi]`` when ``x`` (a function of ``p`` alone) is
    *proved* differentiable there, else ``None``: the series ``x(B + t)`` is evaluated node by
    node and every radicand's constant term must be a ball ``> 0`` and every divisor's a ball
    excluding 0 (each ball encloses the node's range over ``[lo, hi]`` by induction), so every
    node is defined and real-analytic on the closed interval.  Time: O(nodes) series ops."""
    import flint as _fl

    bit = 1 << p._q.ident
    cap = _fl.ctx.cap
    _fl.ctx.cap = max(cap, 2)
    try:
        with _fl.ctx.workprec(prec):
            c = to_arb(as_number(lo, "lo")).union(to_arb(as_number(hi, "hi")))
            memo: dict[int, Any] = {}
            for n in postorder(x):
                if not n._dep & bit:
                    memo[id(n)] = _fl.arb_series([eval_ball(n, prec)], prec=2)
                    continue
                op = n._op
                if op == PARAM:
                    memo[id(n)] = _fl.arb_series([c, 1], prec=2)
                    continue
                a = memo[id(n._args[0])]
                if op == NEG:
                    r = -a
                elif op == ROOT:
                    a0 = a.coeffs()[0] if a.coeffs() else _fl.arb(0)
                    if not a0 > 0:
                        return None
                    r = a.sqrt() if n._k == 2 else (a.log() / n._k).exp()
                else:
                    b = memo[id(n._args[1])]
                    if op == DIV:
                        b0 = b.coeffs()[0] if b.coeffs() else _fl.arb(0)
                        if not (b0 > 0 or b0 < 0):
                            return None
                    r = a + b if op == ADD else a - b if op == SUB else a * b \
                        if op == MUL else a / b
                memo[id(n)] = r
            coeffs = memo[id(x)].coeffs()
            v = coeffs[0] if coeffs else _fl.arb(0)
            d = coeffs[1] if len(coeffs) > 1 else _fl.arb(0)
            return (v, d) if d.is_finite() and all(k.is_finite() for k in coeffs) else None
    finally:
        _fl.ctx.cap = cap


def exact_sign_at(x: Real, p: Real, value: Any) -> int | None:
    """The exact sign of ``x`` at ``p = value`` (a rational or a constant Real), or ``None``
    when the substituted expression is not defined or its sign is undecided."""
    try:
        return sign(substitute(x, [(p, value)]))
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None


def monotone_sign(x: Real) -> tuple[int | None] | None:
    """The *monotone rule*.  For ``x`` a function of one parameter ``p`` over ``[lo, hi]``: if
    :func:`slope_over` proves ``x`` differentiable with a derivative ball excluding 0 there,
    ``x`` is strictly monotone, so its sign on the box is decided by its exact signs at the two
    (rational) ends: equal, or one of them 0 (then the sign holds on the box but that end
    point, a set of measure zero), gives ``(sign,)``; opposite signs give ``(None,)`` (one
    simple root inside: a transition).  ``None``: the rule does not apply."""
    params = parameters(x)
    if len(params) != 1:
        return None
    (p,) = params
    lo, hi = p._q.lo, p._q.hi
    d = slope_over(x, p, lo, hi)
    if d is None or not (d > 0 or d < 0):
        return None
    s_lo, s_hi = exact_sign_at(x, p, lo), exact_sign_at(x, p, hi)
    if s_lo is None or s_hi is None:
        return None
    if s_lo == s_hi or s_lo == 0 or s_hi == 0:
        return (s_lo or s_hi,)
    return (None,)


def exact_root(x: Any, p: Real, lo: Any, hi: Any, /) -> Any | None:
    """An exact constant ``mu`` with ``lo < mu < hi`` and ``x(mu) = 0``, when ``x`` is, after
    clearing denominators, ``N(p)/D(p)`` with ``N`` a polynomial of degree 1 or 2 in ``p``
    whose coefficients are constants (no radical or divisor depends on ``p``); ``None``
    otherwise.  The root is checked exactly: ``lo < mu < hi`` and ``x(mu) == 0`` (substituted
    and decided), so a returned ``mu`` is proved.  Time: O(nodes) polynomial operations."""
    form = rational_form(x, p, 3)
    if form is None:
        return None
    num = list(form[0])
    try:
        while num and sign(num[-1]) == 0:
            num.pop()
        if len(num) == 2:
            cands = [-num[0] / num[1]]
        elif len(num) == 3:
            c0, c1, c2 = num
            disc = c1 * c1 - 4 * c2 * c0
            if sign(disc) < 0:
                return None
            r = sqrt(disc)
            cands = [(-c1 - r) / (2 * c2), (-c1 + r) / (2 * c2)]
        else:
            return None
        for mu in cands:
            if sign(mu - lo) > 0 and sign(hi - mu) > 0 and exact_sign_at(x, p, mu) == 0:
                return mu
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return None


def rational_form(x: Any, p: Real, max_degree: int) -> tuple[list[Any], list[Any]] | None:
    """``(N, D)``: coefficient lists (constants) of polynomials in ``p`` with ``x = N/D``
    identically where ``x`` is defined (an identity of rational functions), when no radical
    depends on ``p`` and the degrees stay at most ``max_degree + 3``; else ``None``."""
    if type(x) is not Real:
        return None
    bit = 1 << p._q.ident
    memo: dict[int, tuple[list[Any], list[Any]]] = {}

    def add(u: list[Any], v: list[Any], sg: int) -> list[Any]:
        n = max(len(u), len(v))
        return [(u[i] if i < len(u) else 0) + sg * (v[i] if i < len(v) else 0) for i in range(n)]

    def mul(u: list[Any], v: list[Any]) -> list[Any]:
        out: list[Any] = [0] * (len(u) + len(v) - 1)
        for i, a in enumerate(u):
            for j, b in enumerate(v):
                out[i + j] = out[i + j] + a * b
        return out

    for n in postorder(x):
        op = n._op
        if not n._dep & bit:
            memo[id(n)] = ([n._q if op == LEAF else n], [Q(1)])
            continue
        if op == PARAM:
            memo[id(n)] = ([Q(0), Q(1)], [Q(1)])
            continue
        if op == ROOT:
            return None
        pn, pd = memo[id(n._args[0])]
        if op == NEG:
            memo[id(n)] = ([-c for c in pn], pd)
            continue
        qn, qd = memo[id(n._args[1])]
        if op in (ADD, SUB):
            sg = 1 if op == ADD else -1
            memo[id(n)] = (add(mul(pn, qd), mul(qn, pd), sg), mul(pd, qd))
        elif op == MUL:
            memo[id(n)] = (mul(pn, qn), mul(pd, qd))
        else:
            memo[id(n)] = (mul(pn, qd), mul(pd, qn))
        if len(memo[id(n)][0]) > max_degree + 4 or len(memo[id(n)][1]) > max_degree + 4:
            return None
    return memo[id(x)]


def _side_sign_poly(coeffs: list[Any], side: Side) -> int | None:
    """The sign of the polynomial ``sum c_i p^i`` on the open side, ``m*`` exact: divide out
    ``(p - m*)`` while ``m*`` is a root (synthetic division, remainders decided exactly), so
    ``P = (p - m*)^k Q`` with ``Q(m*) != 0``; on the side ``sign(p - m*) = s``; ``Q`` must be
    proved of constant sign on the side and its sliver by its ball or by the monotone rule
    with exact signs at the outer end and at ``m*``.  ``None``: not proved."""
    p, mu = side.param, side.mu
    c = list(coeffs)
    while c and sign(c[-1]) == 0:
        c.pop()
    if not c:
        return 0
    k = 0
    while len(c) > 1:
        # synthetic division by (p - mu): quotient q, remainder r = P(mu)
        q: list[Any] = [c[-1]]
        for a in reversed(c[1:-1]):
            q.append(a + mu * q[-1])
        r = c[0] + mu * q[-1]
        if sign(r) != 0:
            break
        c = list(reversed(q))
        k += 1
    if len(c) == 1:
        return sign(c[0]) * side.s**k
    poly: Any = Q(0)
    for a in reversed(c):
        poly = poly * p + a
    info = p._q
    lo, hi = (info.lo, side.beta) if side.s < 0 else (side.alpha, info.hi)
    e = lo if side.s < 0 else hi
    got = range_over(poly, p, lo, hi)
    if got is None:
        return None
    v, d = got
    if v > 0 or v < 0:
        sq = 1 if v > 0 else -1
    elif d > 0 or d < 0:
        s_e, s_mu = exact_sign_at(poly, p, e), exact_sign_at(poly, p, mu)
        if s_e is None or s_e == 0 or s_e != s_mu:
            return None
        sq = s_e
    else:
        return None
    return sq * side.s**k


def side_sign_denominator(d: Any, side: Side) -> int:
    """The sign on the open side of a denominator ``D`` of :func:`rational_form` or
    :func:`_ry_form`: ``D`` is a product of the numerators of the divisors of ``x`` (and of
    constants), each divisor decided non-zero on the side when its node was built, so by
    induction ``D != 0`` on the (connected) side, and its sign is its exact sign at one
    rational point of the side: the midpoint of the side's rational part."""
    z0, z1 = side.zone
    v = exact_sign_at(d, side.param, (z0 + z1) / 2) if type(d) is Real else sign(d)
    if not v:
        raise UndecidedError("a denominator's sign on the side is undecided")
    return v


def _cleared(x: Real, p: Real | None, mask: int | None = None) -> tuple[Any, Any]:
    """``(N, D)``, expressions with ``x = N/D`` wherever ``x`` is defined: quotients of ``p``
    (of every parameter in the bit set ``mask`` when given) cleared (``a/b -> N_a D_b / (D_a
    N_b)``, sums over the common denominator), radicals kept as atoms.  Only ``+ - *`` are
    built, so nothing is decided.  ``D`` is a product of the cleared numerators of ``x``'s
    divisors: each divisor was decided non-zero where ``x`` is defined, and by induction so
    are ``N_b = b D_b`` and ``D``."""
    assert p is not None or mask is not None
    bit = mask if mask is not None else 1 << p._q.ident
    memo: dict[int, tuple[Any, Any]] = {}
    for n in postorder(x):
        op = n._op
        if not n._dep & bit or op in (PARAM, ROOT):
            memo[id(n)] = (n, Q(1))
            continue
        na, da = memo[id(n._args[0])]
        if op == NEG:
            memo[id(n)] = (-na, da)
            continue
        nb, db = memo[id(n._args[1])]
        if op == ADD:
            memo[id(n)] = (na * db + nb * da, da * db)
        elif op == SUB:
            memo[id(n)] = (na * db - nb * da, da * db)
        elif op == MUL:
            memo[id(n)] = (na * nb, da * db)
        else:
            memo[id(n)] = (na * db, da * nb)
    return memo[id(x)]


def cleared_all(x: Real) -> tuple[Any, Any]:
    """``(N, D)`` of :func:`_cleared` with the quotients of every parameter of ``x`` cleared."""
    return _cleared(x, None, mask=x._dep)


def side_sign_cleared(x: Real, side: Side) -> int | None:
    """The *cleared rule*: ``x = N/D`` (:func:`_cleared`) on the open side, any number of
    radicals.  ``D != 0`` there (a product of divisors' cleared numerators, each non-zero on
    the side), so its sign is its exact sign at one rational point of the side; ``N`` has no
    quotient of the parameter outside its radicals, so where ``x`` has a pole at ``m*`` (a
    crossing parameter whose divisor is the pivot's line) ``N`` stays finite, and a ball of
    ``N`` excluding 0 gives its sign.  The ball is taken over the whole box with each radicand
    clamped to its non-negative part (each was decided positive on the side), so it encloses
    ``N``'s range over the side.  ``None`` when not proved."""
    try:
        n, d = _cleared(x, side.param)
        for prec in (128, 512):
            ball = eval_ball(n, prec) if type(n) is Real else to_arb(n)
            if ball > 0 or ball < 0:
                return (1 if ball > 0 else -1) * side_sign_denominator(d, side)
            if not ball.is_finite():
                return None
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return None


def side_sign_rational(x: Real, side: Side) -> int | None:
    """The sign of ``x = N/D`` (:func:`rational_form`) on the open side: ``sign N * sign D``,
    each by :func:`_side_sign_poly` (both non-zero there: ``D`` is a divisor's product, ``x``
    is defined on the side)."""
    form = rational_form(x, side.param, 12)
    if form is None:
        return None
    try:
        sn = _side_sign_poly(form[0], side)
        poly: Any = Q(0)
        for a in reversed(form[1]):
            poly = poly * side.param + a
        sd = side_sign_denominator(poly, side)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    if sn is None or sd is None or sd == 0:
        return None
    return sn * sd
