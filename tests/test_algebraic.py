"""Laws of the exact reals, and agreement with slow oracles (sympy; exact integer arithmetic).

Every decision of :mod:`exactstreet.numbers.algebraic` is exact; these tests check it against sympy
on random expressions, on near-zero differences no float resolves, and on expressions that are
exactly zero by an identity (decided by the separation bound)."""

import math
from fractions import Fraction

import mpmath
import pytest
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.sqrt_sum_sign_reference import sqrt_sum_sign_reference
from reference.to_decimal_reference import to_decimal_reference

from exactstreet.errors import UndecidedError
from exactstreet.geometry.kernel import orientation
from exactstreet.numbers import algebraic
from exactstreet.numbers.algebraic import (
    Real,
    crossing_parameter,
    decide_sign,
    distance,
    enclosure,
    exact_sum,
    is_real,
    length_sum,
    point_toward,
    pow2,
    root,
    routes,
    separation_bits,
    sign,
    sqrt,
    to_decimal,
    tower,
)
from exactstreet.numbers.algebraic import decision as decision_module
from exactstreet.numbers.rational import Q, rational_to_decimal

# -- strategies: each value is drawn together with its sympy twin --------------------------------

rationals = st.fractions(min_value=-12, max_value=12, max_denominator=9).map(
    lambda f: Q(f.numerator, f.denominator))
positive = st.fractions(min_value=Fraction(1, 9), max_value=30, max_denominator=9).map(
    lambda f: Q(f.numerator, f.denominator))


def sym(q):
    return sympy.Rational(int(q.numerator), int(q.denominator))


def _leaf(q):
    return q, sym(q)


def _sqrt_leaf(q):
    return sqrt(q), sympy.sqrt(sym(q))


def _combine(children):
    def build(op, a, b, q):
        (x, sx), (y, sy) = a, b
        if op == "+":
            return x + y, sx + sy
        if op == "-":
            return x - y, sx - sy
        if op == "*":
            return x * y, sx * sy
        if op == "sqrt":  # x*x + q > 0 by construction
            return sqrt(x * x + q), sympy.sqrt(sx * sx + sym(q))
        if op == "cbrt":  # odd root: any sign
            return root(x, 3), sympy.sign(sx) * sympy.root(abs(sx), 3)
        # division by y*y + q > 0
        return x / (y * y + q), sx / (sy * sy + sym(q))

    return st.builds(build, st.sampled_from(["+", "-", "*", "sqrt", "/", "cbrt"]),
                     children, children, positive)


exprs = st.recursive(st.one_of(rationals.map(_leaf), positive.map(_sqrt_leaf)), _combine,
                     max_leaves=5)


def sympy_sign(e):
    """Oracle: sympy's high-precision value, and its minimal polynomial when that is tiny."""
    e = sympy.nsimplify(e) if e.is_number and e.is_Rational else e
    v = sympy.N(e, 80)
    if abs(v) > sympy.Float("1e-60"):
        return int(sympy.sign(v))
    x = sympy.Symbol("x")
    return 0 if sympy.minimal_polynomial(e, x) == x else int(sympy.sign(sympy.N(e, 2000)))


# -- signs ----------------------------------------------------------------------------------------


@settings(max_examples=n_examples(60))
@given(exprs)
def test_alternatives_sign_vs_sympy(pair):
    x, sx = pair
    assert sign(x) == sympy_sign(sx)


