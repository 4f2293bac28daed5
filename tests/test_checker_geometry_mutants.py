"""The checker's geometry (exactstreet/checker/geometry.py) against independent references, for
mutmut's fourth run (docs/certificates.md, "Mutation testing") and the geometry run that used
them (docs/mutation/geometry.md: the tests below the first part kill its survivors).

The references here are brute force on small integer grids, written differently from the
checker: segment intersection by solving the two parametric equations exactly, point location
by the winding number of exact quadrant counting, simplicity by pairwise intersection of the
edges' closed segments, orientation by exact arithmetic in Q(sqrt 2), a segment inside by its
boundary contacts and the location of the pieces between them.  Messages are pinned exactly.
"""

import itertools
from fractions import Fraction as F
from pathlib import Path

import pytest

from exactstreet import checker
from exactstreet.checker import geometry as G
from exactstreet.checker import numbers as N

CERTS = Path(__file__).parents[1] / "proofs" / "certificates"


def _pts(vs):
    return [(F(x), F(y)) for x, y in vs]


# -- segment intersection --------------------------------------------------------------------------

def _meet_ref(a, b, c, d):
    """Closed segments ab and cd meet: a + s (b - a) = c + u (d - c), 0 <= s, u <= 1, solved
    exactly; degenerate (parallel) cases by sampling the parameter of one on the other."""
    r = (b[0] - a[0], b[1] - a[1])
    q = (d[0] - c[0], d[1] - c[1])
    den = r[0] * q[1] - r[1] * q[0]
    ca = (c[0] - a[0], c[1] - a[1])
    if den != 0:
        s = F(ca[0] * q[1] - ca[1] * q[0], den)
        u = F(ca[0] * r[1] - ca[1] * r[0], den)
        return 0 <= s <= 1 and 0 <= u <= 1
    if ca[0] * r[1] - ca[1] * r[0] != 0:
        return False  # parallel, not on one line

    def on(p, x, y):  # p on closed segment xy, all collinear
        return min(x[0], y[0]) <= p[0] <= max(x[0], y[0]) and \
            min(x[1], y[1]) <= p[1] <= max(x[1], y[1])
    return on(a, c, d) or on(b, c, d) or on(c, a, b) or on(d, a, b)


def test_segments_meet_exactly_as_the_reference_says():
    grid = [(F(x), F(y)) for x in range(3) for y in range(3)]
    segs = [(p, q) for p, q in itertools.combinations(grid, 2)]
    n = 0
    for (a, b), (c, d) in itertools.combinations(segs, 2):
        assert G._seg_rel_q(a, b, c, d) == _meet_ref(a, b, c, d), (a, b, c, d)
        n += 1
    assert n == 630


# -- simplicity ------------------------------------------------------------------------------------

@pytest.mark.parametrize("verts, why", [
    ([(0, 0), (1, 0)], "v: a polygon needs at least 3 vertices, got 2"),
    ([(0, 0), (2, 0), (2, 2), (0, 0)], "v[3]: repeats vertex 0"),
    ([(0, 0), (2, 0), (2, 2), (2, 0)], "v[3]: repeats vertex 1"),
    ([(0, 0), (1, 1), (2, 2), (3, 3)], "v: zero area: all vertices are collinear"),
    ([(0, 0), (4, 0), (2, 0), (2, 2)], "v[1]: a spike: its two edges overlap"),
    ([(0, 0), (2, 0), (2, 2), (0, 2), (0, 4), (0, 3)], "v[4]: a spike: its two edges overlap"),
    ([(0, 0), (2, 2), (2, 0), (0, 2)], "v: edges 0 and 2 meet: the polygon is not simple"),
    ([(0, 0), (4, 0), (4, 2), (2, 0), (0, 2)],
     "v: edges 0 and 2 meet: the polygon is not simple"),
    ([(0, 0), (4, 0), (4, 4), (0, 4), (2, 4), (2, 2), (0, 2)],
     "v[3]: a spike: its two edges overlap"),
    ([(0, 0), (4, 0), (4, 4), (1, 4), (1, -1)],
     "v: edges 0 and 3 meet: the polygon is not simple"),
    ([(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)],
     "v: edges 0 and 2 meet: the polygon is not simple"),
])
def test_non_simple_polygons_are_named(verts, why):
    with pytest.raises(N.Fail) as e:
        G.check_simple(_pts(verts), "v")
    assert str(e.value) == why


def _simple_ref(vs):
    n = len(vs)
    if n < 3 or len(set(vs)) < n:
        return False
    if all(G.cross_q(vs[0], vs[1], p) == 0 for p in vs[2:]):
        return False
    for i, j in itertools.combinations(range(n), 2):
        a, b, c, d = vs[i], vs[(i + 1) % n], vs[j], vs[(j + 1) % n]
        if j == i + 1 or (i == 0 and j == n - 1):
            # adjacent: they share one vertex and must meet there only (no overlap)
            shared = b if j == i + 1 else a
            other1 = a if j == i + 1 else b
            other2 = d if j == i + 1 else c
            u = (other1[0] - shared[0], other1[1] - shared[1])
            w = (other2[0] - shared[0], other2[1] - shared[1])
            if u[0] * w[1] - u[1] * w[0] == 0 and u[0] * w[0] + u[1] * w[1] > 0:
                return False
            continue
        if _meet_ref(a, b, c, d):
            return False
    return True


def test_simplicity_agrees_with_the_reference_on_all_small_quadrilaterals():
    grid = [(F(x), F(y)) for x in range(3) for y in range(3)]
    seen = 0
    for quad in itertools.permutations(grid, 4):
        if quad[0] != min(quad):
            continue
        vs = list(quad)
        try:
            G.check_simple(vs, "v")
            ok = True
        except N.Fail:
            ok = False
        assert ok == _simple_ref(vs), vs
        seen += 1
    assert seen > 500


# -- the polygon's orientation and reflex vertices -------------------------------------------------

