"""The independent certificate checker: re-derives a certificate's verdicts from the instance.

Based on: docs/certificates.md (certificates that anyone can re-check; this
module imports **only the Python standard library** — nothing of exactstreet, no numpy, gmpy2
or flint — so that a bug in the pipeline cannot hide in the checker; ``tests/test_layers.py``
enforces it).  The certificate format is ``docs/certificates.md`` and
``exactstreet/schemas/certificate-1.schema.json``.

What it proves, with its own code and its own certified arithmetic:

* the polygon (input vertices, exact rationals) is simple: an O(n^2) exact test;
* every path vertex is *re-constructed* from its construction (a polygon vertex; a metric step
  of a stated length toward a vertex; the crossing of the motion toward a vertex with a stated
  rational line), so a point on a line is on it by construction, never by a zero test;
* every path segment lies in the closed polygon (own exact segment-in-polygon test);
* the path starts at ``s`` and, when the walk reached ``t``, ends at ``t``;
* the shortest path: its vertices are polygon vertices, its segments are inside, and it is
  *locally taut* at every bend, which in a simple polygon (a CAT(0) length space: Bridson and
  Haefliger, *Metric spaces of non-positive curvature*, II.1.4 and II.5) makes it the unique
  shortest path — no Dijkstra, so no ties to break by a zero test;
* lengths and the ratio are recomputed, checked against the stated enclosures and figures, and
  compared with the claim's bound (9; ``1 + 3/ln 2`` with its own ``ln 2`` series and tail bound);
* ``rand-ratio-5.33`` (an expectation over the randomized strategy's draws): the boxes tile the
  probability space, each box's probability by its own logarithms, each box's walk rebuilt
  over the whole box with the step factors as interval leaves (every construction fact decided
  for every draw of the box, halving the box where a sign stays undecided), and its own
  enclosure of ``E[R]`` summed from the boxes, refined until it decides the bound
  (docs/certificates.md, "The certified expectation").

Numbers: :class:`fractions.Fraction` for rationals; for square and ``k``-th roots a rigorous
interval arithmetic on Fractions with outward rounding to a ``2^-p`` grid (``math.isqrt`` and an
integer ``k``-th root), at rising precision ``p``; a sign is decided when the interval excludes
0.  A sign that stays undecided up to :data:`MAX_PRECISION` bits (a true zero not known by
construction) fails the check with the step named ("could not decide ..."), never guessed.

Time: O(n^2) for the polygon, O(m n) interval signs for ``m`` path segments, O(k n) for a
shortest path of ``k`` vertices; each sign costs O(size of the expression) at each precision.
"""

from __future__ import annotations

import functools
import json
import math
import random
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

__all__ = ["MAX_PRECISION", "CheckResult", "check", "check_file", "ln2_enclosure",
           "parse_rational"]

#: The certificate format this checker reads.
FORMAT = "exactstreet-certificate"
VERSION = 1
#: First and last working precision (bits) of an interval sign decision.
START_PRECISION = 64
MAX_PRECISION = 1 << 12
#: Largest ``k`` of ``root(x, k)`` evaluated by an integer k-th root (powers of 2 use square
#: roots, any size).
MAX_ROOT_INDEX = 4096
#: Claim ids of docs/claims.md (and the per-draw randomized claim).
KNOWN_CLAIMS = ("street-check", "target-behind", "update-rules", "identify-scan",
                "identify-adjacent", "terminates", "det-ratio-9", "rand-ratio-5.33",
                "rand-ratio-5.33-draw", "lemma-angle", "memoryless")
#: The claim re-derived from a certified expectation (its entry's ``expectation``).
EXPECTATION_CLAIM = "rand-ratio-5.33"
#: Claims whose verdict this checker re-derives from a walk.
WALK_CLAIMS = ("det-ratio-9", "rand-ratio-5.33-draw", "terminates", "target-behind",
               "update-rules", "identify-scan", "identify-adjacent")


@dataclass
class CheckResult:
    """The outcome of a check: ``valid``; the first failing step (``None`` when valid); the
    verdict of each claim entry as re-derived by the checker."""

    valid: bool
    failing_step: str | None = None
    verdicts: list[tuple[str, str]] = field(default_factory=list)
    #: Per ``rand-ratio-5.33`` entry (by index): the checker's own enclosure ``(lo', hi')`` of
    #: ``E[R]`` (``hi' = None``: no upper end) and the number of sub-boxes it used.
    expectations: dict[int, tuple[Fraction, Fraction | None, int]] = field(
        default_factory=dict)
    #: Per checked entry (in order): what the verdict rests on, ``{"verdict": ..., "s": ...,
    #: "unit": ...}`` — each value starts with ``re-derived``, ``consistency only`` or ``not
    #: used`` and says why (:func:`param_report`).
    params: list[dict[str, str]] = field(default_factory=list)


class _Fail(Exception):
    """A failing step: ``where`` (a JSON path) and why."""

    def __init__(self, where: str, why: str) -> None:
        super().__init__(f"{where}: {why}")


class _Undecided(Exception):
    pass


class _NeedMore(Exception):
    """An interval operation needs a higher precision (a divisor interval holds 0)."""


class _Split(Exception):
    """Over a box (:func:`_box_mode`): a sign of an expression in the step factors is not
    decided at :data:`BOX_PRECISION` bits; the box must be halved (a plain interval bound of a
    function over a box is only as narrow as the box)."""


#: Highest precision (bits) of a sign of a box-dependent expression before the box is halved.
BOX_PRECISION = 256
#: While a box is checked: its precision cap (``None``: not in box mode).
_box_cap: list[int | None] = [None]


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
        raise _Fail(where, "expected an exact rational string")
    t = text.strip()
    if any(c not in "0123456789+-/." for c in t) or t.count("/") > 1:
        raise _Fail(where, f"not an exact rational: {text!r}")
    try:
        q = Fraction(t)
    except (ValueError, ZeroDivisionError):
        raise _Fail(where, f"not an exact rational: {text!r}") from None
    return q


class Num:
    """An interval-evaluable expression node (a rational stays a :class:`Fraction`)."""

    __slots__ = ("op", "args", "k", "prec", "lo", "hi", "dep")

    def __init__(self, op: str, args: tuple[Any, ...], k: int = 0) -> None:
        self.op, self.args, self.k = op, args, k
        self.prec, self.lo, self.hi = 0, Fraction(0), Fraction(0)
        #: Whether the node depends on a step-factor variable (``var``: a box parameter).
        self.dep = any(not _is_q(a) and a.dep for a in args)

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


def _is_q(x: Any) -> bool:
    return isinstance(x, Fraction)


