"""Ray shooting through a bounding-volume tree built once per polygon, behind the float filter.

The answer is exactly :meth:`exactstreet.geometry.polygon.Polygon.ray_first_hit` (the same exact
:class:`~exactstreet.geometry.polygon.Hit`); only the search for it changes.  The argument, and why
this structure rather than a trapezoidal map or a triangulation walk, is in ``docs/scale.md``.  In
short:

* The tree.  Edges are split at the median of their box centres along the longer side of the
  current box until at most :data:`LEAF` edges remain; each node keeps the float box of its
  edges' endpoint doubles (correctly rounded, so each vertex's double lies in it) and the largest
  coordinate magnitude ``M`` of those doubles.  Built once per polygon, O(n log n).
* Pruning a node (never a decision, only skipped work).  For a vertex ``v`` the exact side
  ``dx (vy - oy) - dy (vx - ox)`` and projection ``dx (vx - ox) + dy (vy - oy)`` differ from the
  same expressions, in exact real arithmetic, on the doubles of ``v``, ``o``, ``d`` by at most
  ``8 u D M`` (conversion), and those linear functions take their extremes over the node's box
  at its corners, where evaluating them in doubles adds at most ``12 u D M``.  The node is
  skipped only when all four corners clear ``2**-45 D M = 256 u D M`` (all its vertices then
  lie strictly on one side of the ray's line: no edge of the node is met), when every corner's
  projection is below ``-2**-45 D M`` (everything is behind the origin), or when every corner's
  projection exceeds (rounded up) the best exact hit found so far plus that bound.
* Leaves.  The vertex sides and the candidate crossings are decided with the per-vertex filter
  of :mod:`exactstreet.geometry.filters` (bound ``32 u D M``; exact below it), and every candidate
  that could come first is evaluated exactly (:func:`~exactstreet.geometry.kernel.ray_segment_hit`),
  compared exactly with the best so far.  Vertex ``k`` is examined with edge ``k`` only: if that
  edge's node is skipped, the skip itself proves vertex ``k`` is not a better hit.

Cost: O(log n) node visits for a ray whose neighbourhood is not crowded with boxes it passes
near, O(n) in the worst case (a ray grazing the boxes of every edge); the exact work is the
same as the O(n) filtered scan's or less.  Input outside range (R) of ``docs/filters.md`` goes
to :func:`exactstreet.geometry.filters.ray_first_hit_fast` (which itself falls back to the
reference).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from heapq import heappop, heappush
from typing import Any

import numpy as np

from ..numbers.rational import Q
from .filters import point_floats, polygon_arrays
from .floats import RAY_FACTOR, RAY_FACTOR_WIDE, STATS, to_float
from .kernel import Point, exact_div, ray_segment_hit
from .polygon import Hit, Polygon
from .simplicity import format_point

__all__ = ["LEAF", "LEAF_BUDGET", "MEAN_LEAVES", "RAY_TREE_THRESHOLD", "TREE_STATS", "RayTree",
           "ray_first_hit_tree", "ray_hits_iter", "ray_tree"]

#: From this many vertices on, :func:`ray_hits_iter` walks through the ray tree.
RAY_TREE_THRESHOLD = 64


@dataclass
class TreeStats:
    """Shots answered by the tree and shots it handed to the scan (for benchmarks and tests)."""

    answered: int = 0
    gave_up: int = 0

    def reset(self) -> None:
        self.answered = self.gave_up = 0


#: Module-wide counters; reset with ``TREE_STATS.reset()``.
TREE_STATS = TreeStats()

#: Largest number of edges in a leaf.
LEAF = 8
#: Leaves examined before a shot gives up on the tree and scans every edge (vectorised):
#: long oblique edges (a star's spikes near its box's diagonals) have boxes that a ray along
#: them crosses by the hundred, and then the O(n) numpy scan is the faster exact search.
LEAF_BUDGET = 12
#: When the shots of a polygon have examined more leaves than this on average (after 32 shots),
#: its later shots go straight to the scan: about the cost of one vectorised scan.
MEAN_LEAVES = 5
#: ``256 u``: the node bound is ``_NODE_FACTOR * D * M`` (docs/scale.md, Lemma T1).
_NODE_FACTOR = 2.0**-45


class RayTree:
    """The bounding-volume tree of one polygon's edges (see the module docstring)."""

    def __init__(self, polygon: Polygon, arr: Any) -> None:
        n = polygon.n
        #: Shots answered, shots given up (crowded boxes) and leaves examined in all; when the
        #: shots cost more leaves on average than a scan is worth, the polygon's shots go
        #: straight to the scan.
        self.answered = self.gave_up = self.leaves = 0
        self.polygon = polygon
        self.xs: list[float] = arr.xs.tolist()
        self.ys: list[float] = arr.ys.tolist()
        self.mv: list[float] = arr.mv.tolist()
        xlo, xhi, ylo, yhi, me = arr.xlo, arr.xhi, arr.ylo, arr.yhi, arr.me
        cx, cy = (xlo + xhi) * 0.5, (ylo + yhi) * 0.5  # split heuristics only
        # node arrays (Python lists: the traversal is scalar)
        self.bx0: list[float] = []
        self.bx1: list[float] = []
        self.by0: list[float] = []
        self.by1: list[float] = []
        self.bm: list[float] = []
        self.kids: list[tuple[int, int] | None] = []
        self.leaf: list[list[int] | None] = []

        def new(idx: np.ndarray) -> int:
            k = len(self.bx0)
            x0, x1 = float(xlo[idx].min()), float(xhi[idx].max())
            y0, y1 = float(ylo[idx].min()), float(yhi[idx].max())
            self.bx0.append(x0)
            self.bx1.append(x1)
            self.by0.append(y0)
            self.by1.append(y1)
            self.bm.append(float(me[idx].max()))
            self.kids.append(None)
            self.leaf.append(None)
            return k

        root = new(np.arange(n))
        work = [(root, np.arange(n))]
        while work:
            node, idx = work.pop()
            if len(idx) <= LEAF:
                self.leaf[node] = sorted(idx.tolist())
                continue
            key = cx[idx] if (self.bx1[node] - self.bx0[node]
                              >= self.by1[node] - self.by0[node]) else cy[idx]
            order = idx[np.argsort(key, kind="stable")]
            half = len(order) // 2
            a, b = order[:half], order[half:]
            ka, kb = new(a), new(b)
            self.kids[node] = (ka, kb)
            work.append((ka, a))
            work.append((kb, b))

    def first_hit(self, o: Point, d: Point, of: tuple[float, float],
                  df: tuple[float, float], on_ray: int | None = None) -> Hit | None | str:
        """The first hit of ``polygon.ray_hits(o, d)``, ``None`` when there is none, or
        :data:`_GIVE_UP` after :data:`LEAF_BUDGET` leaves (the answer is then left to the
        vectorised scan, which is exact too).  ``on_ray``: a vertex the caller knows to lie
        on the open ray (checked by :func:`ray_first_hit_tree`), taken as the best hit so far
        (only prunes)."""
        P = self.polygon
        n = P.n
        V = P.vertices
        xs, ys, mv = self.xs, self.ys, self.mv
        bx0, bx1, by0, by1, bm = self.bx0, self.bx1, self.by0, self.by1, self.bm
        kids, leaf = self.kids, self.leaf
        ox, oy = of
        dx, dy = df
        D = max(abs(dx), abs(dy))
        mo = max(abs(ox), abs(oy))
        o0, o1, d0, d1 = o[0], o[1], d[0], d[1]
        dd = d0 * d0 + d1 * d1
        best: Hit | None = None
        best_t: Any = None
        limit = math.inf
        signs: dict[int, int] = {}
        if on_ray is not None:
            v = V[on_ray]
            t = (v[0] - o0) * d0 + (v[1] - o1) * d1
            best, best_t = Hit(Q(t) / dd, v, vertex=on_ray), t
            limit = math.nextafter(to_float(Q(t)), math.inf)

        def side(k: int) -> int:
            s = signs.get(k)
            if s is not None:
                return s
            f = dx * (ys[k] - oy) - dy * (xs[k] - ox)
            b = RAY_FACTOR * (D * max(mv[k], mo))
            if f > b:
                s = 1
            elif f < -b:
                s = -1
            else:
                STATS.exact_sides += 1
                v = V[k]
                c = d0 * (v[1] - o1) - d1 * (v[0] - o0)
                s = (c > 0) - (c < 0)
            signs[k] = s
            return s

        def bound(i: int) -> float | None:
            """A float below the exact projection of every vertex of node ``i`` whose edges
            the ray's line may meet, or ``None`` when the node is provably irrelevant."""
            E = _NODE_FACTOR * (D * max(bm[i], mo))
            x0, x1, y0, y1 = bx0[i] - ox, bx1[i] - ox, by0[i] - oy, by1[i] - oy
            s00, s01 = dx * y0 - dy * x0, dx * y1 - dy * x0
            s10, s11 = dx * y0 - dy * x1, dx * y1 - dy * x1
            if (s00 > E and s01 > E and s10 > E and s11 > E) or (
                    s00 < -E and s01 < -E and s10 < -E and s11 < -E):
                return None
            p00, p01 = dx * x0 + dy * y0, dx * x0 + dy * y1
            p10, p11 = dx * x1 + dy * y0, dx * x1 + dy * y1
            if max(p00, p01, p10, p11) < -E:
                return None
            return min(p00, p01, p10, p11) - E

        # best first by the lower bound: a node whose bound exceeds the best exact hit found
        # (rounded up, and widened by the rounding of the bound itself) cannot hold a nearer one
        b0 = bound(0)
        heap = [] if b0 is None else [(b0, 0)]
        budget = LEAF_BUDGET
        while heap:
            low, i = heappop(heap)
            if low > limit:
                break
            ch = kids[i]
            if ch is not None:
                for c in ch:
                    bc = bound(c)
                    if bc is not None and bc <= limit:
                        heappush(heap, (bc, c))
                continue
            budget -= 1
            self.leaves += 1
            if budget < 0:
                return _GIVE_UP  # crowded boxes: the caller scans instead
            for e in leaf[i]:  # type: ignore[union-attr]
                f = (e + 1) % n
                se, sf = side(e), side(f)
                if se == 0:
                    v = V[e]
                    t = (v[0] - o0) * d0 + (v[1] - o1) * d1
                    if t > 0 and (best_t is None or t < best_t):
                        best, best_t = Hit(Q(t) / dd, v, vertex=e), t
                        limit = math.nextafter(to_float(Q(t)), math.inf)
                if se * sf < 0:
                    ta = dx * (xs[e] - ox) + dy * (ys[e] - oy)
                    tb = dx * (xs[f] - ox) + dy * (ys[f] - oy)
                    ba = RAY_FACTOR_WIDE * (D * max(mv[e], mo))
                    bb = RAY_FACTOR_WIDE * (D * max(mv[f], mo))
                    if max(ta + ba, tb + bb) <= 0.0:
                        continue  # the crossing is behind the origin (Lemma 2)
                    if min(ta - ba, tb - bb) > limit:
                        continue  # provably farther than the best exact hit
                    STATS.exact_hits += 1
                    lam = ray_segment_hit(o, d, V[e], V[f])
                    if lam is not None:
                        t = lam * dd
                        if best_t is None or t < best_t:
                            best = Hit(lam, (o0 + lam * d0, o1 + lam * d1), edge=e)
                            best_t = t
                            limit = math.nextafter(to_float(Q(t)), math.inf)
        return best


