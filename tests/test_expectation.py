"""The certified expected ratio (exactstreet.expectation) and the parameter layer it stands on
(exactstreet.numbers.algebraic: param, piece-mode signs, zero tests, Taylor series).

Fast tests only in the default run; the full funnel enclosures with their Monte Carlo and
exact-walk cross-checks are ``test_funnel_enclosure_contains_monte_carlo`` (marker ``slow``),
run when ``EXACTSTREET_SLOW=1`` (minutes each).
"""

from fractions import Fraction

import flint
import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet import claims, registry
from exactstreet.expectation import (
    Box,
    compare_enclosure,
    decimal_down,
    decimal_up,
    expected_ratio,
    line_search_ratio,
    monte_carlo,
)
from exactstreet.expectation.integration import integrate
from exactstreet.expectation.subdivision import _transition
from exactstreet.expectation.walk import walk_box
from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length
from exactstreet.numbers.algebraic import (
    ForkNeeded,
    PieceContext,
    Side,
    SideUndecided,
    SplitNeeded,
    exact_root,
    param,
    sign_if_constant,
    sqrt,
    substitute,
    taylor,
    zero_count_bound,
)
from exactstreet.numbers.algebraic.piece_sign import decide_side
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy
from exactstreet.robot.simulate import simulate
from exactstreet.streets import examples
from exactstreet.streets.formats import parse_json


def _street(name):
    return parse_json(examples.load(name)).street()


# -- parameters ------------------------------------------------------------------------------


def test_param_sign_constant_over_box():
    m = param("m", 1, 2)
    assert (m - Q(1, 2)).sign() == 1
    assert (Q(9, 2) - m * m).sign() == 1


def test_param_sign_changing_raises_split():
    m = param("m", 1, 2)
    with pytest.raises(SplitNeeded) as exc:
        (m * m - 2).sign()
    assert [p._q.name for p in exc.value.params] == ["m"]


def test_identically_zero_by_grid_and_formally():
    m = param("m", 1, 2)
    # (sqrt(m) + 1)(sqrt(m) - 1) - m + 1 == 0 identically: not a formal identity of the
    # expansion (sqrt(m)^2 is not m formally), proved on the grid
    r = sqrt(m)
    assert ((r + 1) * (r - 1) - m + 1).sign() == 0
    # a cross product of collinear constructions: zero formally
    x, y = 3 * m + 1, 5 * m - 2
    assert (x * y - y * x).sign() == 0


def test_fork_context_one_choice_per_expression():
    m = param("m", 1, 2)
    with PieceContext(fork=True, choices=(1,)) as ctx:
        assert (m - Q(3, 2)).sign() == 1
        # the same value rebuilt, and a negative multiple of it, follow the same choice
        assert (m - Q(3, 2)).sign() == 1
        assert (3 - 2 * m).sign() == -1
        with pytest.raises(ForkNeeded):
            (m * m - 2).sign()
    assert ctx.used == 1


@given(st.lists(st.integers(-5, 5), min_size=1, max_size=6))
def test_zero_count_bound_at_least_polynomial_degree(coeffs):
    # a polynomial of degree d built by Horner has at most d roots: the bound must cover d
    m = param("m", 1, 2)
    x = Q(0)
    for c in coeffs:
        x = x * m + c
    while coeffs and coeffs[0] == 0:
        coeffs = coeffs[1:]
    degree = max(len(coeffs) - 1, 0)
    assert zero_count_bound(x, m) >= degree


def test_zero_count_bound_sqrt():
    m = param("m", 1, 2)
    assert zero_count_bound(sqrt(m) - 1, m) == 2  # y^2 - m = 0: degree 2, times dP = 1


def test_substitute_and_sign_if_constant():
    m = param("m", 1, 2)
    assert substitute(sqrt(m * m + 1), [(m, 2)]) == sqrt(5)
    assert sign_if_constant(m - 1) is None  # touches 0 at the box's end
    assert sign_if_constant(m + 1) == 1


def test_taylor_series_of_sqrt():
    m = param("m", 1, 2)
    s = taylor(sqrt(m), m, 1, 4).coeffs()
    for c, exact in zip(s, [1, Fraction(1, 2), Fraction(-1, 8), Fraction(1, 16)], strict=True):
        assert c.contains(flint.arb(flint.fmpq(exact.numerator, exact.denominator)))


