"""The checker's numbers: exact rationals, expressions with their own interval arithmetic
(:class:`Num`), signs decided at rising precision, and step factors over a box (standard
library only).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

__all__ = [
    "Fail",
    "CheckUndecided",
    "MAX_PRECISION",
    "Num",
    "add",
    "compare_randomized_bound",
    "div",
    "enclosure",
    "ln2_enclosure",
    "mul",
    "parse_rational",
    "root",
    "sign",
    "sqrt",
    "sub",
    "var",
]

#: First and last working precision (bits) of an interval sign decision.
START_PRECISION = 64
MAX_PRECISION = 1 << 12
#: Largest ``k`` of ``root(x, k)`` evaluated by an integer k-th root (powers of 2 use square
#: roots, any size).
MAX_ROOT_INDEX = 4096
class Fail(Exception):
    """A failing step: ``where`` (a JSON path) and why."""

    def __init__(self, where: str, why: str) -> None:
        super().__init__(f"{where}: {why}")


class CheckUndecided(Exception):
    pass


class NeedMore(Exception):
    """An interval operation needs a higher precision (a divisor interval holds 0)."""


class SplitBox(Exception):
    """Over a box (:func:`_box_mode`): a sign of an expression in the step factors is not
    decided at :data:`BOX_PRECISION` bits; the box must be halved (a plain interval bound of a
    function over a box is only as narrow as the box)."""


#: Highest precision (bits) of a sign of a box-dependent expression before the box is halved.
BOX_PRECISION = 256
#: While a box is checked: its precision cap (``None``: not in box mode).
box_cap: list[int | None] = [None]


def var(k: int, lo: Fraction, hi: Fraction) -> Any:
    """The step factor ``m_k`` as a leaf standing for every value of ``[lo, hi]``: expressions
    built on it evaluate to intervals that hold for the whole box (inclusion functions), so a
    sign decided on them is decided for every ``m_k`` of the box."""
    n = Num("var", (), k)
    if lo == hi:
        return Fraction(lo)
    n.lo, n.hi, n.prec, n.dep = Fraction(lo), Fraction(hi), 1 << 62, True
    return n


# -- numbers -------------------------------------------------------------------------------


def parse_rational(text: Any, where: str) -> Fraction:
    """An exact rational from a certificate string: ``"3"``, ``"-7/2"``, ``"0.125"`` (the
    format's only spelling of a number; a JSON number is refused)."""
    if not isinstance(text, str) or not text or len(text) > 4000:
        raise Fail(where, "expected an exact rational string")
    t = text.strip()
    if any(c not in "0123456789+-/." for c in t) or t.count("/") > 1:
        raise Fail(where, f"not an exact rational: {text!r}")
    try:
        q = Fraction(t)
    except (ValueError, ZeroDivisionError):
        raise Fail(where, f"not an exact rational: {text!r}") from None
    return q


class Num:
    """An interval-evaluable expression node (a rational stays a :class:`Fraction`)."""

    __slots__ = ("op", "args", "k", "prec", "lo", "hi", "dep")

    def __init__(self, op: str, args: tuple[Any, ...], k: int = 0) -> None:
        self.op, self.args, self.k = op, args, k
        self.prec, self.lo, self.hi = 0, Fraction(0), Fraction(0)
        #: Whether the node depends on a step-factor variable (``var``: a box parameter).
        self.dep = any(not is_q(a) and a.dep for a in args)

    def __add__(self, o: Any) -> Any:
        return add(self, o)

    def __radd__(self, o: Any) -> Any:
        return add(o, self)

    def __sub__(self, o: Any) -> Any:
        return sub(self, o)

    def __rsub__(self, o: Any) -> Any:
        return sub(o, self)

    def __mul__(self, o: Any) -> Any:
        return mul(self, o)

    def __rmul__(self, o: Any) -> Any:
        return mul(o, self)

    def __truediv__(self, o: Any) -> Any:
        return div(self, o)

    def __rtruediv__(self, o: Any) -> Any:
        return div(o, self)

    def __neg__(self) -> Any:
        return Num("neg", (self,))


def is_q(x: Any) -> bool:
    return isinstance(x, Fraction)


def add(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if is_q(a) and is_q(b):
        return a + b
    if is_q(b) and b == 0:
        return a
    if is_q(a) and a == 0:
        return b
    return Num("+", (_lift(a), _lift(b)))


def sub(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if is_q(a) and is_q(b):
        return a - b
    if a is b:
        return Fraction(0)
    if is_q(b) and b == 0:
        return a
    return Num("-", (_lift(a), _lift(b)))


def mul(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if is_q(a) and is_q(b):
        return a * b
    for x, y in ((a, b), (b, a)):
        if is_q(x):
            if x == 0:
                return Fraction(0)
            if x == 1:
                return y
    return Num("*", (_lift(a), _lift(b)))


def div(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if is_q(b):
        if b == 0:
            raise ZeroDivisionError("division by zero")
        if is_q(a):
            return a / b
        return mul(1 / b, a)
    if sign(b) == 0:  # pragma: no cover - sign() never returns 0 for a Num
        raise ZeroDivisionError("division by zero")
    return Num("/", (_lift(a), b))


def root(a: Any, k: int) -> Any:
    """The real ``k``-th root (``k >= 2``) of ``a >= 0``; exact when ``a`` is a rational power."""
    if is_q(a):
        if a < 0:
            raise ValueError("root of a negative number")
        if a == 0:
            return Fraction(0)
        n, d = _iroot(a.numerator, k), _iroot(a.denominator, k)
        if n ** k == a.numerator and d ** k == a.denominator:
            return Fraction(n, d)
        return Num("root", (a,), k)
    if sign(a) < 0:
        raise ValueError("root of a negative number")
    return Num("root", (a,), k)


def sqrt(a: Any) -> Any:
    return root(a, 2)


def _lift(a: Any) -> Any:
    return Fraction(a) if isinstance(a, int) else a


def _iroot(n: int, k: int) -> int:
    """``floor(n ** (1/k))`` for an integer ``n >= 0`` (Newton's method on integers)."""
    if n < 2:
        return n
    if k >= n.bit_length():  # 1 <= n < 2^k
        return 1
    if k == 2:
        return math.isqrt(n)
    x = 1 << -(-n.bit_length() // k)  # >= the root
    while True:
        y = ((k - 1) * x + n // x ** (k - 1)) // k
        if y >= x:
            break
        x = y
    while x ** k > n:  # pragma: no cover - Newton from above lands on the floor
        x -= 1
    return x


def round_down(q: Fraction, p: int) -> Fraction:
    return Fraction(math.floor(q * (1 << p)), 1 << p)


def round_up(q: Fraction, p: int) -> Fraction:
    return Fraction(math.ceil(q * (1 << p)), 1 << p)


def _root_iv(lo: Fraction, hi: Fraction, k: int, p: int) -> tuple[Fraction, Fraction]:
    if lo < 0:
        if hi < 0 or k % 2 == 0:
            if hi < 0:
                raise ValueError("root of a negative interval")
            lo = Fraction(0)  # the radicand is known >= 0 (decided when the node was built)
    if k & (k - 1) == 0 and k > 2:  # a power of two: repeated square roots
        for _ in range(k.bit_length() - 1):
            lo, hi = _root_iv(lo, hi, 2, p + 4)
        return round_down(lo, p), round_up(hi, p)
    if k > MAX_ROOT_INDEX:
        raise CheckUndecided(f"root index {k} is too large for this checker")
    scale = 1 << (p * k)
    if lo < 0:  # odd k, negative part: the root is odd, so work on -hi..-lo
        a, b = _root_iv(-hi, -lo, k, p) if hi < 0 else (Fraction(0), Fraction(0))
        if hi < 0:
            return -b, -a
        nlo = -Fraction(_iroot(math.ceil(-lo * scale), k) + 1, 1 << p)
        nhi = Fraction(_iroot(math.ceil(hi * scale), k) + 1, 1 << p)
        return nlo, nhi
    r_lo = Fraction(_iroot(math.floor(lo * scale), k), 1 << p)
    r_hi = Fraction(_iroot(math.ceil(hi * scale), k) + 1, 1 << p)
    return r_lo, r_hi


def _op_interval(n: Any, iv: list[tuple[Fraction, Fraction]], p: int
                 ) -> tuple[Fraction, Fraction]:
    """The interval of node ``n`` from its operands' intervals ``iv`` (before the outward
    rounding to the ``2^-p`` grid)."""
    op = n.op
    if op == "+":
        return iv[0][0] + iv[1][0], iv[0][1] + iv[1][1]
    if op == "-":
        return iv[0][0] - iv[1][1], iv[0][1] - iv[1][0]
    if op == "neg":
        return -iv[0][1], -iv[0][0]
    if op == "*":
        c = [a * b for a in iv[0] for b in iv[1]]
        return min(c), max(c)
    if op == "/":
        b0, b1 = iv[1]
        if b0 <= 0 <= b1:
            raise NeedMore
        c = [a / b for a in iv[0] for b in iv[1]]
        return min(c), max(c)
    if op == "root":
        return _root_iv(iv[0][0], iv[0][1], n.k, p)
    raise ValueError(op)  # pragma: no cover - nodes are built by this module only


def _interval(x: Any, p: int) -> tuple[Fraction, Fraction]:
    """An interval ``[lo, hi]`` (Fractions) containing ``x``, computed at grid ``2^-p``."""
    if is_q(x):
        return x, x
    if x.prec >= p:
        return x.lo, x.hi
    # iterative post-order: certificates chain points, so expressions are deep
    stack: list[tuple[Any, bool]] = [(x, False)]
    while stack:
        n, ready = stack.pop()
        if is_q(n) or n.prec >= p:
            continue
        if not ready:
            stack.append((n, True))
            stack.extend((a, False) for a in n.args if not is_q(a) and a.prec < p)
            continue
        iv = [(a, a) if is_q(a) else (a.lo, a.hi) for a in n.args]
        lo, hi = _op_interval(n, iv, p)
        n.lo, n.hi, n.prec = round_down(lo, p), round_up(hi, p), p
    return x.lo, x.hi


def interval_over(x: Any, env: dict[int, tuple[Fraction, Fraction]], p: int
                  ) -> tuple[Fraction, Fraction]:
    """An interval holding ``x`` for every value of its variables in ``env`` (``k -> [lo,
    hi]``, a sub-box of the box ``x`` was built and decided on), at grid ``2^-p``; a fresh
    evaluation that ignores (and leaves alone) the nodes' cached intervals.  Raises
    ``NeedMore`` when a divisor's interval holds 0."""
    if is_q(x):
        return x, x
    memo: dict[int, tuple[Fraction, Fraction]] = {}
    stack: list[tuple[Any, bool]] = [(x, False)]
    while stack:
        n, ready = stack.pop()
        if is_q(n) or id(n) in memo:
            continue
        if n.op == "var":
            memo[id(n)] = env.get(n.k, (n.lo, n.hi))
            continue
        if not n.dep and n.prec >= p:
            memo[id(n)] = (n.lo, n.hi)
            continue
        if not ready:
            stack.append((n, True))
            stack.extend((a, False) for a in n.args if not is_q(a) and id(a) not in memo)
            continue
        iv = [(a, a) if is_q(a) else memo[id(a)] for a in n.args]
        lo, hi = _op_interval(n, iv, p)
        memo[id(n)] = (round_down(lo, p), round_up(hi, p))
    return memo[id(x)]


def sign(x: Any, what: str = "a sign") -> int:
    """The certified sign of ``x``: exact for a Fraction; by intervals at rising precision for
    an expression.  Raises ``CheckUndecided`` when no interval up to :data:`MAX_PRECISION` bits
    excludes 0 (a zero the certificate does not make known by construction)."""
    if is_q(x):
        return (x > 0) - (x < 0)
    p = START_PRECISION
    cap = box_cap[0]
    while p <= MAX_PRECISION:
        try:
            lo, hi = _interval(x, p)
        except NeedMore:
            lo, hi = Fraction(-1), Fraction(1)
        if lo > 0:
            return 1
        if hi < 0:
            return -1
        p *= 2
        if cap is not None and p > cap and x.dep:
            # over a box more bits do not help: the box's width bounds the interval's
            raise SplitBox(what)
    raise CheckUndecided(f"could not decide {what} within {MAX_PRECISION} bits")


def enclosure(x: Any, bits: int) -> tuple[Fraction, Fraction]:
    """An interval of width at most ``2^-bits`` holding ``x``."""
    p = max(START_PRECISION, bits + 16)
    while p <= 4 * MAX_PRECISION:
        try:
            lo, hi = _interval(x, p)
        except NeedMore:
            p *= 2
            continue
        if hi - lo <= Fraction(1, 1 << bits):
            return lo, hi
        p *= 2
    raise CheckUndecided(f"no enclosure of width 2^-{bits}")


def ln2_enclosure(bits: int) -> tuple[Fraction, Fraction]:
    """``ln 2`` in ``[S_N, S_N + 1/((N+1) 2^N)]`` with ``S_N = sum_{k=1}^{N} 1/(k 2^k)`` (the
    series of ``-ln(1 - 1/2)``; its tail after ``N`` terms is below ``1/((N+1) 2^N)``), with
    ``N = bits``: width at most ``2^-bits``.

    >>> lo, hi = ln2_enclosure(30)
    >>> float(lo) <= 0.6931471805599453 <= float(hi)
    True
    """
    s = Fraction(0)
    for k in range(1, bits + 1):
        s += Fraction(1, k << k)
    return s, s + Fraction(1, (bits + 1) << bits)


def compare_randomized_bound(x: Any, what: str) -> int:
    """Sign of ``x - (1 + 3/ln 2)`` (never 0: the bound is transcendental, ``x`` algebraic)."""
    bits = 64
    while bits <= MAX_PRECISION:
        l0, l1 = ln2_enclosure(bits)
        c_lo, c_hi = 1 + 3 / l1, 1 + 3 / l0
        lo, hi = enclosure(x, bits)
        if hi < c_lo:
            return -1
        if lo > c_hi:
            return 1
        bits *= 2
    raise CheckUndecided(f"could not compare {what} with 1 + 3/ln 2")


# -- powers ---------------------------------------------------------------------------------


def power_of(a: Any, n: int) -> Any:
    result: Any = Fraction(1)
    base = a
    while n:
        if n & 1:
            result = mul(result, base)
        n >>= 1
        if n:
            base = mul(base, base)
    return result
