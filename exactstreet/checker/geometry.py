"""The checker's geometry: points with provenance, the polygon, segments inside it, and the
critical segments re-derived (standard library only).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from .fields import get_field, index_field, point_field
from .numbers import Fail, is_q, sign, sqrt

__all__ = [
    "Poly",
    "Pt",
    "check_simple",
    "dist",
    "segment_inside",
]

# -- points with provenance --------------------------------------------------------------------


@dataclass
class Pt:
    """A point; ``lines`` are rational lines ``(A, B)`` it lies on *by construction*."""

    x: Any
    y: Any
    lines: list[tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]]] = field(
        default_factory=list)
    #: ``(start, vertex)`` when the point was built as ``start + f (vertex - start)``: it lies
    #: on the line of those two points by construction (that line need not be rational).
    on2: tuple[Any, Any] | None = None

    @property
    def rational(self) -> bool:
        return is_q(self.x) and is_q(self.y)

    def q(self) -> tuple[Fraction, Fraction]:
        return (self.x, self.y)


def cross_q(a: Any, b: Any, c: Any) -> Any:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_line_q(line: Any, c: Any) -> bool:
    return cross_q(line[0], line[1], c) == 0


def known_on(p: Pt, line: Any) -> bool:
    """``p`` lies on the rational line ``line``, exactly or by construction."""
    if p.rational:
        return _on_line_q(line, p.q())
    return any(_on_line_q(line, k[0]) and _on_line_q(line, k[1]) for k in p.lines)


def orient(a: Pt, b: Pt, c: Pt, what: str) -> int:
    """Sign of ``cross(b - a, c - a)``: exact, zero by construction, or by intervals."""
    pts = (a, b, c)
    if all(p.rational for p in pts):
        return sign(cross_q(a.q(), b.q(), c.q()))
    if _same(a, b) or _same(b, c) or _same(a, c):
        return 0
    for i, x in enumerate(pts):
        if x.on2 is not None:
            y, z = (p for j, p in enumerate(pts) if j != i)
            if (_same(x.on2[0], y) and _same(x.on2[1], z)) or \
                    (_same(x.on2[0], z) and _same(x.on2[1], y)):
                return 0
    cands = [k for p in pts if not p.rational for k in p.lines]
    rat = [p.q() for p in pts if p.rational]
    if len(rat) >= 2 and rat[0] != rat[1]:
        cands.append((rat[0], rat[1]))
    for line in cands:
        if line[0] != line[1] and all(known_on(p, line) for p in pts):
            return 0
    val = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
    return sign(val, what)


def _same(a: Pt, b: Pt) -> bool:
    """The same point: the same construction, or equal rational points."""
    return a is b or (a.rational and b.rational and a.q() == b.q())


def dot_pt(a: Pt, b: Pt, c: Pt) -> Any:
    """``(b - a) . (c - a)``."""
    return (b.x - a.x) * (c.x - a.x) + (b.y - a.y) * (c.y - a.y)


def dist(a: Pt, b: Pt) -> Any:
    dx, dy = b.x - a.x, b.y - a.y
    return sqrt(dx * dx + dy * dy)


# -- the polygon -------------------------------------------------------------------------------


class Poly:
    """The instance's polygon: input vertices, with its own exact tests (counter-clockwise
    internally; indices stay input indices)."""

    def __init__(self, verts: list[tuple[Fraction, Fraction]]) -> None:
        self.v = verts
        self.n = len(verts)
        area2 = sum(verts[i][0] * verts[(i + 1) % self.n][1]
                    - verts[(i + 1) % self.n][0] * verts[i][1] for i in range(self.n))
        self.ccw = area2 > 0
        self.pts = [Pt(x, y) for x, y in verts]

    def succ(self, i: int) -> int:
        """The next vertex counter-clockwise."""
        return (i + 1) % self.n if self.ccw else (i - 1) % self.n

    def pred(self, i: int) -> int:
        return (i - 1) % self.n if self.ccw else (i + 1) % self.n

    def edges(self) -> list[tuple[int, int]]:
        """Edges as ``(a, b)`` with the interior to the left of ``a -> b``."""
        return [(i, self.succ(i)) for i in range(self.n)]

    def reflex(self, i: int) -> bool:
        a, b, c = self.v[self.pred(i)], self.v[i], self.v[self.succ(i)]
        return cross_q(a, b, c) < 0


def _seg_rel_q(a: Any, b: Any, c: Any, d: Any) -> bool:
    """Whether closed segments ``ab`` and ``cd`` (rational) meet."""
    def o(p: Any, q: Any, r: Any) -> int:
        v = cross_q(p, q, r)
        return (v > 0) - (v < 0)

    def within(p: Any, q: Any, r: Any) -> bool:  # r on line pq: inside the closed box
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and \
            min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    o1, o2, o3, o4 = o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return (o1 == 0 and within(a, b, c)) or (o2 == 0 and within(a, b, d)) or \
        (o3 == 0 and within(c, d, a)) or (o4 == 0 and within(c, d, b))


def check_simple(verts: list[Any], where: str) -> None:
    """O(n^2) exact simplicity: >= 3 distinct vertices, non-zero area, non-adjacent edges
    disjoint, adjacent edges meeting only at their common vertex."""
    n = len(verts)
    if n < 3:
        raise Fail(where, f"a polygon needs at least 3 vertices, got {n}")
    seen: dict[Any, int] = {}
    for i, p in enumerate(verts):
        if p in seen:
            raise Fail(f"{where}[{i}]", f"repeats vertex {seen[p]}")
        seen[p] = i
    if all(cross_q(verts[0], verts[1], p) == 0 for p in verts[2:]):
        raise Fail(where, "zero area: all vertices are collinear")
    for i in range(n):
        a, b, c = verts[i - 1], verts[i], verts[(i + 1) % n]
        ab = (a[0] - b[0], a[1] - b[1])
        cb = (c[0] - b[0], c[1] - b[1])
        if ab[0] * cb[1] - ab[1] * cb[0] == 0 and ab[0] * cb[0] + ab[1] * cb[1] > 0:
            raise Fail(f"{where}[{i}]", "a spike: its two edges overlap")
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _seg_rel_q(verts[i], verts[(i + 1) % n], verts[j], verts[(j + 1) % n]):
                raise Fail(where, f"edges {i} and {j} meet: the polygon is not simple")


def _in_cone(P: Poly, w: int, p: Pt, q: Pt, what: str) -> bool:
    """Does the segment from the vertex ``w`` (on line ``pq``) in direction ``q - p`` start in
    the closed polygon?  Signs ``cross(e, d)`` are written as orientations of ``p, q`` and the
    edge's far end, so a direction along an edge is zero by construction."""
    a, b = P.pts[P.succ(w)], P.pts[P.pred(w)]  # e_out = a - w, e_in = b - w
    # sign(cross(x - w, q - p)) = -orient(p, q, x) because w lies on line pq
    c_out = -orient(p, q, a, what)  # cross(e_out, d)
    c_in = -orient(p, q, b, what)   # cross(e_in, d)
    turn = cross_q(P.v[P.pred(w)], P.v[w], P.v[P.succ(w)])
    if turn > 0:  # convex: d between e_out and e_in counter-clockwise
        return c_out >= 0 and c_in <= 0
    if turn == 0:  # straight angle: the left half-plane of the edge
        return c_out >= 0
    # reflex: not strictly inside the exterior wedge from e_in to e_out
    return not (c_in > 0 and c_out < 0)