EXACT_ZEROS = {
    "sqrt2+sqrt3-sqrt(5+2sqrt6)": lambda: sqrt(2) + sqrt(3) - sqrt(5 + 2 * sqrt(6)),
    "sqrt8-2sqrt2": lambda: sqrt(8) - 2 * sqrt(2),
    "(sqrt2+1)(sqrt2-1)-1": lambda: (sqrt(2) + 1) * (sqrt(2) - 1) - 1,
    "sqrt(3+2sqrt2)-1-sqrt2": lambda: sqrt(3 + 2 * sqrt(2)) - 1 - sqrt(2),
    "pow2(1/2)^2-2": lambda: pow2(Q(1, 2)) ** 2 - 2,
    "pow2(1/3)pow2(2/3)-2": lambda: pow2(Q(1, 3)) * pow2(Q(2, 3)) - 2,
    "cbrt(2)^3-2": lambda: root(2, 3) ** 3 - 2,
    "sqrt(sqrt2)^4-2": lambda: sqrt(sqrt(2)) ** 4 - 2,
    "1/(sqrt2+1)-(sqrt2-1)": lambda: 1 / (sqrt(2) + 1) - (sqrt(2) - 1),
    "pow2(5/6)-pow2(1/2)pow2(1/3)": lambda: pow2(Q(5, 6)) - pow2(Q(1, 2)) * pow2(Q(1, 3)),
}


@pytest.mark.parametrize("name", list(EXACT_ZEROS))
def test_exact_zeros_are_decided_by_the_bound(name):
    x = EXACT_ZEROS[name]()
    assert is_real(x)
    decision = decide_sign(x, routes=("ball", "bound"))
    assert decision.sign == 0 and decision.route == "bound"
    assert x.is_rational() and x == 0  # collapsed in place into the leaf 0


LINEAR = {"sqrt8-2sqrt2", "(sqrt2+1)(sqrt2-1)-1", "pow2(1/2)^2-2"}


@pytest.mark.parametrize("name", list(EXACT_ZEROS))
def test_exact_zeros_by_default_routes(name):
    decision = decide_sign(EXACT_ZEROS[name]())
    assert decision.sign == 0
    assert decision.route == ("linear" if name in LINEAR else "bound")


@pytest.mark.parametrize("name", list(EXACT_ZEROS))
def test_exact_zeros_by_the_sympy_route(name, monkeypatch):
    monkeypatch.setattr(routes, "SYMPY_MAX_DEGREE", 64)
    assert decide_sign(EXACT_ZEROS[name](), routes=("sympy",)) == (0, "sympy", 64)


def test_sympy_route_on_non_zero_values():
    for x, expected in [(sqrt(2) + sqrt(3) - sqrt(10), -1), (pow2(Q(1, 3)) - Q(5, 4), 1),
                        (sqrt(2) * sqrt(2) - 1, 1)]:
        d = decide_sign(x, routes=("sympy",))
        assert d.sign == expected and d.route == "sympy"


def test_the_bound_is_needed_for_zero():
    # balls alone only prove non-zero: an exact zero is undecided without the bound or sympy
    with pytest.raises(UndecidedError, match="nodes"):
        decide_sign(sqrt(8) - 2 * sqrt(2), routes=("ball",))


@given(st.integers(1, 10**6), st.integers(1, 10**6), st.integers(8, 60), st.booleans())
@example(2, 3, 30, True)
def test_alternatives_sqrt_sum_sign(a, b, k, up):
    # c within 10**-k of (sqrt a + sqrt b)**2: the difference is about 10**-k / sqrt(c)
    exact = a + b + 2 * sympy.sqrt(a * b)
    c = Q(int(sympy.floor(exact * 10**k)) + up, 10**k)
    x = sqrt(a) + sqrt(b) - sqrt(c)
    expected = sqrt_sum_sign_reference(Q(a), Q(b), c)
    assert sign(x) == expected
    assert (x > 0) == (expected > 0) and (x == 0) == (expected == 0)


