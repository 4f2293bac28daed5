"""The integer norm rule: any number of radicals, the transition root a root of an integer
polynomial (docs/expect.md).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import flint

from ...errors import UndecidedError
from .. import realroots
from .pieces import Side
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
    ball_interval,
    node_key,
    parameters,
    postorder,
    structure_key,
)
from .sides import exact_sign_at

__all__ = [
    "norm_zero_bound",
]

# -- the integer norm rule (session 6): any number of radicals, m* a root of an integer poly ---
#
# docs/expect.md section 5.  Every node of ``x`` is replaced by a polynomial over the rationals
# in the parameter ``m`` and one variable per *atom*: a radical ``r = root_k(a)`` with its
# relation ``r^k - A`` and a quotient ``w = a/b`` (``b`` not a rational constant) with
# ``B w - A`` (``A``, ``B`` the operands' polynomials; structurally equal nodes share one atom).
# Eliminating the atoms, last first, by resultants (``Res_y(F, R) = U F + V R`` as polynomials)
# leaves ``P(m)`` over the integers with ``P(m) = U N(m)`` wherever the relations hold, i.e.
# wherever ``x`` is defined: every zero of ``x`` is a root of ``P``.  Each intermediate ``F``
# is replaced by its square-free part (same zeros).  Exact real-root isolation of ``P``'s
# irreducible factors (:mod:`exactstreet.numbers.realroots`) then shows whether ``x`` can vanish on
# the open side; ``m*`` itself is the one root, in its isolating interval, of one irreducible
# factor ``q*`` of the pivot's own polynomial, so a factor of ``P`` other than ``q*`` never
# vanishes at ``m*`` and ``q*``'s only root there is ``m*``.  No ball of a sign that vanishes
# at ``m*`` is needed, and the proof does not depend on the number of radicals.

#: At most this many atoms (radicals and quotients) per norm: each radical can double the degree.
_NORM_MAX_ATOMS = 24
#: The largest total degree of an intermediate polynomial of the elimination (checked by the
#: Bezout bound before each resultant, so an over-budget resultant is never computed; at 768 a
#: random 6-step expression took minutes in one resultant).
_NORM_MAX_DEGREE = 256
#: At most this product of the radicals' indices (each can multiply the norm's degree by it) ...
_NORM_MAX_RADICAL_DEGREE = 64
#: ... and this product of the term counts of a resultant's two operands: a resultant's cost
#: grows with both, and a C call cannot be interrupted.
_NORM_MAX_TERMS = 1 << 16
#: Bisections of ``m*``'s isolating interval to separate it from a root of another factor.
_NORM_MAX_REFINE = 2000
#: The degree cap of the constant route (:func:`norm_sign`), tried on many constants whose
#: ball holds 0: on a `wide-funnel` transition box its 69 calls took 65 s with the cap at 256,
#: 11 s at 48 and 6 s at 16 (the box's whole evaluation), where the zeros of small degree
#: that it is for (a grid point of a sweep comparison: degree 22) still pass.
_NORM_CONST_MAX_DEGREE = 16


def _norm_polynomial(x: Real, p: Real) -> Any | None:
    """A non-zero ``fmpz_poly`` ``P`` with ``P(m) = 0`` wherever ``x(m) = 0`` (``x`` a
    function of ``p`` alone; section comment above), ``None`` (another parameter, or over the
    budget) or :data:`DEGENERATE` (a resultant was 0)."""
    got = _eliminate(x, p, shift=False)
    if got is None or got is DEGENERATE:
        return got
    f, _names = got
    if f.is_constant():
        return flint.fmpz_poly([1])
    return _univariate(f, 0).numer()


def _univariate(f: Any, i: int) -> Any:
    """The ``fmpq_poly`` in variable ``i`` of an ``fmpq_mpoly`` that has no other variable."""
    dense = [flint.fmpq(0)] * (int(f.degrees()[i]) + 1)
    for mono, c in f.to_dict().items():
        dense[mono[i]] = c
    return flint.fmpq_poly(dense)


def norm_zero_bound(x: Any, p: Real, /) -> int | None:
    """``N`` such that ``x``, a function of the parameter ``p`` alone, real-analytic on ``p``'s
    interval, has at most ``N`` zeros there unless it vanishes identically; ``None`` when the
    elimination is over budget.  Often far below :func:`zero_count_bound` (1240 against 24 on a
    108-node sweep comparison of ``funnel-split``).

    Proof: eliminate the atoms of ``x - t``, ``t`` a new variable (section comment above), to a
    polynomial ``P(m, t) != 0`` (a resultant that is 0 gives no bound: ``None``); every zero of
    ``x - t`` is a root of ``P(., t)``.  Write ``P = t^j P_j`` with ``P_j(m, 0) != 0``.  An
    isolated zero ``m_0`` of ``x`` is a limit of zeros of ``x - t`` as ``t -> 0`` with the sign
    of ``x`` near ``m_0`` (continuity), which are roots of ``P_j(., t)`` for ``t != 0``, so
    ``P_j(m_0, 0) = 0``; and if ``x`` is not identically zero, every zero is isolated.  So
    ``N = deg_m P``."""
    if type(x) is not Real or not x._dep:
        return 0
    got = _eliminate(x, p, shift=True)
    if got is None or got is DEGENERATE:
        return None
    f, _names = got
    return int(f.degrees()[0])


def norm_sign(x: Real, ball: Any) -> int | None:
    """The *norm route* for a constant ``x`` whose ball contains 0: eliminate the atoms of
    ``x - t`` (:func:`_eliminate`) to ``P(t) != 0`` with ``P(x) = 0``; ``x`` is one of the
    real roots of ``P`` in the ball's interval, isolated exactly (:mod:`realroots`).  If they
    all have one sign, that is ``x``'s sign; if the only one is 0, ``x = 0``.  Otherwise (or
    over the elimination's budget) ``None``: the caller's balls go on.  Cheap where the BFMSS
    bound is not (a zero at a rational grid point of a 108-node sweep comparison: a bound of
    2^-231389 bits, against a norm of degree 22)."""
    iv = ball_interval(ball)
    if iv is None:
        return None
    got = _eliminate(x, None, shift=True, cap=_NORM_CONST_MAX_DEGREE)
    if got is None or got is DEGENERATE:
        return None
    f, names = got
    poly = _univariate(f, len(names) - 1)
    if poly.degree() < 1:
        return None
    roots = realroots.isolate(poly, iv[0], iv[1])
    if roots == [(0, 0)]:
        return 0
    if roots and all(a > 0 for a, _b in roots):
        return 1
    if roots and all(b < 0 for _a, b in roots):
        return -1
    return None


def _eliminate(x: Real, p: Real | None, shift: bool, cap: int = _NORM_MAX_DEGREE
               ) -> tuple[Any, tuple[str, ...]] | None:
    """The elimination of :func:`_norm_polynomial` (of ``x - t`` with ``shift``, ``t`` the
    last variable): an ``fmpq_mpoly`` in ``m`` (and ``t``) and the context's names.  ``p``
    ``None``: ``x`` is a constant (any parameter gives ``None``)."""
    order = postorder(x)
    keys: dict[int, int] = {}
    atoms: set[int] = set()
    for n in order:
        op = n._op
        if op == PARAM and (p is None or n._q.ident != p._q.ident):
            return None
        k = node_key(n, keys)
        if op in (ROOT, DIV):
            atoms.add(k)
    ctx = flint.fmpq_mpoly_ctx.get(("z", 2 + len(atoms)), "lex")
    gens = ctx.gens()
    names = ctx.names()  # z0 = m, z1 ... = atoms, the last = t
    img: dict[int, Any] = {}
    relations: list[tuple[str, Any]] = []
    radical_degree = 1
    for n in order:
        k = keys[id(n)]
        if k in img:
            continue
        op = n._op
        if op == LEAF:
            img[k] = gens[0] * 0 + flint.fmpq(int(n._q.numerator), int(n._q.denominator))
            continue
        if op == PARAM:
            img[k] = gens[0]
            continue
        a = img[keys[id(n._args[0])]]
        if op == NEG:
            img[k] = -a
            continue
        if op == ROOT:
            radical_degree *= n._k
            if radical_degree > _NORM_MAX_RADICAL_DEGREE:
                return None
            y = gens[1 + len(relations)]
            relations.append((names[1 + len(relations)], y ** n._k - a))
            img[k] = y
        else:
            b = img[keys[id(n._args[1])]]
            if op == ADD:
                img[k] = a + b
            elif op == SUB:
                img[k] = a - b
            elif op == MUL:
                img[k] = a * b
            elif b.is_constant():
                (c,) = b.coeffs()
                img[k] = a * (1 / c)
            else:
                w = gens[1 + len(relations)]
                relations.append((names[1 + len(relations)], b * w - a))
                img[k] = w
        if len(relations) > _NORM_MAX_ATOMS:
            return None
    f = img[keys[id(x)]]
    if shift:
        f = f - gens[-1]
    for name, rel in reversed(relations):
        i = names.index(name)
        df, dr = int(f.degrees()[i]), int(rel.degrees()[i])
        if df == 0:
            continue
        # the resultant's total degree is at most dr deg F + df deg R (Bezout): refuse before
        # computing what the cap would refuse after
        if dr * int(f.total_degree()) + df * int(rel.total_degree()) > cap or (
                len(f) * len(rel) > _NORM_MAX_TERMS):
            return None
        f = f.resultant(rel, name)
        if f.is_zero():
            # most often x vanishes identically (its polynomial shares a factor with a
            # relation); the caller may say so, never conclude it
            return DEGENERATE
        if f.total_degree() > cap:
            return None
        f = _square_free_part(f)
    return f, names


#: :func:`_eliminate`'s answer when a resultant is the zero polynomial.
DEGENERATE: Any = ("degenerate",)


def _square_free_part(f: Any) -> Any:
    _, factors = f.factor_squarefree()
    out = f * 0 + 1
    for g, _e in factors:
        out = out * g
    return out


class _Root(NamedTuple):
    """``m*`` exactly: the one root of the irreducible ``poly`` in ``[a, b]`` (``a == b`` for a
    rational root; else ``poly(a) poly(b) < 0``)."""

    poly: Any
    a: Any
    b: Any


#: ``m*`` by (structure key of the pivot, alpha, beta); cleared with the structure keys.
ROOTS: dict[tuple[int, Any, Any], _Root | None] = {}


def _transition_root(pivot: Real, side: Side) -> _Root | None:
    """``m*``, the pivot's root in ``(alpha, beta)``, as a root of an irreducible factor of the
    pivot's norm polynomial (cached).  Every root of every factor in ``[alpha, beta]`` is a
    candidate (``m*`` is one: the pivot's zeros are roots of its norm); the candidates' intervals
    are refined until disjoint, and ``m*`` is the one across which the pivot (strictly monotone
    there) changes sign, decided exactly at the interval's rational ends."""
    p = side.param
    key = (structure_key(pivot), side.alpha, side.beta)
    if key in ROOTS:
        return ROOTS[key]
    got = None
    try:
        got = _find_transition_root(pivot, p, side.alpha, side.beta)
    except (UndecidedError, ZeroDivisionError, ValueError):
        got = None
    ROOTS[key] = got
    return got


def _find_transition_root(pivot: Real, p: Real, alpha: Any, beta: Any) -> _Root | None:
    pg = _norm_polynomial(pivot, p)
    if pg is None or pg is DEGENERATE or pg.degree() < 1:
        return None
    cands: list[list[Any]] = []
    for f, _e in pg.factor()[1]:
        if f.degree() >= 1:
            cands.extend([f, a, b] for a, b in realroots.isolate(f, alpha, beta))
    for _ in range(_NORM_MAX_REFINE):
        cands.sort(key=lambda c: c[1])
        clash = [i for i in range(len(cands) - 1) if cands[i][2] >= cands[i + 1][1]]
        if not clash:
            break
        for j in {k for i in clash for k in (i, i + 1)}:
            f, a, b = cands[j]
            if a != b:
                cands[j][1:] = realroots.refine(f, a, b)
    else:
        return None
    found = []
    for f, a, b in cands:
        if a == b:
            if exact_sign_at(pivot, p, a) == 0:
                found.append(_Root(f, a, b))
            continue
        sa, sb = exact_sign_at(pivot, p, a), exact_sign_at(pivot, p, b)
        if sa is None or sb is None:
            return None
        if sa * sb < 0:
            found.append(_Root(f, a, b))
    return found[0] if len(found) == 1 else None


def box_sign_norm(x: Real) -> Any:
    """The integer norm rule on an ordinary box: ``x``, a function of one parameter whose
    radicands and divisors were decided on the whole box (a divisor may vanish at an end), is
    continuous on the open box; if its norm polynomial (:func:`_norm_polynomial`) has no root
    there, neither has ``x``, and its sign is its exact sign at the midpoint.  ``(sign,)``,
    ``None``, or :data:`DEGENERATE` (then ``x`` most often vanishes identically: worth the
    grid test before the costlier rules)."""
    ps = parameters(x)
    if len(ps) != 1:
        return None
    p = ps[0]
    lo, hi = p._q.lo, p._q.hi
    try:
        poly = _norm_polynomial(x, p)
        if poly is None or poly is DEGENERATE:
            return poly
        if any(r not in ((lo, lo), (hi, hi)) for r in realroots.isolate(poly, lo, hi)):
            return None
        got = exact_sign_at(x, p, (lo + hi) / 2)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return (got,) if got else None


def side_sign_norm(x: Real, side: Side, pivot: Real | None) -> int | None:
    """The *integer norm rule*: the sign of ``x`` on the open side when no root of ``x``'s norm
    polynomial lies there (section comment above); then ``x``, continuous and non-zero on the
    connected open side, has the sign of its exact value at one rational point of the side.
    ``None`` when not proved."""
    p = side.param
    try:
        root = _transition_root(pivot, side) if pivot is not None else None
        if root is None:
            return None
        px = _norm_polynomial(x, p)
        if px is None or px is DEGENERATE:
            return None
        info = p._q
        for f, _e in px.factor()[1]:
            if f.degree() < 1:
                continue
            a, b = root.a, root.b
            if f != root.poly and f != -root.poly:
                # no common root with q*: shrink m*'s interval until f has no root in it
                for _ in range(_NORM_MAX_REFINE):
                    if not realroots.isolate(f, a, b):
                        break
                    if a == b:
                        return None
                    a, b = realroots.refine(root.poly, a, b)
                else:
                    return None
            # the rest of the open side, beyond m*'s interval, must hold no root of f (a
            # rational m* is an end of that part but not on the open side)
            beyond = (realroots.isolate(f, b, info.hi) if side.s > 0
                      else realroots.isolate(f, info.lo, a))
            if any(r != (root.a, root.a) or root.a != root.b for r in beyond):
                return None
        z0, z1 = side.zone
        got = exact_sign_at(x, p, (z0 + z1) / 2)
        return got or None
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
