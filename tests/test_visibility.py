"""Closed visibility: hand-checked regions, the sweep against brute force, and laws."""

from fractions import Fraction as F

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.visibility_ref import (
    any_polygon,
    critical_rays_ref,
    locate_ref,
    query_points,
    region_contains_ref,
    region_ref,
    segment_in_polygon_ref,
    spike_polygons,
)

from exactstreet.errors import InputError
from exactstreet.polygon import Location, Polygon
from exactstreet.visibility import Side, is_visible, visibility_polygon

L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
# CGAL's test_simple_polygon_6 shape: two spikes whose tips (3, 2), (4, 2) lie on one line
SPIKES = [(0, 0), (3, 0), (4, 2), (5, 0), (5, 4), (4, 4), (3, 2), (2, 4), (0, 4)]
SLOW = settings(max_examples=n_examples(80), suppress_health_check=[HealthCheck.filter_too_much,
                                                        HealthCheck.too_slow])


def ints(points):
    return [(int(x), int(y)) if x.denominator == 1 and y.denominator == 1 else (x, y)
            for x, y in points]


@pytest.mark.parametrize(
    ("q", "expected"),
    [
        ((1, 1), L_SHAPE),  # sees all
        ((3, 1), [(0, 0), (4, 0), (4, 2), (2, 2), (0, 4)]),  # window (2,2)-(0,4)
        ((2, 2), L_SHAPE),  # at the reflex vertex: a 270-degree cone, sees all
        ((0, 2), L_SHAPE),  # on an edge, on the inflection ray of (2, 2): q itself is straight
        ((4, 1), [(0, 0), (4, 0), (4, 2), (2, 2), (0, 3)]),  # on an edge: window to (0, 3)
        ((4, 0), [(0, 0), (4, 0), (4, 2), (2, 2), (0, 4)]),  # at a convex vertex: diagonal
        ((1, 3), [(0, 0), (4, 0), (2, 2), (2, 4), (0, 4)]),  # window (2,2)-(4,0)
    ],
)
def test_l_shape_by_hand(q, expected):
    V = visibility_polygon(Polygon.from_points(L_SHAPE), q)
    assert ints(V.boundary) == expected


def test_l_shape_windows_and_location():
    P = Polygon.from_points(L_SHAPE)
    V = visibility_polygon(P, (4, 1))
    assert V.location == Location.BOUNDARY
    assert [(ints([w.point])[0], ints([w.exit])[0], w.side) for w in V.windows] == [
        ((2, 2), (0, 3), Side.RIGHT)]
    # on the diagonal through (2, 2) both arms' ends are corners: the window is the diagonal
    W = visibility_polygon(P, (3, 1))
    assert [(w.vertex, ints([w.exit])[0]) for w in W.windows] == [(3, (0, 4))]


def test_needle_and_collinear_spike_tips():
    P = Polygon.from_points(SPIKES)
    V = visibility_polygon(P, (1, 2), needles=True)
    assert ints(V.boundary) == [(0, 0), (3, 0), (4, 2), (3, 2), (2, 4), (0, 4)]
    assert [tuple(ints(s)) for s in V.needles] == [((4, 2), (5, 2))]
    # both tips are windows, ending at the same exit; opposite sides (a separating bitangent)
    assert [(ints([w.point])[0], ints([w.exit])[0], w.side) for w in V.windows] == [
        ((3, 2), (5, 2), Side.LEFT), ((4, 2), (5, 2), Side.RIGHT)]
    assert visibility_polygon(P, (1, 2)).needles is None
    with pytest.raises(ValueError, match="needles were not computed"):
        visibility_polygon(P, (1, 2)).segments()


def test_needle_from_a_vertex_along_its_edge():
    # a rectangle with a notch hanging below its bottom edge.  From vertex (0, 0) the ray along
    # y = 0 crosses the notch's mouth, grazes the reflex corners (2, 0) and (4, 0) and runs along
    # the edge to (6, 0): no needle, because the sector above it reaches (6, 0) as well
    pts = [(0, 0), (2, 0), (2, -2), (4, -2), (4, 0), (6, 0), (6, 3), (0, 3)]
    P = Polygon.from_points(pts)
    V = visibility_polygon(P, (0, 0), needles=True)
    assert ints(V.boundary) == [(0, 0), (6, 0), (6, 3), (0, 3)]
    assert V.needles == ()
    V = visibility_polygon(P, (3, -1), needles=True)
    # from inside the notch: the notch, and through its mouth windows to (0, 2) and (6, 2)
    assert ints(V.boundary) == [(0, 2), (2, 0), (2, -2), (4, -2), (4, 0), (6, 2), (6, 3), (0, 3)]
    assert [ints([w.exit])[0] for w in V.windows] == [(6, 2), (0, 2)]
    assert V.needles == ()


@pytest.mark.parametrize(("p", "q", "seen"), [
    ((0, 0), (4, 2), True),   # diagonal touching (4, 2)?  no: straight through the bottom arm
    ((0, 4), (4, 0), True),   # grazes the reflex vertex (2, 2)
    ((0, 2), (4, 2), True),   # runs along the edge (2,2)-(4,2)
    ((2, 4), (4, 2), False),  # crosses the exterior quadrant
    ((2, 2), (2, 2), True),   # a point sees itself
    ((1, 3), (3, 1), True),
    ((1, 3), (3, "3/2"), False),
    (("1/2", "7/2"), ("7/2", "1/2"), True),
])
def test_is_visible_by_hand(p, q, seen):
    P = Polygon.from_points(L_SHAPE)
    assert is_visible(P, p, q) is seen
    assert is_visible(P, q, p) is seen