@pytest.mark.parametrize("verts", [
    [(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)],          # counter-clockwise, vertex 3 reflex
    [(0, 4), (2, 1), (4, 4), (4, 0), (0, 0)],          # the same, clockwise (vertex 1 reflex)
])
def test_succ_pred_and_reflex_in_both_orientations(verts):
    P = G.Poly(_pts(verts))
    ccw = verts[0] == (0, 0)
    assert P.ccw is ccw and P.n == 5
    r = 3 if ccw else 1
    assert [P.reflex(i) for i in range(5)] == [i == r for i in range(5)]
    for i in range(5):
        assert P.pred(P.succ(i)) == i
        assert P.succ(i) == ((i + 1) % 5 if ccw else (i - 1) % 5)
        assert P.pred(i) == ((i - 1) % 5 if ccw else (i + 1) % 5)
    # every edge has the interior on its left
    for a, b in P.edges():
        assert b == P.succ(a)
        inside = (F(2), F(1, 2))
        assert G.cross_q(P.v[a], P.v[b], inside) > 0
    assert [P.pts[i].q() for i in range(5)] == P.v


# -- small exact functions -------------------------------------------------------------------------

def test_cross_dot_dist_and_lines():
    a, b, c = (F(1), F(2)), (F(4), F(6)), (F(-1), F(5))
    assert G.cross_q(a, b, c) == 3 * 3 - 4 * (-2)
    A, B, C = G.Pt(*a), G.Pt(*b), G.Pt(*c)
    assert G.dot_pt(A, B, C) == 3 * (-2) + 4 * 3
    assert G.dist(A, B) == 5
    lo, hi = N.enclosure(G.dist(A, C), 40)  # sqrt(13)
    assert lo ** 2 <= 13 <= hi ** 2
    assert G._on_line_q((a, b), (F(7), F(10))) and not G._on_line_q((a, b), (F(7), F(11)))
    assert G.known_on(G.Pt(F(7), F(10)), (a, b))
    r2 = N.sqrt(F(2))
    p = G.Pt(r2, r2, [((F(0), F(0)), (F(1), F(1)))])
    assert G.known_on(p, ((F(-2), F(-2)), (F(5), F(5))))
    assert not G.known_on(p, ((F(0), F(0)), (F(1), F(2))))
    # both points of a construction line must be on the line asked about, not one of them
    assert not G.known_on(p, ((F(1), F(1)), (F(2), F(1))))
    assert not G.known_on(p, ((F(0), F(0)), (F(1), F(0))))
    assert not G.known_on(G.Pt(r2, r2), ((F(0), F(0)), (F(1), F(1))))  # not by construction
    assert G.Pt(F(1), F(2)).rational and not p.rational and not G.Pt(F(1), r2).rational
    assert G._same(p, p) and G._same(G.Pt(*a), G.Pt(*a)) and not G._same(p, G.Pt(r2, r2))
    assert not G._same(G.Pt(*a), G.Pt(*b))


def test_orientation_of_constructed_points():
    r2 = N.sqrt(F(2))
    o, e1 = G.Pt(F(0), F(0)), G.Pt(F(1), F(1))
    on_diag = G.Pt(r2, r2, [((F(0), F(0)), (F(1), F(1)))])
    assert G.orient(o, e1, on_diag, "w") == 0  # zero by construction, no interval
    assert G.orient(o, e1, G.Pt(r2, F(2)), "w") == 1
    assert G.orient(o, e1, G.Pt(F(2), r2), "w") == -1
    assert G.orient(o, G.Pt(F(1), F(0)), G.Pt(F(3), F(2)), "w") == 1  # rational: exact
    assert G.orient(G.Pt(F(3), F(3)), G.Pt(F(1), F(1)), o, "w") == 0
    # built as start + f (vertex - start): on the line of those two points
    s, v = G.Pt(F(0), F(1)), G.Pt(F(3), F(2))
    m = G.Pt(r2, 1 + r2 / 3, [], (s, v))
    assert G.orient(s, v, m, "w") == 0 and G.orient(v, m, s, "w") == 0
    assert G.orient(m, m, v, "w") == 0
    # the same node twice cancels exactly; a true zero of two different nodes is undecided
    assert G.orient(o, e1, G.Pt(r2, r2), "w") == 0
    with pytest.raises(N.CheckUndecided) as e:
        G.orient(o, e1, G.Pt(r2, N.sqrt(F(2))), "the side of x")
    assert str(e.value) == "could not decide the side of x within 4096 bits"


# -- point location and rays -----------------------------------------------------------------------

def _winding_ref(vs, m):
    """1 inside or on the boundary, 0 outside: on-boundary by exact collinearity and box,
    else the winding number of exact quadrant steps."""
    n = len(vs)
    for i in range(n):
        a, b = vs[i], vs[(i + 1) % n]
        if G.cross_q(a, b, m) == 0 and min(a[0], b[0]) <= m[0] <= max(a[0], b[0]) and \
                min(a[1], b[1]) <= m[1] <= max(a[1], b[1]):
            return 1
    wn = 0
    for i in range(n):
        a, b = vs[i], vs[(i + 1) % n]
        if a[1] <= m[1] < b[1] and G.cross_q(a, b, m) > 0:
            wn += 1
        elif b[1] <= m[1] < a[1] and G.cross_q(a, b, m) < 0:
            wn -= 1
    return int(wn != 0)


@pytest.mark.parametrize("verts", [
    [(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)],
    [(0, 4), (2, 1), (4, 4), (4, 0), (0, 0)],
    [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)],
])
def test_point_location_agrees_with_the_winding_number(verts):
    P = G.Poly(_pts(verts))
    for x in range(-1, 10):
        for y in range(-1, 10):
            m = (F(x, 2), F(y, 2))
            assert G._locate_q(P, m) == _winding_ref(P.v, m), m


def test_rays_leave_where_the_boundary_is():
    # a U (notch between x = 1 and 2 from y = 1 up): from vertex 0 (0, 0)
    P = G.Poly(_pts([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]))
    assert G.ray_exit(P, P.v[0], (F(1), F(0))) == (F(3), F(0))     # along the bottom edge
    assert G.ray_exit(P, P.v[0], (F(0), F(1))) == (F(0), F(3))     # along the left edge
    assert G.ray_exit(P, P.v[0], (F(1), F(1))) == (F(1), F(1))     # into the notch's corner
    assert G.ray_exit(P, P.v[0], (F(3), F(1))) == (F(3), F(1))
    assert G.ray_exit(P, P.v[0], (F(-1), F(0))) == (F(0), F(0))    # starts outside
    assert G.ray_exit(P, P.v[5], (F(1), F(0))) == (F(3), F(1))     # grazes vertex 4
    assert G.ray_exit(P, P.v[4], (F(-1), F(2))) == (F(2), F(1))  # into the notch: outside


