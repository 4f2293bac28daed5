"""Street decision: hand-checked cases, and method A (components) against method B (visibility).

Method A is :func:`exactstreet.streets.street.decide_street` (Das-Heffernan-Narasimhan components),
method B is :func:`exactstreet.streets.street_by_visibility.decide_street_by_visibility`
(direct exact weak visibility).  Claim ``street-check`` of docs/design.md section 3.

FINDING F1 (see ``docs/semantics.md``, section 3): when the extension ray of a reflex vertex
first touches the boundary at a vertex it *grazes* (the closed cone there contains the ray
direction, e.g. a reflex vertex touching the ray, or an edge collinear with it), the first version
of method A ended the component there.  The points of the reflex vertex's edge still see along the
ray past the graze, so that rule answered "not a street" for streets.  Method B found it; method
A now follows the ray to its exit (``Component.refutes``).  The shrunk instances stay as
regressions (``test_finding_f1_*`` and ``@example`` on the agreement properties), with the old
rule re-implemented here (``_first_touch_rule_refutes``) to show they still tell the two apart.

The polygon strategies below are private, valid by construction (or validated and filtered with
``assume``), snapped to a coarse integer grid so that collinear vertices and rays through vertices
occur on purpose.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cmp_to_key
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from profiles import full_or, n_examples

from exactstreet.errors import InvalidPolygonError
from exactstreet.geometry.kernel import Point, SegmentsRelation, cross, segments_relation
from exactstreet.geometry.polygon import Location, Polygon
from exactstreet.numbers.rational import Q
from exactstreet.streets import street as street_module
from exactstreet.streets.street import Street, components, decide_street, street_pairs
from exactstreet.streets.street_by_visibility import (
    critical_parameters,
    decide_street_by_visibility,
    sees_chain,
    street_pairs_by_visibility,
    visible_point_of_chain,
)
from exactstreet.testing import corridors, spirals, zigzag_funnels

# --------------------------------------------------------------------------------------------
# independent helpers (share nothing with either method)


def _segment_in_closed_polygon(P: Polygon, p: Point, q: Point) -> bool:
    """Whether segment ``pq`` lies in the closed polygon: no edge crosses it at a point interior
    to both, and each open piece between consecutive vertices met by it is not outside (such a
    piece meets the boundary only along whole edges, or not at all, so its midpoint decides)."""
    if P.locate(p) == Location.EXTERIOR or P.locate(q) == Location.EXTERIOR:
        return False
    if p == q:
        return True
    for a, b in P.edges():
        if segments_relation(p, q, a, b) == SegmentsRelation.CROSS:
            return False
    dx, dy = q[0] - p[0], q[1] - p[1]
    dd = dx * dx + dy * dy
    lams = {Q(0), Q(1)}
    for v in P.vertices:
        if cross(p, q, v) == 0:
            lam = Q((v[0] - p[0]) * dx + (v[1] - p[1]) * dy) / dd
            if 0 < lam < 1:
                lams.add(lam)
    ts = sorted(lams)
    for t0, t1 in zip(ts, ts[1:], strict=False):
        m = (t0 + t1) / 2
        if P.locate((p[0] + m * dx, p[1] + m * dy)) == Location.EXTERIOR:
            return False
    return True


def _on_chain(S: Street, y: Point, chain: str) -> bool:
    verts = S.right_chain() if chain == "R" else S.left_chain()
    V = S.polygon.vertices
    for a, b in zip(verts, verts[1:], strict=False):
        pa, pb = V[a], V[b]
        if cross(pa, pb, y) == 0 and min(pa[0], pb[0]) <= y[0] <= max(pa[0], pb[0]) and \
                min(pa[1], pb[1]) <= y[1] <= max(pa[1], pb[1]):
            return True
    return False


def _certified_sees(S: Street, x: Point, chain: str) -> bool:
    """``sees_chain`` with its positive answers re-checked independently."""
    y = visible_point_of_chain(S, x, chain)  # type: ignore[arg-type]
    if y is not None:
        assert _on_chain(S, y, chain), (x, y, chain)
        assert _segment_in_closed_polygon(S.polygon, x, y), (x, y)
    return y is not None


def _sees_chain_by_segments(S: Street, x: Point, chain: str) -> bool:
    """Second, independent oracle for ``sees_chain``: for fixed ``x`` and an edge ``f`` of the
    chain, whether ``x`` sees ``y`` in ``f`` changes only where segment ``xy`` passes a vertex,
    i.e. at ``f``'s endpoints and its crossings with the lines through ``x`` and a vertex; test
    those points and the midpoints between them with :func:`_segment_in_closed_polygon`."""
    P = S.polygon
    verts = S.right_chain() if chain == "R" else S.left_chain()
    for i, j in zip(verts, verts[1:], strict=False):
        a, b = P.vertices[i], P.vertices[j]
        lams = {Q(0), Q(1)}
        for v in P.vertices:
            if v == x:
                continue
            ca, cb = cross(x, v, a), cross(x, v, b)
            if (ca > 0 > cb) or (ca < 0 < cb):
                lams.add(Q(ca) / (ca - cb))
        ts = sorted(lams)
        probes = ts + [(t0 + t1) / 2 for t0, t1 in zip(ts, ts[1:], strict=False)]
        if any(_segment_in_closed_polygon(P, x, _mid(a, b, lam)) for lam in probes):
            return True
    return False


def _other(chain: str) -> str:
    return "R" if chain == "L" else "L"


def _mid(a: Point, b: Point, lam: Any) -> Point:
    return (a[0] + lam * (b[0] - a[0]), a[1] + lam * (b[1] - a[1]))


def _first_touch_rule_refutes(S: Street) -> Any:
    """The first, wrong reading of the characterisation (FINDING F1): a component ending at the
    first touch of its ray refutes as soon as it avoids ``s`` and ``t``."""
    n = S.n
    for c in components(S.polygon):
        if not (c.contains_vertex(S.s, n) or c.contains_vertex(S.t, n)):
            return c
    return None


def _street(points: list[tuple[int, int]], s: int, t: int) -> Street:
    return Street.from_input(Polygon.from_points(points), s, t)


# --------------------------------------------------------------------------------------------
# (a) hand-checked cases

SQUARE = [(0, 0), (4, 0), (4, 4), (0, 4)]
#: Corridor [0,10]x[0,2] with a rectangular notch [4,6]x[2,4] in the top wall; the notch's mouth
#: lies on the line of the wall, so the rays of its corners run along the wall (collinear edges).
NOTCH = [(0, 0), (10, 0), (10, 2), (6, 2), (6, 4), (4, 4), (4, 2), (0, 2)]
#: Corridor with an L-shaped pocket: up through the mouth [4,6] at y=2, then right to x=10
#: between y=4 and y=6.  The pocket's floor (6,4)-(10,4) only sees y >= 4.
POCKET = [(0, 0), (10, 0), (10, 2), (6, 2), (6, 4), (10, 4), (10, 6), (4, 6), (4, 2), (0, 2)]
#: POCKET with a flat vertex (4,4) on the pocket's left wall, where the floor's ray exits.
POCKET_FLAT = [(0, 0), (10, 0), (10, 2), (6, 2), (6, 4), (10, 4), (10, 6), (4, 6), (4, 4), (4, 2),
               (0, 2)]
#: A width-1 spiral corridor entering at (0,0)-(0,1) and ending at the wall (5,5)-(4,5).
SPIRAL = [(0, 0), (7, 0), (7, 7), (0, 7), (0, 2), (5, 2), (5, 5), (4, 5), (4, 3), (1, 3), (1, 6),
          (6, 6), (6, 1), (0, 1)]
#: A zig-zag corridor of vertical width 2 (bottom peaks level with the top valleys).
ZIGZAG = [(0, 0), (2, 2), (4, 0), (6, 2), (8, 0), (8, 2), (6, 4), (4, 2), (2, 4), (0, 2)]
#: FINDING F1, shrunk (6 vertices): the ray of reflex vertex 2 along y=2 grazes reflex vertex 5
#: and leaves the polygon only at (2/3, 2) on chain R.
F1_MIN = [(0, 3), (2, 0), (3, 2), (4, 2), (4, 3), (1, 2)]
#: FINDING F1, a larger hand-made instance: rectangle [-4,2]x[-2,2] without the quadrant
#: x>0, y<0, and a V-shaped spike from the top wall whose tip (-2,0) touches the line y=0.
F1_SPIKE = [(-4, -2), (0, -2), (0, 0), (2, 0), (2, 2), (-1, 2), (-2, 0), (-3, 2), (-4, 2)]

#: (name, points, s, t, expected verdict, expected witness of method B: chain, point, segment)
HAND_CASES: list[tuple[str, list[tuple[int, int]], int, int, bool, Any]] = [
    ("square-diagonal", SQUARE, 0, 2, True, None),
    ("square-adjacent", SQUARE, 0, 1, True, None),
    ("notch-ends", NOTCH, 0, 2, True, None),
    # s at the mouth corner (4,2): the wall (10,2)-(6,2) sees s along the line of the wall
    ("notch-s-on-mouth-line", NOTCH, 6, 4, True, None),
    # R = the notch's ceiling: the bottom left of x=2 cannot see it through the mouth [4,6]
    ("notch-ceiling", NOTCH, 4, 5, False, ("L", (1, 0), ((0, 0), (2, 0)))),
    ("pocket", POCKET, 0, 2, False, ("L", (Q(19, 3), 4), ((6, 4), (10, 4)))),
    ("pocket-t-reflex", POCKET, 0, 4, True, None),
    ("pocket-s-reflex", POCKET, 4, 0, True, None),
    # the floor's ray exits exactly at t = (4,4): a component whose hit point is t
    ("pocket-hit-is-t", POCKET_FLAT, 0, 8, True, None),
    # ... and t one vertex further: the floor sees only chain R
    ("pocket-hit-misses-t", POCKET_FLAT, 0, 9, False, ("R", (Q(19, 3), 4), ((6, 4), (10, 4)))),
    ("spiral", SPIRAL, 0, 7, True, None),
    # s = (7,7), t = (0,0): the outer wall x=0 below y=35/6 sees neither the wall x=7 nor y=0
    ("spiral-outer", SPIRAL, 2, 0, False, ("R", (0, Q(65, 12)), ((0, Q(35, 6)), (0, 2)))),
    ("zigzag", ZIGZAG, 0, 5, True, None),
    ("zigzag-short-R", ZIGZAG, 0, 1, False, ("L", (Q(31, 5), Q(9, 5)), ((6, 2), (8, 0)))),
    ("collinear-square", [(0, 0), (2, 0), (4, 0), (4, 4), (0, 4)], 1, 4, True, None),
    ("f1-min", F1_MIN, 0, 1, True, None),
    ("f1-spike", F1_SPIKE, 1, 8, True, None),
]


@pytest.mark.parametrize("case", HAND_CASES, ids=[c[0] for c in HAND_CASES])
def test_hand_checked_by_visibility(case: Any) -> None:
    _name, pts, s, t, expected, witness = case
    S = _street(pts, s, t)
    b = decide_street_by_visibility(S)
    assert b.street is expected and b.method == "visibility"
    if witness is None:
        assert b.witness is None
        return
    chain, point, (p0, p1) = witness
    w = b.witness
    assert w is not None and w.component is None
    assert w.chain == chain
    assert w.point == (Q(point[0]), Q(point[1]))
    assert w.segment == ((Q(p0[0]), Q(p0[1])), (Q(p1[0]), Q(p1[1])))
    assert not sees_chain(S, w.point, _other(chain))  # type: ignore[arg-type]
    for lam in (Q(1, 7), Q(1, 2), Q(6, 7)):
        assert not sees_chain(S, _mid(*w.segment, lam), _other(chain))  # type: ignore[arg-type]


@pytest.mark.parametrize("case", [c for c in HAND_CASES if not c[0].startswith("f1")],
                         ids=[c[0] for c in HAND_CASES if not c[0].startswith("f1")])
def test_hand_checked_by_components(case: Any) -> None:
    _name, pts, s, t, expected, _witness = case
    S = _street(pts, s, t)
    a = decide_street(S)
    assert a.street is expected
    if not expected:
        assert a.witness is not None
        assert not _certified_sees(S, a.witness.point, _other(a.witness.chain))


def test_hand_checked_a_witness() -> None:
    # the pocket: A's component is the backward one of (6,4), its witness the floor's midpoint
    a = decide_street(_street(POCKET, 0, 2))
    assert a.witness is not None and a.witness.component is not None
    assert a.witness.point == (8, 4) and a.witness.component.kind == "backward"


def test_convex_with_collinear_vertices_every_pair() -> None:
    P = Polygon.from_points([(0, 0), (2, 0), (4, 0), (4, 2), (4, 4), (0, 4)])
    every = [(s, t) for s in range(P.n) for t in range(P.n) if s != t]
    assert street_pairs_by_visibility(P) == every
    assert street_pairs(P) == every


def test_finding_f1_minimal() -> None:
    """F1: the first-touch rule refutes a street; the edge it blames, at (7/2, 2), sees (2/3, 2)
    on R along y = 2, past the grazed reflex vertex (1, 2).  Corrected method A agrees with B."""
    S = _street(F1_MIN, 0, 1)
    assert decide_street_by_visibility(S).street
    assert decide_street(S).street
    c = _first_touch_rule_refutes(S)
    assert c is not None and c.reflex == 2 and c.hit.vertex == 5  # the graze at (1, 2)
    blamed = ((S.polygon.vertices[2][0] + S.polygon.vertices[3][0]) / 2, Q(2))
    assert blamed == (Q(7, 2), 2)
    assert visible_point_of_chain(S, blamed, "R") == (Q(2, 3), 2)
    assert _segment_in_closed_polygon(S.polygon, blamed, (Q(2, 3), Q(2)))


def test_finding_f1_spike() -> None:
    """F1 on a hand-made street: the edge (0,0)-(2,0) sees (-4,0) on L past the spike's tip."""
    S = _street(F1_SPIKE, 1, 8)
    assert _first_touch_rule_refutes(S) is not None
    assert _segment_in_closed_polygon(S.polygon, (Q(1), Q(0)), (Q(-4), Q(0)))
    assert decide_street_by_visibility(S).street and decide_street(S).street