_GIVE_UP = "give up"

_TREES: weakref.WeakKeyDictionary[Polygon, RayTree | None] = weakref.WeakKeyDictionary()


def ray_tree(polygon: Polygon, /) -> RayTree | None:
    """The polygon's tree (built on first use, cached by identity), or ``None`` outside range
    (R) of ``docs/filters.md``."""
    try:
        return _TREES[polygon]
    except KeyError:
        pass
    arr = polygon_arrays(polygon)
    tree = RayTree(polygon, arr) if arr is not None else None
    _TREES[polygon] = tree
    return tree


def ray_first_hit_tree(polygon: Polygon, o: Point, d: Point, /, *, adaptive: bool = True,
                       on_ray: int | None = None) -> Hit:
    """Same result as :meth:`Polygon.ray_first_hit` (the same exact :class:`Hit`, the same
    ``ValueError``s), through :func:`ray_tree`.  ``adaptive=False`` skips the switch to the scan
    after crowded shots (:data:`MEAN_LEAVES`; one shot still gives up after
    :data:`LEAF_BUDGET` leaves): for callers whose shots are mostly cheap.  ``on_ray``: a
    vertex known to lie on the open ray (so the answer is at or before it: pruning only).

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> ray_first_hit_tree(P, (1, 1), (1, 0))
    Hit(param=mpq(3,1), point=(mpq(4,1), mpq(1,1)), vertex=None, edge=1)
    """
    if d[0] == 0 and d[1] == 0:
        raise ValueError("ray direction is the zero vector")
    if on_ray is not None:
        v = polygon.vertices[on_ray]
        if d[0] * (v[1] - o[1]) - d[1] * (v[0] - o[0]) != 0 or not (
                (v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1] > 0):
            raise ValueError(f"vertex {on_ray} is not on the open ray")
    tree = ray_tree(polygon)
    of, df = point_floats(o), point_floats(d)
    if tree is None or of is None or df is None:
        from .filters import ray_first_hit_fast

        return ray_first_hit_fast(polygon, o, d)
    shots = tree.answered + tree.gave_up
    if adaptive and shots >= 32 and tree.leaves > MEAN_LEAVES * shots:
        # this polygon's boxes are crowded along its rays (a cost choice, never an answer)
        from .filters import ray_first_hit_fast

        return ray_first_hit_fast(polygon, o, d)
    STATS.rays += 1
    hit = tree.first_hit(o, d, of, df, on_ray)
    if hit is _GIVE_UP:
        STATS.rays -= 1  # counted again by the scan
        TREE_STATS.gave_up += 1
        tree.gave_up += 1
        from .filters import ray_first_hit_fast

        return ray_first_hit_fast(polygon, o, d)
    TREE_STATS.answered += 1
    tree.answered += 1
    if hit is None:
        raise ValueError(f"the ray from {format_point(o)} meets no boundary: is the origin "
                         "inside the polygon?")
    return hit