# -- segments inside the polygon -------------------------------------------------------------------

def test_segments_inside_and_the_step_that_leaves():
    P = G.Poly(_pts([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]))
    pt = G.Pt

    def fails(a, b):
        with pytest.raises(N.Fail) as e:
            G.segment_inside(P, pt(*map(F, a)), pt(*map(F, b)), "s")
        return str(e.value)

    assert fails((0, 2), (3, 2)) == "s: the segment crosses edge (3, 4): it leaves the polygon"
    assert fails((1, 1), (2, 3)) == "s: the segment leaves the polygon at vertex 5"
    assert fails((1, 3), (2, 3)) == "s: the segment leaves the polygon at vertex 6"
    assert fails((0, 3), (3, 3)) == "s: the segment leaves the polygon at vertex 6"
    assert fails((F(1, 2), 3), (F(3, 2), 3)) == "s: the segment leaves the polygon at vertex 6"
    assert fails((F(1, 2), 3), (F(1, 2), 4)) == \
        "s: the segment leaves the polygon across edge (6, 7)"
    for a, b in (((0, 0), (3, 0)), ((0, 3), (1, 1)), ((1, 1), (2, 1)), ((0, 1), (3, 1)),
                 ((1, 3), (1, 1)), ((0, 0), (3, 1)), ((F(1, 2), 0), (F(1, 2), 3)),
                 ((0, 0), (0, 0))):
        G.segment_inside(P, pt(*map(F, a)), pt(*map(F, b)), "s")


# -- critical segments (_critical_ok) and events (check_events): every answer, exactly ---------

# the U of the tests above: vertices 4 (2, 1) and 5 (1, 1) are its only reflex ones
_U = [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]


def _q(x, y):
    return (F(x), F(y))


@pytest.mark.parametrize("kind, verts, a, b, t, why", [
    # inflection rays: both edges of the reflex vertex, extended to the exit
    ("appearance", [5], (1, 1), (0, 1), 2, None),         # away from vertex 4
    ("disappearance", [5], (1, 1), (1, 0), 2, None),      # away from vertex 6
    ("appearance", [4], (2, 1), (2, 0), 2, None),         # away from vertex 3
    ("disappearance", [4], (2, 1), (3, 1), 2, None),      # away from vertex 5
    ("appearance", [5], (1, 1), (0, 2), 2, "not an inflection ray of vertex 5"),
    ("appearance", [5], (1, 1), (F(1, 2), 1), 2, "not an inflection ray of vertex 5"),
    ("appearance", [5], (2, 1), (3, 1), 2, "not an inflection ray of vertex 5"),
    ("appearance", [0], (0, 0), (3, 0), 2, "not an inflection ray of vertex 0"),
    ("appearance", [5, 4], (1, 1), (0, 1), 2, "expected one vertex"),
    ("disappearance", [], (1, 1), (0, 1), 2, "expected one vertex"),
    # merge/split along an edge between two reflex vertices
    ("merge", [5, 4], (1, 1), (0, 1), 2, None),
    ("split", [4, 5], (2, 1), (3, 1), 2, None),
    ("merge", [5, 6], (1, 1), (1, 0), 2, "vertex 6 is not reflex"),        # adjacent, convex
    ("split", [5, 2], (1, 1), (0, 0), 2, "vertex 2 is not reflex"),        # not adjacent
    ("merge", [3, 4], (2, 3), (2, 4), 2, "vertex 3 is not reflex"),
    ("merge", [5, 0], (1, 1), (2, 2), 2, "the ray starts outside the polygon"),
    ("merge", [5, 4], (2, 1), (3, 1), 2, "the line does not start at vertex 5"),
    ("merge", [5, 4], (1, 1), (F(1, 2), 1), 2,
     "the line does not end where its ray leaves the polygon"),
    ("merge", [5], (1, 1), (0, 1), 2, "expected two vertices"),
    ("split", [5, 4, 3], (1, 1), (0, 1), 2, "expected two vertices"),
    # target seen/lost: beyond a reflex r != t, away from t
    ("target-seen", [], (1, 1), (F(3, 2), 0), 7, None),   # 5 away from (0, 3)
    ("target-lost", [], (2, 1), (3, 0), 7, None),         # 4 away from (0, 3): to vertex 1
    ("target-seen", [], (1, 1), (0, 0), 2, None),         # 5 away from (3, 3)
    ("target-seen", [], (1, 1), (0, 1), 2,
     "the line does not end where its ray leaves the polygon"),
    ("target-lost", [], (2, 2), (3, 1), 2, "the line does not start at a vertex"),
    ("target-seen", [], (1, 1), (0, 0), 5, "the line does not start at a vertex"),  # r = t
    ("target-seen", [], (0, 3), (3, 1), 2, "vertex 7 is not reflex"),
    ("reached", [], (0, 0), (1, 1), 2, "an event of kind 'reached' has no critical line"),
])
def test_critical_segments_of_the_u(kind, verts, a, b, t, why):
    P = G.Poly(_pts(_U))
    assert G._critical_ok(P, t, kind, verts, _q(*a), _q(*b)) == why


def _staircase():
    """det-ratio-9-staircase-restart's polygon: reflex vertices 2, 4, 6, 8, 13."""
    vs = [(0, 0), (3, 0), (3, F(1, 2)), (6, F(1, 2)), (6, F(11, 20)), (9, F(11, 20)),
          (9, F(111, 200)), (12, F(111, 200)), (12, F(1111, 2000)), (15, F(1111, 2000)),
          (15, 5), (F(-1, 2), 5), (F(-1, 2), 1), (F(1, 2), 1)]
    return G.Poly(_pts(vs))


