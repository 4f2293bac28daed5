"""Simple polygons: validation, orientation, closed point location and exact ray shooting.

Based on: docs/design.md §2.2.  A :class:`Polygon` is always a validated simple polygon stored
counter-clockwise (interior to the left of every edge).  Input given clockwise is reversed with
vertex 0 kept in place, so internal vertex ``k`` is input vertex ``(n - k) % n``;
:meth:`Polygon.input_index` translates, and every error message names input indices.

Edge ``k`` joins vertex ``k`` to vertex ``k + 1 (mod n)``.  Collinear consecutive vertices (a
straight angle) are kept: they are neither reflex nor convex.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

from ..errors import InvalidPolygonError
from ..numbers.rational import Q
from .kernel import (
    Orientation,
    Point,
    SegmentsRelation,
    cross,
    direction_in_closed_sweep,
    exact_div,
    on_segment,
    orientation,
    ray_segment_hit,
    segments_relation,
)
from .simplicity import find_simplicity_violation, format_point

__all__ = [
    "Hit",
    "Location",
    "Polygon",
]

#: Below this many vertices the O(n^2) exact simplicity test is used directly; above it the
#: filtered, vectorised test of :mod:`exactstreet.geometry.filters` (which falls back to this one's
#: predicates on every pair its float filter cannot certify).
FAST_SIMPLICITY_THRESHOLD = 64


class Location(IntEnum):
    """Where a point lies with respect to a closed polygon."""

    #: Outside the closed polygon.
    EXTERIOR = 0
    #: On an edge or at a vertex.
    BOUNDARY = 1
    #: In the open interior.
    INTERIOR = 2


@dataclass(frozen=True, slots=True)
class Hit:
    """A boundary point met by a ray ``o + param * d``: at ``vertex``, or inside ``edge``."""

    param: Any
    point: Point
    vertex: int | None = None
    edge: int | None = None


def _twice_signed_area(pts: Sequence[Point]) -> Any:
    total = Q(0)
    n = len(pts)
    for k in range(n):
        (x0, y0), (x1, y1) = pts[k], pts[(k + 1) % n]
        total += x0 * y1 - x1 * y0
    return total


@dataclass(frozen=True, eq=False)
class Polygon:
    """A validated simple polygon, counter-clockwise.  Build with :meth:`from_points`."""

    vertices: tuple[Point, ...]
    #: Orientation of the input as given (``COUNTERCLOCKWISE`` or ``CLOCKWISE``).
    input_orientation: Orientation
    _reflex: tuple[bool, ...] = field(repr=False, default=())

    # -- construction ---------------------------------------------------------------------

    @classmethod
    def from_points(cls, points: Sequence[Point]) -> Polygon:
        """Validate ``points`` (exact rationals) and build the polygon.

        Raises :class:`~exactstreet.errors.InvalidPolygonError` naming the input vertices or
        edges at fault: fewer than 3 vertices, a repeated vertex, zero area (all collinear), a
        spike, two edges that cross, touch or overlap.  Collinear consecutive vertices are
        accepted.  Time: O(n log n) expected for the filtered test, O(n^2) worst case.

        >>> P = Polygon.from_points([(0, 0), (0, 1), (1, 0)])  # clockwise input
        >>> P.input_orientation.name, P.vertices[1]
        ('CLOCKWISE', (mpq(1,1), mpq(0,1)))
        """
        pts = [(Q(x), Q(y)) for x, y in points]
        n = len(pts)
        if n < 3:
            raise InvalidPolygonError(f"a polygon needs at least 3 vertices, got {n}")
        seen: dict[Point, int] = {}
        for k, p in enumerate(pts):
            if p in seen:
                raise InvalidPolygonError(
                    f"vertex {k} repeats vertex {seen[p]} {format_point(p)}",
                    vertices=(seen[p], k))
            seen[p] = k
        if all(cross(pts[0], pts[1], p) == 0 for p in pts[2:]):
            raise InvalidPolygonError("zero area: all vertices are collinear",
                                      vertices=tuple(range(n)))
        if n >= FAST_SIMPLICITY_THRESHOLD:
            from .simplicity_filtered import find_simplicity_violation_fast

            bad = find_simplicity_violation_fast(pts)
        else:
            bad = find_simplicity_violation(pts)
        if bad:
            msg, edges = bad
            raise InvalidPolygonError(msg, edges=edges)
        area2 = _twice_signed_area(pts)
        given = Orientation.COUNTERCLOCKWISE if area2 > 0 else Orientation.CLOCKWISE
        if given == Orientation.CLOCKWISE:
            pts = [pts[0], *reversed(pts[1:])]
        reflex = tuple(orientation(pts[k - 1], pts[k], pts[(k + 1) % n])
                       == Orientation.CLOCKWISE for k in range(n))
        return cls(tuple(pts), given, reflex)

    # -- indices --------------------------------------------------------------------------

    @property
    def n(self) -> int:
        return len(self.vertices)

    def input_index(self, k: int, /) -> int:
        """Input index of internal vertex ``k``."""
        if self.input_orientation == Orientation.CLOCKWISE:
            return (self.n - k) % self.n
        return k

    def internal_index(self, i: int, /) -> int:
        """Internal index of input vertex ``i`` (the map is an involution)."""
        return self.input_index(i)

    def input_edge(self, k: int, /) -> int:
        """Input index of internal edge ``k`` (edge ``k`` joins vertices ``k`` and ``k+1``)."""
        if self.input_orientation == Orientation.CLOCKWISE:
            return (self.n - k - 1) % self.n
        return k

    def edge(self, k: int, /) -> tuple[Point, Point]:
        return self.vertices[k], self.vertices[(k + 1) % self.n]

    def edges(self) -> list[tuple[Point, Point]]:
        return [self.edge(k) for k in range(self.n)]

    # -- vertex classification ------------------------------------------------------------

    def is_reflex(self, k: int, /) -> bool:
        """Whether the interior angle at vertex ``k`` exceeds pi (strictly)."""
        return self._reflex[k]

    def reflex_vertices(self) -> list[int]:
        return [k for k in range(self.n) if self._reflex[k]]

    def is_flat(self, k: int, /) -> bool:
        """Whether vertex ``k`` has a straight angle (collinear with both neighbours)."""
        return cross(self.vertices[k - 1], self.vertices[k], self.vertices[(k + 1) % self.n]) == 0

    def cone_contains(self, k: int, d: Point, /) -> bool:
        """Whether direction ``d`` from vertex ``k`` points into the closed polygon (its edges'
        directions included)."""
        w = self.vertices[k]
        nxt, prv = self.vertices[(k + 1) % self.n], self.vertices[k - 1]
        u = (nxt[0] - w[0], nxt[1] - w[1])
        v = (prv[0] - w[0], prv[1] - w[1])
        return direction_in_closed_sweep(u, v, d)

    def starts_inside(self, feature: tuple[str, int] | None, d: Point, /) -> bool:
        """Whether direction ``d`` from a point at boundary ``feature`` (``("vertex", k)``,
        ``("edge", k)``, or ``None`` for an interior point) starts into the closed polygon."""
        if feature is None:
            return True
        kind, k = feature
        if kind == "vertex":
            return self.cone_contains(k, d)
        a, b = self.edge(k)
        # the interior is left of the counter-clockwise edge: d must not point to its right
        return (b[0] - a[0]) * d[1] - (b[1] - a[1]) * d[0] >= 0

    # -- point location ---------------------------------------------------------------------

    def boundary_feature(self, p: Point, /) -> tuple[str, int] | None:
        """``("vertex", k)`` or ``("edge", k)`` when ``p`` is on the boundary, else ``None``."""
        for k, v in enumerate(self.vertices):
            if v[0] == p[0] and v[1] == p[1]:
                return ("vertex", k)
        for k in range(self.n):
            a, b = self.edge(k)
            if on_segment(p, a, b):
                return ("edge", k)
        return None

    def locate(self, p: Point, /) -> Location:
        """Closed point location, exact (winding number with the half-open rule).

        Time: O(n).

        >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
        >>> P.locate((2, 2)).name, P.locate((4, 1)).name, P.locate((5, 1)).name
        ('INTERIOR', 'BOUNDARY', 'EXTERIOR')
        """
        winding = 0
        py = p[1]
        for k in range(self.n):
            a, b = self.edge(k)
            if on_segment(p, a, b):
                return Location.BOUNDARY
            if a[1] <= py < b[1]:
                if cross(a, b, p) > 0:
                    winding += 1
            elif b[1] <= py < a[1]:
                if cross(a, b, p) < 0:
                    winding -= 1
        return Location.INTERIOR if winding else Location.EXTERIOR

    def contains_segment(self, p: Point, q: Point, /) -> bool:
        """Whether the closed segment ``pq`` lies in the closed polygon (closed visibility:
        grazing a vertex or running along an edge counts as inside).

        Reference-grade and exact: no edge may cross ``pq`` at a point interior to both, and
        between consecutive boundary vertices met by ``pq`` the open piece must not be outside
        (such a piece meets no boundary except along whole edges, so its midpoint decides).
        Time: O(n k) for ``k`` vertices on the segment.

        >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)])
        >>> P.contains_segment((1, 3), (3, 3)), P.contains_segment((0, 0), (4, 0))
        (False, True)
        """
        if p == q:
            return self.locate(p) != Location.EXTERIOR
        for k in range(self.n):
            a, b = self.edge(k)
            if segments_relation(p, q, a, b) == SegmentsRelation.CROSS:
                return False
        dx, dy = q[0] - p[0], q[1] - p[1]
        dd = dx * dx + dy * dy
        params = {0, 1}
        for v in self.vertices:
            if cross(p, q, v) == 0:
                lam = exact_div((v[0] - p[0]) * dx + (v[1] - p[1]) * dy, dd)
                if 0 < lam < 1:
                    params.add(lam)
        ts = sorted(params)
        if self.locate(p) == Location.EXTERIOR or self.locate(q) == Location.EXTERIOR:
            return False
        for t0, t1 in zip(ts, ts[1:], strict=False):
            m = exact_div(t0 + t1, 2)
            if self.locate((p[0] + m * dx, p[1] + m * dy)) == Location.EXTERIOR:
                return False
        return True

    # -- ray shooting -----------------------------------------------------------------------

    def ray_hits(self, o: Point, d: Point, /) -> list[Hit]:
        """Every boundary point met by the open ray ``o + lam*d, lam > 0``, by increasing
        ``lam``.  A vertex on the ray is one :class:`Hit` with ``vertex`` set (edges collinear
        with the ray contribute their endpoints only); an edge crossed at an interior point is a
        :class:`Hit` with ``edge`` set.  Reference method, O(n log n); see
        :func:`exactstreet.geometry.filters.ray_first_exit_fast` for the filtered one.
        """
        if d[0] == 0 and d[1] == 0:
            raise ValueError("ray direction is the zero vector")
        hits: list[Hit] = []
        dd = d[0] * d[0] + d[1] * d[1]
        side = []
        for k, v in enumerate(self.vertices):
            c = d[0] * (v[1] - o[1]) - d[1] * (v[0] - o[0])
            side.append(c)
            if c == 0:
                t = (v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1]
                if t > 0:
                    hits.append(Hit(exact_div(t, dd), v, vertex=k))
        n = self.n
        for k in range(n):
            s0, s1 = side[k], side[(k + 1) % n]
            if (s0 > 0 and s1 < 0) or (s0 < 0 and s1 > 0):
                a, b = self.edge(k)
                lam = ray_segment_hit(o, d, a, b)
                if lam is not None:
                    hits.append(Hit(lam, (o[0] + lam * d[0], o[1] + lam * d[1]), edge=k))
        hits.sort(key=lambda h: h.param)
        return hits

    def ray_first_hit(self, o: Point, d: Point, /) -> Hit:
        """The first boundary point met by the open ray from ``o`` (a touch counts)."""
        hits = self.ray_hits(o, d)
        if not hits:
            raise ValueError(f"the ray from {format_point(o)} meets no boundary: is the origin "
                             "inside the polygon?")
        return hits[0]

    def ray_exit(self, o: Point, d: Point, /) -> Hit:
        """The first point where the ray from ``o`` leaves the closed polygon.

        Precondition: ``o`` is in the closed polygon and the ray starts into it (checked at a
        boundary origin).  Grazing contacts (a vertex whose closed cone contains ``d``, an edge
        collinear with the ray) do not stop the ray: closed visibility sees past them.
        """
        feat = self.boundary_feature(o)
        if feat is not None:
            if not self.starts_inside(feat, d):
                raise ValueError(f"the ray from {format_point(o)} starts out of the polygon")
        elif self.locate(o) == Location.EXTERIOR:
            raise ValueError(f"ray origin {format_point(o)} is outside the polygon")
        for h in self.ray_hits(o, d):
            if h.edge is not None or not self.cone_contains(h.vertex, d):  # type: ignore[arg-type]
                return h
        # pragma: no cover - a ray from inside a bounded polygon must leave it
        raise AssertionError("the ray never left the polygon")
