"""Shortest path between two vertices inside a simple polygon, exactly.

Based on: D. T. Lee, F. P. Preparata, "Euclidean shortest paths in the presence of rectilinear
barriers", Networks 14, 1984, and J. Hershberger, J. Snoeyink, "Computing minimum length paths
of a given homotopy class", CGTA 4, 1994 (the funnel algorithm over the sleeve of a
triangulation); ear clipping for the triangulation (H. ElGindy, H. Everett, G. Toussaint, "Slicing
an ear using prune-and-search", 1993, for the two-ears theorem it relies on).

Only orientation predicates are used, so the vertex chain is exact.  Its length is a sum of
square roots of rationals, returned as an exact algebraic number by :func:`shortest_path_length`.

Canonical form of a path: the vertex chain with every straight (collinear, forward) intermediate
vertex removed, so two methods that agree geometrically agree as lists.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from .kernel import Point, cross, dot
from .polygon import Polygon

__all__ = ["canonical_path", "shortest_path", "shortest_path_length", "triangulate"]


def _in_closed_triangle(p: Point, a: Point, b: Point, c: Point) -> bool:
    return cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0


def triangulate(polygon: Polygon) -> list[tuple[int, int, int]]:
    """Triangles (internal vertex indices, counter-clockwise) covering the polygon.

    Ear clipping with exact predicates, O(n^2) candidate tests in the worst case.  Degenerate
    cases: a straight-angle vertex is never an ear tip (its triangle would be flat); an ear is
    refused when any other vertex lies in the closed triangle, so a diagonal never touches the
    boundary.

    >>> triangulate(Polygon.from_points([(0, 0), (2, 0), (2, 2), (0, 2)]))
    [(3, 0, 1), (1, 2, 3)]
    """
    V = polygon.vertices
    idx = list(range(polygon.n))
    tris: list[tuple[int, int, int]] = []
    # only non-convex remaining vertices can lie in an ear candidate's closed triangle (a convex
    # vertex inside would force a reflex one inside too, or lie on the boundary of the triangle
    # where a flat or reflex vertex also is); the set shrinks as ears are cut
    nonconvex = {k for k in idx
                 if cross(V[k - 1], V[k], V[(k + 1) % polygon.n]) <= 0}

    def is_ear(k: int) -> bool:
        m = len(idx)
        a, v, b = idx[k - 1], idx[k], idx[(k + 1) % m]
        if cross(V[a], V[v], V[b]) <= 0:
            return False
        for j in nonconvex:
            if j in (a, v, b):
                continue
            if _in_closed_triangle(V[j], V[a], V[v], V[b]):
                return False
        return True

    k = 0
    stall = 0
    while len(idx) > 3:
        m = len(idx)
        k %= m
        if is_ear(k):
            a, v, b = idx[k - 1], idx[k], idx[(k + 1) % m]
            tris.append((a, v, b))
            del idx[k]
            nonconvex.discard(v)
            m -= 1
            for j in (k - 1, k % m):  # the neighbours' angles changed
                a2, v2, b2 = idx[j - 1], idx[j], idx[(j + 1) % m]
                if cross(V[a2], V[v2], V[b2]) > 0:
                    nonconvex.discard(v2)
                else:
                    nonconvex.add(v2)
            stall = 0
            k = max(k - 1, 0)
        else:
            k += 1
            stall += 1
            if stall > 2 * m:  # pragma: no cover - the two-ears theorem forbids it
                raise AssertionError("ear clipping found no ear")
    a, v, b = idx
    if cross(V[a], V[v], V[b]) == 0:  # pragma: no cover - a flat remainder has zero area
        raise AssertionError("ear clipping left a flat triangle")
    tris.append((a, v, b))
    return tris


def _sleeve(tris: Sequence[tuple[int, int, int]], s: int, t: int) -> list[int]:
    """Triangle indices from one containing ``s`` to one containing ``t`` in the dual tree."""
    edge_owner: dict[tuple[int, int], list[int]] = {}
    for i, tri in enumerate(tris):
        for j in range(3):
            a, b = tri[j], tri[(j + 1) % 3]
            edge_owner.setdefault((min(a, b), max(a, b)), []).append(i)
    adj: list[list[int]] = [[] for _ in tris]
    for owners in edge_owner.values():
        if len(owners) == 2:
            i, j = owners
            adj[i].append(j)
            adj[j].append(i)
    starts = [i for i, tri in enumerate(tris) if s in tri]
    parent = {i: -1 for i in starts}
    queue = deque(starts)
    while queue:
        i = queue.popleft()
        if t in tris[i]:
            chain = [i]
            while parent[chain[-1]] != -1:
                chain.append(parent[chain[-1]])
            return chain[::-1]
        for j in adj[i]:
            if j not in parent:
                parent[j] = i
                queue.append(j)
    raise AssertionError("the dual graph of a triangulation is connected")  # pragma: no cover


def _portals(tris: Sequence[tuple[int, int, int]], sleeve: Sequence[int]) -> list[tuple[int, int]]:
    """(left, right) vertex of each diagonal crossed, as seen walking along the sleeve."""
    out = []
    for i, j in zip(sleeve, sleeve[1:], strict=False):
        x = tris[i]
        shared = set(tris[j])
        for k in range(3):
            a, b = x[k], x[(k + 1) % 3]
            if a in shared and b in shared:
                # a ccw triangle left through its edge a -> b: b is on the left, a on the right
                out.append((b, a))
                break
    return out


def canonical_path(points: Sequence[Point], chain: Sequence[int]) -> list[int]:
    """``chain`` without straight intermediate vertices (collinear and going forward)."""
    out: list[int] = []
    for k in chain:
        if out and out[-1] == k:
            continue
        while len(out) >= 2:
            a, b, c = points[out[-2]], points[out[-1]], points[k]
            if cross(a, b, c) == 0 and dot(b, a, c) <= 0:
                out.pop()
            else:
                break
        out.append(k)
    return out


def shortest_path(polygon: Polygon, s: int, t: int, /) -> list[int]:
    """The shortest path from vertex ``s`` to vertex ``t`` inside the closed polygon, as a
    canonical chain of internal vertex indices (``s`` first, ``t`` last).

    Time: O(n^2) for the triangulation, O(n) for the funnel.  The path is unique in a simple
    polygon; its inner vertices are reflex vertices.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)])
    >>> shortest_path(P, 2, 4)
    [2, 3, 4]
    """
    if s == t:
        return [s]
    V = polygon.vertices
    tris = triangulate(polygon)
    sleeve = _sleeve(tris, s, t)
    portals = [(s, s), *_portals(tris, sleeve), (t, t)]
    path = [s]
    apex = left = right = s
    apex_i = left_i = right_i = 0
    i = 1
    while i < len(portals):
        lft, rgt = portals[i]
        # tighten the right side of the funnel
        if cross(V[apex], V[right], V[rgt]) >= 0:
            if right == apex or cross(V[apex], V[left], V[rgt]) < 0:
                right, right_i = rgt, i
            else:
                # the right side crossed the left one: the left corner is on the path
                path.append(left)
                apex, apex_i = left, left_i
                left = right = apex
                left_i = right_i = apex_i
                i = apex_i + 1
                continue
        # tighten the left side
        if cross(V[apex], V[left], V[lft]) <= 0:
            if left == apex or cross(V[apex], V[right], V[lft]) > 0:
                left, left_i = lft, i
            else:
                path.append(right)
                apex, apex_i = right, right_i
                left = right = apex
                left_i = right_i = apex_i
                i = apex_i + 1
                continue
        i += 1
    path.append(t)
    return canonical_path(V, path)


def shortest_path_length(polygon: Polygon, path: Sequence[int]):  # type: ignore[no-untyped-def]
    """Exact length of a vertex chain: a sum of square roots (an algebraic number)."""
    from ..numbers.algebraic.real import sqrt

    V = polygon.vertices
    total = 0
    for a, b in zip(path, path[1:], strict=False):
        (x0, y0), (x1, y1) = V[a], V[b]
        total = total + sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2)
    return total