@pytest.mark.parametrize("u, w, b, why", [
    (4, 2, (15, F(7, 10)), None),                      # the certificate's own merge
    (2, 4, (F(27, 119), F(54, 119)), None),            # and split
    (4, 6, (F(324, 1199), F(648, 1199)), None),
    (2, 6, (F(567, 2389), F(1134, 2389)), "vertices 2 and 6 do not see each other"),
    (8, 4, (15, F(2233, 4000)), "vertices 8 and 4 do not see each other"),
    (13, 2, (F(-1, 2), F(6, 5)), "the line of 13 and 2 is not tangent at both"),
    (2, 13, (3, F(1, 2)), "the ray starts outside the polygon"),
    (4, 2, (15, F(7, 11)), "the line does not end where its ray leaves the polygon"),
    (4, 3, (6, 5), "vertex 3 is not reflex"),             # adjacent, convex
])
def test_bitangents_of_the_staircase(u, w, b, why):
    P = _staircase()
    for kind in ("merge", "split"):
        assert G._critical_ok(P, 0, kind, [u, w], P.v[u], _q(*b)) == why


def test_tangency_at_a_vertex():
    P = _staircase()
    # the line of 13 and 2 crosses vertex 2's edges (through (3, 0) and (6, 1/2)), not 13's;
    # the bitangent of 2 and 4 crosses neither's
    assert not G._tangent_at(P, 2, P.v[13], P.v[2])
    assert G._tangent_at(P, 13, P.v[13], P.v[2])
    assert G._tangent_at(P, 2, P.v[2], P.v[4]) and G._tangent_at(P, 4, P.v[2], P.v[4])
    # an edge on the line is not a crossing (the edge to the previous vertex, or to the next)
    assert G._tangent_at(P, 3, P.v[2], P.v[3])
    assert G._tangent_at(P, 2, P.v[2], P.v[3])


class _Walk:
    def __init__(self, *pts):
        self.pts = [G.Pt(*_q(*p)) for p in pts]


def _ev(kind="appearance", at="stop", vertices=(5,), line=(("1", "1"), ("0", "1"))):
    ev = {"kind": kind, "at": at, "vertices": list(vertices)}
    if line is not None:
        ev["line"] = [list(p) for p in line] if isinstance(line, tuple) else line
    return ev


def _events_fail(moves, pts=((0, 0), (F(1, 2), 1))):
    with pytest.raises(N.Fail) as e:
        G.check_events(G.Poly(_pts(_U)), 2, _Walk(*pts), moves, "w")
    return str(e.value)


def test_events_on_their_critical_segments_pass():
    P = G.Poly(_pts(_U))
    W = _Walk((0, 0), (F(1, 2), 1), (F(1, 2), 1), (2, 0))
    moves = [{"reason": "event", "events": [_ev(), _ev("reached", line=None)]},
             {"reason": "length", "events": [_ev(at="start"), _ev("split", vertices=[4, 5],
                                                               line=None)]},
             {"reason": "event", "events": [
                 _ev("disappearance", vertices=[4], line=(("2", "1"), ("2", "0")))]}]
    G.check_events(P, 2, W, moves, "w")
    G.check_events(P, 2, W, [], "w")


@pytest.mark.parametrize("moves, step", [
    ([{"reason": "event", "events": []}],
     "w.moves[0].events: the move stopped at an event, but no event is listed at its stop"),
    ([{"reason": "event", "events": [_ev(at="start")]}],
     "w.moves[0].events: the move stopped at an event, but no event is listed at its stop"),
    ([{"reason": "event", "events": ["stop"]}],
     "w.moves[0].events: the move stopped at an event, but no event is listed at its stop"),
    ([{"reason": "event"}], "w.moves[0]: missing field 'events'"),
    ([{"reason": "event", "events": {"at": "stop"}}], "w.moves[0].events: expected list"),
    ([{"reason": "length", "events": [{"at": "stop", "vertices": []}]}],
     "w.moves[0].events[0]: missing field 'kind'"),
    ([{"reason": "length", "events": [{"kind": 1, "at": "stop", "vertices": []}]}],
     "w.moves[0].events[0].kind: expected str"),
    ([{"reason": "length", "events": [{"kind": "split", "vertices": []}]}],
     "w.moves[0].events[0]: missing field 'at'"),
    ([{"reason": "length", "events": [{"kind": "split", "at": 0, "vertices": []}]}],
     "w.moves[0].events[0].at: expected str"),
    ([{"reason": "length", "events": [_ev(at="middle")]}],
     "w.moves[0].events[0].at: expected 'start' or 'stop'"),
    ([{"reason": "length", "events": [{"kind": "split", "at": "stop"}]}],
     "w.moves[0].events[0]: missing field 'vertices'"),
    ([{"reason": "length", "events": [dict(_ev(), vertices={})]}],
     "w.moves[0].events[0].vertices: expected list"),
    ([{"reason": "length", "events": [_ev(vertices=[5, 8])]}],
     "w.moves[0].events[0].vertices[1]: expected a vertex index in 0..7"),
    ([{"reason": "length", "events": [_ev(line="x")]}],
     "w.moves[0].events[0].line: expected two points"),
    ([{"reason": "length", "events": [_ev(line=[["1", "1"]])]}],
     "w.moves[0].events[0].line: expected two points"),
    ([{"reason": "length", "events": [_ev(line=[["1", "1"], ["0", "1"], ["0", "0"]])]}],
     "w.moves[0].events[0].line: expected two points"),
    ([{"reason": "length", "events": [_ev(line=[["1", "1"], "x"])]}],
     "w.moves[0].events[0].line[1]: expected a point [x, y]"),
    ([{"reason": "length", "events": [_ev(line=["x", ["1", "1"]])]}],
     "w.moves[0].events[0].line[0]: expected a point [x, y]"),
    ([{"reason": "length", "events": [_ev(line=(("1", "1"), ("1", "1")))]}],
     "w.moves[0].events[0].line: a single point is not a line"),
    ([{"reason": "length", "events": [_ev(at="start")]}],
     "w.moves[0].events[0]: the event's point (path[0]) is not on its line"),
    ([{"reason": "length", "events": [_ev(line=(("1", "1"), ("1", "0")))]}],
     "w.moves[0].events[0]: the event's point (path[1]) is not on its line"),
    ([{"reason": "length", "events": [_ev(line=(("2", "1"), ("0", "1")))]}],
     "w.moves[0].events[0].line: not a critical segment of a appearance: "
     "not an inflection ray of vertex 5"),
    ([{"reason": "length", "events": [_ev("split", vertices=[5, 4], line=(("1", "1"),
                                                                          ("1/4", "1")))]}],
     "w.moves[0].events[0].line: not a critical segment of a split: "
     "the line does not end where its ray leaves the polygon"),
    # a later event, and a later move, are checked too (after an event without a line)
    ([{"reason": "length", "events": [_ev(line=None), _ev(at="middle")]}],
     "w.moves[0].events[1].at: expected 'start' or 'stop'"),
    ([{"reason": "length", "events": [_ev()]}, {"reason": "length", "events": [_ev()]}],
     "w.moves[1].events[0]: the event's point (path[2]) is not on its line"),
    ([{"reason": "length", "events": [_ev()]}, {"reason": "event", "events": []}],
     "w.moves[1].events: the move stopped at an event, but no event is listed at its stop"),
])
def test_events_failing_are_named_exactly(moves, step):
    assert _events_fail(moves, pts=((0, 0), (F(1, 2), 1), (0, 0))) == step


