"""Exact real algebraic numbers: robot positions, path lengths and ``2**eps`` as lazy expressions.

Based on: docs/design.md sections 2.7, 2.9-2.11 and 4.  A stop after a metric step of the robot is
``p + d*(v - p)/|v - p|``; later steps start from such points, so coordinates live in an iterated
square-root field, path lengths are sums of square roots and the randomized strategy brings
``2**eps`` (the real ``b``-th root of ``2**a`` for ``eps = a/b``).  A :class:`Real` is a directed
acyclic graph over exact rationals with the operations ``+ - * /``, integer powers and real
``k``-th roots.  Nothing is ever decided from a float or a tolerance:

* a sign is decided by python-flint ``arb`` balls at rising precision (64, 128, 256, ... bits);
  the first ball that excludes 0 decides;
* a rational combination of square roots of rationals (path lengths through rational
  vertices) is tested for zero exactly by Besicovitch's linear independence theorem;
* a zero by construction (a point built on a line, tested against that line) is proved by
  expanding the expression as a quotient of polynomials in its radicals, reduced by
  ``r**k = radicand``: a zero numerator is an identity of the ring (the "formal" route, tried
  where the separation bound below would be expensive);
* while the balls keep containing 0, the BFMSS separation bound (Burnikel, Fleischer, Mehlhorn,
  Schirra; the k-th root rule that keeps the degree at ``D``, see ``docs/algebraic.md``) gives a
  number ``B`` of bits such that a non-zero value has ``|E| >= 2**-B``: a ball inside
  ``(-2**-B, 2**-B)`` proves ``E == 0``.  This makes the decision total up to the precision
  budget :data:`MAX_PRECISION`;
* beyond that budget, small expressions go to sympy's ``minimal_polynomial`` (its result is
  cross-checked against the ball, and a Cauchy root bound of the polynomial then decides the sign
  exactly);
* otherwise :class:`~exactstreet.errors.UndecidedError` is raised, naming the expression.

Rationals (``int``, ``Fraction``, ``Q``) mix in freely and fold: rational op rational stays a
plain ``Q`` and :func:`sqrt` of a rational square is a rational, so purely rational computations
never build an expression.  Results of this module are therefore ``Q | Real``.

Invariants that make every ball computable: a root node's radicand and a divisor were decided
exactly (positive, respectively non-zero) when the node was built, so rising precision always
shrinks the balls to the value.  A node decided equal to zero is collapsed in place into the
rational leaf 0 (value preserving), so later expressions that contain it get smaller bounds.

:class:`Real` is not hashable: ``==`` is exact equality of values (``sqrt(8) == 2*sqrt(2)``), and
no cheap hash respects it.  Arithmetic sets python-flint's global precision for the duration of
an evaluation; this module is not thread-safe.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, NamedTuple

import flint

from ..errors import UndecidedError
from . import realroots
from .rational import Q, rational_to_decimal, rational_to_str

try:  # pragma: no branch - which branch runs depends on the machine
    from gmpy2 import iroot as _gmpy_iroot
except ImportError:  # pragma: no cover - exercised only without gmpy2
    _gmpy_iroot = None

__all__ = [
    "PIECE_PRECISIONS",
    "ZERO_TEST_MAX_POINTS",
    "ForkNeeded",
    "ParamInfo",
    "PieceContext",
    "Side",
    "SideUndecided",
    "clear_zero_cache",
    "SplitNeeded",
    "depends_on_parameters",
    "exact_root",
    "param",
    "param_info",
    "parameters",
    "sign_if_constant",
    "substitute",
    "to_dag",
    "taylor",
    "zero_count_bound",
    "FORMAL_MAX_POLY_TERMS",
    "FORMAL_MAX_WORK",
    "FORMAL_MIN_BITS",
    "LINEAR_MAX_TERMS",
    "LINEAR_MAX_TESTS",
    "MAX_PRECISION",
    "START_PRECISION",
    "SYMPY_MAX_DEGREE",
    "SYMPY_MAX_NODES",
    "Real",
    "SignDecision",
    "crossing_parameter",
    "decide_sign",
    "distance",
    "enclosure",
    "exact_sum",
    "is_real",
    "length_sum",
    "orientation",
    "point_toward",
    "pow2",
    "root",
    "norm_zero_bound",
    "separation_bits",
    "sign",
    "sqrt",
    "to_decimal",
]

#: Working precision (bits) of the first ball of a sign decision.
START_PRECISION = 64
#: Largest working precision (bits) of any ball; the precision budget of every decision.
#: 2**18 bits are about 79,000 decimal digits; one ball of a 100-node expression at this
#: precision costs a fraction of a second.
MAX_PRECISION = 1 << 20
#: The sympy route is tried only when the degree bound ``D`` is at most this ...
SYMPY_MAX_DEGREE = 16
#: ... and the expression has at most this many distinct nodes (sympy has no time-out).
SYMPY_MAX_NODES = 40

_ROUTES = ("ball", "linear", "formal", "norm", "bound", "sympy")
_EXACT = 1 << 62  # precision of a ball that is exact (a dyadic leaf, a collapsed zero)

_LEAF, _ADD, _SUB, _MUL, _DIV, _NEG, _ROOT = range(7)
#: A parameter leaf (:func:`param`): a real variable ranging over a rational interval.
_PARAM = 7
_OPS = {_ADD: "+", _SUB: "-", _MUL: "*", _DIV: "/"}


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

    __slots__ = ("_op", "_args", "_k", "_q", "_sign", "_ball", "_prec", "_bits", "_dep")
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
        return self._op == _LEAF

    def summary(self, width: int = 160) -> str:
        """One line describing the expression: size, radicals, degree bound, separation bits and
        the start of its text (used in :class:`~exactstreet.errors.UndecidedError`)."""
        info = _bound_info(self)
        return (f"{info.nodes} nodes, {info.radicals} distinct radicals, degree bound "
                f"D={_short_int(info.degree)}, separation bound 2^-{_short_int(info.bits)}: "
                f"{_text(self, width)}")

    def __repr__(self) -> str:
        return f"Real({_text(self, 200)!r})"

    def __str__(self) -> str:
        return _text(self, 200)

    # -- arithmetic --------------------------------------------------------------------------

    def __add__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if self._op == _LEAF and o._op == _LEAF:
                return self._q + o._q
            return _node(_ADD, (self, o))
        if not o:
            return self
        if self._op == _LEAF:
            return self._q + o
        return _node(_ADD, (self, _leaf(o)))

    def __radd__(self, other: Any) -> Any:
        return self.__add__(other)

    def __sub__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if o is self:
            return Q(0)
        if type(o) is Real:
            if self._op == _LEAF and o._op == _LEAF:
                return self._q - o._q
            return _node(_SUB, (self, o))
        if not o:
            return self
        if self._op == _LEAF:
            return self._q - o
        return _node(_SUB, (self, _leaf(o)))

    def __rsub__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if self._op == _LEAF:
            return o - self._q
        if not o:
            return -self
        return _node(_SUB, (_leaf(o), self))

    def __mul__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if self._op == _LEAF and o._op == _LEAF:
                return self._q * o._q
            if self._op == _LEAF:
                return o.__mul__(self._q)
            if o._op == _LEAF:
                return self.__mul__(o._q)
            return _node(_MUL, (self, o))
        if not o:
            return Q(0)
        if o == 1:
            return self
        if o == -1:
            return -self
        if self._op == _LEAF:
            return self._q * o
        return _node(_MUL, (_leaf(o), self))

    def __rmul__(self, other: Any) -> Any:
        return self.__mul__(other)

    def __truediv__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if type(o) is Real:
            if o._op == _LEAF:
                return self.__truediv__(o._q)
            if o is self or (self._dep and o._dep and _structure_key(self) == _structure_key(o)):
                # self is a divisor-to-be: it must be non-zero.  Two copies of one expression
                # of the parameters (built twice by the world: a crossing parameter whose
                # intersection is the segment's end) are one function, so the quotient is 1:
                # as a node its ball over a box where the divisor's ball holds 0 is not finite,
                # and every later sign of the box would split (wide-funnel: ~2,000 boxes)
                if _decide(self).sign == 0:
                    raise ZeroDivisionError(f"division by an expression equal to zero: {o}")
                return Q(1)
            if _decide(o).sign == 0:
                raise ZeroDivisionError(f"division by an expression equal to zero: {o}")
            return _node(_DIV, (self, o))
        if not o:
            raise ZeroDivisionError("division of a Real by zero")
        if o == 1:
            return self
        if self._op == _LEAF:
            return self._q / o
        return _node(_MUL, (_leaf(1 / Q(o)), self))

    def __rtruediv__(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        if self._op == _LEAF:
            if not self._q:
                raise ZeroDivisionError("division by zero")
            return o / self._q
        if _decide(self).sign == 0:
            raise ZeroDivisionError(f"division by an expression equal to zero: {self}")
        if not o:
            return Q(0)
        return _node(_DIV, (_leaf(o), self))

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
        if self._op == _LEAF:
            return -self._q
        if self._op == _NEG:
            return self._args[0]
        return _node(_NEG, (self,))

    def __pos__(self) -> Real:
        return self

    def __abs__(self) -> Any:
        return -self if _decide(self).sign < 0 else self

    # -- exact predicates --------------------------------------------------------------------

    def sign(self) -> int:
        """The exact sign, -1, 0 or 1 (see :func:`decide_sign`).

        Raises :class:`~exactstreet.errors.UndecidedError` beyond the budget.

        >>> (sqrt(8) - 2 * sqrt(2)).sign(), (sqrt(3) - sqrt(2)).sign()
        (0, 1)
        """
        return _decide(self).sign

    def _compare(self, other: Any) -> Any:
        o = _coerce(other)
        if o is NotImplemented:
            return NotImplemented
        d = self - o
        return d.sign() if type(d) is Real else (d > 0) - (d < 0)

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


def _coerce(value: Any) -> Any:
    """A Real stays, a rational becomes ``Q``, anything else (float, bool, str) is refused."""
    if type(value) is Real:
        return value
    q = _rational(value)
    return NotImplemented if q is None else q


def _num(value: Any, what: str) -> Any:
    v = _coerce(value)
    if v is NotImplemented:
        raise TypeError(f"{what}: expected a rational or a Real, got {type(value).__name__}"
                        + (" (floats are refused: not exact)" if isinstance(value, float) else ""))
    if type(v) is Real and v._op == _LEAF:
        return v._q
    return v


def _leaf(q: Any) -> Real:
    n = object.__new__(Real)
    n._op, n._args, n._k, n._q = _LEAF, (), 0, q
    n._sign = (q > 0) - (q < 0)
    n._ball, n._prec, n._bits, n._dep = None, 0, None, 0
    return n


def _node(op: int, args: tuple[Real, ...], k: int = 0) -> Real:
    n = object.__new__(Real)
    n._op, n._args, n._k, n._q = op, args, k, None
    n._ball, n._prec, n._bits = None, 0, None
    # the parameters (bit mask of their ids) the value depends on; 0 for a constant
    n._dep = args[0]._dep | args[1]._dep if len(args) == 2 else args[0]._dep
    # signs implied by the operands' known signs: free decisions (a length sum is positive)
    s = None
    if op == _ROOT:
        s = 1  # the radicand was decided positive before the node was built
    elif op == _NEG:
        s0 = args[0]._sign
        s = None if s0 is None else -s0
    else:
        s1, s2 = args[0]._sign, args[1]._sign
        if s1 is not None and s2 is not None:
            if op in (_MUL, _DIV):
                s = s1 * s2
            else:
                if op == _SUB:
                    s2 = -s2
                if s1 == s2 or s2 == 0:
                    s = s1
                elif s1 == 0:
                    s = s2
    n._sign = s
    return n


def _iroot(n: int, k: int) -> tuple[int, bool]:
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
    v = _num(x, "root")
    s = v.sign() if type(v) is Real else (v > 0) - (v < 0)
    if s == 0:
        return Q(0)
    if s < 0:
        if k % 2 == 0:
            raise ValueError(f"even root of a negative number: {v}")
        return -root(-v, k)
    if type(v) is not Real:
        num, ok_num = _iroot(int(v.numerator), k)
        den, ok_den = _iroot(int(v.denominator), k)
        if ok_num and ok_den:
            return Q(num, den)
        return _node(_ROOT, (_leaf(v),), k)
    return _node(_ROOT, (v,), k)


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
    return scale * _node(_ROOT, (_leaf(Q(2)),), b) ** r


def is_real(value: object) -> bool:
    """Whether ``value`` is a :class:`Real` expression (as opposed to a plain rational)."""
    return type(value) is Real


# -- ball evaluation ---------------------------------------------------------------------------


def _to_arb(q: Any) -> Any:
    return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))


def _eval(x: Real, prec: int) -> Any:
    """An ``arb`` ball containing ``x``, computed at working precision ``prec`` (cached; a ball
    computed before at a higher precision is reused)."""
    if x._prec >= prec:
        return x._ball
    with flint.ctx.workprec(prec):
        stack = [x]
        while stack:
            n = stack[-1]
            if n._prec >= prec:
                stack.pop()
                continue
            op = n._op
            if op == _LEAF:
                b = _to_arb(n._q)
                n._ball, n._prec = b, (_EXACT if b.rad() == 0 else prec)
                stack.pop()
                continue
            if op == _PARAM:
                b = _param_ball(n._q)
                n._ball, n._prec = b, (_EXACT if _param_exact(n._q) else prec)
                stack.pop()
                continue
            pending = [c for c in n._args if c._prec < prec]
            if pending:
                stack.extend(pending)
                continue
            a = n._args[0]._ball
            if op == _ADD:
                b = a + n._args[1]._ball
            elif op == _SUB:
                b = a - n._args[1]._ball
            elif op == _MUL:
                b = a * n._args[1]._ball
            elif op == _DIV:
                b = a / n._args[1]._ball
            elif op == _NEG:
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
    return x._ball


def _dyadic(arf_like: Any) -> Any:
    m, e = arf_like.man_exp()
    m, e = int(m), int(e)
    return Q(m * (1 << e)) if e >= 0 else Q(m, 1 << -e)


def _interval(ball: Any) -> tuple[Any, Any] | None:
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


def _postorder(x: Real) -> list[Real]:
    """The distinct nodes of the DAG below ``x``, children before parents (no recursion)."""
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
        stack.extend((c, False) for c in n._args if id(c) not in seen)
    return order


def _bound_info(x: Real) -> _BoundInfo:
    """BFMSS bound of ``x`` (see docs/algebraic.md): for every node, integer upper bounds
    ``lu >= log2 u`` and ``ll >= log2 l`` where ``E = U/L`` with algebraic integers ``U, L``
    of the field ``K`` generated by the radicals, all of whose conjugates are at most ``u``,
    respectively ``l``, in absolute value.  Then ``E != 0`` implies
    ``|E| >= 1/(u**(D-1) * l)`` with ``D >= [K:Q]``."""
    if x._bits is not None:
        return x._bits
    order = _postorder(x)
    lu: dict[int, int] = {}
    ll: dict[int, int] = {}
    key: dict[int, int] = {}  # node -> structural id (equal structure => equal value)
    intern: dict[tuple[Any, ...], int] = {}
    radicals: dict[int, int] = {}  # structural id of a radical -> its index
    for n in order:
        i, op = id(n), n._op
        if op == _LEAF or op == _PARAM:
            # a parameter is bounded by its interval's end of largest magnitude (summary only:
            # no bound is used to decide a parameter-dependent sign)
            q = n._q if op == _LEAF else max(n._q.lo, n._q.hi, key=abs)
            lu[i] = _log2_ceil(abs(int(q.numerator)))
            ll[i] = _log2_ceil(int(q.denominator))
            skey: tuple[Any, ...] = (op, q.numerator, q.denominator) if op == _LEAF else (
                op, n._q.ident)
        else:
            a = id(n._args[0])
            skey = (op, n._k, *(key[id(c)] for c in n._args))
            if op == _NEG:
                lu[i], ll[i] = lu[a], ll[a]
            elif op == _ROOT:
                k, u1, l1 = n._k, lu[a], ll[a]
                # E1**(1/k) = (U1 L1**(k-1))**(1/k) / L1 = U1 / (U1**(k-1) L1)**(1/k): both
                # quotients of algebraic integers of K (E1 != 0); keep the smaller numerator
                if u1 >= l1:
                    lu[i], ll[i] = -(-(u1 + (k - 1) * l1) // k), l1
                else:
                    lu[i], ll[i] = u1, -(-((k - 1) * u1 + l1) // k)
            else:
                b = id(n._args[1])
                if op in (_ADD, _SUB):
                    lu[i] = max(lu[a] + ll[b], ll[a] + lu[b]) + 1
                    ll[i] = ll[a] + ll[b]
                elif op == _MUL:
                    lu[i], ll[i] = lu[a] + lu[b], ll[a] + ll[b]
                else:
                    lu[i], ll[i] = lu[a] + ll[b], ll[a] + lu[b]
        sid = intern.setdefault(skey, len(intern))
        key[i] = sid
        if op == _ROOT:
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
    v = _num(x, "separation_bits")
    if type(v) is not Real:
        return _log2_ceil(int(v.denominator))
    return _bound_info(v).bits


# -- sign decision -----------------------------------------------------------------------------


def _collapse_to_zero(x: Real) -> None:
    # value preserving: x is exactly 0, and every cached ball of an ancestor still holds
    x._op, x._args, x._k, x._q = _LEAF, (), 0, Q(0)
    x._sign, x._ball, x._prec, x._bits, x._dep = 0, flint.arb(0), _EXACT, None, 0


def _decide(x: Real, routes: tuple[str, ...] = _ROUTES) -> SignDecision:
    if x._sign is not None:
        return SignDecision(x._sign, "cached", 0)
    if x._dep:
        return _decide_piece(x)
    for r in routes:
        if r not in _ROUTES:
            raise ValueError(f"unknown route {r!r}; choose from {_ROUTES}")
    bits = None  # None: not computed; -1: beyond the budget
    nonzero = False  # proved by the linear route: only the balls' sign is missing
    linear_tried = "linear" not in routes
    formal_tried = "formal" not in routes
    norm_tried = "norm" not in routes
    prec = START_PRECISION
    if routes != ("sympy",):
        while prec <= MAX_PRECISION:
            ball = _eval(x, prec)
            if ball > 0 or ball < 0:
                s = 1 if ball > 0 else -1
                x._sign = s
                return SignDecision(s, "ball" if not nonzero else "linear", prec)
            # the exact routes are consulted only when a ball failed: easy decisions never
            # pay for them
            if not linear_tried:
                linear_tried = True
                zero = _linear_zero(x)
                if zero:
                    _collapse_to_zero(x)
                    return SignDecision(0, "linear", prec)
                nonzero = zero is False
            if bits is None and ("bound" in routes or not formal_tried) and not nonzero:
                # a ball of radius below 2**-B needs about B bits beyond the magnitude of x
                bits = _bound_info(x).bits
                if bits >= MAX_PRECISION:
                    bits = -1
            # where the bound is expensive: the roots of a polynomial multiple, isolated
            if not norm_tried and not nonzero and (bits is not None and (
                    bits < 0 or bits > FORMAL_MIN_BITS) or "bound" not in routes):
                norm_tried = True
                got = _norm_sign(x, ball)
                if got is not None:
                    if got == 0:
                        _collapse_to_zero(x)
                    else:
                        x._sign = got
                    return SignDecision(got, "norm", prec)
            if not formal_tried and not nonzero:
                formal_tried = True
                # only where the bound is expensive (or not allowed): a small bound decides a
                # zero at about B bits, more cheaply than the expansion
                if (bits < 0 or bits > FORMAL_MIN_BITS or "bound" not in routes) \
                        and _formal_zero(x):
                    _collapse_to_zero(x)
                    return SignDecision(0, "formal", prec)
            bound_usable = "bound" in routes and bits is not None and bits >= 0
            if bound_usable and not nonzero:
                iv = _interval(ball)
                if iv is not None and max(-iv[0], iv[1]) < Q(1, 1 << bits):
                    _collapse_to_zero(x)
                    return SignDecision(0, "bound", prec)
            if "ball" not in routes and not nonzero and not bound_usable:
                break
            prec *= 2
    if "sympy" in routes and not nonzero:
        decided = _sympy_sign(x)
        if decided is not None:
            return decided
    raise UndecidedError(f"sign undecided within {MAX_PRECISION} bits: {x.summary()}")


# -- the linear route: Q-linear combinations of square roots of rationals ----------------------

_SMALL_PRIMES = [p for p in range(2, 1000) if all(p % d for d in range(2, int(p**0.5) + 1))]
#: Largest number of terms, and of pairwise square tests, the linear route accepts.
LINEAR_MAX_TERMS = 1 << 14
LINEAR_MAX_TESTS = 1 << 20


def _linear_form(x: Real) -> dict[int, Any] | None:
    """``x`` as ``sum c_m * sqrt(m)`` over positive integers ``m`` (``m = 1``: the rational
    part), when ``x`` is built from rationals, square roots of rationals, ``+ -``, and ``*``
    and ``/`` by rationals or (``*``) by such forms; else None."""
    forms: dict[int, dict[int, Any]] = {}
    for n in _postorder(x):
        op = n._op
        if op == _LEAF:
            f = {1: n._q} if n._q else {}
        elif op == _ROOT:
            a = n._args[0]
            if n._k != 2 or a._op != _LEAF:
                return None
            num, den = int(a._q.numerator), int(a._q.denominator)
            f = {num * den: Q(1, den)}  # sqrt(num/den) = sqrt(num*den)/den
        else:
            fa = forms[id(n._args[0])]
            if op == _NEG:
                f = {m: -c for m, c in fa.items()}
            elif op in (_ADD, _SUB):
                f = dict(fa)
                sgn = 1 if op == _ADD else -1
                for m, c in forms[id(n._args[1])].items():
                    f[m] = f.get(m, 0) + sgn * c
            elif op == _MUL:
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


def _square_free_small(m: int) -> tuple[int, int, int]:
    """``m = s**2 * core * rest`` with ``core`` a square-free product of primes below 1000 and
    ``rest`` free of such primes; returns ``(s, core, rest)``."""
    s, core = 1, 1
    for p in _SMALL_PRIMES:
        if m < p:
            break
        e = 0
        while m % p == 0:
            m //= p
            e += 1
        s *= p ** (e // 2)
        if e % 2:
            core *= p
    return s, core, m


def _linear_zero(x: Real) -> bool | None:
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
        s, core, rest = _square_free_small(m)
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
                r, exact = _iroot(rest * rep[0], 2)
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
    if len(f) > FORMAL_MAX_POLY_TERMS:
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
        if self.work > FORMAL_MAX_WORK:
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
                s, core, rest = _square_free_small(m)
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


def _formal_fraction(x: Real, params: bool = False) -> tuple[dict, dict] | None:
    """``(N, D)`` with ``x = N / D`` over the radical atoms (section comment), or None beyond
    :data:`FORMAL_MAX_WORK` / :data:`FORMAL_MAX_POLY_TERMS`, or when ``x`` depends on a
    parameter and ``params`` is false (with ``params``, a parameter is a free atom: see
    :func:`_formal_zero`).  Time: O(``FORMAL_MAX_WORK``)."""
    ring = _FormalRing()
    forms: dict[int, tuple[dict, dict]] = {}
    try:
        for n in _postorder(x):
            op = n._op
            if op == _LEAF:
                num, den = int(n._q.numerator), int(n._q.denominator)
                f = ({(): num} if num else {}), ({(): den} if den != 1 else _ONE)
            elif op == _PARAM:
                if not params:
                    return None  # parameter-dependent signs are decided by pieces
                f = ring.free(("p", n._q.ident))
            elif op == _ROOT:
                f = ring.atom(n._k, *forms[id(n._args[0])])
            elif op == _NEG:
                na, da = forms[id(n._args[0])]
                f = {m: -c for m, c in na.items()}, da
            else:
                (na, da), (nb, db) = forms[id(n._args[0])], forms[id(n._args[1])]
                if op in (_ADD, _SUB):
                    sgn = 1 if op == _ADD else -1
                    if da == db:
                        f = ring.reduce(ring.add(na, nb, sgn), da)
                    else:
                        f = ring.reduce(ring.add(ring.mul(na, db), ring.mul(nb, da), sgn),
                                        ring.mul(da, db))
                elif op == _MUL:
                    f = ring.reduce(ring.mul(na, nb), ring.mul(da, db))
                else:
                    if not nb:  # pragma: no cover - a divisor was decided non-zero
                        return None
                    f = ring.reduce(ring.mul(na, db), ring.mul(da, nb))
            forms[id(n)] = f
    except _FormalBudget:
        return None
    return forms[id(x)]


#: Outcomes of :func:`_formal_zero` by structure key (:func:`_structure_key`): a walk asks the
#: same zero test, rebuilt, at every step.  Equal structure means equal value, so a proof is
#: reused; a failure only skips a route.  Cleared by :func:`clear_zero_cache`.
_FORMAL_CACHE: dict[int, bool] = {}


def _formal_zero(x: Real, params: bool = False) -> bool:
    """Whether the numerator of :func:`_formal_fraction` is the zero polynomial: a proof that
    ``x == 0``; ``False`` proves nothing.

    ``params``: parameters are free atoms (no relation).  Every step of the expansion is then
    an identity of functions on the whole box — each radicand was decided positive and each
    divisor non-zero over the box when its node was built, so ``r**k = radicand`` and every
    quotient hold at every point, and the denominator ``D`` is non-zero at every point (a
    product of denominators and of divisors' numerators) — so a zero numerator proves ``x``
    identically zero on the box.  This is what decides the coincidences of a parametric walk
    that hold only through a radical's square (two critical lines crossed at one point of a
    step of length ``u * m``)."""
    key = _structure_key(x) * 2 + params
    known = _FORMAL_CACHE.get(key)
    if known is None:
        f = _formal_fraction(x, params)
        known = f is not None and not f[0]
        if len(_FORMAL_CACHE) >= 1 << 12:
            _FORMAL_CACHE.clear()
        _FORMAL_CACHE[key] = known
    return known


def decide_sign(x: Any, /, *, routes: tuple[str, ...] = _ROUTES) -> SignDecision:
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
    v = _num(x, "decide_sign")
    if type(v) is not Real:
        return SignDecision((v > 0) - (v < 0), "rational", 0)
    return _decide(v, routes)


def sign(x: Any, /) -> int:
    """The exact sign (-1, 0, 1) of a rational or a :class:`Real`.

    >>> sign(Q(-1, 3)), sign(pow2(Q(1, 3)) * pow2(Q(2, 3)) - 2)
    (-1, 0)
    """
    v = _num(x, "sign")
    if type(v) is not Real:
        return (v > 0) - (v < 0)
    return _decide(v).sign


# -- the sympy route ---------------------------------------------------------------------------


def _to_sympy(x: Real) -> Any:
    import sympy

    memo: dict[int, Any] = {}
    for n in _postorder(x):
        op = n._op
        if op == _LEAF:
            e = sympy.Rational(int(n._q.numerator), int(n._q.denominator))
        else:
            a = memo[id(n._args[0])]
            if op == _NEG:
                e = -a
            elif op == _ROOT:
                e = sympy.root(a, n._k)  # principal root of a positive real: the real root
            else:
                b = memo[id(n._args[1])]
                e = a + b if op == _ADD else a - b if op == _SUB else a * b if op == _MUL \
                    else a / b
        memo[id(n)] = e
    return memo[id(x)]


def _sympy_sign(x: Real) -> SignDecision | None:
    """Sign from sympy's minimal polynomial ``P`` of ``x``, cross-checked against balls.

    ``deg P == 1`` gives the rational value ``-a0/a1`` (it must lie in the ball).  Otherwise
    ``x`` is irrational, hence non-zero, and (Cauchy's bound applied to the reversed
    polynomial) ``|x| >= |a0| / (|a0| + max |a_i|)``; balls then decide the sign, and a ball
    inside that bound contradicts sympy, which is reported."""
    info = _bound_info(x)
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
        iv = _interval(_eval(x, prec))
        while iv is None and prec < MAX_PRECISION:
            prec *= 2
            iv = _interval(_eval(x, prec))
        if iv is None or not iv[0] <= value <= iv[1]:
            raise UndecidedError(f"sympy's minimal polynomial {poly.as_expr()} contradicts "
                                 f"the ball at {prec} bits: {x.summary()}")
        if value == 0:
            _collapse_to_zero(x)
            return SignDecision(0, "sympy", prec)
        x._sign = 1 if value > 0 else -1
        return SignDecision(x._sign, "sympy", prec)
    a0 = abs(coeffs[-1])
    if a0 == 0:  # pragma: no cover - a minimal polynomial of degree >= 2 has a0 != 0
        return None
    lower = Q(a0, a0 + max(abs(c) for c in coeffs[:-1]))
    while prec <= MAX_PRECISION:
        ball = _eval(x, prec)
        if ball > 0 or ball < 0:
            x._sign = 1 if ball > 0 else -1
            return SignDecision(x._sign, "sympy", prec)
        iv = _interval(ball)
        if iv is not None and max(-iv[0], iv[1]) < lower:
            raise UndecidedError(f"sympy's minimal polynomial {poly.as_expr()} contradicts "
                                 f"the ball at {prec} bits: {x.summary()}")
        prec *= 2
    return None  # pragma: no cover - the bound above is reached long before MAX_PRECISION


# -- enclosures and decimals -------------------------------------------------------------------


def enclosure(x: Any, /, prec_bits: int) -> tuple[Any, Any]:
    """Rationals ``(lo, hi)`` with ``lo <= x <= hi`` and ``hi - lo <= 2**-prec_bits``.

    The working precision rises until the width is reached (``UndecidedError`` beyond
    :data:`MAX_PRECISION`).  A rational ``x`` gives ``(x, x)``.

    >>> lo, hi = enclosure(sqrt(2), 20)
    >>> lo <= sqrt(2) <= hi and hi - lo <= Q(1, 2**20)
    True
    """
    v = _num(x, "enclosure")
    if type(v) is not Real:
        return v, v
    _no_parameters(v, "enclosure")
    width = Q(1, 1 << max(prec_bits, 0)) if prec_bits >= 0 else Q(1 << -prec_bits)
    prec = max(START_PRECISION, prec_bits + 32)
    while prec <= MAX_PRECISION:
        iv = _interval(_eval(v, prec))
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
    v = _num(x, "to_decimal")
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
        iv = _interval(_eval(v, prec))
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


def _text(x: Real, width: int) -> str:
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
        if op == _PARAM:
            put(n._q.name)
        elif op == _LEAF:
            t = _short_rational(n._q, room[0])
            put(t if top or (n._q >= 0 and "/" not in t) else f"({t})")
        elif op == _NEG:
            if put("-("):
                walk(n._args[0], True)
                put(")")
        elif op == _ROOT:
            if put("sqrt(" if n._k == 2 else "root("):
                walk(n._args[0], True)
                put(")" if n._k == 2 else f", {n._k})")
        else:
            if top or put("("):
                walk(n._args[0], False)
                if put(f" {_OPS[op]} "):
                    walk(n._args[1], False)
                if not top:
                    put(")")

    walk(x, True)
    text = "".join(out)
    return text[: max(width - 1, 0)] + "…" if cut[0] else text


# -- geometry-facing constructions -------------------------------------------------------------


def _point(p: Any, what: str) -> tuple[Any, Any]:
    try:
        x, y = p
    except (TypeError, ValueError):
        raise TypeError(f"{what}: expected a point (x, y), got {p!r}") from None
    return _num(x, f"{what}[0]"), _num(y, f"{what}[1]")


def exact_sum(values: Any, /) -> Any:
    """The exact sum of rationals and Reals, added as a balanced tree (depth O(log n), so
    balls lose little precision), rational terms first folded into one.

    >>> exact_sum([1, Q(1, 2), sqrt(2), sqrt(2)]) == Q(3, 2) + sqrt(8)
    True
    """
    rational: Any = Q(0)
    reals: list[Any] = []
    for i, value in enumerate(values):
        v = _num(value, f"values[{i}]")
        if type(v) is Real:
            reals.append(v)
        else:
            rational += v
    while len(reals) > 1:
        reals = [reals[i] + reals[i + 1] if i + 1 < len(reals) else reals[i]
                 for i in range(0, len(reals), 2)]
    return rational + reals[0] if reals else rational


def distance(p: Any, q: Any, /) -> Any:
    """Exact Euclidean distance (a rational when the squared distance is a rational square).

    >>> distance((0, 0), (3, 4)), distance((0, 0), (1, 1)) == sqrt(2)
    (mpq(5,1), True)
    """
    px, py = _point(p, "p")
    qx, qy = _point(q, "q")
    dx, dy = qx - px, qy - py
    return sqrt(dx * dx + dy * dy)


def length_sum(points: Any, /) -> Any:
    """Exact length of the polygonal path through ``points`` (a sum of square roots; 0 for fewer
    than two points), summed by :func:`exact_sum`.

    Based on: docs/design.md section 2.9 (a shortest path is a vertex chain; its length is a sum of
    square roots).  Time: O(n) constructions.

    >>> length_sum([(0, 0), (3, 4), (3, 5)])
    mpq(6,1)
    >>> length_sum([(0, 0), (1, 1), (2, 0)]) == 2 * sqrt(2)
    True
    """
    pts = [_point(p, f"points[{i}]") for i, p in enumerate(points)]
    return exact_sum(distance(pts[i], pts[i + 1]) for i in range(len(pts) - 1))


def point_toward(p: Any, v: Any, d: Any, /) -> tuple[Any, Any]:
    """The point at Euclidean distance ``d`` from ``p`` on the ray from ``p`` through ``v``:
    ``p + d*(v - p)/|v - p|``.

    Based on: docs/design.md section 2.7 (a metric step of length ``d`` toward a vertex).  No
    clipping: ``d > |v - p|`` lands beyond ``v``.  ``d == 0`` returns ``p``.  Raises
    ``ValueError`` if ``p == v`` (no direction) or ``d < 0`` (both decided exactly).
    ``distance(p, point_toward(p, v, d)) == d`` holds exactly.

    >>> point_toward((0, 0), (6, 8), 5)
    (mpq(3,1), mpq(4,1))
    >>> x, y = point_toward((0, 0), (1, 1), 1)
    >>> x == y == sqrt(2) / 2
    True
    """
    px, py = _point(p, "p")
    vx, vy = _point(v, "v")
    dd = _num(d, "d")
    s = sign(dd)
    if s < 0:
        raise ValueError(f"point_toward: negative length {dd}")
    dx, dy = vx - px, vy - py
    n2 = dx * dx + dy * dy
    if sign(n2) == 0:
        raise ValueError("point_toward: p equals v, there is no direction")
    if s == 0:
        return px, py
    f = dd / sqrt(n2)
    return px + f * dx, py + f * dy


def crossing_parameter(p: Any, v: Any, a: Any, b: Any, /) -> Any | None:
    """The parameter ``lam`` where the motion ``p + lam*(v - p)`` meets the line through
    ``a != b``, or ``None`` when the motion is parallel to that line (including motion along
    it).  Any real ``lam`` is returned (negative: behind ``p``; above 1: beyond ``v``).

    Based on: docs/design.md section 2.5 (events along a motion segment are crossings of critical
    lines).  Time: O(1) constructions and one exact sign.  Raises ``ValueError`` if ``p == v``
    or ``a == b``.

    >>> crossing_parameter((0, 0), (2, 0), (1, -1), (1, 5))
    mpq(1,2)
    >>> crossing_parameter((0, 0), (2, 0), (0, 1), (1, 1)) is None
    True
    """
    px, py = _point(p, "p")
    vx, vy = _point(v, "v")
    ax, ay = _point(a, "a")
    bx, by = _point(b, "b")
    wx, wy = vx - px, vy - py
    ex, ey = bx - ax, by - ay
    if sign(wx * wx + wy * wy) == 0:
        raise ValueError("crossing_parameter: p equals v, the motion has no direction")
    if sign(ex * ex + ey * ey) == 0:
        raise ValueError("crossing_parameter: a equals b, there is no line")
    # p + lam*w lies on the line iff cross(e, p + lam*w - a) = 0
    den = ex * wy - ey * wx
    if sign(den) == 0:
        return None
    return (ex * (ay - py) - ey * (ax - px)) / den


def orientation(a: Any, b: Any, c: Any, /) -> int:
    """Exact orientation of ``a, b, c`` for points with rational or Real coordinates: 1 if ``c``
    lies left of the directed line ``a -> b``, -1 if right, 0 if collinear (or two coincide).

    Plain ints, since this module sits below the kernel; the kernel wraps them in its
    ``Orientation`` enum.  Time: O(1) constructions and one exact sign.

    >>> orientation((0, 0), (1, 1), (sqrt(2), sqrt(2))), orientation((0, 0), (1, 0), (0, 1))
    (0, 1)
    """
    ax, ay = _point(a, "a")
    bx, by = _point(b, "b")
    cx, cy = _point(c, "c")
    return sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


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
#   proves the sign on the whole box; so does the mean value form (:func:`_mean_value_ball`),
#   much tighter on a narrow box;
# * an expression that is the zero polynomial formally (:func:`_formally_zero`) is zero;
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
    n._op, n._args, n._k, n._q = _PARAM, (), ident, ParamInfo(str(name), a, b, ident)
    n._sign = 1 if a > 0 else (-1 if b < 0 else None)
    n._ball, n._prec, n._bits, n._dep = None, 0, None, 1 << ident
    return n


def param_info(x: Any, /) -> ParamInfo | None:
    """The :class:`ParamInfo` of a parameter leaf, else ``None``."""
    return x._q if type(x) is Real and x._op == _PARAM else None


def parameters(x: Any, /) -> tuple[Real, ...]:
    """The parameter leaves ``x`` depends on, in order of creation (empty for a constant)."""
    if type(x) is not Real or not x._dep:
        return ()
    found = [n for n in _postorder(x) if n._op == _PARAM]
    return tuple(sorted(found, key=lambda n: n._q.ident))


def depends_on_parameters(x: Any, /) -> bool:
    """Whether ``x`` is an expression in at least one :func:`param`."""
    return type(x) is Real and bool(x._dep)


def _param_ball(info: ParamInfo) -> Any:
    lo, hi = _to_arb(info.lo), _to_arb(info.hi)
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


class PieceContext:
    """How undecided parameter-dependent signs are handled while the context is active
    (``with PieceContext(...):``; not re-entrant, not thread-safe).

    ``fork=False``: raise :class:`SplitNeeded` (the default without a context).
    ``fork=True``: the ``k``-th undecided sign takes ``choices[k]`` if given, else
    :class:`ForkNeeded` is raised with the outcomes the caller must try: ``(-1, 1)`` for the
    first fork when the expression was shown *not* identically zero (its zeros are finitely
    many, a set of measure zero), ``(-1, 0, 1)`` otherwise.  After the first fork the
    identically-zero test is skipped: the branch's expressions need not be defined on the whole
    box any more, and the balls are valid only on the part of the box the branch describes."""

    _active: PieceContext | None = None

    def __init__(self, *, fork: bool = False, choices: tuple[int, ...] = (),
                 side: Side | None = None, side_fork: bool = False) -> None:
        self.fork = fork or side is not None
        self.choices = tuple(choices)
        #: A one-sided walk (:class:`Side`): signs of the cut parameter alone that no ball
        #: decides go to :func:`_decide_side`; nothing forks beyond ``choices``.
        self.side = side
        #: A *forked* one-sided walk: a sign after the pivot that neither the ball tests nor
        #: the side rule prove takes the next of ``choices`` (or raises :class:`ForkNeeded`)
        #: instead of failing the side; every sign the side rule proves stays proved.
        self.side_fork = side_fork
        #: The first expression that took a choice (a one-sided walk's pivot).
        self.pivot: Real | None = None
        self.used = 0
        #: Signs chosen so far, by normalised formal polynomial (see ``_normal_key``).
        self.forced: dict[Any, int] = {}
        self.intern: dict[Any, int] = {}
        #: Counters for reports: ball decisions, identically-zero proofs, exact grid points.
        self.stats = {"ball": 0, "zero": 0, "grid_points": 0, "split": 0, "monotone": 0,
                      "side": 0}

    def __enter__(self) -> PieceContext:
        if PieceContext._active is not None:
            raise RuntimeError("PieceContext is not re-entrant")
        PieceContext._active = self
        return self

    def __exit__(self, *exc: Any) -> None:
        PieceContext._active = None

    @property
    def forked(self) -> bool:
        return self.used > 0

    def forced_sign(self, x: Real, key: Any, s0: int) -> SignDecision | None:
        """The sign already chosen for ``x``'s normalised expression ``key`` (``x = s0 *``
        that expression), so a branch never contradicts itself; else ``None``."""
        if key not in self.forced:
            return None
        x._sign = s0 * self.forced[key]
        return SignDecision(x._sign, "fork", 0)

    def next_choice(self, x: Real, key: Any, s0: int) -> SignDecision | None:
        """``x`` takes the next of ``choices`` (the first one taken is the pivot), or
        ``None`` when they are used up (the caller forks)."""
        if self.used >= len(self.choices):
            return None
        s = self.choices[self.used]
        self.used += 1
        if self.pivot is None:
            self.pivot = x
        self.forced[key] = s * s0
        x._sign = s
        return SignDecision(s, "fork", 0)


def _decide_piece(x: Real) -> SignDecision:
    """The sign of a parameter-dependent ``x``, constant over its box (section comment)."""
    ctx = PieceContext._active
    for prec in PIECE_PRECISIONS:
        ball = _eval(x, prec)
        if ball > 0 or ball < 0:
            x._sign = 1 if ball > 0 else -1
            if ctx is not None:
                ctx.stats["ball"] += 1
            return SignDecision(x._sign, "ball", prec)
        # a ball whose radius comes from the parameters' widths does not shrink with more
        # bits (nor one whose divisor's ball holds 0): go on only while precision matters
        if not ball.is_finite() or ball.rad() > flint.arb(2) ** (-prec // 2):
            break
    mv = _mean_value_ball(x, PIECE_PRECISIONS[0])
    if mv > 0 or mv < 0:
        x._sign = 1 if mv > 0 else -1
        if ctx is not None:
            ctx.stats["ball"] += 1
        return SignDecision(x._sign, "mean-value", PIECE_PRECISIONS[0])
    zero: bool | None = None
    grid_tried = False
    side = ctx.side if ctx is not None else None
    mono = _monotone_sign(x)
    if mono is None and (ctx is None or not ctx.forked):
        # not after a fork or a side's pivot: these rules need every radicand and divisor
        # decided on the whole box
        mono = _box_sign_norm(x)
        if mono is _DEGENERATE:
            mono = None
            zero = _identically_zero(x, ctx, cached=False)
            if zero:
                _collapse_to_zero(x)
                if ctx is not None:
                    ctx.stats["zero"] += 1
                return SignDecision(0, "zero-grid", 0)
            grid_tried = True
        if mono is None:
            mono = _rational_sign(x)
    if mono is not None:
        if mono[0] is not None:
            x._sign = mono[0]
            if ctx is not None:
                ctx.stats["monotone"] += 1
            return SignDecision(x._sign, "monotone", 0)
        zero = False  # strictly monotone: not identically zero
    if zero is None and (_formally_zero(x) or _formal_zero(x, params=True)):
        # an identity of the ring: valid on the whole box, in any fork branch
        _collapse_to_zero(x)
        if ctx is not None:
            ctx.stats["zero"] += 1
        return SignDecision(0, "zero-formal", 0)
    if zero is None and not grid_tried and (ctx is None or not ctx.forked or side is not None):
        zero = _identically_zero(x, ctx)
        if zero:
            _collapse_to_zero(x)
            if ctx is not None:
                ctx.stats["zero"] += 1
            return SignDecision(0, "zero-grid", 0)
    if side is not None and (ctx.pivot is not None or ctx.used >= len(ctx.choices)):
        # beyond the pivot: the sign on the side is proved, or the side walk fails (a plain
        # one-sided walk) or forks on it (a forked one, ``side_fork``)
        key, s0 = _normal_key(x, ctx.intern)
        got = ctx.forced_sign(x, key, s0)
        if got is not None:
            return got
        if parameters(x) == (side.param,):
            try:
                s = _decide_side(x, side, ctx.pivot)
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
        key, s0 = _normal_key(x, ctx.intern)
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


def sign_if_constant(x: Any, /) -> int | None:
    """The sign of ``x`` when balls prove it constant over the box (plain or mean value
    form), else ``None`` — no zero test, no split, no fork, nothing cached on failure.
    A rational or constant ``x`` gets its exact sign.

    >>> m = param("m", 1, 2)
    >>> sign_if_constant(m - Q(1, 2)), sign_if_constant(m - Q(3, 2))
    (1, None)
    """
    v = _num(x, "sign_if_constant")
    if type(v) is not Real:
        return (v > 0) - (v < 0)
    if v._sign is not None:
        return v._sign
    if not v._dep:
        return _decide(v).sign
    ball = _eval(v, PIECE_PRECISIONS[0])
    if not (ball > 0 or ball < 0):
        ball = _mean_value_ball(v, PIECE_PRECISIONS[0])
    if ball > 0 or ball < 0:
        v._sign = 1 if ball > 0 else -1
        return v._sign
    return None


def zero_count_bound(x: Any, p: Real, /) -> int:
    """``N`` such that ``x``, as a function of the parameter ``p`` alone (every other parameter
    fixed at any value of its interval), has at most ``N`` zeros on ``p``'s interval unless it
    vanishes identically there.

    Based on: docs/expect.md, "identically zero".  Every node gets degree bounds ``(dP, dQ)``
    of a representation ``P/Q`` by polynomials in ``p`` and the ``p``-dependent radicals
    ``y_j``: a node not depending on ``p`` is a constant ``(0, 0)``, ``p`` and each ``y_j`` are
    ``(1, 0)``, ``f +- g: (max(dPf + dQg, dPg + dQf), dQf + dQg)``, ``f*g: (dPf + dPg,
    dQf + dQg)``, ``f/g: (dPf + dQg, dQf + dPg)``.  A radical ``y = h**(1/k)`` satisfies
    ``y**k Q_h - P_h = 0`` of degree ``e = max(k + dQ_h, dP_h)``.  The function's graph lies on a
    curve of degree at most ``prod e_j`` (refined Bezout), which meets ``P_x = 0`` in at most
    ``dP_x * prod e_j`` points unless it lies in it: that is ``N``.  Time: O(nodes).

    >>> m = param("m", 1, 2)
    >>> zero_count_bound(m * m - 2, m), zero_count_bound(sqrt(m) - 1, m)
    (2, 2)
    """
    if type(x) is not Real:
        return 0
    bit = 1 << p._q.ident
    deg: dict[int, tuple[int, int]] = {}
    prod_e = 1
    for n in _postorder(x):
        i = id(n)
        if not n._dep & bit:
            deg[i] = (0, 0)
            continue
        op = n._op
        if op == _PARAM:
            deg[i] = (1, 0)
        elif op == _NEG:
            deg[i] = deg[id(n._args[0])]
        elif op == _ROOT:
            ph, qh = deg[id(n._args[0])]
            prod_e *= max(n._k + qh, ph)
            deg[i] = (1, 0)
        else:
            pf, qf = deg[id(n._args[0])]
            pg, qg = deg[id(n._args[1])]
            if op in (_ADD, _SUB):
                deg[i] = (max(pf + qg, pg + qf), qf + qg)
            elif op == _MUL:
                deg[i] = (pf + pg, qf + qg)
            else:
                deg[i] = (pf + qg, qf + pg)
    return deg[id(x)][0] * prod_e


def to_dag(x: Real, /) -> list[list[Any]] | None:
    """A constant ``x`` as its expression DAG, children before parents, the last node the
    value: ``["q", "p/q"]`` (a rational leaf), ``[op, i, j]`` (``op`` one of ``+ - * /``),
    ``["neg", i]``, ``["root", k, i]``; ``None`` when ``x`` depends on a parameter.  Rebuilding
    it with the ordinary operations gives the same number (and, the operators keeping their
    argument order, the same structure).  Time: O(nodes)."""
    if x._dep:
        return None
    index: dict[int, int] = {}
    nodes: list[list[Any]] = []
    stack: list[tuple[Any, bool]] = [(x, False)]
    while stack:
        n, ready = stack.pop()
        if id(n) in index:
            continue
        if not ready:
            stack.append((n, True))
            stack.extend((a, False) for a in reversed(n._args) if id(a) not in index)
            continue
        if n._op == _LEAF:
            spec: list[Any] = ["q", rational_to_str(n._q)]
        elif n._op in _OPS:
            spec = [_OPS[n._op], index[id(n._args[0])], index[id(n._args[1])]]
        elif n._op == _NEG:
            spec = ["neg", index[id(n._args[0])]]
        else:
            spec = ["root", int(n._k), index[id(n._args[0])]]
        index[id(n)] = len(nodes)
        nodes.append(spec)
    return nodes


def substitute(x: Any, values: Any, /) -> Any:
    """``x`` with parameters replaced: ``values`` is an iterable of pairs ``(parameter leaf,
    value)``, a value being a rational or a :class:`Real` (for instance another parameter).
    Rebuilt with the ordinary operations, so radicands and divisors are decided again at the
    substituted values (they
    were decided over the box, hence hold at any point of it).  Time: O(nodes).

    >>> m = param("m", 1, 2)
    >>> substitute(sqrt(m * m + 1), [(m, 2)]) == sqrt(5)
    True
    """
    if type(x) is not Real or not x._dep:
        return x
    by_id = {k._q.ident: v for k, v in values}
    memo: dict[int, Any] = {}
    for n in _postorder(x):
        op = n._op
        if not n._dep:
            memo[id(n)] = n._q if op == _LEAF else n
            continue
        if op == _PARAM:
            v = by_id.get(n._q.ident, n)
            memo[id(n)] = _num(v, "substitute") if v is not n else n
            continue
        a = memo[id(n._args[0])]
        if op == _NEG:
            memo[id(n)] = -a
        elif op == _ROOT:
            memo[id(n)] = root(a, n._k)
        else:
            b = memo[id(n._args[1])]
            memo[id(n)] = a + b if op == _ADD else a - b if op == _SUB else a * b \
                if op == _MUL else a / b
    return memo[id(x)]


#: Largest number of terms of a formal expansion (:func:`_formally_zero`).
FORMAL_MAX_TERMS = 64


def _formally_zero(x: Real) -> bool:
    """Whether ``x`` is zero as a *formal polynomial* in atoms (parameters, radicals, quotients
    by non-rational divisors, and sums too large to expand): products are expanded while the
    expansion stays below :data:`FORMAL_MAX_TERMS` terms, monomials are sorted multisets of
    atoms, equal atoms are interned by structure.  ``True`` is a proof (every step is an
    identity of the ring); ``False`` proves nothing.  It catches the identically-zero signs of
    the walk, which come from constructions collinear by provenance (a cross product of
    ``p + lam (v - p)`` with ``v - p``).  Time: O(nodes * FORMAL_MAX_TERMS**2)."""
    return not _formal(x, {})


def _formal(x: Real, intern: dict[Any, int]) -> dict[tuple[int, ...], Any]:
    """The formal polynomial of :func:`_formally_zero`, atoms interned in ``intern`` (share it
    to compare the forms of several expressions)."""
    forms: dict[int, dict[tuple[int, ...], Any]] = {}

    def atom(key: Any) -> dict[tuple[int, ...], Any]:
        return {(intern.setdefault(key, len(intern)),): Q(1)}

    def frozen(f: dict[tuple[int, ...], Any]) -> Any:
        return frozenset(f.items())

    for n in _postorder(x):
        op = n._op
        if op == _LEAF:
            f = {(): n._q} if n._q else {}
        elif op == _PARAM:
            f = atom(("p", n._q.ident))
        elif op == _ROOT:
            f = atom(("r", n._k, frozen(forms[id(n._args[0])])))
        elif op == _NEG:
            f = {m: -c for m, c in forms[id(n._args[0])].items()}
        else:
            fa, fb = forms[id(n._args[0])], forms[id(n._args[1])]
            if op in (_ADD, _SUB):
                f = dict(fa)
                sgn = 1 if op == _ADD else -1
                for m, c in fb.items():
                    v = f.get(m, 0) + sgn * c
                    if v:
                        f[m] = v
                    else:
                        f.pop(m, None)
            elif op == _MUL:
                if len(fa) * len(fb) > FORMAL_MAX_TERMS:
                    fa = fa if len(fa) <= 1 else atom(("s", frozen(fa)))
                    fb = fb if len(fb) <= 1 else atom(("s", frozen(fb)))
                f = {}
                for m1, c1 in fa.items():
                    for m2, c2 in fb.items():
                        m = tuple(sorted(m1 + m2))
                        v = f.get(m, 0) + c1 * c2
                        if v:
                            f[m] = v
                        else:
                            f.pop(m, None)
            else:
                if len(fb) == 1 and () in fb:
                    inv = 1 / Q(fb[()])
                    f = {m: c * inv for m, c in fa.items()}
                elif not fa:
                    f = {}
                else:
                    f = atom(("/", frozen(fa), frozen(fb)))
            if len(f) > FORMAL_MAX_TERMS:
                f = atom(("s", frozen(f)))
        forms[id(n)] = f
    return forms[id(x)]


def _normal_key(x: Real, intern: dict[Any, int]) -> tuple[Any, int]:
    """``(key, s)``: ``x = c * N`` for the formal polynomial ``N`` of leading coefficient 1
    (monomials sorted), ``key`` naming ``N`` and ``s = sign(c)``; positive rational multiples
    of one expression share a key (``s`` flips for negative multiples)."""
    form = _formal(x, intern)
    items = sorted(form.items())
    c0 = items[0][1]
    return tuple((m, c / c0) for m, c in items), (1 if c0 > 0 else -1)


def _grid(info: ParamInfo, count: int) -> list[Any]:
    """``count`` distinct rationals inside ``(lo, hi)``, the midpoint first."""
    pts = [info.lo + (info.hi - info.lo) * Q(k + 1, count + 1) for k in range(count)]
    mid = (info.lo + info.hi) / 2
    if count % 2 == 1:  # the midpoint is one of them: test it first (the common early exit)
        pts.remove(mid)
    return [mid, *pts] if count % 2 == 1 else pts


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
    key = _structure_key(x)
    for known in _ZERO_CACHE.get(key, ()) if cached else ():
        # the same expression (structure, parameters by name) was proved identically zero on
        # a box overlapping this one in positive length: it vanishes on the overlap, and x is
        # real-analytic on its (connected) box, so it vanishes on all of it (identity theorem)
        if all(info.name == k[0] and max(info.lo, k[1]) < min(info.hi, k[2])
               for info, k in zip(infos, known, strict=True)):
            return True
    grids = [_grid(info, c if total <= ZERO_TEST_MAX_POINTS else 1)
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
    known_boxes = _ZERO_CACHE.setdefault(key, [])
    if len(known_boxes) < 64:
        known_boxes.append(tuple((i.name, i.lo, i.hi) for i in infos))
    return True


#: Expressions proved identically zero: structure key -> boxes ``((name, lo, hi), ...)``.
_ZERO_CACHE: dict[int, list[tuple[Any, ...]]] = {}
_STRUCTURE: dict[Any, int] = {}


def clear_zero_cache() -> None:
    """Forget the identically-zero proofs kept across walks (memory only: they stay true)."""
    _ZERO_CACHE.clear()
    _STRUCTURE.clear()
    _FORMAL_CACHE.clear()
    # keyed by structure keys, which are re-used once _STRUCTURE is cleared: a stale entry
    # would give one pivot another's root
    _ROOTS.clear()


def _structure_key(x: Real) -> int:
    """An integer naming ``x``'s expression structurally (rational leaves by value, parameters
    by name, operations with their operands' keys): equal keys, equal functions of the
    parameters' names.  Time: O(nodes)."""
    keys: dict[int, int] = {}
    for n in _postorder(x):
        op = n._op
        if op == _LEAF:
            t: Any = (op, n._q)
        elif op == _PARAM:
            t = (op, n._q.name)
        elif op in (_ROOT, _NEG):
            t = (op, n._k, keys[id(n._args[0])])
        else:
            t = (op, keys[id(n._args[0])], keys[id(n._args[1])])
        keys[id(n)] = _STRUCTURE.setdefault(t, len(_STRUCTURE))
    return keys[id(x)]