def test_a_float_decision_would_be_wrong():
    # c is 10**-30 above (sqrt2 + sqrt3)**2, so sqrt2 + sqrt3 - sqrt(c) < 0 by about 1.0e-31
    c = Q(int(sympy.floor((5 + 2 * sympy.sqrt(6)) * 10**30)) + 1, 10**30)
    as_float = math.sqrt(2) + math.sqrt(3) - math.sqrt(float(c))
    assert as_float >= 0  # the float says "not below": wrong
    x = sqrt(2) + sqrt(3) - sqrt(c)
    assert sign(x) == sqrt_sum_sign_reference(Q(2), Q(3), c) == -1
    lo, hi = enclosure(x, 120)
    assert -Q(1, 10**30) < lo <= hi < -Q(1, 10**32)


def test_exact_zero_hidden_below_float_resolution():
    # a - b == 0 exactly while a and b differ in floats only by rounding noise
    a = sqrt(2) + sqrt(3)
    b = sqrt(5 + 2 * sqrt(6))
    assert a == b and not a < b and not a > b


@settings(max_examples=n_examples(40))
@given(exprs, exprs, exprs)
def test_ring_laws_are_exact_zeros(a, b, c):
    x, y, z = a[0], b[0], c[0]
    assert (x + y) * (x - y) == x * x - y * y
    assert x * (y + z) == x * y + x * z
    assert (x - y) + (y - z) == x - z
    assert sqrt(x * x) == abs(x)
    assert (x / (y * y + 1)) * (y * y + 1) == x


@settings(max_examples=n_examples(40))
@given(exprs, exprs, exprs)
def test_comparisons_trichotomy_and_transitivity(a, b, c):
    x, y, z = a[0], b[0], c[0]
    assert [x < y, x == y, x > y].count(True) == 1
    assert (x <= y) == (not x > y) and (x >= y) == (not x < y) and (x != y) == (not x == y)
    assert (y > x) == (x < y)
    if x < y and y < z:
        assert x < z
    if x <= y and y <= z:
        assert x <= z
    lo, hi = min(x, y, z), max(x, y, z)
    assert lo <= x <= hi and lo <= y <= hi and lo <= z <= hi


def test_min_max_abs_return_operands():
    a, b = sqrt(2), Q(7, 5)
    assert min(a, b) is b and max(a, b) is a
    assert abs(-a) == a and abs(Q(1) - a) == a - 1 and abs(a - a) == 0


# -- decimals and enclosures ----------------------------------------------------------------------


@settings(max_examples=n_examples(40))
@given(exprs, st.integers(0, 40))
def test_alternatives_to_decimal(pair, digits):
    x, sx = pair
    expected = to_decimal_reference(sx, digits) if sympy_sign(sx) else "0"
    assert to_decimal(x, digits) == expected


def test_to_decimal_rounds_exact_ties_away_from_zero():
    quarter = sqrt(2) * sqrt(2) / 8  # exactly 1/4, as an expression
    assert is_real(quarter)
    assert to_decimal(quarter, 1) == "0.3" == rational_to_decimal(Q(1, 4), 1)
    assert to_decimal(-quarter, 1) == "-0.3"
    assert to_decimal(quarter, 2) == "0.25"
    assert to_decimal(sqrt(2), 50) == "1.41421356237309504880168872420969807856967187537695"


@given(rationals, st.integers(0, 12))
def test_to_decimal_on_rationals(q, digits):
    assert to_decimal(q, digits) == rational_to_decimal(q, digits)
    assert to_decimal(Real(q), digits) == rational_to_decimal(q, digits)


@settings(max_examples=n_examples(40))
@given(exprs, st.integers(-4, 200))
def test_enclosure_contains_and_is_narrow(pair, bits):
    x, sx = pair
    lo, hi = enclosure(x, bits)
    assert hi - lo <= Q(2) ** -bits
    assert lo <= x <= hi
    assert sym(lo) <= sympy.N(sx, 100) + sympy.Float(10) ** -90
    assert sympy.N(sx, 100) - sympy.Float(10) ** -90 <= sym(hi)


# -- pow2 ----------------------------------------------------------------------------------------


