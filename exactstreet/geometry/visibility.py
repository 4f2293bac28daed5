"""Closed visibility in a simple polygon: segment visibility and the visibility region of a point.

Based on: T. Asano, "An efficient algorithm for finding the visibility polygon for a polygonal
region with holes", Trans. IECE Japan E68(9), 1985 (the rotational sweep used here); docs/design.md
sections 2.2 and 2.3 (closed visibility: ``p`` sees ``q`` iff the segment ``pq`` lies in the
closed polygon, so grazing a vertex or running along an edge counts as seeing).  CGAL's
Visibility_2 package is the model for the two outputs (regularized region, needles on request).

Every decision is an exact sign of a cross or dot product; no angle is computed.  Angular order
is decided by a half-plane bit and an exact cotangent.  The polygon's vertices are rationals; the
query point may have :class:`~exactstreet.numbers.algebraic.Real` coordinates (a robot position
after a metric step), and then every sign is decided exactly by :mod:`exactstreet.numbers.algebraic`
(balls, then its exact routes).  All code below is generic: divisions go through
:func:`~exactstreet.geometry.kernel.exact_div`, sorting uses only exact comparisons.  Cost: a
reading at a Real point is about 10-15 times one at a rational point
(``benchmarks/bench_events.py``).

Terms used throughout (``q`` the query point, directions are vectors from ``q``):

* a **critical direction** is the direction from ``q`` of at least one vertex (other than ``q``);
  between two consecutive ones lies an open **sector**, whose rays meet no vertex, so the first
  boundary point on each of its rays lies inside one edge, the same edge for the whole sector
  (the sector's *front edge*);
* along a critical direction ``d``, ``before`` / ``after`` are the limits of the boundary of the
  region as the direction tends to ``d`` clockwise / counter-clockwise (the front edges of the
  two neighbouring sectors met by the ray ``d``), and ``exit`` is where the ray from ``q`` along
  ``d`` leaves the closed polygon (grazing contacts do not stop it);
* the regularized region is the closure of the interior of the closed visibility region; along a
  critical direction it reaches ``max(before, after)``; whatever lies between that point and
  ``exit`` is a **needle** (zero width: seen by closed visibility, dropped by regularization);
* a **window** belongs to each reflex vertex ``v != q`` that ``q`` sees and past which the ray
  from ``q`` continues inside the closed polygon: the segment from ``v`` to ``exit`` on that ray.
  These are exactly the gaps of :mod:`exactstreet.robot.gaps`.
"""

from __future__ import annotations

import math
import weakref
from bisect import bisect_left, insort
from dataclasses import dataclass
from enum import IntEnum
from fractions import Fraction
from functools import cmp_to_key
from typing import Any

from ..errors import InputError, UndecidedError
from ..numbers.algebraic.real import enclosure, is_real, sign
from ..numbers.rational import Q, parse_rational
from .filters import locate_ball, point_sides
from .kernel import Point, cross, exact_div
from .polygon import Location, Polygon
from .simplicity import format_point
from .triangulation import is_triangulated

__all__ = [
    "CriticalRay",
    "Side",
    "VisibilityRegion",
    "Window",
    "canonical_point",
    "exact_point",
    "is_visible",
    "visibility_polygon",
    "visible_between",
    "windows_at",
    "windows_of",
]


class Side(IntEnum):
    """Side of the directed line ``q -> v`` on which the edges of a window's vertex lie."""

    #: Clockwise of the ray (the hidden part of the polygon is to the right).
    RIGHT = -1
    #: Counter-clockwise of the ray (the hidden part is to the left).
    LEFT = 1


@dataclass(frozen=True, slots=True)
class Window:
    """The window of a visible reflex vertex: from ``point`` (vertex ``vertex``, internal index)
    along the ray from the query point to ``exit``, where that ray leaves the closed polygon.
    ``side`` is where the vertex's edges lie (an edge along the ray counts as neither side)."""

    vertex: int
    point: Point
    exit: Point
    side: Side


@dataclass(frozen=True, slots=True)
class CriticalRay:
    """What the sweep records along one critical direction (see the module docstring).

    ``direction`` is ``w - q`` for the nearest vertex ``w`` on the ray; ``vertices`` are all
    vertices on the ray by increasing distance (visible or not).  ``before`` is ``None`` at the
    first direction of a boundary query's cone and ``after`` at its last one, where the region's
    boundary runs back to ``q`` instead.
    """

    direction: Point
    vertices: tuple[int, ...]
    before: Point | None
    after: Point | None
    exit: Point
    #: The vertex at ``exit`` when the ray leaves the polygon at a vertex of ``vertices``.
    exit_vertex: int | None = None
    #: The edge whose interior holds ``exit`` when the ray leaves inside an edge (``None`` at a
    #: vertex, and at the two ends of a boundary query's cone, whose exit is shot apart).
    exit_edge: int | None = None


@dataclass(frozen=True)
class VisibilityRegion:
    """The visibility region of ``query`` in a polygon (built by :func:`visibility_polygon`).

    ``boundary`` is the regularized region as a counter-clockwise cycle of exact points with no
    three consecutive points collinear (a polygon vertex lying inside a straight stretch of the
    region's boundary is *not* kept; CGAL keeps such vertices, so compare with CGAL modulo
    collinear vertices), starting at its lexicographically smallest point (least ``x``, then
    least ``y``).  ``query`` itself is a vertex of the cycle when it lies on the polygon's boundary
    at a non-straight corner of the region.  ``needles`` (``None`` unless requested) are the
    zero-width segments seen only along a grazing ray, each from its end on the regularized
    region outward.  ``windows`` are in sweep order (angular, then by distance); ``rays`` are the
    sweep's records, in the same order.
    For an interior rational query on a polygon of at least
    :data:`FAST_VISIBILITY_THRESHOLD` vertices, ``rays`` may list only the directions of the
    ends of the edges the triangular expansion reached (hidden vertices elsewhere have none:
    when the expansion ran to its end, see :func:`_rays`); the boundary, windows and needles
    are those of the full sweep (``docs/scale.md``).
    """

    query: Point
    location: Location
    boundary: tuple[Point, ...]
    windows: tuple[Window, ...]
    rays: tuple[CriticalRay, ...]
    needles: tuple[tuple[Point, Point], ...] | None = None

    def segments(self) -> list[tuple[Point, Point]]:
        """The non-regularized output: the edges of ``boundary`` followed by the needles (which
        must have been requested)."""
        if self.needles is None:
            raise ValueError("needles were not computed: call visibility_polygon(..., "
                             "needles=True)")
        cyc = self.boundary
        return [(cyc[i], cyc[(i + 1) % len(cyc)]) for i in range(len(cyc))] + list(self.needles)


# -- input ------------------------------------------------------------------------------------


def _canonical(x: Any) -> Any:
    """One exact number in the kernel's form, with no parsing: a
    :class:`~exactstreet.numbers.algebraic.Real` known to be rational becomes that rational (every
    predicate on it then runs on plain rationals: the enclosure of a rational is the rational
    itself), any other ``Real`` is kept (a robot position after a metric step), a rational
    (``Q``, ``Fraction``, ``int``) becomes a ``Q``.  An exact rational computed by the program (an
    event point, a midpoint) may exceed the input bound ``MAX_BITS``, which guards parsed input and
    the float filters; no float filter ever sees a query point."""
    if is_real(x):
        return enclosure(x, 0)[0] if x.is_rational() else x
    return Q(x.numerator, x.denominator)


def canonical_point(p: Point, /) -> Point:
    """A point the program computed (rational or ``Real`` coordinates) in the kernel's form, with
    no input parsing: what the walk loop passes to :func:`visible_between` and
    :func:`windows_at`.  Parsing is :func:`exact_point`'s, at the boundary.

    >>> canonical_point((Q(1, 2), 3))
    (mpq(1,2), mpq(3,1))
    """
    return (_canonical(p[0]), _canonical(p[1]))