# -- orientation against exact arithmetic in Q(sqrt 2) ---------------------------------------------

def _sign_q2(a, b):
    """The exact sign of a + b sqrt(2), a and b rational."""
    if a >= 0 and b >= 0 or a <= 0 and b <= 0:
        return (a + b > 0) - (a + b < 0)
    s = a * a - 2 * b * b  # a and b of opposite signs: the larger square decides
    return (s > 0) - (s < 0) if a > 0 else (s < 0) - (s > 0)


def _mul_q2(x, y):
    return (x[0] * y[0] + 2 * x[1] * y[1], x[0] * y[1] + x[1] * y[0])


def _cross_q2(a, b, c):
    d = [(u[0] - v[0], u[1] - v[1]) for u, v in ((b[0], a[0]), (c[1], a[1]), (b[1], a[1]),
                                                  (c[0], a[0]))]
    p, m = _mul_q2(d[0], d[1]), _mul_q2(d[2], d[3])
    return _sign_q2(p[0] - m[0], p[1] - m[1])


def test_orientation_agrees_with_exact_arithmetic_in_q_sqrt2():
    r2 = N.sqrt(F(2))

    def num(v):
        return F(v[0]) if v[1] == 0 else F(v[0]) + F(v[1]) * r2

    def pt(x, y, lines=(), on2=None):
        p = G.Pt(num(x), num(y), list(lines), on2)
        p.ref = (tuple(map(F, x)), tuple(map(F, y)))
        return p

    A, B, C, D = pt((1, 0), (1, 0)), pt((3, 0), (3, 0)), pt((0, 0), (1, 0)), pt((3, 0), (2, 0))
    diag = ((F(0), F(0)), (F(1), F(1)))
    pts = [A, B, C, D, pt((2, 0), (0, 0)),
           pt((0, 1), (0, 1), [diag]),                       # (r2, r2), on y = x by construction
           pt((1, 1), (1, 1), [((F(1), F(1)), (F(3), F(3)))]),  # (1 + r2, 1 + r2), likewise
           pt((0, 1), (1, F(1, 3)), [], (C, D)),             # C + (r2 / 3)(D - C)
           pt((0, 1), (2, 0)), pt((2, 0), (0, 1)), pt((-1, 1), (4, -1))]
    zeros = 0
    for tri in itertools.combinations(pts, 3):
        for a, b, c in itertools.permutations(tri):
            want = _cross_q2(a.ref, b.ref, c.ref)
            if want:
                assert G.orient(a, b, c, "w") == want, (a.ref, b.ref, c.ref)
            else:  # every true zero here is known by construction or rational
                assert G.orient(a, b, c, "w") == 0, (a.ref, b.ref, c.ref)
                zeros += 1
    # the true zeros: A, B and the two diagonal points (four triples), C, D and their point
    # (on2), and the three points of abscissa sqrt(2) (the same node: the differences cancel)
    assert zeros == 6 * 6


# -- segments inside: against boundary contacts and point location ---------------------------------

def _inside_ref(vs, p, q):
    """The closed segment pq lies in the closed polygon: p and q do, and so does the midpoint of
    every piece between consecutive parameters where pq meets the boundary (solved exactly per
    edge: a crossing point, or the ends of an overlap)."""
    if not (_winding_ref(vs, p) and _winding_ref(vs, q)):
        return False
    r = (q[0] - p[0], q[1] - p[1])
    rr = r[0] * r[0] + r[1] * r[1]
    ts = {F(0), F(1)}
    n = len(vs)
    for i in range(n):
        a, b = vs[i], vs[(i + 1) % n]
        e = (b[0] - a[0], b[1] - a[1])
        den = r[0] * e[1] - r[1] * e[0]
        pa = (a[0] - p[0], a[1] - p[1])
        if den != 0:
            t = F(pa[0] * e[1] - pa[1] * e[0], den)
            u = F(pa[0] * r[1] - pa[1] * r[0], den)
            if 0 <= t <= 1 and 0 <= u <= 1:
                ts.add(t)
        elif pa[0] * r[1] - pa[1] * r[0] == 0:  # on one line: the edge's ends, clipped
            for x in (a, b):
                t = F((x[0] - p[0]) * r[0] + (x[1] - p[1]) * r[1], rr)
                ts.add(min(max(t, F(0)), F(1)))
    ts = sorted(ts)
    for t0, t1 in zip(ts, ts[1:], strict=False):
        m = (t0 + t1) / 2
        if not _winding_ref(vs, (p[0] + m * r[0], p[1] + m * r[1])):
            return False
    return True


@pytest.mark.parametrize("verts", [
    [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)],   # the U
    [(0, 3), (1, 3), (1, 1), (2, 1), (2, 3), (3, 3), (3, 0), (0, 0)],   # the U, clockwise
    [(0, 0), (2, 0), (2, 1), (3, 1), (3, 3), (1, 3), (1, 2), (0, 2)],   # an S: two reflex
])
def test_segments_inside_agree_with_the_reference(verts):
    vs = _pts(verts)
    P = G.Poly(vs)
    # the integer points and the centres of the unit squares, a little beyond the polygon
    grid = [(F(x, 2), F(y, 2)) for x in range(-1, 8) for y in range(-1, 8) if x % 2 == y % 2]
    starts = [g for g in grid if _winding_ref(vs, g)]
    n_in = n_out = 0
    for p in starts:
        for q in grid:
            want = p == q or _inside_ref(vs, p, q)
            try:
                G.segment_inside(P, G.Pt(*p), G.Pt(*q), "s")
                got = True
            except N.Fail:
                got = False
            assert got == want, (p, q)
            n_in += want
            n_out += not want
    assert n_in > 150 and n_out > 150, (n_in, n_out)


