"""The exact routes of a sign decision of a constant :class:`~.real.Real`: the linear route
(Q-linear combinations of square roots of rationals), the formal route (a quotient of polynomials in
the radicals) and the sympy route (minimal polynomial).
"""

from __future__ import annotations

import math
from typing import Any

import flint

from ...errors import UndecidedError
from ..rational import Q
from .real import (
    ADD,
    LEAF,
    MAX_PRECISION,
    MUL,
    NEG,
    PARAM,
    ROOT,
    START_PRECISION,
    SUB,
    Real,
    SignDecision,
    ball_interval,
    bound_info,
    collapse_to_zero,
    eval_ball,
    int_root,
    postorder,
    structure_key,
)
from .tower import square_free_small, tower_zero

__all__ = [
    "FORMAL_MAX_POLY_TERMS",
    "FORMAL_MAX_WORK",
    "FORMAL_MIN_BITS",
    "LINEAR_MAX_TERMS",
    "LINEAR_MAX_TESTS",
    "SYMPY_MAX_DEGREE",
    "SYMPY_MAX_NODES",
]

#: The sympy route is tried only when the degree bound ``D`` is at most this ...
SYMPY_MAX_DEGREE = 16
#: ... and the expression has at most this many distinct nodes (sympy has no time-out).
SYMPY_MAX_NODES = 40
# -- the linear route: Q-linear combinations of square roots of rationals ----------------------

#: Largest number of terms, and of pairwise square tests, the linear route accepts.
LINEAR_MAX_TERMS = 1 << 14
LINEAR_MAX_TESTS = 1 << 20