def _coordinate(x: Any, field: str) -> Any:
    """One coordinate of input: an exact number (``Real``, ``Q``, ``Fraction``) is put in the
    kernel's form by :func:`_canonical`, anything else goes through
    :func:`~exactstreet.numbers.rational.parse_rational` (so floats stay refused)."""
    if is_real(x) or type(x) is Q or isinstance(x, Fraction):
        return _canonical(x)
    return parse_rational(x, field)


def exact_point(p: Any, name: str, /) -> Point:
    """A point of input as the kernel takes it: two exact coordinates (rational, or
    :class:`~exactstreet.numbers.algebraic.Real`); strings and integers are parsed exactly, floats
    and anything else refused with an :class:`~exactstreet.errors.InputError` naming ``name``.

    The boundary: the public entry points (:func:`is_visible`, :func:`windows_of`,
    :func:`visibility_polygon`, and above them ``robot.gaps.sense_gaps``) parse here once; the
    walk loop passes exact points to :func:`visible_between` and :func:`windows_at` instead.

    >>> exact_point(("1/2", 3), "p")
    (mpq(1,2), mpq(3,1))
    """
    try:
        x, y = p
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a point (x, y), got {p!r}", field=name) from None
    return (_coordinate(x, f"{name}[0]"), _coordinate(y, f"{name}[1]"))


def _locate(polygon: Polygon, p: Point, name: str) -> tuple[Location, tuple[str, int] | None]:
    # the filtered location gives the same feature and location as the exact methods
    # (:func:`~exactstreet.geometry.filters.locate_ball`); O(n) numpy work instead of O(n) exact
    # decisions, which at a Real point are ball evaluations each
    fast = locate_ball(polygon, p)
    if fast is not None:
        location, feat = fast
        if location == Location.EXTERIOR:
            raise InputError(f"{name} {format_point(p)} lies outside the polygon", field=name)
        return location, feat
    feat = polygon.boundary_feature(p)
    if feat is not None:
        return Location.BOUNDARY, feat
    if polygon.locate(p) == Location.EXTERIOR:
        raise InputError(f"{name} {format_point(p)} lies outside the polygon", field=name)
    return Location.INTERIOR, None


def _cone_allows(polygon: Polygon, feat: tuple[str, int] | None, d: Point) -> bool:
    """Whether direction ``d`` from a point at ``feat`` starts into the closed polygon."""
    return polygon.starts_inside(feat, d)


# -- exact ray exit, O(n) ---------------------------------------------------------------------


def _exit_param(polygon: Polygon, o: Point, d: Point, on_ray: int | None = None) -> Any:
    """Parameter ``lam > 0`` of the first point where the ray ``o + lam*d`` leaves the closed
    polygon; precondition: the ray starts into the closed polygon.  ``on_ray``: the index of a
    vertex known to lie on the ray (the target ``o + d`` itself), whose side is 0 by
    construction — for an algebraic ``o`` the expression ``d x (v - o)`` would otherwise need
    an exact zero test, which deep positions make too costly to decide.

    Why it suffices to look at two kinds of candidates: until it leaves, the ray is inside; it
    leaves either by crossing an edge at a point interior to that edge (transversally: the other
    side is exterior) or at a vertex whose closed interior cone does not contain ``d``.  Running
    along an edge keeps it in the closed polygon up to that edge's endpoint, a vertex.  O(n).
    """
    ox, oy = o
    dx, dy = d
    best = None
    pts = polygon.vertices
    n = len(pts)
    # signs of the sides: certified by the float filter where it can (point_sides, exact
    # signs), the exact expression elsewhere; only the signs are used below
    fast = point_sides(polygon, o, d)
    side: list[Any] = []
    for k, (x, y) in enumerate(pts):
        if k == on_ray:
            side.append(0)
        elif fast is not None and fast[0][k]:
            side.append(int(fast[0][k]))
        else:
            s = dx * (y - oy) - dy * (x - ox)
            side.append(1 if s > 0 else (-1 if s < 0 else 0))
    # the candidates: edges crossed at an interior point, vertices on the line.  With the
    # filter, each has a certified enclosure [lo, hi] of its projection along d (an edge's
    # crossing lies between its ends' projections): an edge crossed behind o (hi < 0) is
    # skipped, and the rest are taken by increasing lo until lo exceeds the best's hi (then it
    # is certainly farther: same minimum, decided by the same exact comparisons)
    cands: list[tuple[float, float, int, bool]] = []
    for k in range(n):
        s0, s1 = side[k], side[(k + 1) % n]
        if s0 * s1 < 0:
            if fast is None:
                cands.append((0.0, 0.0, k, True))
            else:
                k1 = (k + 1) % n
                hi = max(fast[2][k], fast[2][k1])
                if hi >= 0:
                    cands.append((min(fast[1][k], fast[1][k1]), hi, k, True))
        if s0 == 0:
            cands.append((0.0, 0.0, k, False) if fast is None else
                         (fast[1][k], fast[2][k], k, False))
    if fast is not None:
        cands.sort(key=lambda c: (c[0], c[2], c[3]))
    best_hi = None
    for low, high, k, is_edge in cands:
        if best_hi is not None and low > best_hi:
            break
        lam = None
        if is_edge:
            (ax, ay), (bx, by) = pts[k], pts[(k + 1) % n]
            ex, ey = bx - ax, by - ay
            den = dx * ey - dy * ex
            num = (ax - ox) * ey - (ay - oy) * ex
            if (num > 0) == (den > 0) and num != 0:
                lam = exact_div(num, den)
        else:
            x, y = pts[k]
            t = (x - ox) * dx + (y - oy) * dy
            if t > 0 and not polygon.cone_contains(k, d):
                lam = exact_div(t, dx * dx + dy * dy)
        if lam is not None and (best is None or lam < best):
            best = lam
            if fast is not None:
                best_hi = high
    if best is None:  # pragma: no cover - a ray from inside a bounded polygon must leave it
        raise AssertionError("a ray from inside a bounded polygon must leave it")
    return best


def is_visible(polygon: Polygon, p: Any, q: Any, /) -> bool:
    """Whether ``p`` sees ``q`` in the closed polygon: the closed segment ``pq`` lies in it.

    Based on: docs/design.md section 2.2 (closed visibility).  Time: O(n).

    ``p`` and ``q`` may be anywhere in the closed polygon (interior, on an edge, at a vertex),
    with rational or :class:`~exactstreet.numbers.algebraic.Real` coordinates.  Degenerate cases,
    all decided exactly: ``p == q`` sees itself; a segment grazing a reflex or convex vertex, or
    running along edges, is visible; a segment leaving the polygon at a vertex (even for a
    zero-length stretch outside) is not.  Raises
    :class:`~exactstreet.errors.InputError` naming a point outside the polygon.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> is_visible(P, (1, 3), (3, 1)), is_visible(P, (0, 4), (4, 0)), is_visible(P, (3, 1), (1, 4))
    (True, True, False)
    >>> is_visible(P, (0, 2), (4, 2))  # grazes the reflex vertex (2, 2), runs along an edge
    True
    """
    return visible_between(polygon, exact_point(p, "p"), exact_point(q, "q"))


def visible_between(polygon: Polygon, p: Point, q: Point, /) -> bool:
    """:func:`is_visible` for points the program computed (no input parsing: they are put in
    the kernel's form by :func:`canonical_point`); what the walk loop calls.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> visible_between(P, (Q(1), Q(3)), (Q(3), Q(1)))
    True
    """
    p = canonical_point(p)
    q = canonical_point(q)
    _, feat = _locate(polygon, p, "p")
    _locate(polygon, q, "q")
    if p == q:
        return True
    d = (q[0] - p[0], q[1] - p[1])
    if not _cone_allows(polygon, feat, d):
        return False
    # q sits at lam = 1 on the ray p + lam*d
    return bool(_exit_param(polygon, p, d, _rational_vertex_index(polygon, q)) >= 1)


def _rational_vertex_index(polygon: Polygon, q: Any) -> int | None:
    """The index of the vertex equal to ``q`` when ``q`` is a rational point, else ``None``
    (an algebraic point is compared with no vertex: that would be an exact zero test)."""
    if any(is_real(c) for c in q):
        return None
    for k, v in enumerate(polygon.vertices):
        if v[0] == q[0] and v[1] == q[1]:
            return k
    return None