def test_monotone_rule_decides_a_sign_vanishing_at_an_end():
    # m^2 - 1 on [1, 2]: the ball and the mean value form touch 0, the derivative [2, 4] does
    # not, and the exact end signs are 0 and 3: positive on the box but its end point
    m = param("m", 1, 2)
    assert (m * m - 1).sign() == 1
    # a genuine sign change stays undecided
    with pytest.raises(SplitNeeded):
        (param("m", 1, 2) ** 2 - 2).sign()


def _sqrt2_side(s):
    m = param("m", 1, 2)
    return m, Side(m, s, Q(1414213, 10**6), Q(1414214, 10**6), sqrt(2))


def test_side_rule_signs_at_an_exact_transition():
    for s in (-1, 1):
        m, side = _sqrt2_side(s)
        # vanishes at m* = sqrt 2 exactly: the sign of the side times that of the derivative
        assert decide_side((m - sqrt(2)) * (m + 3), side) == s
        # a pole at m*: the rational form's numerator and denominator are signed separately
        # (building the quotient decides its divisor by the side rule: the context)
        with PieceContext(side=side):
            x = 1 / (m - sqrt(2)) + 3 * s  # no root on the side: 1/(m - sqrt 2) has sign s
        assert decide_side(x, side) == s
    m, side = _sqrt2_side(-1)
    # a second root inside the side (5/4 < sqrt 2): not decided
    with pytest.raises(SideUndecided):
        decide_side(m - Q(5, 4), side)


def test_quotient_of_two_copies_of_one_parametric_expression_is_one():
    # the world builds some expressions twice (a crossing parameter whose intersection is the
    # segment's end); as a node, copy / copy has no finite ball where the divisor's ball holds
    # 0, so every later sign of the box split (wide-funnel near m = 1.95: 15 walks for one box
    # of width 2^-12, 1 walk now)
    m = param("m", Q(1), Q(1) + Q(1, 1 << 12))

    def copy():
        return -26 * (1 - (sqrt(m * m + 1) - m + Q(1, 10**6)))

    with PieceContext(fork=False):
        q = copy() / copy()
        assert type(q).__name__ != "Real" and q == 1  # an exact rational, no node
    # a different function is still a quotient node
    other = -26 * (1 - (sqrt(m * m + 1) - m + Q(2, 10**6)))
    assert type(copy() / other).__name__ == "Real"


def test_forked_side_forks_only_what_the_side_rule_cannot_prove():
    m, side = _sqrt2_side(-1)  # m in [1, sqrt 2)
    pivot, proved, second = m - sqrt(2), (m - sqrt(2)) * (m + 3), m - Q(5, 4)
    # a plain one-sided walk: a second root inside the side (5/4) fails the side
    with PieceContext(side=side, choices=(-1,)):
        assert pivot.sign() == -1  # the pivot takes the side's sign
        assert proved.sign() == -1  # the side rule: s * sign of the derivative
        with pytest.raises(SideUndecided):
            second.sign()
    # a forked side: that sign forks (not identically zero on the side: outcomes -1, 1)
    m, side = _sqrt2_side(-1)
    pivot, proved, second = m - sqrt(2), (m - sqrt(2)) * (m + 3), m - Q(5, 4)
    with PieceContext(side=side, choices=(-1,), side_fork=True):
        assert pivot.sign() == -1
        assert proved.sign() == -1
        with pytest.raises(ForkNeeded) as exc:
            second.sign()
        assert exc.value.outcomes == (-1, 1)
    m, side = _sqrt2_side(-1)
    pivot, proved, second = m - sqrt(2), (m - sqrt(2)) * (m + 3), m - Q(5, 4)
    with PieceContext(side=side, choices=(-1, 1), side_fork=True) as ctx:
        assert pivot.sign() == -1
        assert proved.sign() == -1  # still proved: it takes no choice
        assert second.sign() == 1
        assert (2 * m - Q(5, 2)).sign() == 1  # the same sign up to a rational factor
        assert ctx.used == 2


