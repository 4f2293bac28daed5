"""Critical lines against a slow, obviously-correct reference built on the gap sensor:
``tests/reference/critical_lines_reference.py`` (shares no code with
:mod:`exactstreet.geometry.critical`; its docstring says how each kind of line is found).
"""

import pytest
from hypothesis import HealthCheck, example, given, settings
from profiles import full_or, n_examples
from reference.critical_lines_reference import critical_lines_reference

from exactstreet.geometry.critical import critical_lines
from exactstreet.geometry.polygon import Polygon
from exactstreet.numbers.rational import Q
from exactstreet.robot.gaps import sense_gaps
from exactstreet.testing import StreetInstance, degenerate_streets, simple_polygons, streets

# the tree-against-scan and any-polygon comparisons: 40 polygons by default, 100 in the full run
SETTINGS = settings(deadline=None, max_examples=n_examples(40, full=100),
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
# the reference senses gaps for every ordered pair of reflex vertices (~0.2 s a street): the
# default run draws 10 (within its five minutes), EXACTSTREET_SLOW=1 40, deep 25 times as many
# (tests/profiles.py)
REF = settings(SETTINGS, max_examples=n_examples(10, full=40))

L_TURN = [(0, 0), (6, 0), (6, 6), (4, 6), (4, 2), (0, 2)]
MERGE = [(30, 2), (30, 6), (0, 6), (0, 0), (10, -4), (18, -4), (18, -2), (20, -2), (20, 0),
         (28, 0)]
# tips (4, 2) (from the floor) and (3, 2) (from the ceiling) on the line y = 2: separating
SPIKES = [(0, 0), (3, 0), (4, 2), (5, 0), (5, 4), (4, 4), (3, 2), (2, 4), (0, 4)]
# reflex vertices (4, 2), (7, 2), (11, 2) on the line y = 2, edges above it: same-side
SAW = [(0, 0), (13, 0), (13, 4), (11, 2), (9, 4), (7, 2), (4, 2), (0, 5)]
# the complement beyond (4, 2) of the bitangent (4, 2)-(6, 4) runs along the edge (4, 2)-(2, 0)
ALONG = [(0, 0), (2, 0), (4, 2), (4, 0), (8, 0), (8, 6), (6, 4), (4, 6), (0, 6)]


# reflex (3, 3) and (3, 1) joined by the edge x = 3 split by the straight-angle vertex (3, 2):
# the pair satisfies the letter of the bitangent definition (mutually visible, tangent at both,
# same side), but its complements are the edge's inflection rays (hypothesis 6.177 found it)
FLAT_STEP = [(5, -1), (5, 5), (-4, 5), (-4, 3), (3, 3), (3, 2), (3, 1), (0, 1), (0, -1)]


def as_tuples(lines):
    return {(c.kind, c.vertices, c.origin, c.direction, c.end.point, c.exit.point, c.bitangent,
             c.degenerate) for c in lines}


def check_hits(P, lines):
    """Each reported Hit names its feature correctly (a vertex, or the inside of an edge)."""
    for c in lines:
        for h in (c.end, c.exit):
            assert (h.vertex is None) != (h.edge is None)
            if h.vertex is not None:
                assert P.vertices[h.vertex] == h.point
            else:
                a, b = P.edge(h.edge)
                assert h.point not in (a, b)
                assert (b[0] - a[0]) * (h.point[1] - a[1]) == (b[1] - a[1]) * (h.point[0] - a[0])
            lam = h.param
            o, d = c.origin, c.direction
            assert (o[0] + lam * d[0], o[1] + lam * d[1]) == h.point and lam > 0
        assert c.end.param <= c.exit.param


def _assert_agrees(P):
    lines = critical_lines(P)
    assert len(lines) == len(as_tuples(lines)), "a critical ray is listed twice"
    assert as_tuples(lines) == critical_lines_reference(P)
    check_hits(P, lines)
    assert_tree_agrees(P)


def assert_tree_agrees(P):
    """The tree path (ray tree, shots memoised per vertex and direction) gives the same lines,
    in the same order, with the same exact Hits and fields, as the O(n) scan path; and the
    tree's visibility of vertex pairs is the exact closed-segment test."""
    scan = critical_lines(P, tree=False)
    tree = critical_lines(P, tree=True)
    assert len(tree) == len(scan)
    for a, b in zip(tree, scan, strict=True):
        assert a == b, (a, b)
        assert type(a.end.param) is type(b.end.param)
        assert type(a.exit.param) is type(b.exit.param)


# -- hand-checked ----------------------------------------------------------------------------


def test_l_turn_by_hand():
    # one reflex vertex, (4, 2): its floor-side edge from (0, 2) extended runs right to the
    # outer wall x = 6; its edge from (4, 6) extended runs down to the floor y = 0
    P = Polygon.from_points(L_TURN)
    got = {(c.vertices, c.end.point, c.end.edge) for c in critical_lines(P)}
    assert got == {((4, 5), (6, 2), 1), ((4, 3), (4, 0), 0)}
    _assert_agrees(P)


def test_merge_same_side_bitangent_by_hand():
    # w = (18, -2) and u = (20, 0) on the line y = x - 20, both with their edges below it;
    # beyond u the line climbs to the ceiling y = 6 at (26, 6) (edge 1); beyond w it falls to
    # the pocket floor y = -4 at (16, -4) (edge 4)
    P = Polygon.from_points(MERGE)
    bit = {c.vertices: c for c in critical_lines(P) if c.kind == "bitangent"}
    assert set(bit) == {(8, 6), (6, 8)}
    assert (bit[(8, 6)].end.point, bit[(8, 6)].end.edge) == ((26, 6), 1)
    assert (bit[(6, 8)].end.point, bit[(6, 8)].end.edge) == ((16, -4), 4)
    assert {c.bitangent for c in bit.values()} == {"same-side"}
    assert not any(c.degenerate for c in bit.values())
    _assert_agrees(P)


def test_spikes_separating_bitangent_and_ray_through_a_corner():
    P = Polygon.from_points(SPIKES)
    lines = critical_lines(P)
    bit = {c.vertices: c for c in lines if c.kind == "bitangent"}
    # (4, 2) and (3, 2) on y = 2, edges below and above: separating; the complements run
    # right to the wall x = 5 and left to the wall x = 0
    assert set(bit) == {(2, 6), (6, 2)}
    assert bit[(2, 6)].end.point == (5, 2) and bit[(6, 2)].end.point == (0, 2)
    assert {c.bitangent for c in bit.values()} == {"separating"}
    inf = {c.vertices: c for c in lines if c.kind == "inflection"}
    # the floor spike's left edge (3,0)-(4,2) extended has slope 2 and hits the corner (5, 4)
    # exactly: a vertex hit, and the ray leaves there (a convex corner does not let it pass)
    assert inf[(2, 1)].end.vertex == 4 and inf[(2, 1)].exit.vertex == 4
    # its right edge extended meets the ceiling spike's edge (4,4)-(3,2) at (7/2, 3)
    assert inf[(2, 3)].end.point == (Q(7, 2), 3) and inf[(2, 3)].end.edge == 5
    _assert_agrees(P)


def test_saw_collinear_reflex_vertices():
    # three reflex vertices on y = 2, all with edges above the line: (4, 2) and (7, 2) are
    # joined by an edge (their complements are that edge's inflection rays), so the bitangents
    # are (7, 2)-(11, 2) and (4, 2)-(11, 2) (through (7, 2)), each with two complements
    P = Polygon.from_points(SAW)
    pairs = {frozenset(c.vertices) for c in critical_lines(P) if c.kind == "bitangent"}
    assert pairs == {frozenset({5, 3}), frozenset({6, 3})}
    assert {c.bitangent for c in critical_lines(P) if c.kind == "bitangent"} == {"same-side"}
    # the complement beyond (4, 2) leftwards ends on the wall (0, 5)-(0, 0) at (0, 2)
    beyond = [c for c in critical_lines(P) if c.vertices[0] == 6 and c.kind == "bitangent"]
    assert {c.end.point for c in beyond} == {(0, 2)}
    _assert_agrees(P)


def test_degenerate_bitangent_along_an_edge():
    # (4, 2) and (6, 4) on the line y = x - 2; the edge (2, 0)-(4, 2) lies on it, so the
    # complement beyond (4, 2) runs along that edge: its first boundary point is (2, 0), where
    # it also leaves the polygon; beyond (6, 4) the line reaches the ceiling at (8, 6) (a corner)
    P = Polygon.from_points(ALONG)
    bit = {c.vertices: c for c in critical_lines(P) if c.kind == "bitangent"}
    assert set(bit) == {(2, 6), (6, 2)}
    assert all(c.degenerate for c in bit.values())
    assert bit[(2, 6)].end.vertex == 1 and bit[(2, 6)].exit.vertex == 1
    assert bit[(6, 2)].end.vertex == 5
    _assert_agrees(P)


def test_grazing_ray_has_end_before_exit():
    # the inflection ray of (2, 2) (edge (0, 2)-(2, 2) extended) grazes the reflex vertex
    # (4, 2) of the second tower, runs along that tower's base edge to (6, 2) (grazed too: the
    # direction lies in its closed cone) and on to the wall x = 8: end (4, 2), exit (8, 2)
    pts = [(0, 0), (8, 0), (8, 4), (6, 4), (6, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)]
    P = Polygon.from_points(pts)
    (c,) = [c for c in critical_lines(P) if c.vertices == (8, 9)]
    assert c.end.point == (4, 2) and c.end.vertex == 5
    assert c.exit.point == (8, 2) and c.exit.edge == 1
    _assert_agrees(P)


# -- generated -------------------------------------------------------------------------------


def _poly(inst: StreetInstance) -> Polygon:
    return inst.polygon()


@REF
@given(streets(max_vertices=14))
def test_alternatives_critical_lines_streets(inst):
    _assert_agrees(_poly(inst))


@REF
@given(degenerate_streets())
@example(StreetInstance(tuple((Q(x), Q(y)) for x, y in SAW), 0, 1, "saw"))
@example(StreetInstance(tuple((Q(x), Q(y)) for x, y in FLAT_STEP), 8, 2, "flat-step"))
def test_alternatives_critical_lines_degenerate(inst):
    _assert_agrees(_poly(inst))


@SETTINGS
@given(simple_polygons(max_vertices=12))
def test_alternatives_critical_lines_any_polygon(pts):
    _assert_agrees(Polygon.from_points(pts))


def test_edge_split_by_a_flat_vertex_is_one_edge():
    # a degenerate same-side bitangent along an edge: the pair (3, 3)-(3, 1) is joined by the
    # edge x = 3 through the flat vertex (3, 2), so, as for two reflex vertices joined by one
    # edge, its complements are the edge's inflection rays and are listed once, as those.  On
    # the ray beyond (3, 3) the robot sees both gaps on one ray; crossing it, the gap at (3, 3)
    # is replaced by the one at (3, 1): a split and a disappearance, both explained by that
    # inflection ray (the world reads an inflection ray along an edge between two reflex
    # vertices as the degenerate bitangent; docs/semantics.md sections 4 and 7)
    from exactstreet.robot.events import motion_events

    P = Polygon.from_points(FLAT_STEP)
    lines = critical_lines(P)
    assert {c.vertices for c in lines} == {(4, 5), (4, 3), (6, 7), (6, 5)}
    assert all(c.kind == "inflection" for c in lines)
    _assert_agrees(P)
    at = {(Q(29, 10), 4): {4}, (3, 4): {4, 6}, (Q(31, 10), 4): {6}}
    for x, gaps in at.items():
        assert {g.vertex for g in sense_gaps(P, x).gaps} == gaps, x
    inst = StreetInstance(tuple((Q(a), Q(b)) for a, b in FLAT_STEP), 8, 2, "flat-step")
    motion = motion_events(inst.street(), (Q(1), Q(4)), 1)  # crosses x = 3 at (3, 9/2)
    got = [(ep.point, ev.kind, ev.vertices, ev.line.kind, ev.line.vertices)
           for ep, ev in motion.events()]
    assert got == [((3, Q(9, 2)), "split", (4, 6), "inflection", (4, 5)),
                   ((3, Q(9, 2)), "disappearance", (4,), "inflection", (4, 5))]


@pytest.mark.parametrize("pts", [L_TURN, MERGE, SPIKES, SAW, ALONG, FLAT_STEP])
def test_reversal_maps_lines_to_the_same_rays(pts):
    """Clockwise input: the same rays (as point sets), internal indices renumbered."""
    a = Polygon.from_points(pts)
    b = Polygon.from_points(pts[::-1])
    key = {(c.kind, c.origin, c.direction, c.end.point, c.exit.point, c.bitangent)
           for c in critical_lines(a)}
    assert key == {(c.kind, c.origin, c.direction, c.end.point, c.exit.point, c.bitangent)
                   for c in critical_lines(b)}


U_TURN = [(0, 0), (8, 0), (8, 8), (0, 8), (0, 5), (6, 5), (6, 3), (0, 3)]


def test_flat_vertex_does_not_change_the_critical_rays():
    # regression: bitangent_lines once skipped only index-adjacent pairs, so a flat vertex on
    # the edge (6,5)-(6,3) turned that edge's inflection rays into two extra 'bitangents'
    # the same point set with a straight-angle vertex (6, 4) inserted between the two reflex
    # corners: the rays (origin, direction up to scale, end, exit) should be the same
    def rays(pts):
        out = set()
        for c in critical_lines(Polygon.from_points(pts)):
            d = c.direction
            g = max(abs(d[0]), abs(d[1]))
            out.add((c.origin, (d[0] / g, d[1] / g), c.end.point, c.exit.point))
        return out, len(critical_lines(Polygon.from_points(pts)))

    plain, n_plain = rays(U_TURN)
    flat, n_flat = rays(U_TURN[:6] + [(6, 4)] + U_TURN[6:])
    assert plain == flat
    assert n_plain == n_flat  # fails: 4 inflection rays, plus 2 duplicate bitangent rays


@SETTINGS
@given(simple_polygons(max_vertices=12))
def test_alternatives_filtered_visibility_of_vertex_pairs(pts):
    # bitangent_lines decides "u sees w" by one filtered ray shot; the reference is the exact
    # closed-segment test
    from exactstreet.geometry.critical import _ray, _sees

    P = Polygon.from_points(pts)
    V = P.vertices
    for u in range(P.n):
        for w in range(P.n):
            if u != w:
                assert _sees(P, u, w) == P.contains_segment(V[u], V[w]), (u, w)
    for r in P.reflex_vertices():
        d = (V[r][0] - V[r - 1][0], V[r][1] - V[r - 1][1])
        first, exit_ = _ray(P, V[r], d)
        assert first == P.ray_hits(V[r], d)[0] and exit_ == P.ray_exit(V[r], d)


def _degenerate_shapes():
    """Collinear runs, grazing rays along edges, straight-angle vertices, many collinear
    reflex vertices (a zig-zag's walls), and both sizes around CRITICAL_TREE_THRESHOLD."""
    from exactstreet.streets.builders import comb_street, zigzag_street

    out = {name: Polygon.from_points(pts) for name, pts in
           [("l-turn", L_TURN), ("merge", MERGE), ("spikes", SPIKES), ("saw", SAW),
            ("along", ALONG), ("flat-step", FLAT_STEP), ("u-turn", U_TURN),
            ("u-turn-flat", U_TURN[:6] + [(6, 4)] + U_TURN[6:]),
            # the saw with a straight-angle vertex on its collinear line between reflex ones
            ("saw-flat", SAW[:6] + [(Q(11, 2), 2)] + SAW[6:]),
            ("saw-reversed", SAW[::-1])]}
    # 12 and 17 teeth (every reflex-vertex pair of a 50- and a 70-vertex comb, ~5 and ~10 s) in
    # the full run only
    for k in full_or((3, 6), (3, 6, 12, 17)):
        out[f"zigzag-{k}"] = zigzag_street(k).street().polygon
        out[f"comb-{k}"] = comb_street(k).street().polygon
    return out


@pytest.mark.parametrize("name", sorted(_degenerate_shapes()))
def test_alternatives_critical_lines_tree_vs_scan_shapes(name):
    P = _degenerate_shapes()[name]
    assert_tree_agrees(P)
    from exactstreet.geometry.critical import _sees, _TreeShots

    shots = _TreeShots(P)
    for u in P.reflex_vertices():
        for w in range(P.n):
            if u != w:
                assert shots.sees(P, u, w) == _sees(P, u, w), (name, u, w)


@SETTINGS
@given(simple_polygons(max_vertices=12))
def test_alternatives_critical_lines_tree_vs_scan_any_polygon(pts):
    P = Polygon.from_points(pts)
    assert_tree_agrees(P)
    from exactstreet.geometry.critical import _TreeShots

    shots = _TreeShots(P)  # one cache for all pairs, as bitangent_lines shares it
    for u in range(P.n):
        for w in range(P.n):
            if u != w:
                assert shots.sees(P, u, w) == P.contains_segment(P.vertices[u], P.vertices[w])


@SETTINGS
@given(degenerate_streets())
def test_alternatives_critical_lines_tree_vs_scan_degenerate(inst):
    assert_tree_agrees(_poly(inst))


def test_on_ray_bound_only_prunes():
    # the visibility shot seeds the tree with w (on the open ray): the same first hit as the
    # unseeded shot, for every reflex pair of a zig-zag (collinear reflex vertices: grazes);
    # a vertex off the ray, or behind the origin, is refused
    from exactstreet.geometry.rayshoot import ray_first_hit_tree
    from exactstreet.streets.builders import zigzag_street

    P = zigzag_street(6).street().polygon
    V = P.vertices
    seeded = 0
    for u in P.reflex_vertices():
        for w in P.reflex_vertices():
            d = (V[w][0] - V[u][0], V[w][1] - V[u][1])
            if u == w or not P.cone_contains(u, d):
                continue
            seeded += 1
            assert ray_first_hit_tree(P, V[u], d, on_ray=w) == ray_first_hit_tree(P, V[u], d)
            with pytest.raises(ValueError, match="not on the open ray"):
                ray_first_hit_tree(P, V[w], d, on_ray=u)
    assert seeded > 10