def test_street_certified_at_every_test_point() -> None:
    # every positive answer behind B's "street" on the F1 instance is re-checked independently
    S = _street(F1_MIN, 0, 1)
    P = S.polygon
    for k in range(P.n):
        a, b = P.edge(k)
        lams = critical_parameters(P, k)
        mids = [(l0 + l1) / 2 for l0, l1 in zip(lams, lams[1:], strict=False)]
        for lam in lams + mids:
            assert _certified_sees(S, _mid(a, b, lam), _other(S.edge_chain(k)))


def test_sees_chain_interior_point_and_exterior_refused() -> None:
    S = _street(POCKET, 0, 2)
    assert sees_chain(S, (Q(5), Q(1)), "L") and sees_chain(S, (Q(5), Q(1)), "R")
    assert not sees_chain(S, (Q(9), Q(5)), "R")
    with pytest.raises(ValueError):
        sees_chain(S, (Q(8), Q(3)), "R")


# --------------------------------------------------------------------------------------------
# private generators (degenerate-rich by construction)


def _angle_key(d: tuple[int, int]) -> Any:
    def cmp(u: tuple[int, int], v: tuple[int, int]) -> int:
        hu = 0 if u[1] > 0 or (u[1] == 0 and u[0] > 0) else 1
        hv = 0 if v[1] > 0 or (v[1] == 0 and v[0] > 0) else 1
        if hu != hv:
            return hu - hv
        c = u[0] * v[1] - u[1] * v[0]
        return -1 if c > 0 else (1 if c < 0 else 0)

    return cmp_to_key(cmp)(d)


