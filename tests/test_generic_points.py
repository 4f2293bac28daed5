"""Visibility, the gap sensor and ground truth at query points with algebraic coordinates.

Laws: a rational point written as an algebraic expression reads the same as the rational point
(`test_disguised_rational_reads_the_same`); an irrational point reads the same as the rational
points of its cell of the critical-line arrangement (`test_irrational_point_reads_as_its_cell`,
`test_metric_step_reads_as_a_nearby_rational`); the fast sensor agrees with the brute-force
reference run on algebraic numbers (`test_alternatives_gaps_at_real_points`)."""

from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference import visibility_reference
from reference.visibility_reference import any_polygon, query_points

from exactstreet.errors import InputError
from exactstreet.geometry.critical import critical_lines
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.visibility import is_visible, visibility_polygon
from exactstreet.numbers.algebraic import Real, enclosure, is_real, point_toward, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.robot.events import _meet
from exactstreet.robot.gaps import sense_gaps
from exactstreet.robot.groundtruth import ground_truth
from exactstreet.streets.street import Street
from exactstreet.testing import streets

SETTINGS = settings(max_examples=n_examples(25), suppress_health_check=[HealthCheck.filter_too_much,
                                                            HealthCheck.too_slow])
L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
#: A 10 x 10 room with one rectangular notch in the floor, (4, 0)-(4, -3)-(6, -3)-(6, 0).
NOTCH = [(0, 0), (4, 0), (4, -3), (6, -3), (6, 0), (10, 0), (10, 10), (0, 10)]
R2 = sqrt(2)


def disguise(x):
    """``x`` as an algebraic expression of equal value that is not a rational leaf."""
    return (Q(x) + R2) - R2 if Q(x) >= 0 else (Q(x) * R2) / R2


def reading_key(R):
    return (R.location, R.cyclic, R.target_visible,
            [(g.vertex, g.label, g.ray, g.collinear, g.window) for g in R.gaps])


def test_disguise_is_not_a_leaf():
    x = disguise(Q(3, 2))
    assert is_real(x) and not x.is_rational() and x == Q(3, 2)


@SETTINGS
@given(st.data())
def test_disguised_rational_reads_the_same(data):
    P = data.draw(any_polygon())
    p = data.draw(query_points(P))
    q = (disguise(p[0]), disguise(p[1]))
    a, b = sense_gaps(P, p), sense_gaps(P, q)
    assert reading_key(a) == reading_key(b)
    va, vb = visibility_polygon(P, p, needles=True), visibility_polygon(P, q, needles=True)
    assert va.boundary == vb.boundary and va.needles == vb.needles
    assert va.windows == vb.windows
    for k in range(P.n):
        assert is_visible(P, p, P.vertices[k]) == is_visible(P, q, P.vertices[k])


@settings(max_examples=n_examples(15), suppress_health_check=[HealthCheck.too_slow])
@given(streets(max_vertices=12), st.data())
def test_disguised_rational_ground_truth(inst, data):
    S = inst.street()
    P = S.polygon
    k = data.draw(st.integers(0, P.n - 1))
    a, b = P.vertices[k], P.vertices[(k + 1) % P.n]
    p = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    q = (disguise(p[0]), disguise(p[1]))
    g1, g2 = ground_truth(S, p), ground_truth(S, q)
    assert (g1.target_visible, g1.target_gap, g1.v_l, g1.v_r) == (
        g2.target_visible, g2.target_gap, g2.v_l, g2.v_r)
    assert [(x.gap.vertex, x.cut, x.hidden) for x in g1.pockets] == [
        (x.gap.vertex, x.cut, x.hidden) for x in g2.pockets]


# -- irrational points, cell by cell ----------------------------------------------------------