def test_cleared_rule_signs_a_pole_at_an_inexact_transition():
    # m* = sqrt 2 known only by its isolation (mu None, no pivot form): x = 1/(m - m*) - 3 has
    # a pole at m*, so no derivative ball exists on the side; cleared, x = N/D with
    # N = 1 - 3 (m - sqrt 2) > 0 on the box and D = m - sqrt 2 < 0 on the side [lo, m*)
    m = param("m", Q(14, 10), Q(143, 100))
    side = Side(m, -1, Q(1414213, 10**6), Q(1414214, 10**6), None)
    with PieceContext(side=side, choices=(-1,)):
        assert (m - sqrt(2)).sign() == -1  # the pivot: the divisor below takes its sign
        x = 1 / (m - sqrt(2)) - 3
    assert decide_side(x, side) == -1
    up = Side(m, 1, Q(1414213, 10**6), Q(1414214, 10**6), None)
    with PieceContext(side=up, choices=(1,)):
        assert (m - sqrt(2)).sign() == 1
        y = 1 / (m - sqrt(2)) + 3
        # a numerator that vanishes at m* as well: the cleared rule does not decide it
        z = (m - sqrt(2)) * (m - 1) / (m - sqrt(2)) - Q(2, 5)
    assert decide_side(y, up) == 1
    from exactstreet.numbers.algebraic.sides import side_sign_cleared

    assert side_sign_cleared(z, up) is None


def test_exact_root_of_an_affine_pivot():
    m = param("m", 1, 2)
    mu = exact_root(5 * m - sqrt(26), m, 1, 2)
    assert mu == sqrt(26) / 5
    assert exact_root(m * m - 3, m, 1, 2) == sqrt(3)
    assert exact_root(m * m + 1, m, 1, 2) is None


def _exact_walk_ratio(street, coin, point):
    # the ordinary simulator with the drawn step factor replaced by the rational ``point``
    policy = FunnelStrategy("oracle", randomized=True, schedule=[(Fraction(1, 3), coin)])
    fresh = policy._fresh

    def drawn(fresh=fresh, point=point):
        from exactstreet.policies.strategy import FunnelStage

        f = fresh()
        return FunnelStage(f.stage, None, f.first,
                           Fraction(int(point.numerator), int(point.denominator)))
    policy._fresh = drawn
    walk = simulate(street, policy, oracle=True)
    assert walk.reached
    return walk.ratio


def test_transition_box_bounded_and_checked_against_exact_walks():
    # lopsided-funnel, coin 0: a transition at m* = sqrt(5)/2 (the robot's stop crosses a
    # vertical line through two vertices).  The box of width 2^-30 around it is not decided
    # by balls; its two one-sided walks are, and their ratio balls contain the exact walks'
    # ratios at rational points of each side (an independent computation)
    street = _street("lopsided-funnel")
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    n = 1 << 30
    lo = Q(int(Q(1118033988749894848, 10**18) * n), n)
    box = Box((0,), (lo,), (lo + Q(1, n),))
    cfg = {"reading": "oracle", "unit": 1, "sp": sp, "max_moves": 200, "max_funnels": 3,
           "initial": 3, "fork_width": Q(1, n), "max_fork_runs": 24}
    stats = {k: 0 for k in ("walks", "splits", "zero_proofs", "refinements", "inconsistent",
                            "monotone", "side_rule", "transitions")}
    out = _transition(street, box, cfg, stats)
    assert out is not None and len(out) == 2
    for piece in out:
        assert piece.kind == "transition" and piece.hi is not None
        cut = piece.box.cut
        assert cut.mu == sqrt(5) / 2 and cut.alpha <= cut.mu <= cut.beta
        z0, z1 = cut.zone(box.lo[0], box.hi[0])
        for point in (z0 + (z1 - z0) / 3, (z0 + z1) / 2):
            r = _exact_walk_ratio(street, 0, point)
            assert Q(piece.ratio_lo) <= r <= Q(piece.ratio_hi)
        # the contribution is the side's probability times a ratio in its range
        with flint.ctx.workprec(128):
            prob = piece.box.probability()
            assert _arb_q(piece.lo) <= prob * _arb_q(piece.ratio_hi) + 1e-30
            assert _arb_q(piece.hi) >= prob * _arb_q(piece.ratio_lo) - 1e-30
    # the sides tile the box: one below m*, one above
    assert sorted(p.box.cut.s for p in out) == [-1, 1]