def _trace_cells(cells: set[tuple[int, int]]) -> list[tuple[int, int]] | None:
    """Counter-clockwise boundary of a union of unit cells, or ``None`` when it is not one simple
    cycle (a hole, or two cells meeting at a corner only)."""
    nxt: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for x, y in cells:
        for inside, a, b in (((x, y - 1), (x, y), (x + 1, y)),
                             ((x + 1, y), (x + 1, y), (x + 1, y + 1)),
                             ((x, y + 1), (x + 1, y + 1), (x, y + 1)),
                             ((x - 1, y), (x, y + 1), (x, y))):
            if inside not in cells:
                nxt.setdefault(a, []).append(b)
    if any(len(v) != 1 for v in nxt.values()):
        return None
    start = min(nxt)
    pts, cur = [start], nxt[start][0]
    while cur != start:
        pts.append(cur)
        cur = nxt[cur][0]
    return pts if len(pts) == len(nxt) else None


def _valid(pts: list[tuple[int, int]]) -> bool:
    try:
        Polygon.from_points(pts)
    except InvalidPolygonError:
        return False
    return True


@st.composite
def _orthogonal(draw: Any) -> list[tuple[int, int]]:
    """A polyomino grown cell by cell in a 4x4 grid, some flat vertices kept."""
    cells = {(draw(st.integers(0, 3)), draw(st.integers(0, 3)))}
    moves = draw(st.lists(st.tuples(st.integers(0, 15), st.sampled_from(
        [(1, 0), (-1, 0), (0, 1), (0, -1)])), min_size=1, max_size=8))
    for idx, (dx, dy) in moves:
        base = sorted(cells)[idx % len(cells)]
        c = (base[0] + dx, base[1] + dy)
        if 0 <= c[0] < 4 and 0 <= c[1] < 4 and c not in cells and _trace_cells(cells | {c}):
            cells.add(c)
    pts = _trace_cells(cells)
    assert pts is not None
    keep = draw(st.lists(st.booleans(), min_size=len(pts), max_size=len(pts)))
    out = []
    for i, p in enumerate(pts):
        a, b = pts[i - 1], pts[(i + 1) % len(pts)]
        flat = (p[0] - a[0]) * (b[1] - a[1]) - (p[1] - a[1]) * (b[0] - a[0]) == 0
        if not flat or keep[i]:
            out.append(p)
    return out