def taylor(x: Any, p: Real, center: Any, order: int, /, *, prec: int = 128) -> Any:
    """The Taylor series of ``x`` in the parameter ``p`` around ``center``, to ``order`` terms,
    as an ``arb_series`` (coefficient ``k`` encloses ``x^(k)(c)/k!`` for every ``c`` in the
    ball ``center``, every other parameter ranging over its interval).

    ``center`` is a rational (coefficients at that point) or a pair ``(lo, hi)`` (a ball over
    the interval: the Lagrange remainder's enclosure).  A root or divisor whose constant term
    is not positive (respectively non-zero) over the ball gives non-finite coefficients.
    Time: O(nodes * order**2) ball operations.

    >>> m = param("m", 1, 2)
    >>> s = taylor(m * m, m, 1, 3)
    >>> [str(c) for c in s.coeffs()]
    ['1.00000000000000', '2.00000000000000', '1.00000000000000']
    """
    if isinstance(center, tuple):
        c = _to_arb(_num(center[0], "center")).union(_to_arb(_num(center[1], "center")))
    else:
        c = _to_arb(_num(center, "center"))
    return _series(x, {}, p, c, order, prec)


def _series(x: Any, assign: dict[int, Any], var: Real | None, center: Any, order: int,
            prec: int) -> Any:
    """``x`` as an ``arb_series`` in ``var`` (``center + t``; ``None``: a constant series) with
    the parameters of ids in ``assign`` replaced by the given balls and every other parameter by
    its interval.  Nodes independent of both use the cached ball."""
    import flint as _fl

    v = _coerce(x)
    # python-flint truncates every series at ctx.cap terms (default 10), whatever prec= says
    cap = _fl.ctx.cap
    _fl.ctx.cap = max(cap, order)
    try:
        return _series_at(v, assign, var, center, order, prec)
    finally:
        _fl.ctx.cap = cap


