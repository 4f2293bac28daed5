"""The reference of the formal route's ring (:func:`exactstreet.numbers.algebraic.routes.
_formal_fraction`): the pure-Python ring it replaced, polynomials as dicts monomial -> int over
interned radical atoms (a monomial a sorted tuple of atom indices, with repetition), reduced by
``r**k = N_a / D_a``.  The production ring computes the same quotients with python-flint's
``fmpz_mpoly``; ``tests/test_formal_ring.py::test_alternatives_formal_ring_*`` compares the two
(equal numerators and denominators, the same budget outcome).  The budgets are read from
:mod:`~exactstreet.numbers.algebraic.routes` at call time, so a test that lowers them lowers both.
"""

from __future__ import annotations

import math
from typing import Any

from exactstreet.numbers.algebraic import routes
from exactstreet.numbers.algebraic.real import (
    ADD,
    LEAF,
    MUL,
    NEG,
    PARAM,
    ROOT,
    SUB,
    Real,
    postorder,
)
from exactstreet.numbers.algebraic.tower import square_free_small
from exactstreet.numbers.rational import Q

_Mono = tuple  # sorted atom indices, with repetition (the exponents)
_ONE: dict[Any, Any] = {(): 1}


class _FormalBudget(Exception):  # noqa: N818 - internal control flow, never escapes
    """The expansion exceeded :data:`FORMAL_MAX_WORK` or :data:`FORMAL_MAX_POLY_TERMS`."""


def _add_term(f: dict, m: Any, c: Any) -> None:
    """``f += c * m`` in place, a zero coefficient removed (polynomials stay canonical)."""
    v = f.get(m, 0) + c
    if v:
        f[m] = v
    else:
        f.pop(m, None)


def _mono_mul(m1: Any, m2: Any) -> Any:
    """The product of two monomials (sorted atom multisets)."""
    return tuple(sorted(m1 + m2)) if m1 and m2 else m1 or m2


def _capped(f: dict) -> dict:
    if len(f) > routes.FORMAL_MAX_POLY_TERMS:
        raise _FormalBudget
    return f