def _contacts_ref(vs, o, d):
    """The parameters lam > 0 where the ray o + lam d meets the polygon's boundary."""
    lams = set()
    n = len(vs)
    for i in range(n):
        a, b = vs[i], vs[(i + 1) % n]
        e = (b[0] - a[0], b[1] - a[1])
        den = d[0] * e[1] - d[1] * e[0]
        oa = (a[0] - o[0], a[1] - o[1])
        if den != 0:
            lam = F(oa[0] * e[1] - oa[1] * e[0], den)
            u = F(oa[0] * d[1] - oa[1] * d[0], den)
            if lam > 0 and 0 <= u <= 1:
                lams.add(lam)
        elif oa[0] * d[1] - oa[1] * d[0] == 0:
            for x in (a, b):
                lam = F((x[0] - o[0]) * d[0] + (x[1] - o[1]) * d[1], d[0] ** 2 + d[1] ** 2)
                if lam > 0:
                    lams.add(lam)
    return sorted(lams)


@pytest.mark.parametrize("verts", [
    [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)],   # the U
    [(0, 3), (1, 3), (1, 1), (2, 1), (2, 3), (3, 3), (3, 0), (0, 0)],   # the U, clockwise
    [(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)],                           # one reflex vertex
])
def test_rays_exit_where_the_longest_inside_segment_ends(verts):
    # the exit of the ray from a vertex is the farthest boundary contact up to which the whole
    # segment lies in the closed polygon (the vertex itself if none)
    vs = _pts(verts)
    P = G.Poly(vs)
    dirs = [(F(x), F(y)) for x in range(-2, 3) for y in range(-2, 3) if (x, y) != (0, 0)]
    n_out = 0
    for o in vs:
        for d in dirs:
            best = F(0)
            for lam in _contacts_ref(vs, o, d):
                if _inside_ref(vs, o, (o[0] + lam * d[0], o[1] + lam * d[1])):
                    best = lam
                else:
                    break
            want = (o[0] + best * d[0], o[1] + best * d[1])
            assert G.ray_exit(P, o, d) == want, (o, d)
            n_out += best == 0
    assert n_out > 30


def test_a_merge_of_a_vertex_with_itself_is_named():
    # the ray beyond u away from u has no direction: before the fix this reached a division by
    # zero, reported only as a malformed certificate, without the step
    c = checker.loads((CERTS / "det-ratio-9-staircase-restart.cert.json").read_text())
    ev = c["claims"][0]["walk"]["moves"][2]["events"][1]
    assert ev["kind"] == "merge" and ev["vertices"] == [4, 2]
    ev["vertices"] = [4, 4]
    r = checker.check(c)
    assert not r.valid
    assert r.failing_step == ("claims[0].walk.moves[2].events[1].line: not a critical segment "
                              "of a merge: vertex 4 twice")
    P = _staircase()
    assert G._critical_ok(P, 0, "split", [2, 2], P.v[2], (F(3), F(1))) == "vertex 2 twice"


def test_orientation_of_every_simple_quadrilateral():
    # counter-clockwise iff the turn at the lowest-leftmost vertex (a hull vertex) is a left turn
    grid = [(F(x), F(y)) for x in range(3) for y in range(3)]
    seen = [0, 0]
    for poly in itertools.permutations(grid, 4):
        if poly[0] != min(poly) or not _simple_ref(list(poly)):
            continue
        # poly[0] is the lowest-leftmost vertex
        want = G.cross_q(poly[-1], poly[0], poly[1]) > 0
        assert G.Poly(list(poly)).ccw is want, poly
        seen[want] += 1
    assert seen == [142, 142], seen
    # small areas: twice the area 1 and 1/2, either way round
    for tri in ([(0, 0), (1, 0), (0, 1)], [(0, 0), (F(1, 2), 0), (0, 1)]):
        assert G.Poly(_pts(tri)).ccw and not G.Poly(_pts(tri[::-1])).ccw


def test_straight_and_slightly_convex_vertices_are_not_reflex():
    # vertices 1 and 5 are straight angles, the others turn left by cross products 1/8 (0, 2)
    # and 1/4 (3, 4): none is reflex, in either orientation; only a right turn is
    vs = [(0, 0), (F(1, 4), 0), (F(1, 2), 0), (F(1, 2), F(1, 2)), (0, 1), (0, F(1, 2))]
    for verts in (vs, vs[::-1]):
        P = G.Poly(_pts(verts))
        assert not any(P.reflex(i) for i in range(6))
    P = G.Poly(_pts([(0, 0), (1, 0), (F(1, 2), F(1, 4)), (0, 1)]))  # vertex 2: cross -1/4
    assert [P.reflex(i) for i in range(4)] == [False, False, True, False]


def test_a_triangle_is_simple():
    G.check_simple(_pts([(0, 0), (1, 0), (0, 1)]), "v")
    G.check_simple(_pts([(0, 0), (0, 1), (1, 0)]), "v")


@pytest.mark.parametrize("verts, why", [
    # a spike whose edges' dot product is 1/2 (below 1): still a spike, named as one
    ([(0, 0), (1, 0), (F(1, 2), 0), (F(1, 2), F(1, 2))], "v[1]: a spike: its two edges overlap"),
    ([(0, 0), (F(1, 4), 0), (F(1, 8), 0), (F(1, 8), F(1, 8))],
     "v[1]: a spike: its two edges overlap"),
])
def test_small_spikes_are_named(verts, why):
    with pytest.raises(N.Fail) as e:
        G.check_simple(_pts(verts), "v")
    assert str(e.value) == why