def _transition_cfg(street, width):
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    cfg = {"reading": "oracle", "unit": 1, "sp": sp, "max_moves": 200, "max_funnels": 3,
           "initial": 3, "fork_width": width, "max_fork_runs": 24}
    stats = {k: 0 for k in ("walks", "splits", "zero_proofs", "refinements", "inconsistent",
                            "monotone", "side_rule", "transitions")}
    return cfg, stats


def _narrow_transition(name, coin, lo_num):
    """The two one-sided pieces of the width-2^-30 transition box of ``name`` at
    ``m_1 in [lo_num, lo_num + 1] / 2^30`` (street, box, pieces)."""
    street = _street(name)
    n = 1 << 30
    lo = Q(lo_num, n)
    box = Box((coin,), (lo,), (lo + Q(1, n),))
    cfg, stats = _transition_cfg(street, Q(1, n))
    out = _transition(street, box, cfg, stats)
    assert out is not None and sorted(p.box.cut.s for p in out) == [-1, 1]
    return street, box, out


def _assert_sides_hold_exact_walks(street, box, out):
    """Each side's ratio ball holds the exact walk's ratio at the middle of its zone."""
    for piece in out:
        assert piece.kind == "transition" and piece.hi is not None
        z0, z1 = piece.box.cut.zone(box.lo[0], box.hi[0])
        r = _exact_walk_ratio(street, box.coins[0], (z0 + z1) / 2)
        assert Q(piece.ratio_lo) <= r <= Q(piece.ratio_hi)


@pytest.mark.slow  # ~18 s; the wide-transition test below meets the same decreasing pivot
def test_a_decreasing_pivot_takes_its_true_sign_on_each_side():
    # funnel-split, coin 1: the pivot at m* ~ 1.07385895 is positive at the box's left end and
    # negative at its right end.  Each side's walk must give the pivot the sign it has there
    # (before session 6 it took the side's own sign: the left side then walked the right
    # side's combinatorics, and the right side met an appearance no critical line explains)
    street, box, out = _narrow_transition("funnel-split", 1, 1153047266)
    assert all(p.box.cut.pivot_sign == -p.box.cut.s for p in out)  # decreasing: covered
    _assert_sides_hold_exact_walks(street, box, out)


def test_a_wide_transition_integrates_each_side_like_a_quadrature_of_exact_walks():
    # funnel, coin 0, m_1 in [68/64, 69/64]: a decreasing pivot (m* ~ 1.0738589).  Each side's
    # certified contribution P(side) E[R | side] must agree with a 4-point Gauss quadrature in
    # eps of the ordinary simulator's exact ratios (a numerical reference, independent of the
    # parametric walk and of the integration code; R is smooth on each side).  With the pivot
    # given the side's own sign (before session 6) the right side was off by 2.1e-6.
    street = _street("funnel")
    box = Box((0,), (Q(68, 64),), (Q(69, 64),))
    cfg, stats = _transition_cfg(street, Q(1, 1 << 30))
    out = _transition(street, box, cfg, stats)
    assert out is not None and sorted(p.box.cut.pivot_sign for p in out) == [-1, 1]
    for piece in out:
        _assert_like_quadrature(street, piece)


def _assert_like_quadrature(street, piece):
    """A depth-1 piece's certified contribution ``[lo, hi]`` against a 4-point Gauss-Legendre
    quadrature in eps of the ordinary simulator's exact ratios over the piece (over its zone
    for a side: the sliver between the zone and m* is below 2^-200), halved for the coin.  A
    numerical reference, independent of the parametric walk and of the integration code; R is
    smooth on a piece, and the tolerance 1e-9 is far above the quadrature's error there."""
    import math

    import numpy as np

    box = piece.box
    a, b = box.lo[0], box.hi[0]
    if box.cut is not None:
        a, b = box.cut.zone(a, b)
    ea, eb = math.log2(float(a)), math.log2(float(b))
    quad = 0.0
    for x, w in zip(*np.polynomial.legendre.leggauss(4), strict=True):
        m = Q(Fraction(2 ** ((ea + eb) / 2 + (eb - ea) / 2 * x)).limit_denominator(1 << 40))
        m = min(max(m, a), b)
        quad += w * (eb - ea) / 2 * float(_exact_walk_ratio(street, box.coins[0], m))
    quad /= 2
    assert float(piece.lo) - 1e-9 <= quad <= float(piece.hi) + 1e-9, (box, quad)