def _series_at(v: Any, assign: dict[int, Any], var: Real | None, center: Any, order: int,
               prec: int) -> Any:
    import flint as _fl

    with _fl.ctx.workprec(prec):
        if type(v) is not Real:
            return _fl.arb_series([_to_arb(v)], prec=order)
        bit = 0 if var is None else 1 << var._q.ident
        for ident in assign:
            bit |= 1 << ident
        memo: dict[int, Any] = {}
        for n in _postorder(v):
            if not n._dep & bit:
                memo[id(n)] = _fl.arb_series([_eval(n, prec)], prec=order)
                continue
            op = n._op
            if op == _PARAM:
                if var is not None and n._q.ident == var._q.ident:
                    memo[id(n)] = _fl.arb_series([center, 1], prec=order)
                else:
                    memo[id(n)] = _fl.arb_series([assign[n._q.ident]], prec=order)
                continue
            a = memo[id(n._args[0])]
            try:
                if op == _NEG:
                    r = -a
                elif op == _ROOT:
                    r = a.sqrt() if n._k == 2 else (a.log() / n._k).exp()
                else:
                    b = memo[id(n._args[1])]
                    r = a + b if op == _ADD else a - b if op == _SUB else a * b \
                        if op == _MUL else a / b
            except (ValueError, ZeroDivisionError):
                r = _fl.arb_series([_fl.arb.nan()] * order, prec=order)
            memo[id(n)] = r
        return memo[id(v)]