def test_an_undecided_side_in_the_cone_is_named():
    # from vertex 0 of the triangle (0, 0), (3, 3), (0, 3) toward a point of two different
    # sqrt(2) nodes: on the edge to vertex 1 (cross(e_out, d) a true zero), then on the edge to
    # vertex 2 (cross(e_in, d))
    P = G.Poly(_pts([(0, 0), (3, 3), (0, 3)]))
    r2 = N.sqrt(F(2))
    for q in (G.Pt(r2, N.sqrt(F(2))), G.Pt(r2 - N.sqrt(F(2)), F(3))):
        with pytest.raises(N.CheckUndecided) as e:
            G._in_cone(P, 0, P.pts[0], q, "the cone")
        assert str(e.value) == "could not decide the cone within 4096 bits"


@pytest.mark.parametrize("verts", [
    [(0, 0), (1, 0), (0, 1)],                              # every turn is 1
    [(0, 0), (F(1, 2), 0), (F(1, 2), F(1, 2)), (0, F(1, 2))],  # every turn is 1/4
    [(0, 0), (F(1, 2), 0), (1, 0), (1, 1), (0, 1), (0, F(1, 2))],  # straight angles at 1, 5
    [(0, 0), (0, F(1, 2)), (0, 1), (1, 1), (1, 0), (F(1, 2), 0)],  # the same, clockwise
])
def test_segments_from_the_vertices_of_small_polygons(verts):
    vs = _pts(verts)
    P = G.Poly(vs)
    grid = [(F(x, 4), F(y, 4)) for x in range(-2, 7) for y in range(-2, 7)]
    n_out = 0
    for p in vs:
        for q in grid:
            want = p == q or _inside_ref(vs, p, q)
            try:
                G.segment_inside(P, G.Pt(*p), G.Pt(*q), "s")
                got = True
            except N.Fail:
                got = False
            assert got == want, (p, q)
            n_out += not want
    assert n_out > 100


def test_a_segment_from_a_point_to_itself_needs_no_sign():
    # p on the edge (0, 0)-(3, 3) of two different sqrt(2) nodes: the side of that edge is a true
    # zero no interval decides, but the segment from p to p is inside (p is, by the precondition)
    P = G.Poly(_pts([(0, 0), (3, 3), (0, 3)]))
    p = G.Pt(N.sqrt(F(2)), N.sqrt(F(2)))
    with pytest.raises(N.CheckUndecided):
        G.orient(P.pts[0], P.pts[1], p, "x")
    G.segment_inside(P, p, p, "s")
    G.segment_inside(P, P.pts[1], G.Pt(F(3), F(3)), "s")


def test_an_undecided_sign_on_a_segment_names_the_segment():
    # from (0, 0) along the edge to (3, 3), toward a point of two different sqrt(2) nodes
    P = G.Poly(_pts([(0, 0), (3, 3), (0, 3)]))
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, P.pts[0], G.Pt(N.sqrt(F(2)), N.sqrt(F(2))), "path[0] -> path[1]")
    assert str(e.value) == "could not decide a sign on path[0] -> path[1] within 4096 bits"


def test_the_first_vertex_left_along_the_segment_is_named():
    # contacts are taken in their order along the segment, not by index: along the U's top the
    # segment leaves at vertex 6, then at 2; along the W's top at 10, 6, then 2
    U = G.Poly(_pts(_U))
    W = G.Poly(_pts([(0, 0), (6, 0), (6, 3), (5, 3), (5, 1), (4, 1), (4, 3), (3, 3), (3, 1),
                     (2, 1), (2, 3), (1, 3), (1, 1), (0, 1)]))
    for P, p, q, w in ((U, (0, 3), (F(7, 2), 3), 6), (U, (F(1, 2), 3), (5, 3), 6),
                       (W, (1, 3), (F(13, 2), 3), 10), (W, (3, 3), (F(13, 2), 3), 6)):
        with pytest.raises(N.Fail) as e:
            G.segment_inside(P, G.Pt(*_q(*p)), G.Pt(*_q(*q)), "s")
        assert str(e.value) == f"s: the segment leaves the polygon at vertex {w}"


@pytest.mark.parametrize("p, q", [
    ("v0", "r"),   # the side of vertex 1 (the first edge's far end) of the line p q
    ("v1", "r"),   # the side of vertex 0 (the first edge's near end)
    ("r", "v2"),   # the first edge is crossed: the side of p = (r2, r2') of that edge
    ("v2", "r"),   # the same for q
])
def test_each_undecided_side_names_the_segment(p, q):
    # the triangle (0, 0), (3, 3), (0, 3); r = (sqrt 2, sqrt 2) of two different nodes lies on
    # the edge from vertex 0 to 1, but no interval can say so
    P = G.Poly(_pts([(0, 0), (3, 3), (0, 3)]))
    pts = {"v0": P.pts[0], "v1": P.pts[1], "v2": P.pts[2],
           "r": G.Pt(N.sqrt(F(2)), N.sqrt(F(2)))}
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, pts[p], pts[q], "seg")
    assert str(e.value) == "could not decide a sign on seg within 4096 bits"


@pytest.mark.parametrize("verts", [
    [(2, -2), (4, -2), (4, 0), (2, 0)],        # its top edge runs from (4, 0) to (2, 0)
    [(-3, 1), (0, 1), (0, 4), (-1, 4), (-1, 2), (-2, 2), (-2, 4), (-3, 4)],   # the U, moved
    [(1, 4), (1, 2), (3, 2), (3, 0), (5, 0), (5, 4)],   # an L whose coordinates mix the axes
])
def test_point_location_away_from_the_origin(verts):
    P = G.Poly(_pts(verts))
    for x in range(-8, 12):
        for y in range(-6, 10):
            m = (F(x, 2), F(y, 2))
            assert G._locate_q(P, m) == _winding_ref(P.v, m), m


def test_an_undecided_event_point_names_the_event():
    # path[1] = (sqrt 2, sqrt 2) of two different nodes on the line (0, 0)-(1, 1): a true zero
    W = _Walk((0, 0), (0, 0))
    W.pts[1] = G.Pt(N.sqrt(F(2)), N.sqrt(F(2)))
    ev = _ev("target-seen", vertices=[], line=(("0", "0"), ("1", "1")))
    with pytest.raises(N.CheckUndecided) as e:
        G.check_events(G.Poly(_pts(_U)), 2, W, [{"reason": "length", "events": [ev]}], "w")
    assert str(e.value) == "could not decide the event point at w.moves[0].events[0] within " \
                           "4096 bits"


