"""The certified expected ratio (exactstreet.expectation) and the parameter layer it stands on
(exactstreet.algebraic: param, piece-mode signs, zero tests, Taylor series).

Fast tests only in the default run; the full funnel enclosure with its Monte Carlo cross-check
is ``test_funnel_enclosure_contains_monte_carlo``, run when ``EXACTSTREET_SLOW=1`` (minutes).
"""

import os
from fractions import Fraction

import flint
import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet import claims, examples
from exactstreet.algebraic import (
    ForkNeeded,
    PieceContext,
    SplitNeeded,
    param,
    sign_if_constant,
    sqrt,
    substitute,
    taylor,
    zero_count_bound,
)
from exactstreet.expectation import (
    Box,
    _integrate,
    _walk_box,
    compare_enclosure,
    decimal_down,
    decimal_up,
    expected_ratio,
    line_search_ratio,
    monte_carlo,
)
from exactstreet.formats import parse_json
from exactstreet.policies import FunnelStrategy
from exactstreet.rational import Q
from exactstreet.shortest_path import shortest_path, shortest_path_length
from exactstreet.simulate import simulate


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


# -- integration -----------------------------------------------------------------------------


def test_integrate_known_functions():
    # E over one funnel, one coin, m in [1, 2]: 1/2 * integral R(m) dm / (m ln 2)
    box = Box((0,), (Q(1),), (Q(2),))
    m = param("m1", 1, 2)
    with flint.ctx.workprec(200):
        ball, _ = _integrate(m * m, box, (m,))  # R = m^2: (1/2)(3/2)/ln 2
        assert ball.contains(3 / (4 * flint.arb(2).log()))
        assert ball.rad() < 1e-3  # one wide box: the remainder is bounded over all of it
        # R = sqrt(m): (sqrt(2) - 1)/ln 2, and a wide box: the remainder term matters
        ball, _ = _integrate(sqrt(m), box, (m,))
        assert ball.contains((flint.arb(2).sqrt() - 1) / flint.arb(2).log())
        assert ball.rad() < 1e-3
        half = Box((0,), (Q(1),), (Q(17, 16),))
        m2 = param("m1", 1, Q(17, 16))
        ball, _ = _integrate(sqrt(m2), half, (m2,))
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
        run = _walk_box(street, box, "oracle", 1, sp, 200)
    assert run.outcome == "reached"
    (m,) = run.params
    for point in (Q(3, 2), Q(49, 32), Q(25, 16)):
        policy = FunnelStrategy("oracle", randomized=True, schedule=[(Fraction(1, 3), 1)])
        fresh = policy._fresh

        def drawn(fresh=fresh, point=point):
            from exactstreet.policies.strategy import FunnelStage

            f = fresh()
            return FunnelStage(f.stage, None, f.first,
                               Fraction(int(point.numerator), int(point.denominator)))
        policy._fresh = drawn
        walk = simulate(street, policy, oracle=True)
        assert walk.reached
        assert substitute(run.ratio, [(m, point)]) == walk.ratio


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
    d = claims.decide(_street("l-turn"), "rand-ratio-5.33", claims.WalkParams())
    assert d.verdict.status == "holds"
    assert d.verdict.figures["enclosure_lo"] == d.verdict.figures["enclosure_hi"] == "1"


def test_monte_carlo_on_a_street_without_funnel():
    mc = monte_carlo(_street("l-turn"), samples=3)
    assert mc.mean == 1 and mc.overlaps(Q(1), Q(1))


def test_not_a_street_is_refused():
    from exactstreet.errors import InputError

    with pytest.raises(InputError):
        expected_ratio(_street("l-pocket"))


@pytest.mark.skipif(not os.environ.get("EXACTSTREET_SLOW"), reason="minutes: EXACTSTREET_SLOW=1")
def test_funnel_enclosure_contains_monte_carlo():
    street = _street("funnel")
    e = expected_ratio(street, tol=Q(1, 100))
    mc = monte_carlo(street, samples=40)
    assert e.lo <= mc.hi
    if e.hi is not None:
        assert mc.lo <= e.hi