@st.composite
def _star(draw: Any) -> list[tuple[int, int]]:
    """Vertices ``r_i d_i`` for distinct integer directions sorted by exact angle."""
    dirs = draw(st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)).filter(
        lambda d: d != (0, 0)), min_size=3, max_size=10, unique_by=lambda d: d))
    # one direction per ray: keep the first of parallel, same-sense directions
    dirs.sort(key=_angle_key)
    uniq = [d for i, d in enumerate(dirs)
            if i == 0 or _angle_key(d) != _angle_key(dirs[i - 1])]
    radii = draw(st.lists(st.integers(1, 3), min_size=len(uniq), max_size=len(uniq)))
    pts = [(d[0] * r, d[1] * r) for d, r in zip(uniq, radii, strict=True)]
    assume(len(set(pts)) == len(pts) and len(pts) >= 3 and _valid(pts))
    return pts


@st.composite
def _zigzag(draw: Any) -> list[tuple[int, int]]:
    """An x-monotone corridor: bottom ``(2i, b_i)``, top ``(2i, b_i + w_i)``, ``w_i >= 1``."""
    k = draw(st.integers(2, 6))
    bottom = draw(st.lists(st.integers(0, 3), min_size=k, max_size=k))
    width = draw(st.lists(st.integers(1, 3), min_size=k, max_size=k))
    low = [(2 * i, b) for i, b in enumerate(bottom)]
    high = [(2 * i, b + w) for i, (b, w) in enumerate(zip(bottom, width, strict=True))]
    pts = low + high[::-1]
    assume(_valid(pts))
    return pts