def ray_hits_iter(polygon: Polygon, o: Point, d: Point, /):  # type: ignore[no-untyped-def]
    """The hits of :meth:`Polygon.ray_hits`, the same exact :class:`Hit` objects' values, one at a
    time: for callers that stop at the first hit that matters (a window's cut).

    From :data:`RAY_TREE_THRESHOLD` vertices on, each next hit is a shot from the previous
    hit's vertex through the ray tree of :mod:`exactstreet.geometry.rayshoot` (the open ray beyond
    a vertex on it is the ray from that vertex), or, along an edge lying on the ray, that
    edge's far end (no other boundary point lies inside it); after a crossing inside an
    edge the next shot starts at the crossing (its own edge is met there at parameter 0,
    which an open ray does not count).  Time per hit: one shot, O(log n) typical.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> [h.vertex for h in ray_hits_iter(P, (0, 4), (1, -1))]
    [3, 1]
    """
    if polygon.n < RAY_TREE_THRESHOLD:
        yield from polygon.ray_hits(o, d)
        return
    if d[0] == 0 and d[1] == 0:
        raise ValueError("ray direction is the zero vector")
    dd = d[0] * d[0] + d[1] * d[1]
    V, n = polygon.vertices, polygon.n
    cur, k = o, None
    for _ in range(2 * n + 1):  # a ray meets each vertex and each edge at most once
        h = None
        if k is not None:  # from a vertex: an edge along the ray leads to its far end
            v = V[k]
            for u in ((k + 1) % n, k - 1 if k else n - 1):
                w = V[u]
                ex, ey = w[0] - v[0], w[1] - v[1]
                if ex * d[1] - ey * d[0] == 0 and ex * d[0] + ey * d[1] > 0:
                    h = Hit(None, w, vertex=u)
                    break
        if h is None:
            try:
                h = ray_first_hit_tree(polygon, cur, d)
            except ValueError:
                return  # no boundary point beyond (ray_hits would end its list here)
        x, y = h.point
        yield Hit(exact_div((x - o[0]) * d[0] + (y - o[1]) * d[1], dd), h.point,
                  vertex=h.vertex, edge=h.edge)
        cur, k = (V[h.vertex], h.vertex) if h.vertex is not None else (h.point, None)
    raise AssertionError("more hits than boundary features: the walk went back")