def _linear_form(x: Real) -> dict[int, Any] | None:
    """``x`` as ``sum c_m * sqrt(m)`` over positive integers ``m`` (``m = 1``: the rational
    part), when ``x`` is built from rationals, square roots of rationals, ``+ -``, and ``*``
    and ``/`` by rationals or (``*``) by such forms; else None."""
    forms: dict[int, dict[int, Any]] = {}
    for n in postorder(x):
        op = n._op
        if op == LEAF:
            f = {1: n._q} if n._q else {}
        elif op == ROOT:
            a = n._args[0]
            if n._k != 2 or a._op != LEAF:
                return None
            num, den = int(a._q.numerator), int(a._q.denominator)
            f = {num * den: Q(1, den)}  # sqrt(num/den) = sqrt(num*den)/den
        else:
            fa = forms[id(n._args[0])]
            if op == NEG:
                f = {m: -c for m, c in fa.items()}
            elif op in (ADD, SUB):
                f = dict(fa)
                sgn = 1 if op == ADD else -1
                for m, c in forms[id(n._args[1])].items():
                    f[m] = f.get(m, 0) + sgn * c
            elif op == MUL:
                fb = forms[id(n._args[1])]
                if len(fa) * len(fb) > LINEAR_MAX_TERMS:
                    return None
                f = {}
                for m1, c1 in fa.items():
                    for m2, c2 in fb.items():
                        # sqrt(m1)*sqrt(m2) = g*sqrt(m1*m2/g**2) with g = gcd(m1, m2)
                        g = math.gcd(m1, m2)
                        m = (m1 // g) * (m2 // g)
                        f[m] = f.get(m, 0) + c1 * c2 * g
            else:
                fb = forms[id(n._args[1])]
                if len(fb) != 1 or 1 not in fb:
                    return None  # division by an irrational
                inv = 1 / Q(fb[1])
                f = {m: c * inv for m, c in fa.items()}
            f = {m: c for m, c in f.items() if c}
        if len(f) > LINEAR_MAX_TERMS:
            return None
        forms[id(n)] = f
    return forms[id(x)]


def linear_zero(x: Real) -> bool | None:
    """Whether ``x`` is zero, when it is a linear combination of square roots of rationals.

    Besicovitch (1940): square roots of positive integers no two of which have a square
    ratio are linearly independent over Q.  Grouping the radicands into classes of square
    ratio (``sqrt(m) = (isqrt(m*r)/r) * sqrt(r)`` for ``m*r`` a square) therefore makes the
    combination zero iff every class coefficient is zero.  None: not such a combination, or
    beyond :data:`LINEAR_MAX_TERMS` / :data:`LINEAR_MAX_TESTS`."""
    form = _linear_form(x)
    if form is None:
        return None
    groups: dict[tuple[int, int], list[tuple[int, Any]]] = {}  # (core, rest) -> [(s, c)]
    for m, c in form.items():
        s, core, rest = square_free_small(m)
        groups.setdefault((core, rest), []).append((s, c))
    # sqrt(m) = s*sqrt(core)*sqrt(rest); classes may still merge through rest (large primes)
    by_core: dict[int, list[tuple[int, Any]]] = {}
    for (core, rest), terms in groups.items():
        by_core.setdefault(core, []).append((rest, sum(s * c for s, c in terms)))
    tests = 0
    for items in by_core.values():
        reps: list[list[Any]] = []  # [rest, coefficient of sqrt(core*rest)]
        for rest, c in items:
            for rep in reps:
                tests += 1
                if tests > LINEAR_MAX_TESTS:
                    return None
                r, exact = int_root(rest * rep[0], 2)
                if exact:
                    rep[1] += c * Q(r, rep[0])
                    break
            else:
                reps.append([rest, c])
        if any(rep[1] for rep in reps):
            return False
    return True


# -- the formal route: the value as a quotient of polynomials in its radicals ------------------
#
# Every node ``E`` is written ``E = N / D`` with ``N``, ``D`` polynomials over Q in *atoms*, the
# distinct radical nodes (interned by the form of their radicand), such that substituting the
# atoms' values gives ``E`` exactly and ``D``'s value is not 0.  The steps are identities of real
# numbers: ``a/b + c/d = (ad + cb)/(bd)``, ``(a/b)(c/d) = ac/(bd)``, ``(a/b)/(c/d) = ad/(bc)``
# (``b, d != 0`` by induction, ``c != 0`` since every divisor was decided non-zero when its node
# was built), and for an atom ``r = root_k(N_a / D_a)`` the defining identity ``r**k = N_a / D_a``
# lowers every exponent of ``r`` below ``k`` (``D_a != 0``).  A zero polynomial ``N`` then proves
# ``E = 0``: evaluation at the atoms' values is a ring homomorphism ``Q[atoms] -> R``.  A non-zero
# ``N`` proves nothing (the atoms may be algebraically dependent: ``sqrt(2)*sqrt(3)`` and
# ``sqrt(6)``, or ``sqrt(x*x)`` and ``x``) and the decision falls through to the other routes.

#: Total work (monomial operations) of one formal expansion, and the largest number of terms of
#: one of its polynomials; beyond either the formal route gives up.
FORMAL_MAX_WORK = 1 << 18
FORMAL_MAX_POLY_TERMS = 1 << 12
#: The formal route is tried only for zero tests whose separation bound needs more bits than
#: this: smaller bounds are decided cheaply by a ball at about that precision.
FORMAL_MIN_BITS = 1 << 12

class _FormalBudget(Exception):  # noqa: N818 - internal control flow, never escapes
    """The expansion exceeded :data:`FORMAL_MAX_WORK` or :data:`FORMAL_MAX_POLY_TERMS`."""


class _FormalRing:
    """Quotients of polynomials over Z in interned radical atoms, reduced by ``r**k = N_a/D_a``.

    A polynomial is a python-flint ``fmpz_mpoly`` in ``nvars`` variables, atom ``t`` the
    variable ``t`` (atoms are numbered in the order they are met, so ``nvars``, the number of
    radical and parameter nodes, is enough).  A quotient is a pair ``(N, D)`` without common
    integer content and with ``D``'s *first* coefficient positive (first: the smallest monomial
    when a monomial is read as the sorted tuple of its atoms, :meth:`_first_sign`), so that
    equal quotients of one shape compare equal.

    The ring computes exactly the quotients of the pure-Python dict ring it replaced
    (``tests/reference/formal_ring_reference.py``, compared by
    ``tests/test_formal_ring.py``), with the same budget: every step spends what that ring
    spends (``len(p) * len(q)`` per product, ``len(q)`` per sum, one per term split when a
    power is lowered, ``len(factor)`` per term multiplied by a factor) and caps the same
    polynomials at :data:`FORMAL_MAX_POLY_TERMS`.  The unit ``self.one`` is recognised by
    identity, as that ring's ``_ONE``: a product with it is free, a product with another
    polynomial equal to 1 is not (that ring's budget, kept as it was)."""

    def __init__(self, nvars: int) -> None:
        self.ctx = flint.fmpz_mpoly_ctx.get(("a", max(nvars, 1)), "lex")
        self.gens = self.ctx.gens()
        self.one = self.ctx.constant(1)
        self.intern: dict[Any, int] = {}  # rational radicand (k, m) -> atom
        self.by_shape: dict[Any, list[tuple[Any, Any, int]]] = {}  # other radicands
        self.index: list[int] = []  # atom -> its root index k
        self.radicand: list[tuple[Any, Any]] = []  # atom -> (N_a, D_a), reduced
        self.rational: list[bool] = []  # atom -> whether its radicand is rational
        self.powers: dict[tuple[int, int], list[Any]] = {}  # (atom, 0 | 1) -> [p, p**2, ...]
        self.work = 0

    def _spend(self, n: int) -> None:
        self.work += n
        if self.work > FORMAL_MAX_WORK:
            raise _FormalBudget

    def const(self, c: int) -> Any:
        return self.ctx.constant(c)

    def add(self, p: Any, q: Any, sgn: int = 1) -> Any:
        self._spend(len(q))
        return _capped(p + q if sgn > 0 else p - q)

    def mul(self, p: Any, q: Any) -> Any:
        if p is self.one:
            return q
        if q is self.one:
            return p
        self._spend(len(p) * len(q))
        return _capped(p * q)

    def power(self, p: Any, e: int) -> Any:
        out = self.one
        for _ in range(e):
            out = self.mul(out, p)
        return out

    def _radicand_power(self, t: int, which: int, e: int) -> Any:
        """``power(N_t, e)`` (``which`` 0) or ``power(D_t, e)`` (1), spending what
        :meth:`power` spends; the powers are computed once per atom and reused."""
        base = self.radicand[t][which]
        if e == 0 or base is self.one:
            return self.one
        pw = self.powers.setdefault((t, which), [base])
        nb = len(base)
        for j in range(1, e):
            if j == len(pw):  # computed (and capped) the first time only
                self._spend(len(pw[-1]) * nb)
                pw.append(_capped(pw[-1] * base))
            else:
                self._spend(len(pw[j - 1]) * nb)
        return pw[e - 1]

    def _lower(self, p: Any, t: int) -> tuple[Any, int]:
        """``(P', q)`` with ``p = P' / D_t**q`` and ``t``'s exponents in ``P'`` below its index
        (``p = sum_j P_j t**(j k)`` with ``t``'s degree in ``P_j`` below ``k``, then
        ``P' = sum_j P_j N_t**j D_t**(q - j)``; ``N_t, D_t`` involve older atoms only)."""
        if not p:
            return p, 0
        k = self.index[t]
        qmax = p.degrees()[t] // k
        self._spend(len(p))
        tk = self.gens[t] ** k
        parts = []
        rest = p
        for _ in range(qmax):
            rest, low = divmod(rest, tk)  # by a monomial: the terms t**k does not divide
            parts.append(low)
        parts.append(rest)
        out = self.ctx.constant(0)
        for j, part in enumerate(parts):
            if not part:
                continue
            factor = self.mul(self._radicand_power(t, 0, j),
                              self._radicand_power(t, 1, qmax - j))
            self._spend(len(part) * len(factor))
            out += part * factor
        return _capped(out), qmax

    def _first_sign(self, d: Any) -> int:
        """The sign of ``d``'s coefficient at its smallest monomial, a monomial read as the
        sorted tuple of its atoms (with repetition) and tuples compared as Python compares
        them: the constant term if any; else, with ``v`` the smallest atom of ``d``, the
        smallest among the monomials that hold ``v`` (the others begin with a larger atom),
        which is ``v`` times the smallest monomial of their quotient by ``v``."""
        while True:
            last = len(d) - 1  # the constant term, if any, is the last one (any order)
            if not any(d.monomial(last)):
                return 1 if d.coefficient(last) > 0 else -1
            degs = d.degrees()
            v = next(i for i, e in enumerate(degs) if e > 0)
            d = divmod(d, self.gens[v])[0]

    def reduce(self, n: Any, d: Any) -> tuple[Any, Any]:
        """The quotient ``n / d`` with every atom's exponent below its index, and integer
        coefficients without common content, ``d``'s first one positive.

        Atoms are lowered from the newest down: lowering ``t`` multiplies by polynomials in
        older atoms only, so ``t`` never comes back in excess and the loop ends."""
        index = self.index
        while n:
            top = -1
            dn, dd = n.degrees(), d.degrees()
            for t in range(len(index) - 1, -1, -1):
                if dn[t] >= index[t] or dd[t] >= index[t]:
                    top = t
                    break
            if top < 0:
                break
            n, qn = self._lower(n, top)
            d, qd = self._lower(d, top)
            # (n / D**qn) / (d / D**qd) = n D**qd / (d D**qn): cancel the common power
            if qn > qd:
                d = self.mul(d, self._radicand_power(top, 1, qn - qd))
            elif qd > qn:
                n = self.mul(n, self._radicand_power(top, 1, qd - qn))
        if not n:
            return self.ctx.constant(0), self.one
        if not d:  # pragma: no cover - impossible: d's value is not 0 (defensive: give up)
            raise _FormalBudget
        if len(d) == 1:
            m = d.monomial(0)
            if any(m) and all(self.rational[t] for t, e in enumerate(m) if e):
                # rationalise a monomial denominator of roots of rationals: times
                # prod t**(k - e) it becomes a rational (cheaper sums later)
                extra = self.ctx.term(exp_vec=tuple(-e % index[t] if e else 0
                                                    for t, e in enumerate(m)))
                return self.reduce(self.mul(n, extra), self.mul(d, extra))
        # integer coefficients without common content, d's first one positive
        g = n.content().gcd(d.content())
        if self._first_sign(d) < 0:
            g = -g
        if g != 1:
            n, d = n / g, d / g  # exact
        if n == d:
            return self.one, self.one
        if d.is_one():
            d = self.one
        return n, d

    def free(self, key: Any) -> tuple[Any, Any]:
        """A free atom (a parameter): no relation, never lowered."""
        t = self.intern.get(key)
        if t is None:
            t = self.intern[key] = len(self.index)
            self.index.append(1 << 62)
            self.radicand.append((self.one, self.one))
            self.rational.append(False)
        return self.gens[t], self.one

    def _new_atom(self, k: int, n: Any, d: Any, rational: bool) -> int:
        t = len(self.index)
        self.index.append(k)
        self.radicand.append((n, d))
        self.rational.append(rational)
        return t

    def atom(self, k: int, n: Any, d: Any) -> tuple[Any, Any]:
        """The quotient of the real ``k``-th root of ``n / d`` (a positive value)."""
        if n.is_constant() and d.is_constant():
            # a rational radicand a/b: root_k(a/b) = root_k(a b**(k-1)) / b, small squares out
            a = Q(int(n.coefficient(0)), int(d.coefficient(0)))
            num, den = int(a.numerator), int(a.denominator)
            m, s = num * den ** (k - 1), 1
            if k == 2:
                s, core, rest = square_free_small(m)
                m = core * rest
            if m == 1:
                return self.reduce(self.const(s), self.const(den))
            key = (k, m)
            t = self.intern.get(key)
            if t is None:
                t = self.intern[key] = self._new_atom(k, self.const(m), self.one, True)
            return self.reduce(self.gens[t] * s, self.const(den))
        # equal radicand quotients (same shape) have equal values, hence equal roots
        bucket = self.by_shape.setdefault((k, len(n), len(d), n.degrees(), d.degrees()), [])
        t = next((t2 for n2, d2, t2 in bucket if n2 == n and d2 == d), None)
        if t is None:
            t = self._new_atom(k, n, d, False)
            bucket.append((n, d, t))
        return self.reduce(self.gens[t], self.const(1))


def _capped(f: Any) -> Any:
    if len(f) > FORMAL_MAX_POLY_TERMS:
        raise _FormalBudget
    return f


def _formal_fraction(x: Real, params: bool = False, stats: dict | None = None
                     ) -> tuple[Any, Any] | None:
    """``(N, D)`` (``fmpz_mpoly``) with ``x = N / D`` over the radical atoms (section comment),
    or None beyond :data:`FORMAL_MAX_WORK` / :data:`FORMAL_MAX_POLY_TERMS`, or when ``x``
    depends on a parameter and ``params`` is false (with ``params``, a parameter is a free
    atom: see :func:`formal_zero`).  ``stats``, when given, receives the work spent
    (``"work"``) and the atoms' count (``"atoms"``).  Time: O(``FORMAL_MAX_WORK``) polynomial
    term operations."""
    order = postorder(x)
    ring = _FormalRing(sum(1 for n in order if n._op == ROOT or n._op == PARAM))
    forms: dict[int, tuple[Any, Any]] = {}
    try:
        for n in order:
            op = n._op
            if op == LEAF:
                num, den = int(n._q.numerator), int(n._q.denominator)
                f = ring.const(num), (ring.const(den) if den != 1 else ring.one)
            elif op == PARAM:
                if not params:
                    return None  # parameter-dependent signs are decided by pieces
                f = ring.free(("p", n._q.ident))
            elif op == ROOT:
                f = ring.atom(n._k, *forms[id(n._args[0])])
            elif op == NEG:
                na, da = forms[id(n._args[0])]
                f = -na, da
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


#: Whether the formal route begins with the tower (:func:`formal_tower_zero`).  Off, every sign
#: decision is the one of the quotient ring alone (the formal route as it was, decision for
#: decision); on, a zero can also be proved where the quotient ring was over its budget or its
#: atoms' relations were not enough (``sqrt((a - b)**2)`` with ``a - b`` of known sign), which
#: before was left to the bound route or undecided (docs/scale.md, section 8).
FORMAL_TOWER = True

#: When true, :func:`formal_tower_zero` also expands the quotient ring where the tower proved a
#: zero and appends to :data:`FORMAL_TOWER_ONLY` (the summary of) every zero the ring alone
#: would not have proved: the only decisions the tower can change (tests and benchmarks).
FORMAL_CHECK_RING = False
FORMAL_TOWER_ONLY: list[str] = []

#: Outcomes of :func:`formal_zero` by structure key (:func:`structure_key`): a walk asks the
#: same zero test, rebuilt, at every step.  Equal structure means equal value, so a proof is
#: reused; a failure only skips a route.  Cleared by :func:`clear_zero_cache`.
FORMAL_CACHE: dict[int, bool] = {}


def formal_zero(x: Real, params: bool = False) -> bool:
    """Whether :func:`formal_tower_zero` proves ``x == 0``, or else the numerator of
    :func:`_formal_fraction` is the zero polynomial: a proof that ``x == 0``; ``False`` proves
    nothing.

    ``params``: parameters are free atoms (no relation).  Every step of the expansion is then
    an identity of functions on the whole box — each radicand was decided positive and each
    divisor non-zero over the box when its node was built, so ``r**k = radicand`` and every
    quotient hold at every point, and the denominator ``D`` is non-zero at every point (a
    product of denominators and of divisors' numerators) — so a zero numerator proves ``x``
    identically zero on the box.  This is what decides the coincidences of a parametric walk
    that hold only through a radical's square (two critical lines crossed at one point of a
    step of length ``u * m``)."""
    key = structure_key(x) * 2 + params
    known = FORMAL_CACHE.get(key)
    if known is None:
        known = formal_tower_zero(x)
        if not known:
            f = _formal_fraction(x, params)
            known = f is not None and not f[0]
        if len(FORMAL_CACHE) >= 1 << 12:
            FORMAL_CACHE.clear()
        FORMAL_CACHE[key] = known
    return known


#: Outcomes of :func:`formal_tower_zero` by structure key; cleared with :data:`FORMAL_CACHE`.
TOWER_CACHE: dict[int, bool] = {}


def formal_tower_zero(x: Real) -> bool:
    """:func:`~.tower.tower_zero` (``x`` reduced in the ring of its radicals is 0: a proof
    that ``x == 0``), cached by structure key.  The sign decision asks it before the norm
    route (it is cheap: its values stay as small as the radicals' own), and the quotient ring
    of :func:`formal_zero` after the norm route, where the formal route always was."""
    if not FORMAL_TOWER:
        return False
    key = structure_key(x)
    known = TOWER_CACHE.get(key)
    if known is None:
        known = tower_zero(x)
        if known and FORMAL_CHECK_RING:
            f = _formal_fraction(x)
            if f is None or f[0]:
                FORMAL_TOWER_ONLY.append(x.summary())
        if len(TOWER_CACHE) >= 1 << 12:
            TOWER_CACHE.clear()
        TOWER_CACHE[key] = known
    return known


# -- the sympy route ---------------------------------------------------------------------------


def _to_sympy(x: Real) -> Any:
    import sympy

    memo: dict[int, Any] = {}
    for n in postorder(x):
        op = n._op
        if op == LEAF:
            e = sympy.Rational(int(n._q.numerator), int(n._q.denominator))
        else:
            a = memo[id(n._args[0])]
            if op == NEG:
                e = -a
            elif op == ROOT:
                e = sympy.root(a, n._k)  # principal root of a positive real: the real root
            else:
                b = memo[id(n._args[1])]
                e = a + b if op == ADD else a - b if op == SUB else a * b if op == MUL \
                    else a / b
        memo[id(n)] = e
    return memo[id(x)]


def sympy_sign(x: Real) -> SignDecision | None:
    """Sign from sympy's minimal polynomial ``P`` of ``x``, cross-checked against balls.

    ``deg P == 1`` gives the rational value ``-a0/a1`` (it must lie in the ball).  Otherwise
    ``x`` is irrational, hence non-zero, and (Cauchy's bound applied to the reversed
    polynomial) ``|x| >= |a0| / (|a0| + max |a_i|)``; balls then decide the sign, and a ball
    inside that bound contradicts sympy, which is reported."""
    info = bound_info(x)
    if info.degree > SYMPY_MAX_DEGREE or info.nodes > SYMPY_MAX_NODES:
        return None
    import sympy

    sym = sympy.Symbol("x")
    try:
        poly = sympy.minimal_polynomial(_to_sympy(x), sym, polys=True)
    except (NotImplementedError, ValueError):  # pragma: no cover - sympy gave up
        return None
    coeffs = [int(c) for c in poly.clear_denoms()[1].all_coeffs()]  # leading first
    prec = START_PRECISION
    if len(coeffs) == 2:
        # x is the rational -a0/a1, which must lie in every ball of x
        value = Q(-coeffs[1], coeffs[0])
        iv = ball_interval(eval_ball(x, prec))
        while iv is None and prec < MAX_PRECISION:
            prec *= 2
            iv = ball_interval(eval_ball(x, prec))
        if iv is None or not iv[0] <= value <= iv[1]:
            raise UndecidedError(f"sympy's minimal polynomial {poly.as_expr()} contradicts "
                                 f"the ball at {prec} bits: {x.summary()}")
        if value == 0:
            collapse_to_zero(x)
            return SignDecision(0, "sympy", prec)
        x._sign = 1 if value > 0 else -1
        return SignDecision(x._sign, "sympy", prec)
    a0 = abs(coeffs[-1])
    if a0 == 0:  # pragma: no cover - a minimal polynomial of degree >= 2 has a0 != 0
        return None
    lower = Q(a0, a0 + max(abs(c) for c in coeffs[:-1]))
    while prec <= MAX_PRECISION:
        ball = eval_ball(x, prec)
        if ball > 0 or ball < 0:
            x._sign = 1 if ball > 0 else -1
            return SignDecision(x._sign, "sympy", prec)
        iv = ball_interval(ball)
        if iv is not None and max(-iv[0], iv[1]) < lower:
            raise UndecidedError(f"sympy's minimal polynomial {poly.as_expr()} contradicts "
                                 f"the ball at {prec} bits: {x.summary()}")
        prec *= 2
    return None  # pragma: no cover - the bound above is reached long before MAX_PRECISION