@pytest.mark.parametrize("rule", ["integer norm", "deflated norm"])
def test_radical_transition_decided_by_a_norm_rule(monkeypatch, rule):
    # funnel, coin 0: a transition at m* ~ 1.0738589 known only as the root of a pivot with one
    # radical of m1; a later sign's numerator has a norm of degree 44 (P_g^k times a cofactor)
    # and a derivative ball containing 0, so only a norm rule decides it: the integer norm rule
    # (tried first), or with it switched off the deflated norm rule.  Both sides' ratio balls
    # must contain the exact walks' ratios at rational points of the side.
    from exactstreet.numbers.algebraic import piece_sign, radical

    calls = []
    if rule == "deflated norm":
        monkeypatch.setattr(piece_sign, "side_sign_norm", lambda *a: None)
        real = radical._side_sign_deflated
        monkeypatch.setattr(radical, "_side_sign_deflated",
                            lambda *a: calls.append(1) or real(*a))
    else:
        real_norm = piece_sign.side_sign_norm

        def norm(*a):
            got = real_norm(*a)
            calls.append(got)
            return got

        monkeypatch.setattr(piece_sign, "side_sign_norm", norm)
    street, box, out = _narrow_transition("funnel", 0, 1153047266)
    assert any(c is not None for c in calls), f"the {rule} rule decided nothing: not covered"
    assert all(p.box.cut.mu is None and p.box.cut.alpha < p.box.cut.beta for p in out)
    _assert_sides_hold_exact_walks(street, box, out)


def test_polynomial_range_taylor_form_is_sound_and_tight():
    # P(m) = (m - a)^20 + d, expanded: coefficients up to ~1e6 that cancel to d near a.  The
    # centred form (Horner's P' on an interval) cannot show P > 0 on [a - r, a + r]; the Taylor
    # form at the centre gives d +/- r^20.  Soundness: every exact value at rational points of
    # the interval lies in the ball; a sign change inside is never excluded.
    from math import comb

    from exactstreet.numbers.algebraic.radical import _poly_range

    a, d, r = Q(13, 10), Q(1, 10**9), Q(1, 1 << 10)
    coeffs = [comb(20, k) * (-a) ** (20 - k) for k in range(21)]
    coeffs[0] += d

    def value(m):
        return sum((c * m ** k for k, c in enumerate(coeffs)), Q(0))

    ball = _poly_range(coeffs, a - r, a + r)
    assert ball > 0 and ball.rad() < 1e-12
    with flint.ctx.workprec(400):
        for k in range(-8, 9):
            assert ball.contains(_arb_q(value(a + r * Q(k, 8))))
    with flint.ctx.workprec(256):
        cs = [_arb_q(c) for c in coeffs]
        poly = flint.arb_poly(cs)
        centred = poly(_arb_q(a)) + poly.derivative()(_arb_q(a - r).union(_arb_q(a + r))) * \
            flint.arb(0, float(r))
    assert not (centred > 0), "the centred form decides it: the test no longer shows the gain"
    # a sign change inside ((m - a)^21): 0 stays in the ball
    odd = [comb(21, k) * (-a) ** (21 - k) for k in range(22)]
    assert _poly_range(odd, a - r, a + r).contains(0)


