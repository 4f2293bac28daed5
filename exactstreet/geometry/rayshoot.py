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

The default tree is :class:`OrientedTree` (:data:`ORIENTED_TREE`): the same search, each node
bounded by an oriented box certified to contain its vertices (Lemma T2, ``docs/scale.md`` §1c),
split in boundary order or spatially, whichever gives smaller boxes; on a star's spikes its
boxes are thin where the axis boxes above are squares that every nearby ray crosses.  The
axis-box :class:`RayTree` stays as the baseline (``ORIENTED_TREE = False``).  The oriented
tree's heap key is the ray's certified entry into each node's two slabs (Lemma T4,
``docs/scale.md`` §1d; :data:`ENTRY_KEY`), which also skips the nodes the ray has left behind
before any hit is known; ``ENTRY_KEY = False`` keeps the corner key of Lemmas T2 and T3.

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

__all__ = ["ENTRY_KEY", "LEAF", "LEAF_BUDGET", "MEAN_LEAVES", "ORIENTED_TREE", "RAY_TREE_THRESHOLD",
           "SCAN_N", "TREE_STATS", "OrientedTree", "RayTree",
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
#: From this many vertices on, the oriented tree's leaf budget grows like n (:func:`_scan_leaves`).
SCAN_N = 10_000
#: Lemma T3 (``docs/scale.md`` §1c): the separating-axis margin ``2^-44 M`` (``512 u M``), the
#: slack of the ray's reach ``1 + 2^-40`` and the error term ``2^-48 D`` (``32 u D``) of ``w . d``.
_SAT_FACTOR = 2.0**-44
_UP = 1.0 + 2.0**-40
_WD_FACTOR = 2.0**-48
#: ``256 u``: the node bound is ``_NODE_FACTOR * D * M`` (docs/scale.md, Lemma T1).
_NODE_FACTOR = 2.0**-45
#: Lemma T4 (``docs/scale.md`` §1d): the entry bound is rounded down by the factor ``1 - 2^-40``.
_DOWN = 1.0 - 2.0**-40
#: The oriented tree's heap key and pruning (``docs/scale.md`` §1d): ``True`` Lemma T4 (the ray's
#: entry into each node's slabs, and the nodes it has left behind skipped before any hit),
#: ``False`` Lemmas T2 and T3 only (the reference).  The answers are the same either way
#: (``tests/test_filters.py::test_alternatives_entry_key_*``).
ENTRY_KEY = True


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

    def budget(self) -> int:
        """Leaves a shot may examine before it hands over to the scan."""
        return LEAF_BUDGET

    def mean_leaves(self) -> int:
        """Mean leaves per shot above which the polygon's shots go to the scan directly."""
        return MEAN_LEAVES

    def _bounder(self, ox: float, oy: float, dx: float, dy: float, D: float,
                 mo: float):  # type: ignore[no-untyped-def]
        """The node bound of Lemma T1 (``docs/scale.md`` §1b) for one ray, as a function of
        the node: the float box's four corners."""
        bx0, bx1, by0, by1, bm = self.bx0, self.bx1, self.by0, self.by1, self.bm

        def bound(i: int, limit: float = math.inf) -> float | None:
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

        return bound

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

        bound = self._bounder(ox, oy, dx, dy, D, mo)

        # best first by the lower bound: a node whose bound exceeds the best exact hit found
        # (rounded up, and widened by the rounding of the bound itself) cannot hold a nearer one
        b0 = bound(0, limit)
        heap = [] if b0 is None else [(b0, 0)]
        budget = self.budget()
        while heap:
            low, i = heappop(heap)
            if low > limit:
                break
            ch = kids[i]
            if ch is not None:
                for c in ch:
                    bc = bound(c, limit)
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


#: The tree :func:`ray_tree` builds: ``True`` the boundary-order tree with oriented boxes
#: (:class:`OrientedTree`), ``False`` the median-split tree of axis boxes (:class:`RayTree`, the
#: baseline kept for comparison; ``benchmarks/bench_street.py --trees``).  The answers are the
#: same either way (``tests/test_filters.py::test_alternatives_tree_*``).
ORIENTED_TREE = True

#: Oriented boxes are enlarged by ``_GROW * M`` (``M`` the node's largest coordinate magnitude)
#: before their containment is certified: it keeps the certificate's orientation determinants
#: above the bound of Lemma 1 of ``docs/filters.md`` even for a node whose vertices are
#: collinear (a box of width ``2 * _GROW * M``).  A heuristic size: only the certificate counts.
_GROW = 2.0**-20


class OrientedTree(RayTree):
    """The tree of edges with oriented boxes: each node bounded by a float quadrilateral
    certified to contain the doubles of its edges' endpoints (``docs/scale.md`` §1b, Lemma T2).

    * The splits.  A node's edges are halved either in boundary order (a run of a star's
      spikes, side by side) or at the median of their centres along the node's principal axis
      (the two walls of a corridor together), whichever gives the two children the smaller
      total box area (a heuristic: only the certificate below counts for the answers); leaves
      have at most :data:`LEAF` edges.  Where an axis box of a run of oblique spikes is a
      square that every nearby ray crosses, the oriented box of the same run is a thin
      rectangle.
    * The box.  The node's endpoint doubles in the frame of their principal axis (floats; any
      frame would do), the extremes moved out by :data:`_GROW` ``* M``, the four corners
      mapped back to doubles.  Kept only when the orientation filter (Lemma 1 of
      ``docs/filters.md``) certifies the quadrilateral convex and counter-clockwise and every
      endpoint double of the node strictly inside it; otherwise the node's axis box (the min
      and max of the doubles, which contains them by construction).  Built level by level with
      numpy, O(n log n).
    * Queries: :meth:`RayTree.first_hit` with the node bound of Lemma T2 (the quadrilateral's
      corners instead of the axis box's) and, once a hit is known, the separating axes of the
      node's frame (Lemma T3: the ray up to that hit against the box's extents along its own
      two axes), so the answer is still exactly :meth:`Polygon.ray_first_hit`'s.  The leaf
      budget and the polygon's mean-leaves switch grow with ``n`` (:func:`_scan_leaves`): a
      scan costs O(n), a leaf does not.
    """

    def __init__(self, polygon: Polygon, arr: Any) -> None:
        n = polygon.n
        self.answered = self.gave_up = self.leaves = 0
        self.polygon = polygon
        xs, ys, mv = arr.xs, arr.ys, arr.mv
        self.xs = xs.tolist()
        self.ys = ys.tolist()
        self.mv = mv.tolist()
        cxs, cys = (xs + np.roll(xs, -1)) * 0.5, (ys + np.roll(ys, -1)) * 0.5  # heuristics
        perm = np.arange(n)  # node i holds the edges perm[lo[i]:hi[i]]
        lo, hi = [0], [n]
        kids: list[tuple[int, int] | None] = [None]
        level = [0]
        self.chain_splits = self.axis_splits = 0
        while level:
            split = [i for i in level if hi[i] - lo[i] > LEAF]
            if not split:
                break
            E = np.concatenate([perm[lo[i]:hi[i]] for i in split])
            size = np.array([hi[i] - lo[i] for i in split])
            start = np.concatenate(([0], np.cumsum(size)[:-1]))
            owner = np.repeat(np.arange(len(split)), size)
            a, b = _frames(xs, ys, mv, E, start, n)[:2]
            by_chain = E[np.lexsort((E, owner))]
            key = a[owner] * cxs[E] + b[owner] * cys[E]
            by_axis = E[np.lexsort((key, owner))]
            half = size // 2
            kid_start = np.stack([start, start + half], axis=1).ravel()
            area = []
            for order in (by_chain, by_axis):
                fr = _frames(xs, ys, mv, order, kid_start, n)
                ar = (fr[3] - fr[2]) * (fr[5] - fr[4])
                area.append(ar[0::2] + ar[1::2])
            chain = area[0] <= area[1]
            self.chain_splits += int(chain.sum())
            self.axis_splits += int((~chain).sum())
            nxt = []
            for j, i in enumerate(split):
                st = int(start[j])
                perm[lo[i]:hi[i]] = (by_chain if chain[j] else by_axis)[st:st + int(size[j])]
                m = lo[i] + int(half[j])
                kids[i] = (len(lo), len(lo) + 1)
                nxt += [len(lo), len(lo) + 1]
                lo += [lo[i], m]
                hi += [m, hi[i]]
                kids += [None, None]
            level = nxt
        nn = len(lo)
        self.kids = kids
        self.leaf = [sorted(perm[lo[i]:hi[i]].tolist()) if kids[i] is None else None
                     for i in range(nn)]
        E = np.concatenate([perm[lo[i]:hi[i]] for i in range(nn)])
        size = np.array([hi[i] - lo[i] for i in range(nn)])
        start = np.concatenate(([0], np.cumsum(size)[:-1]))
        qx, qy, qm, ok, fa, fb = _certified_boxes(xs, ys, mv, E, start, n)
        #: nodes whose certified oriented box was kept (the others use their axis box)
        self.oriented = int(ok.sum())
        # the frame of each node ((1, 0) for an axis box) and the float extremes of
        # s = a x + b y and t = a y - b x over its corners (Lemma T3)
        cs = fa * qx + fb * qy
        ct = fa * qy - fb * qx
        self.fa: list[float] = fa.tolist()
        self.fb: list[float] = fb.tolist()
        self.s0: list[float] = cs.min(axis=0).tolist()
        self.s1: list[float] = cs.max(axis=0).tolist()
        self.t0: list[float] = ct.min(axis=0).tolist()
        self.t1: list[float] = ct.max(axis=0).tolist()
        self.cx: list[list[float]] = qx.tolist()
        self.cy: list[list[float]] = qy.tolist()
        self.bm = qm.tolist()

    def budget(self) -> int:
        return LEAF_BUDGET * _scan_leaves(self.polygon.n)

    def mean_leaves(self) -> int:
        return MEAN_LEAVES * _scan_leaves(self.polygon.n)

    def _bounder(self, ox: float, oy: float, dx: float, dy: float, D: float,
                 mo: float):  # type: ignore[no-untyped-def]
        """The node bound: with :data:`ENTRY_KEY` (the default) :meth:`_bounder_entry`, else
        :meth:`_bounder_corners` (Lemmas T2 and T3 only, the reference)."""
        if ENTRY_KEY:
            return self._bounder_entry(ox, oy, dx, dy, D, mo)
        return self._bounder_corners(ox, oy, dx, dy, D, mo)

    def _bounder_entry(self, ox: float, oy: float, dx: float, dy: float, D: float,
                       mo: float):  # type: ignore[no-untyped-def]
        """Lemma T4 (``docs/scale.md`` §1d) with the side test of Lemma T2: along each axis of
        the node's frame, a node that the ray leaves behind (its origin beyond the node's slab,
        moving away) is skipped even before a hit is known, and the ray's entry into the slab
        bounds the projection of every hit in the node from below; the heap key is the larger
        of the two entries (or 0), so the shot opens the nodes in about the order the ray
        enters them.  Once a hit is known, a key above it skips the node (Lemma T3's test for
        the axes not nearly parallel to the ray; for those, Lemma T3 itself)."""
        (ax, bx, cx, ex), (ay, by, cy, ey) = self.cx, self.cy
        bm, fa, fb = self.bm, self.fa, self.fb
        s0s, s1s, t0s, t1s = self.s0, self.s1, self.t0, self.t1
        F = _NODE_FACTOR * D
        G = _SAT_FACTOR
        dd = dx * dx + dy * dy
        wide = _WD_FACTOR * D
        down = _DOWN

        def bound(i: int, limit: float = math.inf) -> float | None:
            m = bm[i]
            M = m if m > mo else mo
            E = F * M
            x0, y0 = ax[i] - ox, ay[i] - oy
            x1, y1 = bx[i] - ox, by[i] - oy
            x2, y2 = cx[i] - ox, cy[i] - oy
            x3, y3 = ex[i] - ox, ey[i] - oy
            s0 = dx * y0 - dy * x0
            if s0 > E:
                if dx * y1 - dy * x1 > E and dx * y2 - dy * x2 > E and dx * y3 - dy * x3 > E:
                    return None
            elif s0 < -E:
                if dx * y1 - dy * x1 < -E and dx * y2 - dy * x2 < -E and (
                        dx * y3 - dy * x3 < -E):
                    return None
            # every hit lies on the open ray (projection > 0); the nodes behind the origin are
            # those that one of the two axes below leaves behind
            key = 0.0
            a, b = fa[i], fb[i]
            g = G * M
            # the two axes of the node's frame (Lemma T4): w = (a, b), with the extremes
            # s0s, s1s of its corners, then w = (-b, a) with t0s, t1s
            w = a * ox + b * oy
            wd = a * dx + b * dy
            if wd >= wide:  # <w, d> > 0: the ray moves up the slab
                if w - g > s1s[i]:
                    return None  # the origin is beyond the slab, moving away
                num = s0s[i] - (w + g)
                if num > 0.0:
                    k = num / (wd + wide) * dd * down
                    if k > key:
                        key = k
            elif wd <= -wide:  # <w, d> < 0: down the slab
                if w + g < s0s[i]:
                    return None
                num = (w - g) - s1s[i]
                if num > 0.0:
                    k = num / (wide - wd) * dd * down
                    if k > key:
                        key = k
            elif limit < math.inf:
                # nearly parallel to the axis: Lemma T3, the ray's piece up to the best hit
                r = limit / dd * _UP * ((wd if wd > 0 else -wd) + wide)
                if w + r + g < s0s[i] or w - r - g > s1s[i]:
                    return None
            w = a * oy - b * ox
            wd = a * dy - b * dx
            if wd >= wide:
                if w - g > t1s[i]:
                    return None
                num = t0s[i] - (w + g)
                if num > 0.0:
                    k = num / (wd + wide) * dd * down
                    if k > key:
                        key = k
            elif wd <= -wide:
                if w + g < t0s[i]:
                    return None
                num = (w - g) - t1s[i]
                if num > 0.0:
                    k = num / (wide - wd) * dd * down
                    if k > key:
                        key = k
            elif limit < math.inf:
                r = limit / dd * _UP * ((wd if wd > 0 else -wd) + wide)
                if w + r + g < t0s[i] or w - r - g > t1s[i]:
                    return None
            if key > limit:
                return None
            return key

        return bound

    def _bounder_corners(self, ox: float, oy: float, dx: float, dy: float, D: float,
                         mo: float):  # type: ignore[no-untyped-def]
        """The node bound of Lemma T2 (``docs/scale.md`` §1b): as Lemma T1's, at the four
        corners of the node's certified quadrilateral; Lemma T3 once a hit is known."""
        (ax, bx, cx, ex), (ay, by, cy, ey) = self.cx, self.cy
        bm, fa, fb = self.bm, self.fa, self.fb
        s0s, s1s, t0s, t1s = self.s0, self.s1, self.t0, self.t1
        F = _NODE_FACTOR * D  # E = fl(2^-45 fl(D M)) = fl(fl(2^-45 D) M): powers of two are exact
        G = _SAT_FACTOR  # the separating-axis margin is G * M (Lemma T3)
        dd = dx * dx + dy * dy
        wide = _WD_FACTOR * D

        def bound(i: int, limit: float = math.inf) -> float | None:
            m = bm[i]
            M = m if m > mo else mo
            E = F * M
            x0, y0 = ax[i] - ox, ay[i] - oy
            x1, y1 = bx[i] - ox, by[i] - oy
            x2, y2 = cx[i] - ox, cy[i] - oy
            x3, y3 = ex[i] - ox, ey[i] - oy
            s0 = dx * y0 - dy * x0
            if s0 > E:
                if dx * y1 - dy * x1 > E and dx * y2 - dy * x2 > E and dx * y3 - dy * x3 > E:
                    return None
            elif s0 < -E:
                if dx * y1 - dy * x1 < -E and dx * y2 - dy * x2 < -E and (
                        dx * y3 - dy * x3 < -E):
                    return None
            p0, p1 = dx * x0 + dy * y0, dx * x1 + dy * y1
            p2, p3 = dx * x2 + dy * y2, dx * x3 + dy * y3
            lo = p0 if p0 < p1 else p1
            hi = p1 if p0 < p1 else p0
            if p2 < p3:
                lo = p2 if p2 < lo else lo
                hi = p3 if p3 > hi else hi
            else:
                lo = p3 if p3 < lo else lo
                hi = p2 if p2 > hi else hi
            if hi < -E:
                return None
            if limit < math.inf:
                # Lemma T3: the ray's piece up to the best hit against the box's own axes
                a, b = fa[i], fb[i]
                reach = limit / dd * _UP
                g = G * M
                w = a * ox + b * oy
                r = reach * ((a * dx + b * dy if a * dx + b * dy > 0 else -(a * dx + b * dy))
                             + wide)
                if w + r + g < s0s[i] or w - r - g > s1s[i]:
                    return None
                w = a * oy - b * ox
                r = reach * ((a * dy - b * dx if a * dy - b * dx > 0 else -(a * dy - b * dx))
                             + wide)
                if w + r + g < t0s[i] or w - r - g > t1s[i]:
                    return None
            return lo - E

        return bound


def _scan_leaves(n: int) -> int:
    """How many times :data:`LEAF_BUDGET` (and :data:`MEAN_LEAVES`) a shot of the oriented
    tree may spend before the O(n) scan is the cheaper exact search: 1 up to
    :data:`SCAN_N` vertices, then growing like n (a scan's cost does; a leaf's does not)."""
    return max(1, n // SCAN_N)


def _frames(xs: np.ndarray, ys: np.ndarray, mv: np.ndarray, E: np.ndarray, start: np.ndarray,
            n: int) -> tuple[np.ndarray, ...]:
    """For groups of edges (group ``j`` is ``E[start[j]:start[j + 1]]``): the principal axis
    ``(a, b)`` of the group's endpoint doubles (a unit vector up to rounding; heuristic), the
    float extremes ``s0, s1, t0, t1`` of ``s = a x + b y`` and ``t = a y - b x`` over them,
    the exact axis box ``x0, x1, y0, y1``, their largest magnitude, and the endpoints
    (``px, py``, the group ``owner`` of each, the group starts ``vs``)."""
    k = len(start)
    size = np.diff(np.append(start, len(E)))
    vert = np.empty(2 * len(E), dtype=np.intp)
    vert[0::2] = E
    vert[1::2] = (E + 1) % n
    vs = 2 * start
    owner = np.repeat(np.arange(k), 2 * size)
    px, py = xs[vert], ys[vert]
    cnt = 2.0 * size
    mx = np.add.reduceat(px, vs) / cnt
    my = np.add.reduceat(py, vs) / cnt
    ux, uy = px - mx[owner], py - my[owner]
    sxx = np.add.reduceat(ux * ux, vs)
    syy = np.add.reduceat(uy * uy, vs)
    sxy = np.add.reduceat(ux * uy, vs)
    th = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
    a, b = np.cos(th), np.sin(th)
    s = a[owner] * px + b[owner] * py
    t = a[owner] * py - b[owner] * px
    return (a, b, np.minimum.reduceat(s, vs), np.maximum.reduceat(s, vs),
            np.minimum.reduceat(t, vs), np.maximum.reduceat(t, vs),
            np.minimum.reduceat(px, vs), np.maximum.reduceat(px, vs),
            np.minimum.reduceat(py, vs), np.maximum.reduceat(py, vs),
            np.maximum.reduceat(mv[vert], vs), px, py, owner, vs)


def _certified_boxes(xs: np.ndarray, ys: np.ndarray, mv: np.ndarray, E: np.ndarray,
                     start: np.ndarray, n: int
                     ) -> tuple[np.ndarray, ...]:
    """Each group's four corners (rows of ``qx``, ``qy``, counter-clockwise), the largest
    magnitude ``qm`` of its corners and endpoint doubles, whether its oriented box was
    certified (``ok``; else the corners are its axis box's), and its frame ``(a, b)`` (``(1, 0)``
    for an axis box).  The certificate (Lemma T2 of
    ``docs/scale.md``): the orientation filter (Lemma 1 of ``docs/filters.md``, which answers
    a sign only when it is the exact sign of the determinant of these doubles, else 0) finds
    each turn of the quadrilateral positive and every endpoint double strictly left of each
    of its four sides."""
    from .floats import in_range_array, orientation_filter

    (a, b, s0, s1, t0, t1, x0, x1, y0, y1, mvert, px, py, owner,
     vs) = _frames(xs, ys, mv, E, start, n)
    g = _GROW * mvert
    S = np.stack([s0 - g, s1 + g, s1 + g, s0 - g])
    T = np.stack([t0 - g, t0 - g, t1 + g, t1 + g])
    # (s, t) -> s (a, b) + t (-b, a): counter-clockwise (s0,t0) (s1,t0) (s1,t1) (s0,t1)
    qx = S * a - T * b
    qy = S * b + T * a
    with np.errstate(all="ignore"):
        # finite and within range (R), as every double the query bound uses
        ok = np.all(in_range_array(np.concatenate([qx, qy])), axis=0)
        for c in range(4):
            ok &= orientation_filter(qx[c], qy[c], qx[(c + 1) % 4], qy[(c + 1) % 4],
                                     qx[(c + 2) % 4], qy[(c + 2) % 4]) == 1
        inside = np.ones(len(px), dtype=bool)
        for c in range(4):
            e = (c + 1) % 4
            inside &= orientation_filter(qx[c][owner], qy[c][owner], qx[e][owner],
                                         qy[e][owner], px, py) == 1
    ok &= np.logical_and.reduceat(inside, vs)
    qx = np.where(ok, qx, np.stack([x0, x1, x1, x0]))
    qy = np.where(ok, qy, np.stack([y0, y0, y1, y1]))
    qm = np.maximum(mvert, np.maximum(np.abs(qx).max(axis=0), np.abs(qy).max(axis=0)))
    return qx, qy, qm, ok, np.where(ok, a, 1.0), np.where(ok, b, 0.0)

_GIVE_UP = "give up"

_TREES: weakref.WeakKeyDictionary[Polygon, RayTree | None] = weakref.WeakKeyDictionary()
_ORIENTED_TREES: weakref.WeakKeyDictionary[Polygon, RayTree | None] = weakref.WeakKeyDictionary()


def ray_tree(polygon: Polygon, /) -> RayTree | None:
    """The polygon's tree (built on first use, cached by identity): a :class:`OrientedTree` when
    :data:`ORIENTED_TREE` is set (the default), else the baseline :class:`RayTree`; ``None``
    outside range (R) of ``docs/filters.md``."""
    cache = _ORIENTED_TREES if ORIENTED_TREE else _TREES
    try:
        return cache[polygon]
    except KeyError:
        pass
    arr = polygon_arrays(polygon)
    tree = (OrientedTree if ORIENTED_TREE else RayTree)(polygon, arr) if arr is not None else None
    cache[polygon] = tree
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
    if adaptive and shots >= 32 and tree.leaves > tree.mean_leaves() * shots:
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