@given(st.integers(-20, 20), st.integers(1, 7))
def test_pow2_is_a_root_of_a_power_of_two(a, b):
    x = pow2(Q(a, b))
    assert x ** b == Q(2) ** a
    assert (not is_real(x)) == (a % b == 0)


@given(st.fractions(0, 1, max_denominator=12), st.fractions(0, 1, max_denominator=12))
def test_pow2_is_monotone(e, f):
    x, y = pow2(Q(e.numerator, e.denominator)), pow2(Q(f.numerator, f.denominator))
    assert (x < y) == (e < f) and (x == y) == (e == f)


def test_pow2_refuses_floats():
    with pytest.raises(TypeError, match="float"):
        pow2(0.5)


# -- geometry ------------------------------------------------------------------------------------

small = st.integers(-8, 8).map(Q)
coords = st.one_of(small, rationals)
points = st.tuples(coords, coords)
lengths = st.one_of(st.integers(0, 6).map(Q), positive, positive.map(sqrt))


@settings(max_examples=n_examples(60))
@given(points, points, lengths)
@example((Q(0), Q(0)), (Q(1), Q(1)), Q(1))
def test_point_toward_lands_at_distance(p, v, d):
    if p == v:
        with pytest.raises(ValueError, match="direction"):
            point_toward(p, v, d)
        return
    r = point_toward(p, v, d)
    assert distance(p, r) == d
    assert orientation(p, v, r) == 0
    assert d == 0 or sign((r[0] - p[0]) * (v[0] - p[0]) + (r[1] - p[1]) * (v[1] - p[1])) == 1


@settings(max_examples=n_examples(25))
@given(points, points, points, lengths, lengths)
def test_point_toward_from_an_algebraic_start(p, v, w, d, e):
    if p == v:
        return
    r = point_toward(p, v, d)
    if r == w:
        return
    s = point_toward(r, w, e)
    assert distance(r, s) == e
    assert orientation(r, w, s) == 0


def test_point_toward_rational_fast_path():
    r = point_toward((Q(1), Q(1)), (Q(7), Q(9)), Q(5))
    assert r == (Q(4), Q(5)) and not any(map(is_real, r))
    with pytest.raises(ValueError, match="negative"):
        point_toward((0, 0), (1, 0), -1)


@given(points, points, points, points)
def test_crossing_parameter_lands_on_the_line(p, v, a, b):
    if p == v or a == b:
        return
    lam = crossing_parameter(p, v, a, b)
    cross = (b[0] - a[0]) * (v[1] - p[1]) - (b[1] - a[1]) * (v[0] - p[0])
    assert (lam is None) == (cross == 0)
    if lam is not None:
        z = (p[0] + lam * (v[0] - p[0]), p[1] + lam * (v[1] - p[1]))
        assert orientation(a, b, z) == 0


@settings(max_examples=n_examples(30))
@given(points, points, lengths, points, points)
def test_crossing_parameter_from_an_algebraic_start(p, v, d, a, b):
    if p == v or a == b:
        return
    r = point_toward(p, v, d)
    lam = crossing_parameter(r, v, a, b) if r != v else None
    if lam is not None:
        z = (r[0] + lam * (v[0] - r[0]), r[1] + lam * (v[1] - r[1]))
        assert orientation(a, b, z) == 0


@settings(max_examples=n_examples(40))
@given(points, points, points, lengths)
def test_orientation_permutations(a, b, c, d):
    if a == b:
        return
    c = point_toward(a, b, d) if d else c  # an algebraic point, sometimes on the line ab
    o = orientation(a, b, c)
    assert orientation(b, c, a) == orientation(c, a, b) == o
    assert orientation(b, a, c) == orientation(a, c, b) == -o


