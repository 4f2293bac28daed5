"""The exact real number :class:`Real`: an expression DAG over Q with +, -, *, / and k-th roots,
its ball evaluation, separation bound, enclosures, decimals and text, and parameter leaves.

The sign decision itself (:mod:`.sign`) sits above the routes it tries (:mod:`.routes`,
:mod:`.norm`, :mod:`.pieces`...), which are built on this core; it installs itself in
:data:`SIGN_DECISION` when the package is imported.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from fractions import Fraction
from typing import Any, NamedTuple

import flint

from ...errors import UndecidedError
from ..rational import Q, rational_to_decimal, rational_to_str

__all__ = [
    "ForkNeeded",
    "MAX_PRECISION",
    "PIECE_PRECISIONS",
    "ParamInfo",
    "Real",
    "START_PRECISION",
    "SignDecision",
    "SplitNeeded",
    "ZERO_TEST_MAX_POINTS",
    "decide_sign",
    "depends_on_parameters",
    "enclosure",
    "is_real",
    "param",
    "param_info",
    "parameters",
    "pow2",
    "root",
    "separation_bits",
    "sign",
    "sqrt",
    "to_decimal",
]

try:  # pragma: no branch - which branch runs depends on the machine
    from gmpy2 import iroot as _gmpy_iroot
except ImportError:  # pragma: no cover - exercised only without gmpy2
    _gmpy_iroot = None


#: Working precision (bits) of the first ball of a sign decision.
START_PRECISION = 64
#: Largest working precision (bits) of any ball; the precision budget of every decision.
#: 2**18 bits are about 79,000 decimal digits; one ball of a 100-node expression at this
#: precision costs a fraction of a second.
MAX_PRECISION = 1 << 20

ROUTES = ("ball", "linear", "formal", "norm", "bound", "sympy")
_EXACT = 1 << 62  # precision of a ball that is exact (a dyadic leaf, a collapsed zero)

LEAF, ADD, SUB, MUL, DIV, NEG, ROOT = range(7)
#: A parameter leaf (:func:`param`): a real variable ranging over a rational interval.
PARAM = 7
OPS = {ADD: "+", SUB: "-", MUL: "*", DIV: "/"}


class SignDecision(NamedTuple):
    """How a sign was decided (see :func:`decide_sign`)."""

    #: -1, 0 or 1.
    sign: int
    #: ``"rational"``, ``"cached"`` (decided before, or implied by the signs of the operands),
    #: ``"ball"``, ``"linear"`` (a combination of square roots of rationals, decided by
    #: Besicovitch's theorem), ``"formal"`` (zero as a polynomial in its radicals),
    #: ``"norm"`` (the roots of a polynomial multiple of ``x - t`` in ``x``'s ball),
    #: ``"bound"`` (separation bound proved zero) or ``"sympy"``.
    route: str
    #: Working precision (bits) of the deciding ball; 0 when no ball was needed.
    precision: int


class Real:
    """An exact real algebraic number, held as an expression over rationals.

    Build values with :func:`sqrt`, :func:`root`, :func:`pow2` and arithmetic; ``Real(q)`` wraps a
    rational (rarely needed: rationals mix in freely).  Operations: ``+ - * /``, ``**`` by an
    integer, ``abs``, unary ``-``, exact comparisons, and the built-ins ``min``/``max`` (exact,
    since they only use ``<``).  ``float(x)`` is for drawing only.

    >>> x = sqrt(2) + sqrt(3)
    >>> x * x == 5 + 2 * sqrt(6)
    True
    >>> (sqrt(2) + 1) * (sqrt(2) - 1) - 1 == 0
    True
    >>> sqrt(2) < Q(99, 70), sqrt(2) > Q(140, 99)
    (True, True)
    """

    __slots__ = ("_op", "_args", "_k", "_q", "_sign", "_ball", "_prec", "_bits", "_dep",
                 "_skey", "_sgen")
    __hash__ = None  # type: ignore[assignment]  # == is value equality; see the module docstring

    def __new__(cls, value: Any = 0, /) -> Real:
        if type(value) is Real:
            return value
        q = _rational(value)
        if q is None:
            raise TypeError(f"Real() takes a rational or a Real, not {type(value).__name__}")
        return _leaf(q)

    # -- structure ---------------------------------------------------------------------------

    def is_rational(self) -> bool:
        """Whether the value is *known* to be rational: a rational leaf (``Real(q)``) or an
        expression already decided equal to zero.  ``False`` does not prove irrationality."""
        return self._op == LEAF

    def summary(self, width: int = 160) -> str:
        """One line describing the expression: size, radicals, degree bound, separation bits and
        the start of its text (used in :class:`~exactstreet.errors.UndecidedError`)."""
        info = bound_info(self)
        return (f"{info.nodes} nodes, {info.radicals} distinct radicals, degree bound "
                f"D={_short_int(info.degree)}, separation bound 2^-{_short_int(info.bits)}: "
                f"{expression_text(self, width)}")

    def __repr__(self) -> str:
        return f"Real({expression_text(self, 200)!r})"

    def __str__(self) -> str:
        return expression_text(self, 200)

    # -- arithmetic --------------------------------------------------------------------------

    def __add__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if self._op == LEAF and o._op == LEAF:
                return self._q + o._q
            return _node(ADD, (self, o))
        if not o:
            return self
        if self._op == LEAF:
            return self._q + o
        return _node(ADD, (self, _leaf(o)))

    def __radd__(self, other: Any) -> Any:
        return self.__add__(other)

    def __sub__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if o is self:
            return Q(0)
        if type(o) is Real:
            if self._op == LEAF and o._op == LEAF:
                return self._q - o._q
            return _node(SUB, (self, o))
        if not o:
            return self
        if self._op == LEAF:
            return self._q - o
        return _node(SUB, (self, _leaf(o)))

    def __rsub__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if self._op == LEAF:
            return o - self._q
        if not o:
            return -self
        return _node(SUB, (_leaf(o), self))

    def __mul__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if self._op == LEAF and o._op == LEAF:
                return self._q * o._q
            if self._op == LEAF:
                return o.__mul__(self._q)
            if o._op == LEAF:
                return self.__mul__(o._q)
            return _node(MUL, (self, o))
        if not o:
            return Q(0)
        if o == 1:
            return self
        if o == -1:
            return -self
        if self._op == LEAF:
            return self._q * o
        return _node(MUL, (_leaf(o), self))

    def __rmul__(self, other: Any) -> Any:
        return self.__mul__(other)

    def __truediv__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if o._op == LEAF:
                return self.__truediv__(o._q)
            if o is self or (self._dep and o._dep and structure_key(self) == structure_key(o)):
                # self is a divisor-to-be: it must be non-zero.  Two copies of one expression
                # of the parameters (built twice by the world: a crossing parameter whose
                # intersection is the segment's end) are one function, so the quotient is 1:
                # as a node its ball over a box where the divisor's ball holds 0 is not finite,
                # and every later sign of the box would split (wide-funnel: ~2,000 boxes)
                if decide_real(self).sign == 0:
                    raise ZeroDivisionError(f"division by an expression equal to zero: {o}")
                return Q(1)
            if decide_real(o).sign == 0:
                raise ZeroDivisionError(f"division by an expression equal to zero: {o}")
            return _node(DIV, (self, o))
        if not o:
            raise ZeroDivisionError("division of a Real by zero")
        if o == 1:
            return self
        if self._op == LEAF:
            return self._q / o
        return _node(MUL, (_leaf(1 / Q(o)), self))

    def __rtruediv__(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if self._op == LEAF:
            if not self._q:
                raise ZeroDivisionError("division by zero")
            return o / self._q
        if decide_real(self).sign == 0:
            raise ZeroDivisionError(f"division by an expression equal to zero: {self}")
        if not o:
            return Q(0)
        return _node(DIV, (_leaf(o), self))

    def __pow__(self, n: Any) -> Any:
        if isinstance(n, bool) or not isinstance(n, int):
            return NotImplemented
        if n < 0:
            return 1 / self.__pow__(-n)
        result: Any = Q(1)
        base: Any = self
        while n:
            if n & 1:
                result = result * base
            n >>= 1
            if n:
                base = base * base
        return result

    def __neg__(self) -> Any:
        if self._op == LEAF:
            return -self._q
        if self._op == NEG:
            return self._args[0]
        return _node(NEG, (self,))

    def __pos__(self) -> Real:
        return self

    def __abs__(self) -> Any:
        return -self if decide_real(self).sign < 0 else self

    # -- exact predicates --------------------------------------------------------------------

    def sign(self) -> int:
        """The exact sign, -1, 0 or 1 (see :func:`decide_sign`).

        Raises :class:`~exactstreet.errors.UndecidedError` beyond the budget.

        >>> (sqrt(8) - 2 * sqrt(2)).sign(), (sqrt(3) - sqrt(2)).sign()
        (0, 1)
        """
        return _sign_of(self)

    def _compare(self, other: Any) -> Any:
        o = coerce(other)
        if o is NotImplemented:
            return NotImplemented
        d = self - o
        return _sign_of(d) if type(d) is Real else (d > 0) - (d < 0)

    def __eq__(self, other: object) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c == 0

    def __ne__(self, other: object) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c != 0

    def __lt__(self, other: Any) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c < 0

    def __le__(self, other: Any) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c <= 0

    def __gt__(self, other: Any) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c > 0

    def __ge__(self, other: Any) -> Any:
        c = self._compare(other)
        return c if c is NotImplemented else c >= 0

    def __bool__(self) -> bool:
        return self.sign() != 0

    # -- approximations ----------------------------------------------------------------------

    def enclosure(self, prec_bits: int) -> tuple[Any, Any]:
        """Rationals ``(lo, hi)`` with ``lo <= self <= hi`` and ``hi - lo <= 2**-prec_bits``."""
        return enclosure(self, prec_bits)

    def to_decimal(self, digits: int = 12) -> str:
        """Certified decimal text, correctly *rounded* (half away from zero) to ``digits``
        places after the point; see :func:`to_decimal`."""
        return to_decimal(self, digits)

    def __float__(self) -> float:
        """For DRAWING ONLY: a nearby float.  Never decide anything from it."""
        lo, hi = enclosure(self, 60)
        return float((lo + hi) / 2)


# -- construction ------------------------------------------------------------------------------


def _rational(value: Any) -> Any:
    t = type(value)
    if t is Q:
        return value
    if t is int:
        return Q(value)
    if isinstance(value, Fraction):
        return Q(value.numerator, value.denominator)
    if isinstance(value, int) and not isinstance(value, bool):
        return Q(int(value))
    return None


def coerce(value: Any) -> Any:
    """A Real stays, a rational becomes ``Q``, anything else (float, bool, str) is refused."""
    if type(value) is Real:
        return value
    q = _rational(value)
    return NotImplemented if q is None else q


def as_number(value: Any, what: str) -> Any:
    v = coerce(value)
    if v is NotImplemented:
        raise TypeError(f"{what}: expected a rational or a Real, got {type(value).__name__}"
                        + (" (floats are refused: not exact)" if isinstance(value, float) else ""))
    if type(v) is Real and v._op == LEAF:
        return v._q
    return v


def _leaf(q: Any) -> Real:
    n = object.__new__(Real)
    n._op, n._args, n._k, n._q = LEAF, (), 0, q
    n._sign = (q > 0) - (q < 0)
    n._ball, n._prec, n._bits, n._dep = None, 0, None, 0
    n._sgen = -1  # no structure key kept (structure_key)
    return n


def _node(op: int, args: tuple[Real, ...], k: int = 0) -> Real:
    n = object.__new__(Real)
    n._op, n._args, n._k, n._q = op, args, k, None
    n._ball, n._prec, n._bits, n._sgen = None, 0, None, -1
    # the parameters (bit mask of their ids) the value depends on; 0 for a constant
    n._dep = args[0]._dep | args[1]._dep if len(args) == 2 else args[0]._dep
    if _EAGER[0] and not n._dep and (op != ROOT or k == 2):
        _eager_ball(n)
    # signs implied by the operands' known signs: free decisions (a length sum is positive)
    s = None
    if op == ROOT:
        s = 1  # the radicand was decided positive before the node was built
    elif op == NEG:
        s0 = args[0]._sign
        s = None if s0 is None else -s0
    else:
        s1, s2 = args[0]._sign, args[1]._sign
        if s1 is not None and s2 is not None:
            if op in (MUL, DIV):
                s = s1 * s2
            else:
                if op == SUB:
                    s2 = -s2
                if s1 == s2 or s2 == 0:
                    s = s1
                elif s1 == 0:
                    s = s2
    n._sign = s
    return n


def int_root(n: int, k: int) -> tuple[int, bool]:
    """Integer ``k``-th root of ``n >= 0``, and whether it is exact."""
    if _gmpy_iroot is not None:
        r, exact = _gmpy_iroot(n, k)
        return int(r), bool(exact)
    r = round(n ** (1.0 / k)) if n < 1 << 1000 else 1 << (n.bit_length() // k)  # pragma: no cover
    while r**k > n:  # pragma: no cover
        r -= 1
    while (r + 1) ** k <= n:  # pragma: no cover
        r += 1
    return r, r**k == n  # pragma: no cover


def root(x: Any, k: int, /) -> Any:
    """The real ``k``-th root of ``x`` (``k >= 2``; ``x >= 0``, or any ``x`` for odd ``k``).

    The sign of ``x`` is decided exactly first: ``root(0, k)`` is ``0``, a negative ``x`` with
    even ``k`` raises ``ValueError``, and an exact rational root is returned as a rational.

    >>> root(Q(27, 8), 3), root(-8, 3)
    (mpq(3,2), mpq(-2,1))
    >>> root(2, 3) ** 3 == 2
    True
    """
    if isinstance(k, bool) or not isinstance(k, int) or k < 2:
        raise ValueError(f"root index must be an integer >= 2, got {k!r}")
    v = as_number(x, "root")
    s = v.sign() if type(v) is Real else (v > 0) - (v < 0)
    if s == 0:
        return Q(0)
    if s < 0:
        if k % 2 == 0:
            raise ValueError(f"even root of a negative number: {v}")
        return -root(-v, k)
    if type(v) is not Real:
        num, ok_num = int_root(int(v.numerator), k)
        den, ok_den = int_root(int(v.denominator), k)
        if ok_num and ok_den:
            return Q(num, den)
        return _node(ROOT, (_leaf(v),), k)
    return _node(ROOT, (v,), k)


def sqrt(x: Any, /) -> Any:
    """The non-negative square root of ``x >= 0`` (decided exactly; ``ValueError`` if negative).

    >>> sqrt(Q(9, 4)), sqrt(8) == 2 * sqrt(2), sqrt(sqrt(8) - 2 * sqrt(2))
    (mpq(3,2), True, mpq(0,1))
    """
    return root(x, 2)


def pow2(eps: Any, /) -> Any:
    """``2**eps`` for a rational ``eps = a/b``: the real ``b``-th root of ``2**a``.

    Written ``2**q * root(2**r, b)`` with ``a = q*b + r``, ``0 <= r < b``, so an integer ``eps``
    gives a rational and the radicand stays below 2.

    >>> pow2(3), pow2(Q(-1, 1)), pow2(Q(1, 2)) ** 2 == 2
    (mpq(8,1), mpq(1,2), True)
    """
    e = _rational(eps)
    if e is None:
        raise TypeError(f"pow2: the exponent must be rational, got {type(eps).__name__}"
                        + (" (floats are refused: not exact)" if isinstance(eps, float) else ""))
    a, b = int(e.numerator), int(e.denominator)
    q, r = divmod(a, b)
    scale = Q(2) ** q
    if r == 0:
        return scale
    # (2**(1/b))**r by squaring: O(log r) nodes; the radicand 2**r itself would have r bits,
    # which for a drawn eps = k/2**64 cannot even be written down.
    return scale * _node(ROOT, (_leaf(Q(2)),), b) ** r


def is_real(value: object) -> bool:
    """Whether ``value`` is a :class:`Real` expression (as opposed to a plain rational)."""
    return type(value) is Real


# -- ball evaluation ---------------------------------------------------------------------------


def to_arb(q: Any) -> Any:
    return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))


#: Inside :func:`eager_balls`: ``[True]``.
_EAGER = [False]


@contextmanager
def eager_balls() -> Iterator[None]:
    """Within this block every new arithmetic node of constants gets its ball at
    :data:`START_PRECISION` bits when it is built, from its operands' balls (the working
    precision is set to it for the block).  The balls are those :func:`eval_ball` would compute
    at that precision, the same operations at the same precision, so every decision is the
    same; what is saved is the walk down the expression and the precision switch of each
    later first sign decision (a sweep at an algebraic point asks thousands).  A node whose
    operands have no ball yet stays lazy.  For loops that decide the sign of most nodes they
    build (``World`` moves and readings)."""
    ctx = flint.ctx
    old, was = ctx.prec, _EAGER[0]
    ctx.prec = START_PRECISION
    _EAGER[0] = True
    try:
        yield
    finally:
        ctx.prec = old
        _EAGER[0] = was


#: Balls of rational leaves at :data:`START_PRECISION` bits, by value (a sweep builds a leaf
#: for every vertex coordinate of every product it forms: the same few hundred rationals).
_LEAF_BALLS: dict[Any, tuple[Any, int]] = {}


def _eager_ball(n: Real) -> None:
    if flint.ctx.prec != START_PRECISION:  # inside a finer evaluation: stay lazy
        return
    args = n._args
    for c in args:
        if c._prec < START_PRECISION:
            if c._op != LEAF:
                return
            got = _LEAF_BALLS.get(c._q)
            if got is None:
                if len(_LEAF_BALLS) >= 1 << 16:
                    _LEAF_BALLS.clear()
                b = to_arb(c._q)
                got = _LEAF_BALLS[c._q] = (b, _EXACT if b.rad() == 0 else START_PRECISION)
            c._ball, c._prec = got
    op = n._op
    a = args[0]._ball
    if op == ADD:
        b = a + args[1]._ball
    elif op == SUB:
        b = a - args[1]._ball
    elif op == MUL:
        b = a * args[1]._ball
    elif op == DIV:
        b = a / args[1]._ball
    elif op == NEG:
        b = -a
    elif op == ROOT and n._k == 2:
        # as in _eval_stack: the radicand is known positive, its negative part is radius
        b = a.nonnegative_part().sqrt()
    else:  # pragma: no cover - the ops above are all _node builds eagerly
        return
    n._ball, n._prec = b, START_PRECISION


def eval_ball(x: Real, prec: int) -> Any:
    """An ``arb`` ball containing ``x``, computed at working precision ``prec`` (cached; a ball
    computed before at a higher precision is reused)."""
    if x._prec >= prec:
        return x._ball
    # the working precision is set by hand, and only when it differs: ``ctx.workprec`` costs
    # 3 us a call, 60 times the multiplication it wraps (the same setting, the same balls)
    ctx = flint.ctx
    old = ctx.prec
    if old != prec:
        ctx.prec = prec
    try:
        _eval_stack(x, prec)
    finally:
        if old != prec:
            ctx.prec = old
    return x._ball


def _eval_stack(x: Real, prec: int) -> None:
    stack = [x]
    while stack:
        n = stack[-1]
        if n._prec >= prec:
            stack.pop()
            continue
        op = n._op
        if op == LEAF:
            b = to_arb(n._q)
            n._ball, n._prec = b, (_EXACT if b.rad() == 0 else prec)
            stack.pop()
            continue
        if op == PARAM:
            b = param_ball(n._q)
            n._ball, n._prec = b, (_EXACT if _param_exact(n._q) else prec)
            stack.pop()
            continue
        pending = [c for c in n._args if c._prec < prec]
        if pending:
            stack.extend(pending)
            continue
        a = n._args[0]._ball
        if op == ADD:
            b = a + n._args[1]._ball
        elif op == SUB:
            b = a - n._args[1]._ball
        elif op == MUL:
            b = a * n._args[1]._ball
        elif op == DIV:
            b = a / n._args[1]._ball
        elif op == NEG:
            b = -a
        else:
            # the radicand is known positive: its negative part is an artefact of the radius
            a = a.nonnegative_part()
            if n._k == 2:
                b = a.sqrt()
            elif a > 0:
                # arb's root takes a C unsigned long; beyond it exp(log(a)/k) encloses too
                b = a.root(n._k) if n._k < 1 << 63 else (a.log() / n._k).exp()
            elif a.is_finite():
                up = a.upper()
                b = flint.arb(0).union(up.root(n._k) if up > 0 else flint.arb(0))
            else:
                b = flint.arb.nan()
        n._ball, n._prec = b, prec
        stack.pop()


def _dyadic(arf_like: Any) -> Any:
    m, e = arf_like.man_exp()
    m, e = int(m), int(e)
    return Q(m * (1 << e)) if e >= 0 else Q(m, 1 << -e)


def ball_interval(ball: Any) -> tuple[Any, Any] | None:
    """The exact rational endpoints of a finite ball, or None."""
    if not ball.is_finite():
        return None
    mid, rad = _dyadic(ball.mid()), _dyadic(ball.rad())
    return mid - rad, mid + rad


# -- the separation bound ----------------------------------------------------------------------


def _log2_ceil(n: int) -> int:
    """``ceil(log2 n)`` for an integer ``n >= 1`` (0 for ``n <= 1``)."""
    return (n - 1).bit_length() if n > 1 else 0


class _BoundInfo(NamedTuple):
    bits: int  # B: a non-zero value has |E| >= 2**-B
    degree: int  # D: product of the indices of the distinct radicals
    log_u: int  # upper bound on log2 u(E)
    log_l: int  # upper bound on log2 l(E)
    nodes: int
    radicals: int


def postorder(x: Real, stop: Callable[[Real], bool] | None = None) -> list[Real]:
    """The distinct nodes of the DAG below ``x``, children before parents (no recursion);
    ``stop(n)``: ``n`` is listed but the walk does not go below it."""
    seen: set[int] = set()
    order: list[Real] = []
    stack: list[tuple[Real, bool]] = [(x, False)]
    while stack:
        n, done = stack.pop()
        if done:
            order.append(n)
            continue
        if id(n) in seen:
            continue
        seen.add(id(n))
        stack.append((n, True))
        if stop is None or not stop(n):
            stack.extend((c, False) for c in n._args if id(c) not in seen)
    return order


def bound_info(x: Real) -> _BoundInfo:
    """BFMSS bound of ``x`` (see docs/algebraic.md): for every node, integer upper bounds
    ``lu >= log2 u`` and ``ll >= log2 l`` where ``E = U/L`` with algebraic integers ``U, L``
    of the field ``K`` generated by the radicals, all of whose conjugates are at most ``u``,
    respectively ``l``, in absolute value.  Then ``E != 0`` implies
    ``|E| >= 1/(u**(D-1) * l)`` with ``D >= [K:Q]``."""
    if x._bits is not None:
        return x._bits
    order = postorder(x)
    lu: dict[int, int] = {}
    ll: dict[int, int] = {}
    key: dict[int, int] = {}  # node -> structural id (equal structure => equal value)
    intern: dict[tuple[Any, ...], int] = {}
    radicals: dict[int, int] = {}  # structural id of a radical -> its index
    for n in order:
        i, op = id(n), n._op
        if op == LEAF or op == PARAM:
            # a parameter is bounded by its interval's end of largest magnitude (summary only:
            # no bound is used to decide a parameter-dependent sign)
            q = n._q if op == LEAF else max(n._q.lo, n._q.hi, key=abs)
            lu[i] = _log2_ceil(abs(int(q.numerator)))
            ll[i] = _log2_ceil(int(q.denominator))
            skey: tuple[Any, ...] = (op, q.numerator, q.denominator) if op == LEAF else (
                op, n._q.ident)
        else:
            a = id(n._args[0])
            skey = (op, n._k, *(key[id(c)] for c in n._args))
            if op == NEG:
                lu[i], ll[i] = lu[a], ll[a]
            elif op == ROOT:
                k, u1, l1 = n._k, lu[a], ll[a]
                # E1**(1/k) = (U1 L1**(k-1))**(1/k) / L1 = U1 / (U1**(k-1) L1)**(1/k): both
                # quotients of algebraic integers of K (E1 != 0); keep the smaller numerator
                if u1 >= l1:
                    lu[i], ll[i] = -(-(u1 + (k - 1) * l1) // k), l1
                else:
                    lu[i], ll[i] = u1, -(-((k - 1) * u1 + l1) // k)
            else:
                b = id(n._args[1])
                if op in (ADD, SUB):
                    lu[i] = max(lu[a] + ll[b], ll[a] + lu[b]) + 1
                    ll[i] = ll[a] + ll[b]
                elif op == MUL:
                    lu[i], ll[i] = lu[a] + lu[b], ll[a] + ll[b]
                else:
                    lu[i], ll[i] = lu[a] + ll[b], ll[a] + lu[b]
        sid = intern.setdefault(skey, len(intern))
        key[i] = sid
        if op == ROOT:
            radicals[sid] = n._k
    degree = math.prod(radicals.values())
    u, ell = max(lu[id(x)], 0), ll[id(x)]
    info = _BoundInfo((degree - 1) * u + ell, degree, u, ell, len(order), len(radicals))
    x._bits = info
    return info


def separation_bits(x: Any, /) -> int:
    """``B`` such that ``x != 0`` implies ``|x| >= 2**-B`` (the BFMSS bound of the expression).

    >>> separation_bits(sqrt(2) + sqrt(3) - sqrt(5 + 2 * sqrt(6)))
    45
    """
    v = as_number(x, "separation_bits")
    if type(v) is not Real:
        return _log2_ceil(int(v.denominator))
    return bound_info(v).bits


# -- sign decision -----------------------------------------------------------------------------


def collapse_to_zero(x: Real) -> None:
    # value preserving: x is exactly 0, and every cached ball of an ancestor still holds
    x._op, x._args, x._k, x._q = LEAF, (), 0, Q(0)
    x._sign, x._ball, x._prec, x._bits, x._dep = 0, flint.arb(0), _EXACT, None, 0
    x._sgen = -1  # its structure is now the leaf 0's


#: The sign decision, :func:`decide_routes`, tries routes that are built on this core, so it
#: lives above them and installs itself here when imported (the package ``__init__`` imports it
#: before anything else can run): the core asks for a sign only through :func:`decide_real`.
SIGN_DECISION: list[Any] = [None]


def decide_real(x: Real, routes: tuple[str, ...] = ROUTES) -> SignDecision:
    return SIGN_DECISION[0](x, routes)


def decide_sign(x: Any, /, *, routes: tuple[str, ...] = ROUTES) -> SignDecision:
    """Decide the exact sign of ``x`` and say how.

    ``routes`` restricts the methods (for tests and benchmarks): ``"ball"`` (arb balls at 64,
    128, 256, ... bits until one excludes 0), ``"linear"`` (when ``x`` is a rational
    combination of square roots of rationals, such as a difference of path lengths through
    rational vertices: exactly zero iff the coefficients of its square-ratio classes vanish,
    by Besicovitch's theorem; non-zero leaves the sign to the balls), ``"formal"`` (tried once
    when the first ball fails and the separation bound needs more than
    :data:`FORMAL_MIN_BITS`: the numerator of ``x`` as a quotient of polynomials in its
    radicals, reduced by ``r**k = radicand``, is the zero polynomial, which proves ``x == 0``;
    otherwise it proves nothing and the other routes go on), ``"bound"`` (the same
    balls, and a ball inside ``(-2**-B, 2**-B)`` with ``B`` = :func:`separation_bits` proves
    zero) and ``"sympy"`` (minimal polynomial, for expressions within :data:`SYMPY_MAX_DEGREE` and
    :data:`SYMPY_MAX_NODES`).  A sign known before (decided, or implied by the operands' signs
    as for a sum of lengths) is returned as ``"cached"``.

    Time: O(nodes) ball operations per precision step, up to :data:`MAX_PRECISION` bits.
    Raises :class:`~exactstreet.errors.UndecidedError` when no allowed route decides.

    >>> decide_sign(Q(-3, 7))
    SignDecision(sign=-1, route='rational', precision=0)
    >>> decide_sign(sqrt(2) + sqrt(3) - sqrt(10))
    SignDecision(sign=-1, route='ball', precision=64)
    >>> decide_sign(sqrt(3 + 2 * sqrt(2)) - 1 - sqrt(2))
    SignDecision(sign=0, route='bound', precision=64)
    """
    v = as_number(x, "decide_sign")
    if type(v) is not Real:
        return SignDecision((v > 0) - (v < 0), "rational", 0)
    return decide_real(v, routes)


def _sign_of(x: Real) -> int:
    """``decide_real(x).sign``, with the first step of :func:`decide_routes` inlined: a sign
    known, or a constant's ball at :data:`START_PRECISION` bits or finer (built eagerly, see
    :func:`eager_balls`) that excludes 0 — the same ball the decision would look at first."""
    s = x._sign
    if s is not None:
        return s
    if not x._dep and x._prec >= START_PRECISION:
        b = x._ball
        if b > 0:
            x._sign = 1
            return 1
        if b < 0:
            x._sign = -1
            return -1
    return decide_real(x).sign


def sign(x: Any, /) -> int:
    """The exact sign (-1, 0, 1) of a rational or a :class:`Real`.

    >>> sign(Q(-1, 3)), sign(pow2(Q(1, 3)) * pow2(Q(2, 3)) - 2)
    (-1, 0)
    """
    v = as_number(x, "sign")
    if type(v) is not Real:
        return (v > 0) - (v < 0)
    return _sign_of(v)


# -- enclosures and decimals -------------------------------------------------------------------


def enclosure(x: Any, /, prec_bits: int) -> tuple[Any, Any]:
    """Rationals ``(lo, hi)`` with ``lo <= x <= hi`` and ``hi - lo <= 2**-prec_bits``.

    The working precision rises until the width is reached (``UndecidedError`` beyond
    :data:`MAX_PRECISION`).  A rational ``x`` gives ``(x, x)``.

    >>> lo, hi = enclosure(sqrt(2), 20)
    >>> lo <= sqrt(2) <= hi and hi - lo <= Q(1, 2**20)
    True
    """
    v = as_number(x, "enclosure")
    if type(v) is not Real:
        return v, v
    _no_parameters(v, "enclosure")
    width = Q(1, 1 << max(prec_bits, 0)) if prec_bits >= 0 else Q(1 << -prec_bits)
    prec = max(START_PRECISION, prec_bits + 32)
    while prec <= MAX_PRECISION:
        iv = ball_interval(eval_ball(v, prec))
        if iv is not None and iv[1] - iv[0] <= width:
            return iv
        prec *= 2
    raise UndecidedError(f"no enclosure of width 2^-{prec_bits} within {MAX_PRECISION} bits: "
                         f"{v.summary()}")


def to_decimal(x: Any, /, digits: int = 12) -> str:
    """Certified decimal text of ``x``, correctly rounded (half away from zero) to ``digits``
    places after the point, trailing zeros removed (the format of
    :func:`~exactstreet.numbers.rational.rational_to_decimal`, which it equals on rationals).

    Every printed digit is proved: the rounding is read off a ball when the ball lies between
    two rounding boundaries, and decided by an exact comparison with the boundary otherwise
    (so ``sqrt(2)*sqrt(2)/8 = 0.25`` rounds to ``"0.3"`` at one digit).

    >>> to_decimal(sqrt(2), 30)
    '1.41421356237309504880168872421'
    >>> to_decimal(sqrt(2) * sqrt(2) / 8, 1)
    '0.3'
    """
    v = as_number(x, "to_decimal")
    if type(v) is not Real:
        return rational_to_decimal(v, digits)
    _no_parameters(v, "to_decimal")
    s = v.sign()
    if s == 0:
        return "0"
    scale = 10**digits
    half = Q(1, 2)
    prec = START_PRECISION
    while prec <= MAX_PRECISION:
        iv = ball_interval(eval_ball(v, prec))
        if iv is not None:
            lo, hi = (iv if s > 0 else (-iv[1], -iv[0]))  # an enclosure of |x|
            n_lo, n_hi = math.floor(lo * scale + half), math.floor(hi * scale + half)
            if n_lo == n_hi:
                n = n_hi
                break
            if n_hi - n_lo == 1:
                # exactly one rounding boundary h in the ball: compare |x| with it exactly
                h = (n_hi - half) / scale
                n = n_hi if sign(s * v - h) >= 0 else n_lo
                break
        prec *= 2
    else:
        raise UndecidedError(f"no {digits}-digit decimal within {MAX_PRECISION} bits: "
                             f"{v.summary()}")
    return rational_to_decimal(Q(s * n, scale), digits)


# -- text --------------------------------------------------------------------------------------


def _short_int(n: int) -> str:
    return str(n) if n < 10**12 else f"~2^{n.bit_length()}"


def _short_rational(q: Any, room: int) -> str:
    """``q`` in full when it fits the room left, else by its sizes (``~2^a/2^b``): printing a
    rational of a million bits would exceed Python's integer-to-text limit (a ValueError in
    the middle of reporting an undecided sign) and the width anyway."""
    num, den = int(q.numerator), int(q.denominator)
    if max(abs(num).bit_length(), den.bit_length()) <= 3 * max(room, 16):
        return rational_to_str(q)
    sign = "-" if num < 0 else ""
    mag = f"~2^{abs(num).bit_length()}"
    return sign + (mag if den == 1 else f"{mag}/2^{den.bit_length()}")


def expression_text(x: Real, width: int) -> str:
    out: list[str] = []
    room = [width]
    cut = [False]

    def put(s: str) -> bool:
        if len(s) > room[0]:
            out.append(s[: room[0]])
            room[0], cut[0] = 0, True
            return False
        out.append(s)
        room[0] -= len(s)
        return True

    def walk(n: Real, top: bool) -> None:
        # every level writes before it descends, so the width bounds the recursion depth
        if room[0] <= 0:
            cut[0] = True
            return
        op = n._op
        if op == PARAM:
            put(n._q.name)
        elif op == LEAF:
            t = _short_rational(n._q, room[0])
            put(t if top or (n._q >= 0 and "/" not in t) else f"({t})")
        elif op == NEG:
            if put("-("):
                walk(n._args[0], True)
                put(")")
        elif op == ROOT:
            if put("sqrt(" if n._k == 2 else "root("):
                walk(n._args[0], True)
                put(")" if n._k == 2 else f", {n._k})")
        else:
            if top or put("("):
                walk(n._args[0], False)
                if put(f" {OPS[op]} "):
                    walk(n._args[1], False)
                if not top:
                    put(")")

    walk(x, True)
    text = "".join(out)
    return text[: max(width - 1, 0)] + "…" if cut[0] else text


# -- parameters: signs over a whole interval ("piece mode") ------------------------------------
#
# Based on: docs/design.md section 2.11 (the expected ratio over eps, subdivided) and
# docs/expect.md (the proofs).  A parameter is a real variable ranging over a rational
# interval; expressions built from it are functions of it.  A sign of such an expression is
# decided only when it is *constant over the whole box* of its parameters:
#
# * a ball evaluated with every parameter replaced by its interval encloses the function's range
#   (arb arithmetic is an inclusion function; radicands and divisors were decided positive,
#   respectively non-zero, over the box when their nodes were built), so a ball that excludes 0
#   proves the sign on the whole box; so does the mean value form (:func:`mean_value_ball`),
#   much tighter on a narrow box;
# * an expression that is the zero polynomial formally (:func:`formally_zero`) is zero;
# * otherwise the expression may vanish identically on the box: it does iff it vanishes at the
#   points of a grid of ``prod(N_i + 1)`` rational points, ``N_i`` the zero-count bound of
#   :func:`zero_count_bound` for parameter ``i`` (an algebraic function of one variable that is
#   not identically zero has at most ``N_i`` zeros; docs/expect.md derives the bound from
#   Bezout's theorem); each point is decided with the exact routes above;
# * otherwise the sign changes on the box, or the ball is too wide to show it does not:
#   :class:`SplitNeeded` is raised so that the caller subdivides the box, or, when a
#   :class:`PieceContext` allows it, the decision *forks* (the caller runs every outcome).

#: Largest number of exact grid evaluations an identically-zero test makes.
ZERO_TEST_MAX_POINTS = 64
#: Working precisions (bits) of the balls of a parameter-dependent sign.
PIECE_PRECISIONS = (64, 128, 256)


class ParamInfo(NamedTuple):
    """A parameter leaf's data: its name, the interval ``[lo, hi]`` it ranges over, its id."""

    name: str
    lo: Any
    hi: Any
    #: The bit of the parameter in the dependency mask (``1 << ident``).
    ident: int


