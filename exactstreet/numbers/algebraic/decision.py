"""The sign decision: balls at rising precision, then the exact routes, in the order
:func:`decide_routes` documents; piece mode for parameter-dependent values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from time import perf_counter

from ...errors import UndecidedError
from ..rational import Q
from .norm import norm_sign
from .piece_sign import decide_piece
from .real import (
    MAX_PRECISION,
    ROUTES,
    SIGN_DECISION,
    START_PRECISION,
    Real,
    SignDecision,
    ball_interval,
    bound_info,
    collapse_to_zero,
    eval_ball,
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
        try:
            got = _decide_routes(x, routes)
        except UndecidedError:
            DECISION_COST.record("undecided", perf_counter() - t0)
            raise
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
    if routes != ("sympy",):
        while prec <= MAX_PRECISION:
            ball = eval_ball(x, prec)
            if ball > 0 or ball < 0:
                s = 1 if ball > 0 else -1
                x._sign = s
                return SignDecision(s, "ball" if not nonzero else "linear", prec)
            # the exact routes are consulted only when a ball failed: easy decisions never
            # pay for them
            if not linear_tried:
                linear_tried = True
                zero = linear_zero(x)
                if zero:
                    collapse_to_zero(x)
                    return SignDecision(0, "linear", prec)
                nonzero = zero is False
            if bits is None and ("bound" in routes or not formal_tried) and not nonzero:
                # a ball of radius below 2**-B needs about B bits beyond the magnitude of x
                bits = bound_info(x).bits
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