def _mean_value_ball(x: Real, prec: int) -> Any:
    """The mean value form ``x(c) + sum_i d_i x(B) * [-h_i, h_i]`` over the box ``B`` of ``x``'s
    parameters (centre ``c``, half widths ``h_i``): an enclosure of the range of ``x`` on ``B``
    (mean value theorem, one parameter at a time), much tighter than the plain ball on a
    narrow box.  ``x`` is differentiable on ``B``: its radicands are positive and its divisors
    non-zero there."""
    import flint as _fl

    params = parameters(x)
    with _fl.ctx.workprec(prec):
        centre = {p._q.ident: _to_arb((p._q.lo + p._q.hi) / 2) for p in params}
        total = _series(x, centre, None, None, 1, prec).coeffs()
        if not total:
            return _fl.arb(0)
        out = total[0]
        for p in params:
            d = _series(x, {}, p, _param_ball(p._q), 2, prec).coeffs()
            if len(d) < 2:
                continue  # the derivative is 0 on the box
            h = _to_arb((p._q.hi - p._q.lo) / 2)
            out += d[1] * _fl.arb(0, 1) * h
        return out


# -- monotone signs and one-sided walks (docs/expect.md sections 2 and 5) ---------------------


def _slope_over(x: Real, p: Real, lo: Any, hi: Any, prec: int = 128) -> Any:
    got = _range_over(x, p, lo, hi, prec)
    return None if got is None else got[1]


