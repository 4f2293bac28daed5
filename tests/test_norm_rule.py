"""The integer norm rule of one-sided walks (algebraic.side_sign_norm, docs/expect.md section 5):
a later sign that vanishes at an irrational transition m* together with the pivot, with several
radicals of the parameter, is signed on each side; a sign with another root on the side is not.
References: exact signs at rational points of the side (slow and obviously correct), and, for
the norm polynomial itself, its exact value at planted zeros."""

from contextlib import contextmanager

import flint
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.numbers.algebraic import (
    PieceContext,
    Side,
    SideUndecided,
    norm_zero_bound,
    param,
    sqrt,
    substitute,
    zero_count_bound,
)
from exactstreet.numbers.algebraic.norm import (
    DEGENERATE,
    _norm_polynomial,
    _transition_root,
    side_sign_norm,
)
from exactstreet.numbers.algebraic.piece_sign import decide_side
from exactstreet.numbers.algebraic.radical import side_sign_radical
from exactstreet.numbers.algebraic.sides import exact_sign_at
from exactstreet.numbers.rational import Q

# the pivot g = sqrt(m) + sqrt(2m + 1) - 3 has its root at m* = 26 - 6 sqrt(17) = 1.26137...
ALPHA, BETA = Q(1261366, 10**6), Q(1261367, 10**6)
LO, HI = Q(126, 100), Q(127, 100)


def _pivot(m):
    return sqrt(m) + sqrt(2 * m + 1) - 3


def _side(s):
    m = param("m", LO, HI)
    side = Side(m, s, ALPHA, BETA, None)
    return m, side


@contextmanager
def _past_the_pivot(s):
    """A one-sided walk on side ``s`` after its pivot (increasing: it takes the sign ``s``):
    yields ``(m, side, g)``; build the later signs inside."""
    m, side = _side(s)
    with PieceContext(side=side, choices=(s,)):
        g = _pivot(m)
        assert g.sign() == s
        yield m, side, g


def _reference_sign(x, m, side, count=12):
    """The sign of x at `count` rational points of the side's rational part, all equal."""
    z0, z1 = side.zone
    signs = {exact_sign_at(x, m, z0 + (z1 - z0) * Q(k, count)) for k in range(1, count + 1)}
    assert len(signs) == 1, signs
    return signs.pop()


def test_transition_root_is_m_star_exactly():
    with _past_the_pivot(1) as (_m, side, g):
        pass
    root = _transition_root(g, side)
    # m* = 26 - 6 sqrt 17 is a root of m^2 - 52 m + 64 (both sides of sqrt(m) = (8 - m)/6 squared)
    assert root is not None
    assert root.poly == flint.fmpz_poly([64, -52, 1]) or root.poly == -flint.fmpz_poly([64, -52, 1])
    assert ALPHA <= root.a < root.b <= BETA


@pytest.mark.parametrize("s", [-1, 1])
def test_a_later_sign_with_three_radicals_vanishing_at_m_star(s):
    with _past_the_pivot(s) as (m, side, g):
        h = sqrt(m + 5) - 2  # positive on the box
        # g * h written out, so no product's sign is implied: it vanishes at m* with g
        f = sqrt(m) * h + sqrt(2 * m + 1) * h - 3 * h
    assert side_sign_radical(f, side, g) is None  # one radical only: the old rule cannot
    assert side_sign_norm(f, side, g) == s
    assert decide_side(f, side, g) == s
    assert _reference_sign(f, m, side) == s


def test_a_second_root_on_the_side_is_not_signed():
    with _past_the_pivot(1) as (m, side, g):
        z0, z1 = side.zone
        c = (z0 + z1) / 2  # a root of f strictly inside the side: its sign changes there
        f = (sqrt(m) + sqrt(2 * m + 1)) * (m - c)
    assert side_sign_norm(f, side, g) is None
    with pytest.raises(SideUndecided):
        decide_side(f, side, g)


@pytest.mark.parametrize("s", [-1, 1])
def test_a_root_within_2_to_the_minus_300_of_m_star_is_separated(s):
    # f = g + 2^-300 vanishes just below m*: on the side above f > 0 (proved after isolating m*
    # away from f's root); on the side below f changes sign, so it must not be signed
    with _past_the_pivot(s) as (m, side, g):
        f = g + Q(1, 2**300)
    got = side_sign_norm(f, side, g)
    if s == 1:
        assert got == 1 == _reference_sign(f, m, side)
    else:
        assert got is None


def _expression(m, script):
    """A random expression of m on [1, 2] from a list of small integer instructions: every
    radicand and divisor is positive on the box, so it is built without a split."""
    x = m
    for op, c in script:
        if op == 0:
            x = x + c
        elif op == 1:
            x = x * (m + c)
        elif op == 2:
            x = x * sqrt(m + c + 1) + sqrt((c + 1) * m)  # radicands positive by their balls
        elif op == 3:
            x = x / (m + c + 1)
        else:
            x = x - sqrt(m + c) * (x + 2)
    return x


@settings(max_examples=n_examples(40), deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 5)), min_size=1, max_size=6),
       st.integers(0, 8))
def test_the_norm_polynomial_vanishes_at_a_planted_zero(script, k):
    m = param("m", 1, 2)
    m0 = 1 + Q(k, 8)
    x = _expression(m, script)
    planted = x - substitute(x, [(m, m0)])  # zero at m0, with constant radicals as atoms
    poly = _norm_polynomial(planted, m)
    if poly is None or poly is DEGENERATE:  # over the budget, or a resultant 0: no claim
        return
    assert poly != 0
    assert flint.fmpq_poly(poly)(flint.fmpq(int(m0.numerator), int(m0.denominator))) == 0


@settings(max_examples=n_examples(30), deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 5)), min_size=1, max_size=5),
       st.sets(st.integers(0, 16), min_size=1, max_size=5))
def test_norm_zero_bound_counts_planted_zeros(script, planted):
    # x = E(m) * prod (m - r): at least len(planted) zeros in [1, 2] (more if E vanishes)
    m = param("m", 1, 2)
    x = _expression(m, script)
    for r in sorted(planted):
        x = x * (m - (1 + Q(r, 16)))
    bound = norm_zero_bound(x, m)
    if bound is None:
        return
    assert bound >= len(planted)


def _nested_identity(m, depth):
    """(a + b)(a - b) - 1 with a = sqrt(m + 1), b = sqrt(m), behind ``depth`` quotients that
    cancel: identically zero on [1, 2], with a large Bezout bound."""
    a, b = sqrt(m + 1), sqrt(m)
    u, v = a + b, a - b
    for j in range(depth):
        u, v = u / (m + j + 2), v * (m + j + 2)
    return u * v - 1


def test_identically_zero_proved_by_the_norm_zero_bound():
    from exactstreet.numbers.algebraic.piece_sign import _identically_zero

    m = param("m", 1, 2)
    x = _nested_identity(m, 16)
    assert zero_count_bound(x, m) > 64  # the grid of the Bezout bound is too large to run
    tight = norm_zero_bound(x, m)
    assert tight is not None and tight < 64
    assert _identically_zero(x, None) is True
    # a perturbation that vanishes at one point only is not identically zero
    y = x + (m - Q(3, 2)) / 2**100
    assert _identically_zero(y, None) is False
