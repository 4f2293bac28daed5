"""A triangulation of a simple polygon, built once per polygon and checked exactly.

Method: ear clipping over a uniform grid of the remaining vertices (an ear test looks only at
the vertices in the grid cells under the ear's bounding box), every orientation sign through
the proven float filter of :mod:`exactstreet.geometry.filters` with the exact kernel below its
bound. A vertex ``v`` with neighbours ``u, w`` in the remaining polygon is an ear when
``orient(u, v, w) > 0`` and no other remaining vertex lies in the closed triangle ``u v w``:
then no edge can cross the diagonal ``u w`` either (it would have to enter and leave the
triangle through that one side), so the diagonal is inside.  A straight (flat) vertex is never
an ear, so no triangle is degenerate.  Expected O(n) ear tests on the suite's families, O(n^2)
in the worst case; it is preprocessing, done once per polygon.

The result is *certified* before use (:func:`check_triangulation`): ``n - 2`` triangles, each
strictly counter-clockwise with polygon vertices, every polygon edge in exactly one triangle
and in its direction, every other triangle side shared by exactly two triangles in opposite
directions, and the areas summing exactly to the polygon's.  A failed check is a bug
(``AssertionError``), never an answer.  ``docs/scale.md`` has the argument.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np

from .filters import polygon_arrays
from .floats import ORIENT_FACTOR
from .kernel import cross
from .polygon import Polygon

__all__ = ["Triangulation", "check_triangulation", "is_triangulated", "triangulation"]


@dataclass(frozen=True)
class Triangulation:
    """Triangles ``tris[t] = (a, b, c)`` (counter-clockwise vertex indices) and neighbours
    ``nbrs[t][j]``: the triangle across side ``j`` (from ``tris[t][j]`` to
    ``tris[t][(j + 1) % 3]``), or ``-1`` when that side is a polygon edge."""

    polygon: Polygon
    tris: tuple[tuple[int, int, int], ...]
    nbrs: tuple[tuple[int, int, int], ...]
    #: ``tris`` as an ``(n - 2, 3)`` integer array (vectorised point location).
    arrays: Any = None


def _orient_sign(P: Polygon, fl, i: int, j: int, k: int) -> int:
    if fl is not None:
        xs, ys, mv = fl
        m = max(mv[i], mv[j], mv[k])
        det = (xs[j] - xs[i]) * (ys[k] - ys[i]) - (ys[j] - ys[i]) * (xs[k] - xs[i])
        b = (m * m) * ORIENT_FACTOR
        if det > b:
            return 1
        if det < -b:
            return -1
    V = P.vertices
    c = cross(V[i], V[j], V[k])
    return (c > 0) - (c < 0)


def _any_in_triangle(P: Polygon, np_, alive, u: int, v: int, w: int, box) -> bool:
    """Whether a living vertex other than ``u, v, w`` lies in the closed triangle ``u v w``:
    vectorised over every vertex in the float box (exact containment implies float
    containment), orientation signs through the proven filter, exact where it cannot tell."""
    xs, ys, mv, order, xsorted = np_
    bx0, bx1, by0, by1 = box
    idx = order[np.searchsorted(xsorted, bx0, "left"):np.searchsorted(xsorted, bx1, "right")]
    idx = idx[alive[idx] & (ys[idx] >= by0) & (ys[idx] <= by1)]
    idx = idx[(idx != u) & (idx != v) & (idx != w)]
    if not len(idx):
        return False
    px, py, pm = xs[idx], ys[idx], mv[idx]
    inside = np.ones(len(idx), dtype=bool)
    unsure = np.zeros(len(idx), dtype=bool)
    for a, b in ((u, v), (v, w), (w, u)):
        m = np.maximum(pm, max(mv[a], mv[b]))
        det = (xs[b] - xs[a]) * (py - ys[a]) - (ys[b] - ys[a]) * (px - xs[a])
        bound = (m * m) * ORIENT_FACTOR
        inside &= det >= -bound  # certified negative: outside
        unsure |= np.abs(det) <= bound
    if bool(np.any(inside & ~unsure)):
        return True
    V = P.vertices
    for p in idx[inside & unsure].tolist():
        if all(cross(V[a], V[b], V[p]) >= 0 for a, b in ((u, v), (v, w), (w, u))):
            return True
    return False


def _ear_clip(P: Polygon) -> list[tuple[int, int, int]]:
    n = P.n
    arr = polygon_arrays(P)
    fl = None if arr is None else (arr.xs.tolist(), arr.ys.tolist(), arr.mv.tolist())
    if fl is None:  # outside range (R): one cell, every test exact
        xs = ys = [0.0] * n
    else:
        xs, ys = fl[0], fl[1]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    # about one vertex per cell, cells about square (a long corridor gets a long grid)
    w, h = x1 - x0, y1 - y0
    if w > 0 and h > 0:
        sx = max(1, min(n, int((n * w / h) ** 0.5)))
        sy = max(1, min(n, n // sx))
    else:
        sx = sy = 1
    wx = w / sx or 1.0
    wy = h / sy or 1.0

    def cell(k: int) -> tuple[int, int]:
        return (min(sx - 1, max(0, int((xs[k] - x0) / wx))),
                min(sy - 1, max(0, int((ys[k] - y0) / wy))))

    cells_of = [cell(k) for k in range(n)]
    gx_of = [c[0] for c in cells_of]
    gy_of = [c[1] for c in cells_of]
    grid: dict[tuple[int, int], set[int]] = {}
    for k in range(n):
        grid.setdefault(cells_of[k], set()).add(k)
    alive_np = np.ones(n, dtype=bool)
    np_ = None
    if arr is not None:
        order = np.argsort(arr.xs, kind="stable")
        np_ = (arr.xs, arr.ys, arr.mv, order, arr.xs[order])
    prv = [(k - 1) % n for k in range(n)]
    nxt = [(k + 1) % n for k in range(n)]
    alive = [True] * n

    def in_closed_triangle(a: int, b: int, c: int, p: int) -> bool:
        return (_orient_sign(P, fl, a, b, p) >= 0 and _orient_sign(P, fl, b, c, p) >= 0
                and _orient_sign(P, fl, c, a, p) >= 0)

    def is_ear(v: int) -> bool:
        u, w = prv[v], nxt[v]
        if _orient_sign(P, fl, u, v, w) <= 0:
            return False
        # the grid cells under the triangle's box: a vertex in the exact box has its (correctly
        # rounded, so monotone) float in the float box, and the cell index is monotone in it
        cu, cv, cw = gx_of[u], gx_of[v], gx_of[w]
        ru, rv, rw = gy_of[u], gy_of[v], gy_of[w]
        c0, c1 = (cu, cv) if cu <= cv else (cv, cu)
        c0, c1 = (cw if cw < c0 else c0), (cw if cw > c1 else c1)
        r0, r1 = (ru, rv) if ru <= rv else (rv, ru)
        r0, r1 = (rw if rw < r0 else r0), (rw if rw > r1 else r1)
        xu, xv, xw, yu, yv, yw = xs[u], xs[v], xs[w], ys[u], ys[v], ys[w]
        bx0, bx1 = (xu, xv) if xu <= xv else (xv, xu)
        bx0, bx1 = (xw if xw < bx0 else bx0), (xw if xw > bx1 else bx1)
        by0, by1 = (yu, yv) if yu <= yv else (yv, yu)
        by0, by1 = (yw if yw < by0 else by0), (yw if yw > by1 else by1)
        if (c1 - c0 + 1) * (r1 - r0 + 1) > 32 and fl is not None:
            return not _any_in_triangle(P, np_, alive_np, u, v, w, (bx0, bx1, by0, by1))
        for gx in range(c0, c1 + 1):
            for gy in range(r0, r1 + 1):
                for p in grid.get((gx, gy), ()):
                    if (bx0 <= xs[p] <= bx1 and by0 <= ys[p] <= by1 and p != u and p != v
                            and p != w and in_closed_triangle(u, v, w, p)):
                        return False
        return True

    tris: list[tuple[int, int, int]] = []
    remaining = n
    work = list(range(n))
    while remaining > 3:
        if not work:
            work = [k for k in range(n) if alive[k]]  # a full pass: some ear always exists
        progressed = False
        pending = work
        work = []
        for v in pending:
            if not alive[v] or remaining <= 3:
                continue
            if is_ear(v):
                u, w = prv[v], nxt[v]
                tris.append((u, v, w))
                alive[v] = False
                alive_np[v] = False
                grid[cells_of[v]].discard(v)
                nxt[u], prv[w] = w, u
                remaining -= 1
                work += [u, w]
                progressed = True
        if not progressed and not work:
            raise AssertionError("ear clipping found no ear: the polygon is not simple")
    v = next(k for k in range(n) if alive[k])
    tris.append((prv[v], v, nxt[v]))
    return tris


def check_triangulation(P: Polygon, tris: list[tuple[int, int, int]]) -> tuple[tuple[int, int,
                                                                                    int], ...]:
    """The neighbours of ``tris`` after the exact checks of the module docstring
    (``AssertionError`` when one fails)."""
    n = P.n
    V = P.vertices
    if len(tris) != n - 2:
        raise AssertionError(f"{len(tris)} triangles for {n} vertices")
    sides: dict[tuple[int, int], tuple[int, int]] = {}
    area = 0
    for t, (a, b, c) in enumerate(tris):
        det = cross(V[a], V[b], V[c])
        if not det > 0:
            raise AssertionError(f"triangle {t} is not strictly counter-clockwise")
        area += det
        for j, (x, y) in enumerate(((a, b), (b, c), (c, a))):
            if (x, y) in sides:
                raise AssertionError(f"side {x}-{y} used twice in one direction")
            sides[(x, y)] = (t, j)
    poly2 = 0
    for k in range(n):
        poly2 += V[k][0] * V[(k + 1) % n][1] - V[(k + 1) % n][0] * V[k][1]
    if area != poly2:
        raise AssertionError("the triangles' areas do not sum to the polygon's")
    nbrs = [[-1, -1, -1] for _ in tris]
    for (x, y), (t, j) in sides.items():
        if y == (x + 1) % n:
            continue  # a polygon edge, in its own direction
        other = sides.get((y, x))
        if other is None:
            raise AssertionError(f"diagonal {x}-{y} has one triangle")
        nbrs[t][j] = other[0]
    for k in range(n):
        if (k, (k + 1) % n) not in sides:
            raise AssertionError(f"polygon edge {k} is in no triangle")
        if ((k + 1) % n, k) in sides:
            raise AssertionError(f"polygon edge {k} is used backwards")
    return tuple(tuple(x) for x in nbrs)  # type: ignore[misc]


_CACHE: weakref.WeakKeyDictionary[Polygon, Triangulation] = weakref.WeakKeyDictionary()


def triangulation(polygon: Polygon, /) -> Triangulation:
    """The polygon's certified triangulation (built on first use, cached by identity).

    >>> T = triangulation(Polygon.from_points([(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)]))
    >>> len(T.tris), sorted(map(sorted, T.tris))
    (3, [[0, 1, 3], [0, 3, 4], [1, 2, 3]])
    """
    try:
        return _CACHE[polygon]
    except KeyError:
        pass
    tris = _ear_clip(polygon)
    T = Triangulation(polygon, tuple(tris), check_triangulation(polygon, tris),
                      np.array(tris, dtype=np.intp).reshape(-1, 3))
    _CACHE[polygon] = T
    return T


def is_triangulated(polygon: Polygon, /) -> bool:
    """Whether :func:`triangulation` has built (and cached) the polygon's triangulation."""
    return polygon in _CACHE