def _range_over(x: Real, p: Real, lo: Any, hi: Any, prec: int = 128) -> Any:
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
            c = _to_arb(_num(lo, "lo")).union(_to_arb(_num(hi, "hi")))
            memo: dict[int, Any] = {}
            for n in _postorder(x):
                if not n._dep & bit:
                    memo[id(n)] = _fl.arb_series([_eval(n, prec)], prec=2)
                    continue
                op = n._op
                if op == _PARAM:
                    memo[id(n)] = _fl.arb_series([c, 1], prec=2)
                    continue
                a = memo[id(n._args[0])]
                if op == _NEG:
                    r = -a
                elif op == _ROOT:
                    a0 = a.coeffs()[0] if a.coeffs() else _fl.arb(0)
                    if not a0 > 0:
                        return None
                    r = a.sqrt() if n._k == 2 else (a.log() / n._k).exp()
                else:
                    b = memo[id(n._args[1])]
                    if op == _DIV:
                        b0 = b.coeffs()[0] if b.coeffs() else _fl.arb(0)
                        if not (b0 > 0 or b0 < 0):
                            return None
                    r = a + b if op == _ADD else a - b if op == _SUB else a * b \
                        if op == _MUL else a / b
                memo[id(n)] = r
            coeffs = memo[id(x)].coeffs()
            v = coeffs[0] if coeffs else _fl.arb(0)
            d = coeffs[1] if len(coeffs) > 1 else _fl.arb(0)
            return (v, d) if d.is_finite() and all(k.is_finite() for k in coeffs) else None
    finally:
        _fl.ctx.cap = cap