def test_formal_zero_with_parameters_as_free_atoms():
    from exactstreet.numbers.algebraic import decide_sign
    from exactstreet.numbers.algebraic.pieces import formally_zero
    from exactstreet.numbers.algebraic.routes import formal_zero

    m = param("m", 1, 2)
    # a nested radical of m over a radical constant: zero only through y^2 = radicand, which
    # the plain expansion (radicals as opaque atoms) does not know
    c = m / sqrt(26) + 1
    y = sqrt(c * c + (4 - 5 * m / sqrt(26)) ** 2)
    x = (y * y - c * c) * 3 / (c + 2) - 3 * (4 - 5 * m / sqrt(26)) ** 2 / (c + 2)
    assert not formally_zero(x)
    assert formal_zero(x, params=True)
    with PieceContext(fork=False):
        # the integer elimination degenerates on it (a resultant is 0), so the grid with the
        # norm's zero bound proves it first (session 6); the formal route, asserted above,
        # would too
        got = decide_sign(x)
        assert got.sign == 0 and got.route in ("zero-grid", "zero-formal")
    # not identically zero: the expansion proves nothing, the sign is decided otherwise
    assert not formal_zero(y * y - c * c, params=True)
    with pytest.raises(SplitNeeded):
        (y - 2 * m).sign()


def _arb_q(q):
    q = Q(q)
    return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))


# -- integration -----------------------------------------------------------------------------


def test_integrate_a_later_funnel_in_the_outer_factor_too(monkeypatch):
    # two funnels, coins fixed: the contribution is 1/4 * integral R dm1 dm2 / (m1 m2 ln^2 2).
    # The inner expansion's leading term is integrated in m1 by Taylor as well; before, its
    # ball over m1 made the width linear in the *outer* width, whatever the inner one (measured
    # at m2 in [1, 257/256]: 7.0e-4 before, 1.8e-7 now)
    from exactstreet.expectation import integration

    def both(R, box, ms):
        new, _ = integrate(R, box, ms)
        with monkeypatch.context() as mp:
            mp.setattr(integration, "_outer_leading_term", lambda *a: None)
            old, _ = integrate(R, box, ms)
        return new, old

    with flint.ctx.workprec(200):
        ln2 = flint.arb(2).log()
        m1, m2 = param("m1", 1, 2), param("m2", 1, 2)
        box = Box((0, 1), (Q(1), Q(1)), (Q(2), Q(2)))
        # (2 sqrt 2 - 2) ln 2 + 3/4: the double integral of (sqrt m1 + m2^2/m1)/(m1 m2)
        exact = ((2 * flint.arb(2).sqrt() - 2) * ln2 + flint.arb(3) / 4) / (4 * ln2 * ln2)
        new, old = both(sqrt(m1) + m2 * m2 / m1, box, (m1, m2))
        assert new.contains(exact) and old.contains(exact) and new.rad() < old.rad() / 4
        n2 = param("m2", 1, Q(257, 256))
        narrow = Box((0, 1), (Q(1), Q(1)), (Q(2), Q(257, 256)))
        new, old = both(m1 * n2, narrow, (m1, n2))
        assert new.contains(1 / (1024 * ln2 * ln2)) and old.contains(1 / (1024 * ln2 * ln2))
        assert new.rad() < old.rad() / 1000


def test_integrate_known_functions():
    # E over one funnel, one coin, m in [1, 2]: 1/2 * integral R(m) dm / (m ln 2)
    box = Box((0,), (Q(1),), (Q(2),))
    m = param("m1", 1, 2)
    with flint.ctx.workprec(200):
        ball, _ = integrate(m * m, box, (m,))  # R = m^2: (1/2)(3/2)/ln 2
        assert ball.contains(3 / (4 * flint.arb(2).log()))
        assert ball.rad() < 1e-3  # one wide box: the remainder is bounded over all of it
        # R = sqrt(m): (sqrt(2) - 1)/ln 2, and a wide box: the remainder term matters
        ball, _ = integrate(sqrt(m), box, (m,))
        assert ball.contains((flint.arb(2).sqrt() - 1) / flint.arb(2).log())
        assert ball.rad() < 1e-3
        half = Box((0,), (Q(1),), (Q(17, 16),))
        m2 = param("m1", 1, Q(17, 16))
        ball, _ = integrate(sqrt(m2), half, (m2,))
        exact = (flint.arb(17).sqrt() / 4 - 1) / flint.arb(2).log()
        assert ball.contains(exact) and ball.rad() < 1e-15


def test_parametric_walk_matches_exact_walks():
    # the box-wide walk's ratio R(m), substituted at rational points, equals the ordinary
    # simulator's exact ratio with that step factor (alternative computation)
    street = _street("funnel")
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    box = Box((1,), (Q(3, 2),), (Q(25, 16),))
    with PieceContext():
        run = walk_box(street, box, "oracle", 1, sp, 200)
    assert run.outcome == "reached"
    (m,) = run.params
    for point in (Q(3, 2), Q(49, 32), Q(25, 16)):
        assert substitute(run.ratio, [(m, point)]) == _exact_walk_ratio(street, 1, point)