@settings(max_examples=n_examples(40))
@given(st.lists(points, max_size=6))
@example([(Q(5), Q(8)), (Q(0), Q(0)), (Q(0), Q(43, 4)), (Q(1), Q(0))])
def test_length_sum_vs_sympy(pts):
    total = length_sum(pts)
    oracle = sum((sympy.sqrt((sym(q[0]) - sym(p[0])) ** 2 + (sym(q[1]) - sym(p[1])) ** 2)
                  for p, q in zip(pts, pts[1:], strict=False)), sympy.Integer(0))
    assert sign(total) == (1 if oracle != 0 else 0)
    assert to_decimal(total, 25) == to_decimal_reference(oracle, 25)
    assert total == exact_sum(distance(p, q) for p, q in zip(pts, pts[1:], strict=False))


# -- the fast path, errors, reports ----------------------------------------------------------------


def test_rational_computations_never_build_expressions():
    assert type(sqrt(Q(9, 4))) is Q and type(root(Q(-27, 8), 3)) is Q
    assert type(Real(2) + 1) is Q and type(Real(3) * Real(Q(1, 3))) is Q
    assert type(distance((0, 0), (3, 4))) is Q and type(length_sum([(0, 0), (3, 4)])) is Q
    assert type(crossing_parameter((0, 0), (2, 0), (1, -1), (1, 5))) is Q
    assert decide_sign(Q(-2)).route == "rational"
    x = sqrt(2)
    assert x - x == 0 and type(x - x) is Q and x * 0 == 0 and x * 1 is x and x + 0 is x


def test_signs_implied_by_operands_are_free():
    total = exact_sum(sqrt(k) for k in range(2, 40))
    assert decide_sign(total).route == "cached"
    assert decide_sign(-total * sqrt(3)) == (-1, "cached", 0)


def test_errors():
    with pytest.raises(ValueError, match="negative"):
        sqrt(sqrt(2) - 2)
    with pytest.raises(ZeroDivisionError):
        1 / (sqrt(8) - 2 * sqrt(2))
    with pytest.raises(ZeroDivisionError):
        sqrt(3) / (sqrt(12) - 2 * sqrt(3))
    with pytest.raises(ZeroDivisionError):
        sqrt(3) / 0
    with pytest.raises(TypeError):
        sqrt(2) + 0.5
    with pytest.raises(TypeError, match="float"):
        sqrt(0.5)
    with pytest.raises(TypeError):
        hash(sqrt(2))
    with pytest.raises(ValueError, match="index"):
        root(2, 1)
    with pytest.raises(ValueError, match="equals"):
        crossing_parameter((0, 0), (1, 1), (2, 2), (2, 2))
    assert root(-sqrt(2), 3) ** 3 == -sqrt(2)
    assert sqrt(sqrt(8) - 2 * sqrt(2)) == 0


def iterated_steps(k):
    p = (Q(0), Q(0))
    for v in [(5, 1), (3, 7), (-2, 4), (6, -3), (1, 1), (9, 9)][:k]:
        p = point_toward(p, v, Q(1))
    return p


def test_undecided_is_reported_not_guessed(monkeypatch):
    p = iterated_steps(2)
    q = point_toward(p, (7, 3), Q(2))
    zero = distance(p, q) - 2  # exactly zero; its bound needs about 10,700 bits
    assert separation_bits(zero) > 4096
    monkeypatch.setattr(decision_module, "MAX_PRECISION", 4096)  # the balls' budget
    monkeypatch.setattr(routes, "MAX_PRECISION", 4096)  # the sympy route's cross-check
    monkeypatch.setattr(routes, "SYMPY_MAX_DEGREE", 1)
    monkeypatch.setattr(tower, "TOWER_MAX_WORK", 0)  # the formal route's tower ...
    algebraic.clear_zero_cache()  # ... and no proof kept from before
    with pytest.raises(UndecidedError, match=r"nodes, \d+ distinct radicals"):
        sign(zero)
    monkeypatch.undo()
    assert sign(zero) == 0