# -- the rotational sweep ---------------------------------------------------------------------


def _between(u: Point, v: Point) -> Point:
    """An exact direction strictly inside the counter-clockwise open sweep from ``u`` to
    ``v`` (distinct directions)."""
    c = u[0] * v[1] - u[1] * v[0]
    if c > 0:  # less than pi: any positive combination lies strictly between
        return (u[0] + v[0], u[1] + v[1])
    if c < 0:  # more than pi: the opposite of u + v, which lies in the complementary sweep
        return (-(u[0] + v[0]), -(u[1] + v[1]))
    return (-u[1], u[0])  # exactly pi: u turned by a right angle


def _between_clear(u: Point, v: Point, edges: list[tuple[Any, Any]]) -> Point:
    """A direction strictly inside the counter-clockwise open sweep from ``u`` to ``v``, as
    :func:`_between`, parallel to none of the edge vectors ``edges`` *by a 64-bit ball* when
    one of a few positive combinations ``a u + b v`` is (a sweep of less than pi), else
    :func:`_between`'s.  For an algebraic query the initial active list tests every edge for
    being parallel to this ray (``den == 0``); ``u + v`` can be parallel to an edge by
    construction (the query on the line through the two vertices' midpoint along an edge, as
    at the zig-zag's sample points), and that exact zero test of a deep tower is what left
    zig-zag walks of 50 and 66 vertices undecided (issue 18).  Any ray of the open sector
    gives the same sweep (the order of the active edges is the same along every one of them),
    so only the cost changes.  Floats never decide: a candidate is taken only when every ball
    excludes 0, and the sweep then decides each ``den`` exactly as before."""
    w = _between(u, v)
    if not any(is_real(c) for c in (*u, *v)) or not u[0] * v[1] - u[1] * v[0] > 0:
        return w
    for a, b in ((1, 1), (2, 1), (1, 2), (3, 1), (1, 3), (3, 2), (2, 3)):
        cand = (a * u[0] + b * v[0], a * u[1] + b * v[1])
        for ex, ey in edges:
            try:
                lo, hi = enclosure(cand[0] * ey - cand[1] * ex, 64)
            except UndecidedError:
                # a query that depends on the expectation's parameters (a box's walk) has no
                # number to enclose: keep _between's ray, the old path, whose exact tests the
                # parametric sign decision answers (or splits the box on)
                return w
            if not (lo > 0 or hi < 0):
                break
        else:
            return cand
    return w


def _angle_key(rx: Any, ry: Any) -> tuple[int, int, Any]:
    """Exact sort key of the counter-clockwise angle of ``(rx, ry)`` in ``[0, 2*pi)``: the
    half-plane bit, then (inside a half) the negated cotangent, which increases with the angle
    on each open half; the directions at angle 0 and pi come first in their halves."""
    if ry == 0:
        return (0 if rx > 0 else 1, 0, 0)
    return (0 if ry > 0 else 1, 1, -exact_div(rx, ry))


class _OnceKey:
    """Sort key of a sweep entry ``((half, tier, cot), dist2, index)`` that decides each exact
    difference once (its sign is then cached on the expression)."""

    __slots__ = ("entry",)

    def __init__(self, entry: tuple[Any, ...]) -> None:
        self.entry = entry

    def __lt__(self, other: _OnceKey) -> bool:
        (h1, t1, c1), d1, i1 = self.entry
        (h2, t2, c2), d2, i2 = other.entry
        if (h1, t1) != (h2, t2):
            return (h1, t1) < (h2, t2)
        for a, b in ((c1, c2), (d1, d2)):
            diff = a - b
            if diff != 0:
                return bool(diff < 0)
        return bool(i1 < i2)