def test_points_outside_are_named():
    P = Polygon.from_points(L_SHAPE)
    with pytest.raises(InputError, match=r"q \(3, 3\) lies outside the polygon"):
        visibility_polygon(P, (3, 3))
    with pytest.raises(InputError, match=r"p \(5, 0\) lies outside"):
        is_visible(P, (5, 0), (1, 1))
    with pytest.raises(InputError, match=r"q \(-1/2, 1\) lies outside"):
        is_visible(P, (1, 1), ("-1/2", 1))
    with pytest.raises(InputError, match="float"):
        visibility_polygon(P, (0.5, 1))


# -- against the brute-force reference --------------------------------------------------------


@st.composite
def instances(draw):
    P = draw(any_polygon())
    return P, draw(query_points(P))


def _rays_as_tuples(V):
    return [(r.direction, r.vertices, r.before, r.after, r.exit) for r in V.rays]


@SLOW
@given(instances())
@example((Polygon.from_points(SPIKES), (1, 2)))
@example((Polygon.from_points(SPIKES), (4, 2)))  # at a reflex spike tip
@example((Polygon.from_points(L_SHAPE), (0, 2)))  # on an inflection ray, on an edge
def test_alternatives_sweep_records(inst):
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    assert _rays_as_tuples(V) == critical_rays_ref(P.vertices, q)


@st.composite
def spike_instances(draw):
    """Spike corridors queried on lines through two vertices: aimed at needles."""
    P = draw(spike_polygons())
    return P, draw(query_points(P, kinds=("bitangent", "collinear")))


@SLOW
@given(st.one_of(instances(), spike_instances()))
def test_alternatives_region(inst):
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    cycle, needles = region_ref(P.vertices, q)
    assert V.boundary == cycle
    assert list(V.needles) == needles


@settings(max_examples=n_examples(15), suppress_health_check=[HealthCheck.filter_too_much,
                                                  HealthCheck.too_slow])
@given(instances(), st.data())
def test_region_is_the_closed_visibility_region(inst, data):
    """A point is in the region plus needles iff the segment to it lies in P (brute force)."""
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    samples = list(P.vertices)
    samples += [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in V.segments()]
    for _ in range(6):
        samples.append(data.draw(query_points(P, kinds=("interior", "edge", "collinear"))))
    for x in samples:
        assert region_contains_ref(V.boundary, V.needles, x) == segment_in_polygon_ref(
            P.vertices, q, x), x


@SLOW
@given(st.data())
def test_alternatives_is_visible(data):
    P = data.draw(any_polygon())
    p = data.draw(query_points(P))
    q = data.draw(query_points(P))
    seen = is_visible(P, p, q)
    assert seen == segment_in_polygon_ref(P.vertices, p, q)
    assert seen == is_visible(P, q, p)  # symmetry
    if hasattr(P, "contains_segment"):  # the polygon module's own reference, when present
        assert seen == P.contains_segment(p, q)


# -- laws ----------------------------------------------------------------------------------


@settings(max_examples=n_examples(40), suppress_health_check=[HealthCheck.filter_too_much])
@given(instances(), st.integers(0, 50), st.booleans())
def test_relabelling_and_reversal(inst, shift, reverse):
    """The region depends on the point set, not on where the input cycle starts or its
    orientation."""
    P, q = inst
    pts = list(P.vertices)
    k = shift % len(pts)
    pts = pts[k:] + pts[:k]
    if reverse:
        pts.reverse()
    Q2 = Polygon.from_points(pts)
    a = visibility_polygon(P, q, needles=True)
    b = visibility_polygon(Q2, q, needles=True)
    assert a.boundary == b.boundary
    assert sorted(a.needles) == sorted(b.needles)
    assert sorted(w.point for w in a.windows) == sorted(w.point for w in b.windows)


@settings(max_examples=n_examples(30), suppress_health_check=[HealthCheck.filter_too_much])
@given(instances(), st.sampled_from([(F(1, 3), F(-2)), (F(7), F(5, 2))]))
def test_translation(inst, t):
    P, q = inst
    Pt = Polygon.from_points([(x + t[0], y + t[1]) for x, y in P.vertices])
    a = visibility_polygon(P, q)
    b = visibility_polygon(Pt, (q[0] + t[0], q[1] + t[1]))
    assert [(x + t[0], y + t[1]) for x, y in a.boundary] == list(b.boundary)


@settings(max_examples=n_examples(40), suppress_health_check=[HealthCheck.filter_too_much])
@given(instances())
def test_boundary_is_ccw_star_shaped_and_query_on_or_inside(inst):
    P, q = inst
    V = visibility_polygon(P, q)
    cyc = V.boundary
    k = len(cyc)
    area2 = sum(cyc[i][0] * cyc[(i + 1) % k][1] - cyc[(i + 1) % k][0] * cyc[i][1]
                for i in range(k))
    assert area2 > 0
    assert locate_ref(cyc, q) != "exterior"
    assert (locate_ref(cyc, q) == "boundary") == (V.location == Location.BOUNDARY)