def test_deep_expressions_need_no_recursion():
    chain = Q(0)
    for k in range(2, 3002):  # a chain 3,000 deep, as a robot's running length is
        chain = chain + (sqrt(k) if k % 2 else -sqrt(k))
    assert sign(chain) == 1  # 1,500 positive pairs sqrt(2j + 1) - sqrt(2j)
    assert len(str(chain)) <= 200 and str(chain).endswith("…")
    balanced = exact_sum(sqrt(k) if k % 2 else -sqrt(k) for k in range(2, 3002))
    assert to_decimal(chain, 30) == to_decimal(balanced, 30)
    with mpmath.workdps(60):
        value = sum(mpmath.sqrt(k) * (1 if k % 2 else -1) for k in range(2, 3002))
        assert to_decimal(chain, 5) == mpmath.nstr(value, 7)
    assert chain == balanced
    # sqrt(4), sqrt(9), ..., sqrt(54**2) are rational: 3000 - 53 radicals remain
    assert "2947 distinct radicals" in chain.summary()


def test_separation_bits_is_the_documented_bfmss_bound():
    # docs/algebraic.md works this example by hand: D = 16, log2 u <= 3, log2 l <= 0
    assert separation_bits(sqrt(2) + sqrt(3) - sqrt(5 + 2 * sqrt(6))) == 15 * 3 + 0
    assert separation_bits(Q(1, 8)) == 3


@given(st.integers(1, 200), st.integers(1, 200))
def test_separation_bound_holds_on_non_zero_values(a, b):
    # sqrt(a) - sqrt(b) is non-zero unless a == b; when non-zero, |x| >= 2**-B
    x = sqrt(a) - sqrt(b)
    if a == b or not is_real(x):
        return
    lo, hi = enclosure(x, separation_bits(x) + 8)
    bound = Q(2) ** -separation_bits(x)
    assert lo >= bound or hi <= -bound


def test_float_is_for_drawing_only():
    assert abs(float(sqrt(2)) - 2**0.5) < 1e-15
    assert float(sqrt(2) * sqrt(2)) == 2.0


def test_summary_of_a_huge_rational_stays_short():
    # 3^(2^17) has about 62,500 digits: beyond Python's default integer-to-text limit, which
    # made the undecided message itself raise ValueError
    from exactstreet.numbers.algebraic import sqrt

    huge = Q(3) ** (2**17)
    x = sqrt(Q(2)) + huge / (huge + 1)
    text = x.summary(80)  # the sizes' prefix, then at most 80 characters of the expression
    assert "~2^" in text and len(text.split(": ", 1)[1]) <= 80


# -- the formal route: identically-zero constructions of the walk ---------------------------------


def _chained_position(steps):
    # a robot position after `steps` metric steps: coordinates in an iterated sqrt field
    p = (Q(0), Q(0))
    for i, v in enumerate([(7, 3), (1, 9), (-4, 5), (11, 2)][:steps]):
        p = point_toward(p, v, Q(2 + i, 1 + i % 2))
    return p