_PARAM_COUNTER = [0]


def param(name: str, lo: Any, hi: Any, /) -> Real:
    """A parameter: a :class:`Real` that stands for *every* value of the interval ``[lo, hi]``
    (``lo < hi`` rationals; dyadic ends make its ball exact).

    Signs of expressions built from parameters are decided over the whole box (see the section
    comment above): constant sign, identically zero, or :class:`SplitNeeded`.  Each call makes
    a new, independent parameter (a fresh dependency bit); use one per piece of a subdivision.

    >>> m = param("m", 1, 2)
    >>> (m * m - 1 + m).sign(), ((m + 1) * (m - 1) - m * m + 1).sign()
    (1, 0)
    >>> try:
    ...     (m - Q(3, 2)).sign()
    ... except SplitNeeded as exc:
    ...     exc.params == (m,)
    True
    """
    a, b = _rational(lo), _rational(hi)
    if a is None or b is None:
        raise TypeError("param: the interval ends must be rationals")
    if not a < b:
        raise ValueError(f"param: empty interval [{a}, {b}]")
    ident = _PARAM_COUNTER[0]
    _PARAM_COUNTER[0] += 1
    n = object.__new__(Real)
    n._op, n._args, n._k, n._q = PARAM, (), ident, ParamInfo(str(name), a, b, ident)
    n._sign = 1 if a > 0 else (-1 if b < 0 else None)
    n._ball, n._prec, n._bits, n._dep = None, 0, None, 1 << ident
    n._sgen = -1
    return n