def _sweep(polygon: Polygon, q: Point, feat: tuple[str, int] | None, *,
           limits: bool = True, edges: list[int] | None = None) -> list[CriticalRay]:
    """Asano's rotational sweep around ``q``: the critical directions in counter-clockwise
    order, with the limits and the exit along each.

    The active edges (those whose angular span contains the current open sector) are kept in a
    list sorted by distance from ``q`` along the sector's rays.  Edges that meet only at
    endpoints keep their order along every ray that crosses both (two such edges change order
    only by crossing), so each sorted insertion and deletion may compare along any ray of a
    sector in which all compared edges are active: deletions at a direction compare along the
    preceding sector, insertions along the following one.  Edges collinear with ``q`` have an
    empty angular span and never enter; their effect on the exit is through the vertex cones.

    ``limits=False`` skips ``before``/``after`` (left ``None``): the gap sensor needs only the
    exits, and for an algebraic ``q`` each limit is an expression to build.

    ``edges``: sweep only these edges and their endpoints (an interior query; the set must hold
    every edge that meets the closed visibility region: :func:`_candidate_edges`).  Then the
    front edge of every sector, every exit and every limit are those of the full sweep, and the
    directions left out are those of hidden vertices (``docs/scale.md``).
    """
    pts = polygon.vertices
    n = len(pts)
    if edges is None:
        edge_set: range | list[int] = range(n)
        vert_set: range | list[int] = range(n)
    else:
        edge_set = sorted(set(edges))
        vert_set = sorted({e for e in edge_set} | {(e + 1) % n for e in edge_set})
    qx, qy = q
    if feat is None:
        u: Point = (Q(1), Q(0))  # the canonical first direction: the positive x-axis
        skip_v: set[int] = set()
        skip_e: set[int] = set()
        end_key = None
    else:
        kind, k = feat
        if kind == "vertex":
            skip_v, skip_e = {k}, {(k - 1) % n, k}
            last = pts[k - 1]
        else:
            skip_v, skip_e = set(), {k}
            last = pts[k]
        nxt = pts[(k + 1) % n]
        u = (nxt[0] - qx, nxt[1] - qy)  # the cone runs counter-clockwise from edge k's direction
        lx, ly = last[0] - qx, last[1] - qy
        end_key = _angle_key(u[0] * lx + u[1] * ly, u[0] * ly - u[1] * lx)
    ux, uy = u

    entries = []
    for i in vert_set:
        if i in skip_v:
            continue
        x, y = pts[i]
        dx, dy = x - qx, y - qy
        # angles are measured from u: rotate by -angle(u) (and scale by |u|, harmless)
        key = _angle_key(ux * dx + uy * dy, ux * dy - uy * dx)
        if end_key is not None and key > end_key:
            continue  # outside the cone of a boundary query: never seen, never an event
        entries.append((key, dx * dx + dy * dy, i))
    if is_real(qx) or is_real(qy):
        # tuple comparison would decide each algebraic component twice (== then <)
        entries.sort(key=_OnceKey)
    else:
        entries.sort()
    groups: list[list[int]] = []
    gid = [-1] * n
    prev_key = None
    for key, _, i in entries:
        if key != prev_key:
            groups.append([])
            prev_key = key
        groups[-1].append(i)
        gid[i] = len(groups) - 1
    m = len(groups)
    dirs = [(pts[g[0]][0] - qx, pts[g[0]][1] - qy) for g in groups]
    cyclic = feat is None

    # per edge: e = b - a and num = cross(a - q, e); along direction w the edge's line is met
    # at lam = num / cross(w, e)
    ex_: list[Any] = [None] * n
    ey_: list[Any] = [None] * n
    num_: list[Any] = [None] * n
    starts: list[list[int]] = [[] for _ in range(m)]
    ends: list[list[int]] = [[] for _ in range(m)]
    for e in edge_set:
        if e in skip_e:
            continue
        (ax, ay), (bx, by) = pts[e], pts[(e + 1) % n]
        ex, ey = bx - ax, by - ay
        num = (ax - qx) * ey - (ay - qy) * ex
        ex_[e], ey_[e], num_[e] = ex, ey, num
        if num == 0:
            continue  # the edge's line passes through q: empty angular span
        a_first = num > 0  # a -> b turns counter-clockwise around q: the span starts at a
        g_start, g_end = (gid[e], gid[(e + 1) % n]) if a_first else (gid[(e + 1) % n], gid[e])
        if g_start >= 0:
            starts[g_start].append(e)
        if g_end >= 0:
            ends[g_end].append(e)

    # Memoised per (edge, sector) and (edge, direction): for a query with algebraic
    # coordinates every lam is an expression, and comparing an edge's lam with itself (binary
    # search meets the edge it looks for) is then an identity, not an exact zero test.
    lam_memo: dict[tuple[int, int, int], Any] = {}

    def lam(e: int, w: Point, tag: int, idx: int) -> Any:
        k = (e, tag, idx)
        t = lam_memo.get(k)
        if t is None:
            t = lam_memo[k] = exact_div(num_[e], w[0] * ey_[e] - w[1] * ex_[e])
        return t

    def lam_sector(e: int, s: int) -> Any:
        return lam(e, mids[s], 0, s)

    def lam_dir(e: int, i: int) -> Any:
        return lam(e, dirs[i], 1, i)

    def point_on(e: int, i: int) -> Point:
        # an endpoint of e on the ray i is the point itself (e is not collinear with q, so its
        # line meets the ray's line once): keep the vertex's exact representation
        for v in (e, (e + 1) % n):
            if gid[v] == i:
                return pts[v]
        t = lam_dir(e, i)
        return (qx + t * dirs[i][0], qy + t * dirs[i][1])

    def param(p: Point, i: int) -> Any:
        d = dirs[i]
        return exact_div((p[0] - qx) * d[0] + (p[1] - qy) * d[1], d[0] * d[0] + d[1] * d[1])

    # sector s lies between directions s and s + 1 (cyclically for an interior query)
    mids = [_between(dirs[s], dirs[(s + 1) % m]) for s in range(m if cyclic else m - 1)]
    init_sector = m - 1 if cyclic else 0
    if mids and (is_real(qx) or is_real(qy)):
        mids[init_sector] = _between_clear(
            dirs[init_sector], dirs[(init_sector + 1) % m],
            [(ex_[e], ey_[e]) for e in edge_set if e not in skip_e and num_[e] != 0])
    w0 = mids[init_sector]
    active = []
    for e in edge_set:
        if e in skip_e or num_[e] == 0:
            continue
        den = w0[0] * ey_[e] - w0[1] * ex_[e]
        if den == 0:
            continue
        t = lam_sector(e, init_sector)
        if t <= 0:
            continue
        # where the ray w0 meets the edge's line: inside the edge?  (no vertex lies on w0)
        (ax, ay), (bx, by) = pts[e], pts[(e + 1) % n]
        hx, hy = qx + t * w0[0] - ax, qy + t * w0[1] - ay
        mu = hx * ex_[e] + hy * ey_[e]
        if 0 < mu < ex_[e] * ex_[e] + ey_[e] * ey_[e]:
            active.append((t, e))
    # no two edges meet the vertex-free ray w0 at one point: the distances never tie
    active.sort(key=lambda te: te[0])
    order = [e for _, e in active]

    rays: list[CriticalRay] = []
    for i in range(m):
        d = dirs[i]
        boundary_end = not cyclic and (i == 0 or i == m - 1)
        before = after = None
        if limits and not (not cyclic and i == 0):
            before = point_on(order[0], i)
        if boundary_end:
            through = None
        else:
            s_prev = (i - 1) % len(mids)
            for e in ends[i]:
                key = lam_sector(e, s_prev)
                pos = bisect_left(order, key, key=lambda f: lam_sector(f, s_prev))
                assert order[pos] == e, "sweep order broken"
                del order[pos]
            # every edge still active spans d strictly: it crosses the ray d inside the edge
            through = lam_dir(order[0], i) if order else None
            through_edge = order[0] if order else None
            for e in starts[i]:
                insort(order, e, key=lambda f: lam_sector(f, i))
        if limits and not (not cyclic and i == m - 1):
            after = point_on(order[0], i)
        exit_vertex = None
        if boundary_end:
            t_exit = _exit_param(polygon, q, d)
            for v in groups[i]:
                if param(pts[v], i) == t_exit:
                    exit_vertex = v
                    break
        else:
            t_exit = through
            dd = d[0] * d[0] + d[1] * d[1]
            for v in groups[i]:
                if not polygon.cone_contains(v, d):
                    t_v = exact_div((pts[v][0] - qx) * d[0] + (pts[v][1] - qy) * d[1], dd)
                    # `through` lies inside an edge, never at a vertex: the two never tie
                    if t_exit is None or t_v < t_exit:
                        t_exit, exit_vertex = t_v, v
                    break  # vertices are sorted by distance: the first block is the nearest
            assert t_exit is not None, "a ray from inside a bounded polygon must leave it"
        # at a vertex keep the vertex's own exact representation (no expression to compare)
        exit_pt = (pts[exit_vertex] if exit_vertex is not None
                   else (qx + t_exit * d[0], qy + t_exit * d[1]))
        exit_edge = None if boundary_end or exit_vertex is not None else through_edge
        rays.append(CriticalRay(d, tuple(groups[i]), before, after, exit_pt, exit_vertex,
                                exit_edge))
    return rays


# -- the same sweep in an integer frame (interior rational queries) ---------------------------

#: Set to ``False`` to run the generic sweep on the expansion's edges instead of
#: :func:`_sweep_int` (the reference of the integer frame; tests and benchmarks).
INTEGER_SWEEP = True

_FRAMES: weakref.WeakKeyDictionary[Polygon, tuple[int, list[int], list[int]]] = (
    weakref.WeakKeyDictionary())


class _Frame:
    """The integer frame of a rational query ``q``: ``L > 0`` the least common denominator of
    the vertices' and ``q``'s coordinates, and ``xy(k) = (L (x_k - q_x), L (y_k - q_y))``
    (Python integers, computed on demand: an output-sensitive query touches few vertices).

    Translating to ``q`` and scaling by ``L > 0`` changes no sign of a cross or dot product of
    directions from ``q``, no order of ray parameters (``lam = num / den`` has both scaled by
    ``L^2``) and no point (``q + lam d`` with ``d = xy / L``): the code on this frame decides
    every branch on these integers, exactly, and builds each output point as the same
    rational."""

    __slots__ = ("L", "X", "Y", "_cx", "_cy", "_nx", "_ny", "_s")

    def __init__(self, polygon: Polygon, q: Point) -> None:
        fr = _FRAMES.get(polygon)
        if fr is None:
            lp = 1
            for x, y in polygon.vertices:
                lp = math.lcm(lp, int(x.denominator), int(y.denominator))
            fr = (lp, [int(x * lp) for x, _ in polygon.vertices],
                  [int(y * lp) for _, y in polygon.vertices])
            _FRAMES[polygon] = fr
        lp, self._nx, self._ny = fr
        qx, qy = q
        self.L = math.lcm(lp, int(qx.denominator), int(qy.denominator))
        self._s = self.L // lp
        self._cx, self._cy = int(qx * self.L), int(qy * self.L)
        self.X: dict[int, int] = {}
        self.Y: dict[int, int] = {}

    def xy(self, k: int) -> tuple[int, int]:
        x = self.X.get(k)
        if x is None:
            x = self.X[k] = self._nx[k] * self._s - self._cx
            self.Y[k] = self._ny[k] * self._s - self._cy
        return x, self.Y[k]

    def fill(self, ks: Any) -> None:
        for k in ks:
            if k not in self.X:
                self.xy(k)


