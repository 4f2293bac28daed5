"""Method B: the street decision by direct, exact weak-visibility computation (independent).

Based on: R. Klein, "Walking an unknown street with bounded detour", CGTA 1(6), 1992 (the
definition: ``(P, s, t)`` is a street iff every point of ``L`` sees some point of ``R`` and vice
versa, ``P`` closed, grazing counts); the visibility decomposition of a polygon by the lines
through pairs of vertices (B. Aronov, L. J. Guibas, M. Teichmann, L. Zhang, "Visibility queries
and maintenance in simple polygons", DCG 27, 2002, section 2: the combinatorial visibility from a
point is constant in each cell).  This module shares no logic with the component method of
:mod:`exactstreet.streets.street`; it uses only the exact kernel predicates and the polygon's point
location, ray hits and vertex cones.  It is slow on purpose (O(n^5 log n)): the cross-check
of ``exactstreet check --method visibility`` and of claim ``street-check`` (docs/design.md
section 3), not a test-only reference (those live in ``tests/reference/``, docs/testing.md).

**What a boundary point sees.**  For a point ``x`` of the closed polygon and a direction ``d``
into ``P`` at ``x``, the points of the ray ``x + lam d`` that ``x`` sees form a closed interval
``[0, lam*]`` (``P`` is compact); ``lam*`` is the *exit*: the first edge crossed at an interior
point, or the first vertex whose closed cone does not contain ``d``.  A vertex whose closed cone
contains ``d`` (a graze at a reflex vertex, or an edge collinear with the ray) does not stop the
ray.  So the boundary points ``x`` sees are, over all ``d``, the hits of ``Polygon.ray_hits`` up
to and including the exit (edge pieces collinear with a ray lie between two vertex hits of the
same edge, so they add no new chain).  Rotate ``d``: the hit list changes only at directions
through a vertex.  In an open angular sector between two consecutive vertex directions no vertex
lies on the ray, every hit is a transversal crossing of an edge interior, so the first hit is the
exit; the set of edges met is constant on the sector (edge ``pq`` is met exactly for the closed
arc of directions between ``p - x`` and ``q - x``) and two disjoint edges met by all its rays
cannot swap their order without meeting.  Hence :func:`sees_chain` tests the rays through every
vertex (all hits up to the exit) and one ray strictly inside each open sector (its first edge).

**Critical points on an edge.**  Let ``e`` be an edge and ``I`` an open interval of ``e`` that
meets no line through two vertices (except lines containing all of ``e``).  For ``x`` in ``I``
every orientation ``orient(u, w, x)`` (``u``, ``w`` vertices) keeps its sign, and so does the
position of ``x`` on ``e``.  Everything :func:`sees_chain` computes is decided by those signs
and by orientations of vertex triples: the cyclic angular order of the vertices around ``x``
(where the sort starts is irrelevant: sectors are cyclic pairs), which vertices lie on the ray
through a vertex and in which order (collinear triples through ``x``), which edges a vertex ray
or a sector ray crosses, whether a vertex cone contains the ray direction (``orient(w, w+1, x)``
-type signs), and the order of edges along a sector ray (constant by the continuity argument
above, now in ``x`` and ``d`` together).  Hence "``x`` sees some point of chain ``C``" is
constant on ``I``.
The lines through a reflex vertex and another vertex suffice (Aronov et al.); using every pair
of vertices is a superset and needs no further argument, so that is what is done.

**Openness.**  The pairs ``(x, y)`` with ``xy`` in ``P`` form a closed set and the chains are
compact, so the points of a chain that see some point of the other chain form a closed set: the
points that see none form a relatively open subset of the chain.  So a critical point can fail
only when both neighbouring open intervals fail; :func:`decide_street_by_visibility` checks this
as a self-test and raises ``AssertionError`` if it is violated (a bug, never an answer).

Degenerate cases are decided exactly, never rejected: collinear consecutive vertices (a flat
vertex is neither convex nor reflex; its cone is a half-plane), rays through vertices (grazing
contacts are seen past), edges collinear with a ray, ``x`` at ``s`` or ``t`` (both belong to
both chains and so see the other chain trivially).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from functools import cmp_to_key
from typing import Any

from ..geometry.kernel import Point, cross
from ..geometry.polygon import Location, Polygon
from ..geometry.simplicity import format_point
from ..numbers.rational import Q
from .street import Chain, Street, StreetDecision, Witness

__all__ = [
    "critical_parameters",
    "decide_street_by_visibility",
    "sees_chain",
    "street_pairs_by_visibility",
    "visible_features",
    "visible_point_of_chain",
]

_ORIGIN: Point = (0, 0)


def _vertex_in_chain(street: Street, k: int, chain: Chain) -> bool:
    n, s, t = street.n, street.s, street.t
    if chain == "R":
        return (k - s) % n <= (t - s) % n
    return (s - k) % n <= (s - t) % n


def _half(d: Point) -> int:
    # 0 for the directions of angle in [0, pi), 1 for [pi, 2 pi)
    return 0 if d[1] > 0 or (d[1] == 0 and d[0] > 0) else 1


def _angle_cmp(d1: Point, d2: Point) -> int:
    h1, h2 = _half(d1), _half(d2)
    if h1 != h2:
        return h1 - h2
    c = cross(_ORIGIN, d1, d2)
    return -1 if c > 0 else (1 if c < 0 else 0)


def _sector_direction(u: Point, v: Point) -> Point:
    """A rational direction strictly inside the open counter-clockwise sector from ``u`` to
    ``v`` (distinct directions).  Below pi any positive combination works (``u + v``); at pi the
    left normal of ``u``; above pi the negation of ``u + v``, which lies in the sector from
    ``-v`` to ``-u``, inside the open sector from ``u`` to ``v``."""
    c = cross(_ORIGIN, u, v)
    if c > 0:
        return (u[0] + v[0], u[1] + v[1])
    if c < 0:
        return (-(u[0] + v[0]), -(u[1] + v[1]))
    return (-u[1], u[0])  # opposite directions (same direction was merged by the caller)


def _start_allowed(polygon: Polygon, feature: tuple[str, int] | None, d: Point) -> bool:
    """Whether the ray from the point with boundary ``feature`` starts into the closed polygon."""
    return polygon.starts_inside(feature, d)


def _feature_in_chain(street: Street, feature: tuple[str, int], chain: Chain) -> bool:
    kind, k = feature
    if kind == "vertex":
        return _vertex_in_chain(street, k, chain)
    return street.edge_chain(k) == chain


def _visible_boundary(polygon: Polygon, x: Point) -> Iterator[tuple[tuple[str, int], Point]]:
    """Yield ``(feature, point)`` for boundary points ``x`` sees: ``x`` itself when on the
    boundary, every hit up to the exit of the ray through each vertex, and the first hit of one
    ray inside each open sector between consecutive vertex directions.  Every boundary feature
    (``("vertex", k)`` or ``("edge", k)``) holding a point seen by ``x`` is yielded at least once
    (module docstring); duplicates are possible.  Lazy, so that callers can stop early."""
    x = (Q(x[0]), Q(x[1]))
    if polygon.locate(x) == Location.EXTERIOR:
        raise ValueError(f"point {format_point(x)} is outside the polygon")
    feature = polygon.boundary_feature(x)
    if feature is not None:
        yield feature, x
    dirs = [(v[0] - x[0], v[1] - x[1]) for v in polygon.vertices if v != x]
    dirs.sort(key=cmp_to_key(_angle_cmp))
    distinct: list[Point] = []
    for d in dirs:
        if not distinct or _angle_cmp(distinct[-1], d) != 0:
            distinct.append(d)
    if len(distinct) < 2:  # pragma: no cover - a polygon of positive area surrounds x
        raise AssertionError("fewer than two vertex directions")
    # rays through vertices: every hit up to and including the exit
    for d in distinct:
        if not _start_allowed(polygon, feature, d):
            continue
        for h in polygon.ray_hits(x, d):
            if h.vertex is not None:
                yield ("vertex", h.vertex), h.point
                if not polygon.cone_contains(h.vertex, d):
                    break
            else:
                yield ("edge", h.edge), h.point  # type: ignore[misc]
                break
    # one ray inside each open sector: its first hit is an edge crossing, the exit
    m = len(distinct)
    for i in range(m):
        d = _sector_direction(distinct[i], distinct[(i + 1) % m])
        if not _start_allowed(polygon, feature, d):
            continue
        hits = polygon.ray_hits(x, d)
        if not hits or hits[0].edge is None:  # pragma: no cover - excluded by the sort
            raise AssertionError("a sector ray met a vertex or no boundary")
        yield ("edge", hits[0].edge), hits[0].point


def visible_point_of_chain(street: Street, x: Point, chain: Chain, /) -> Point | None:
    """A point of ``chain`` that ``x`` sees, or ``None`` when ``x`` sees no point of it.

    The returned point is the certificate of a positive answer (a vertex, a ray's hit on an edge,
    or ``x`` itself); the tests re-check ``segment x y in P`` with an independent predicate.
    Time, preconditions and degenerate cases as :func:`sees_chain`.
    """
    for feature, y in _visible_boundary(street.polygon, x):
        if _feature_in_chain(street, feature, chain):
            return y
    return None


def sees_chain(street: Street, x: Point, chain: Chain, /) -> bool:
    """Whether the point ``x`` of the closed polygon sees some point of ``chain`` (``"L"`` or
    ``"R"``), exactly.

    Based on: the ray argument of the module docstring (closed visibility, grazing counts).
    Time: O(n^2 log n): O(n) rays, each O(n log n).  Preconditions: ``x`` is an exact point
    (rational coordinates) in the closed polygon, otherwise ``ValueError``; it need not be on
    the boundary.  Degenerate cases: ``x`` on ``chain`` (``s`` and ``t`` are on both) sees it
    trivially; rays through vertices are followed past grazing contacts and along collinear
    edges up to the exit; ``x`` on an edge or at a vertex only shoots into its closed cone.

    >>> from exactstreet.geometry.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> S = Street(P, 0, 2)
    >>> sees_chain(S, (Q(4), Q(1)), "L"), sees_chain(S, (Q(2), Q(2)), "R")
    (True, True)
    """
    return visible_point_of_chain(street, x, chain) is not None


def visible_features(polygon: Polygon, x: Point, /) -> frozenset[tuple[str, int]]:
    """Every boundary feature (``("vertex", k)``, ``("edge", k)``) holding a point that ``x``
    sees.  Independent of ``s`` and ``t``, so one scan serves every pair
    (:func:`street_pairs_by_visibility`).  Time: O(n^2 log n)."""
    return frozenset(f for f, _ in _visible_boundary(polygon, x))


def critical_parameters(polygon: Polygon, k: int, /) -> list[Any]:
    """Sorted parameters ``lam`` in ``[0, 1]`` of the critical points of edge ``k``
    (``a + lam (b - a)``): its endpoints and its crossings with every line through two vertices
    that meets it at a single point.  Time: O(n^2 log n)."""
    a, b = polygon.edge(k)
    params = {Q(0), Q(1)}
    V = polygon.vertices
    n = polygon.n
    for i in range(n):
        for j in range(i + 1, n):
            ca, cb = cross(V[i], V[j], a), cross(V[i], V[j], b)
            if (ca > 0 and cb < 0) or (ca < 0 and cb > 0):
                params.add(Q(ca) / (ca - cb))
    return sorted(params)


def _point_at(a: Point, b: Point, lam: Any) -> Point:
    return (a[0] + lam * (b[0] - a[0]), a[1] + lam * (b[1] - a[1]))


def _test_points(polygon: Polygon, k: int) -> tuple[list[Any], list[Point], list[Point]]:
    """Critical parameters of edge ``k``, its critical points, and one midpoint per open
    interval between consecutive critical points."""
    a, b = polygon.edge(k)
    params = critical_parameters(polygon, k)
    crit = [_point_at(a, b, lam) for lam in params]
    mids = [_point_at(a, b, (l0 + l1) / 2) for l0, l1 in zip(params, params[1:], strict=False)]
    return params, crit, mids


def _decide(street: Street, sees: Callable[[Point, Chain], bool]) -> StreetDecision:
    polygon = street.polygon
    n = polygon.n
    per_edge: list[tuple[list[Any], list[bool], list[bool]]] = []
    for k in range(n):
        other: Chain = "R" if street.edge_chain(k) == "L" else "L"
        params, crit, mids = _test_points(polygon, k)
        bad_open = [not sees(m, other) for m in mids]
        bad_crit = [not sees(c, other) for c in crit]
        per_edge.append((params, bad_crit, bad_open))
    # openness self-test: a failing critical point has failing intervals on both sides
    for k, (_params, bad_crit, bad_open) in enumerate(per_edge):
        for i, bad in enumerate(bad_crit):
            if not bad:
                continue
            if 0 < i < len(bad_crit) - 1:
                ok = bad_open[i - 1] and bad_open[i]
            elif i == 0:  # vertex k: the previous edge's last interval and this edge's first
                ok = bad_open[0] and per_edge[(k - 1) % n][2][-1]
            else:  # vertex k + 1: this edge's last interval and the next edge's first
                ok = bad_open[-1] and per_edge[(k + 1) % n][2][0]
            if not ok:  # pragma: no cover - would be a bug in this module
                raise AssertionError(f"isolated failing critical point on edge {k}")
    for k, (params, bad_crit, bad_open) in enumerate(per_edge):
        if not any(bad_open):
            continue
        i = bad_open.index(True)
        hi = i + 1  # failing intervals i .. hi-1 and the critical points between them
        while hi < len(bad_open) and bad_crit[hi] and bad_open[hi]:
            hi += 1
        a, b = polygon.edge(k)
        point = _point_at(a, b, (params[i] + params[i + 1]) / 2)
        w = Witness(street.edge_chain(k), point,
                    (_point_at(a, b, params[i]), _point_at(a, b, params[hi])), None)
        return StreetDecision(False, "not a street: " + w.describe(polygon), w, "visibility")
    return StreetDecision(True, "street: every point of each chain sees the other chain",
                          None, "visibility")


def decide_street_by_visibility(street: Street) -> StreetDecision:
    """Decide whether ``(P, s, t)`` is a street by testing weak visibility directly.

    Based on: Klein 1992 (definition); the critical-point and openness arguments of the module
    docstring.  For every edge (of chain ``C``) every critical point and the midpoint of every
    open interval between consecutive critical points is tested with :func:`sees_chain` against
    the other chain.  Time: O(n^3) test points, O(n^2 log n) each: O(n^5 log n).

    Returns a :class:`~exactstreet.streets.street.StreetDecision` with ``method="visibility"``.
    When it is not a street the witness is the midpoint of a failing open interval, with the maximal
    run of failing intervals and critical points around it on that edge as ``segment`` (an open
    sub-segment of the chain all of whose points see no point of the other chain);
    ``component`` is ``None``.  Degenerate cases: see the module docstring; ``s`` and ``t``
    never fail (they lie on both chains).

    >>> from exactstreet.geometry.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> decide_street_by_visibility(Street(P, 0, 2)).street
    True
    """
    return _decide(street, lambda x, chain: sees_chain(street, x, chain))


def street_pairs_by_visibility(polygon: Polygon) -> list[tuple[int, int]]:
    """Every ordered pair ``(s, t)``, ``s != t``, of internal vertex indices for which
    :func:`decide_street_by_visibility` says street, computed with one visibility scan per test
    point (:func:`visible_features`) shared by all pairs.

    Time: O(n^5 log n) for the scans plus O(n^2) pairs times O(n^3) test points.
    """
    cache: dict[Point, frozenset[tuple[str, int]]] = {}

    def features(x: Point) -> frozenset[tuple[str, int]]:
        if x not in cache:
            cache[x] = visible_features(polygon, x)
        return cache[x]

    pairs = []
    for s in range(polygon.n):
        for t in range(polygon.n):
            if s == t:
                continue
            street = Street(polygon, s, t)

            def sees(x: Point, chain: Chain, street: Street = street) -> bool:
                return any(_feature_in_chain(street, f, chain) for f in features(x))

            if _decide(street, sees).street:
                pairs.append((s, t))
    return pairs