# Cells of the notch room, by reasoning: the notch's reflex corners are (4, 0) and (6, 0); their
# inflection rays are the vertical lines x = 4 and x = 6 above the floor, and the floor line
# y = 0 (the rays of the notch walls run along the floor).  Left of x = 4 the corner (6, 0)
# hides the notch's right wall (an R gap... seen from the left, the pocket is to the right of
# the ray), between the lines the robot looks into the notch from above, right of x = 6 the
# corner (4, 0) hides it.
CELLS = [
    # (irrational point, rational point of the same cell)
    ((1 + R2, 5 + R2), (Q(5, 2), Q(13, 2))),            # left of x = 4
    ((5 + R2 / 4, 7 - R2), (Q(5), Q(6))),                # between x = 4 and x = 6
    ((6 + R2 / 2, sqrt(3)), (Q(7), Q(2))),               # right of x = 6
    ((5 - R2 / 4, -1 - R2), (Q(5), Q(-2))),              # inside the notch
]


@pytest.mark.parametrize(("x", "r"), CELLS)
def test_irrational_point_reads_as_its_cell(x, r):
    P = Polygon.from_points(NOTCH)
    a, b = sense_gaps(P, x), sense_gaps(P, r)
    assert [(g.vertex, g.label, g.collinear) for g in a.gaps] == [
        (g.vertex, g.label, g.collinear) for g in b.gaps]


def test_irrational_point_on_an_inflection_ray():
    # x = 6 exactly, y irrational: on the inflection ray of (6, 0), where the gap at (6, 0) is
    # still seen (closed side), as at the rational point (6, 5)
    P = Polygon.from_points(NOTCH)
    x = (Q(6), 5 + sqrt(3) / 7)
    assert [(g.vertex, g.label.value) for g in sense_gaps(P, x).gaps] == [
        (g.vertex, g.label.value) for g in sense_gaps(P, (6, 5)).gaps]
    x2 = ((R2 * 6) / R2, 5 + sqrt(3) / 7)  # the same line written irrationally
    assert [g.vertex for g in sense_gaps(P, x2).gaps] == [g.vertex for g in sense_gaps(P, x).gaps]


def test_point_toward_in_the_l_shape():
    P = Polygon.from_points(L_SHAPE)
    x = point_toward((3, 1), (1, 3), 1)  # (3 - 1/sqrt 2, 1 + 1/sqrt 2): still in the lower arm
    assert [(g.vertex, g.label.value) for g in sense_gaps(P, x).gaps] == [(3, "R")]
    y = point_toward((3, 1), (1, 3), 2 * R2)  # exactly (1, 3), written as an expression
    assert y == (1, 3)
    assert reading_key(sense_gaps(P, y)) == reading_key(sense_gaps(P, (1, 3)))


def _separated(lines, a, b):
    """Whether some critical segment meets the closed segment ``ab`` (then ``a`` and ``b`` may
    lie in different cells)."""
    w = (b[0] - a[0], b[1] - a[1])
    return any(_meet(a, w, 1, c.origin, c.exit.point) is not None for c in lines)


@settings(max_examples=n_examples(20), suppress_health_check=[HealthCheck.too_slow,
                                                  HealthCheck.filter_too_much])
@given(streets(max_vertices=14), st.data())
def test_metric_step_reads_as_a_nearby_rational(inst, data):
    P = inst.polygon()
    V = P.vertices
    k = data.draw(st.integers(0, P.n - 1))
    seen = [j for j in P.reflex_vertices() if j != k and is_visible(P, V[k], V[j])]
    if not seen:
        return
    j = data.draw(st.sampled_from(seen))
    d = Q(data.draw(st.integers(1, 9)), data.draw(st.integers(2, 9)))
    x = point_toward(V[k], V[j], d)
    if P.locate(x).name == "EXTERIOR" or not is_visible(P, V[k], x):
        return  # the step overshoots v and leaves the polygon
    r = tuple(sum(enclosure(c, 40)) / 2 for c in x)  # a rational within 2^-40
    if r == x:
        return  # x is rational itself
    lines = critical_lines(P)
    if _separated(lines, x, r) or P.locate(r) != P.locate(x):
        return  # not provably in one cell: nothing to compare
    a, b = sense_gaps(P, x), sense_gaps(P, r)
    assert [(g.vertex, g.label, g.collinear) for g in a.gaps] == [
        (g.vertex, g.label, g.collinear) for g in b.gaps]