def segment_inside(P: Poly, p: Pt, q: Pt, where: str) -> None:
    """Fail unless the closed segment ``pq`` lies in the closed polygon.  Precondition: ``p``
    is in it (a vertex, or the end of a segment an earlier step proved inside).

    Method: a proper crossing of an edge fails; otherwise the segment meets the boundary only
    at vertices on it (and along edges between such vertices), so it is cut there into pieces
    that are each entirely inside, on the boundary or outside; each piece is classified by the
    direction at its start (interior cone at a vertex, side of an edge, or an interior point).
    """
    if p is q or (p.rational and q.rational and p.q() == q.q()):
        return
    what = f"a sign on {where}"
    verts = P.pts
    sides: dict[int, int] = {}

    def side(w: int) -> int:
        # the side of line pq that vertex w is on, decided once: each vertex ends two edges and
        # is looked at again for contacts, and at an algebraic end one decision is a ball
        # evaluation (the same calls as without the memo, in the same order, minus repeats)
        if w not in sides:
            sides[w] = orient(p, q, verts[w], what)
        return sides[w]

    for (ia, ib) in P.edges():
        A, B = verts[ia], verts[ib]
        s1, s2 = side(ia), side(ib)
        if s1 * s2 < 0:
            s3, s4 = orient(A, B, p, what), orient(A, B, q, what)
            if s3 * s4 < 0:
                raise Fail(where, f"the segment crosses edge ({ia}, {ib}): it leaves the "
                                  f"polygon")
    d2 = dot_pt(p, q, q)
    contacts: list[int] = []
    start_vertex: int | None = None
    for w in range(P.n):
        W = verts[w]
        if p.rational and p.q() == W.q():
            start_vertex = w
            continue
        if q.rational and q.q() == W.q():
            continue
        if side(w) != 0:
            continue
        t = dot_pt(p, q, W)
        if sign(t, what) > 0 and sign(t - d2, what) < 0:
            contacts.append(w)
    # sort the contacts along the segment (distinct vertices on one line: never equal)
    def cmp(a: int, b: int) -> int:
        return sign(dot_pt(p, q, verts[a]) - dot_pt(p, q, verts[b]), what)

    contacts.sort(key=functools.cmp_to_key(cmp))
    # the first piece, from p
    if start_vertex is not None:
        if not _in_cone(P, start_vertex, p, q, what):
            raise Fail(where, f"the segment leaves the polygon at vertex {start_vertex}")
    else:
        for (ia, ib) in P.edges():
            A, B = verts[ia], verts[ib]
            if orient(A, B, p, what) != 0:
                continue
            ta = dot_pt(A, B, p)
            if sign(ta, what) < 0 or sign(ta - dot_pt(A, B, B), what) > 0:
                continue
            # p on edge (A, B): the direction must not point to its right (outside)
            if orient(A, B, q, what) < 0:
                raise Fail(where, f"the segment leaves the polygon across edge ({ia}, {ib})")
    for w in contacts:
        if not _in_cone(P, w, p, q, what):
            raise Fail(where, f"the segment leaves the polygon at vertex {w}")