def _sweep_int(polygon: Polygon, q: Point, edges: list[int], frame: _Frame, *,
               limits: bool = True, needles: bool = False
               ) -> tuple[list[CriticalRay], list[Window], list[tuple[Point, Point]] | None]:
    """:func:`_sweep` of an interior query with rational coordinates on the edge set
    ``edges`` (:func:`_candidate_edges`), the same records (``CriticalRay`` by ``CriticalRay``,
    equal exact points), with every decision on the integers of :class:`_Frame`: the
    angular order by an exact comparator (a float pre-order only makes it nearly sorted, so
    the exact sort costs about one comparison per vertex), and the active list searched by
    cross-multiplied ray parameters instead of rationals built per comparison.  Also returns
    :func:`_windows` and (``needles=True``) :func:`_needles` of those records, computed on the
    same integers (the parameters along each ray are at hand)."""
    pts = polygon.vertices
    n = len(pts)
    qx, qy = q
    edge_set = sorted(set(edges))
    vert_set = sorted(set(edge_set) | {(e + 1) % n for e in edge_set})
    frame.fill(vert_set)
    frame.fill((v - 1) % n for v in vert_set)
    frame.fill((v + 1) % n for v in vert_set)
    L, X, Y = frame.L, frame.X, frame.Y
    # q is interior: no vertex is q, every direction is nonzero
    half = {i: (0 if (Y[i] > 0 or (Y[i] == 0 and X[i] > 0)) else 1) for i in vert_set}

    def cmp(a: int, b: int) -> int:
        ha, hb = half[a], half[b]
        if ha != hb:
            return ha - hb
        c = X[a] * Y[b] - Y[a] * X[b]
        if c:
            return -1 if c > 0 else 1  # within a half the angles differ by less than pi
        da, db = X[a] * X[a] + Y[a] * Y[a], X[b] * X[b] + Y[b] * Y[b]
        if da != db:
            return -1 if da < db else 1
        return a - b

    import numpy as np

    # a float pre-order (a cost choice, never an answer): the exact sort below decides the
    # order; on a nearly sorted list Python's sort makes about one comparison per element
    try:
        xf = np.array([float(X[i]) for i in vert_set])
        yf = np.array([float(Y[i]) for i in vert_set])
    except OverflowError:  # beyond doubles (called past FRAME_MAX_BITS): no pre-order
        pre = list(vert_set)
    else:
        va = np.array(vert_set, dtype=np.intp)
        ang = np.arctan2(yf, xf)
        ang = np.where(ang < 0, ang + 2 * math.pi, ang)
        pre = va[np.lexsort((va, np.hypot(xf, yf), ang))].tolist()
    order_v = sorted(pre, key=cmp_to_key(cmp))
    groups: list[list[int]] = []
    gid = [-1] * n
    prev = -1
    for i in order_v:
        if prev < 0 or half[prev] != half[i] or X[prev] * Y[i] != Y[prev] * X[i]:
            groups.append([])
        groups[-1].append(i)
        gid[i] = len(groups) - 1
        prev = i
    m = len(groups)
    dirs = [(X[g[0]], Y[g[0]]) for g in groups]

    # per edge with num != 0: |num| and the edge vector times the sign of num, so that along
    # a ray w the parameter is lam = NUM / (w x SE), its denominator positive where w crosses
    # the edge at a positive parameter (the only comparisons made: active edges)
    NUM = [0] * n  # |num|: lam = num / cross(w, e), num = cross(a - q, e)
    SEX = [0] * n
    SEY = [0] * n
    NEG = [0] * n  # 1 where num < 0
    live: list[int] = []
    starts: list[list[int]] = [[] for _ in range(m)]
    ends: list[list[int]] = [[] for _ in range(m)]
    for e in edge_set:
        a, b = e, (e + 1) % n
        xa, ya = X[a], Y[a]
        ex, ey = X[b] - xa, Y[b] - ya
        num = xa * ey - ya * ex
        if num == 0:
            continue  # the edge's line passes through q: empty angular span
        live.append(e)
        if num > 0:
            NUM[e], SEX[e], SEY[e] = num, ex, ey
            starts[gid[a]].append(e)
            ends[gid[b]].append(e)
        else:
            NUM[e], SEX[e], SEY[e], NEG[e] = -num, -ex, -ey, 1
            starts[gid[b]].append(e)
            ends[gid[a]].append(e)
    mids = [_between(dirs[s], dirs[(s + 1) % m]) for s in range(m)]

    def search(order: list[int], e: int, w: Point, right: bool) -> int:
        # bisect (left or right) of e's parameter along the sector ray w among the active
        # edges (each crossed by w at a positive parameter: positive denominators); the
        # front edge first (a visible vertex's edges enter or leave there), then a bisection
        wx, wy = w
        ne = NUM[e]
        de = wx * SEY[e] - wy * SEX[e]
        size = len(order)
        if not size:
            return 0
        f = order[0]
        lhs, rhs = NUM[f] * de, ne * (wx * SEY[f] - wy * SEX[f])
        if not (lhs < rhs or (right and lhs == rhs)):
            return 0
        lo, hi = 1, size
        while lo < hi:
            mid = (lo + hi) >> 1
            f = order[mid]
            lhs, rhs = NUM[f] * de, ne * (wx * SEY[f] - wy * SEX[f])  # lam_f < lam_e: lhs < rhs
            if lhs < rhs or (right and lhs == rhs):
                lo = mid + 1
            else:
                hi = mid
        return lo

    def lam_dir(e: int, i: int) -> tuple[int, int]:
        # (num, den), den > 0: the parameter of e's line along direction i
        dx, dy = dirs[i]
        den = dx * SEY[e] - dy * SEX[e]
        return (NUM[e], den) if den > 0 else (-NUM[e], -den)

    cx, cy = qx * L, qy * L  # integers (as rationals)
    cxi, cyi = int(cx), int(cy)
    assert cxi == cx and cyi == cy

    def at(t: tuple[int, int], i: int) -> Point:
        # q + lam d with lam = num / den and d = dirs[i] / L, one rational per coordinate
        dx, dy = dirs[i]
        num, den = t
        dl = den * L
        return (Q(cxi * den + num * dx, dl), Q(cyi * den + num * dy, dl))

    def limit(e: int, i: int) -> tuple[Point, tuple[int, int]]:
        # the point of edge e along direction i (an endpoint on the ray is the vertex itself,
        # its exact representation kept) and its parameter along dirs[i]
        for v in (e, (e + 1) % n):
            if gid[v] == i:
                dx, dy = dirs[i]
                return pts[v], (X[v] * dx + Y[v] * dy, dx * dx + dy * dy)
        t = lam_dir(e, i)
        return at(t, i), t

    w0x, w0y = mids[m - 1]
    init = []
    for e in live:
        # (num, den) of lam times the sign of num: num > 0
        ex, ey = SEX[e], SEY[e]
        den = w0x * ey - w0y * ex
        if den <= 0:
            continue  # parallel, or lam < 0
        num = NUM[e]
        # the hit h = lam w0 - (a - q) relative to a, inside the edge: 0 < h . e < e . e for
        # the edge vector e = b - a; here mu = den h . (sign of num) e
        mu = num * (w0x * ex + w0y * ey) - (X[e] * ex + Y[e] * ey) * den
        ee = (ex * ex + ey * ey) * den
        if (0 < mu < ee) if NEG[e] == 0 else (-ee < mu < 0):
            init.append((Q(num, den), e))
    init.sort()  # no two edges meet the vertex-free ray w0 at one point
    order = [e for _, e in init]

    rays: list[CriticalRay] = []
    windows: list[Window] = []
    needle_list: list[tuple[Point, Point]] | None = [] if needles else None

    is_reflex = polygon.is_reflex
    for i in range(m):
        d = dirs[i]
        dx, dy = d
        dd = dx * dx + dy * dy
        before = after = None
        f_before = order[0] if order else -1
        if limits:
            before, tb = limit(f_before, i)
        if ends[i]:
            w_prev = mids[i - 1]
            for e in ends[i]:
                pos = search(order, e, w_prev, False)
                assert order[pos] == e, "sweep order broken"
                del order[pos]
        if order:
            f = through_edge = order[0]
            if f == f_before and limits:
                # the front edge survived: it spans d strictly (an edge with an end on the ray
                # ends here), so `before` is its crossing and `tb` the parameter
                t_exit = tb
            else:
                den = dx * SEY[f] - dy * SEX[f]
                # every edge still active spans d strictly: it crosses the ray d inside it
                t_exit = (NUM[f], den) if den > 0 else (-NUM[f], -den)
        else:
            t_exit = through_edge = None
        if starts[i]:
            w = mids[i]
            for e in starts[i]:
                order.insert(search(order, e, w, True), e)
        if limits:
            if order[0] == f_before:
                after, ta = before, tb  # the same edge along the same ray
            else:
                after, ta = limit(order[0], i)
        exit_vertex = None
        grp = groups[i]
        for v in grp:
            if not _cone_contains_int(X, Y, n, v, d):
                tv = (X[v] * dx + Y[v] * dy, dd)
                if t_exit is None or tv[0] * t_exit[1] < t_exit[0] * dd:
                    t_exit, exit_vertex = tv, v
                break
        assert t_exit is not None, "a ray from inside a bounded polygon must leave it"
        g0 = pts[grp[0]]
        if exit_vertex is not None:
            exit_pt = pts[exit_vertex]
            through_edge = None
        else:
            te0, te1 = t_exit
            dl = te1 * L
            exit_pt = (Q(cxi * te1 + te0 * dx, dl), Q(cyi * te1 + te0 * dy, dl))
        rays.append(CriticalRay((g0[0] - qx, g0[1] - qy), tuple(grp), before, after,
                                exit_pt, exit_vertex, through_edge))
        # _windows: the vertices before the exit, reflex, with the side of their edges
        for v in grp:
            if v == exit_vertex or (exit_vertex is None and (X[v] * dx + Y[v] * dy)
                                    * t_exit[1] > t_exit[0] * dd):
                break
            if not is_reflex(v):
                continue
            vp, vn = (v - 1) % n, (v + 1) % n
            c1 = X[v] * Y[vp] - Y[v] * X[vp]
            c2 = X[v] * Y[vn] - Y[v] * X[vn]
            assert c1 * c2 >= 0 and (c1 or c2), "reflex vertex with edges on both sides"
            windows.append(Window(v, pts[v], exit_pt, Side.LEFT if (c1 > 0 or c2 > 0)
                                  else Side.RIGHT))
        if needle_list is not None:
            # _needles: the farther limit (the first on a tie), and the exit beyond it
            far, tf = (after, ta) if ta[0] * tb[1] > tb[0] * ta[1] else (before, tb)
            if t_exit[0] * tf[1] > tf[0] * t_exit[1]:
                needle_list.append((far, exit_pt))
    return rays, windows, needle_list