def test_floats_still_refused_and_strings_parsed():
    P = Polygon.from_points(L_SHAPE)
    with pytest.raises(InputError, match="float"):
        sense_gaps(P, (0.5, 1))
    assert reading_key(sense_gaps(P, ("3", "1"))) == reading_key(sense_gaps(P, (3, 1)))
    with pytest.raises(InputError, match="outside"):
        sense_gaps(P, (3 + R2, 3))


# -- the brute-force reference, run on algebraic numbers --------------------------------------


def _generic_f(x):
    return x if is_real(x) else Fraction(int(x.numerator), int(x.denominator))


def _generic_F(x, den=None):
    if is_real(x):
        return x if den is None else x / den
    x = _generic_f(Fraction(x) if isinstance(x, int) else x)  # Real arithmetic may yield mpq
    return x if den is None else x / den


def _generic_contacts(pts, o, d):
    # as the reference's, with an exact sort-and-merge instead of a set (a Real is unhashable)
    cr = visibility_reference._cr
    ts = []
    for v in pts:
        if cr(o, (o[0] + d[0], o[1] + d[1]), v) == 0:
            ts.append(((v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2))
    for a, b in visibility_reference._edges(pts):
        ex, ey = b[0] - a[0], b[1] - a[1]
        den = d[0] * ey - d[1] * ex
        if den == 0:
            continue
        t = ((a[0] - o[0]) * ey - (a[1] - o[1]) * ex) / den
        mu = ((a[0] - o[0]) * d[1] - (a[1] - o[1]) * d[0]) / den
        if 0 <= mu <= 1:
            ts.append(t)
    ts.sort()
    out = []
    for t in ts:
        if not out or t != out[-1]:
            out.append(t)
    return out


@pytest.fixture
def generic_reference(monkeypatch):
    """The reference of ``tests/reference/visibility_reference.py`` made generic: its
    conversions let a Real through and its one set of parameters becomes a sorted list."""
    monkeypatch.setattr(visibility_reference, "_f", _generic_f)
    monkeypatch.setattr(visibility_reference, "F", _generic_F)
    monkeypatch.setattr(visibility_reference, "_contacts_on_line", _generic_contacts)
    return visibility_reference


@pytest.mark.parametrize("shape", ["L", "notch"])
def test_alternatives_gaps_at_real_points(generic_reference, shape):
    pts = L_SHAPE if shape == "L" else NOTCH
    P = Polygon.from_points(pts)
    points = ([point_toward((3, 1), (1, 3), 1), point_toward((Q(1, 2), Q(1, 2)), (2, 2), R2),
               (Q(2), 1 + R2 / 3), ((4 * R2) / R2, 1 + sqrt(3) / 2)]
              if shape == "L" else [c[0] for c in CELLS] + [(Q(6), 5 + sqrt(3) / 7)])
    for p in points:
        R = sense_gaps(P, p)
        ref = generic_reference.gaps_reference(P.vertices, p)
        assert [(g.vertex, g.label.value, g.window[1]) for g in R.gaps] == ref
        rays = generic_reference.critical_rays_reference(P.vertices, p)
        V = visibility_polygon(P, p)
        assert [(r.vertices, r.before, r.after, r.exit) for r in V.rays] == [
            (vs, b, a, e) for _, vs, b, a, e in rays]


def test_reference_is_generic_only_when_patched():
    # without the patch the reference refuses algebraic numbers: the fixture is what makes it
    # generic (documented in docs/events.md)
    with pytest.raises(Exception):  # noqa: B017 - any refusal will do
        visibility_reference.gaps_reference(L_SHAPE, (Real(1) + R2 - R2, Q(1)))


def test_street_of_notch_is_a_street():
    assert Street.from_input(Polygon.from_points(NOTCH), 0, 5)
