"""Funnel streets built for the claims suite: the T-funnel, whose geometry makes the paper's
funnel case a near line search, with the opening angle, the distances to ``g_l``/``g_r`` and the
scale as exact rational parameters.

Based on: the proof of the paper's Theorem 4 (a funnel of opening angle near pi is the doubling
search on a line).  The generic generators of :mod:`exactstreet.testing` rarely produce a funnel
whose detour matters (ratios stay near 1), so the ratio claims need this family.

``t_funnel(a, b, h, arm_l, arm_r, H, side)``: a thin room ``[-a, b] x [-h, 0]`` under a crossbar
``[-a - arm_l, b + arm_r] x [0, H]``; ``s = (0, -h)`` is a straight-angle vertex of the room's
floor, ``t`` the bottom outer corner of the left (``side="left"``) or right arm.  From ``s`` the
reflex corners ``(-a, 0)`` and ``(b, 0)`` are ``g_l`` and ``g_r``; the opening angle is
``pi - atan(h/a) - atan(h/b)``; nothing is crossed below ``y = 0`` (the only critical lines lie on
``y = 0`` and the verticals ``x = -a``, ``x = b``), so the funnel ends at a corner.  A street:
every point of the crossbar (a rectangle) sees ``t``; the room's floor sees the crossbar's top.

``symmetric_t_funnel(d, m, ...)``: ``a = b = d (1 - m^2)/(1 + m^2)``, ``h = 2 d m/(1 + m^2)``, so
both corners lie at distance exactly ``d`` from ``s`` for every ``m`` in ``(0, 1)`` and only the
opening angle ``pi - 4 atan(m)`` changes with ``m`` (rational points on a circle).
"""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st

from exactstreet.numbers.rational import Q
from exactstreet.testing import StreetInstance

__all__ = ["symmetric_t_funnel", "symmetric_t_funnels", "t_funnel", "t_funnels"]


def t_funnel(a: Any, b: Any, h: Any, arm_l: Any, arm_r: Any, H: Any, side: str = "left"
             ) -> StreetInstance:
    a, b, h, arm_l, arm_r, H = (Q(v) for v in (a, b, h, arm_l, arm_r, H))
    if min(a, b, h, arm_l, arm_r, H) <= 0:
        raise ValueError("t_funnel: every parameter must be positive")
    V = [(0, -h), (b, -h), (b, 0), (b + arm_r, 0), (b + arm_r, H), (-a - arm_l, H),
         (-a - arm_l, 0), (-a, 0), (-a, -h)]
    return StreetInstance(tuple((Q(x), Q(y)) for x, y in V), 0, 6 if side == "left" else 3,
                          f"t-funnel:{side}")


def symmetric_t_funnel(d: Any, m: Any, arm: Any = "1/10", H: Any = 1, side: str = "left"
                       ) -> StreetInstance:
    d, m, arm = Q(d), Q(m), Q(arm)
    if not 0 < m < 1:
        raise ValueError("symmetric_t_funnel: m must lie in (0, 1)")
    a = d * (1 - m * m) / (1 + m * m)
    h = 2 * d * m / (1 + m * m)
    return t_funnel(a, a, h, arm, arm, H, side)


_small = st.integers(1, 40).map(lambda k: Q(k, 10))       # 1/10 .. 4, around the unit
_far = st.integers(5, 12).map(Q)                           # the wrong side, beyond two turns
_thin = st.sampled_from([Q(1, 100), Q(1, 20), Q(1, 5), Q(1, 2)])


@st.composite
def t_funnels(draw: Any, *, min_a: Any = "1/10") -> StreetInstance:
    """T-funnels with ``t`` behind the near corner at distance ``a >= min_a`` (tenths up to 4),
    the other corner 5 to 12 away, a thin room (opening angle near pi), short arms.

    Shrinks toward: ``a`` at its smallest, ``b = 5``, the thinnest room, ``t`` on the left."""
    lo = Q(min_a)
    a = draw(_small.filter(lambda v: v >= lo))
    b = draw(_far)
    h = draw(_thin)
    arm = draw(st.sampled_from([Q(1, 10), Q(1, 2), Q(2)]))
    near_left = draw(st.booleans()) is False
    if near_left:
        return t_funnel(a, b, h, arm, 1, 1, "left")
    return t_funnel(b, a, h, 1, arm, 1, "right")


def symmetric_t_funnels() -> st.SearchStrategy[list[StreetInstance]]:
    """Families (lists) of symmetric T-funnels with one ``d`` and several ``m``: same distances,
    different opening angles."""
    return st.tuples(st.integers(1, 40).map(lambda k: Q(k, 10)),
                     st.lists(st.integers(1, 19).map(lambda k: Q(k, 20)), min_size=2,
                              max_size=4, unique=True),
                     st.sampled_from(["left", "right"])).map(
        lambda t: [symmetric_t_funnel(t[0], m, side=t[2]) for m in t[1]])