def _exact_sign_at(x: Real, p: Real, value: Any) -> int | None:
    """The exact sign of ``x`` at ``p = value`` (a rational or a constant Real), or ``None``
    when the substituted expression is not defined or its sign is undecided."""
    try:
        return sign(substitute(x, [(p, value)]))
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None


def _monotone_sign(x: Real) -> tuple[int | None] | None:
    """The *monotone rule*.  For ``x`` a function of one parameter ``p`` over ``[lo, hi]``: if
    :func:`_slope_over` proves ``x`` differentiable with a derivative ball excluding 0 there,
    ``x`` is strictly monotone, so its sign on the box is decided by its exact signs at the two
    (rational) ends: equal, or one of them 0 (then the sign holds on the box but that end
    point, a set of measure zero), gives ``(sign,)``; opposite signs give ``(None,)`` (one
    simple root inside: a transition).  ``None``: the rule does not apply."""
    params = parameters(x)
    if len(params) != 1:
        return None
    (p,) = params
    lo, hi = p._q.lo, p._q.hi
    d = _slope_over(x, p, lo, hi)
    if d is None or not (d > 0 or d < 0):
        return None
    s_lo, s_hi = _exact_sign_at(x, p, lo), _exact_sign_at(x, p, hi)
    if s_lo is None or s_hi is None:
        return None
    if s_lo == s_hi or s_lo == 0 or s_hi == 0:
        return (s_lo or s_hi,)
    return (None,)


class Side(NamedTuple):
    """A one-sided walk over a transition box (docs/expect.md section 5): the cut parameter
    ``param`` ranges over ``[lo, hi]``; the pivot, strictly monotone with its only root ``m*``
    in ``(alpha, beta)`` (``lo < alpha < beta < hi``), has taken its sign on the side
    ``[lo, m*)`` (``s = -1``) or ``(m*, hi]`` (``s = 1``) — ``s`` is the side's position, not
    the pivot's sign (which is ``-s`` for a decreasing pivot) — and ``mu`` is ``m*`` as an
    exact constant (or ``None`` when only the isolating interval is known)."""

    param: Real
    s: int
    alpha: Any
    beta: Any
    mu: Any = None

    @property
    def zone(self) -> tuple[Any, Any]:
        """The rational part of the side: ``[lo, alpha]`` or ``[beta, hi]``."""
        info = self.param._q
        return (info.lo, self.alpha) if self.s < 0 else (self.beta, info.hi)


class SideUndecided(Exception):  # noqa: N818 - a request to the caller, like SplitNeeded
    """A sign on the side of a one-sided walk that the side rule cannot prove."""

    def __init__(self, expr: Real, why: str) -> None:
        super().__init__(f"{why}: {expr.summary(100)}")
        self.expr = expr


def _decide_side(x: Real, side: Side, pivot: Real | None = None, cap: int | None = None
                 ) -> int:
    """The sign of ``x`` (a function of the cut parameter alone) on the open side, or
    :class:`SideUndecided`.

    Proof (docs/expect.md section 5).  Let ``J`` be the side with its sliver (``[lo, beta]``
    or ``[alpha, hi]``), ``e`` the side's outer (rational) end and ``f`` the other end of ``J``.
    If :func:`_slope_over` proves ``x`` differentiable on ``J`` with ``x' != 0``, ``x`` is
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
    d = _slope_over(x, p, lo, hi)
    if d is None or not (d > 0 or d < 0):
        got = _side_sign_cleared(x, side)
        if got is not None:
            return got
        if side.mu is not None:
            got = _side_sign_rational(x, side)
            if got is not None:
                return got
        elif pivot is not None:
            got = _side_sign_by_pivot(x, side, pivot, cap)
            if got is not None:
                return got
        raise SideUndecided(x, "not proved monotone on the side")
    ds = 1 if d > 0 else -1
    s_e, s_f = _exact_sign_at(x, p, e), _exact_sign_at(x, p, f)
    if s_e is None or s_f is None:
        raise SideUndecided(x, "an end sign is undecided")
    if s_e == 0:
        return ds * (1 if side.s < 0 else -1)
    if s_e == s_f or s_f == 0:
        return s_e
    if side.mu is not None:
        s_mu = _exact_sign_at(x, p, side.mu)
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
    the one-radical rules (:func:`_side_sign_radical`); ``None`` when neither proves it."""
    got = _side_sign_norm(x, side, pivot)
    return got if got is not None else _side_sign_radical(x, side, pivot, cap)


def exact_root(x: Any, p: Real, lo: Any, hi: Any, /) -> Any | None:
    """An exact constant ``mu`` with ``lo < mu < hi`` and ``x(mu) = 0``, when ``x`` is, after
    clearing denominators, ``N(p)/D(p)`` with ``N`` a polynomial of degree 1 or 2 in ``p``
    whose coefficients are constants (no radical or divisor depends on ``p``); ``None``
    otherwise.  The root is checked exactly: ``lo < mu < hi`` and ``x(mu) == 0`` (substituted
    and decided), so a returned ``mu`` is proved.  Time: O(nodes) polynomial operations."""
    form = _rational_form(x, p, 3)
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
            if sign(mu - lo) > 0 and sign(hi - mu) > 0 and _exact_sign_at(x, p, mu) == 0:
                return mu
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return None


def _rational_form(x: Any, p: Real, max_degree: int) -> tuple[list[Any], list[Any]] | None:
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

    for n in _postorder(x):
        op = n._op
        if not n._dep & bit:
            memo[id(n)] = ([n._q if op == _LEAF else n], [Q(1)])
            continue
        if op == _PARAM:
            memo[id(n)] = ([Q(0), Q(1)], [Q(1)])
            continue
        if op == _ROOT:
            return None
        pn, pd = memo[id(n._args[0])]
        if op == _NEG:
            memo[id(n)] = ([-c for c in pn], pd)
            continue
        qn, qd = memo[id(n._args[1])]
        if op in (_ADD, _SUB):
            sg = 1 if op == _ADD else -1
            memo[id(n)] = (add(mul(pn, qd), mul(qn, pd), sg), mul(pd, qd))
        elif op == _MUL:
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
    got = _range_over(poly, p, lo, hi)
    if got is None:
        return None
    v, d = got
    if v > 0 or v < 0:
        sq = 1 if v > 0 else -1
    elif d > 0 or d < 0:
        s_e, s_mu = _exact_sign_at(poly, p, e), _exact_sign_at(poly, p, mu)
        if s_e is None or s_e == 0 or s_e != s_mu:
            return None
        sq = s_e
    else:
        return None
    return sq * side.s**k


def _side_sign_denominator(d: Any, side: Side) -> int:
    """The sign on the open side of a denominator ``D`` of :func:`_rational_form` or
    :func:`_ry_form`: ``D`` is a product of the numerators of the divisors of ``x`` (and of
    constants), each divisor decided non-zero on the side when its node was built, so by
    induction ``D != 0`` on the (connected) side, and its sign is its exact sign at one
    rational point of the side: the midpoint of the side's rational part."""
    z0, z1 = side.zone
    v = _exact_sign_at(d, side.param, (z0 + z1) / 2) if type(d) is Real else sign(d)
    if not v:
        raise UndecidedError("a denominator's sign on the side is undecided")
    return v


def _cleared(x: Real, p: Real) -> tuple[Any, Any]:
    """``(N, D)``, expressions with ``x = N/D`` wherever ``x`` is defined: quotients of ``p``
    cleared (``a/b -> N_a D_b / (D_a N_b)``, sums over the common denominator), radicals kept
    as atoms.  Only ``+ - *`` are built, so nothing is decided.  ``D`` is a product of the
    cleared numerators of ``x``'s divisors: each divisor was decided non-zero where ``x`` is
    defined, and by induction so are ``N_b = b D_b`` and ``D``."""
    bit = 1 << p._q.ident
    memo: dict[int, tuple[Any, Any]] = {}
    for n in _postorder(x):
        op = n._op
        if not n._dep & bit or op in (_PARAM, _ROOT):
            memo[id(n)] = (n, Q(1))
            continue
        na, da = memo[id(n._args[0])]
        if op == _NEG:
            memo[id(n)] = (-na, da)
            continue
        nb, db = memo[id(n._args[1])]
        if op == _ADD:
            memo[id(n)] = (na * db + nb * da, da * db)
        elif op == _SUB:
            memo[id(n)] = (na * db - nb * da, da * db)
        elif op == _MUL:
            memo[id(n)] = (na * nb, da * db)
        else:
            memo[id(n)] = (na * db, da * nb)
    return memo[id(x)]


def _side_sign_cleared(x: Real, side: Side) -> int | None:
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
            ball = _eval(n, prec) if type(n) is Real else _to_arb(n)
            if ball > 0 or ball < 0:
                return (1 if ball > 0 else -1) * _side_sign_denominator(d, side)
            if not ball.is_finite():
                return None
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return None