def param_info(x: Any, /) -> ParamInfo | None:
    """The :class:`ParamInfo` of a parameter leaf, else ``None``."""
    return x._q if type(x) is Real and x._op == PARAM else None


def parameters(x: Any, /) -> tuple[Real, ...]:
    """The parameter leaves ``x`` depends on, in order of creation (empty for a constant)."""
    if type(x) is not Real or not x._dep:
        return ()
    found = [n for n in postorder(x) if n._op == PARAM]
    return tuple(sorted(found, key=lambda n: n._q.ident))


def depends_on_parameters(x: Any, /) -> bool:
    """Whether ``x`` is an expression in at least one :func:`param`."""
    return type(x) is Real and bool(x._dep)


def param_ball(info: ParamInfo) -> Any:
    lo, hi = to_arb(info.lo), to_arb(info.hi)
    return lo.union(hi)


def _param_exact(info: ParamInfo) -> bool:
    # the ball [lo, hi] is held exactly when its midpoint and radius are dyadic
    d = (info.lo + info.hi) / 2
    return _is_dyadic(d) and _is_dyadic(info.hi - d)


def _is_dyadic(q: Any) -> bool:
    den = int(q.denominator)
    return den & (den - 1) == 0


def _no_parameters(x: Real, what: str) -> None:
    if x._dep:
        raise UndecidedError(f"{what}: the value depends on parameters "
                             f"{[p._q.name for p in parameters(x)]}, it is a function, not a "
                             f"number (substitute them first): {x.summary()}")


