"""Exact values as a person reads them: a simplified radical form, else a minimal polynomial.

A :class:`~exactstreet.numbers.algebraic.Real` is the *construction* of a number: the expression
tree the walk built (``sqrt(260) * (1 / sqrt(260))`` and tens of thousands of characters more for
the ratio of one walk).  :func:`canonical` rewrites it, exactly, in one of these forms:

``rational``
    ``p/q`` in lowest terms.
``radicals``
    an element of a tower of square roots, written ``c0 + c1*sqrt(m1) + ...``: a sum of
    rational multiples of products of square roots, with no radical in a denominator.  Square
    roots of rationals are reduced to square roots of square-free integers (``sqrt(260) =
    2*sqrt(65)``); a nested square root ``sqrt(a + b*sqrt(r))`` is denested whenever its norm
    ``a^2 - b^2 r`` is a square of the field below (``sqrt(3 + 2*sqrt(2)) = 1 + sqrt(2)``);
    equal radicands share one radical; a quotient is rationalized by conjugates.
``polynomial``
    when the radical form is longer than the size cap: the minimal polynomial ``P`` of the
    number over the integers and an interval with rational ends holding exactly one root of
    ``P``, that root being the number.
``construction``
    the expression tree itself, when the above ran out of work, met a root other than a square
    root, or the tower was degenerate (a norm that vanishes on a non-zero element); ``note``
    says which.

Based on: `docs/design.md` §2.7 and §2.10 (positions and ratios are nested square roots over
the rationals) and `docs/exact-text.md` (the forms, with examples).  Every step is an identity of
the field (``sqrt(y)^2 = y``, conjugate multiplication, the denesting identity), with every
sign it needs decided exactly by :func:`exactstreet.numbers.algebraic.sign`; so the form denotes the
construction's value.  The polynomial is the product of the conjugates over the tower (an exact
elimination), factored over the integers; the factor and the interval are chosen by exact root
isolation in a certified enclosure of the value (:mod:`exactstreet.numbers.realroots`).

Not a unique normal form: two towers of independent-looking radicals can denote one number
(``sqrt(2 + sqrt(3)) * sqrt(2 - sqrt(3)) = 1`` is found, a relation hidden deeper may not be).
The minimal polynomial and its isolating interval are unique.

Time: exponential in the number of nested radicals in the worst case, hence the work budget
(counted in the tower's coefficient products, not in seconds, so that every machine, loaded or
not, prints the same form of the same number); a run out of budget returns the construction
with a note.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

from .algebraic.real import DIV, LEAF, MUL, NEG, ROOT, SUB, expression_text, is_real
from .algebraic.real import enclosure as _enclosure
from .algebraic.real import sign as _sign
from .algebraic.real import sqrt as _real_sqrt
from .rational import Q, rational_to_str

__all__ = ["DEFAULT_WORK", "DEFAULT_MAX_CHARS", "ExactText", "canonical", "construction_text"]

#: Work units spent on a canonical form before falling back to the construction.  A unit is one
#: product of two tower coefficients, plus one per 2^20 of the product of their sizes in bits
#: (the cost of a big-number product grows with it): counted, not timed, so the form of a number
#: does not depend on the machine or its load (a CPU-second budget printed the randomized
#: ``wide-funnel`` walk's ratio with or without its minimal polynomial depending on the load).
#: About 100,000 units a second on the 2-core machine of docs/testing.md, for small and for
#: 2^64-denominator coefficients alike.
DEFAULT_WORK = 100_000
#: Characters above which the radical form gives way to the minimal polynomial (and that, in
#: turn, to the construction).
DEFAULT_MAX_CHARS = 2000
#: The elimination toward the minimal polynomial stops past this degree (its text would be
#: longer than any radical form seen: degree 128 took 110,905 characters).
MAX_POLY_DEGREE = 64
#: Characters of the construction kept (the rest is cut with "…").
CONSTRUCTION_LIMIT = 100_000


@dataclass(frozen=True)
class ExactText:
    """An exact value as text.

    ``form`` is ``"rational"``, ``"radicals"``, ``"polynomial"`` or ``"construction"``; for
    ``"polynomial"``, ``text`` reads ``root of P in (lo, hi)`` and ``polynomial`` (integer
    coefficients, leading first) and ``interval`` carry the parts; ``complete`` is false when a
    construction was cut at :data:`CONSTRUCTION_LIMIT`; ``note`` says why a simpler form was not
    given."""

    text: str
    form: str
    complete: bool = True
    note: str | None = None
    polynomial: tuple[int, ...] | None = None
    interval: tuple[Any, Any] | None = None

    def json(self) -> dict[str, Any]:
        """The JSON fields: ``exact``, ``exact_form`` and those that apply."""
        out: dict[str, Any] = {"exact": self.text, "exact_form": self.form}
        if self.polynomial is not None:
            out["minimal_polynomial"] = list(self.polynomial)
            out["isolating_interval"] = [_end_text(self.interval[0]),
                                         _end_text(self.interval[1])]
        if not self.complete:
            out["exact_complete"] = False
        if self.note:
            out["exact_note"] = self.note
        return out


def construction_text(x: Any, /, limit: int = CONSTRUCTION_LIMIT) -> ExactText:
    """The expression tree of ``x`` as text, cut at ``limit`` characters."""
    if not is_real(x):
        return ExactText(rational_to_str(Q(x)), "rational")
    text = expression_text(x, limit)
    return ExactText(text, "construction", complete=not text.endswith("…"))


class _GiveUp(Exception):
    """No canonical form within the limits; the message is the note, ``best`` an exact form
    found on the way (printed when shorter than the construction)."""

    def __init__(self, note: str, best: ExactText | None = None) -> None:
        super().__init__(note)
        self.best = best


# -- a tower of square roots ---------------------------------------------------------------------
#
# An element is a dict {monomial: rational}, a monomial a frozenset of atom indices (each atom a
# square root, exponent 0 or 1).  Atom i is sqrt(radicand[i]) with radicand[i] > 0 an element
# over atoms < i, so squaring an atom lowers the tower and every reduction terminates.


_ONE: frozenset[int] = frozenset()


class _Tower:
    def __init__(self, work: int) -> None:
        self.cap = work
        self.work = 0
        self.radicand: list[dict] = []
        self.label: list[str] = []     # how an atom prints
        self.prime: list[int | None] = []  # the integer, for the square root of an integer
        self.by_key: dict[Any, int] = {}
        self.reals: list[Any] = []

    def charge(self, units: int) -> None:
        self.work += units
        if self.work > self.cap:
            raise _GiveUp("the work budget ran out")

    # -- ring operations ----------------------------------------------------------------------

    @staticmethod
    def const(q: Any) -> dict:
        q = Q(q)
        return {_ONE: q} if q else {}

    def add(self, a: dict, b: dict, sgn: int = 1) -> dict:
        out = dict(a)
        for m, c in b.items():
            v = out.get(m, 0) + sgn * c
            if v:
                out[m] = v
            else:
                out.pop(m, None)
        return out

    def scale(self, a: dict, q: Any) -> dict:
        return {m: c * q for m, c in a.items()} if q else {}

    def mul(self, a: dict, b: dict) -> dict:
        out: dict = {}
        for m1, c1 in a.items():
            b1 = _bits(c1)
            for m2, c2 in b.items():
                self.charge(1 + ((b1 * _bits(c2)) >> 20))
                common = m1 & m2
                term = {m1 ^ m2: c1 * c2}
                for i in sorted(common, reverse=True):
                    term = self.mul(term, self.radicand[i])
                for m, c in term.items():
                    v = out.get(m, 0) + c
                    if v:
                        out[m] = v
                    else:
                        out.pop(m, None)
        return out

    @staticmethod
    def top(a: dict) -> int:
        return max((max(m) for m in a if m), default=-1)

    @staticmethod
    def split(a: dict, k: int) -> tuple[dict, dict]:
        """``a = lo + hi * atom_k`` with ``lo``, ``hi`` free of atom ``k``."""
        lo: dict = {}
        hi: dict = {}
        for m, c in a.items():
            if k in m:
                hi[m - {k}] = c
            else:
                lo[m] = c
        return lo, hi

    def conj(self, a: dict, k: int) -> dict:
        return {m: (-c if k in m else c) for m, c in a.items()}

    def inv(self, a: dict) -> dict:
        if not a:
            raise ZeroDivisionError("division by zero in the tower")
        k = self.top(a)
        if k < 0:
            return self.const(1 / a[_ONE])
        c = self.conj(a, k)
        norm = self.mul(a, c)  # free of atom k: (lo + hi r)(lo - hi r) = lo^2 - hi^2 r^2
        if not norm:
            # a != 0 (it was checked before it divided) but a conjugate vanishes: the tower is
            # degenerate, i.e. atom k already lies in the field below
            raise _GiveUp("a degenerate tower (a radical already in the field below)")
        return self.mul(c, self.inv(norm))

    # -- exact signs --------------------------------------------------------------------------

    def real(self, a: dict) -> Any:
        total: Any = Q(0)
        for m, c in sorted(a.items(), key=lambda t: sorted(t[0])):
            term: Any = c
            for i in sorted(m):
                term = term * self.atom_real(i)
            total = total + term
        return total

    def atom_real(self, i: int) -> Any:
        while len(self.reals) <= i:
            self.reals.append(None)
        if self.reals[i] is None:
            self.reals[i] = _real_sqrt(self.real(self.radicand[i]))
        return self.reals[i]

    def sign(self, a: dict) -> int:
        if not a:
            return 0
        if self.top(a) < 0:
            q = a[_ONE]
            return (q > 0) - (q < 0)
        return _sign(self.real(a))

    # -- square roots -------------------------------------------------------------------------

    def _atom(self, key: Any, radicand: dict, label: str, prime: int | None) -> dict:
        i = self.by_key.get(key)
        if i is None:
            i = len(self.radicand)
            self.radicand.append(radicand)
            self.label.append(label)
            self.prime.append(prime)
            self.by_key[key] = i
        return {frozenset((i,)): Q(1)}

    def sqrt_rational(self, q: Any) -> dict:
        """``sqrt(q)``, ``q >= 0``: ``k/d * prod sqrt(p)`` over the primes ``p`` of the square-free
        part (a large factor that trial division does not split stays one radical)."""
        q = Q(q)
        if q == 0:
            return {}
        n = int(q.numerator) * int(q.denominator)
        coef = Q(1, int(q.denominator))
        out = self.const(1)
        for p, e in _factor(n):
            coef *= Q(p) ** (e // 2)
            if e % 2:
                out = self.mul(out, self._atom(("int", p), self.const(p), str(p), p))
        return self.scale(out, coef)

    def sqrt_in_field(self, y: dict) -> dict | None:
        """The non-negative square root of ``y >= 0`` when it lies in the tower's field as built,
        else ``None``."""
        if not y:
            return {}
        k = self.top(y)
        if k < 0:
            q = y[_ONE]
            num, den = _isqrt_exact(int(q.numerator)), _isqrt_exact(int(q.denominator))
            return None if num is None or den is None else self.const(Q(num, den))
        lo, hi = self.split(y, k)
        r = self.radicand[k]
        # (u + v sqrt(r))^2 = y  <=>  u^2 + v^2 r = lo, 2 u v = hi; so u^2 = (lo +- s) / 2 with
        # s^2 = lo^2 - hi^2 r (all in the field below atom k)
        s = self.sqrt_in_field(self.add(self.mul(lo, lo), self.mul(self.mul(hi, hi), r), -1))
        if s is None:
            return None
        for sgn in (1, -1):
            u = self.sqrt_in_field(self.scale(self.add(lo, s, sgn), Q(1, 2)))
            if u:
                v = self.mul(hi, self.inv(self.scale(u, 2)))
                w = self.add(u, self.mul(v, {frozenset((k,)): Q(1)}))
                return w if self.sign(w) >= 0 else self.scale(w, -1)
        return None

    def sqrt(self, y: dict) -> dict:
        """The square root of ``y > 0`` (its sign decided when it was built)."""
        if self.top(y) < 0:
            return self.sqrt_rational(y.get(_ONE, Q(0)))
        exact = self.sqrt_in_field(y)
        if exact is not None:
            return exact
        k = self.top(y)
        lo, hi = self.split(y, k)
        r = self.radicand[k]
        s = self.sqrt_in_field(self.add(self.mul(lo, lo), self.mul(self.mul(hi, hi), r), -1))
        if s is not None and self.sign(lo) > 0:
            # sqrt(lo + hi sqrt(r)) = sqrt((lo + s)/2) + sgn(hi) sqrt((lo - s)/2): both radicands
            # are >= 0 (their product is hi^2 r / 4 >= 0 and their sum lo > 0), and squaring
            # gives lo + 2 sgn(hi) sqrt(hi^2 r / 4) = lo + hi sqrt(r)
            p = self.sqrt(self.scale(self.add(lo, s), Q(1, 2)))
            qq = self.scale(self.add(lo, s, -1), Q(1, 2))
            q = self.sqrt(qq) if qq else {}
            return self.add(p, q, self.sign(hi))
        # a new radical over a primitive radicand: y = c * y' with y' of coprime integer
        # coefficients and a positive constant-or-leading term, so equal radicands meet
        c = _content(y)
        prim = self.scale(y, 1 / c)
        key = ("nested", tuple(sorted(((tuple(sorted(m)), v) for m, v in prim.items()))))
        atom = self._atom(key, prim, "", None)
        return self.mul(self.sqrt_rational(c), atom)

    # -- text ---------------------------------------------------------------------------------

    def named_text(self, a: dict) -> str:
        """``a`` with each nested radical named once: ``... where r1 = sqrt(...), r2 = ...``."""
        used: set[int] = set()
        stack = [m for m in a]
        while stack:
            for i in stack.pop():
                if self.prime[i] is None and i not in used:
                    used.add(i)
                    stack.extend(self.radicand[i])
        if not used:
            return self.text(a)
        names = {i: f"r{n}" for n, i in enumerate(sorted(used), 1)}
        defs = ", ".join(f"{names[i]} = sqrt({self.text(self.radicand[i], names)})"
                         for i in sorted(used))
        return f"{self.text(a, names)} where {defs}"

    def text(self, a: dict, names: dict[int, str] | None = None) -> str:
        if not a:
            return "0"
        terms = sorted(a.items(), key=lambda t: self._order(t[0]))
        out = []
        for n, (m, c) in enumerate(terms):
            rad = self.monomial_text(m, names)
            neg = c < 0
            mag = -c if neg else c
            if not rad:
                body = rational_to_str(mag)
            elif mag == 1:
                body = rad
            elif mag.denominator == 1:
                body = f"{rational_to_str(mag)}*{rad}"
            else:
                body = f"{int(mag.numerator)}*{rad}/{int(mag.denominator)}" \
                    if mag.numerator != 1 else f"{rad}/{int(mag.denominator)}"
            if n == 0:
                out.append(f"-{body}" if neg else body)
            else:
                out.append(f" - {body}" if neg else f" + {body}")
        return "".join(out)

    def radicand_text(self, i: int) -> str:
        # cached: the text of a nested radicand is asked for by every term that holds it
        cache = self.__dict__.setdefault("_radicand_text", {})
        if i not in cache:
            cache[i] = self.text(self.radicand[i])
        return cache[i]

    def _order(self, m: frozenset[int]) -> tuple:
        # independent of the order the atoms were met in: by the number of nested radicals,
        # the integer under the square root, then the nested radicands' texts
        ints = 1
        for i in m:
            ints *= self.prime[i] or 1
        nested = sorted(self.radicand_text(i) for i in m if self.prime[i] is None)
        return (len(nested), ints, nested)

    def monomial_text(self, m: frozenset[int], names: dict[int, str] | None = None) -> str:
        ints = 1
        nested = []
        for i in sorted(m):
            if self.prime[i] is not None:
                ints *= self.prime[i]
            elif names:
                nested.append(names[i])
            else:
                nested.append(f"sqrt({self.radicand_text(i)})")
        parts = ([f"sqrt({ints})"] if ints > 1 else []) + nested
        return "*".join(parts)


def _bits(c: Any) -> int:
    return c.numerator.bit_length() + c.denominator.bit_length()


def _isqrt_exact(n: int) -> int | None:
    from math import isqrt

    if n < 0:
        return None
    r = isqrt(n)
    return r if r * r == n else None


def _factor(n: int) -> list[tuple[int, int]]:
    """Prime powers of ``n >= 1`` for the primes below 10^5, in increasing order; a cofactor left
    over is kept whole (a square cofactor is split as such), which keeps the radical correct if
    not minimal.  The primes dividing ``n`` are those of ``gcd(n, primorial)``, so a large ``n``
    (the 2^64 denominators of the randomized draws) costs one gcd, not 9,592 trial divisions;
    ``tests/test_exact_text.py`` compares it with plain trial division."""
    from math import gcd

    out = []
    g = gcd(n, _primorial())
    if g > 1:
        for p in _small_primes():
            if g % p == 0:
                e = 0
                while n % p == 0:
                    n //= p
                    e += 1
                out.append((p, e))
                g //= p
                if g == 1:
                    break
    if n > 1:
        r = _isqrt_exact(n)
        out.append((r, 2) if r is not None else (n, 1))
    return out


_PRIMES: list[Any] = []


def _small_primes() -> list[int]:
    """The primes below 10^5 (a sieve, once)."""
    if not _PRIMES:
        limit = 100_000
        sieve = bytearray([1]) * limit
        sieve[0:2] = b"\x00\x00"
        for p in range(2, 317):
            if sieve[p]:
                sieve[p * p::p] = bytearray(len(range(p * p, limit, p)))
        primes = [p for p in range(limit) if sieve[p]]
        product = 1
        for p in primes:
            product *= p
        _PRIMES.extend([primes, product])
    return _PRIMES[0]


def _primorial() -> int:
    _small_primes()
    return _PRIMES[1]


def _content(a: dict) -> Any:
    """The positive rational ``c`` with ``a / c`` of coprime integer coefficients."""
    from math import gcd, lcm

    dens = 1
    for c in a.values():
        dens = lcm(dens, int(c.denominator))
    nums = 0
    for c in a.values():
        nums = gcd(nums, int(c.numerator) * (dens // int(c.denominator)))
    return Q(abs(nums), dens)


# -- from the construction -----------------------------------------------------------------------


def _to_tower(x: Any, tower: _Tower) -> dict:
    from .algebraic.real import postorder

    memo: dict[int, dict] = {}
    for n in postorder(x):
        op = n._op
        if op == LEAF:
            e = tower.const(n._q)
        elif op == NEG:
            e = tower.scale(memo[id(n._args[0])], -1)
        elif op == ROOT:
            if n._k != 2:
                raise _GiveUp(f"a root of index {n._k} (only square roots are simplified)")
            e = tower.sqrt(memo[id(n._args[0])])
        elif op > ROOT:
            raise _GiveUp("a parameter in the expression")
        else:
            a, b = memo[id(n._args[0])], memo[id(n._args[1])]
            if op == MUL:
                e = tower.mul(a, b)
            elif op == DIV:
                e = tower.mul(a, tower.inv(b))
            else:
                e = tower.add(a, b, -1 if op == SUB else 1)
        memo[id(n)] = e
    return memo[id(x)]


def _minimal_polynomial(tower: _Tower, a: dict, x: Any) -> tuple[tuple[int, ...], Any, Any]:
    """The minimal polynomial of the value ``x`` of ``a`` and an isolating interval.

    ``prod (X - conjugates of a)`` over the tower, eliminating atoms from the top down, has
    rational coefficients and ``x`` among its roots; of its irreducible factors over Z the one
    with a root in a certified enclosure of ``x`` (refined until exactly one root of one factor
    is left in it) is the minimal polynomial."""
    import flint

    from .realroots import isolate

    # a polynomial in X: list of tower elements, constant term first
    poly = [tower.scale(a, -1), tower.const(1)]
    for k in range(len(tower.radicand) - 1, -1, -1):
        if not any(k in m for c in poly for m in c):
            continue
        if 2 * (len(poly) - 1) > MAX_POLY_DEGREE:
            raise _GiveUp(f"its degree would pass {MAX_POLY_DEGREE}")
        other = [tower.conj(c, k) for c in poly]
        prod: list[dict] = [{} for _ in range(len(poly) + len(other) - 1)]
        for i, c1 in enumerate(poly):
            for j, c2 in enumerate(other):
                prod[i + j] = tower.add(prod[i + j], tower.mul(c1, c2))
        poly = prod
    coeffs = [c.get(_ONE, Q(0)) for c in poly]
    if any(tower.top(c) >= 0 for c in poly):  # pragma: no cover - the product is symmetric
        raise _GiveUp("the elimination left a radical")
    den = 1
    for c in coeffs:
        den = den * int(c.denominator) // _gcd(den, int(c.denominator))
    ipoly = flint.fmpz_poly([int(c * den) for c in coeffs])
    factors = [f for f, _ in ipoly.factor()[1]]
    prec = 32
    while True:
        tower.charge(prec)  # one enclosure of the construction, at rising precision
        lo, hi = _enclosure(x, prec)
        hits = [(f, iv) for f in factors for iv in isolate(flint.fmpq_poly(f), lo, hi)]
        if len(hits) == 1:
            f, (a_, b_) = hits[0]
            c = [int(v) for v in reversed(f.coeffs())]
            if c[0] < 0:
                c = [-v for v in c]
            return tuple(c), *_short_interval(flint.fmpq_poly(f), a_, b_)
        prec *= 2


def _short_interval(f: Any, a: Any, b: Any) -> tuple[Any, Any]:
    """An interval with decimal ends around the isolating ``(a, b)`` of a root of ``f`` that
    still holds that root only: the widest ``(floor(a 10^k), ceil(b 10^k)) / 10^k``, ``k`` rising,
    on which exact isolation finds one root of ``f`` and neither end is a root."""
    from .realroots import isolate, sign_at

    if a == b:
        return a, b
    k = 0
    while True:
        scale = Q(10) ** k
        lo = Q(_floor(a * scale)) / scale
        hi = -Q(_floor(-b * scale)) / scale
        if sign_at(f, lo) and sign_at(f, hi) and len(isolate(f, lo, hi)) == 1:
            return lo, hi
        k += 1


def _floor(q: Any) -> int:
    return int(q.numerator) // int(q.denominator)


def _end_text(q: Any) -> str:
    """A rational as an exact decimal when its denominator divides a power of 10."""
    q = Q(q)
    den = int(q.denominator)
    k = 0
    while den % 10 ** k:
        if k > 60 or (10 ** k) % den == 0:
            break
        k += 1
    if (10 ** k) % den:
        return rational_to_str(q)
    num = int(q.numerator) * (10 ** k // den)
    neg, num = num < 0, abs(num)
    whole, frac = divmod(num, 10 ** k)
    text = f"{whole}.{frac:0{k}d}" if k else str(whole)
    return ("-" if neg else "") + text


def _gcd(a: int, b: int) -> int:
    from math import gcd

    return gcd(a, b)


def _poly_text(c: tuple[int, ...]) -> str:
    n = len(c) - 1
    out = []
    for i, v in enumerate(c):
        if v == 0:
            continue
        e = n - i
        mag = abs(v)
        x = "" if e == 0 else "x" if e == 1 else f"x^{e}"
        body = str(mag) if not x else x if mag == 1 else f"{mag}*{x}"
        out.append((" - " if v < 0 else " + ") + body if out else ("-" if v < 0 else "") + body)
    return "".join(out)


def canonical(x: Any, /, *, work: int = DEFAULT_WORK,
              max_chars: int = DEFAULT_MAX_CHARS) -> ExactText:
    """The simplest exact text of ``x`` found within ``work`` units (:data:`DEFAULT_WORK`; the
    module docstring gives the forms).

    >>> from exactstreet.numbers.algebraic import sqrt
    >>> canonical(sqrt(260) * (1 / sqrt(260))).text
    '1'
    >>> canonical(sqrt(3 + 2 * sqrt(2))).text
    '1 + sqrt(2)'
    >>> canonical(1 / (1 + sqrt(2))).text
    '-1 + sqrt(2)'
    """
    if not is_real(x):
        return ExactText(rational_to_str(Q(x)), "rational")
    # the same number object is printed many times (a stop is in the path, its move and its
    # events); the form is a function of the construction and the two limits (work is counted,
    # not timed), so the last forms are kept by identity, the object held so its id stays its own
    key = (id(x), work, max_chars)
    hit = _RECENT.get(key)
    if hit is not None and hit[0] is x:
        _RECENT.move_to_end(key)
        return hit[1]
    got = _canonical(x, work, max_chars)
    _RECENT[key] = (x, got)
    if len(_RECENT) > _RECENT_SIZE:
        _RECENT.popitem(last=False)
    return got


#: The last forms computed, by the identity of the number (see :func:`canonical`).
_RECENT: OrderedDict[tuple[int, int, int], tuple[Any, ExactText]] = OrderedDict()
_RECENT_SIZE = 512


def _canonical(x: Any, work: int, max_chars: int) -> ExactText:
    tower = _Tower(work)
    try:
        a = _to_tower(x, tower)
        # a certified cross-check of the identities used (never a decision: it can only
        # refuse a form, and a refusal means a bug here)
        lo1, hi1 = _enclosure(tower.real(a), 128)
        lo2, hi2 = _enclosure(x, 128)
        if hi1 < lo2 or hi2 < lo1:  # pragma: no cover - a bug in this module
            raise _GiveUp("the simplified form failed its enclosure check (a bug: report it)")
        if tower.top(a) < 0:
            return ExactText(rational_to_str(a.get(_ONE, Q(0))), "rational")
        text = tower.text(a)
        if len(text) > max_chars:
            text = tower.named_text(a)
        if len(text) <= max_chars:
            return ExactText(text, "radicals")
        try:
            poly, lo, hi = _minimal_polynomial(tower, a, x)
        except _GiveUp as exc:
            raise _GiveUp(f"the radical form has {len(text)} characters, over the cap of "
                          f"{max_chars}, and no minimal polynomial: {exc}",
                          best=ExactText(text, "radicals")) from None
        if lo == hi:  # pragma: no cover - a rational value has a rational tower form
            return ExactText(rational_to_str(lo), "rational")
        ptext = f"root of {_poly_text(poly)} in ({_end_text(lo)}, {_end_text(hi)})"
        if len(ptext) <= max_chars:
            return ExactText(ptext, "polynomial", polynomial=poly, interval=(lo, hi))
        built = construction_text(x)
        over = (f"no form within {max_chars} characters (radicals {len(text)}, minimal "
                f"polynomial of degree {len(poly) - 1} {len(ptext)}); the shortest is given")
        best = min((len(text), 0), (len(ptext), 1), (len(built.text) + (not built.complete), 2))
        if best[1] == 0:
            return ExactText(text, "radicals", note=over)
        if best[1] == 1:
            return ExactText(ptext, "polynomial", polynomial=poly, interval=(lo, hi), note=over)
        return ExactText(built.text, "construction", complete=built.complete, note=over)
    except _GiveUp as exc:
        note = str(exc)
        built = construction_text(x)
        if exc.best is not None and len(exc.best.text) < len(built.text) + (not built.complete):
            return ExactText(exc.best.text, exc.best.form, note=note)
        return ExactText(built.text, "construction", complete=built.complete,
                         note=f"no simpler form given: {note}")
    except RecursionError:  # pragma: no cover - a tower deeper than Python's stack
        note = "the tower is too deep"
    except ZeroDivisionError:  # pragma: no cover - the construction divided by a non-zero
        note = "a divisor vanished in the tower (a bug: report it)"
    built = construction_text(x)
    return ExactText(built.text, "construction", complete=built.complete,
                     note=f"no simpler form given: {note}")