def test_an_undecided_side_of_an_edge_at_the_start_names_the_segment():
    # p = (1/2, 1 + (sqrt 2 - sqrt 2')) is (1/2, 1), on the line of the U's edge (4, 5) beyond
    # the edge, but no interval says so; the segment goes up to (1/2, 2): every other sign is
    # decided, and the side of that edge, asked when looking for an edge that p lies on, is not
    P = G.Poly(_pts(_U))
    p = G.Pt(F(1, 2), 1 + (N.sqrt(F(2)) - N.sqrt(F(2))))
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, p, G.Pt(F(1, 2), F(2)), "seg")
    assert str(e.value) == "could not decide a sign on seg within 4096 bits"


def test_points_at_a_vertex_by_value_only():
    # e = sqrt 2 - sqrt 2' is 0, but no interval says so; points on the U's left edge x = 0 by
    # construction, one of them at vertex 0 by value only
    P = G.Poly(_pts(_U))
    e = N.sqrt(F(2)) - N.sqrt(F(2))
    left = [((F(0), F(3)), (F(0), F(0)))]
    # from (e, 0) or to it: whether vertex 0 is strictly between the ends is undecided
    for p, q in ((G.Pt(e, F(0), left), G.Pt(F(0), F(2))),
                 (G.Pt(F(0), F(2)), G.Pt(e, F(0), left))):
        with pytest.raises(N.CheckUndecided) as ex:
            G.segment_inside(P, p, q, "seg")
        assert str(ex.value) == "could not decide a sign on seg within 4096 bits"
    # from (e, 2) down to (e, 0): (q - p).(W - q) is exactly 0 at vertex 0 (e - e cancels), so
    # vertex 0 is the segment's end, not a contact, and the segment lies on the edge
    G.segment_inside(P, G.Pt(e, F(2), left), G.Pt(e, F(0), left), "seg")


# -- the last open survivors of the geometry run (docs/mutation/geometry.md, the branch mutgeo2) --

#: An offset no interval of the checker's precision can tell from 0 (tied to the precision, so
#: a higher MAX_PRECISION keeps these signs undecided and the tests meaningful).
_TINY = F(1, 2 ** (N.MAX_PRECISION + 100))


def _undecided(x):
    with pytest.raises(N.CheckUndecided):
        N.sign(x)


def test_a_segment_shorter_than_the_precision_from_a_point_at_a_vertex_by_value():
    # a straight angle at vertex 1 = (1, 0) between two edges on y = 0; p = (1, e) with
    # e = sqrt 2 - sqrt 2' (0, but no interval says so) is vertex 1 by value, known on y = 0;
    # q = (1 + delta + e', e), e' another such zero, also known on y = 0, delta = 2^-2098 (for
    # 4096 bits): the segment runs along the bottom edge for delta.  Every sign the checker
    # needs is exact or about delta, so decided, and the segment is inside; but delta^2 is below
    # the precision, so asking whether vertex 1 is before q (t - |pq|^2 at t = 0) is undecided
    vs = _pts([(0, 0), (1, 0), (3, 0), (3, 3), (0, 3)])
    G.check_simple(vs, "v")
    P = G.Poly(vs)
    e = N.sqrt(F(2)) - N.sqrt(F(2))
    bottom = [((F(0), F(0)), (F(3), F(0)))]
    p = G.Pt(F(1), e, bottom)
    delta = F(1, 2 ** (N.MAX_PRECISION // 2 + 50))
    q = G.Pt(1 + delta + (N.sqrt(F(3)) - N.sqrt(F(3))), e, bottom)
    d2 = G.dot_pt(p, q, q)
    assert N.sign(G.dot_pt(p, q, P.pts[1])) == 0   # vertex 1 is p: t is the exact 0
    _undecided(0 - d2)
    G.segment_inside(P, p, q, "seg")


def test_two_contacts_closer_than_the_precision_name_the_segment():
    # from (0, 0) to (sqrt 8, 0) along the bottom of a notch whose two lower vertices (1, 0) and
    # (1 + TINY, 0) are both strictly on the segment: every sign is decided but the one that
    # sorts the two contacts along the segment
    vs = _pts([(-2, -2), (5, -2), (5, 2), (1 + _TINY, 2), (1 + _TINY, 0), (1, 0), (1, 2),
               (-2, 2)])
    G.check_simple(vs, "v")
    P = G.Poly(vs)
    q = G.Pt(N.sqrt(F(8)), F(0))
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, G.Pt(F(0), F(0)), q, "seg")
    assert str(e.value) == f"could not decide a sign on seg within {N.MAX_PRECISION} bits"


@pytest.mark.parametrize("verts, px", [
    # p within TINY of vertex 0, the start of edge (0, 1): where p is along it (ta)
    (_U, N.mul(_TINY, N.sqrt(F(2)))),
    # p within TINY of vertex 1, the end of edge (0, 1): whether p is past it (ta - |AB|^2)
    (_U, 3 - N.mul(_TINY, N.sqrt(F(2)))),
])
def test_where_a_point_near_a_vertex_lies_along_its_edge_names_the_segment(verts, px):
    # p on the U's bottom edge (known on its line), q the same coordinates not known on it: the
    # segment from p to q needs no sign but where p lies along the edge, which no interval
    # decides
    P = G.Poly(_pts(verts))
    p = G.Pt(px, F(0), [((F(0), F(0)), (F(3), F(0)))])
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, p, G.Pt(p.x, p.y), "seg")
    assert str(e.value) == f"could not decide a sign on seg within {N.MAX_PRECISION} bits"


def test_the_side_of_the_edge_at_the_start_names_the_segment():
    # p = (1, e) on the U's bottom edge (known on its line; e = sqrt 2 - sqrt 2'), q the same
    # coordinates not known on it: the side of the edge that q is on is a true zero
    P = G.Poly(_pts(_U))
    p = G.Pt(F(1), N.sqrt(F(2)) - N.sqrt(F(2)), [((F(0), F(0)), (F(3), F(0)))])
    with pytest.raises(N.CheckUndecided) as e:
        G.segment_inside(P, p, G.Pt(p.x, p.y), "seg")
    assert str(e.value) == f"could not decide a sign on seg within {N.MAX_PRECISION} bits"
