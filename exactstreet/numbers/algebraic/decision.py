"""The sign decision: balls at rising precision, then the exact routes, in the order
:func:`decide_routes` documents; piece mode for parameter-dependent values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from time import perf_counter

from ...errors import UndecidedError
from ..rational import Q
from . import real
from .norm import norm_sign
from .piece_sign import decide_piece
from .real import (
    DECIDED,
    MAX_PRECISION,
    ROUTES,
    SIGN_DECISION,
    START_PRECISION,
    Real,
    SignDecision,
    ball_interval,
    bound_bits,
    bound_info,
    collapse_to_zero,
    eval_ball,
    structure_key,
)
from .routes import FORMAL_MIN_BITS, formal_tower_zero, formal_zero, linear_zero, sympy_sign


@dataclass
class DecisionCost:
    """What the sign decisions cost beyond the first ball: every decision that the ball at
    :data:`START_PRECISION` bits did not settle (an exact zero test — linear, norm, formal,
    bound, sympy — or a finer ball for a value close to 0), counted and timed by the route
    that settled it (``"undecided"`` when none did).  Easy decisions (the first ball, a cached
    sign) are not timed: they pay no clock.  For benchmarks: the share of a walk's time spent
    in exact zero tests (``benchmarks/bench_walk.py``)."""

    by_route: dict[str, list[float]] = field(default_factory=dict)

    def reset(self) -> None:
        self.by_route.clear()

    def record(self, route: str, seconds: float) -> None:
        got = self.by_route.setdefault(route, [0, 0.0])
        got[0] += 1
        got[1] += seconds

    @property
    def calls(self) -> int:
        return int(sum(c for c, _ in self.by_route.values()))

    @property
    def seconds(self) -> float:
        return sum(t for _, t in self.by_route.values())


#: Module-wide; reset with ``DECISION_COST.reset()``.
DECISION_COST = DecisionCost()

#: Whether a constant the first ball does not settle is looked up by structure key first
#: (``real.DECIDED``: every sign decided so far, by any route).  Equal structure, equal value:
#: a zero (or a sign) proved for one copy of an expression is proved for every copy, and a
#: walk rebuilds the same zero tests at every step (218 decisions, 70 distinct structures on
#: the draw of docs/scale.md section 8).  The answer is the decision the copy got, its route
#: and precision included; the cost is recorded under ``"structure"``.  ``False``: the
#: reference, every copy decided afresh by the routes.
BY_STRUCTURE = True
#: With :data:`BY_STRUCTURE` (and ``real.KEEP_KEYS``), the separation bound comes from
#: ``real.bound_bits`` (the same recurrence, kept per structure key: only new structures are
#: computed) and the linear route is skipped where ``bound_bits`` shows a radical that is not
#: a square root of a rational leaf (the linear form is None there: the reference computes
#: it over the whole DAG to find that out).
#: A decision by structure leaves the balls the routes would have left: the one at the
#: decision's precision (the routes' loop refines balls and nothing else, every node at that
#: precision, computed from its operands' at that precision: the same balls), so later
#: enclosures (a certificate's intervals) are the reference's to the digit.  The norm and
#: sympy routes evaluate balls of their own: their decisions are not kept.
_UNKEPT = ("norm", "sympy")
#: Decisions kept at most (memory only: the table starts again beyond).
DECIDED_MAX = 1 << 14


def decide_routes(x: Real, routes: tuple[str, ...] = ROUTES) -> SignDecision:
    if x._sign is not None:
        return SignDecision(x._sign, "cached", 0)
    if x._dep:
        return decide_piece(x)
    if routes == ROUTES:
        # the common case: the first ball decides, untimed; else the rest is timed
        ball = eval_ball(x, START_PRECISION)
        if ball > 0 or ball < 0:
            s = 1 if ball > 0 else -1
            x._sign = s
            return SignDecision(s, "ball", START_PRECISION)
        t0 = perf_counter()
        key = -1
        if BY_STRUCTURE:
            key = structure_key(x)
            known = DECIDED.get(key)
            if known is not None:
                if known.precision > START_PRECISION:
                    # the balls the routes left behind, for the same enclosures afterwards
                    eval_ball(x, known.precision)
                if known.sign == 0:
                    collapse_to_zero(x)
                else:
                    x._sign = known.sign
                DECISION_COST.record("structure", perf_counter() - t0)
                return known
        try:
            got = _decide_routes(x, routes)
        except UndecidedError:
            DECISION_COST.record("undecided", perf_counter() - t0)
            raise
        if key >= 0 and got.route not in _UNKEPT:
            if len(DECIDED) >= DECIDED_MAX:
                DECIDED.clear()
            DECIDED[key] = got
        DECISION_COST.record(got.route, perf_counter() - t0)
        return got
    return _decide_routes(x, routes)


def _decide_routes(x: Real, routes: tuple[str, ...] = ROUTES) -> SignDecision:
    if x._sign is not None:
        return SignDecision(x._sign, "cached", 0)
    if x._dep:
        return decide_piece(x)
    for r in routes:
        if r not in ROUTES:
            raise ValueError(f"unknown route {r!r}; choose from {ROUTES}")
    bits = None  # None: not computed; -1: beyond the budget
    nonzero = False  # proved by the linear route: only the balls' sign is missing
    linear_tried = "linear" not in routes
    formal_tried = "formal" not in routes
    norm_tried = "norm" not in routes
    tower_tried = formal_tried
    prec = START_PRECISION
    fast = BY_STRUCTURE and real.KEEP_KEYS
    if routes != ("sympy",):
        while prec <= MAX_PRECISION:
            ball = eval_ball(x, prec)
            if ball > 0 or ball < 0:
                s = 1 if ball > 0 else -1
                x._sign = s
                return SignDecision(s, "ball" if not nonzero else "linear", prec)
            # the exact routes are consulted only when a ball failed: easy decisions never
            # pay for them
            if not linear_tried and fast and bound_bits(x)[1]:
                linear_tried = True  # linear_zero(x) is None: nothing to learn
            if not linear_tried:
                linear_tried = True
                zero = linear_zero(x)
                if zero:
                    collapse_to_zero(x)
                    return SignDecision(0, "linear", prec)
                nonzero = zero is False
            if bits is None and ("bound" in routes or not formal_tried) and not nonzero:
                # a ball of radius below 2**-B needs about B bits beyond the magnitude of x
                bits = bound_bits(x)[0] if fast else bound_info(x).bits
                if bits >= MAX_PRECISION:
                    bits = -1
            # the formal route's first, cheap step (the tower: values reduced in the ring of
            # the radicals, rational coefficients) before the norm: it proves the zeros of deep
            # towers in milliseconds; its quotient ring, the expensive step, comes after
            formal_wanted = not formal_tried and not nonzero and bits is not None and (
                bits < 0 or bits > FORMAL_MIN_BITS or "bound" not in routes)
            if formal_wanted and not tower_tried:
                tower_tried = True
                if formal_tower_zero(x):
                    collapse_to_zero(x)
                    return SignDecision(0, "formal", prec)
            # where the bound is expensive: the roots of a polynomial multiple, isolated
            if not norm_tried and not nonzero and (bits is not None and (
                    bits < 0 or bits > FORMAL_MIN_BITS) or "bound" not in routes):
                norm_tried = True
                got = norm_sign(x, ball)
                if got is not None:
                    if got == 0:
                        collapse_to_zero(x)
                    else:
                        x._sign = got
                    return SignDecision(got, "norm", prec)
            if not formal_tried and not nonzero:
                formal_tried = True
                # only where the bound is expensive (or not allowed): a small bound decides a
                # zero at about B bits, more cheaply than the expansion
                if (bits < 0 or bits > FORMAL_MIN_BITS or "bound" not in routes) \
                        and formal_zero(x):
                    collapse_to_zero(x)
                    return SignDecision(0, "formal", prec)
            bound_usable = "bound" in routes and bits is not None and bits >= 0
            if bound_usable and not nonzero:
                iv = ball_interval(ball)
                if iv is not None and max(-iv[0], iv[1]) < Q(1, 1 << bits):
                    collapse_to_zero(x)
                    return SignDecision(0, "bound", prec)
            if "ball" not in routes and not nonzero and not bound_usable:
                break
            prec *= 2
    if "sympy" in routes and not nonzero:
        decided = sympy_sign(x)
        if decided is not None:
            return decided
    raise UndecidedError(f"sign undecided within {MAX_PRECISION} bits: {x.summary()}")


SIGN_DECISION[0] = decide_routes