@st.composite
def _jiggled(draw: Any, base: Any) -> list[tuple[int, int]]:
    """``base`` with a few vertices moved by at most 1 on the grid, kept simple."""
    pts = list(draw(base))
    moves = draw(st.lists(st.tuples(st.integers(0, 63), st.integers(-1, 1), st.integers(-1, 1)),
                          max_size=6))
    for i, dx, dy in moves:
        i %= len(pts)
        cand = pts[:i] + [(pts[i][0] + dx, pts[i][1] + dy)] + pts[i + 1:]
        if _valid(cand):
            pts = cand
    return pts


_POLYGONS = st.one_of(_orthogonal(), _star(), _zigzag(),
                      _jiggled(_orthogonal()), _jiggled(_star()), _jiggled(_zigzag()))

_STATS = {"polygons": 0, "instances": 0, "degenerate": 0}


def _degenerate(P: Polygon) -> bool:
    """Flat vertices, or a line through a reflex vertex and another vertex that passes through a
    third vertex (so some ray shot meets a vertex)."""
    V, n = P.vertices, P.n
    if any(P.is_flat(k) for k in range(n)):
        return True
    for r in P.reflex_vertices():
        for j in range(n):
            for k in range(n):
                if len({r, j, k}) == 3 and cross(V[r], V[j], V[k]) == 0:
                    return True
    return False