class SplitNeeded(Exception):  # noqa: N818 - it is a request, not an error
    """A parameter-dependent sign is not constant on the box, or balls cannot show it is.

    ``params``: the parameters the expression depends on (split one of them); ``expr``: the
    expression.  Deliberately not an :class:`~exactstreet.errors.UndecidedError` (nor any
    error a caller might catch): it must reach the subdivision loop."""

    def __init__(self, expr: Real, params: tuple[Real, ...]) -> None:
        #: Whether the sign is proved to change exactly once on the box (a transition).
        self.transition = False
        super().__init__(f"sign not constant (or not shown constant) over "
                         f"{', '.join(f'{p._q.name} in [{p._q.lo}, {p._q.hi}]' for p in params)}"
                         f": {expr.summary(120)}")
        self.expr = expr
        self.params = params


class ForkNeeded(Exception):  # noqa: N818 - a request to the caller
    """Raised inside a :class:`PieceContext` that allows forking: the caller must run the
    computation once for each sign in ``outcomes`` (appended to the context's ``choices``)."""

    def __init__(self, expr: Real, outcomes: tuple[int, ...]) -> None:
        super().__init__(f"fork on the sign of {expr.summary(80)} into {outcomes}")
        self.expr = expr
        self.outcomes = outcomes


#: Expressions proved identically zero: structure key -> boxes ``((name, lo, hi), ...)``.
ZERO_CACHE: dict[int, list[tuple[Any, ...]]] = {}
STRUCTURE: dict[Any, int] = {}
#: Sign decisions of constants by structure key (``decision.decide_routes``): equal structure,
#: equal value, so a sign proved once is the sign of every copy.  Cleared with ``STRUCTURE``.
DECIDED: dict[int, SignDecision] = {}
#: Whether every node keeps its structure key (``_skey``, valid while ``_sgen`` is the
#: generation of ``STRUCTURE``): :func:`structure_key` then walks only the nodes not keyed
#: yet.  The keys are the very numbers the full walk gives (the same tuples looked up in the
#: same dict: a kept key is the one the walk would find there).  ``False``: the reference,
#: every node's key from scratch.
KEEP_KEYS = True
_GEN = [0]