def _orientation_det(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _two_crossings(p, v):
    # the crossing parameter of one line, built from two different pairs of its points
    a, b = (Q(5), Q(-1)), (Q(-2), Q(8))
    b2 = (2 * b[0] - a[0], 2 * b[1] - a[1])
    return crossing_parameter(p, v, a, b), crossing_parameter(p, v, b2, a)


@pytest.mark.parametrize("steps", [1, 2, 3, 4])
def test_formal_route_proves_a_constructed_point_on_its_line(steps):
    # c is built on the line p -> v; the orientation of (p, v, c) is 0 by construction, and its
    # separation bound grows about twelvefold per step (2^-480597 after four)
    p, v = _chained_position(steps), (Q(11), Q(-2))
    c = point_toward(p, v, Q(7, 3))
    x = _orientation_det(p, v, c)
    assert decide_sign(x, routes=("formal",)) == (0, "formal", 64)
    assert x.is_rational() and x == 0  # collapsed like the other zero routes
    y = _orientation_det(p, v, point_toward(p, v, Q(7, 3)))  # rebuilt: default routes
    expected = "formal" if separation_bits(y) > algebraic.FORMAL_MIN_BITS else "bound"
    assert decide_sign(y).route == expected
    assert orientation(p, v, point_toward(p, v, Q(7, 3))) == 0


@pytest.mark.parametrize("steps", [3, 4])
def test_formal_route_proves_a_crossing_parameter_built_two_ways(steps):
    p, v = _chained_position(steps), (Q(11), Q(-2))
    l1, l2 = _two_crossings(p, v)
    x = l1 - l2
    assert separation_bits(x) > algebraic.FORMAL_MIN_BITS  # the bound would need > 4096 bits
    assert decide_sign(x) == (0, "formal", 64)
    assert decide_sign(l1 - l2, routes=("formal",)).sign == 0


@pytest.mark.parametrize("steps", [1, 3, 4])
@pytest.mark.parametrize("gap", [Q(1, 2**200), -Q(1, 2**200)])
def test_formal_route_near_misses_are_decided_non_zero(steps, gap):
    # 2^-200 off an identically-zero construction: the expansion is not the zero polynomial
    # (proves nothing), the decision falls through and a 256-bit ball finds the sign
    p, v = _chained_position(steps), (Q(11), Q(-2))
    c = point_toward(p, v, Q(7, 3))
    s = 1 if gap > 0 else -1
    d = decide_sign(_orientation_det(p, v, c) + gap)
    assert d.sign == s and d.route == "ball" and d.precision == 256
    l1, l2 = _two_crossings(p, v)
    with pytest.raises(UndecidedError):  # formal alone proves only zeros (64-bit ball fails)
        decide_sign(l1 - l2 + gap, routes=("formal",))
    assert decide_sign(l1 - l2 + gap).sign == s


def test_formal_route_reduces_radicals_and_falls_through_on_dependent_atoms():
    r = sqrt(5 + sqrt(3))
    # r*r = its radicand, 1/r = r/(5 + sqrt 3), sqrt(8) = 2 sqrt(2): identities of the reduction
    for x in (r * r - 5 - sqrt(3), 1 / r - r / (5 + sqrt(3)), sqrt(8) * r - 2 * sqrt(2) * r,
              root(2, 3) ** 4 - 2 * root(2, 3), (1 / sqrt(Q(7, 3))) ** 2 - Q(3, 7)):
        assert decide_sign(x, routes=("formal",)) == (0, "formal", 64), x
    # sqrt(2) sqrt(3) and sqrt(6) are independent atoms formally, though dependent: the formal
    # route proves nothing and the other routes decide
    x = sqrt(2) * sqrt(3) * r - sqrt(6) * r
    with pytest.raises(UndecidedError):
        decide_sign(x, routes=("formal",))
    assert sign(sqrt(2) * sqrt(3) * r - sqrt(6) * r) == 0


def test_formal_route_gives_up_beyond_its_budget(monkeypatch):
    p, v = _chained_position(3), (Q(11), Q(-2))
    monkeypatch.setattr(routes, "FORMAL_MAX_WORK", 50)
    algebraic.clear_zero_cache()
    l1, l2 = _two_crossings(p, v)
    assert routes._formal_fraction(l1 - l2) is None
    # the formal route's tower is within its own budget and proves the zero ...
    assert decide_sign(l1 - l2) == (0, "formal", 64)
    # ... and beyond both budgets the decision falls through to the bound (10,095 bits,
    # within the budget)
    monkeypatch.setattr(tower, "TOWER_MAX_WORK", 50)
    algebraic.clear_zero_cache()
    l1, l2 = _two_crossings(p, v)
    assert not routes.formal_zero(l1 - l2)
    assert decide_sign(l1 - l2) == (0, "bound", 16384)
    algebraic.clear_zero_cache()


@settings(max_examples=n_examples(30), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_formal_route_vs_sympy(a, b, shift):
    # identities of the ring (a difference of squares, a radical squared) are zero formally;
    # shifted by +-2^-100 they are not.  sympy's expansion is the oracle.
    (x, sx), (y, sy) = a, b
    gap = shift * Q(1, 2**100)
    e = (x + y) * (x - y) - (x * x - y * y) + sqrt(x * x + 1) ** 2 - x * x - 1 + gap
    se = (sx + sy) * (sx - sy) - (sx * sx - sy * sy) + sympy.sqrt(sx * sx + 1) ** 2 - sx * sx - 1
    assert sympy.expand(se) == 0
    if not is_real(e):
        assert (e > 0) - (e < 0) == shift
    elif shift == 0:
        assert decide_sign(e, routes=("formal",)) == (0, "formal", 64)
    else:
        assert decide_sign(e, routes=("ball", "formal")).sign == shift


@settings(max_examples=n_examples(60))
@given(exprs, exprs)
def test_formal_zero_is_sound_on_random_differences(a, b):
    # whenever the expansion claims zero, sympy agrees
    (x, sx), (y, sy) = a, b
    e = x * y - y * x + x - y
    if is_real(e) and routes.formal_zero(e):
        assert sympy_sign(sx - sy) == 0


# -- eager balls and the cost of decisions ----------------------------------------------------


def _ball_text(x):
    from exactstreet.numbers.algebraic.real import eval_ball

    b = eval_ball(x, 64)
    return (b.mid().str(30, radius=False), b.rad().str(5, radius=False))


@settings(max_examples=n_examples(40))
@given(st.lists(st.integers(0, 10**6), min_size=6, max_size=6), st.integers(0, 4))
def test_alternatives_eager_balls(ks, shape):
    """Expressions built inside eager_balls() carry the balls eval_ball computes for the same
    expression built outside (so every sign decision, route and precision is the same), on
    generic values and on exact zeros (where the decision goes on past the ball)."""
    from exactstreet.numbers.algebraic.real import eager_balls

    a, b, c, d, e, f = (Q(k + 1, 7 + k % 5) for k in ks)

    def build():
        r, s = sqrt(a) + b, sqrt(c) - d
        x = [r * s - e, (r - s) / (r * r + f), r * (s - r) + s * r - r * s,
             (sqrt(a) + sqrt(b)) ** 2 - a - b - 2 * sqrt(a * b), r / s - e][shape]
        return x

    lazy = build()
    with eager_balls():
        eager = build()
    if not is_real(lazy):
        assert lazy == eager
        return
    assert eager._prec >= 64 and lazy._prec == 0  # built with its ball / still lazy
    assert _ball_text(eager) == _ball_text(lazy)
    assert decide_sign(eager) == decide_sign(lazy)


def test_eager_balls_restore_the_working_precision():
    import flint

    from exactstreet.numbers.algebraic.real import _EAGER, eager_balls

    before = flint.ctx.prec
    with eager_balls():
        assert _EAGER[0] and flint.ctx.prec == 64
        with eager_balls():
            pass
        assert _EAGER[0]
    assert not _EAGER[0] and flint.ctx.prec == before


def test_decision_cost_times_only_what_the_first_ball_leaves():
    from exactstreet.numbers.algebraic.decision import DECISION_COST

    DECISION_COST.reset()
    assert sign(sqrt(2) + sqrt(3) - sqrt(10)) == -1  # the first ball decides: untimed
    assert DECISION_COST.calls == 0
    assert sign(sqrt(8) - 2 * sqrt(2)) == 0  # an exact zero test
    assert DECISION_COST.calls == 1 and DECISION_COST.seconds > 0
    assert list(DECISION_COST.by_route) in (["linear"], ["bound"], ["formal"], ["norm"])
    DECISION_COST.reset()
    assert DECISION_COST.calls == 0 and DECISION_COST.seconds == 0