class _FormalRing:
    """Quotients of polynomials over Z in interned radical atoms, reduced by ``r**k = N_a/D_a``.

    A polynomial is a dict monomial -> non-zero int; a quotient a pair ``(N, D)`` without
    common integer content and with ``D``'s first coefficient (monomials sorted) positive, so
    that equal quotients of one shape compare equal."""

    def __init__(self) -> None:
        self.intern: dict[Any, int] = {}
        self.index: list[int] = []  # atom -> its root index k
        self.radicand: list[tuple[dict, dict]] = []  # atom -> (N_a, D_a), reduced
        self.rational: list[bool] = []  # atom -> whether its radicand is rational
        self.work = 0

    def _spend(self, n: int) -> None:
        self.work += n
        if self.work > routes.FORMAL_MAX_WORK:
            raise _FormalBudget

    def add(self, p: dict, q: dict, sgn: int = 1) -> dict:
        self._spend(len(q))
        f = dict(p)
        for m, c in q.items():
            _add_term(f, m, c if sgn > 0 else -c)
        return _capped(f)

    def mul(self, p: dict, q: dict) -> dict:
        if p is _ONE:
            return q
        if q is _ONE:
            return p
        self._spend(len(p) * len(q))
        f: dict = {}
        for m1, c1 in p.items():
            for m2, c2 in q.items():
                _add_term(f, _mono_mul(m1, m2), c1 * c2)
        return _capped(f)

    def power(self, p: dict, e: int) -> dict:
        out = _ONE
        for _ in range(e):
            out = self.mul(out, p)
        return out

    def _lower(self, p: dict, t: int) -> tuple[dict, int]:
        """``(P', q)`` with ``p = P' / D_t**q`` and ``t``'s exponents in ``P'`` below its index
        (``p = sum c m' (N_t/D_t)**q_m``; ``N_t, D_t`` involve older atoms only)."""
        if not p:
            return p, 0
        k = self.index[t]
        na, da = self.radicand[t]
        split = []
        for m, c in p.items():
            e = m.count(t)
            if e >= k:
                rest = list(m)
                for _ in range(e // k * k):
                    rest.remove(t)
                split.append((e // k, tuple(rest), c))
            else:
                split.append((0, m, c))
        qmax = max(q for q, _, _ in split)
        self._spend(len(split))
        factors: dict[int, dict] = {}
        out: dict = {}
        for q, m, c in split:
            factor = factors.get(q)
            if factor is None:
                factor = factors[q] = self.mul(self.power(na, q), self.power(da, qmax - q))
            self._spend(len(factor))
            for m2, c2 in factor.items():  # out += c m factor, in place
                _add_term(out, _mono_mul(m, m2), c * c2)
        return _capped(out), qmax

    def reduce(self, n: dict, d: dict) -> tuple[dict, dict]:
        """The quotient ``n / d`` with every atom's exponent below its index, and integer
        coefficients without common content, ``d``'s first one positive.

        Atoms are lowered from the newest down: lowering ``t`` multiplies by polynomials in
        older atoms only, so ``t`` never comes back in excess and the loop ends."""
        while n:
            top = -1
            for p in (n, d):
                for m in p:
                    for t in m:
                        if t > top and m.count(t) >= self.index[t]:
                            top = t
            if top < 0:
                break
            n, qn = self._lower(n, top)
            d, qd = self._lower(d, top)
            da = self.radicand[top][1]
            # (n / D**qn) / (d / D**qd) = n D**qd / (d D**qn): cancel the common power
            if qn > qd:
                d = self.mul(d, self.power(da, qn - qd))
            elif qd > qn:
                n = self.mul(n, self.power(da, qd - qn))
        if not n:
            return {}, _ONE
        if not d:  # pragma: no cover - impossible: d's value is not 0 (defensive: give up)
            raise _FormalBudget
        if len(d) == 1:
            (m,) = d
            if m and all(self.rational[t] for t in m):
                # rationalise a monomial denominator of roots of rationals: times
                # prod t**(k - e) it becomes a rational (cheaper sums later)
                extra = tuple(sorted(t for t in set(m)
                                     for _ in range(-m.count(t) % self.index[t])))
                return self.reduce(self.mul(n, {extra: 1}), self.mul(d, {extra: 1}))
        # integer coefficients without common content, d's first one positive
        g = 0
        for p in (n, d):
            for v in p.values():
                g = math.gcd(g, v)
                if g == 1:
                    break
        if d[min(d)] < 0:
            g = -g
        if g != 1:
            n = {m: v // g for m, v in n.items()}
            d = {m: v // g for m, v in d.items()}
        if n == d:
            return _ONE, _ONE
        if d == _ONE:
            d = _ONE
        return n, d

    def free(self, key: Any) -> tuple[dict, dict]:
        """A free atom (a parameter): no relation, never lowered."""
        t = self.intern.get(key)
        if t is None:
            t = self.intern[key] = len(self.index)
            self.index.append(1 << 62)
            self.radicand.append((_ONE, _ONE))
            self.rational.append(False)
        return {(t,): 1}, _ONE

    def atom(self, k: int, n: dict, d: dict) -> tuple[dict, dict]:
        """The quotient of the real ``k``-th root of ``n / d`` (a positive value)."""
        if all(not m for m in n) and all(not m for m in d):
            # a rational radicand a/b: root_k(a/b) = root_k(a b**(k-1)) / b, small squares out
            a = Q(n[()], d[()])
            num, den = int(a.numerator), int(a.denominator)
            m, s = num * den ** (k - 1), 1
            if k == 2:
                s, core, rest = square_free_small(m)
                m = core * rest
            if m == 1:
                return self.reduce({(): s}, {(): den})
            key: Any = (k, m)
            n, d = {(): m}, _ONE
        else:
            # equal radicand quotients (same shape) have equal values, hence equal roots
            key, s, den = (k, frozenset(n.items()), frozenset(d.items())), 1, 1
        t = self.intern.get(key)
        if t is None:
            t = self.intern[key] = len(self.index)
            self.index.append(k)
            self.radicand.append((n, d))
            self.rational.append(type(key[1]) is int)
        return self.reduce({(t,): s}, {(): den})


def formal_fraction_reference(x: Real, params: bool = False, stats: dict | None = None
                              ) -> tuple[dict, dict] | None:
    """``(N, D)`` with ``x = N / D`` over the radical atoms (``routes``' section comment), or
    None beyond ``FORMAL_MAX_WORK`` / ``FORMAL_MAX_POLY_TERMS``, or when ``x`` depends on a
    parameter and ``params`` is false.  ``stats``, when given, receives the work spent
    (``"work"``) and the atoms' count (``"atoms"``)."""
    ring = _FormalRing()
    if stats is not None:
        stats["work"], stats["atoms"] = 0, 0
    forms: dict[int, tuple[dict, dict]] = {}
    try:
        for n in postorder(x):
            op = n._op
            if op == LEAF:
                num, den = int(n._q.numerator), int(n._q.denominator)
                f = ({(): num} if num else {}), ({(): den} if den != 1 else _ONE)
            elif op == PARAM:
                if not params:
                    return None  # parameter-dependent signs are decided by pieces
                f = ring.free(("p", n._q.ident))
            elif op == ROOT:
                f = ring.atom(n._k, *forms[id(n._args[0])])
            elif op == NEG:
                na, da = forms[id(n._args[0])]
                f = {m: -c for m, c in na.items()}, da
            else:
                (na, da), (nb, db) = forms[id(n._args[0])], forms[id(n._args[1])]
                if op in (ADD, SUB):
                    sgn = 1 if op == ADD else -1
                    if da == db:
                        f = ring.reduce(ring.add(na, nb, sgn), da)
                    else:
                        f = ring.reduce(ring.add(ring.mul(na, db), ring.mul(nb, da), sgn),
                                        ring.mul(da, db))
                elif op == MUL:
                    f = ring.reduce(ring.mul(na, nb), ring.mul(da, db))
                else:
                    if not nb:  # pragma: no cover - a divisor was decided non-zero
                        return None
                    f = ring.reduce(ring.mul(na, db), ring.mul(da, nb))
            forms[id(n)] = f
    except _FormalBudget:
        return None
    finally:
        if stats is not None:
            stats["work"], stats["atoms"] = ring.work, len(ring.index)
    return forms[id(x)]


