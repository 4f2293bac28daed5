"""The range split (docs/expect.md section 11): a sign of a walk's box that the ball and the mean
value form do not show constant is proved constant on sub-boxes of the box (plain ball, then
mean value form on each; for ``x = N/D`` the same on the cleared numerator ``N``), instead of
splitting the box and walking both halves.  Against the reference (``range_split=False``, no
sub-boxes) and against exact signs at rational points: generated expressions, degenerate ones
(a sign change on the diagonal, zeros along edges, an identically zero value), the signs a
real walk of ``t_tower(2)`` decides this way, and whole enclosures.
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from line_streets import t_tower
from profiles import budget

from exactstreet.expectation import expected_ratio, walk
from exactstreet.expectation.boxes import Box
from exactstreet.expectation.walk import NeedFunnel, walk_box
from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length
from exactstreet.numbers.algebraic import piece_sign
from exactstreet.numbers.algebraic.piece_sign import (
    cleared_range_sign,
    range_split_budget,
    range_split_sign,
    range_splitting,
)
from exactstreet.numbers.algebraic.pieces import PieceContext, substitute
from exactstreet.numbers.algebraic.real import SplitNeeded, param, parameters, sign, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.streets import examples
from exactstreet.streets.formats import parse_json


def _points(x, n=3):
    """The exact signs of ``x`` on an ``(n+1)``-point grid per parameter (ends included)."""
    ps = parameters(x)
    grids = [[p._q.lo + (p._q.hi - p._q.lo) * Q(i, n) for i in range(n + 1)] for p in ps]
    return {sign(substitute(x, list(zip(ps, pt, strict=True)))) for pt in itertools.product(*grids)}


def _box(draw):
    """Two parameters on dyadic intervals inside [1, 2]."""
    out = []
    for name in ("m1", "m2"):
        a = draw(st.integers(0, 15))
        w = draw(st.sampled_from([1, 2, 4, 8, 16]))
        out.append(param(name, 1 + Q(a, 16), 1 + Q(min(a + w, 16), 16)))
    return out


@st.composite
def _expression(draw):
    """A random expression of two parameters shaped like the walk's: nested square roots of
    sums of squares (distances), quotients by them, rational coefficients."""
    m1, m2 = _box(draw)
    leaves = [m1, m2, m1 * m2, Q(draw(st.integers(-9, 9)), draw(st.integers(1, 4)))]
    x = draw(st.sampled_from(leaves[:3]))
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["add", "mul", "dist", "div", "quot"]))
        y = draw(st.sampled_from(leaves))
        c = Q(draw(st.integers(-8, 8)), draw(st.integers(1, 8)))
        if op == "add":
            x = x + c * y
        elif op == "mul":
            x = x * (y + c)
        elif op == "dist":
            x = sqrt((x - c) * (x - c) + y * y + 1)
        elif op == "div":
            x = (x + c) / sqrt(y * y + x * x + 1)
        else:  # a divisor of either sign, decided non-zero over the box (or not built)
            x = (x + 1) / (y - c - 2)
    return x - Q(draw(st.integers(-30, 30)), 8)


@budget(60)
@given(st.data())
def test_alternatives_range_split_on_generated_expressions(data):
    """Where the range split (or the cleared rule) decides, the sign is the exact sign at every
    grid point of the box; where the reference (ball, mean value) decides, both agree."""
    with PieceContext(fork=False):
        try:
            x = data.draw(_expression())
        except SplitNeeded:
            assume(False)  # a radicand or divisor not decided over the box: not built
        assume(bool(parameters(x)))
        from exactstreet.numbers.algebraic.pieces import mean_value_ball
        from exactstreet.numbers.algebraic.real import eval_ball

        ball, mv = eval_ball(x, 64), mean_value_ball(x, 64)
        ref = 1 if ball > 0 or mv > 0 else -1 if ball < 0 or mv < 0 else None
        got = range_split_sign(x, 16)
        cleared = cleared_range_sign(x, 64)
    pts = _points(x)
    for s in (got, cleared):
        if s is not None:
            assert pts == {s}, (s, pts, x.summary(200))
    if ref is not None:
        assert got == ref


def test_range_split_degenerate_inputs():
    """Never a sign where the value is not of one strict sign on the box."""
    m1, m2 = param("m1", 1, 2), param("m2", 1, 2)
    with PieceContext(fork=False):
        # a sign change along the diagonal: sub-boxes of both signs
        assert range_split_sign(m1 - m2, 256) is None
        assert cleared_range_sign(m1 - m2, 256) is None
        # zero along two edges (>= 0 but not > 0): every corner sub-box holds 0
        assert range_split_sign((m1 - 1) * (m2 - 1), 256) is None
        # zero at one corner only
        assert range_split_sign(m1 + m2 - 2, 256) is None
        # identically zero, not collapsed structurally
        z = sqrt(m1) * sqrt(m1) - m1
        assert range_split_sign(z, 256) is None
        # no parameter: nothing to split
        assert range_split_sign(sqrt(Q(2)) - 1, 16) is None
        # constant sign, not shown by the ball over the whole box, shown on sub-boxes
        a, b = param("a", 1, 2), param("b", 1, 2)
        x = a * b - a - b + Q(3, 2)  # (a - 1)(b - 1) + 1/2 in [1/2, 3/2]
        from exactstreet.numbers.algebraic.pieces import mean_value_ball
        from exactstreet.numbers.algebraic.real import eval_ball

        assert not (eval_ball(x, 64) > 0) and not (mean_value_ball(x, 64) > 0)
        assert range_split_sign(x, 16) == 1
        # the cleared rule: sign N * sign D, here N = m1 + 1 > 0 and D = m2 - 3 < 0
        assert cleared_range_sign((m1 + 1) / (m2 - 3), 16) == -1
        assert cleared_range_sign((m1 - m2) / (m2 - 3), 256) is None
        # a budget too small decides nothing
        assert range_split_sign(x, 1) is None


def test_range_splitting_is_off_outside_its_context():
    assert range_split_budget() == 0
    with range_splitting(16):
        assert range_split_budget() == 16
        with range_splitting(0):
            assert range_split_budget() == 0
        assert range_split_budget() == 16
    assert range_split_budget() == 0


#: A box of t_tower(2) in the part where the second funnel starts inside the first junction at
#: p(m_1) (docs/expect.md sections 10, 11): the reference splits it at once.
_TOWER_BOX = Box((1, 0), (Q(11, 8), Q(1)), (Q(3, 2), Q(9, 8)))


def test_alternatives_range_split_decisions_of_a_walk(monkeypatch):
    """The signs a walk over a box of ``t_tower(2)`` decides by the range split are the exact
    signs at the box's corners and centre; the reference stops (splits) before."""
    street = t_tower(2)
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    with PieceContext(fork=False), pytest.raises(SplitNeeded) as ref:
        walk_box(street, _TOWER_BOX, "oracle", 1, sp, 200)
    seen = []
    real = piece_sign.range_split_sign

    def spy(x, n, prec=None):
        s = real(x, n, prec)
        if s is not None and len(seen) < 12:
            seen.append((x, s))
        return s

    real_cleared = piece_sign.cleared_range_sign

    def spy_cleared(x, n):
        s = real_cleared(x, n)
        if s is not None and len(seen) < 16:
            seen.append((x, s))
        return s

    monkeypatch.setattr(piece_sign, "cleared_range_sign", spy_cleared)
    monkeypatch.setattr(piece_sign, "range_split_sign", spy)
    monkeypatch.setattr(walk, "range_split_sign", spy)
    with range_splitting(16), PieceContext(fork=False) as ctx:
        try:
            walk_box(street, _TOWER_BOX, "oracle", 1, sp, 200)
        except SplitNeeded as exc:
            # it stops later, at another sign (the reference's was decided on sub-boxes)
            assert exc.expr.summary(400) != ref.value.expr.summary(400)
        except NeedFunnel:
            pass
    assert ctx.stats["range_split"] > 0 and seen
    for x, s in seen:
        assert _points(x, 2) == {s}