def _side_sign_rational(x: Real, side: Side) -> int | None:
    """The sign of ``x = N/D`` (:func:`_rational_form`) on the open side: ``sign N * sign D``,
    each by :func:`_side_sign_poly` (both non-zero there: ``D`` is a divisor's product, ``x``
    is defined on the side)."""
    form = _rational_form(x, side.param, 12)
    if form is None:
        return None
    try:
        sn = _side_sign_poly(form[0], side)
        poly: Any = Q(0)
        for a in reversed(form[1]):
            poly = poly * side.param + a
        sd = _side_sign_denominator(poly, side)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    if sn is None or sd is None or sd == 0:
        return None
    return sn * sd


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
# irreducible factors (:mod:`exactstreet.numbers.realroots`) then shows whether ``x`` can vanish on the
# open side; ``m*`` itself is the one root, in its isolating interval, of one irreducible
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
#: The degree cap of the constant route (:func:`_norm_sign`), tried on many constants whose
#: ball holds 0: on a `wide-funnel` transition box its 69 calls took 65 s with the cap at 256,
#: 11 s at 48 and 6 s at 16 (the box's whole evaluation), where the zeros of small degree
#: that it is for (a grid point of a sweep comparison: degree 22) still pass.
_NORM_CONST_MAX_DEGREE = 16


def _norm_polynomial(x: Real, p: Real) -> Any | None:
    """A non-zero ``fmpz_poly`` ``P`` with ``P(m) = 0`` wherever ``x(m) = 0`` (``x`` a
    function of ``p`` alone; section comment above), ``None`` (another parameter, or over the
    budget) or :data:`_DEGENERATE` (a resultant was 0)."""
    got = _eliminate(x, p, shift=False)
    if got is None or got is _DEGENERATE:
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
    if got is None or got is _DEGENERATE:
        return None
    f, _names = got
    return int(f.degrees()[0])


def _norm_sign(x: Real, ball: Any) -> int | None:
    """The *norm route* for a constant ``x`` whose ball contains 0: eliminate the atoms of
    ``x - t`` (:func:`_eliminate`) to ``P(t) != 0`` with ``P(x) = 0``; ``x`` is one of the
    real roots of ``P`` in the ball's interval, isolated exactly (:mod:`realroots`).  If they
    all have one sign, that is ``x``'s sign; if the only one is 0, ``x = 0``.  Otherwise (or
    over the elimination's budget) ``None``: the caller's balls go on.  Cheap where the BFMSS
    bound is not (a zero at a rational grid point of a 108-node sweep comparison: a bound of
    2^-231389 bits, against a norm of degree 22)."""
    iv = _interval(ball)
    if iv is None:
        return None
    got = _eliminate(x, None, shift=True, cap=_NORM_CONST_MAX_DEGREE)
    if got is None or got is _DEGENERATE:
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
    order = _postorder(x)
    keys: dict[int, int] = {}
    atoms: set[int] = set()
    for n in order:
        op = n._op
        if op == _LEAF:
            t: Any = (op, n._q)
        elif op == _PARAM:
            if p is None or n._q.ident != p._q.ident:
                return None
            t = (op, n._q.name)
        elif op in (_ROOT, _NEG):
            t = (op, n._k, keys[id(n._args[0])])
        else:
            t = (op, keys[id(n._args[0])], keys[id(n._args[1])])
        k = keys[id(n)] = _STRUCTURE.setdefault(t, len(_STRUCTURE))
        if op in (_ROOT, _DIV):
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
        if op == _LEAF:
            img[k] = gens[0] * 0 + flint.fmpq(int(n._q.numerator), int(n._q.denominator))
            continue
        if op == _PARAM:
            img[k] = gens[0]
            continue
        a = img[keys[id(n._args[0])]]
        if op == _NEG:
            img[k] = -a
            continue
        if op == _ROOT:
            radical_degree *= n._k
            if radical_degree > _NORM_MAX_RADICAL_DEGREE:
                return None
            y = gens[1 + len(relations)]
            relations.append((names[1 + len(relations)], y ** n._k - a))
            img[k] = y
        else:
            b = img[keys[id(n._args[1])]]
            if op == _ADD:
                img[k] = a + b
            elif op == _SUB:
                img[k] = a - b
            elif op == _MUL:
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
            return _DEGENERATE
        if f.total_degree() > cap:
            return None
        f = _square_free_part(f)
    return f, names


#: :func:`_eliminate`'s answer when a resultant is the zero polynomial.
_DEGENERATE: Any = ("degenerate",)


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
_ROOTS: dict[tuple[int, Any, Any], _Root | None] = {}


def _transition_root(pivot: Real, side: Side) -> _Root | None:
    """``m*``, the pivot's root in ``(alpha, beta)``, as a root of an irreducible factor of the
    pivot's norm polynomial (cached).  Every root of every factor in ``[alpha, beta]`` is a
    candidate (``m*`` is one: the pivot's zeros are roots of its norm); the candidates' intervals
    are refined until disjoint, and ``m*`` is the one across which the pivot (strictly monotone
    there) changes sign, decided exactly at the interval's rational ends."""
    p = side.param
    key = (_structure_key(pivot), side.alpha, side.beta)
    if key in _ROOTS:
        return _ROOTS[key]
    got = None
    try:
        got = _find_transition_root(pivot, p, side.alpha, side.beta)
    except (UndecidedError, ZeroDivisionError, ValueError):
        got = None
    _ROOTS[key] = got
    return got


def _find_transition_root(pivot: Real, p: Real, alpha: Any, beta: Any) -> _Root | None:
    pg = _norm_polynomial(pivot, p)
    if pg is None or pg is _DEGENERATE or pg.degree() < 1:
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
            if _exact_sign_at(pivot, p, a) == 0:
                found.append(_Root(f, a, b))
            continue
        sa, sb = _exact_sign_at(pivot, p, a), _exact_sign_at(pivot, p, b)
        if sa is None or sb is None:
            return None
        if sa * sb < 0:
            found.append(_Root(f, a, b))
    return found[0] if len(found) == 1 else None


def _box_sign_norm(x: Real) -> Any:
    """The integer norm rule on an ordinary box: ``x``, a function of one parameter whose
    radicands and divisors were decided on the whole box (a divisor may vanish at an end), is
    continuous on the open box; if its norm polynomial (:func:`_norm_polynomial`) has no root
    there, neither has ``x``, and its sign is its exact sign at the midpoint.  ``(sign,)``,
    ``None``, or :data:`_DEGENERATE` (then ``x`` most often vanishes identically: worth the
    grid test before the costlier rules)."""
    ps = parameters(x)
    if len(ps) != 1:
        return None
    p = ps[0]
    lo, hi = p._q.lo, p._q.hi
    try:
        poly = _norm_polynomial(x, p)
        if poly is None or poly is _DEGENERATE:
            return poly
        if any(r not in ((lo, lo), (hi, hi)) for r in realroots.isolate(poly, lo, hi)):
            return None
        got = _exact_sign_at(x, p, (lo + hi) / 2)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    return (got,) if got else None


def _side_sign_norm(x: Real, side: Side, pivot: Real | None) -> int | None:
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
        if px is None or px is _DEGENERATE:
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
        got = _exact_sign_at(x, p, (z0 + z1) / 2)
        return got or None
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None


# -- the side rule with m* known only as a root of the pivot (one radical of the parameter) ---
#
# docs/expect.md section 5.  Elements of K[p][y]/(y^2 - C) (K: the constants; y = sqrt(C),
# the one radical that depends on p, C a polynomial) are pairs (A, B), A + B y, of polynomials
# (coefficient lists of constants).  A pivot g = N/D with N = A + B y vanishes at m*, so m* is a
# root of P_g = A^2 - B^2 C; if P_g' excludes 0 on [alpha, beta], m* is its only root there.
# An element E = A_E + B_E y that changes sign on the side's interval J vanishes at m* exactly
# when m* is a root of G = gcd(P_g, A_E^2 - B_E^2 C) (Euclid over K, each leading coefficient
# decided zero or not exactly), i.e. G changes sign (or vanishes) on [alpha, beta], and the
# conjugate A_E - B_E y does not vanish there (its ball over [alpha, beta] excludes 0).

_RY_MAX_DEGREE = 128
#: The cap of the rational rule's forms (:func:`_rational_numerator`), which is tried on every
#: undecided sign of an ordinary box: with the cap at 128 a run of ``funnel`` made 39 pieces in
#: its first 15 minutes (240 in 14 minutes with 48), its time in the forms' exact end signs;
#: the side rules, tried only at transitions, keep the larger cap.
_RY_RATIONAL_DEGREE = 48


def _p_trim(a: list[Any]) -> list[Any]:
    a = list(a)
    while a and sign(a[-1]) == 0:
        a.pop()
    return a


def _p_add(u: list[Any], v: list[Any], sg: int = 1) -> list[Any]:
    n = max(len(u), len(v))
    return [(u[i] if i < len(u) else 0) + sg * (v[i] if i < len(v) else 0) for i in range(n)]


def _p_mul(u: list[Any], v: list[Any]) -> list[Any]:
    if not u or not v:
        return []
    out: list[Any] = [0] * (len(u) + len(v) - 1)
    for i, a in enumerate(u):
        for j, b in enumerate(v):
            out[i + j] = out[i + j] + a * b
    return out


def _p_divmod(a: list[Any], b: list[Any]) -> tuple[list[Any], list[Any]]:
    """``(a div b, a mod b)`` (``b`` trimmed, non-zero leading coefficient); every leading
    coefficient of a remainder is decided exactly by the trim."""
    a = _p_trim(a)
    q: list[Any] = [Q(0)] * max(len(a) - len(b) + 1, 0)
    while len(a) >= len(b):
        k = len(a) - len(b)
        q[k] = a[-1] / b[-1]
        a = _p_trim([a[i] - (q[k] * b[i - k] if i >= k else 0) for i in range(len(a) - 1)])
    return q, a


def _p_rem(a: list[Any], b: list[Any]) -> list[Any]:
    """``a mod b`` (``b`` trimmed, non-zero leading coefficient)."""
    return _p_divmod(a, b)[1]


def _p_gcd(a: list[Any], b: list[Any]) -> list[Any]:
    a, b = _p_trim(a), _p_trim(b)
    for _ in range(2 * _RY_MAX_DEGREE + 4):
        if not b:
            return a
        a, b = b, _p_rem(a, b)
        if b:
            lc = b[-1]
            b = [c / lc for c in b]  # monic: keeps the expressions from growing as fast
    raise UndecidedError("gcd did not terminate")


def _p_sign_at(a: list[Any], q: Any) -> int:
    v: Any = Q(0)
    for c in reversed(a):
        v = v * q + c
    return sign(v)