# -- critical segments, re-derived -----------------------------------------------------------


def _locate_q(P: Poly, m: Any) -> int:
    """Closed point location of a rational point: 1 inside or on the boundary, 0 outside."""
    inside = False
    for ia, ib in P.edges():
        a, b = P.v[ia], P.v[ib]
        if cross_q(a, b, m) == 0 and min(a[0], b[0]) <= m[0] <= max(a[0], b[0]) and \
                min(a[1], b[1]) <= m[1] <= max(a[1], b[1]):
            return 1
        if (a[1] > m[1]) != (b[1] > m[1]):
            x = a[0] + (m[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > m[0]:
                inside = not inside
    return 1 if inside else 0


def ray_exit(P: Poly, o: Any, d: Any) -> Any:
    """Where the ray ``o + lam d`` (``o`` a vertex, rational ``d``) first leaves the closed
    polygon; ``o`` itself when it starts outside.  Grazing contacts do not stop it (the pieces
    between boundary contacts are located by their midpoints)."""
    params: set[Fraction] = set()
    for ia, ib in P.edges():
        a, b = P.v[ia], P.v[ib]
        e = (b[0] - a[0], b[1] - a[1])
        den = d[0] * e[1] - d[1] * e[0]
        oa = (a[0] - o[0], a[1] - o[1])
        if den == 0:
            if oa[0] * d[1] - oa[1] * d[0] == 0:  # collinear: both ends are contacts
                dd = d[0] * d[0] + d[1] * d[1]
                for x in (a, b):
                    lam = ((x[0] - o[0]) * d[0] + (x[1] - o[1]) * d[1]) / dd
                    if lam > 0:
                        params.add(lam)
            continue
        lam = (oa[0] * e[1] - oa[1] * e[0]) / den
        mu = (oa[0] * d[1] - oa[1] * d[0]) / den
        if lam > 0 and 0 <= mu <= 1:
            params.add(lam)
    prev = Fraction(0)
    for lam in sorted(params):
        mid = (prev + lam) / 2
        if not _locate_q(P, (o[0] + mid * d[0], o[1] + mid * d[1])):
            return (o[0] + prev * d[0], o[1] + prev * d[1])
        prev = lam
    return (o[0] + prev * d[0], o[1] + prev * d[1])


def _tangent_at(P: Poly, x: int, u: Any, w: Any) -> bool:
    """No edge of vertex ``x`` strictly crosses the line ``u w``."""
    s1 = cross_q(u, w, P.v[P.pred(x)])
    s2 = cross_q(u, w, P.v[P.succ(x)])
    return not (s1 * s2 < 0)


def _critical_ok(P: Poly, t: int, kind: str, verts: list[int], a: Any, b: Any) -> str | None:
    """``None`` if ``[a, b]`` is the critical segment an event of ``kind`` at ``verts`` needs,
    else why not.  Inflection ray of reflex ``r`` (appearance/disappearance of ``r``): from
    ``r`` along an edge of ``r`` extended, to the exit.  Merge/split of ``(u, w)``: the ray
    beyond ``u`` away from ``w`` to the exit, ``u w`` a bitangent (mutually visible reflex
    vertices, tangent at both) or an edge between two reflex vertices.  Target seen/lost: the
    ray beyond a reflex ``r != t`` away from ``t``, to the exit."""
    def ray_from(r: int, away: Any) -> str | None:
        if not P.reflex(r):
            return f"vertex {r} is not reflex"
        o = P.v[r]
        if a != o:
            return f"the line does not start at vertex {r}"
        d = (o[0] - away[0], o[1] - away[1])
        x = ray_exit(P, o, d)
        if x == o:
            return "the ray starts outside the polygon"
        return None if x == b else "the line does not end where its ray leaves the polygon"

    if kind in ("appearance", "disappearance"):
        if len(verts) != 1:
            return "expected one vertex"
        r = verts[0]
        for q in (P.pred(r), P.succ(r)):
            if ray_from(r, P.v[q]) is None:
                return None
        return f"not an inflection ray of vertex {r}"
    if kind in ("merge", "split"):
        if len(verts) != 2:
            return "expected two vertices"
        u, w = verts
        if u == w:  # else the ray "away from w" has no direction
            return f"vertex {u} twice"
        why = ray_from(u, P.v[w])
        if why:
            return why
        if w in (P.pred(u), P.succ(u)):
            return None if P.reflex(w) else f"vertex {w} is not reflex"
        if not P.reflex(w):
            return f"vertex {w} is not reflex"
        if not (_tangent_at(P, u, P.v[u], P.v[w]) and _tangent_at(P, w, P.v[u], P.v[w])):
            return f"the line of {u} and {w} is not tangent at both"
        try:
            segment_inside(P, P.pts[u], P.pts[w], "bitangent")
        except Fail:
            return f"vertices {u} and {w} do not see each other"
        return None
    if kind in ("target-seen", "target-lost"):
        for r in range(P.n):
            if r != t and P.v[r] == a:
                return ray_from(r, P.v[t])
        return "the line does not start at a vertex"
    return f"an event of kind {kind!r} has no critical line"


def check_events(P: Poly, t: int, W: Any, moves: list[Any], where: str) -> None:
    """Every event names where it happened (the move's start or stop); an event with a line
    lies on it (exactly or by construction), and the line is the critical segment its kind
    needs, re-derived by :func:`_critical_ok`."""
    for i, m in enumerate(moves):
        evs = get_field(m, "events", f"{where}.moves[{i}]", list)
        if m.get("reason") == "event" and not any(
                isinstance(ev, dict) and ev.get("at") == "stop" for ev in evs):
            raise Fail(f"{where}.moves[{i}].events", "the move stopped at an event, but no "
                                                     "event is listed at its stop")
        for j, ev in enumerate(evs):
            w = f"{where}.moves[{i}].events[{j}]"
            kind = get_field(ev, "kind", w, str)
            at = get_field(ev, "at", w, str)
            if at not in ("start", "stop"):
                raise Fail(f"{w}.at", "expected 'start' or 'stop'")
            vs = [index_field(v, P.n, f"{w}.vertices[{k}]")
                  for k, v in enumerate(get_field(ev, "vertices", w, list))]
            line = ev.get("line")
            if line is None:
                continue
            if not isinstance(line, list) or len(line) != 2:
                raise Fail(f"{w}.line", "expected two points")
            a, b = point_field(line[0], f"{w}.line[0]"), point_field(line[1], f"{w}.line[1]")
            if a == b:
                raise Fail(f"{w}.line", "a single point is not a line")
            pt = W.pts[i + 1] if at == "stop" else W.pts[i]
            if orient(Pt(*a), Pt(*b), pt, f"the event point at {w}") != 0:
                raise Fail(w, f"the event's point (path[{i + 1 if at == 'stop' else i}]) is "
                              "not on its line")
            why = _critical_ok(P, t, kind, vs, a, b)
            if why:
                raise Fail(f"{w}.line", f"not a critical segment of a {kind}: {why}")