def _street(name):
    return parse_json(examples.load(name)).street()


def test_alternatives_range_split_enclosures_t_funnel():
    """t-funnel at tol 1/10: the enclosures of both modes overlap (here they are equal)."""
    street = _street("t-funnel")
    new = expected_ratio(street, tol=Q(1, 10), range_split=True)
    old = expected_ratio(street, tol=Q(1, 10), range_split=False)
    assert new.hi is not None and old.hi is not None
    assert new.lo <= old.hi and old.lo <= new.hi


@pytest.mark.slow  # minutes of CPU: two enclosures of t_tower(1)
def test_alternatives_range_split_enclosures_t_tower_1():
    street = t_tower(1)
    new = expected_ratio(street, tol=Q(1, 10), range_split=True)
    old = expected_ratio(street, tol=Q(1, 10), range_split=False)
    assert new.hi is not None and old.hi is not None
    assert new.lo <= old.hi and old.lo <= new.hi


@pytest.mark.slow  # both stop at their time limit
def test_alternatives_range_split_enclosures_t_tower_2():
    street = t_tower(2)
    new = expected_ratio(street, tol=Q(1, 100), range_split=True, deadline_seconds=300)
    old = expected_ratio(street, tol=Q(1, 100), range_split=False, deadline_seconds=300)
    assert (old.hi is None or new.lo <= old.hi) and (new.hi is None or old.lo <= new.hi)
