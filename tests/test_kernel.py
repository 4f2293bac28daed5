"""Laws of the exact kernel, and agreement with a slow oracle (sympy's exact Rational)."""

from fractions import Fraction

import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.orientation_reference import (
    orientation_algebraic_reference,
    orientation_rational_reference,
    orientation_reference,
)

from exactstreet.geometry.kernel import (
    Orientation,
    SegmentsRelation,
    direction_in_closed_sweep,
    lines_intersection,
    on_segment,
    orientation,
    segments_relation,
)
from exactstreet.numbers.algebraic import is_real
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


# -- the one orientation predicate against the two it replaced (issue 19) -----------------------

# near-degenerate and extreme rational triples: the filter's bound is what decides these
_huge = st.fractions(min_value=-(2**100), max_value=2**100, max_denominator=2**60)
near_line = st.builds(
    lambda a, b, s, e: ((a, b), (a + s, b + s * 3), (a + 2 * s, b + 6 * s + e)),
    _huge, _huge,
    st.fractions(min_value=Fraction(1, 2**30), max_value=2**60, max_denominator=2**30),
    st.sampled_from([Fraction(0), Fraction(1, 2**100), Fraction(-1, 2**80), Fraction(1, 3),
                     Fraction(-1, 2**52), Fraction(1, 2**40)]))
#: outside range (R) of docs/filters.md (overflow, underflow to 0.0, below 2**-250): no filter
out_of_range = st.sampled_from([Fraction(2**1100), Fraction(1, 2**1100), Fraction(3, 2**260),
                                Fraction(-(2**300) - 1, 7)])


def _walk_stops():
    """Stops of walks on bundled examples: Real points (towers of square roots after metric
    steps), with the polygon's vertices, so triples mix both kinds."""
    import json

    from exactstreet.geometry.polygon import Polygon
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate
    from exactstreet.streets.examples import load
    from exactstreet.streets.street import Street

    out = []
    for name in ("funnel", "wide-funnel", "zigzag"):
        d = json.loads(load(name))
        P = Polygon.from_points([tuple(Q(c) for c in v) for v in d["vertices"]])
        w = simulate(Street.from_input(P, d["s"], d["t"]), FunnelStrategy("oracle"), oracle=True)
        out.append((list(P.vertices), list(w.path)))
    return out


_STOPS = []


def walk_stops():
    if not _STOPS:
        _STOPS.extend(_walk_stops())
    return _STOPS


@given(points, points, points)
@example((0, 0), (1, 1), (2, 2))  # collinear
@example((0, 0), (0, 0), (1, 5))  # coinciding points
@example((Q(1, 3), Q(1, 3)), (Q(2, 3), Q(2, 3)), (1, 1))  # collinear, not dyadic
def test_alternatives_orientation(a, b, c):
    assert orientation(a, b, c) == orientation_rational_reference(a, b, c)
    assert orientation(a, b, c) == orientation_algebraic_reference(a, b, c)


@given(near_line, st.permutations(range(3)))
@example(((Fraction(2**127 - 1), Fraction(1, 3)), (Fraction(-(2**127) + 1, 7), Fraction(5)),
          (Fraction(1, 2**127), Fraction(2**126, 3))), [0, 1, 2])
# collinear (all on the line through 0 along (dx, dy)) and spread over [-M, M]: the float
# determinant is 9.4 u M^2 off, above a bound ten times too small (6.4 u M^2), below Lemma 1's
@example(((Fraction(-3569312578335625489, 877658), Fraction(-3301559459636109158, 812521)),
          (Fraction(2768569425199232931172251, 868904239108),
           Fraction(1280442154450942396692561, 402208457773)),
          (Fraction(3569312578335625489, 2632974), Fraction(3301559459636109158, 2437563))),
         [0, 1, 2])
def test_alternatives_orientation_near_degenerate(tri, perm):
    a, b, c = (tri[i] for i in perm)
    assert orientation(a, b, c) == orientation_rational_reference(a, b, c)


@given(points, points, out_of_range, st.integers(0, 5))
def test_alternatives_orientation_out_of_range(a, b, x, k):
    c = [(x, b[1]), (b[0], x), (x, x)][k % 3]
    tri = [(a, b, c), (c, a, b), (b, c, a)][k // 2 % 3]
    assert orientation(*tri) == orientation_rational_reference(*tri)


@settings(max_examples=n_examples(60), deadline=None)
@given(st.data())
def test_alternatives_orientation_at_walk_stops(data):
    """Algebraic points from real walks, on edges and lines through vertices included."""
    from exactstreet.numbers.algebraic import point_toward

    V, path = data.draw(st.sampled_from(walk_stops()))
    pool = V + path
    a, b = data.draw(st.sampled_from(pool)), data.draw(st.sampled_from(pool))
    kind = data.draw(st.sampled_from(["any", "on-line", "on-edge"]))
    if kind == "any" or a == b:
        c = data.draw(st.sampled_from(pool))
    elif kind == "on-line":  # a point built on the line ab: collinear by construction
        c = point_toward(a, b, data.draw(st.sampled_from([Q(1, 3), Q(2), Q(7, 2)])))
    else:  # a point on a polygon edge, at an irrational distance from its end
        i = data.draw(st.integers(0, len(V) - 1))
        a, b = V[i], V[(i + 1) % len(V)]
        c = point_toward(a, b, data.draw(st.sampled_from([Q(1, 2), Q(1)])))
    for t in ((a, b, c), (b, c, a), (c, b, a)):
        assert orientation(*t) == orientation_reference(*t)
        assert orientation(*t) == orientation_algebraic_reference(*t)
    if kind != "any" and a != b:
        assert orientation(a, b, c) == Orientation.COLLINEAR


def test_orientation_at_walk_stops_meets_reals():
    # the walks do reach irrational stops, so the test above exercises the Real branch
    assert any(is_real(x) for _, path in walk_stops() for p in path for x in p)



