"""Integration of the ratio over a box: Taylor models with a bounded remainder.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint

from ..errors import UndecidedError
from ..numbers.algebraic.pieces import substitute, taylor
from ..numbers.algebraic.real import SplitNeeded, is_real
from ..numbers.rational import Q
from .boxes import Box, Cut
from .enclosures import ORDER, PREC, to_arb

# -- integration -------------------------------------------------------------------------------


def ratio_range(ratio: Any, ms: tuple[Any, ...], cut: Cut | None = None) -> Any:
    """A ball enclosing the ratio over the whole box; with ``cut``, over its side with the
    sliver (``J``: the cut factor ranges over ``[lo, beta]`` or ``[alpha, hi]`` only, where the
    one-sided walk's nodes are defined)."""
    if not is_real(ratio) or not ms:
        return to_arb(ratio) if not is_real(ratio) else exact_ball(ratio)
    p = ms[-1]
    info = p._q
    if cut is None:
        return taylor(ratio, p, (info.lo, info.hi), 1, prec=PREC).coeffs()[0]
    q = ms[cut.k]._q
    j0, j1 = (q.lo, cut.beta) if cut.s < 0 else (cut.alpha, q.hi)
    from ..numbers.algebraic.pieces import taylor_series

    with flint.ctx.workprec(PREC):
        ball_j = to_arb(j0).union(to_arb(j1))
        if p is ms[cut.k]:
            return taylor_series(ratio, {}, p, ball_j, 1, PREC).coeffs()[0]
        return taylor_series(ratio, {q.ident: ball_j}, p, to_arb(info.lo).union(to_arb(info.hi)), 1,
                             PREC).coeffs()[0]


def rational_if_exact(x: Any) -> Any:
    """``x`` as a rational when it equals the simplest rational near it (decided exactly: a
    ratio of sums of square roots is often exactly 1), else ``x`` unchanged."""
    if not is_real(x):
        return x
    from ..numbers.algebraic.real import enclosure, sign

    lo, hi = enclosure(x, 64)
    mid = Fraction((lo + hi) / 2)
    cand = mid.limit_denominator(1 << 20)
    q = Q(cand.numerator, cand.denominator)
    try:
        return q if sign(x - q) == 0 else x
    except UndecidedError:
        return x


def exact_ball(x: Any) -> Any:
    from ..numbers.algebraic.real import enclosure

    lo, hi = enclosure(x, PREC - 8)
    return to_arb(lo).union(to_arb(hi))


def integrate(ratio: Any, box: Box, ms: tuple[Any, ...]) -> tuple[Any, tuple[float, list[float]]]:
    """A ball enclosing ``2^-j * integral over the box of R(m) prod dm_k/(m_k ln 2)``.

    Taylor in the last factor ``m_j`` (the inner integral, docs/expect.md): with
    ``F(m) = R(m)/m_j``, ``c`` the centre and ``h`` the half width,
    ``integral F = sum_{k < n, k even} F_k(c) 2h^{k+1}/(k+1) + E``,
    ``|E| <= sup|F_n| 2h^{n+1}/(n+1)``,
    ``F_n`` enclosed over the whole interval (Lagrange).  The outer factors ``m_1..m_{j-1}``
    range over their intervals inside the coefficients' balls; their density integrates
    exactly to ``log2(hi/lo)`` each."""
    j = box.depth
    p = ms[-1]
    a, b = box.lo[-1], box.hi[-1]
    c = (a + b) / 2
    f = ratio / p if is_real(ratio) else Q(ratio) / p
    with flint.ctx.workprec(PREC):
        h = to_arb((b - a) / 2)
        # the leading term F_0(c) 2h apart: a later funnel's box integrates it in the next
        # outer factor too (_outer_leading_term)
        first, rest = _taylor_integral(f, p, a, b)
        if not (first.is_finite() and rest.is_finite()):
            return flint.arb.nan(), (0.0, [])
        total = first + rest
        cut = box.cut if box.cut is not None and box.cut.k < j - 1 else None
        outer = Box(box.coins[:-1], box.lo[:-1], box.hi[:-1], cut)
        if j > 1:
            lead = _outer_leading_term(f, box, ms, c, h, outer)
            if lead is not None:
                total = (lead + rest * outer.probability()) / flint.arb(2).log() / 2
            else:
                total = total / flint.arb(2).log() / 2 * outer.probability()
        else:
            # the density's 1/ln 2 and the coin of the inner funnel
            total = total / flint.arb(2).log() / 2
        # the curve for drawing: R's Taylor coefficients at c (floats: drawing only)
        rc = taylor(ratio, p, c, ORDER, prec=PREC).coeffs() if is_real(ratio) else [
            to_arb(ratio)]
        curve = (float(c), [float(x.mid()) for x in rc])
    return total, curve


def _taylor_integral(f: Any, p: Any, a: Any, b: Any) -> tuple[Any, Any]:
    """``integral_a^b f dp`` as two balls, the leading term ``f(c) 2h`` and the rest: with
    ``c`` the centre and ``h`` the half width, ``sum_{k < n, k even} f_k(c) 2h^{k+1}/(k+1)``
    plus the Lagrange remainder ``[-1, 1] sup|f_n| 2h^{n+1}/(n+1)`` (``f_n`` enclosed over
    ``[a, b]``), ``n = ORDER``; other parameters range over their intervals.  Non-finite
    balls when a node is not defined over the interval."""
    c = (a + b) / 2
    h = to_arb((b - a) / 2)
    at_c = taylor(f, p, c, ORDER, prec=PREC).coeffs()
    over = taylor(f, p, (a, b), ORDER + 1, prec=PREC).coeffs()
    first = at_c[0] * 2 * h if at_c else flint.arb(0)
    rest = flint.arb(0)
    for k, coef in enumerate(at_c[:ORDER]):
        if k % 2 == 0 and k > 0:
            rest += coef * 2 * h ** (k + 1) / (k + 1)
    # arb_series drops trailing exact zeros (ctx.cap was raised to the order in taylor_series, so
    # nothing is truncated): a missing coefficient is exactly 0
    rem = over[ORDER] if len(over) > ORDER else flint.arb(0)
    if not rem.is_finite():
        return flint.arb.nan(), flint.arb.nan()
    rest += flint.arb(0, rem.abs_upper() * 2 * h ** (ORDER + 1) / (ORDER + 1))
    return first, rest


def _outer_leading_term(f: Any, box: Box, ms: tuple[Any, ...], c: Any, h: Any, outer: Box
                        ) -> Any | None:
    """``2h * integral of F(m', c) over the outer factors' law`` as a ball, Taylor-integrated in
    the next outer factor ``q = m_{j-1}`` (the others, if any, stay balls over their
    intervals): ``F(m', c)`` is the inner Taylor expansion's leading coefficient, whose ball
    over ``q``'s interval is ``O(width of q)`` wide — the reason a box of a later funnel
    narrowed only linearly in the outer widths (docs/expect.md section 4).  With
    ``G(q) = F(q, c)/q`` (``q``'s density is ``1/(q ln 2)``), ``integral G = sum_{k even}
    G_k(c_q) 2h_q^{k+1}/(k+1) + E``, ``|E| <= sup|G_n| 2h_q^{n+1}/(n+1)``; the result is that
    integral over ``ln 2``, times the coins and the other outer factors' probability, times
    ``2h``.  ``None`` (the caller keeps the plain ball) when ``q`` carries the box's cut or
    the substitution ``m_j = c`` cannot be rebuilt."""
    k1 = box.depth - 2
    if box.cut is not None and box.cut.k == k1 or not is_real(f):
        return None
    q = ms[k1]
    a1, b1 = box.lo[k1], box.hi[k1]
    try:
        g = substitute(f, [(ms[-1], c)]) / q
    except (SplitNeeded, UndecidedError, ZeroDivisionError, ValueError):
        return None
    first, rest = _taylor_integral(g, q, a1, b1)
    total = first + rest
    if not total.is_finite():
        return None
    # the outer probability without q's own mass log2(b1/a1), which the integral replaced
    mass_q = (to_arb(b1) / to_arb(a1)).log() / flint.arb(2).log()
    return total / flint.arb(2).log() * (outer.probability() / mass_q) * 2 * h