# --------------------------------------------------------------------------------------------
# (b) method A against method B


@settings(max_examples=n_examples(35, full=70), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(_POLYGONS)
@example(F1_MIN)
@example(F1_SPIKE)
@example(NOTCH)
@example(POCKET_FLAT)
def test_alternatives_street(pts: list[tuple[int, int]]) -> None:
    """A and B agree on every ordered pair (s, t); B's pairs are symmetric."""
    P = Polygon.from_points(pts)
    pairs_b = set(street_pairs_by_visibility(P))
    _STATS["polygons"] += 1
    _STATS["degenerate"] += _degenerate(P)
    for s in range(P.n):
        for t in range(P.n):
            if s == t:
                continue
            _STATS["instances"] += 1
            S = Street(P, s, t)
            b = (s, t) in pairs_b
            assert b == ((t, s) in pairs_b)
            assert decide_street(S).street == b, (pts, s, t)


@settings(max_examples=n_examples(12), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(_POLYGONS, st.data())
def test_pairs_equal_single_decisions_b(pts: list[tuple[int, int]], data: Any) -> None:
    P = Polygon.from_points(pts)
    s = data.draw(st.integers(0, P.n - 1))
    t = data.draw(st.integers(0, P.n - 2))
    t = t + (t >= s)
    S = Street(P, s, t)
    b = decide_street_by_visibility(S)
    assert b.street == ((s, t) in street_pairs_by_visibility(P))
    if not b.street:
        w = b.witness
        assert w is not None
        assert not _certified_sees(S, w.point, _other(w.chain))
        lam = data.draw(st.fractions(0, 1).filter(lambda q: 0 < q < 1))
        assert not _certified_sees(S, _mid(*w.segment, Q(lam)), _other(w.chain))


@settings(max_examples=n_examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(_POLYGONS, st.data())
@example(F1_MIN, None)
def test_sees_chain_alternative(pts: list[tuple[int, int]], data: Any) -> None:
    """``sees_chain`` (rays) equals the segment oracle at B's own test points, both answers."""
    P = Polygon.from_points(pts)
    if data is None:  # the explicit example: every test point of every edge, s = 0, t = 1
        S, picks = Street(P, 0, 1), [(k, i) for k in range(P.n) for i in range(64)]
    else:
        s = data.draw(st.integers(0, P.n - 1))
        t = data.draw(st.integers(0, P.n - 2))
        S = Street(P, s, t + (t >= s))
        picks = data.draw(st.lists(st.tuples(st.integers(0, P.n - 1), st.integers(0, 63)),
                                   min_size=1, max_size=4))
    for k, i in picks:
        a, b = P.edge(k)
        lams = critical_parameters(P, k)
        probes = lams + [(l0 + l1) / 2 for l0, l1 in zip(lams, lams[1:], strict=False)]
        if data is None and i >= len(probes):
            continue
        x = _mid(a, b, probes[i % len(probes)])
        chain = _other(S.edge_chain(k))
        assert sees_chain(S, x, chain) == _sees_chain_by_segments(S, x, chain), (pts, x)  # type: ignore[arg-type]


# --------------------------------------------------------------------------------------------
# (c) A's witnesses


_SUBS = st.lists(st.tuples(st.fractions(0, 1), st.fractions(0, 1)).filter(
    lambda p: 0 < p[0] < p[1] < 1), min_size=1, max_size=3)


def _check_a_witness(pts: list[tuple[int, int]], subs: list[Any]) -> None:
    P = Polygon.from_points(pts)
    for s in range(P.n):
        for t in range(P.n):
            if s == t:
                continue
            S = Street(P, s, t)
            a = decide_street(S)
            if a.street:
                continue
            w = a.witness
            assert w is not None
            other = _other(w.chain)
            assert not _certified_sees(S, w.point, other), (pts, s, t)
            for lo, hi in subs:
                sub = (_mid(*w.segment, Q(lo)), _mid(*w.segment, Q(hi)))
                assert not _certified_sees(S, _mid(*sub, Q(1, 2)), other), (pts, s, t, sub)


@settings(max_examples=n_examples(40), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(_POLYGONS, _SUBS)
@example(POCKET, [(Fraction(1, 3), Fraction(1, 2))])
def test_component_witness_sees_nothing(pts: list[tuple[int, int]], subs: list[Any]) -> None:
    """Whenever A says "not a street", its witness point and the midpoint of sub-intervals of
    its witness segment see no point of the other chain."""
    _check_a_witness(pts, subs)


# --------------------------------------------------------------------------------------------
# (c') the components through the ray tree and the shared trails, against today's reference


def _components_equal(P: Polygon) -> list[Any]:
    """components() and components_reference() agree field by field (the seen positions as
    tuples, the exit hit with its parameter from the reflex vertex)."""
    from reference.components_reference import components_reference

    got, want = components(P), components_reference(P)
    assert len(got) == len(want)
    for a, b in zip(got, want, strict=True):
        assert (a.kind, a.reflex, a.hit, a.first, a.last, a.exit) == \
            (b.kind, b.reflex, b.hit, b.first, b.last, b.exit), (a, b)
        assert tuple(a.seen) == tuple(b.seen), (a.kind, a.reflex)
        assert a.seen == b.seen and len(a.seen) == len(b.seen)
    return want


def _decisions_equal(P: Polygon, comps_ref: list[Any], pairs: list[tuple[int, int]]) -> None:
    for s, t in pairs:
        S = Street(P, s, t)
        assert decide_street(S).street == decide_street(S, comps=comps_ref).street, (s, t)


def _low_threshold() -> Any:
    """Send even small polygons through the ray tree (its answer must not depend on size)."""
    old = street_module.FAST_RAYS_THRESHOLD
    street_module.FAST_RAYS_THRESHOLD = 3
    return old


@settings(max_examples=n_examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(_POLYGONS)
@example(F1_MIN)
@example(F1_SPIKE)
@example(NOTCH)
@example(POCKET_FLAT)
def test_alternatives_components(pts: list[tuple[int, int]]) -> None:
    """Generated polygons (grid-snapped: collinear runs and rays through vertices on purpose),
    every ordered pair's verdict, with the tree forced on."""
    old = _low_threshold()
    try:
        P = Polygon.from_points(pts)
        ref = _components_equal(P)
        _decisions_equal(P, ref, [(s, t) for s in range(P.n) for t in range(P.n) if s != t])
    finally:
        street_module.FAST_RAYS_THRESHOLD = old


@settings(max_examples=n_examples(25), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.data_too_large])
@given(st.one_of(corridors(max_turns=10), spirals(max_turns=8), zigzag_funnels(max_teeth=8)))
def test_alternatives_components_on_generated_streets(inst: Any) -> None:
    old = _low_threshold()
    try:
        S = inst.street()
        ref = _components_equal(S.polygon)
        assert decide_street(S).street == decide_street(S, comps=ref).street
        assert decide_street(S).street  # these families are streets by construction
    finally:
        street_module.FAST_RAYS_THRESHOLD = old


def _grazing_comb(teeth: int, dip: Any = None, den: int = 1) -> list[Point]:
    """Teeth whose corners all lie on the line y = 1: every corner's forward ray runs along it
    through every later corner.  Without ``dip`` the corners are joined by edges on the line
    (collinear runs); with it each gap dips to ``y = dip`` (the ray grazes bare corners)."""
    pts: list[Point] = [(Q(0), Q(0)), (Q(4 * teeth), Q(0))]
    for i in reversed(range(teeth)):
        pts += [(Q(4 * i + 3), Q(1)), (Q(4 * i + 3), Q(10)), (Q(4 * i + 1), Q(10)),
                (Q(4 * i + 1), Q(1))]
        if dip is not None and i:
            pts.append((Q(4 * i), Q(dip)))
    return [(x / den, y / den) for x, y in pts]


def _staircase(steps: int) -> list[Point]:
    """A staircase whose step corners lie on the diagonal lines x - y = 0 and x - y = 1: rays
    of reflex corners run through the other corners of their diagonal."""
    low = [(Q(i + (k % 2)), Q(i)) for i in range(steps) for k in range(2)]
    high = [(x - 1, y + 1) for x, y in reversed(low)]
    return low + high


_DEGENERATE = {
    "comb-runs": _grazing_comb(40),
    "comb-runs-thirds": _grazing_comb(40, den=3),
    "comb-bare-corners": _grazing_comb(30, dip=Q(1, 2)),
    "staircase": _staircase(40),
}


@pytest.mark.parametrize("name", sorted(_DEGENERATE))
def test_alternatives_components_on_degenerate_streets(name: str) -> None:
    """Grazing combs (collinear runs and bare corners), non-dyadic coordinates, rays through
    vertices, above the tree's threshold; verdicts for a spread of (s, t)."""
    P = Polygon.from_points(_DEGENERATE[name])
    ref = _components_equal(P)
    n = P.n
    # every component is compared above; the default run decides a tenth of the (s, t) spread
    # (about 35 pairs: 23 ms a pair, twice), the full run all ~350 of it
    ds, dt = full_or((23, 29), (7, 11))
    _decisions_equal(P, ref, [(s, t) for s in range(0, n, ds) for t in range(3, n, dt) if s != t])


def test_grazing_comb_shoots_each_graze_once() -> None:
    """The continuation of a graze is shared: on a comb of k teeth whose corner rays all run
    along one line, the rays of all corners meet O(k^2) boundary points in total, but the
    trails take O(k) shots and collinear steps (the reference re-scans O(k^2) times)."""
    teeth = 40
    P = Polygon.from_points(_grazing_comb(teeth))
    trails = street_module._Trails(P)
    V, n = P.vertices, P.n
    total = 0
    for r in P.reflex_vertices():
        for nb in (V[r - 1], V[(r + 1) % n]):
            v = V[r]
            d = (v[0] - nb[0], v[1] - nb[1])
            node = trails.follow(d, P.ray_first_hit(v, d))
            total += len(trails.positions(node))
    assert total > teeth * teeth  # the seen lists really are quadratic in total
    assert trails.shots + trails.runs <= 4 * n


# --------------------------------------------------------------------------------------------
# (d) street_pairs


@settings(max_examples=n_examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(_POLYGONS)
@example(NOTCH)
@example(SPIRAL)
def test_street_pairs_equal_single_decisions(pts: list[tuple[int, int]]) -> None:
    P = Polygon.from_points(pts)
    assert street_pairs(P) == [(s, t) for s in range(P.n) for t in range(P.n)
                               if s != t and decide_street(Street(P, s, t)).street]


@settings(max_examples=n_examples(6, full=15), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(_POLYGONS)
def test_reversal(pts: list[tuple[int, int]]) -> None:
    """Clockwise input of the same polygon gives the same street pairs (input indices)."""
    P, Pr = Polygon.from_points(pts), Polygon.from_points(pts[::-1])
    n = P.n

    def as_input(Poly: Polygon, pairs: list[tuple[int, int]], rev: bool) -> set[tuple[int, int]]:
        out = set()
        for s, t in pairs:
            i, j = Poly.input_index(s), Poly.input_index(t)
            out.add((n - 1 - i, n - 1 - j) if rev else (i, j))
        return out

    assert as_input(P, street_pairs_by_visibility(P), False) == \
        as_input(Pr, street_pairs_by_visibility(Pr), True)


def test_report_counts(capsys: Any) -> None:
    """Print the agreement counts of ``test_alternatives_up_to_f1`` (run after it)."""
    with capsys.disabled():
        print(f"\nstreet-check: {_STATS}")