def _cone_contains_int(X: list[int], Y: list[int], n: int, k: int, d: Point) -> bool:
    """:meth:`Polygon.cone_contains` on the integer frame (the same signs: the edge vectors
    are scaled by ``L > 0``)."""
    k1, k0 = (k + 1) % n, (k - 1) % n
    ux, uy = X[k1] - X[k], Y[k1] - Y[k]
    vx, vy = X[k0] - X[k], Y[k0] - Y[k]
    dx, dy = d
    c_uv = ux * vy - uy * vx
    if c_uv > 0:
        return ux * dy - uy * dx >= 0 and dx * vy - dy * vx >= 0
    if c_uv < 0:
        return not (vx * dy - vy * dx > 0 and dx * uy - dy * ux > 0)
    if ux * vx + uy * vy > 0:
        return ux * dy - uy * dx == 0 and ux * dx + uy * dy > 0
    return ux * dy - uy * dx >= 0


# -- output-sensitive candidates: expansion over a triangulation ------------------------------

#: From this many vertices on, an interior query with rational coordinates sweeps only the
#: edges that the expansion over the polygon's triangulation can reach (see
#: :func:`_candidate_edges`); smaller polygons, boundary queries and algebraic queries sweep
#: every edge.
FAST_VISIBILITY_THRESHOLD = 64


def _locate_triangle(T: Any, q: Point) -> tuple[int, int | None]:
    """A triangle of ``T`` holding the interior point ``q`` and the side ``q`` lies on (or
    ``None``): float orientation filter over all triangles, exact for the candidates."""
    import numpy as np

    from .filters import point_floats, polygon_arrays
    from .floats import ORIENT_FACTOR

    P = T.polygon
    V = P.vertices
    arr, qf = polygon_arrays(P), point_floats(q)
    box = None if qf is not None or arr is None else _point_box(q)
    if box is not None:
        # an algebraic q: only the triangles whose vertices' box meets q's certified box
        # (each vertex's double within one ulp, widened outward: the exact triangle lies in
        # the widened box, so a triangle skipped cannot hold q)
        (xlo, xhi), (ylo, yhi) = box
        tri = T.arrays
        txs, tys = arr.xs[tri], arr.ys[tri]
        keep = ((np.nextafter(txs.min(axis=1), -np.inf) <= xhi)
                & (np.nextafter(txs.max(axis=1), np.inf) >= xlo)
                & (np.nextafter(tys.min(axis=1), -np.inf) <= yhi)
                & (np.nextafter(tys.max(axis=1), np.inf) >= ylo))
        cands = np.flatnonzero(keep).tolist()
    elif arr is not None and qf is not None:
        tri = T.arrays
        qx, qy = qf
        mq = max(abs(qx), abs(qy))
        neg = np.zeros(len(T.tris), dtype=bool)
        for j in range(3):
            a, b = tri[:, j], tri[:, (j + 1) % 3]
            m = np.maximum(np.maximum(arr.mv[a], arr.mv[b]), mq)
            det = (arr.xs[b] - arr.xs[a]) * (qy - arr.ys[a]) - (arr.ys[b] - arr.ys[a]) * (
                qx - arr.xs[a])
            neg |= det < -(m * m) * ORIENT_FACTOR  # certified: q is right of side j
        cands = np.flatnonzero(~neg).tolist()
    else:
        cands = range(len(T.tris))
    for t in cands:
        a, b, c = T.tris[t]
        sides = [cross(V[a], V[b], q), cross(V[b], V[c], q), cross(V[c], V[a], q)]
        if all(x >= 0 for x in sides):
            zero = [j for j in range(3) if sides[j] == 0]
            return t, (zero[0] if zero else None)
    raise AssertionError("an interior point lies in no triangle")  # pragma: no cover


