"""Closed visibility: hand-checked regions, the sweep against brute force, and laws."""

from fractions import Fraction as F

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.visibility_reference import (
    any_polygon,
    critical_rays_reference,
    locate_reference,
    query_points,
    region_contains_reference,
    region_reference,
    segment_in_polygon_reference,
    spike_polygons,
    visibility_polygon_reference,
)

from exactstreet.errors import InputError
from exactstreet.geometry import visibility as vis_module
from exactstreet.geometry.polygon import Location, Polygon
from exactstreet.geometry.visibility import Side, is_visible, visibility_polygon, windows_of
from exactstreet.numbers.rational import Q

L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
# CGAL's test_simple_polygon_6 shape: two spikes whose tips (3, 2), (4, 2) lie on one line
SPIKES = [(0, 0), (3, 0), (4, 2), (5, 0), (5, 4), (4, 4), (3, 2), (2, 4), (0, 4)]
# the reference comparisons: 25 instances in the default run, 80 with EXACTSTREET_SLOW=1
MANY = settings(max_examples=n_examples(25, full=80),
                suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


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


@MANY
@given(instances())
@example((Polygon.from_points(SPIKES), (1, 2)))
@example((Polygon.from_points(SPIKES), (4, 2)))  # at a reflex spike tip
@example((Polygon.from_points(L_SHAPE), (0, 2)))  # on an inflection ray, on an edge
def test_alternatives_sweep_records(inst):
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    assert _rays_as_tuples(V) == critical_rays_reference(P.vertices, q)


@st.composite
def spike_instances(draw):
    """Spike corridors queried on lines through two vertices: aimed at needles."""
    P = draw(spike_polygons())
    return P, draw(query_points(P, kinds=("bitangent", "collinear")))


@MANY
@given(st.one_of(instances(), spike_instances()))
def test_alternatives_region(inst):
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    cycle, needles = region_reference(P.vertices, q)
    assert V.boundary == cycle
    assert list(V.needles) == needles


@settings(max_examples=n_examples(6, full=15),
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(instances(), st.data())
def test_alternatives_region_contains(inst, data):
    """A point is in the region plus needles iff the segment to it lies in P (brute force)."""
    P, q = inst
    V = visibility_polygon(P, q, needles=True)
    samples = list(P.vertices)
    samples += [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in V.segments()]
    for _ in range(6):
        samples.append(data.draw(query_points(P, kinds=("interior", "edge", "collinear"))))
    for x in samples:
        assert region_contains_reference(V.boundary, V.needles, x) == segment_in_polygon_reference(
            P.vertices, q, x), x


@MANY
@given(st.data())
def test_alternatives_is_visible(data):
    P = data.draw(any_polygon())
    p = data.draw(query_points(P))
    q = data.draw(query_points(P))
    seen = is_visible(P, p, q)
    assert seen == segment_in_polygon_reference(P.vertices, p, q)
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
    assert locate_reference(cyc, q) != "exterior"
    assert (locate_reference(cyc, q) == "boundary") == (V.location == Location.BOUNDARY)


# -- the expansion over a triangulation against today's sweep ---------------------------------


def _same_as_sweep(P, q) -> None:
    """Region, windows and needles of the fast path equal those of the full sweep, and the
    gap sensor's windows too (the records ``rays`` differ: the fast path has no directions of
    hidden vertices)."""
    want = visibility_polygon_reference(P, q)
    vis_module._LAST[0] = None
    assert windows_of(P, q)[2] == want.windows  # its own sweep (no limits)
    got = visibility_polygon(P, q, needles=True)
    assert got.boundary == want.boundary
    assert got.windows == want.windows
    assert got.needles == want.needles
    assert got.location == want.location
    assert windows_of(P, q)[2] == want.windows  # the region's records, reused


class _Forced:
    """Send every polygon through the expansion (its answer must not depend on size)."""

    def __enter__(self):
        self.old = vis_module.FAST_VISIBILITY_THRESHOLD
        vis_module.FAST_VISIBILITY_THRESHOLD = 3

    def __exit__(self, *exc):
        vis_module.FAST_VISIBILITY_THRESHOLD = self.old


@MANY
@given(st.one_of(instances(), spike_instances()))
@example((Polygon.from_points(SPIKES), (1, 2)))
@example((Polygon.from_points(SPIKES), (F(7, 2), 3)))  # on the line of the two spike tips
@example((Polygon.from_points(L_SHAPE), (1, 1)))  # on the line through two vertices
def test_alternatives_expansion(inst):
    """Queries at vertices, on edges, inside, collinear with two vertices, on inflection and
    bitangent lines (query_points), on stars, zig-zags, combs, spirals and spike corridors,
    sheared; the fast path forced on."""
    P, q = inst
    with _Forced():
        _same_as_sweep(P, (Q(q[0]), Q(q[1])))
        cycle, needles = region_reference(P.vertices, q)
        assert visibility_polygon(P, q, needles=True).boundary == cycle


def _diagonal_midpoints(P):
    from exactstreet.geometry.triangulation import triangulation

    T = triangulation(P)
    V = P.vertices
    out = []
    for t, (tri, nb) in enumerate(zip(T.tris, T.nbrs, strict=True)):
        for j in range(3):
            if nb[j] > t:
                a, b = V[tri[j]], V[tri[(j + 1) % 3]]
                out.append(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
    return out


@settings(max_examples=n_examples(30), suppress_health_check=[HealthCheck.filter_too_much,
                                                  HealthCheck.too_slow])
@given(any_polygon())
def test_alternatives_expansion_from_diagonals(P):
    """A query on a diagonal of the triangulation starts in both of its triangles."""
    with _Forced():
        for q in _diagonal_midpoints(P)[:6]:
            _same_as_sweep(P, q)


def _bench_families(n):
    import random
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from bench_visibility import comb, star, zigzag

    return {"star": star(n, random.Random(3)), "comb": comb(n), "zigzag": zigzag(n)}


@pytest.mark.parametrize("family", ["star", "comb", "zigzag"])
def test_alternatives_expansion_on_large_degenerate_queries(family):
    """The benchmark families at 160 vertices (above the threshold, no forcing), queried at
    their benchmark point, at diagonal midpoints, on lines through two vertices (the comb's
    tooth walls, the star's spike directions) and at vertices and on edges (the sweep)."""
    pts, q0 = _bench_families(160)[family]
    P = Polygon.from_points(pts)
    V = P.vertices
    queries = [(Q(q0[0]), Q(q0[1]))] + _diagonal_midpoints(P)[::17]
    for k in range(0, P.n, 23):  # collinear with vertex k and the benchmark point
        a = V[k]
        for lam in (Q(1, 3), Q(2, 3), Q(1, 2)):
            queries.append((a[0] + lam * (q0[0] - a[0]), a[1] + lam * (q0[1] - a[1])))
    queries += [V[5], ((V[7][0] + V[8][0]) / 2, (V[7][1] + V[8][1]) / 2)]
    for q in queries:
        if locate_reference(V, q) != "exterior":
            _same_as_sweep(P, q)


def test_triangulation_certificate_rejects_broken_triangulations():
    """The exact check of a triangulation fails on each kind of defect (it is what makes the
    ear clipping's output trusted)."""
    from exactstreet.geometry.triangulation import _ear_clip, check_triangulation, triangulation

    P = Polygon.from_points(SPIKES)
    good = _ear_clip(P)
    check_triangulation(P, good)
    assert len(triangulation(P).tris) == P.n - 2
    a, b, c = good[0]
    broken = {
        "reversed": [(a, c, b)] + good[1:],
        "missing": good[1:],
        "duplicated": good[:1] + good[:-1],
        "wrong fan": [(a, b, c)] + [(x, z, y) if i == 1 else (x, y, z)
                                    for i, (x, y, z) in enumerate(good[1:], 1)],
    }
    for name, tris in broken.items():
        with pytest.raises(AssertionError):
            check_triangulation(P, tris)
        assert name


# -- the integer-frame sweep against the generic sweep ----------------------------------------

# a notch [3, 4] x [1, 4] cut from the top, its left wall through the straight vertex (3, 2)
NOTCH_FLAT = [(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (3, 1), (3, 2), (3, 4), (0, 4)]


def _same_records(P, q) -> None:
    """:func:`_sweep_int` against the generic :func:`_sweep` on the same edge sets (the
    expansion's, and every edge): the same records ray by ray (directions, vertices, limits,
    exits), and the windows and needles it computes on its integers equal those assembled
    from the records; then the public results of both paths."""
    qq = (Q(q[0]), Q(q[1]))
    if locate_reference(P.vertices, qq) != "interior":
        return
    frame = vis_module._Frame(P, qq)
    found = vis_module._candidate_edges(P, qq, frame)
    for edges in (found, list(range(P.n))):
        want = vis_module._sweep(P, qq, None, edges=edges)
        rays, wins, ndl = vis_module._sweep_int(P, qq, edges, frame, needles=True)
        assert rays == want
        assert wins == vis_module._windows(P, qq, want)
        assert ndl == vis_module._needles(qq, want)
        bare, wins2, _ = vis_module._sweep_int(P, qq, edges, frame, limits=False)
        assert wins2 == wins
        assert [(r.vertices, r.exit, r.exit_vertex) for r in bare] == [
            (r.vertices, r.exit, r.exit_vertex) for r in want]
    with _Forced():
        got = visibility_polygon(P, qq, needles=True)
        vis_module.INTEGER_SWEEP = False
        try:
            vis_module._LAST[0] = None
            ref = visibility_polygon(P, qq, needles=True)
        finally:
            vis_module.INTEGER_SWEEP = True
        assert (got.boundary, got.windows, got.needles) == (ref.boundary, ref.windows,
                                                            ref.needles)


@MANY
@given(st.one_of(instances(), spike_instances()))
@example((Polygon.from_points(SPIKES), (1, 2)))  # on the line of two spike tips: needles
@example((Polygon.from_points(SPIKES), (F(7, 2), 3)))
@example((Polygon.from_points(L_SHAPE), (1, 1)))  # on the line through two vertices
@example((Polygon.from_points(L_SHAPE), (3, 1)))  # on the diagonal through the reflex vertex
@example((Polygon.from_points([(0, 0), (2, 0), (4, 0), (4, 4), (2, 2), (0, 4)]),
          (F(1, 2), F(1, 2))))  # a straight vertex, collinear with q and the reflex vertex
@example((Polygon.from_points(NOTCH_FLAT), (3, F(1, 2))))  # graze along edges, flat vertex
@example((Polygon.from_points(NOTCH_FLAT), (F(7, 2), F(1, 2))))
def test_alternatives_integer_sweep(inst):
    """Stars, zig-zags, combs, spirals and spike corridors, sheared (rational vertices: a
    frame denominator above 1), queried inside, collinear with two vertices, on inflection and
    bitangent lines (query_points; boundary queries do not take this path)."""
    _same_records(*inst)


@pytest.mark.parametrize("family", ["star", "comb", "zigzag"])
def test_alternatives_integer_sweep_on_bench_families(family):
    """The benchmark families at 160 vertices, at their point, at diagonal midpoints and on
    lines through a vertex and the benchmark point."""
    pts, q0 = _bench_families(160)[family]
    P = Polygon.from_points(pts)
    V = P.vertices
    queries = [(Q(q0[0]), Q(q0[1]))] + _diagonal_midpoints(P)[::29]
    for k in range(0, P.n, 37):
        a = V[k]
        for lam in (Q(1, 3), Q(1, 2)):
            queries.append((a[0] + lam * (q0[0] - a[0]), a[1] + lam * (q0[1] - a[1])))
    for q in queries:
        _same_records(P, q)


def test_integer_frame_gives_way_to_many_denominators():
    """A polygon whose vertices have many distinct prime denominators (their lcm above
    FRAME_MAX_BITS) takes the generic sweep on the expansion's edges: the same answer."""
    primes = [p for p in range(3, 400) if all(p % d for d in range(2, int(p ** 0.5) + 1))]
    k = len(primes)  # a convex polygon with one vertex per prime denominator, and its centre
    import math as _m

    pts = []
    for i, p in enumerate(primes):
        ang = 2 * _m.pi * i / k
        pts.append((F(round(1000 * _m.cos(ang) * p), p), F(round(1000 * _m.sin(ang) * p), p)))
    P = Polygon.from_points(pts)
    q = (Q(1, 3), Q(1, 5))
    assert vis_module._Frame(P, q).L.bit_length() > vis_module.FRAME_MAX_BITS
    got = visibility_polygon(P, q, needles=True)
    vis_module.INTEGER_SWEEP = False
    try:
        ref = visibility_polygon(P, q, needles=True)
    finally:
        vis_module.INTEGER_SWEEP = True
    assert (got.boundary, got.windows, got.needles) == (ref.boundary, ref.windows, ref.needles)
    _same_records(P, q)  # and the integer sweep itself, called directly, agrees
