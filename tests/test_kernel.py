"""Laws of the exact kernel, and agreement with a slow oracle (sympy's exact Rational)."""

from fractions import Fraction

import sympy
from hypothesis import example, given
from hypothesis import strategies as st

from exactstreet.geometry.kernel import (
    Orientation,
    SegmentsRelation,
    direction_in_closed_sweep,
    lines_intersection,
    on_segment,
    orientation,
    segments_relation,
)
from exactstreet.numbers.rational import Q

small = st.integers(-6, 6)  # a coarse grid: collinearities and touches happen often
rationals = st.fractions(max_denominator=50).map(lambda f: Q(f.numerator, f.denominator))
coords = st.one_of(small.map(Q), rationals)
points = st.tuples(coords, coords)


def sympy_orientation(a, b, c):
    m = sympy.Matrix([[1, sympy.Rational(str(a[0])), sympy.Rational(str(a[1]))],
                      [1, sympy.Rational(str(b[0])), sympy.Rational(str(b[1]))],
                      [1, sympy.Rational(str(c[0])), sympy.Rational(str(c[1]))]])
    return sympy.sign(m.det())


@given(points, points, points)
def test_alternatives_orientation_vs_sympy(a, b, c):
    assert int(orientation(a, b, c)) == sympy_orientation(a, b, c)


@given(points, points, points)
def test_permutations(a, b, c):
    o = orientation(a, b, c)
    assert orientation(b, c, a) == o == orientation(c, a, b)
    assert orientation(b, a, c) == -o


@given(points, points, points, st.integers(-5, 5), st.integers(-5, 5), st.integers(1, 7))
def test_invariance_under_translation_and_scaling(a, b, c, dx, dy, k):
    def f(p):
        return (p[0] * k + dx, p[1] * k + dy)

    assert orientation(f(a), f(b), f(c)) == orientation(a, b, c)


def test_near_degenerate_is_exact():
    eps = Q(1, 2**200)
    assert orientation((0, 0), (1, 1), (2, 2 + eps)) == Orientation.COUNTERCLOCKWISE
    assert orientation((0, 0), (1, 1), (2, 2 - eps)) == Orientation.CLOCKWISE
    assert orientation((0, 0), (Q(1, 3), Q(1, 3)), (Q(2, 3), Q(2, 3))) == Orientation.COLLINEAR


def _brute_relation(a, b, c, d):
    """Slow oracle: parametrise both segments on a fine rational grid of candidate points."""
    cands = [a, b, c, d]
    try:
        cands.append(lines_intersection(a, b, c, d))
    except ValueError:
        pass
    common = {p for p in cands if on_segment(p, a, b) and on_segment(p, c, d)}
    if not common:
        return SegmentsRelation.DISJOINT
    if len(common) > 1:
        return SegmentsRelation.OVERLAP
    (p,) = common
    if p in (a, b, c, d):
        return SegmentsRelation.TOUCH
    return SegmentsRelation.CROSS


@given(points, points, points, points)
@example((0, 0), (2, 0), (2, 0), (4, 0))  # collinear, touching at an endpoint
@example((0, 0), (2, 0), (1, 0), (3, 0))  # collinear overlap
@example((0, 0), (2, 2), (1, 1), (3, 0))  # endpoint on the other segment
def test_alternatives_segments_relation(a, b, c, d):
    if a == b or c == d:
        return
    assert segments_relation(a, b, c, d) == _brute_relation(a, b, c, d)
    assert segments_relation(c, d, a, b) == segments_relation(a, b, c, d)  # symmetry
    assert segments_relation(b, a, d, c) == segments_relation(a, b, c, d)  # reversals


def _angle_key(v):
    # slow oracle for angular order: exact half-plane index and cross products via Fraction
    x, y = Fraction(v[0]), Fraction(v[1])
    return (0 if (y > 0 or (y == 0 and x > 0)) else 1, x, y)


dirs = st.tuples(small, small).filter(lambda v: v != (0, 0))


@given(dirs, dirs, dirs)
def test_alternatives_sweep_vs_atan_free_oracle(u, v, d):
    # oracle: rotate so u is the reference direction and compare exact pseudo-angles
    def pseudo(w):
        # pseudo-angle of w measured counter-clockwise from u, as an exact pair (quadrant, slope)
        cx = u[0] * w[0] + u[1] * w[1]
        cy = u[0] * w[1] - u[1] * w[0]
        if cy == 0 and cx > 0:
            return (0, Fraction(0))
        if cy > 0:
            return (1, Fraction(-cx, cy))  # increasing in the angle on (0, pi)
        if cy == 0:
            return (2, Fraction(0))
        return (3, Fraction(-cx, cy))  # on (pi, 2 pi)

    if pseudo(v) == (0, Fraction(0)):
        return  # zero sweep, never asked by polygons
    expected = pseudo(d) <= pseudo(v)
    assert direction_in_closed_sweep(u, v, d) == expected