def _ry_form(x: Real, p: Real, cap: int | None = None
             ) -> tuple[Any, Any, list[Any], Real] | None:
    """``(N, D, C, y)``: ``x = N/D`` with ``N, D`` elements ``(A, B)`` of ``K[p][y]/(y^2 - C)``,
    ``y`` the only radical of ``x`` that depends on ``p`` (a square root of a polynomial
    ``C``); ``None`` when ``x`` is not of that form or the degrees exceed
    :data:`_RY_MAX_DEGREE`."""
    bit = 1 << p._q.ident
    memo: dict[int, tuple[Any, Any]] = {}
    ycell: list[Any] = []

    def emul(e: Any, f: Any) -> Any:
        (a1, b1), (a2, b2) = e, f
        c = ycell[0][1] if ycell else []
        return (_p_add(_p_mul(a1, a2), _p_mul(_p_mul(b1, b2), c)),
                _p_add(_p_mul(a1, b2), _p_mul(a2, b1)))

    one = ([Q(1)], [])
    for n in _postorder(x):
        op = n._op
        if not n._dep & bit:
            memo[id(n)] = (([n._q if op == _LEAF else n], []), one)
            continue
        if op == _PARAM:
            memo[id(n)] = (([Q(0), Q(1)], []), one)
            continue
        if op == _ROOT:
            (na, nb), (da, db) = memo[id(n._args[0])]
            if n._k != 2 or nb or db or len(da) != 1:
                return None
            c = [a / da[0] for a in na]
            if ycell:
                if len(c) != len(ycell[0][1]) or any(
                        sign(u - v) != 0 for u, v in zip(c, ycell[0][1], strict=True)):
                    return None
            else:
                ycell.append((n, c))
            memo[id(n)] = (([], [Q(1)]), one)
            continue
        en, ed = memo[id(n._args[0])]
        if op == _NEG:
            memo[id(n)] = (([-c for c in en[0]], [-c for c in en[1]]), ed)
            continue
        fn, fd = memo[id(n._args[1])]
        if op in (_ADD, _SUB):
            sg = 1 if op == _ADD else -1
            u, v = emul(en, fd), emul(fn, ed)
            memo[id(n)] = ((_p_add(u[0], v[0], sg), _p_add(u[1], v[1], sg)), emul(ed, fd))
        elif op == _MUL:
            memo[id(n)] = (emul(en, fn), emul(ed, fd))
        else:
            memo[id(n)] = (emul(en, fd), emul(ed, fn))
        (a, b), (c, d) = memo[id(n)]
        if max(len(a), len(b), len(c), len(d)) > (cap or _RY_MAX_DEGREE) + 1:
            return None
    if not ycell:
        return None
    num, den = memo[id(x)]
    return num, den, ycell[0][1], ycell[0][0]


def _ry_real(e: Any, p: Real, y: Real) -> Any:
    a, b = e
    out: Any = Q(0)
    for c in reversed(a):
        out = out * p + c
    bb: Any = Q(0)
    for c in reversed(b):
        bb = bb * p + c
    return out + bb * y


def _side_sign_radical(x: Real, side: Side, pivot: Real, cap: int | None = None
                       ) -> int | None:
    """The sign of ``x`` on the open side when ``m*`` is known only as the pivot's root
    (section comment above); ``None`` when not proved."""
    p = side.param
    try:
        g = _ry_form(pivot, p, cap)
        f = _ry_form(x, p, cap)
        if g is None or f is None or len(g[2]) != len(f[2]) or any(
                sign(u - v) != 0 for u, v in zip(g[2], f[2], strict=True)):
            return None
        (ga, gb), _, c, _ = g
        pg = _p_trim(_p_add(_p_mul(ga, ga), _p_mul(_p_mul(gb, gb), c), -1))
        if len(pg) < 2:
            return None
        dpg = [i * pg[i] for i in range(1, len(pg))]
        dball = _range_over(_ry_real((dpg, []), p, Q(0)), p, side.alpha, side.beta)
        if dball is None or not (dball[0] > 0 or dball[0] < 0):
            return None  # m* is not proved the only root of P_g in [alpha, beta]
        lo, hi = (p._q.lo, side.beta) if side.s < 0 else (side.alpha, p._q.hi)
        jball = _poly_range(dpg, lo, hi)
        # P_g' != 0 on J: m* is the only root of P_g on all of J (the deflated rule's premise)
        simple_on_j = jball is not None and (jball > 0 or jball < 0)
        got = _side_sign_elem(f[0], side, pg, c, f[3], simple_on_j)
        if got is None or got == 0:
            return None
        return got * _side_sign_denominator(_ry_real(f[1], p, f[3]), side)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None


def _side_sign_elem(e: Any, side: Side, pg: list[Any], c: list[Any], y: Real,
                    simple_on_j: bool = False) -> int | None:
    p = side.param
    info = p._q
    lo, hi = (info.lo, side.beta) if side.s < 0 else (side.alpha, info.hi)
    end, far = (lo, hi) if side.s < 0 else (hi, lo)
    ex = _ry_real(e, p, y)
    if type(ex) is not Real or not ex._dep:
        return sign(ex)
    got = _range_over(ex, p, lo, hi)
    if got is None:
        return None
    v, d = got
    if v > 0 or v < 0:
        return 1 if v > 0 else -1
    if simple_on_j:
        got_sign = _side_sign_deflated(e, ex, side, pg, c, end)
        if got_sign is not None:
            return got_sign
    if not (d > 0 or d < 0):
        return None
    s_e, s_f = _exact_sign_at(ex, p, end), _exact_sign_at(ex, p, far)
    if s_e is None or s_f is None:
        return None
    if s_e == 0:
        return (1 if d > 0 else -1) * (1 if side.s < 0 else -1)
    if s_e == s_f or s_f == 0:
        return s_e
    # one root in J: is it m*?
    a, b = e
    pe = _p_add(_p_mul(a, a), _p_mul(_p_mul(b, b), c), -1)
    gg = _p_gcd(pg, pe)
    if len(gg) < 2:
        return None
    sa, sb = _p_sign_at(gg, side.alpha), _p_sign_at(gg, side.beta)
    if not (sa == 0 or sb == 0 or sa != sb):
        return None  # m* is not a root of E: a second transition, not handled
    if _p_trim(b):
        conj = _ry_real((a, [-k for k in b]), p, y)
        cb = _range_over(conj, p, side.alpha, side.beta)
        if cb is None or not (cb[0] > 0 or cb[0] < 0):
            return None
    return side.s * (1 if d > 0 else -1)


def _p_divexact(a: list[Any], b: list[Any]) -> list[Any] | None:
    """``a / b`` when ``b`` divides ``a`` exactly (every remainder coefficient decided 0),
    else ``None`` (``b`` trimmed, of degree >= 1)."""
    if len(_p_trim(a)) < len(b):
        return None
    q, r = _p_divmod(a, b)
    return None if r else q


def _poly_range(coeffs: list[Any], lo: Any, hi: Any, prec: int = 256) -> Any:
    """A ball enclosing the polynomial ``sum coeffs[i] m^i`` (constant coefficients) over
    ``m in [lo, hi]``: the *Taylor form* at the centre ``c``, ``P(c + t) = sum b_k t^k`` (the
    Taylor shift, an identity of polynomials, computed in balls), so for ``|t| <= r``
    ``P in b_0 + [-1, 1] sum_{k >= 1} |b_k| r^k``.  Tight on the narrow intervals of a
    transition, where the centred form ``P(c) + P'([lo, hi]) [-r, r]`` is not: Horner on an
    interval overestimates ``P'`` by the size of the terms, not of their sum (on ``funnel`` a
    cofactor of degree 84 with coefficients ~1e80: ``-1.5e156 +/- 3e148`` against
    ``+/- 3.1e156``).  ``None`` when a coefficient's ball is not finite."""
    if not coeffs:
        return flint.arb(0)
    with flint.ctx.workprec(prec):
        cs = [_to_arb(k) if type(k) is not Real else _eval(k, prec) for k in coeffs]
        if not all(k.is_finite() for k in cs):
            return None
        c = _to_arb((lo + hi) / 2)
        r = _to_arb((hi - lo) / 2).abs_upper()
        shifted = flint.arb_poly(cs)(flint.arb_poly([c, 1])).coeffs()
        if not shifted:
            return flint.arb(0)
        tail = flint.arb(0)
        for k in range(len(shifted) - 1, 0, -1):  # Horner in r on the absolute values
            tail = (tail + abs(shifted[k])) * r
        return shifted[0] + flint.arb(0, tail.abs_upper())


def _side_sign_deflated(e: Any, ex: Real, side: Side, pg: list[Any], c: list[Any],
                        end: Any) -> int | None:
    """The *deflated norm rule*: the sign of ``E = A + B y`` on the open side when ``E``'s only
    possible zero on ``J`` is ``m*``.

    Proof.  On ``J`` (where ``y^2 = C``) every zero of ``E`` is a zero of its norm
    ``P_E = A^2 - B^2 C = E (A - B y)``.  Write ``P_E = P_g^k H`` (exact division, every
    remainder coefficient decided 0).  The caller proved ``P_g' != 0`` on ``J``, so ``P_g``'s
    only zero on ``J`` is ``m*`` (``g(m*) = 0`` makes ``P_g(m*) = 0``); if ``H``'s ball over
    ``J`` excludes 0, ``E`` has no zero on ``J`` but possibly ``m*``.  ``E`` is continuous on
    the connected side (which excludes ``m*``), so its sign there is its exact sign at the
    side's rational outer end ``e`` (not 0: ``e`` is neither ``m*`` nor a zero of ``H``).  No
    monotonicity of ``E`` is needed — the rule decides the high-degree forms whose derivative
    ball does not exclude 0."""
    p = side.param
    a, b = e
    h = _p_trim(_p_add(_p_mul(a, a), _p_mul(_p_mul(b, b), c), -1))
    if not h:
        return None
    for _ in range(len(h)):
        if len(h) < len(pg):
            break
        q = _p_divexact(h, pg)
        if q is None:
            break
        h = _p_trim(q)
    lo, hi = (p._q.lo, side.beta) if side.s < 0 else (side.alpha, p._q.hi)
    for prec in (256, 1024, 4096):
        # H's coefficients are large and cancel (degree 224, ~1e400 on funnel): the ball of
        # the Taylor form narrows with the precision until it is the range's own width
        hb = _poly_range(h, lo, hi, prec)
        if hb is None:
            return None
        if hb > 0 or hb < 0:
            s_e = _exact_sign_at(ex, p, end)
            return s_e or None
    return None


def _rational_numerator(x: Real) -> tuple[Real, Any] | None:
    """``(N, D)`` as expressions: ``x = N/D`` (:func:`_rational_form`, or :func:`_ry_form` when one
    radical depends on the parameter) for ``x`` of one parameter with a non-constant
    denominator (poles near the box), else ``None``."""
    params = parameters(x)
    if len(params) != 1:
        return None
    (p,) = params
    form = _rational_form(x, p, 12)
    if form is None:
        # one radical y of p: x = (A + B y)/(D_A + D_B y) in K[p][y]/(y^2 - C) (_ry_form);
        # the denominator is again a product of divisors' numerators, the numerator has no
        # pole (a polynomial in p and y, y^2 = C > 0 on the box)
        try:
            ry = _ry_form(x, p, _RY_RATIONAL_DEGREE)
        except (UndecidedError, ZeroDivisionError, ValueError):
            return None
        if ry is None:
            return None
        (da, db) = ry[1]
        if len(_p_trim(da)) < 2 and not _p_trim(db):
            return None
        return _ry_real(ry[0], p, ry[3]), _ry_real(ry[1], p, ry[3])
    if len(form[1]) < 2:
        return None
    num: Any = Q(0)
    for a in reversed(form[0]):
        num = num * p + a
    den: Any = Q(0)
    for a in reversed(form[1]):
        den = den * p + a
    return num, den


def _rational_sign(x: Real) -> tuple[int | None] | None:
    """The *rational rule*: for ``x = N/D`` (one parameter, denominators cleared), ``D`` is a
    product of numerators of divisors of ``x``, each decided non-zero on the box (but possibly
    at an end point) when its node was built, so ``D != 0`` on the open box and its sign is its
    exact sign at the midpoint; ``N`` has no pole and is decided by its ball, mean value form
    or the monotone rule.  ``(sign,)``, ``(None,)`` (``N`` strictly monotone with one simple root
    inside: a transition) or ``None``.  It undoes the dependency problem of balls on a sum of
    quotients with a common small divisor (a sweep's slope comparisons near a pole)."""
    got = _rational_numerator(x)
    if got is None:
        return None
    num, den = got
    (p,) = parameters(x)
    try:
        sd = _exact_sign_at(den, p, (p._q.lo + p._q.hi) / 2) if type(den) is Real else sign(den)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    if not sd:
        return None
    if type(num) is not Real or not num._dep:
        sn = sign(num)
        return (sn * sd,) if sn else None
    ball = _eval(num, PIECE_PRECISIONS[0])
    if not (ball > 0 or ball < 0):
        ball = _mean_value_ball(num, PIECE_PRECISIONS[0])
    if ball > 0 or ball < 0:
        return ((1 if ball > 0 else -1) * sd,)
    mono = _monotone_sign(num)
    if mono is None:
        return None
    return mono if mono[0] is None else (mono[0] * sd,)