def add(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if _is_q(a) and _is_q(b):
        return a + b
    if _is_q(b) and b == 0:
        return a
    if _is_q(a) and a == 0:
        return b
    return Num("+", (_lift(a), _lift(b)))


def sub(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if _is_q(a) and _is_q(b):
        return a - b
    if a is b:
        return Fraction(0)
    if _is_q(b) and b == 0:
        return a
    return Num("-", (_lift(a), _lift(b)))


def mul(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if _is_q(a) and _is_q(b):
        return a * b
    for x, y in ((a, b), (b, a)):
        if _is_q(x):
            if x == 0:
                return Fraction(0)
            if x == 1:
                return y
    return Num("*", (_lift(a), _lift(b)))


def div(a: Any, b: Any) -> Any:
    a, b = _lift(a), _lift(b)
    if _is_q(b):
        if b == 0:
            raise ZeroDivisionError("division by zero")
        if _is_q(a):
            return a / b
        return mul(1 / b, a)
    if sign(b) == 0:  # pragma: no cover - sign() never returns 0 for a Num
        raise ZeroDivisionError("division by zero")
    return Num("/", (_lift(a), b))


def root(a: Any, k: int) -> Any:
    """The real ``k``-th root (``k >= 2``) of ``a >= 0``; exact when ``a`` is a rational power."""
    if _is_q(a):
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


def _down(q: Fraction, p: int) -> Fraction:
    return Fraction(math.floor(q * (1 << p)), 1 << p)


def _up(q: Fraction, p: int) -> Fraction:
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
        return _down(lo, p), _up(hi, p)
    if k > MAX_ROOT_INDEX:
        raise _Undecided(f"root index {k} is too large for this checker")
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
            raise _NeedMore
        c = [a / b for a in iv[0] for b in iv[1]]
        return min(c), max(c)
    if op == "root":
        return _root_iv(iv[0][0], iv[0][1], n.k, p)
    raise ValueError(op)  # pragma: no cover - nodes are built by this module only


def _interval(x: Any, p: int) -> tuple[Fraction, Fraction]:
    """An interval ``[lo, hi]`` (Fractions) containing ``x``, computed at grid ``2^-p``."""
    if _is_q(x):
        return x, x
    if x.prec >= p:
        return x.lo, x.hi
    # iterative post-order: certificates chain points, so expressions are deep
    stack: list[tuple[Any, bool]] = [(x, False)]
    while stack:
        n, ready = stack.pop()
        if _is_q(n) or n.prec >= p:
            continue
        if not ready:
            stack.append((n, True))
            stack.extend((a, False) for a in n.args if not _is_q(a) and a.prec < p)
            continue
        iv = [(a, a) if _is_q(a) else (a.lo, a.hi) for a in n.args]
        lo, hi = _op_interval(n, iv, p)
        n.lo, n.hi, n.prec = _down(lo, p), _up(hi, p), p
    return x.lo, x.hi


def interval_over(x: Any, env: dict[int, tuple[Fraction, Fraction]], p: int
                  ) -> tuple[Fraction, Fraction]:
    """An interval holding ``x`` for every value of its variables in ``env`` (``k -> [lo,
    hi]``, a sub-box of the box ``x`` was built and decided on), at grid ``2^-p``; a fresh
    evaluation that ignores (and leaves alone) the nodes' cached intervals.  Raises
    ``_NeedMore`` when a divisor's interval holds 0."""
    if _is_q(x):
        return x, x
    memo: dict[int, tuple[Fraction, Fraction]] = {}
    stack: list[tuple[Any, bool]] = [(x, False)]
    while stack:
        n, ready = stack.pop()
        if _is_q(n) or id(n) in memo:
            continue
        if n.op == "var":
            memo[id(n)] = env.get(n.k, (n.lo, n.hi))
            continue
        if not n.dep and n.prec >= p:
            memo[id(n)] = (n.lo, n.hi)
            continue
        if not ready:
            stack.append((n, True))
            stack.extend((a, False) for a in n.args if not _is_q(a) and id(a) not in memo)
            continue
        iv = [(a, a) if _is_q(a) else memo[id(a)] for a in n.args]
        lo, hi = _op_interval(n, iv, p)
        memo[id(n)] = (_down(lo, p), _up(hi, p))
    return memo[id(x)]


def sign(x: Any, what: str = "a sign") -> int:
    """The certified sign of ``x``: exact for a Fraction; by intervals at rising precision for
    an expression.  Raises ``_Undecided`` when no interval up to :data:`MAX_PRECISION` bits
    excludes 0 (a zero the certificate does not make known by construction)."""
    if _is_q(x):
        return (x > 0) - (x < 0)
    p = START_PRECISION
    cap = _box_cap[0]
    while p <= MAX_PRECISION:
        try:
            lo, hi = _interval(x, p)
        except _NeedMore:
            lo, hi = Fraction(-1), Fraction(1)
        if lo > 0:
            return 1
        if hi < 0:
            return -1
        p *= 2
        if cap is not None and p > cap and x.dep:
            # over a box more bits do not help: the box's width bounds the interval's
            raise _Split(what)
    raise _Undecided(f"could not decide {what} within {MAX_PRECISION} bits")


def enclosure(x: Any, bits: int) -> tuple[Fraction, Fraction]:
    """An interval of width at most ``2^-bits`` holding ``x``."""
    p = max(START_PRECISION, bits + 16)
    while p <= 4 * MAX_PRECISION:
        try:
            lo, hi = _interval(x, p)
        except _NeedMore:
            p *= 2
            continue
        if hi - lo <= Fraction(1, 1 << bits):
            return lo, hi
        p *= 2
    raise _Undecided(f"no enclosure of width 2^-{bits}")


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
    raise _Undecided(f"could not compare {what} with 1 + 3/ln 2")


# -- powers ---------------------------------------------------------------------------------


def _power(a: Any, n: int) -> Any:
    result: Any = Fraction(1)
    base = a
    while n:
        if n & 1:
            result = mul(result, base)
        n >>= 1
        if n:
            base = mul(base, base)
    return result


# -- points with provenance --------------------------------------------------------------------


@dataclass
class Pt:
    """A point; ``lines`` are rational lines ``(A, B)`` it lies on *by construction*."""

    x: Any
    y: Any
    lines: list[tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]]] = field(
        default_factory=list)
    #: ``(start, vertex)`` when the point was built as ``start + f (vertex - start)``: it lies
    #: on the line of those two points by construction (that line need not be rational).
    on2: tuple[Any, Any] | None = None

    @property
    def rational(self) -> bool:
        return _is_q(self.x) and _is_q(self.y)

    def q(self) -> tuple[Fraction, Fraction]:
        return (self.x, self.y)


def _cross_q(a: Any, b: Any, c: Any) -> Any:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_line_q(line: Any, c: Any) -> bool:
    return _cross_q(line[0], line[1], c) == 0


def _known_on(p: Pt, line: Any) -> bool:
    """``p`` lies on the rational line ``line``, exactly or by construction."""
    if p.rational:
        return _on_line_q(line, p.q())
    return any(_on_line_q(line, k[0]) and _on_line_q(line, k[1]) for k in p.lines)


def orient(a: Pt, b: Pt, c: Pt, what: str) -> int:
    """Sign of ``cross(b - a, c - a)``: exact, zero by construction, or by intervals."""
    pts = (a, b, c)
    if all(p.rational for p in pts):
        return sign(_cross_q(a.q(), b.q(), c.q()))
    if _same(a, b) or _same(b, c) or _same(a, c):
        return 0
    for i, x in enumerate(pts):
        if x.on2 is not None:
            y, z = (p for j, p in enumerate(pts) if j != i)
            if (_same(x.on2[0], y) and _same(x.on2[1], z)) or \
                    (_same(x.on2[0], z) and _same(x.on2[1], y)):
                return 0
    cands = [k for p in pts if not p.rational for k in p.lines]
    rat = [p.q() for p in pts if p.rational]
    if len(rat) >= 2 and rat[0] != rat[1]:
        cands.append((rat[0], rat[1]))
    for line in cands:
        if line[0] != line[1] and all(_known_on(p, line) for p in pts):
            return 0
    val = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
    return sign(val, what)


def _same(a: Pt, b: Pt) -> bool:
    """The same point: the same construction, or equal rational points."""
    return a is b or (a.rational and b.rational and a.q() == b.q())


def _dot(a: Pt, b: Pt, c: Pt) -> Any:
    """``(b - a) . (c - a)``."""
    return (b.x - a.x) * (c.x - a.x) + (b.y - a.y) * (c.y - a.y)


def dist(a: Pt, b: Pt) -> Any:
    dx, dy = b.x - a.x, b.y - a.y
    return sqrt(dx * dx + dy * dy)


# -- the polygon -------------------------------------------------------------------------------


class Poly:
    """The instance's polygon: input vertices, with its own exact tests (counter-clockwise
    internally; indices stay input indices)."""

    def __init__(self, verts: list[tuple[Fraction, Fraction]]) -> None:
        self.v = verts
        self.n = len(verts)
        area2 = sum(verts[i][0] * verts[(i + 1) % self.n][1]
                    - verts[(i + 1) % self.n][0] * verts[i][1] for i in range(self.n))
        self.ccw = area2 > 0
        self.pts = [Pt(x, y) for x, y in verts]

    def succ(self, i: int) -> int:
        """The next vertex counter-clockwise."""
        return (i + 1) % self.n if self.ccw else (i - 1) % self.n

    def pred(self, i: int) -> int:
        return (i - 1) % self.n if self.ccw else (i + 1) % self.n

    def edges(self) -> list[tuple[int, int]]:
        """Edges as ``(a, b)`` with the interior to the left of ``a -> b``."""
        return [(i, self.succ(i)) for i in range(self.n)]

    def reflex(self, i: int) -> bool:
        a, b, c = self.v[self.pred(i)], self.v[i], self.v[self.succ(i)]
        return _cross_q(a, b, c) < 0


def _seg_rel_q(a: Any, b: Any, c: Any, d: Any) -> bool:
    """Whether closed segments ``ab`` and ``cd`` (rational) meet."""
    def o(p: Any, q: Any, r: Any) -> int:
        v = _cross_q(p, q, r)
        return (v > 0) - (v < 0)

    def within(p: Any, q: Any, r: Any) -> bool:  # r on line pq: inside the closed box
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and \
            min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    o1, o2, o3, o4 = o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return (o1 == 0 and within(a, b, c)) or (o2 == 0 and within(a, b, d)) or \
        (o3 == 0 and within(c, d, a)) or (o4 == 0 and within(c, d, b))


def check_simple(verts: list[Any], where: str) -> None:
    """O(n^2) exact simplicity: >= 3 distinct vertices, non-zero area, non-adjacent edges
    disjoint, adjacent edges meeting only at their common vertex."""
    n = len(verts)
    if n < 3:
        raise _Fail(where, f"a polygon needs at least 3 vertices, got {n}")
    seen: dict[Any, int] = {}
    for i, p in enumerate(verts):
        if p in seen:
            raise _Fail(f"{where}[{i}]", f"repeats vertex {seen[p]}")
        seen[p] = i
    if all(_cross_q(verts[0], verts[1], p) == 0 for p in verts[2:]):
        raise _Fail(where, "zero area: all vertices are collinear")
    for i in range(n):
        a, b, c = verts[i - 1], verts[i], verts[(i + 1) % n]
        ab = (a[0] - b[0], a[1] - b[1])
        cb = (c[0] - b[0], c[1] - b[1])
        if ab[0] * cb[1] - ab[1] * cb[0] == 0 and ab[0] * cb[0] + ab[1] * cb[1] > 0:
            raise _Fail(f"{where}[{i}]", "a spike: its two edges overlap")
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _seg_rel_q(verts[i], verts[(i + 1) % n], verts[j], verts[(j + 1) % n]):
                raise _Fail(where, f"edges {i} and {j} meet: the polygon is not simple")


def _in_cone(P: Poly, w: int, p: Pt, q: Pt, what: str) -> bool:
    """Does the segment from the vertex ``w`` (on line ``pq``) in direction ``q - p`` start in
    the closed polygon?  Signs ``cross(e, d)`` are written as orientations of ``p, q`` and the
    edge's far end, so a direction along an edge is zero by construction."""
    a, b = P.pts[P.succ(w)], P.pts[P.pred(w)]  # e_out = a - w, e_in = b - w
    # sign(cross(x - w, q - p)) = -orient(p, q, x) because w lies on line pq
    c_out = -orient(p, q, a, what)  # cross(e_out, d)
    c_in = -orient(p, q, b, what)   # cross(e_in, d)
    turn = _cross_q(P.v[P.pred(w)], P.v[w], P.v[P.succ(w)])
    if turn > 0:  # convex: d between e_out and e_in counter-clockwise
        return c_out >= 0 and c_in <= 0
    if turn == 0:  # straight angle: the left half-plane of the edge
        return c_out >= 0
    # reflex: not strictly inside the exterior wedge from e_in to e_out
    return not (c_in > 0 and c_out < 0)


def segment_inside(P: Poly, p: Pt, q: Pt, where: str) -> None:
    """Fail unless the closed segment ``pq`` lies in the closed polygon.  Precondition: ``p``
    is in it (a vertex, or the end of a segment an earlier step proved inside).

    Method: a proper crossing of an edge fails; otherwise the segment meets the boundary only
    at vertices on it (and along edges between such vertices), so it is cut there into pieces
    that are each entirely inside, on the boundary or outside; each piece is classified by the
    direction at its start (interior cone at a vertex, side of an edge, or an interior point).
    """
    if p is q or (p.rational and q.rational and p.q() == q.q()):
        return
    what = f"a sign on {where}"
    verts = P.pts
    for (ia, ib) in P.edges():
        A, B = verts[ia], verts[ib]
        s1, s2 = orient(p, q, A, what), orient(p, q, B, what)
        if s1 * s2 < 0:
            s3, s4 = orient(A, B, p, what), orient(A, B, q, what)
            if s3 * s4 < 0:
                raise _Fail(where, f"the segment crosses edge ({ia}, {ib}): it leaves the "
                                   f"polygon")
    d2 = _dot(p, q, q)
    contacts: list[int] = []
    start_vertex: int | None = None
    for w in range(P.n):
        W = verts[w]
        if p.rational and p.q() == W.q():
            start_vertex = w
            continue
        if q.rational and q.q() == W.q():
            continue
        if orient(p, q, W, what) != 0:
            continue
        t = _dot(p, q, W)
        if sign(t, what) > 0 and sign(t - d2, what) < 0:
            contacts.append(w)
    # sort the contacts along the segment (distinct vertices on one line: never equal)
    def cmp(a: int, b: int) -> int:
        return sign(_dot(p, q, verts[a]) - _dot(p, q, verts[b]), what)

    contacts.sort(key=functools.cmp_to_key(cmp))
    # the first piece, from p
    if start_vertex is not None:
        if not _in_cone(P, start_vertex, p, q, what):
            raise _Fail(where, f"the segment leaves the polygon at vertex {start_vertex}")
    else:
        for (ia, ib) in P.edges():
            A, B = verts[ia], verts[ib]
            if orient(A, B, p, what) != 0:
                continue
            ta = _dot(A, B, p)
            if sign(ta, what) < 0 or sign(ta - _dot(A, B, B), what) > 0:
                continue
            # p on edge (A, B): the direction must not point to its right (outside)
            if orient(A, B, q, what) < 0:
                raise _Fail(where, f"the segment leaves the polygon across edge ({ia}, {ib})")
    for w in contacts:
        if not _in_cone(P, w, p, q, what):
            raise _Fail(where, f"the segment leaves the polygon at vertex {w}")


# -- critical segments, re-derived -----------------------------------------------------------


def _locate_q(P: Poly, m: Any) -> int:
    """Closed point location of a rational point: 1 inside or on the boundary, 0 outside."""
    inside = False
    for ia, ib in P.edges():
        a, b = P.v[ia], P.v[ib]
        if _cross_q(a, b, m) == 0 and min(a[0], b[0]) <= m[0] <= max(a[0], b[0]) and \
                min(a[1], b[1]) <= m[1] <= max(a[1], b[1]):
            return 1
        if (a[1] > m[1]) != (b[1] > m[1]):
            x = a[0] + (m[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > m[0]:
                inside = not inside
    return 1 if inside else 0


def ray_exit(P: Poly, o: Any, d: Any) -> Any:
    """Where the ray ``o + lam d`` (``o`` a vertex, rational ``d``) first leaves the closed
    polygon; ``o`` itself when it starts outside.  Grazing contacts do not stop it (the pieces
    between boundary contacts are located by their midpoints)."""
    params: set[Fraction] = set()
    for ia, ib in P.edges():
        a, b = P.v[ia], P.v[ib]
        e = (b[0] - a[0], b[1] - a[1])
        den = d[0] * e[1] - d[1] * e[0]
        oa = (a[0] - o[0], a[1] - o[1])
        if den == 0:
            if oa[0] * d[1] - oa[1] * d[0] == 0:  # collinear: both ends are contacts
                dd = d[0] * d[0] + d[1] * d[1]
                for x in (a, b):
                    lam = ((x[0] - o[0]) * d[0] + (x[1] - o[1]) * d[1]) / dd
                    if lam > 0:
                        params.add(lam)
            continue
        lam = (oa[0] * e[1] - oa[1] * e[0]) / den
        mu = (oa[0] * d[1] - oa[1] * d[0]) / den
        if lam > 0 and 0 <= mu <= 1:
            params.add(lam)
    prev = Fraction(0)
    for lam in sorted(params):
        mid = (prev + lam) / 2
        if not _locate_q(P, (o[0] + mid * d[0], o[1] + mid * d[1])):
            return (o[0] + prev * d[0], o[1] + prev * d[1])
        prev = lam
    return (o[0] + prev * d[0], o[1] + prev * d[1])


def _tangent_at(P: Poly, x: int, u: Any, w: Any) -> bool:
    """No edge of vertex ``x`` strictly crosses the line ``u w``."""
    s1 = _cross_q(u, w, P.v[P.pred(x)])
    s2 = _cross_q(u, w, P.v[P.succ(x)])
    return not (s1 * s2 < 0)


def _critical_ok(P: Poly, t: int, kind: str, verts: list[int], a: Any, b: Any) -> str | None:
    """``None`` if ``[a, b]`` is the critical segment an event of ``kind`` at ``verts`` needs,
    else why not.  Inflection ray of reflex ``r`` (appearance/disappearance of ``r``): from
    ``r`` along an edge of ``r`` extended, to the exit.  Merge/split of ``(u, w)``: the ray
    beyond ``u`` away from ``w`` to the exit, ``u w`` a bitangent (mutually visible reflex
    vertices, tangent at both) or an edge between two reflex vertices.  Target seen/lost: the
    ray beyond a reflex ``r != t`` away from ``t``, to the exit."""
    def ray_from(r: int, away: Any) -> str | None:
        if not P.reflex(r):
            return f"vertex {r} is not reflex"
        o = P.v[r]
        if a != o:
            return f"the line does not start at vertex {r}"
        d = (o[0] - away[0], o[1] - away[1])
        x = ray_exit(P, o, d)
        if x == o:
            return "the ray starts outside the polygon"
        return None if x == b else "the line does not end where its ray leaves the polygon"

    if kind in ("appearance", "disappearance"):
        if len(verts) != 1:
            return "expected one vertex"
        r = verts[0]
        for q in (P.pred(r), P.succ(r)):
            if ray_from(r, P.v[q]) is None:
                return None
        return f"not an inflection ray of vertex {r}"
    if kind in ("merge", "split"):
        if len(verts) != 2:
            return "expected two vertices"
        u, w = verts
        why = ray_from(u, P.v[w])
        if why:
            return why
        if w in (P.pred(u), P.succ(u)):
            return None if P.reflex(w) else f"vertex {w} is not reflex"
        if not P.reflex(w):
            return f"vertex {w} is not reflex"
        if not (_tangent_at(P, u, P.v[u], P.v[w]) and _tangent_at(P, w, P.v[u], P.v[w])):
            return f"the line of {u} and {w} is not tangent at both"
        try:
            segment_inside(P, P.pts[u], P.pts[w], "bitangent")
        except _Fail:
            return f"vertices {u} and {w} do not see each other"
        return None
    if kind in ("target-seen", "target-lost"):
        for r in range(P.n):
            if r != t and P.v[r] == a:
                return ray_from(r, P.v[t])
        return "the line does not start at a vertex"
    return f"an event of kind {kind!r} has no critical line"


def check_events(P: Poly, t: int, W: Any, moves: list[Any], where: str) -> None:
    """Every event names where it happened (the move's start or stop); an event with a line
    lies on it (exactly or by construction), and the line is the critical segment its kind
    needs, re-derived by :func:`_critical_ok`."""
    for i, m in enumerate(moves):
        evs = _get(m, "events", f"{where}.moves[{i}]", list)
        if m.get("reason") == "event" and not any(
                isinstance(ev, dict) and ev.get("at") == "stop" for ev in evs):
            raise _Fail(f"{where}.moves[{i}].events", "the move stopped at an event, but no "
                                                      "event is listed at its stop")
        for j, ev in enumerate(evs):
            w = f"{where}.moves[{i}].events[{j}]"
            kind = _get(ev, "kind", w, str)
            at = _get(ev, "at", w, str)
            if at not in ("start", "stop"):
                raise _Fail(f"{w}.at", "expected 'start' or 'stop'")
            vs = [_index(v, P.n, f"{w}.vertices[{k}]")
                  for k, v in enumerate(_get(ev, "vertices", w, list))]
            line = ev.get("line")
            if line is None:
                continue
            if not isinstance(line, list) or len(line) != 2:
                raise _Fail(f"{w}.line", "expected two points")
            a, b = _point_q(line[0], f"{w}.line[0]"), _point_q(line[1], f"{w}.line[1]")
            if a == b:
                raise _Fail(f"{w}.line", "a single point is not a line")
            pt = W.pts[i + 1] if at == "stop" else W.pts[i]
            if orient(Pt(*a), Pt(*b), pt, f"the event point at {w}") != 0:
                raise _Fail(w, f"the event's point (path[{i + 1 if at == 'stop' else i}]) is "
                               "not on its line")
            why = _critical_ok(P, t, kind, vs, a, b)
            if why:
                raise _Fail(f"{w}.line", f"not a critical segment of a {kind}: {why}")


# -- the certificate -------------------------------------------------------------------------


def _get(d: Any, key: str, where: str, kind: Any = None) -> Any:
    if not isinstance(d, dict) or key not in d:
        raise _Fail(where, f"missing field {key!r}")
    v = d[key]
    if kind is not None and (not isinstance(v, kind) or isinstance(v, bool) and kind is not bool):
        raise _Fail(f"{where}.{key}", f"expected {getattr(kind, '__name__', kind)}")
    return v


def _point_q(raw: Any, where: str) -> tuple[Fraction, Fraction]:
    if not isinstance(raw, list) or len(raw) != 2:
        raise _Fail(where, "expected a point [x, y]")
    return (parse_rational(raw[0], f"{where}[0]"), parse_rational(raw[1], f"{where}[1]"))


def _index(raw: Any, n: int, where: str) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or not 0 <= raw < n:
        raise _Fail(where, f"expected a vertex index in 0..{n - 1}")
    return raw


def _within(x: Any, enc: Any, where: str, what: str) -> None:
    """``x`` lies strictly inside the stated enclosure ``[lo, hi]``."""
    if not isinstance(enc, list) or len(enc) != 2:
        raise _Fail(where, "expected an enclosure [lo, hi]")
    lo, hi = parse_rational(enc[0], f"{where}[0]"), parse_rational(enc[1], f"{where}[1]")
    if not lo <= hi:
        raise _Fail(where, "the enclosure is empty")
    if _is_q(x):
        ok = lo <= x <= hi
    else:
        ok = sign(x - lo, what) > 0 and sign(hi - x, what) > 0
    if not ok:
        raise _Fail(where, f"the recomputed {what} is not in the stated enclosure")


#: How far a stated decimal (a figure, an ``approx`` coordinate; written to 15 digits) may be
#: from the recomputed value.
DECIMAL_TOLERANCE = Fraction(1, 10**12)


def _decimal_close(x: Any, text: Any, where: str, what: str) -> None:
    """The stated decimal is within :data:`DECIMAL_TOLERANCE` of the recomputed value: an
    enclosure of width below a quarter of it must lie in ``[d - tol, d + tol]`` (a figure
    rounded to 15 digits is off by far less, so no zero test is ever needed)."""
    d = parse_rational(text, where)
    tol = DECIMAL_TOLERANCE
    lo, hi = enclosure(x, 44)  # 2^-44 < 10^-12 / 4
    if not (d - tol <= lo and hi <= d + tol):
        raise _Fail(where, f"the stated {what} {text} disagrees with the recomputed value")


@dataclass
class _Walk:
    pts: list[Pt]
    seg_len: list[Any]
    reached: bool


def _event_line(moves: list[Any], i: int, node: Any, w: str) -> tuple[Any, Any]:
    """The rational line of the event that a crossing stop names (an event at the stop)."""
    j = _get(node, "event", w)
    evs = _get(moves[i - 1], "events", f"{w}: its move", list) if i - 1 < len(moves) else []
    if isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < len(evs):
        raise _Fail(f"{w}.event", f"the crossing names event {j!r}, which move {i - 1} does "
                                  "not list")
    ev = evs[j]
    if not isinstance(ev, dict):
        raise _Fail(f"{w}.event", "the named event is not an object")
    line = ev.get("line")
    if ev.get("at") != "stop" or not isinstance(line, list) or len(line) != 2:
        raise _Fail(f"{w}.event", "the named event has no critical line at the stop")
    a = _point_q(line[0], f"{w}: event line[0]")
    b = _point_q(line[1], f"{w}: event line[1]")
    if a == b:
        raise _Fail(f"{w}.event", "the event's line is a single point")
    return a, b


def _build_path(P: Poly, s: int, t: int, walk: Any, where: str, step_length: Any,
                approx: bool = True) -> _Walk:
    """Re-construct every path vertex from its construction and check every segment.

    ``step_length(i, node, seg_len, w)`` is the length left of the metric step that ends at
    path vertex ``i``, derived from the move's funnel stage and the parameters (no length is
    stated).
    ``approx=False``: the ``approx`` coordinates are compared elsewhere (at a box centre)."""
    raw = _get(walk, "path", where, list)
    moves = _get(walk, "moves", where, list)
    if len(moves) != len(raw) - 1:
        raise _Fail(f"{where}.moves", f"{len(moves)} moves for {len(raw) - 1} path segments")
    if not raw:
        raise _Fail(f"{where}.path", "the path is empty")
    pts: list[Pt] = []
    seg_len: list[Any] = []
    n = P.n
    for i, node in enumerate(raw):
        w = f"{where}.path[{i}]"
        at = _get(node, "at", w, str)
        if i == 0:
            if at != "vertex" or _index(_get(node, "vertex", w), n, f"{w}.vertex") != s:
                raise _Fail(w, "the path does not start at s")
            pts.append(P.pts[s])
            continue
        prev = pts[-1]
        if at == "vertex":
            pt = P.pts[_index(_get(node, "vertex", w), n, f"{w}.vertex")]
        else:
            v = _index(_get(node, "toward", w), n, f"{w}.toward")
            V = P.pts[v]
            if prev.rational and prev.q() == V.q():
                raise _Fail(w, "a move toward the vertex the robot stands on")
            lines = [k for k in prev.lines if _known_on(V, k)]
            if prev.rational:
                lines.append((prev.q(), V.q()))
            full = dist(prev, V)
            try:
                if at == "step":
                    d = step_length(i, node, seg_len, w)
                    if sign(d, f"the step length at {w}") <= 0:
                        raise _Fail(w, "the step length left is not positive")
                    if sign(d - full, f"the step length at {w}") >= 0:
                        raise _Fail(w, "the step reaches or passes the vertex (a stop at the "
                                       "vertex is written as the vertex)")
                    f = div(d, full)
                elif at == "cross":
                    a, b = _event_line(moves, i, node, w)
                    A, B = Pt(*a), Pt(*b)
                    e = (b[0] - a[0], b[1] - a[1])
                    wx, wy = V.x - prev.x, V.y - prev.y
                    den = e[0] * wy - e[1] * wx
                    if sign(den, f"the crossing at {w}") == 0:
                        raise _Fail(w, "the motion is parallel to the stated line")
                    f = div(e[0] * (a[1] - prev.y) - e[1] * (a[0] - prev.x), den)
                    if sign(f, f"the crossing at {w}") <= 0 or \
                            sign(f - 1, f"the crossing at {w}") >= 0:
                        raise _Fail(w, "the crossing is not strictly between the start and "
                                       "the vertex")
                    lines.append((a, b))
                else:
                    raise _Fail(f"{w}.at", f"unknown construction {at!r}")
                pt = Pt(prev.x + f * (V.x - prev.x), prev.y + f * (V.y - prev.y), lines,
                        (prev, V))
                if at == "cross":
                    tt = _dot(A, B, pt)
                    if sign(tt, f"the crossing at {w}") < 0 or \
                            sign(tt - _dot(A, B, B), f"the crossing at {w}") > 0:
                        raise _Fail(w, "the crossing is not on the stated critical segment")
            except ZeroDivisionError:
                raise _Fail(w, "division by zero") from None
        if approx and "approx" in node:
            ap = node["approx"]
            if not isinstance(ap, list) or len(ap) != 2:
                raise _Fail(f"{w}.approx", "expected [x, y]")
            for k, c in enumerate((pt.x, pt.y)):
                _decimal_close(c, ap[k], f"{w}.approx[{k}]", "coordinate")
        segment_inside(P, prev, pt, f"{w} (segment from path[{i - 1}])")
        seg_len.append(dist(prev, pt))
        pts.append(pt)
    last = pts[-1]
    reached = last.rational and last.q() == P.v[t]
    return _Walk(pts, seg_len, reached)


def _sum(xs: list[Any]) -> Any:
    # balanced, so intervals stay narrow
    xs = list(xs) or [Fraction(0)]
    while len(xs) > 1:
        xs = [add(xs[i], xs[i + 1]) if i + 1 < len(xs) else xs[i] for i in range(0, len(xs), 2)]
    return xs[0]


def check_shortest(P: Poly, s: int, t: int, raw: Any, where: str) -> Any:
    """The stated shortest path: polygon vertices from ``s`` to ``t``, inside, taut at every
    vertex; returns its length."""
    vs = _get(raw, "vertices", where, list)
    idx = [_index(v, P.n, f"{where}.vertices[{i}]") for i, v in enumerate(vs)]
    if len(idx) < 2 or idx[0] != s or idx[-1] != t:
        raise _Fail(f"{where}.vertices", "the shortest path must run from s to t")
    for i in range(len(idx) - 1):
        if idx[i] == idx[i + 1]:
            raise _Fail(f"{where}.vertices[{i + 1}]", "repeats the previous vertex")
        segment_inside(P, P.pts[idx[i]], P.pts[idx[i + 1]],
                       f"{where}.vertices[{i}..{i + 1}]")
    for i in range(1, len(idx) - 1):
        a, w, b = P.v[idx[i - 1]], P.v[idx[i]], P.v[idx[i + 1]]
        turn = _cross_q(a, w, b)
        wa = (a[0] - w[0], a[1] - w[1])
        wb = (b[0] - w[0], b[1] - w[1])
        if turn == 0:
            if wa[0] * wb[0] + wa[1] * wb[1] < 0:
                continue  # straight through w
            raise _Fail(f"{where}.vertices[{i}]", "the path turns back")
        # taut: the exterior wedge at w (between its edges) lies in the convex side of the turn
        e1, e2 = P.v[P.succ(idx[i])], P.v[P.pred(idx[i])]

        def in_wedge(x: Any, w: Any = w, wa: Any = wa, wb: Any = wb, turn: Any = turn) -> bool:
            d = (x[0] - w[0], x[1] - w[1])
            c1 = wa[0] * d[1] - wa[1] * d[0]  # cross(wa, d)
            c2 = d[0] * wb[1] - d[1] * wb[0]  # cross(d, wb)
            return (c1 >= 0 and c2 >= 0) if turn < 0 else (c1 <= 0 and c2 <= 0)

        if not (P.reflex(idx[i]) and in_wedge(e1) and in_wedge(e2)):
            raise _Fail(f"{where}.vertices[{i}]",
                        f"the path is not taut at vertex {idx[i]}: it can be shortened")
    return _sum([dist(P.pts[idx[i]], P.pts[idx[i + 1]]) for i in range(len(idx) - 1)])


def _pair(raw: Any, n: int, where: str) -> tuple[int | None, int | None]:
    if not isinstance(raw, list) or len(raw) != 2:
        raise _Fail(where, "expected [g_l, g_r]")
    return tuple(None if v is None else _index(v, n, f"{where}[{k}]")  # type: ignore[return-value]
                 for k, v in enumerate(raw))


#: The text of the randomized bound in verdict figures (``claims.RANDOMIZED_BOUND_TEXT``).
RANDOMIZED_BOUND_TEXT = "1 + 3/ln 2 (= 5.32808...)"


#: The walk parameters a certificate may state (``params``), all of them.  Each is either
#: re-derived by the checker or reported as consistency only (:func:`param_report`); any other
#: key is refused, so no parameter a verdict depends on can pass unseen.
PARAM_FIELDS = ("strategy", "reading", "unit", "eps", "first", "seed", "max_moves", "arrival")
#: Readings the pipeline knows (``identify-<reading>``).
READINGS = ("oracle", "scan", "adjacent")
#: The strategy's rule at a reached gap vertex (``params.arrival``; docs/policies.md).
ARRIVALS = ("rules", "restart")
#: Bits of the grid of a seeded step factor ``1 + k/2^b`` (the strategy's ``eps_bits``).
SEED_FACTOR_BITS = 64


@dataclass
class Params:
    """The parsed walk parameters of a claim entry (:func:`check_params`)."""

    strategy: str
    reading: str
    unit: Fraction
    eps: Fraction | None
    first: str
    seed: Any
    max_moves: int
    arrival: str | None


def check_params(claim: str, params: Any, where: str) -> Params:
    """Parse and check the walk parameters of an entry.  Every key must be one of
    :data:`PARAM_FIELDS` (another is refused, naming it: the checker would not know whether the
    verdict depends on it); the claims fix some of them (docs/claims.md, docs/certificates.md
    "Walk parameters"): the ratio claims the strategy, ``update-rules`` the oracle reading,
    ``identify-<r>`` the reading ``r``."""
    if not isinstance(params, dict):
        raise _Fail(where, "expected an object")
    for key in params:
        if key not in PARAM_FIELDS:
            raise _Fail(f"{where}.{key}", f"unknown walk parameter {key!r} (this checker knows "
                                          f"{', '.join(PARAM_FIELDS)}): it cannot tell whether "
                                          "the verdict depends on it")
    need = {"det-ratio-9": ("strategy", "deterministic"),
            "rand-ratio-5.33-draw": ("strategy", "randomized"),
            "rand-ratio-5.33": ("strategy", "randomized"),
            "update-rules": ("reading", "oracle")}.get(claim)
    if claim.startswith("identify-"):
        need = ("reading", claim.removeprefix("identify-"))
    if need and params.get(need[0]) != need[1]:
        raise _Fail(f"{where}.{need[0]}", f"{claim} is about the {need[1]} {need[0]}, the "
                                          f"certificate says {params.get(need[0])!r}")

    def one_of(key: str, allowed: tuple[str, ...], default: Any = None) -> Any:
        v = params.get(key, default)
        if v not in allowed:
            raise _Fail(f"{where}.{key}", f"expected one of {', '.join(allowed)}, got {v!r}")
        return v

    strategy = one_of("strategy", ("deterministic", "randomized"))
    reading = one_of("reading", READINGS)
    first = one_of("first", ("left", "right"), "right")
    raw_unit = params.get("unit", 1)
    if isinstance(raw_unit, bool) or not isinstance(raw_unit, (int, str)):
        raise _Fail(f"{where}.unit", "expected an exact rational")
    unit = parse_rational(str(raw_unit), f"{where}.unit")
    if unit <= 0:
        raise _Fail(f"{where}.unit", "the step unit must be positive")
    eps = params.get("eps")
    if eps is not None:
        if isinstance(eps, bool) or not isinstance(eps, (int, str)):
            raise _Fail(f"{where}.eps", "expected an exact rational or null")
        eps = parse_rational(str(eps), f"{where}.eps")
        if not 0 <= eps < 1:
            raise _Fail(f"{where}.eps", f"eps lies in [0, 1), got {eps}")
    seed = params.get("seed")
    if isinstance(seed, bool) or not (seed is None or isinstance(seed, (int, str))):
        raise _Fail(f"{where}.seed", "expected an integer, a string or null")
    mm = params.get("max_moves", 200)
    if isinstance(mm, bool) or not isinstance(mm, int) or mm < 1:
        raise _Fail(f"{where}.max_moves", "expected a positive integer")
    arrival = params.get("arrival")
    if arrival is not None:
        one_of("arrival", ARRIVALS)
    return Params(strategy, reading, unit, eps, first, seed, mm, arrival)


def _seeded_draws(seed: Any, n: int) -> list[tuple[Fraction, int]]:
    """The first ``n`` funnels' draws ``(2^eps, X)`` of the seeded randomized strategy, replayed
    with the standard library's Mersenne Twister: per funnel, a step factor on the grid
    ``1 + k/2^b`` kept with probability ``ceil(2^b/m)/2^b`` (the law of ``2^eps``, ``eps ~
    U[0, 1)``, restricted to the grid by rejection), then the coin ``X`` — the documented draw
    of the strategy (docs/certificates.md, "Walk parameters"), written again here."""
    rng = random.Random(0 if seed is None else seed)
    b = SEED_FACTOR_BITS
    out = []
    for _ in range(n):
        while True:
            k = rng.getrandbits(b)
            j = rng.getrandbits(b)
            if j * ((1 << b) + k) < 1 << (2 * b):
                m = Fraction((1 << b) + k, 1 << b)
                break
        out.append((m, rng.getrandbits(1)))
    return out


def _two_to(eps: Fraction) -> Any:
    """``2^eps`` for a rational ``eps = a/b``: ``2^q root(2, b)^r`` with ``a = q b + r``."""
    q, r = divmod(eps.numerator, eps.denominator)
    return mul(Fraction(2) ** q, _power(root(Fraction(2), eps.denominator), r))


def _funnel_draws(p: Params, n: int) -> tuple[list[Any], list[str], str]:
    """Per funnel ``k < n``: the step factor ``m_k`` and the side of its odd stages, derived
    from the parameters alone (deterministic: ``1`` and ``first``; randomized with ``eps``:
    ``2^eps`` and ``first``; seeded: the replayed draw), and how they were derived."""
    if p.strategy == "deterministic":
        return [Fraction(1)] * n, [p.first] * n, "params.first"
    if p.eps is not None:
        return [_two_to(p.eps)] * n, [p.first] * n, "params.first"
    draws = _seeded_draws(p.seed, n)
    return ([m for m, _ in draws], ["right" if x == 1 else "left" for _, x in draws],
            "the seed's coin")


def _walk_stages(P: Poly, walk: Any, p: Params, where: str) -> tuple[list[Any], Any, int]:
    """The walk's funnel stages (:func:`_stages`, with the sides of the parameters' draws)
    and the length left of a stage at a move, ``a_i u m_k`` minus the stage's earlier
    segments: every metric step is derived from the parameters, none is stated.  Also checks
    the decisions that the stated stop facts determine: a stage move heads for the robot's
    stated gap of its side (``g_before``), a stop at a metric step is a ``length`` stop and
    vice versa, and the walk has at most ``max_moves`` moves."""
    moves = _get(walk, "moves", where, list)
    path = _get(walk, "path", where, list)
    if len(moves) > p.max_moves:
        raise _Fail(f"{where}.moves", f"{len(moves)} moves, but params.max_moves is "
                                      f"{p.max_moves}")
    for mi, m in enumerate(moves):
        if not isinstance(m, dict) or "stage" not in m:
            raise _Fail(f"{where}.moves[{mi}].stage", "missing (this checker derives every "
                                                      "metric step from its funnel stage)")
    draws: list[tuple[Any, str]] = []

    def draw(k: int) -> tuple[Any, str]:
        while len(draws) <= k:
            ms, sides, _ = _funnel_draws(p, k + 1)
            draws[:] = list(zip(ms, sides, strict=True))
        return draws[k]

    def first(k: int, w: str) -> tuple[str, str]:
        if k >= MAX_STAGE:
            raise _Fail(f"{w}.stage.funnel", f"funnels are 0..{MAX_STAGE - 1}, got {k}")
        return draw(k)[1], _funnel_draws(p, 0)[2]

    stages, funnels = _stages(moves, first, where)
    for mi, (m, st) in enumerate(zip(moves, stages, strict=True)):
        w = f"{where}.moves[{mi}]"
        node = path[mi + 1] if mi + 1 < len(path) else None
        at = node.get("at") if isinstance(node, dict) else None
        reason = m.get("reason")
        # a stage may end exactly at a polygon vertex (written as the vertex), so only the
        # metric step itself is bound to its reason
        if (at == "step" and reason != "length") or (reason == "length" and at == "cross"):
            raise _Fail(f"{w}.reason", f"a move that stops at a metric step is a 'length' "
                                       f"stop, and a 'length' stop is no crossing; stated "
                                       f"{reason!r} at a {at!r} stop")
        if st is None:
            continue
        side = m["stage"]["side"]
        g = _pair(_get(m, "g_before", w), P.n, f"{w}.g_before")
        want = g[1] if side == "right" else g[0]
        got = _get(m, "toward", w)
        if want is None or got != want:
            raise _Fail(f"{w}.toward", f"a stage toward the {side} heads for the robot's "
                                       f"g_{side[0]} = {want!r} (g_before), not {got!r}")
    unit = p.unit

    def left(mi: int, seg_len: list[Any]) -> Any:
        st = stages[mi]
        assert st is not None
        k, i, start = st
        return sub(mul(stage_length(i) * unit, draw(k)[0]), _sum(seg_len[start:mi]))

    return stages, left, funnels




def check_arrival_param(claim: str, params: Any, where: str) -> str | None:
    """``params.arrival`` of a claim that walks: ``"rules"`` or ``"restart"``, never omitted
    (the two walk differently wherever the robot reaches a gap's vertex)."""
    if claim == "street-check" or not isinstance(params, dict):
        return None
    a = params.get("arrival")
    if a not in ARRIVALS:
        raise _Fail(f"{where}.arrival", f"expected one of {', '.join(ARRIVALS)}, got {a!r}")
    return str(a)


def _label_seen(P: Poly, p: Pt, b: int) -> str | None:
    """The label of the gap at vertex ``b`` seen from ``p``: the side of the ray ``p -> b``
    on which ``b``'s boundary goes on (its pocket's side), ``None`` when undecided here."""
    for nb in (P.succ(b), P.pred(b)):
        try:
            o = orient(p, P.pts[b], P.pts[nb], "a gap's side")
        except (_Split, _Undecided):
            return None
        if o:
            return "L" if o > 0 else "R"
    return None


def _arrival_checks(P: Poly, pts: list[Pt], moves: list[Any], arrival: str,
                    resumed: list[bool | None], where: str) -> None:
    """The strategy's behaviour at a reached vertex, re-derived from the stated stop facts.

    At a stop where a funnel stage (``resumed[i]`` not ``None``) reached the vertex ``v`` it
    walked toward, the gaps split off ``v`` there are its pocket's.  With ``arrival="rules"``
    (the paper) a split of ``v`` into a gap of ``v``'s own label hands on ``v``'s role (rule 1)
    and the stage goes on: when every split there is of that kind and nothing else happens at
    the stop, a next stage move must resume the stage; a split into the other label (rule 2)
    or none (rule 3) ends the funnel: the next move does not resume.  With ``"restart"`` a new
    funnel starts: the next move never resumes.  Labels are the checker's own (the side of the
    sight line on which the boundary goes on); an undecided label leaves the stop unchecked."""
    for i, m in enumerate(moves[:-1]):
        if resumed[i] is None or not isinstance(m, dict) or m.get("reason") != "reached":
            continue
        v = m.get("toward")
        nxt = resumed[i + 1]
        if not isinstance(v, int) or nxt is None:
            continue
        w = f"{where}.moves[{i + 1}]"
        if arrival == "restart":
            if nxt:
                raise _Fail(w, "arrival=restart starts a new funnel at the reached vertex "
                               f"{v}, but this move resumes the stage")
            continue
        evs = [e for e in m.get("events", []) if isinstance(e, dict) and e.get("at") == "stop"]
        kids = [e["vertices"][1] for e in evs if e.get("kind") == "split"
                and isinstance(e.get("vertices"), list) and len(e["vertices"]) == 2
                and e["vertices"][0] == v]
        others = [e for e in evs if e.get("kind") not in ("split", "reached")
                  or (e.get("kind") == "split" and e.get("vertices", [None])[0] != v)]
        own = _label_seen(P, pts[i], v)
        labels = [_label_seen(P, pts[i + 1], b) for b in kids if isinstance(b, int)]
        if own is None or None in labels or len(labels) != len(kids):
            continue
        rule1 = bool(kids) and all(lb == own for lb in labels)
        if rule1 and not others and not nxt:
            raise _Fail(w, f"arrival=rules: at the reached vertex {v} every gap split off it "
                           f"has its label {own} (rule 1), so the stage goes on, but this "
                           "move starts a new one")
        if not rule1 and nxt:
            raise _Fail(w, f"arrival=rules: at the reached vertex {v} the funnel ends (rule "
                           f"{'2' if kids else '3'}), but this move resumes the stage")


def _walk_verdict(claim: str, P: Poly, s: int, t: int, walk: Any, where: str,
                  verdict: Any, p: Params | None = None) -> str:
    if p is None:  # pragma: no cover - check() always passes the parsed parameters
        raise _Fail(where, "no walk parameters")
    stages, left, _ = _walk_stages(P, walk, p, where)

    def step_length(i: int, node: Any, seg_len: list[Any], w: str) -> Any:
        if stages[i - 1] is None:
            raise _Fail(w, "a metric step outside a funnel stage (its move has no stage)")
        return left(i - 1, seg_len)

    W = _build_path(P, s, t, walk, where, step_length)
    check_events(P, t, W, walk["moves"], where)
    for mi, st in enumerate(stages):
        if st is not None and walk["path"][mi + 1].get("at") != "step":
            # a stop at a vertex or an event may coincide with the stage's end, not pass it
            if sign(left(mi, W.seg_len) - W.seg_len[mi],
                    f"the stage left at {where}.path[{mi + 1}]") < 0:
                raise _Fail(f"{where}.path[{mi + 1}]", "the move walks past the end of its "
                                                       "funnel stage")
    resumed = [m["stage"].get("resume") if isinstance(m, dict) and isinstance(
        m.get("stage"), dict) and isinstance(m["stage"].get("resume"), bool) else None
        for m in walk["moves"]]
    if p.arrival is not None:
        _arrival_checks(P, W.pts, walk["moves"], p.arrival, resumed, where)
    if p.reading == "oracle":
        start = _get(walk, "start", where, dict)
        tr = start.get("truth")
        if isinstance(tr, dict) and tr.get("target_visible") is False:
            g = _pair(_get(start, "g", f"{where}.start"), P.n, f"{where}.start.g")
            ext = _pair(_get(tr, "extremes", f"{where}.start.truth"), P.n,
                        f"{where}.start.truth.extremes")
            if g != ext:
                raise _Fail(f"{where}.start.g", f"the oracle reading names Klein's extremes "
                                                f"{list(ext)} at s, the certificate {list(g)}")
    stated_reached = _get(walk, "reached", where, bool)
    if stated_reached and not W.reached:
        raise _Fail(f"{where}.reached", "stated true, but the path does not end at t")
    if W.reached and not stated_reached:
        # the pipeline withheld judgement (e.g. a change no critical line explains): the walk
        # is then treated as not reached, and its claims re-derive as undecided
        W.reached = False
    L = _sum(W.seg_len)
    _within(L, _get(walk, "length", where), f"{where}.length", "path length")
    figures = verdict.get("figures", {}) if isinstance(verdict, dict) else {}
    if not isinstance(figures, dict):
        raise _Fail(f"{where}.verdict.figures", "expected an object")
    bound = {"det-ratio-9": "9", "rand-ratio-5.33-draw": RANDOMIZED_BOUND_TEXT}.get(claim)
    if "bound" in figures and figures["bound"] != bound:
        raise _Fail(f"{where}.verdict.figures.bound",
                    f"the bound of {claim} is {bound!r}, not {figures['bound']!r}")
    if claim in ("terminates",):
        return "holds" if W.reached else "undecided"
    if claim in ("det-ratio-9", "rand-ratio-5.33-draw"):
        if not W.reached:
            return "undecided"
        S = check_shortest(P, s, t, _get(walk, "shortest", where), f"{where}.shortest")
        _within(S, _get(walk["shortest"], "length", f"{where}.shortest"),
                f"{where}.shortest.length", "shortest path length")
        ratio = div(L, S)
        _within(ratio, _get(walk, "ratio", where), f"{where}.ratio", "ratio")
        for key, val in (("ratio", ratio), ("path_length", L), ("shortest_length", S)):
            if key in figures:
                _decimal_close(val, figures[key], f"{where}.verdict.figures.{key}", key)
        if claim == "det-ratio-9":
            return "holds" if sign(L - 9 * S, "ratio - 9") <= 0 else "refuted"
        return "holds" if compare_randomized_bound(ratio, "the ratio") < 0 else "refuted"
    return _behaviour_verdict(claim, P, t, walk, W, where)


def _behaviour_verdict(claim: str, P: Poly, t: int, walk: Any, W: _Walk, where: str) -> str:
    """Strategy-behaviour claims, re-derived from the stated stop facts; the facts that the
    checker can recompute (t's visibility at a stop, the named gaps being visible reflex
    vertices) are recomputed, the rest is consistency-checked (see docs/certificates.md)."""
    n = P.n
    moves = _get(walk, "moves", where, list)
    start = _get(walk, "start", where, dict)
    facts: list[tuple[Any, Any]] = []
    for i, m in enumerate([start, *moves]):
        w = f"{where}.start" if i == 0 else f"{where}.moves[{i - 1}]"
        after = _pair(_get(m, "g", w), n, f"{w}.g")
        truth = _get(m, "truth", w)
        if truth is None:
            facts.append((after, None))
            continue
        tv = _get(truth, "target_visible", f"{w}.truth", bool)
        hv = truth.get("hiding")
        hv = None if hv is None else _index(hv, n, f"{w}.truth.hiding")
        ext = _pair(_get(truth, "extremes", f"{w}.truth"), n, f"{w}.truth.extremes")
        npr = truth.get("non_primitive")
        npr = None if npr is None else _pair(npr, n, f"{w}.truth.non_primitive")
        if tv and hv is not None:
            raise _Fail(f"{w}.truth", "t is visible but a gap is said to hide it")
        if not tv and hv is None:
            raise _Fail(f"{w}.truth", "t is hidden but no gap is said to hide it")
        for v in (hv, *ext, *(npr or ())):
            if v is not None and not P.reflex(v):
                raise _Fail(f"{w}.truth", f"vertex {v} is not reflex: it cannot be a gap")
        at_stop = truth.get("at_stop", False)
        if at_stop is True:
            pt = W.pts[i]
            T = P.pts[t]
            visible = True
            try:
                segment_inside(P, pt, T, f"{w}.truth (sight line to t)")
            except _Fail:
                visible = False
            if visible != tv:
                raise _Fail(f"{w}.truth.target_visible",
                            f"stated {tv}, recomputed {visible} from the stop point")
            if hv is not None and not (pt.rational and pt.q() == P.v[hv]):
                segment_inside(P, pt, P.pts[hv], f"{w}.truth (sight line to the hiding gap)")
        facts.append((after, (tv, hv, ext, npr)))
    if claim == "target-behind":
        checked = 0
        for after, tr in facts[1:]:
            if tr is None or tr[0]:
                continue
            checked += 1
            if tr[1] not in after:
                return "refuted"
        return "holds" if (W.reached or checked) else "undecided"
    if claim == "update-rules":
        s_after, s_tr = facts[0]
        if s_tr is None or s_after != s_tr[2]:
            return "undecided"
        unknown = False
        for after, tr in facts[1:]:
            if tr is None or tr[0]:
                continue
            if tr[3] is None:  # the non-primitive extremes were not known at that stop
                unknown = True
                continue
            if after != tr[3]:
                return "refuted"
        return "undecided" if unknown else "holds"
    # identify-<reading>: at s the reading names v_l, v_r
    s_after, s_tr = facts[0]
    if s_tr is None:
        raise _Fail(f"{where}.start.truth", "the truth at s is needed")
    if s_tr[0]:
        return "holds"
    return "holds" if s_after == s_tr[2] else "refuted"


# -- the certified expectation (rand-ratio-5.33) --------------------------------------------

#: Funnel stages the checker accepts (``a_i`` grows like ``2^i``: far beyond any walk).
MAX_STAGE = 512
#: Halvings of a piece's box when a sign of its walk stays undecided over a sub-box.
MAX_BOX_SPLITS = 12
#: Evaluations of the ratio over sub-boxes that the verdict's refinement may spend.
REFINE_BUDGET = 4000
#: Bits of the checker's enclosures of box probabilities and of ``ln 2``.
PROB_BITS = 80
#: Precision (bits) of the ratio's interval over a sub-box.
RATIO_PRECISION = 96


def stage_length(i: int) -> Fraction:
    """The paper's stage length ``a_i`` in units of ``u``: ``a_1 = 1``, ``a_2 = 3``,
    ``a_i = 2 a_{i-1}`` (Tabatabaei and Ghodsi, section 3).

    >>> [int(stage_length(i)) for i in range(1, 6)]
    [1, 3, 6, 12, 24]
    """
    return Fraction(1) if i == 1 else Fraction(3 << (i - 2))


def ln_enclosure(x: Fraction, bits: int) -> tuple[Fraction, Fraction]:
    """``ln x`` for a rational ``x >= 1``, in an interval of width at most ``2^-bits``:
    ``ln x = 2 sum_{i >= 0} z^(2i+1)/(2i+1)`` with ``z = (x-1)/(x+1)`` in ``[0, 1)``, the tail
    after ``N`` terms at most ``2 z^(2N+1) / ((2N+1)(1 - z^2))`` (a geometric bound).

    >>> lo, hi = ln_enclosure(Fraction(2), 40)
    >>> float(lo) <= 0.6931471805599453 <= float(hi)
    True
    """
    if x < 1:
        raise ValueError("ln_enclosure needs x >= 1")
    z = (x - 1) / (x + 1)
    z2 = z * z
    eps = Fraction(1, 1 << (bits + 2))
    s, term, i = Fraction(0), z, 0
    while True:
        s += term / (2 * i + 1)
        term *= z2
        i += 1
        tail = 2 * term / ((2 * i + 1) * (1 - z2))
        if tail <= eps:
            break
    g = bits + 8
    return _down(2 * s, g), _up(2 * s + tail, g)


def box_probability(coins: tuple[int, ...], box: list[tuple[Fraction, Fraction]],
                    bits: int = PROB_BITS) -> tuple[Fraction, Fraction]:
    """``P(box) = 2^-j prod_k log2(hi_k / lo_k)``: the coins are fair, and ``m = 2^eps`` with
    ``eps ~ U[0, 1)`` has ``P(a <= m <= b) = log2(b/a)``; an interval of its own."""
    l0, l1 = ln2_enclosure(bits)
    lo = hi = Fraction(1, 1 << len(coins))
    for a, b in box:
        r0, r1 = ln_enclosure(b / a, bits)
        lo, hi = lo * r0 / l1, hi * r1 / l0
    return lo, hi


def _parse_box(raw: Any, where: str) -> tuple[tuple[int, ...], list[tuple[Fraction, Fraction]]]:
    coins = _get(raw, "coins", where, list)
    ms = _get(raw, "m", where, list)
    if len(coins) != len(ms):
        raise _Fail(where, f"{len(coins)} coins for {len(ms)} step-factor intervals")
    out: list[tuple[Fraction, Fraction]] = []
    for k, c in enumerate(coins):
        if c not in (0, 1) or isinstance(c, bool):
            raise _Fail(f"{where}.coins[{k}]", "a coin is 0 or 1")
    for k, iv in enumerate(ms):
        if not isinstance(iv, list) or len(iv) != 2:
            raise _Fail(f"{where}.m[{k}]", "expected [lo, hi]")
        a = parse_rational(iv[0], f"{where}.m[{k}][0]")
        b = parse_rational(iv[1], f"{where}.m[{k}][1]")
        if not 1 <= a < b <= 2:
            raise _Fail(f"{where}.m[{k}]", "a step-factor interval is [lo, hi] with "
                                           "1 <= lo < hi <= 2")
        out.append((a, b))
    return tuple(coins), out


def _check_tiling(boxes: list[tuple[tuple[int, ...], list[tuple[Fraction, Fraction]]]],
                  where: str) -> None:
    """The boxes tile the probability space: coins ``x`` step factors ``[1, 2)`` per funnel,
    nested (a box of depth ``j`` is the cylinder of the draws whose first ``j`` coins and
    factors it fixes).  Proved as: pairwise disjoint interiors, and uniform measure (coin 1/2,
    ``m`` uniform on ``[1, 2]``) summing to exactly 1 — so the union misses a null set of the
    uniform measure, hence of the true law (its density ``1/(m ln 2)`` is bounded)."""
    total = Fraction(0)
    for coins, box in boxes:
        mu = Fraction(1, 1 << len(coins))
        for a, b in box:
            mu *= b - a
        total += mu
    if total != 1:
        raise _Fail(where, f"the boxes do not tile the probability space: their uniform "
                           f"measure sums to {total}, not 1")
    order = sorted((k for k in range(len(boxes)) if boxes[k][0]),
                   key=lambda k: (boxes[k][0][0], boxes[k][1][0][0]))
    for x, i in enumerate(order):
        ci, bi = boxes[i]
        for j in order[x + 1:]:
            cj, bj = boxes[j]
            if cj[0] != ci[0] or bj[0][0] >= bi[0][1]:
                break
            if all(ci[k] == cj[k] and max(bi[k][0], bj[k][0]) < min(bi[k][1], bj[k][1])
                   for k in range(min(len(ci), len(cj)))):
                raise _Fail(where, f"the boxes do not tile the probability space: boxes {i} "
                                   f"and {j} overlap")


def _piece_stages(moves: list[Any], coins: tuple[int, ...], where: str
                  ) -> list[tuple[int, int, int] | None]:
    """Per move: ``(funnel k, stage i, first segment of the stage)``, or ``None`` outside a
    funnel stage.  Checked against the strategy's rules (consistency of the stated facts):
    funnels start in order, each at stage 1; stage ``i + 1`` directly follows stage ``i``; a
    resumed stage continues the previous move's stage; odd stages head for the side the
    funnel's coin names (``X = 1``: ``g_r``), even stages for the other; the walk starts as
    many funnels as the box draws."""
    def first(k: int, w: str) -> tuple[str, str]:
        if not 0 <= k < len(coins):
            raise _Fail(f"{w}.stage.funnel", f"funnel {k}, but the box draws {len(coins)} "
                                             "funnel(s)")
        return ("right" if coins[k] == 1 else "left"), f"coin X = {coins[k]}"

    out, funnels = _stages(moves, first, where)
    if funnels != len(coins):
        raise _Fail(f"{where}.moves", f"the walk starts {funnels} funnel(s), the box draws "
                                      f"{len(coins)}")
    return out


def _stages(moves: list[Any], first: Any, where: str
            ) -> tuple[list[tuple[int, int, int] | None], int]:
    """The stage records of ``moves`` checked against the strategy's rules (see
    :func:`_piece_stages`); ``first(k, where)`` is the side of funnel ``k``'s odd stages and
    what names it.  Returns the per-move stages and the number of funnels started."""
    out: list[tuple[int, int, int] | None] = []
    funnels = 0
    prev: tuple[int, int, int] | None = None
    for mi, m in enumerate(moves):
        w = f"{where}.moves[{mi}]"
        st = m.get("stage") if isinstance(m, dict) else None
        if st is None:
            out.append(None)
            prev = None
            continue
        k = _get(st, "funnel", f"{w}.stage", int)
        i = _get(st, "index", f"{w}.stage", int)
        side = _get(st, "side", f"{w}.stage", str)
        resume = _get(st, "resume", f"{w}.stage", bool)
        if k < 0:
            raise _Fail(f"{w}.stage.funnel", f"funnels are numbered from 0, got {k}")
        if not 1 <= i <= MAX_STAGE:
            raise _Fail(f"{w}.stage.index", f"stages are 1..{MAX_STAGE}, got {i}")
        if resume:
            if prev is None or prev[:2] != (k, i):
                raise _Fail(f"{w}.stage", "a resumed stage must continue the previous move's "
                                          "stage")
            start = prev[2]
        elif i == 1:
            if k != funnels:
                raise _Fail(f"{w}.stage.funnel", f"funnel {k} starts after {funnels} "
                                                 "funnel(s): funnels start in order")
            funnels += 1
            start = mi
        else:
            if prev is None or prev[:2] != (k, i - 1):
                raise _Fail(f"{w}.stage.index", f"stage {i} of funnel {k} must directly "
                                                f"follow its stage {i - 1}")
            start = mi
        side0, why = first(k, w)
        want = side0 if i % 2 == 1 else ("left" if side0 == "right" else "right")
        if side != want:
            raise _Fail(f"{w}.stage.side", f"stage {i} of funnel {k} heads {side!r}, but {why} "
                                           f"puts its odd stages on the {side0} (this stage: "
                                           f"{want})")
        prev = (k, i, start)
        out.append(prev)
    return out, funnels


class _BoxMode:
    """Signs of box-dependent expressions stop at :data:`BOX_PRECISION` bits (then
    :class:`_Split`)."""

    def __enter__(self) -> None:
        self.saved = _box_cap[0]
        _box_cap[0] = BOX_PRECISION

    def __exit__(self, *exc: Any) -> None:
        _box_cap[0] = self.saved


def _piece_over(P: Poly, s: int, t: int, walk: Any, stages: list[Any],
                box: list[tuple[Fraction, Fraction]], unit: Fraction, S: Any,
                where: str) -> tuple[_Walk, Any]:
    """The piece's walk rebuilt over ``box``: every path vertex an interval enclosure for all
    step factors of the box, every fact of the constructions (step shorter than the distance
    to its vertex, crossing strictly inside the motion and on its critical segment, segment
    inside the polygon, event on its line and the line critical) decided for the whole box;
    each metric step is its stage's length ``a_i u m_k`` minus the stage's earlier segments,
    and a stage move that stops early (a vertex, an event) walked less than that.  Returns
    the walk and ``R = L/S`` as an expression in the box's variables."""
    vs = [var(k, a, b) for k, (a, b) in enumerate(box)]
    moves = _get(walk, "moves", where, list)
    if len(stages) != len(moves):  # pragma: no cover - parsed from the same list
        raise _Fail(f"{where}.moves", "stage records do not match the moves")

    def left(mi: int, seg_len: list[Any]) -> Any:
        st = stages[mi]
        assert st is not None
        k, i, start = st
        return sub(mul(stage_length(i) * unit, vs[k]), _sum(seg_len[start:mi]))

    def step_length(i: int, node: Any, seg_len: list[Any], w: str) -> Any:
        if i - 1 >= len(stages) or stages[i - 1] is None:
            raise _Fail(w, "a metric step outside a funnel stage (its move has no stage)")
        return left(i - 1, seg_len)

    W = _build_path(P, s, t, walk, where, step_length, approx=False)
    check_events(P, t, W, moves, where)
    for mi, st in enumerate(stages):
        node = walk["path"][mi + 1]
        if st is not None and node.get("at") != "step":
            if sign(left(mi, W.seg_len) - W.seg_len[mi],
                    f"the stage left at {where}.path[{mi + 1}]") <= 0:
                raise _Fail(f"{where}.path[{mi + 1}]", "the move walks past the end of its "
                                                       "funnel stage")
    if not W.reached:
        raise _Fail(f"{where}.path", "the piece's walk does not end at t")
    return W, div(_sum(W.seg_len), S)


def _piece_leaves(P: Poly, s: int, t: int, walk: Any, stages: list[Any],
                  box: list[tuple[Fraction, Fraction]], unit: Fraction, S: Any, where: str,
                  depth: int = 0) -> list[tuple[list[tuple[Fraction, Fraction]], _Walk, Any]]:
    """:func:`_piece_over` on ``box``, halving it (widest factor first) where a sign stays
    undecided over it; the facts then hold on every half, hence on the box."""
    try:
        W, R = _piece_over(P, s, t, walk, stages, box, unit, S, where)
        return [(box, W, R)]
    except _Split as exc:
        if depth >= MAX_BOX_SPLITS:
            raise _Fail(where, f"{exc}: undecided over sub-boxes {MAX_BOX_SPLITS} halvings "
                               "deep") from None
        lo_half, hi_half = _halves(box)
        return (_piece_leaves(P, s, t, walk, stages, lo_half, unit, S, where, depth + 1)
                + _piece_leaves(P, s, t, walk, stages, hi_half, unit, S, where, depth + 1))


def _halves(box: list[tuple[Fraction, Fraction]]
            ) -> tuple[list[tuple[Fraction, Fraction]], list[tuple[Fraction, Fraction]]]:
    k = max(range(len(box)), key=lambda j: (box[j][1] - box[j][0], -j))
    a, b = box[k]
    mid = (a + b) / 2
    return box[:k] + [(a, mid)] + box[k + 1:], box[:k] + [(mid, b)] + box[k + 1:]


def _env(box: list[tuple[Fraction, Fraction]]) -> dict[int, tuple[Fraction, Fraction]]:
    return dict(enumerate(box))


def _range_over(x: Any, box: list[tuple[Fraction, Fraction]], what: str
                ) -> tuple[Fraction, Fraction]:
    p = RATIO_PRECISION
    while p <= MAX_PRECISION:
        try:
            return interval_over(x, _env(box), p)
        except _NeedMore:
            p *= 2
    raise _Undecided(f"no interval of {what} over the box")


def _close_at(x: Any, centre: list[tuple[Fraction, Fraction]], text: Any, where: str,
              what: str) -> None:
    """A stated decimal (``approx``) within :data:`DECIMAL_TOLERANCE` of ``x`` at the box
    centre (an interval of width ``< 2^-44`` there)."""
    d = parse_rational(text, where)
    p = 64
    while p <= MAX_PRECISION:
        try:
            lo, hi = interval_over(x, _env(centre), p)
        except _NeedMore:
            p *= 2
            continue
        if hi - lo <= Fraction(1, 1 << 44):
            if not (d - DECIMAL_TOLERANCE <= lo and hi <= d + DECIMAL_TOLERANCE):
                raise _Fail(where, f"the stated {what} {text} disagrees with the construction "
                                   "at the box centre")
            return
        p *= 2
    raise _Undecided(f"no enclosure of the {what} at {where}")


def _meets(lo: Fraction, hi: Fraction | None, lo2: Fraction, hi2: Fraction | None) -> bool:
    return (hi is None or lo2 <= hi) and (hi2 is None or lo <= hi2)


def _show(x: Fraction | None) -> str:
    return "inf" if x is None else f"{float(x):.12g}"


def _expectation_verdict(P: Poly, s: int, t: int, entry: Any, where: str,
                         verdict: Any, out: list[Any] | None = None) -> str:
    """Claim ``rand-ratio-5.33`` from its certified expectation (docs/certificates.md,
    "The certified expectation"): the tiling, each box's probability, each piece's walk
    rebuilt over its box, the checker's own enclosure ``[lo', hi']`` of ``E[R]`` (refined over
    sub-boxes until it decides, within :data:`REFINE_BUDGET`) and the verdict against its own
    enclosure of ``1 + 3/ln 2``."""
    ex = _get(entry, "expectation", where, dict)
    w0 = f"{where}.expectation"
    arrival = check_arrival_param(EXPECTATION_CLAIM, _get(entry, "params", where, dict),
                                  f"{where}.params") or "rules"
    unit = parse_rational(_get(ex, "unit", w0), f"{w0}.unit")
    if unit <= 0:
        raise _Fail(f"{w0}.unit", "the step unit must be positive")
    pu = _get(entry, "params", where, dict).get("unit")
    if pu is not None and (parse_rational(str(pu), f"{where}.params.unit") != unit):
        raise _Fail(f"{w0}.unit", f"differs from params.unit {pu!r}")
    raw = _get(ex, "pieces", w0, list)
    if not raw:
        raise _Fail(f"{w0}.pieces", "no pieces")
    # 1. the tiling and the stated sums (exact)
    boxes = [_parse_box(p, f"{w0}.pieces[{k}]") for k, p in enumerate(raw)]
    _check_tiling(boxes, f"{w0}.pieces")
    stated: list[tuple[Fraction, Fraction | None]] = []
    for k, p in enumerate(raw):
        w = f"{w0}.pieces[{k}]"
        lo = parse_rational(_get(p, "lo", w), f"{w}.lo")
        hi_raw = _get(p, "hi", w)
        hi = None if hi_raw is None else parse_rational(hi_raw, f"{w}.hi")
        if lo < 0 or (hi is not None and hi < lo):
            raise _Fail(w, "the stated contribution [lo, hi] is not an interval of [0, inf)")
        stated.append((lo, hi))
    enc = _get(ex, "enclosure", w0, list)
    if len(enc) != 2:
        raise _Fail(f"{w0}.enclosure", "expected [lo, hi]")
    e_lo = parse_rational(enc[0], f"{w0}.enclosure[0]")
    e_hi = None if enc[1] is None else parse_rational(enc[1], f"{w0}.enclosure[1]")
    sum_lo = sum((a for a, _ in stated), Fraction(0))
    sum_hi = None if any(b is None for _, b in stated) else sum(
        (b for _, b in stated if b is not None), Fraction(0))
    if e_lo != sum_lo or e_hi != sum_hi:
        raise _Fail(f"{w0}.enclosure", "is not the sum of the pieces' stated contributions")
    # 2. probabilities (the checker's own logarithms)
    probs = []
    for k, (coins, box) in enumerate(boxes):
        w = f"{w0}.pieces[{k}]"
        pr = box_probability(coins, box)
        st = _get(raw[k], "probability", w, list)
        if len(st) != 2:
            raise _Fail(f"{w}.probability", "expected [lo, hi]")
        s0 = parse_rational(st[0], f"{w}.probability[0]")
        s1 = parse_rational(st[1], f"{w}.probability[1]")
        if not (s0 <= pr[1] and pr[0] <= s1):
            raise _Fail(f"{w}.probability", f"the stated probability [{_show(s0)}, "
                                            f"{_show(s1)}] disagrees with the checker's "
                                            f"[{_show(pr[0])}, {_show(pr[1])}]")
        probs.append(pr)
    # the shortest path, once for every piece
    S = check_shortest(P, s, t, _get(ex, "shortest", w0), f"{w0}.shortest")
    _within(S, _get(ex["shortest"], "length", f"{w0}.shortest"), f"{w0}.shortest.length",
            "shortest path length")
    # 3. every piece's walk over its box; the ratio's range over its (sub-)boxes
    #: leaves: (piece, sub-box, R, [P lo, P hi], [R lo, R hi])
    leaves: list[tuple[int, list[tuple[Fraction, Fraction]], Any, tuple[Fraction, Fraction],
                       tuple[Fraction, Fraction]]] = []
    open_mass: dict[int, Fraction] = {}
    for k, p in enumerate(raw):
        w = f"{w0}.pieces[{k}]"
        coins, box = boxes[k]
        kind = _get(p, "kind", w, str)
        if kind not in ("exact", "taylor", "forked", "undecided"):
            raise _Fail(f"{w}.kind", f"unknown kind {kind!r}")
        if (kind == "exact" and coins) or (kind in ("taylor", "forked") and not coins):
            raise _Fail(f"{w}.kind", "an exact piece is the one box of a walk with no funnel, "
                                     "a taylor or forked piece draws a funnel")
        walk = p.get("walk")
        if kind in ("forked", "undecided"):
            if walk is not None:
                raise _Fail(f"{w}.walk", f"a {kind} piece has no single walk")
            # R >= 1 on any box: the robot's path runs from s to t, at least the shortest path
            open_mass[k] = probs[k][0]
            continue
        if not isinstance(walk, dict):
            raise _Fail(f"{w}.walk", f"a {kind} piece needs its walk")
        wk = f"{w}.walk"
        moves = _get(walk, "moves", wk, list)
        stages = _piece_stages(moves, coins, wk)
        with _BoxMode():
            try:
                got = _piece_leaves(P, s, t, walk, stages, box, unit, S, wk)
            except ZeroDivisionError:
                raise _Fail(wk, "division by zero") from None
            resumed = [None if st is None else bool(m["stage"]["resume"])
                       for st, m in zip(stages, moves, strict=True)]
            _arrival_checks(P, got[0][1].pts, moves, arrival, resumed, wk)
        centre = [((a + b) / 2, (a + b) / 2) for a, b in box]
        home = next(lf for lf in got
                    if all(a <= c[0] <= b for (a, b), c in zip(lf[0], centre, strict=True)))
        for i, node in enumerate(walk["path"]):
            if isinstance(node, dict) and "approx" in node:
                ap = node["approx"]
                if not isinstance(ap, list) or len(ap) != 2:
                    raise _Fail(f"{wk}.path[{i}].approx", "expected [x, y]")
                pt = home[1].pts[i]
                for c, val in enumerate((pt.x, pt.y)):
                    _close_at(val, centre, ap[c], f"{wk}.path[{i}].approx[{c}]", "coordinate")
        for sub_box, _W, R in got:
            pr = probs[k] if len(got) == 1 else box_probability(coins, sub_box)
            leaves.append((k, sub_box, R, pr, _range_over(R, sub_box, "the ratio")))
        ratio = p.get("ratio")
        if ratio is not None:
            r_lo = min(lf[4][0] for lf in leaves if lf[0] == k)
            r_hi = max(lf[4][1] for lf in leaves if lf[0] == k)
            if not (isinstance(ratio, list) and len(ratio) == 2):
                raise _Fail(f"{w}.ratio", "expected [lo, hi]")
            a = parse_rational(ratio[0], f"{w}.ratio[0]")
            b = parse_rational(ratio[1], f"{w}.ratio[1]")
            if not (a <= r_hi and r_lo <= b):
                raise _Fail(f"{w}.ratio", f"the stated ratio range [{_show(a)}, {_show(b)}] "
                                          f"misses the checker's [{_show(r_lo)}, "
                                          f"{_show(r_hi)}]")
    # 4. the enclosure of E[R], refined where it is widest until the verdict is decided
    l0, l1 = ln2_enclosure(PROB_BITS)
    c_lo, c_hi = 1 + 3 / l1, 1 + 3 / l0

    def contrib(leaf: Any) -> tuple[Fraction, Fraction]:
        (p0, p1), (r0, r1) = leaf[3], leaf[4]
        return p0 * max(r0, Fraction(1)), p1 * r1

    parts = [contrib(lf) for lf in leaves]
    budget = REFINE_BUDGET

    def ends() -> tuple[Fraction, Fraction | None]:
        lo = sum((a for a, _ in parts), Fraction(0)) + sum(open_mass.values(), Fraction(0))
        hi = None if open_mass else sum((b for _, b in parts), Fraction(0))
        return lo, hi

    lo_, hi_ = ends()
    while not (lo_ > c_hi or (hi_ is not None and hi_ < c_lo)) and budget > 0:
        cands = [i for i, lf in enumerate(leaves) if lf[1] and parts[i][1] > parts[i][0]]
        if not cands:
            break
        i = max(cands, key=lambda j: parts[j][1] - parts[j][0])
        k, box, R, _pr, _rr = leaves[i]
        coins = boxes[k][0]
        halves = _halves(box)
        new = [(k, h, R, box_probability(coins, h), _range_over(R, h, "the ratio"))
               for h in halves]
        budget -= 2
        leaves[i] = new[0]
        parts[i] = contrib(new[0])
        leaves.append(new[1])
        parts.append(contrib(new[1]))
        lo_, hi_ = ends()
    # 5. consistency: each stated contribution, and the stated enclosure, meet the checker's
    for k in range(len(raw)):
        if k in open_mass:
            mine: tuple[Fraction, Fraction | None] = (open_mass[k], None)
        else:
            mine = (sum((parts[i][0] for i, lf in enumerate(leaves) if lf[0] == k), Fraction(0)),
                    sum((parts[i][1] for i, lf in enumerate(leaves) if lf[0] == k), Fraction(0)))
        if not _meets(*stated[k], *mine):
            raise _Fail(f"{w0}.pieces[{k}].lo", f"the stated contribution [{_show(stated[k][0])}, "
                                               f"{_show(stated[k][1])}] does not meet the "
                                               f"checker's [{_show(mine[0])}, "
                                               f"{_show(mine[1])}]")
    if not _meets(e_lo, e_hi, lo_, hi_):
        raise _Fail(f"{w0}.enclosure", f"the stated enclosure [{_show(e_lo)}, {_show(e_hi)}] "
                                       f"does not meet the checker's [{_show(lo_)}, "
                                       f"{_show(hi_)}]")
    figures = verdict.get("figures", {}) if isinstance(verdict, dict) else {}
    if not isinstance(figures, dict):
        raise _Fail(f"{where}.verdict.figures", "expected an object")
    if "bound" in figures and figures["bound"] != RANDOMIZED_BOUND_TEXT:
        raise _Fail(f"{where}.verdict.figures.bound",
                    f"the bound of rand-ratio-5.33 is {RANDOMIZED_BOUND_TEXT!r}")
    if "pieces" in figures and figures["pieces"] != str(len(raw)):
        raise _Fail(f"{where}.verdict.figures.pieces", f"the certificate has {len(raw)} pieces")
    for key, end, down in (("enclosure_lo", e_lo, True), ("enclosure_hi", e_hi, False)):
        if key not in figures:
            continue
        if end is None:
            if figures[key] != "inf":
                raise _Fail(f"{where}.verdict.figures.{key}", "the enclosure has no upper end")
            continue
        d = parse_rational(figures[key], f"{where}.verdict.figures.{key}")
        if (d > end if down else d < end) or abs(d - end) > DECIMAL_TOLERANCE:
            raise _Fail(f"{where}.verdict.figures.{key}", f"the stated {key} {figures[key]} "
                                                          "is not the enclosure's end rounded "
                                                          "outward")
    if out is not None:
        out.append((lo_, hi_, len(leaves)))
    if lo_ > c_hi:
        return "refuted"
    if hi_ is not None and hi_ < c_lo:
        return "holds"
    status = verdict.get("status") if isinstance(verdict, dict) else None
    if status in ("holds", "refuted"):
        raise _Fail(f"{where}.verdict.status",
                    f"stated {status}, but the checker's enclosure [{_show(lo_)}, "
                    f"{_show(hi_)}] of E[R] does not decide it against 1 + 3/ln 2 (cannot "
                    "confirm)")
    return "undecided"


REDERIVED = "re-derived"
CONSISTENCY = "consistency only"
UNUSED = "not used"


def param_report(claim: str, p: Params, data: Any, expect: bool) -> dict[str, str]:
    """What the checked verdict of ``claim`` rests on: per walk parameter (and ``s``, ``t``,
    the verdict and the strategy's decisions) whether the checker re-derived it, checked only
    its consistency with the certificate's stated facts, or the verdict does not depend on it
    (docs/certificates.md, "Walk parameters").  Every key of :data:`PARAM_FIELDS` is present."""
    r: dict[str, str] = {}
    fixed = {"det-ratio-9": "strategy", "rand-ratio-5.33-draw": "strategy",
             "rand-ratio-5.33": "strategy", "update-rules": "reading"}.get(claim)
    if claim.startswith("identify-"):
        fixed = "reading"
    sensor = ("the checker has no gap sensor: the robot's g_l, g_r under this reading are "
              "taken from the certificate")
    if expect:
        r["verdict"] = f"{REDERIVED}: E[R] enclosed over the checked boxes of every draw"
        r["strategy"] = f"{REDERIVED}: the claim is about the randomized strategy"
        r["unit"] = (f"{REDERIVED}: every metric step of every box's walk is a_i u m_k, "
                     "derived by the checker")
        for k in ("eps", "first", "seed"):
            r[k] = f"{UNUSED}: E[R] is over all draws (coins and step factors: the boxes)"
        r["max_moves"] = f"{UNUSED}: every box's walk is checked to reach t, in any number of moves"
    else:
        r["verdict"] = f"{REDERIVED}: from the rebuilt walk and the stated stop facts"
        staged = any(isinstance(m, dict) and m.get("stage") is not None
                     for m in data.get("moves", []))
        how = "every metric step is a_i u m_k, derived by the checker"
        none = f"{UNUSED}: the walk has no funnel stage"
        if p.strategy == "deterministic":
            r["strategy"] = f"{REDERIVED}: step factor m_k = 1 in every funnel"
            r["eps"] = f"{UNUSED}: the deterministic strategy does not draw"
            r["seed"] = r["eps"]
            r["first"] = (f"{REDERIVED}: odd stages head for the {p.first}" if staged
                          else none)
        elif p.eps is not None:
            r["strategy"] = f"{REDERIVED}: step factor m_k = 2^eps in every funnel"
            r["eps"] = f"{REDERIVED}: m_k = 2^{p.eps}" if staged else none
            r["first"] = (f"{REDERIVED}: odd stages head for the {p.first}" if staged
                          else none)
            r["seed"] = f"{UNUSED}: eps is given"
        else:
            r["strategy"] = f"{REDERIVED}: every funnel draws (m_k, X_k) from the seed"
            r["seed"] = (f"{REDERIVED}: the checker replays the draws of "
                         f"random.Random({0 if p.seed is None else p.seed!r})" if staged
                         else none)
            r["eps"] = f"{UNUSED}: the seed draws the step factors"
            r["first"] = f"{UNUSED}: the seed's coin X_k names the side"
        r["unit"] = f"{REDERIVED}: {how}" if staged else none
        n = len(data.get("moves", []))
        r["max_moves"] = f"{REDERIVED}: the walk has {n} <= {p.max_moves} moves"
    if fixed == "strategy":
        r["strategy"] = f"{REDERIVED}: {claim} is about the {p.strategy} strategy"
    # the claim may fix the reading's name (checked), never what the reading answers
    r["reading"] = (f"{CONSISTENCY}: " + (f"{claim} is about the {p.reading} reading (checked); "
                                          if fixed == "reading" else "") + sensor
                    + (" (at s they are checked against the stated extremes)"
                       if p.reading == "oracle" and not expect else ""))
    r["arrival"] = (f"{REDERIVED}: at every stop where a funnel stage reaches its gap's vertex, "
                    "whether the next move resumes the stage follows from the checker's own "
                    "labels of the gaps there (rules 1-3; a stop whose labels it cannot decide is "
                    "left unchecked)" if p.arrival == "rules" else
                    f"{REDERIVED}: no move after a reached gap vertex resumes its stage "
                    "(the restart variant)" if p.arrival == "restart" else
                    f"{UNUSED}: the claim does not walk")
    r["s"] = f"{REDERIVED}: the path and the shortest path start at s"
    r["t"] = f"{REDERIVED}: a reached walk ends at t; the shortest path ends at t"
    r["decisions"] = (f"{CONSISTENCY}: when funnels start and end, which gaps the robot holds, "
                      "and that the listed events are all the events along the path, are taken "
                      "from the certificate (its stage records are checked against the "
                      "strategy's rules)")
    return r


def check(cert: Any) -> CheckResult:
    """Check a certificate (the parsed JSON object).  Never raises on bad input: a malformed
    field is the failing step."""
    verdicts: list[tuple[str, str]] = []
    expectations: dict[int, Any] = {}
    reports: list[dict[str, str]] = []
    try:
        if not isinstance(cert, dict):
            raise _Fail("$", "a certificate is a JSON object")
        if cert.get("format") != FORMAT:
            raise _Fail("format", f"expected {FORMAT!r}")
        if cert.get("version") != VERSION:
            raise _Fail("version", f"this checker reads version {VERSION}, got "
                                   f"{cert.get('version')!r}")
        inst = _get(cert, "instance", "$", dict)
        raw_v = _get(inst, "vertices", "instance", list)
        verts = [_point_q(p, f"instance.vertices[{i}]") for i, p in enumerate(raw_v)]
        check_simple(verts, "instance.vertices")
        P = Poly(verts)
        s = _index(_get(inst, "s", "instance"), P.n, "instance.s")
        t = _index(_get(inst, "t", "instance"), P.n, "instance.t")
        if s == t:
            raise _Fail("instance.t", "s and t must be distinct")
        entries = _get(cert, "claims", "$", list)
        if not entries:
            raise _Fail("claims", "no claim entries")
        for i, e in enumerate(entries):
            where = f"claims[{i}]"
            claim = _get(e, "claim", where, str)
            verdict = _get(e, "verdict", where, dict)
            status = _get(verdict, "status", f"{where}.verdict", str)
            if status not in ("holds", "refuted", "undecided"):
                raise _Fail(f"{where}.verdict.status", f"unknown status {status!r}")
            if _get(verdict, "claim", f"{where}.verdict") != claim:
                raise _Fail(f"{where}.verdict.claim", "differs from the entry's claim")
            if claim not in KNOWN_CLAIMS:
                raise _Fail(f"{where}.claim", f"unknown claim {claim!r}")
            expect = claim == EXPECTATION_CLAIM
            if claim not in WALK_CLAIMS and not expect and (status != "undecided"
                                                            or "walk" in e):
                raise _Fail(f"{where}.claim", f"claim {claim!r} cannot be re-derived by this "
                                              "checker (only an undecided verdict may name it)")
            if expect and "walk" in e:
                raise _Fail(f"{where}.walk", f"{claim} is certified by its expectation, not "
                                             "by one walk")
            prm = check_params(claim, _get(e, "params", where), f"{where}.params")
            prm.arrival = check_arrival_param(claim, e["params"], f"{where}.params")
            data = e.get("expectation") if expect else e.get("walk")
            if data is None:
                if status != "undecided":
                    need = "expectation" if expect else "walk"
                    raise _Fail(f"{where}.{need}", f"a {status} verdict needs its {need}")
                verdicts.append((claim, "undecided"))
                reports.append({"verdict": "not re-derived: an undecided verdict without "
                                           "data asserts nothing"})
                continue
            try:
                if expect:
                    found: list[Any] = []
                    got = _expectation_verdict(P, s, t, e, where, verdict, found)
                    expectations[i] = found[0]
                else:
                    got = _walk_verdict(claim, P, s, t, data, f"{where}.walk", verdict, prm)
            except _Undecided as exc:
                raise _Fail(where, str(exc)) from None
            if got != status and status != "undecided":
                raise _Fail(f"{where}.verdict.status",
                            f"stated {status}, re-derived {got}")
            if status == "undecided" and got != "undecided":
                raise _Fail(f"{where}.verdict.status",
                            f"stated undecided, but the certificate decides it: {got}")
            verdicts.append((claim, got))
            reports.append(param_report(claim, prm, data, expect))
    except _Fail as exc:
        return CheckResult(False, str(exc), verdicts, expectations, reports)
    except RecursionError:  # pragma: no cover - evaluation is iterative
        return CheckResult(False, "$: the certificate is too deeply nested", verdicts)
    except (TypeError, AttributeError, KeyError, IndexError, ValueError,
            ZeroDivisionError) as exc:
        # malformed data that no named step caught: still never accepted, never a crash
        return CheckResult(False, f"$: malformed certificate ({type(exc).__name__}: {exc})",
                           verdicts)
    return CheckResult(True, None, verdicts, expectations, reports)


def check_file(path: Any) -> CheckResult:
    """Read and check a certificate file.  Raises ``OSError`` or ``ValueError`` (bad JSON) when
    the file cannot be read; everything after parsing is a :class:`CheckResult`."""
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    return check(loads(text))


def loads(text: str) -> Any:
    """Parse certificate JSON text; a float literal is refused (certificates are exact), and so
    is an object that repeats a key (JSON readers disagree on which one wins, so the pipeline
    and this checker could read two different certificates from one file)."""
    def no_float(s: str) -> Any:
        raise ValueError(f"float literal {s} in a certificate (exact numbers are strings)")

    def no_repeat(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in items:
            if key in out:
                raise ValueError(f"the key {key!r} appears twice in one object of the "
                                 "certificate (give it once)")
            out[key] = value
        return out
    return json.loads(text, parse_float=no_float, parse_constant=no_float,
                      object_pairs_hook=no_repeat)