# -- enclosures and verdicts -----------------------------------------------------------------


@pytest.mark.parametrize("name", ["straight-corridor", "l-turn", "zigzag"])
def test_no_funnel_streets_are_exact(name):
    e = expected_ratio(_street(name))
    assert e.exact is not None and e.lo == e.hi == e.exact == 1
    assert len(e.pieces) == 1 and e.pieces[0].kind == "exact"
    assert e.verdict().status == "holds"


def test_compare_enclosure():
    assert compare_enclosure(Q(1), Q(5)) == "holds"
    assert compare_enclosure(Q(533, 100), Q(6)) == "refuted"
    assert compare_enclosure(Q(5), Q(6)) == "undecided"
    assert compare_enclosure(Q(1), None) == "undecided"


def test_line_search_closed_form_is_the_bound():
    # Kao-Reif-Tate at r = 2 is the paper's 1 + 3/ln 2
    b = line_search_ratio(2)
    assert b.overlaps(1 + 3 / flint.arb(2).log())
    assert compare_enclosure(Q(532, 100), Q(532, 100)) == "holds"
    assert compare_enclosure(Q(533, 100), Q(533, 100)) == "refuted"


def test_decimal_rounding_is_outward():
    q = Q(2, 3)
    assert decimal_down(q, 3) == "0.666" and decimal_up(q, 3) == "0.667"
    assert decimal_down(Q(-2, 3), 3) == "-0.667"


def test_claim_wired_into_decide():
    d = registry.decide(_street("l-turn"), "rand-ratio-5.33", claims.WalkParams())
    assert d.verdict.status == "holds"
    assert d.verdict.figures["enclosure_lo"] == d.verdict.figures["enclosure_hi"] == "1"


def test_monte_carlo_on_a_street_without_funnel():
    mc = monte_carlo(_street("l-turn"), samples=3)
    assert mc.mean == 1 and mc.overlaps(Q(1), Q(1))


def test_not_a_street_is_refused():
    from exactstreet.errors import InputError

    with pytest.raises(InputError):
        expected_ratio(_street("l-pocket"))


def test_t_funnel_enclosure_is_narrow_and_refutes():
    # the bundled T-funnel: one funnel, every box decided (no transition); the enclosure is
    # finite, within tol, and above the claim's bound (the committed dossier's verdict)
    e = expected_ratio(_street("t-funnel"))
    assert e.hi is not None and e.hi - e.lo <= Q(1, 10**6)
    assert Q(15) < e.lo <= e.hi < Q(16)
    assert e.verdict().status == "refuted"
    assert all(p.hi is not None for p in e.pieces)


FUNNELS = ["funnel", "wide-funnel", "narrow-funnel", "funnel-split", "lopsided-funnel"]


@pytest.mark.slow
@pytest.mark.parametrize("name", FUNNELS)
def test_funnel_enclosure_contains_monte_carlo(name):
    street = _street(name)
    e = expected_ratio(street)
    assert e.hi is not None, e.undecided  # every box bounded: transitions by one-sided walks
    assert e.hi - e.lo <= Q(1, 10**6)
    mc = monte_carlo(street, samples=40)
    assert mc.overlaps(e.lo, e.hi)
    # every transition piece's ratio range contains the exact walk's ratio at a point of its
    # side (an independent computation: the ordinary simulator with that step factor)
    for p in e.pieces:
        if p.kind == "transition" and p.box.depth == 1:
            z0, z1 = p.box.cut.zone(p.box.lo[0], p.box.hi[0])
            r = _exact_walk_ratio(street, p.box.coins[0], (z0 + z1) / 2)
            assert Q(p.ratio_lo) <= r <= Q(p.ratio_hi)
    # and every piece's contribution agrees with a quadrature of exact walks (session 6: the
    # check that found session 5's wrong funnel figure)
    for p in e.pieces:
        if p.box.depth == 1:
            _assert_like_quadrature(street, p)
