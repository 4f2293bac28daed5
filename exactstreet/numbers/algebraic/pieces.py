"""Piece mode: the context of a subdivision, signs constant over a box, zero-count bounds,
substitution, Taylor series and mean-value balls of parameter-dependent values.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from ..rational import Q, rational_to_str
from .real import (
    ADD,
    LEAF,
    MUL,
    NEG,
    OPS,
    PARAM,
    PIECE_PRECISIONS,
    ROOT,
    SUB,
    ParamInfo,
    Real,
    SignDecision,
    as_number,
    coerce,
    decide_real,
    eval_ball,
    param_ball,
    parameters,
    postorder,
    root,
    to_arb,
)

__all__ = [
    "PieceContext",
    "Side",
    "SideUndecided",
    "sign_if_constant",
    "substitute",
    "taylor",
    "to_dag",
    "zero_count_bound",
]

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
        #: decides go to :func:`decide_side`; nothing forks beyond ``choices``.
        self.side = side
        #: A *forked* one-sided walk: a sign after the pivot that neither the ball tests nor
        #: the side rule prove takes the next of ``choices`` (or raises :class:`ForkNeeded`)
        #: instead of failing the side; every sign the side rule proves stays proved.
        self.side_fork = side_fork
        #: The first expression that took a choice (a one-sided walk's pivot).
        self.pivot: Real | None = None
        self.used = 0
        #: Signs chosen so far, by normalised formal polynomial (see ``normal_key``).
        self.forced: dict[Any, int] = {}
        self.intern: dict[Any, int] = {}
        #: Counters for reports: ball decisions, identically-zero proofs, exact grid points.
        self.stats = {"ball": 0, "zero": 0, "grid_points": 0, "split": 0, "monotone": 0,
                      "side": 0, "range_split": 0}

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


def sign_if_constant(x: Any, /) -> int | None:
    """The sign of ``x`` when balls prove it constant over the box (plain or mean value
    form), else ``None`` — no zero test, no split, no fork, nothing cached on failure.
    A rational or constant ``x`` gets its exact sign.

    >>> m = param("m", 1, 2)
    >>> sign_if_constant(m - Q(1, 2)), sign_if_constant(m - Q(3, 2))
    (1, None)
    """
    v = as_number(x, "sign_if_constant")
    if type(v) is not Real:
        return (v > 0) - (v < 0)
    if v._sign is not None:
        return v._sign
    if not v._dep:
        return decide_real(v).sign
    ball = eval_ball(v, PIECE_PRECISIONS[0])
    if not (ball > 0 or ball < 0):
        ball = mean_value_ball(v, PIECE_PRECISIONS[0])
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
    for n in postorder(x):
        i = id(n)
        if not n._dep & bit:
            deg[i] = (0, 0)
            continue
        op = n._op
        if op == PARAM:
            deg[i] = (1, 0)
        elif op == NEG:
            deg[i] = deg[id(n._args[0])]
        elif op == ROOT:
            ph, qh = deg[id(n._args[0])]
            prod_e *= max(n._k + qh, ph)
            deg[i] = (1, 0)
        else:
            pf, qf = deg[id(n._args[0])]
            pg, qg = deg[id(n._args[1])]
            if op in (ADD, SUB):
                deg[i] = (max(pf + qg, pg + qf), qf + qg)
            elif op == MUL:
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
        if n._op == LEAF:
            spec: list[Any] = ["q", rational_to_str(n._q)]
        elif n._op in OPS:
            spec = [OPS[n._op], index[id(n._args[0])], index[id(n._args[1])]]
        elif n._op == NEG:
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
    for n in postorder(x):
        op = n._op
        if not n._dep:
            memo[id(n)] = n._q if op == LEAF else n
            continue
        if op == PARAM:
            v = by_id.get(n._q.ident, n)
            memo[id(n)] = as_number(v, "substitute") if v is not n else n
            continue
        a = memo[id(n._args[0])]
        if op == NEG:
            memo[id(n)] = -a
        elif op == ROOT:
            memo[id(n)] = root(a, n._k)
        else:
            b = memo[id(n._args[1])]
            memo[id(n)] = a + b if op == ADD else a - b if op == SUB else a * b \
                if op == MUL else a / b
    return memo[id(x)]


#: Largest number of terms of a formal expansion (:func:`formally_zero`).
FORMAL_MAX_TERMS = 64


def formally_zero(x: Real) -> bool:
    """Whether ``x`` is zero as a *formal polynomial* in atoms (parameters, radicals, quotients
    by non-rational divisors, and sums too large to expand): products are expanded while the
    expansion stays below :data:`FORMAL_MAX_TERMS` terms, monomials are sorted multisets of
    atoms, equal atoms are interned by structure.  ``True`` is a proof (every step is an
    identity of the ring); ``False`` proves nothing.  It catches the identically-zero signs of
    the walk, which come from constructions collinear by provenance (a cross product of
    ``p + lam (v - p)`` with ``v - p``).  Time: O(nodes * FORMAL_MAX_TERMS**2)."""
    return not _formal(x, {})


def _formal(x: Real, intern: dict[Any, int]) -> dict[tuple[int, ...], Any]:
    """The formal polynomial of :func:`formally_zero`, atoms interned in ``intern`` (share it
    to compare the forms of several expressions)."""
    forms: dict[int, dict[tuple[int, ...], Any]] = {}

    def atom(key: Any) -> dict[tuple[int, ...], Any]:
        return {(intern.setdefault(key, len(intern)),): Q(1)}

    def frozen(f: dict[tuple[int, ...], Any]) -> Any:
        return frozenset(f.items())

    for n in postorder(x):
        op = n._op
        if op == LEAF:
            f = {(): n._q} if n._q else {}
        elif op == PARAM:
            f = atom(("p", n._q.ident))
        elif op == ROOT:
            f = atom(("r", n._k, frozen(forms[id(n._args[0])])))
        elif op == NEG:
            f = {m: -c for m, c in forms[id(n._args[0])].items()}
        else:
            fa, fb = forms[id(n._args[0])], forms[id(n._args[1])]
            if op in (ADD, SUB):
                f = dict(fa)
                sgn = 1 if op == ADD else -1
                for m, c in fb.items():
                    v = f.get(m, 0) + sgn * c
                    if v:
                        f[m] = v
                    else:
                        f.pop(m, None)
            elif op == MUL:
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


def normal_key(x: Real, intern: dict[Any, int]) -> tuple[Any, int]:
    """``(key, s)``: ``x = c * N`` for the formal polynomial ``N`` of leading coefficient 1
    (monomials sorted), ``key`` naming ``N`` and ``s = sign(c)``; positive rational multiples
    of one expression share a key (``s`` flips for negative multiples)."""
    form = _formal(x, intern)
    items = sorted(form.items())
    c0 = items[0][1]
    return tuple((m, c / c0) for m, c in items), (1 if c0 > 0 else -1)


def grid_of_points(info: ParamInfo, count: int) -> list[Any]:
    """``count`` distinct rationals inside ``(lo, hi)``, the midpoint first."""
    pts = [info.lo + (info.hi - info.lo) * Q(k + 1, count + 1) for k in range(count)]
    mid = (info.lo + info.hi) / 2
    if count % 2 == 1:  # the midpoint is one of them: test it first (the common early exit)
        pts.remove(mid)
    return [mid, *pts] if count % 2 == 1 else pts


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
        c = to_arb(as_number(center[0], "center")).union(to_arb(as_number(center[1], "center")))
    else:
        c = to_arb(as_number(center, "center"))
    return taylor_series(x, {}, p, c, order, prec)


def taylor_series(x: Any, assign: dict[int, Any], var: Real | None, center: Any, order: int,
                  prec: int) -> Any:
    """``x`` as an ``arb_series`` in ``var`` (``center + t``; ``None``: a constant series) with
    the parameters of ids in ``assign`` replaced by the given balls and every other parameter by
    its interval.  Nodes independent of both use the cached ball."""
    import flint as _fl

    v = coerce(x)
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
            return _fl.arb_series([to_arb(v)], prec=order)
        bit = 0 if var is None else 1 << var._q.ident
        for ident in assign:
            bit |= 1 << ident
        memo: dict[int, Any] = {}
        for n in postorder(v):
            if not n._dep & bit:
                memo[id(n)] = _fl.arb_series([eval_ball(n, prec)], prec=order)
                continue
            op = n._op
            if op == PARAM:
                if var is not None and n._q.ident == var._q.ident:
                    memo[id(n)] = _fl.arb_series([center, 1], prec=order)
                else:
                    memo[id(n)] = _fl.arb_series([assign[n._q.ident]], prec=order)
                continue
            a = memo[id(n._args[0])]
            try:
                if op == NEG:
                    r = -a
                elif op == ROOT:
                    r = a.sqrt() if n._k == 2 else (a.log() / n._k).exp()
                else:
                    b = memo[id(n._args[1])]
                    r = a + b if op == ADD else a - b if op == SUB else a * b \
                        if op == MUL else a / b
            except (ValueError, ZeroDivisionError):
                r = _fl.arb_series([_fl.arb.nan()] * order, prec=order)
            memo[id(n)] = r
        return memo[id(v)]


def mean_value_ball(x: Real, prec: int) -> Any:
    """The mean value form ``x(c) + sum_i d_i x(B) * [-h_i, h_i]`` over the box ``B`` of ``x``'s
    parameters (centre ``c``, half widths ``h_i``): an enclosure of the range of ``x`` on ``B``
    (mean value theorem, one parameter at a time), much tighter than the plain ball on a
    narrow box.  ``x`` is differentiable on ``B``: its radicands are positive and its divisors
    non-zero there."""
    import flint as _fl

    params = parameters(x)
    with _fl.ctx.workprec(prec):
        centre = {p._q.ident: to_arb((p._q.lo + p._q.hi) / 2) for p in params}
        total = taylor_series(x, centre, None, None, 1, prec).coeffs()
        if not total:
            return _fl.arb(0)
        out = total[0]
        for p in params:
            d = taylor_series(x, {}, p, param_ball(p._q), 2, prec).coeffs()
            if len(d) < 2:
                continue  # the derivative is 0 on the box
            h = to_arb((p._q.hi - p._q.lo) / 2)
            out += d[1] * _fl.arb(0, 1) * h
        return out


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
