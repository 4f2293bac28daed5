"""Exact real roots of polynomials with rational coefficients in rational intervals.

Descartes' rule of signs with bisection (the Vincent-Collins-Akritas method; Collins and
Akritas, SYMSAC 1976): for ``P`` of degree ``n`` and an open interval ``(a, b)``, the number of
sign variations ``V`` of the coefficients of ``(1 + t)^n P((a + b t) / (1 + t))`` bounds the
number of roots of ``P`` in ``(a, b)`` (the Moebius map sends ``t in (0, oo)`` onto ``(a, b)``)
and has its parity; ``V = 0`` proves no root and ``V = 1`` exactly one.  For a square-free
``P`` bisection ends with every interval at ``V <= 1`` (the two-circle theorem).  Every step is
exact (python-flint's ``fmpq_poly``); nothing here rounds.

Used by the integer norm rule of :mod:`exactstreet.numbers.algebraic` (docs/expect.md section 5):
the zeros of a parametric sign on a transition's side are among the real roots of one polynomial
over the integers, and this module decides exactly whether any lies on the side.
"""

from __future__ import annotations

from typing import Any

import flint

from .rational import Q

__all__ = ["isolate", "refine", "sign_at", "sign_variations", "square_free"]


def _fmpq(q: Any) -> Any:
    q = Q(q)
    return flint.fmpq(int(q.numerator), int(q.denominator))


def sign_at(p: Any, x: Any) -> int:
    """The exact sign of the polynomial ``p`` (``fmpq_poly`` or ``fmpz_poly``) at the rational
    ``x``."""
    v = flint.fmpq_poly(p)(_fmpq(x))
    return (v > 0) - (v < 0)


def square_free(p: Any) -> Any:
    """The square-free part of the non-zero ``p``: ``p / gcd(p, p')``, the same roots, each
    simple."""
    p = flint.fmpq_poly(p)
    if p.degree() <= 0:
        return p
    return p / p.gcd(p.derivative())


def sign_variations(p: Any, a: Any, b: Any) -> int:
    """Descartes' bound on the number of roots of ``p`` in the open interval ``(a, b)``,
    ``a < b``: the sign variations of ``(1 + t)^n p((a + b t) / (1 + t))``."""
    p = flint.fmpq_poly(p)
    n = p.degree()
    if n <= 0:
        return 0
    # p(a + (b - a) x) has its roots of (a, b) in (0, 1); x -> 1 / (1 + t) maps (0, oo) onto
    # (0, 1), and the reversed polynomial shifted by 1 is (1 + t)^n p(a + (b - a)/(1 + t))
    scaled = p(flint.fmpq_poly([_fmpq(a), _fmpq(Q(b) - Q(a))]))
    rev = flint.fmpq_poly(list(reversed(scaled.coeffs())))
    shifted = rev(flint.fmpq_poly([1, 1]))
    count, last = 0, 0
    for c in shifted.coeffs():
        s = (c > 0) - (c < 0)
        if s:
            if last and s != last:
                count += 1
            last = s
    return count


def isolate(p: Any, lo: Any, hi: Any) -> list[tuple[Any, Any]]:
    """Isolating intervals of the distinct real roots of ``p`` (not the zero polynomial) in the
    closed ``[lo, hi]`` (``lo <= hi``), in increasing order: ``(r, r)`` for a rational root
    ``r``, else ``(a, b)`` with ``a < b`` holding exactly one root in the open ``(a, b)``, and the
    intervals disjoint.  Isolation runs on the square-free part ``p / gcd(p, p')`` (same roots),
    whose roots are simple: it changes sign across each, so ``sq(a) sq(b) < 0`` for ``(a, b)``
    and :func:`refine` applies to ``(square_free(p), a, b)``."""
    lo, hi = Q(lo), Q(hi)
    p = square_free(p)
    if p.degree() <= 0:
        return []
    out: list[tuple[Any, Any]] = []
    if sign_at(p, lo) == 0:
        out.append((lo, lo))
    if hi > lo and sign_at(p, hi) == 0:
        out.append((hi, hi))
    stack = [(lo, hi)] if hi > lo else []
    while stack:
        a, b = stack.pop()
        v = sign_variations(p, a, b)
        if v == 0:
            continue
        if v == 1 and sign_at(p, a) and sign_at(p, b):
            out.append((a, b))
            continue
        # more than one root, or one beside a root at an end (lo, hi or an earlier midpoint):
        # halve; the halves' ends are midpoints, not roots, once they close in on the root
        c = (a + b) / 2
        if sign_at(p, c) == 0:
            out.append((c, c))
        stack.append((a, c))
        stack.append((c, b))
    out.sort()
    return out


def refine(p: Any, a: Any, b: Any) -> tuple[Any, Any]:
    """Halve the isolating interval ``(a, b)`` of a simple root of ``p`` (``p(a) p(b) < 0``):
    the half that holds the root, or ``(c, c)`` when the midpoint is the root."""
    c = (Q(a) + Q(b)) / 2
    sc = sign_at(p, c)
    if sc == 0:
        return c, c
    return (a, c) if sc != sign_at(p, a) else (c, b)