def clear_structure() -> None:
    """Forget the structure keys (the numbers are re-used from 0 on: every kept key and every
    cache keyed by them goes too)."""
    STRUCTURE.clear()
    DECIDED.clear()
    _BOUND.clear()
    _GEN[0] += 1


#: Per structure key of a constant node: ``(lu, ll, radicals, nested)``, the recurrence of
#: :func:`bound_info` (``radicals``: the structure keys and indices of the distinct radicals
#: below it) and whether a radical below it is not a square root of a rational leaf (then
#: the linear route has no form for it).  Cleared with ``STRUCTURE``.
_BOUND: dict[int, tuple[int, int, frozenset[tuple[int, int]], bool]] = {}
_NO_RADICALS: frozenset[tuple[int, int]] = frozenset()


def bound_bits(x: Real) -> tuple[int, bool]:
    """``(B, nested)`` for a constant ``x``: :func:`bound_info`'s ``bits`` (``B`` such that
    ``x != 0`` implies ``|x| >= 2**-B``), and whether ``x`` holds a radical that is not a
    square root of a rational leaf (then ``routes.linear_zero(x)`` is None: the linear form
    stops at it).  The same recurrence as :func:`bound_info`, node by node, kept per
    structure key (:data:`KEEP_KEYS` must hold), so only the nodes whose structure is new are
    computed.  Distinct radicals are distinct structure keys: :func:`bound_info`'s own
    structural ids name the same classes.  (A node keyed before a node below it was proved
    zero keeps its key and so the bound of the expression it was: a valid bound of the same
    value, possibly larger than :func:`bound_info` would now give.)"""
    structure_key(x)
    table = _BOUND
    got = table.get(x._skey)
    if got is None:
        stack: list[tuple[Real, bool]] = [(x, False)]
        while stack:
            n, done = stack.pop()
            key = n._skey
            if not done:
                if key not in table:
                    stack.append((n, True))
                    stack.extend((c, False) for c in n._args if c._skey not in table)
                continue
            if key in table:
                continue
            op = n._op
            assert op != PARAM, "bound_bits: a constant"
            if op == LEAF:
                q = n._q
                entry = (_log2_ceil(abs(int(q.numerator))), _log2_ceil(int(q.denominator)),
                         _NO_RADICALS, False)
            else:
                a = n._args[0]
                u1, l1, r1, d1 = table[a._skey]
                if op == NEG:
                    entry = (u1, l1, r1, d1)
                elif op == ROOT:
                    k = n._k
                    if u1 >= l1:
                        lu, ll = -(-(u1 + (k - 1) * l1) // k), l1
                    else:
                        lu, ll = u1, -(-((k - 1) * u1 + l1) // k)
                    entry = (lu, ll, r1 | {(key, k)}, d1 or k != 2 or a._op != LEAF)
                else:
                    u2, l2, r2, d2 = table[n._args[1]._skey]
                    if op in (ADD, SUB):
                        lu, ll = max(u1 + l2, l1 + u2) + 1, l1 + l2
                    elif op == MUL:
                        lu, ll = u1 + u2, l1 + l2
                    else:
                        lu, ll = u1 + l2, l1 + u2
                    rad = r1 if r2 <= r1 else r2 if r1 <= r2 else r1 | r2
                    entry = (lu, ll, rad, d1 or d2)
            table[key] = entry
        got = table[x._skey]
    lu, ll, rad, nested = got
    degree = math.prod(k for _, k in rad)
    return (degree - 1) * max(lu, 0) + ll, nested


def structure_key(x: Real) -> int:
    """An integer naming ``x``'s expression structurally (rational leaves by value, parameters
    by name, operations with their operands' keys): equal keys, equal functions of the
    parameters' names.  Time: O(nodes), O(nodes not keyed yet) with :data:`KEEP_KEYS`."""
    if not KEEP_KEYS:
        return structure_key_reference(x)
    gen = _GEN[0]
    if x._sgen == gen:
        return x._skey
    # the nodes not keyed yet, operands first (a keyed node's operands are keyed)
    stack: list[tuple[Real, bool]] = [(x, False)]
    while stack:
        n, done = stack.pop()
        if done:
            if n._sgen != gen:
                _key_of(n, gen)
            continue
        if n._sgen == gen:
            continue
        stack.append((n, True))
        stack.extend((c, False) for c in n._args if c._sgen != gen)
    return x._skey


def _key_of(n: Real, gen: int) -> int:
    op = n._op
    if op == LEAF:
        t: Any = (op, n._q)
    elif op == PARAM:
        t = (op, n._q.name)
    elif op in (ROOT, NEG):
        t = (op, n._k, n._args[0]._skey)
    else:
        t = (op, n._args[0]._skey, n._args[1]._skey)
    k = n._skey = STRUCTURE.setdefault(t, len(STRUCTURE))
    n._sgen = gen
    return k


def structure_key_reference(x: Real) -> int:
    """:func:`structure_key` from scratch, every node (the reference of :data:`KEEP_KEYS`)."""
    keys: dict[int, int] = {}
    for n in postorder(x):
        _node_key_reference(n, keys)
    return keys[id(x)]


def node_key(n: Real, keys: dict[int, int]) -> int:
    """The structure key of node ``n``, given those of its operands in ``keys`` (by ``id``);
    it is recorded there too."""
    if KEEP_KEYS:
        gen = _GEN[0]
        k = keys[id(n)] = n._skey if n._sgen == gen else _key_of(n, gen)
        return k
    return _node_key_reference(n, keys)


def _node_key_reference(n: Real, keys: dict[int, int]) -> int:
    op = n._op
    if op == LEAF:
        t: Any = (op, n._q)
    elif op == PARAM:
        t = (op, n._q.name)
    elif op in (ROOT, NEG):
        t = (op, n._k, keys[id(n._args[0])])
    else:
        t = (op, keys[id(n._args[0])], keys[id(n._args[1])])
    k = keys[id(n)] = STRUCTURE.setdefault(t, len(STRUCTURE))
    return k