def _point_box(q: Point) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Certified double intervals of ``q``'s coordinates (:func:`~exactstreet.geometry.filters.
    real_interval`), or ``None``."""
    from .filters import real_interval

    bx, by = real_interval(q[0]), real_interval(q[1])
    return None if bx is None or by is None else (bx, by)


def _candidate_edges(polygon: Polygon, q: Point, frame: _Frame | None = None,
                     budget: int | None = None) -> list[int] | None:
    """Every polygon edge that meets the closed visibility region of the interior point ``q``
    (and perhaps a few more), by triangular expansion with closed cones of directions.

    Lemma (``docs/scale.md``): let ``x`` be seen from ``q`` and ``T`` the triangle holding it.
    Every diagonal on the path from ``q``'s triangle to ``T`` in the dual tree separates the
    polygon, so the segment ``qx`` meets it, and the direction of ``x`` lies in the closed arc of
    directions of that diagonal; the cone carried to ``T`` (the intersection of those arcs) holds
    it, and so does the arc of the polygon edge holding ``x``.  The dual of a triangulation is a
    tree, so each triangle is reached at most once: O(triangles reached) exact tests.  The arcs
    are closed and compared exactly, so a graze or a ray through a vertex (a zero-width cone)
    keeps the triangles beyond it; extra edges cost time only.  With ``frame`` the
    directions are those of the integer frame (:class:`_Frame`: positive multiples, the same
    signs).  With ``budget`` it gives up (``None``) after that many triangles: a cost choice
    of the caller, which then sweeps every edge.
    """
    from .triangulation import triangulation

    T = triangulation(polygon)
    V = polygon.vertices
    n = polygon.n
    qx, qy = q
    vec: dict[int, Point] = {}

    def D(k: int) -> Point:
        d = vec.get(k)
        if d is None:
            d = vec[k] = (V[k][0] - qx, V[k][1] - qy)
        return d

    if frame is not None:
        D = frame.xy  # noqa: F811

    # A cone's sides are directions to vertices, so every test is a sign of a cross or dot
    # product of two vertex directions, kept by index: the same pair is decided once, and a
    # direction against itself (a cone side shared by the next triangle's side) is known
    # without arithmetic (cross 0, dot > 0: q is interior, so no direction is zero).  For an
    # algebraic q this matters: such a cross product is an expression that is zero by
    # construction, and only an exact zero test would see it.
    crosses: dict[tuple[int, int], int] = {}

    def side(i: int, k: int) -> int:  # the sign of cross(D(i), D(k)), each pair decided once
        if i == k:
            return 0
        c = crosses.get((i, k))
        if c is None:
            a, b = D(i), D(k)
            c = sign(a[0] * b[1] - a[1] * b[0])
            crosses[(i, k)], crosses[(k, i)] = c, -c
        return c

    def ahead(i: int, k: int) -> bool:  # dot(D(i), D(k)) > 0
        if i == k:
            return True
        a, b = D(i), D(k)
        return sign(a[0] * b[0] + a[1] * b[1]) > 0

    if not (is_real(qx) or is_real(qy)):  # rational q: the products are exact at once
        def side(i: int, k: int) -> int:  # noqa: F811
            a, b = D(i), D(k)
            c = a[0] * b[1] - a[1] * b[0]
            return (c > 0) - (c < 0)

        def ahead(i: int, k: int) -> bool:  # noqa: F811
            a, b = D(i), D(k)
            return a[0] * b[0] + a[1] * b[1] > 0

    def in_arc(k: int, r: int, lft: int) -> bool:
        # direction k in the closed counter-clockwise arc from r to lft (shorter than pi,
        # maybe zero): the two half-plane tests, and a dot product that rejects the opposite
        # direction
        return side(r, k) >= 0 and side(k, lft) >= 0 and (ahead(k, r) or ahead(k, lft))

    def clip(cone: tuple[int, int] | None, a: int, b: int) -> tuple[int, int] | None:
        if side(a, b) < 0:
            a, b = b, a  # (zero: q on the side's line, not on the side: one direction)
        if cone is None:
            return a, b
        r, lft = cone
        start = a if in_arc(a, r, lft) else (r if in_arc(r, a, b) else None)
        if start is None:
            return None
        end = b if in_arc(b, r, lft) else (lft if in_arc(lft, a, b) else None)
        return None if end is None else (start, end)

    t0, j0 = _locate_triangle(T, q)
    stack: list[tuple[int, int, tuple[int, int] | None]] = [(t0, -1 if j0 is None else j0,
                                                             None)]
    if j0 is not None:  # q on a diagonal: both triangles, each with every direction
        t1 = T.nbrs[t0][j0]
        stack.append((t1, T.nbrs[t1].index(t0), None))
    found: set[int] = set()
    popped = 0
    while stack:
        t, entry, cone = stack.pop()
        popped += 1
        if budget is not None and popped > budget:
            return None
        tri, nb = T.tris[t], T.nbrs[t]
        for j in range(3):
            if j == entry:
                continue
            a, b = tri[j], tri[(j + 1) % 3]
            sub = clip(cone, a, b)
            if sub is None:
                continue
            u = nb[j]
            if u < 0:
                found.add(a if b == (a + 1) % n else b)
            else:
                stack.append((u, T.nbrs[u].index(t), sub))
    return sorted(found)


def _expansion_applies(polygon: Polygon, q: Point, feat: tuple[str, int] | None) -> bool:
    return not (feat is not None or polygon.n < FAST_VISIBILITY_THRESHOLD or not FAST_EXPANSION
                or any(is_real(c) for c in q))


def _algebraic_expansion_applies(polygon: Polygon, q: Point,
                                 feat: tuple[str, int] | None) -> bool:
    return (ALGEBRAIC_EXPANSION and FAST_EXPANSION and feat is None
            and polygon.n >= FAST_VISIBILITY_THRESHOLD and any(is_real(c) for c in q))


def _sweep_edges(polygon: Polygon, q: Point, feat: tuple[str, int] | None,
                 frame: _Frame | None = None) -> list[int] | None:
    """The edges to sweep for ``q`` (``None``: all of them).

    An interior point with algebraic coordinates (the walk's positions between events) gets
    the expansion too: Lemma V1 of ``docs/scale.md`` holds for any interior point, and every
    arc test is an exact sign of an algebraic expression (its ball first, the exact decision
    where the ball holds 0); the generic sweep then runs on the edges found (Lemma V2).  Cost
    choices as for rational queries (:func:`_rays`): the first such query on a polygon not
    yet triangulated sweeps every edge, and past ``EXPANSION_BUDGET`` of the triangles the
    expansion gives up for the sweep of every edge."""
    if _expansion_applies(polygon, q, feat):
        return _candidate_edges(polygon, q, frame)
    if not _algebraic_expansion_applies(polygon, q, feat):
        return None
    if is_triangulated(polygon) or polygon in _QUERIED:
        return _candidate_edges(polygon, q, None,
                                budget=max(16, int(EXPANSION_BUDGET * polygon.n)))
    _QUERIED.add(polygon)
    return None


#: Set to ``False`` to sweep every edge (the reference path; benchmarks and tests).
FAST_EXPANSION = True

#: Set to ``False`` to sweep every edge at algebraic points only (the path before the
#: expansion took them; tests compare both on the walks' own points).
ALGEBRAIC_EXPANSION = True


def _rays(polygon: Polygon, q: Point, feat: tuple[str, int] | None, limits: bool,
          needles: bool = False
          ) -> tuple[list[CriticalRay], list[Window] | None, list[tuple[Point, Point]] | None]:
    """The sweep's records for ``q``, with its windows and needles when the integer sweep
    computed them (``None``: assemble them from the records): on the expansion's edges in the
    integer frame when the expansion applies (:func:`_sweep_int`), else the generic sweep."""
    frame = None
    if INTEGER_SWEEP and _expansion_applies(polygon, q, feat):
        frame = _Frame(polygon, q)
        if frame.L.bit_length() > FRAME_MAX_BITS:
            frame = None  # many distinct denominators: integers as long as the lcm (cost only)
    if frame is not None:
        # Cost choices (the answer is the full sweep's either way, Lemma V2 of docs/scale.md):
        # the first such query on a polygon not yet triangulated sweeps every edge (one query,
        # as `exactstreet see` asks, costs less than the triangulation; the second builds it);
        # a query that sees a large part of the polygon (a star's centre, a comb's base) pays
        # for the expansion and then sweeps nearly every edge anyway: past EXPANSION_BUDGET of
        # the triangles it sweeps every edge instead
        edges = None
        if is_triangulated(polygon) or polygon in _QUERIED:
            edges = _candidate_edges(polygon, q, frame,
                                     budget=max(16, int(EXPANSION_BUDGET * polygon.n)))
        else:
            _QUERIED.add(polygon)
        if edges is None:
            edges = list(range(polygon.n))
        return _sweep_int(polygon, q, edges, frame, limits=limits, needles=needles)
    edges = _sweep_edges(polygon, q, feat)
    return _sweep(polygon, q, feat, limits=limits, edges=edges), None, None


#: The share of the triangles after which the expansion gives up for the sweep of every edge
#: (:func:`_rays`; a cost choice).
EXPANSION_BUDGET = 0.25

#: The integer frame is used while its common denominator has at most this many bits (input
#: with many distinct denominators would make every integer as long as their lcm; a cost
#: choice: above it the generic sweep runs on the same edges).
FRAME_MAX_BITS = 256

#: Polygons that had an interior rational query before they were triangulated (:func:`_rays`).
_QUERIED: weakref.WeakSet[Polygon] = weakref.WeakSet()


# -- assembling the outputs -------------------------------------------------------------------


def _param(q: Point, d: Point, p: Point) -> Any:
    return (p[0] - q[0]) * d[0] + (p[1] - q[1]) * d[1]


def _minimal_cycle(points: list[Point]) -> tuple[Point, ...]:
    """Drop repeated and straight (collinear, not folding back) points of a cycle; rotate it to
    start at its lexicographically smallest point.  A straight point stays straight with respect
    to the neighbours that remain, so one simultaneous pass is enough."""
    cyc: list[Point] = []
    for p in points:
        if not cyc or cyc[-1] != p:
            cyc.append(p)
    while len(cyc) > 1 and cyc[0] == cyc[-1]:
        cyc.pop()
    k = len(cyc)
    keep = []
    for i in range(k):
        a, b, c = cyc[i - 1], cyc[i], cyc[(i + 1) % k]
        if cross(a, b, c) != 0:
            keep.append(b)
        else:
            # a region of positive area, star-shaped from q, never folds back on itself
            assert (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]) < 0, "spike"
    start = min(range(len(keep)), key=lambda i: keep[i])
    return tuple(keep[start:] + keep[:start])


def _windows(polygon: Polygon, q: Point, rays: list[CriticalRay]) -> list[Window]:
    out = []
    pts = polygon.vertices
    n = polygon.n
    for r in rays:
        t_exit = None if r.exit_vertex is not None else _param(q, r.direction, r.exit)
        for v in r.vertices:
            # at or beyond the exit: not seen past.  An exit at a vertex is known by index
            # (vertices come by distance); an exit inside an edge is never at a vertex
            if v == r.exit_vertex or (t_exit is not None
                                      and _param(q, r.direction, pts[v]) > t_exit):
                break
            if not polygon.is_reflex(v):
                continue
            c1 = cross(q, pts[v], pts[v - 1])
            c2 = cross(q, pts[v], pts[(v + 1) % n])
            # a reflex vertex seen from q with the ray continuing past it has its exterior
            # wedge (< pi) in one closed half-plane of the ray's line: no edge on the other side
            assert c1 * c2 >= 0 and (c1 or c2), "reflex vertex with edges on both sides"
            side = Side.LEFT if (c1 > 0 or c2 > 0) else Side.RIGHT
            out.append(Window(v, pts[v], r.exit, side))
    return out


def _needles(q: Point, rays: list[CriticalRay]) -> list[tuple[Point, Point]]:
    out = []
    for r in rays:
        lims = [p for p in (r.before, r.after) if p is not None]
        far = max(lims, key=lambda p: _param(q, r.direction, p))
        if _param(q, r.direction, r.exit) > _param(q, r.direction, far):
            out.append((far, r.exit))
    return out


def _cycle(q: Point, cyclic: bool, rays: list[CriticalRay]) -> tuple[Point, ...]:
    pts: list[Point] = [] if cyclic else [q]
    for r in rays:
        pts.extend(p for p in (r.before, r.after) if p is not None)
    return _minimal_cycle(pts)


#: The last full sweep (with limits) of a rational query: ``exactstreet see`` asks for the
#: region and then for the gap sensor's windows at the same point; the second reuses the
#: records (the windows come from the exits, which the limits do not change).
_LAST: list[Any] = [None]


def _remember(polygon: Polygon, qp: Point, location: Location, rays: list[CriticalRay],
              windows: list[Window] | None = None) -> None:
    if not any(is_real(c) for c in qp):
        _LAST[0] = (weakref.ref(polygon), qp, location, rays, windows)


def _recall(polygon: Polygon, qp: Point
            ) -> tuple[Location, list[CriticalRay], list[Window] | None] | None:
    last = _LAST[0]
    if last is None or last[0]() is not polygon or any(is_real(c) for c in qp):
        return None
    if last[1][0] != qp[0] or last[1][1] != qp[1]:
        return None
    return last[2], last[3], last[4]


def visibility_polygon(polygon: Polygon, q: Any, /, *, needles: bool = False) -> VisibilityRegion:
    """The visibility region of ``q``: regularized cycle, windows, and needles on request.

    Based on: T. Asano 1985 (rotational sweep), exact predicates only; output conventions of
    CGAL's Visibility_2 (regularized by default, needles as an explicit option).

    Time: O(n log n) exact predicate evaluations (sorting the vertices by angle, then each edge
    enters and leaves the sorted active list once, by binary search); the list insertions are
    memory moves of O(n) machine words each, negligible below 10^5 vertices.  A boundary query
    costs two more O(n) ray exits.  An interior rational query on a polygon of at least
    :data:`FAST_VISIBILITY_THRESHOLD` vertices sweeps only the edges found by a triangular
    expansion over the polygon's triangulation (built once per polygon, at its second such
    query): O(k log k) for the k edges reached, plus the expansion and an O(n) numpy point
    location; that sweep runs on integers (:func:`_sweep_int`; ``docs/scale.md``).  Queries
    with algebraic coordinates take the generic sweep.

    ``q`` is any exact point of the closed polygon (rational coordinates, or
    :class:`~exactstreet.numbers.algebraic.Real` ones): interior, on an edge, or at a vertex
    (convex, flat or reflex).  For a boundary query only the directions of the closed cone of
    directions into the polygon are swept, from the direction of the edge leaving ``q``
    counter-clockwise to the edge arriving at ``q``.  Degenerate cases are decided exactly:
    several vertices on one ray from ``q`` (one critical direction, vertices by distance), edges
    collinear with ``q`` (no angular extent: they bound the region only through the cones of
    their vertices), rays grazing vertices (needles).  Raises
    :class:`~exactstreet.errors.InputError` when ``q`` is outside the polygon.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> V = visibility_polygon(P, (1, 1))
    >>> [tuple(int(c) for c in p) for p in V.boundary]
    [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
    >>> W = visibility_polygon(P, (3, 1))
    >>> [(tuple(int(c) for c in w.point), tuple(int(c) for c in w.exit), w.side.name)
    ...  for w in W.windows]
    [((2, 2), (0, 4), 'RIGHT')]
    >>> visibility_polygon(P, (0, 2), needles=True).needles  # grazes (2, 2): nothing beyond
    ()
    """
    qp = exact_point(q, "q")
    location, feat = _locate(polygon, qp, "q")
    rays, wins, ndl = _rays(polygon, qp, feat, True, needles)
    if wins is None:
        wins = _windows(polygon, qp, rays)
    _remember(polygon, qp, location, rays, wins)
    if needles and ndl is None:
        ndl = _needles(qp, rays)
    return VisibilityRegion(
        query=qp,
        location=location,
        boundary=_cycle(qp, feat is None, rays),
        windows=tuple(wins),
        rays=tuple(rays),
        needles=tuple(ndl) if needles else None,
    )


def windows_of(polygon: Polygon, q: Any, /) -> tuple[Point, Location, tuple[Window, ...]]:
    """The query point as parsed, its location and its windows, without the region's cycle.

    What the gap sensor needs from :func:`visibility_polygon`, at the same cost minus the
    assembly of the regularized cycle and the limits ``before``/``after`` along every critical
    direction (for a query with algebraic coordinates those are expressions to build and, on
    straight stretches of the region's boundary, exact zero tests).  Same windows, same order.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> _, loc, ws = windows_of(P, (3, 1))
    >>> loc.name, [(w.vertex, w.side.name) for w in ws]
    ('INTERIOR', [(3, 'RIGHT')])
    """
    return windows_at(polygon, exact_point(q, "q"))


def windows_at(polygon: Polygon, q: Point, /) -> tuple[Point, Location, tuple[Window, ...]]:
    """:func:`windows_of` for a point the program computed (no input parsing, only
    :func:`canonical_point`); what the walk loop's gap sensor calls.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> [(w.vertex, w.side.name) for w in windows_at(P, (Q(3), Q(1)))[2]]
    [(3, 'RIGHT')]
    """
    qp = canonical_point(q)
    hit = _recall(polygon, qp)
    if hit is not None:
        location, rays, wins = hit
        return qp, location, tuple(_windows(polygon, qp, rays) if wins is None else wins)
    location, feat = _locate(polygon, qp, "q")
    rays, wins, _ = _rays(polygon, qp, feat, False)
    return qp, location, tuple(_windows(polygon, qp, rays) if wins is None else wins)
