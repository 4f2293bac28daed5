"""Critical lines of a polygon: inflection rays and bitangent complements.

Based on: docs/design.md section 2.4; B. Tovar, R. Murrieta-Cid, S. M. LaValle, "Distance-optimal
navigation in an unknown environment without sensing distances", IEEE T-RO 23(3), 2007
(appearance/disappearance of gaps at inflection rays, merge/split at bitangent complements).

* An **inflection ray** extends an edge of a reflex vertex ``r`` beyond ``r``.  A robot crossing
  it sees the gap at ``r`` appear or disappear: on the ray, that edge is collinear with the line
  of sight to ``r``.
* A **bitangent** joins two mutually visible reflex vertices ``u``, ``w`` whose line is tangent to
  the boundary at both (no edge of ``u`` or ``w`` strictly crosses the line).  Its
  **complements** are the rays beyond ``u`` (away from ``w``) and beyond ``w``; a robot crossing a
  complement sees the gaps at ``u`` and ``w`` merge or split.  *Same-side*: the edges at ``u``
  and ``w`` lie on the same side of the line (the gaps have one label); *separating*: opposite
  sides (an ``L`` and an ``R`` gap).

Each ray is reported with two endpoints: ``end``, the first boundary point after its origin (the
the design's "first boundary hit"; a grazing touch counts), and ``exit``, where it leaves the closed
polygon.  They differ only when the ray grazes a vertex; past such a touch the origin is still
visible along the ray, which the event layer needs to know.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .filters import (
    lines_maybe_meeting,
    ray_first_exit_fast,
    ray_first_hit_fast,
    subset_arrays,
    vertex_pair_arrays,
)
from .kernel import Point, cross, exact_div
from .polygon import Hit, Polygon
from .rayshoot import ray_first_hit_tree
from .simplicity import format_point

__all__ = ["CRITICAL_TREE_THRESHOLD", "CriticalLine", "LazyCriticalLines", "bitangent_lines",
           "critical_lines", "inflection_rays"]

#: From this many vertices on, the critical rays are shot through the polygon's ray tree
#: (:mod:`exactstreet.geometry.rayshoot`, O(log n) typical per shot) instead of the O(n)
#: vectorised scan (a cost choice only: both give the same exact hits).
CRITICAL_TREE_THRESHOLD = 64
#: Whether the tree shots may switch to the scan when the polygon's shots prove crowded
#: (:data:`exactstreet.geometry.rayshoot.MEAN_LEAVES`; a cost choice, never an answer).
ADAPTIVE = True


@dataclass(frozen=True)
class CriticalLine:
    """One critical ray ``origin + lam * direction``, ``lam`` in ``(0, end.param]``."""

    kind: Literal["inflection", "bitangent"]
    #: Inflection: ``(r, q)`` — the ray extends edge ``q r`` beyond ``r``.  Bitangent: ``(u, w)``
    #: — the ray is the complement beyond ``u`` of the bitangent ``u w``.
    vertices: tuple[int, int]
    origin: Point
    direction: Point
    end: Hit
    exit: Hit
    #: ``"same-side"`` or ``"separating"`` for bitangent complements, else ``None``.
    bitangent: Literal["same-side", "separating"] | None = None
    #: Whether an edge of an involved vertex lies along the line (a degenerate tangency).
    degenerate: bool = False


def _ray(polygon: Polygon, o: Point, d: Point) -> tuple[Hit, Hit]:
    # the filtered ray shots (proven float bounds, exact where uncertain; same exact Hit as
    # Polygon.ray_hits(o, d)[0] and Polygon.ray_exit, checked in tests/test_critical.py):
    # O(n) numpy work instead of sorting every hit, the cost of critical lines in practice
    return ray_first_hit_fast(polygon, o, d), ray_first_exit_fast(polygon, o, d)


class _TreeShots:
    """The critical rays' shots through the polygon's ray tree, memoised along lines.

    A ray from vertex ``a`` in direction ``d`` only depends on ``a`` and the direction up to a
    positive factor, so hits are cached by ``(a, d / max(|d_x|, |d_y|))`` (exact rationals)
    and their parameters recomputed exactly for the caller's ``d``.  ``next`` is one tree shot
    (the first hit of ``ray_hits``); the exit of a ray that grazes vertex ``v`` (``v``'s closed
    cone contains the direction) is the exit of the ray from ``v``, so each (vertex, direction)
    is shot once however many bitangents share its line (a zig-zag's reflex vertices lie on one
    line per wall: Θ(r) grazes per ray, Θ(r^2) rays).
    """

    def __init__(self, polygon: Polygon) -> None:
        self.polygon = polygon
        self._next: dict[tuple[int, Point], Hit] = {}
        self._exit: dict[tuple[int, Point], Hit] = {}

    @staticmethod
    def key(a: int, d: Point) -> tuple[int, Point]:
        m = max(abs(d[0]), abs(d[1]))
        return a, (exact_div(d[0], m), exact_div(d[1], m))

    def next(self, k: tuple[int, Point]) -> Hit:
        h = self._next.get(k)
        if h is None:
            h = self._next[k] = ray_first_hit_tree(self.polygon, self.polygon.vertices[k[0]],
                                                   k[1], adaptive=ADAPTIVE)
        return h

    def exit(self, k: tuple[int, Point]) -> Hit:
        """The exit of the ray of key ``k`` (precondition: it starts into the polygon)."""
        P = self.polygon
        nd = k[1]
        chain = [k]
        h = self._exit.get(k)
        while h is None:
            h = self.next(chain[-1])
            if h.edge is not None or not P.cone_contains(h.vertex, nd):  # type: ignore[arg-type]
                break
            kk = (h.vertex, nd)
            h = self._exit.get(kk)  # type: ignore[arg-type]
            chain.append(kk)  # type: ignore[arg-type]
        for kk in chain:
            self._exit[kk] = h
        return h

    def rescale(self, a: int, d: Point, h: Hit) -> Hit:
        o = self.polygon.vertices[a]
        x, y = h.point
        return Hit(exact_div((x - o[0]) * d[0] + (y - o[1]) * d[1], d[0] * d[0] + d[1] * d[1]),
                   h.point, vertex=h.vertex, edge=h.edge)

    def ray(self, polygon: Polygon, a: int, d: Point) -> tuple[Hit, Hit]:
        """:func:`_ray` from vertex ``a``: the same exact hits and ``ValueError``."""
        if not polygon.cone_contains(a, d):
            raise ValueError(f"the ray from {format_point(polygon.vertices[a])} starts out of "
                             "the polygon")
        k = self.key(a, d)
        return self.rescale(a, d, self.next(k)), self.rescale(a, d, self.exit(k))

    def sees(self, polygon: Polygon, u: int, w: int) -> bool:
        """:func:`_sees`: the exit of the ray from ``u`` toward ``w`` is at or beyond ``w``."""
        V = polygon.vertices
        d = (V[w][0] - V[u][0], V[w][1] - V[u][1])
        if not polygon.cone_contains(u, d):
            return False
        k = self.key(u, d)
        h = self._exit.get(k)
        if h is not None:
            x, y = h.point
            o = V[u]
            return (x - o[0]) * d[0] + (y - o[1]) * d[1] >= d[0] * d[0] + d[1] * d[1]
        # walk from u to w with w as the known bound of each shot (a segment query: the tree
        # prunes everything beyond w); the shots are the rays' first hits, cached as such
        while True:
            h = self._next.get(k)
            if h is None:
                h = self._next[k] = ray_first_hit_tree(polygon, V[k[0]], k[1], adaptive=ADAPTIVE,
                                                       on_ray=w)
            if h.vertex == w:
                return True
            if h.edge is not None or not polygon.cone_contains(h.vertex, k[1]):  # type: ignore[arg-type]
                return False
            k = (h.vertex, k[1])  # type: ignore[assignment]


def _ray_scan(polygon: Polygon, a: int, d: Point) -> tuple[Hit, Hit]:
    return _ray(polygon, polygon.vertices[a], d)


def _shots(polygon: Polygon, tree: bool | None
           ) -> tuple[Callable[[Polygon, int, Point], tuple[Hit, Hit]],
                      Callable[[Polygon, int, int], bool]]:
    if tree is None:
        tree = polygon.n >= CRITICAL_TREE_THRESHOLD
    if tree:
        shots = _TreeShots(polygon)
        return shots.ray, shots.sees
    return _ray_scan, _sees


def inflection_rays(polygon: Polygon, *, tree: bool | None = None) -> list[CriticalLine]:
    """The two inflection rays of every reflex vertex, in vertex order.

    Time: two shots per reflex vertex (see :func:`bitangent_lines` for the two paths).
    Degenerate cases: a ray through another vertex is reported up to that vertex as ``end``
    and on to ``exit``.

    >>> P = Polygon.from_points([(0, 0), (3, 0), (3, -2), (5, -2), (5, 0), (10, 0), (10, 3),
    ...                          (0, 3)])
    >>> [(c.vertices, c.end.point) for c in inflection_rays(P)][:2]
    [((1, 2), (mpq(3,1), mpq(3,1))), ((1, 0), (mpq(5,1), mpq(0,1)))]
    """
    ray, _ = _shots(polygon, tree)
    n = polygon.n
    return [_inflection_line(polygon, ray, r, q) for r in polygon.reflex_vertices()
            for q in ((r + 1) % n, (r - 1) % n)]


def _inflection_line(polygon: Polygon, ray: Callable[[Polygon, int, Point], tuple[Hit, Hit]],
                     r: int, q: int) -> CriticalLine:
    V = polygon.vertices
    d = (V[r][0] - V[q][0], V[r][1] - V[q][1])
    end, exit_ = ray(polygon, r, d)
    return CriticalLine("inflection", (r, q), V[r], d, end, exit_)


def _tangent_side(polygon: Polygon, u: int, w: int) -> tuple[int, bool] | None:
    """Side (+1 left, -1 right of the directed line ``u -> w``) of the edges at ``u``, and whether
    one of them is collinear; ``None`` when they strictly straddle the line."""
    V, n = polygon.vertices, polygon.n
    a = cross(V[u], V[w], V[u - 1])
    b = cross(V[u], V[w], V[(u + 1) % n])
    sa = (a > 0) - (a < 0)
    sb = (b > 0) - (b < 0)
    if sa * sb < 0:
        return None
    return (sa or sb), (sa == 0 or sb == 0)


def _joined_by_straight_chain(polygon: Polygon, u: int, w: int) -> bool:
    """Whether one boundary chain from ``u`` to ``w`` is a single edge, possibly split by
    straight-angle vertices (then the pair's complements are inflection rays already)."""
    n = polygon.n
    for step in (1, -1):
        k = (u + step) % n
        while k != w and polygon.is_flat(k):
            k = (k + step) % n
        if k == w:
            return True
    return False


def _sees(polygon: Polygon, u: int, w: int) -> bool:
    """Whether vertex ``u`` sees vertex ``w`` (the closed segment lies in the closed polygon):
    the ray from ``u`` toward ``w`` starts into the polygon and leaves it at ``w`` or beyond.
    Same answer as ``polygon.contains_segment``, by one filtered ray shot (O(n) numpy work)."""
    V = polygon.vertices
    d = (V[w][0] - V[u][0], V[w][1] - V[u][1])
    if not polygon.cone_contains(u, d):
        return False
    return ray_first_exit_fast(polygon, V[u], d).param >= 1


def bitangent_lines(polygon: Polygon, *, tree: bool | None = None) -> list[CriticalLine]:
    """Both complements of every bitangent, pairs ``u < w`` in lexicographic order.

    Time: O(r^2) tangency tests plus, per tangent pair, a visibility shot and the shots of
    both complements.  From :data:`CRITICAL_TREE_THRESHOLD` vertices on (or ``tree=True``)
    the shots go through the polygon's ray tree (O(log n) node visits typical, O(n) when
    the ray passes near many boxes, then the scan), memoised per vertex and direction up to
    scale, so rays sharing a line (collinear reflex vertices) are shot once per vertex; the
    visibility shot is bounded by ``w``.  Below it (or ``tree=False``, the reference path)
    each shot is an O(n) filtered numpy scan.  Both paths decide everything exactly (the
    floats are proven filters) and give the same lines, in the same order
    (``tests/test_critical.py::test_alternatives_critical_lines_tree_vs_scan_*``).  The output
    itself can be Θ(r^2) (a zigzag's reflex vertices see each other in pairs), so no
    enumeration can be much better in the worst case.
    """
    ray, sees = _shots(polygon, tree)
    out: list[CriticalLine] = []
    reflex = polygon.reflex_vertices()
    for i, u in enumerate(reflex):
        for w in reflex[i + 1:]:
            out += _pair_lines(polygon, ray, sees, u, w)
    return out


def _pair_lines(polygon: Polygon, ray: Callable[[Polygon, int, Point], tuple[Hit, Hit]],
                sees: Callable[[Polygon, int, int], bool], u: int, w: int
                ) -> list[CriticalLine]:
    """Both complements of the bitangent ``u w`` (``u`` before ``w`` in the reflex order), or
    none when the pair is not a bitangent."""
    V = polygon.vertices
    if _joined_by_straight_chain(polygon, u, w):
        # joined by an edge, possibly split by straight-angle vertices (u, flat, w on
        # x = 3 in tests/test_critical.py::FLAT_STEP): a degenerate same-side bitangent
        # by the letter of the definition, but its complements are that edge's
        # inflection rays, listed once as those; a flat vertex changes neither the
        # region nor the sensor, so it must not change the lines (docs/semantics.md §4)
        return []
    tu = _tangent_side(polygon, u, w)
    if tu is None:
        return []
    tw = _tangent_side(polygon, w, u)
    if tw is None:
        return []
    if not sees(polygon, u, w):
        return []
    # the side at w was measured on the line w -> u: flip it to the line u -> w
    kind: Literal["same-side", "separating"] = (
        "same-side" if tu[0] == -tw[0] else "separating")
    degenerate = tu[1] or tw[1]
    out = []
    for a, b in ((u, w), (w, u)):
        d = (V[a][0] - V[b][0], V[a][1] - V[b][1])
        end, exit_ = ray(polygon, a, d)
        out.append(CriticalLine("bitangent", (a, b), V[a], d, end, exit_, kind, degenerate))
    return out


def critical_lines(polygon: Polygon, *, tree: bool | None = None) -> list[CriticalLine]:
    """Every inflection ray, then every bitangent complement (``tree``: shoot through the ray
    tree, or scan; ``None`` chooses by size, the same lines either way)."""
    return inflection_rays(polygon, tree=tree) + bitangent_lines(polygon, tree=tree)


class LazyCriticalLines:
    """The lines of :func:`critical_lines`, each computed only when a query segment may meet
    its supporting line (the walk's lazy events: a move needs the lines it can cross, not
    every line of the street).

    **Slots.**  Every line :func:`critical_lines` can return has a *slot*, an integer, in the
    order of that list: the inflection ray ``(r, q)`` of the ``i``-th reflex vertex (``q`` its
    next, then its previous vertex) is slot ``2 i + j``; the complements ``(u, w)`` and ``(w,
    u)`` of the ``p``-th pair ``u < w`` of reflex vertices (lexicographic, as
    :func:`bitangent_lines` enumerates them) are slots ``2 r + 2 p`` and ``2 r + 2 p + 1``
    (``r`` reflex vertices).  A slot holds a line or nothing (a pair that is not a bitangent),
    so ``[line for slot, line in sorted(L.lines.items())]`` after every slot is evaluated is
    ``critical_lines(polygon)`` — the same lines, each computed by the same code
    (:func:`_inflection_line`, :func:`_pair_lines`) and the same shots.

    **Which slots a query evaluates.**  A line of a slot lies on the line through its two
    vertices (an inflection ray on the line of its edge, a complement on the bitangent's
    line).  :meth:`meeting` evaluates every pending slot whose supporting line is not proven
    (certified float orientations, :func:`~exactstreet.geometry.filters.lines_maybe_meeting`)
    to leave the closed query segment on one side; so after ``meeting(a, b)`` every line of
    :func:`critical_lines` that meets the closed segment ``ab`` has been computed.  Both
    complements of a pair are evaluated together (one visibility test).

    Time: O(#pending slots) numpy work per query, plus the slots it evaluates (the shots of
    :func:`critical_lines`); the slot arrays shrink as slots are evaluated.  Once more than
    :attr:`DENSE_SHARE` of the rows are evaluated (a street whose motions cross nearly every
    line, a comb), the rest is evaluated at once: a cost choice, since computing a line that
    meets no query changes nothing (the world only uses the lines a motion meets).
    """

    #: The share of rows evaluated after which :meth:`meeting` evaluates all the others.
    DENSE_SHARE = 0.5

    def __init__(self, polygon: Polygon, *, tree: bool | None = None) -> None:
        self.polygon = polygon
        self._ray, self._sees = _shots(polygon, tree)
        n = polygon.n
        reflex = polygon.reflex_vertices()
        self.reflex = reflex
        r = len(reflex)
        self.inflection_slots = 2 * r
        pi, pk = np.triu_indices(r, 1)  # row-major: the pairs i < k in lexicographic order
        self._pi, self._pk = pi, pk
        self.slots = 2 * r + 2 * len(pi)
        #: slot -> line, for the slots evaluated so far that hold one
        self.lines: dict[int, CriticalLine] = {}
        ra = np.asarray(reflex, dtype=np.int64)
        qa = np.empty(2 * r, dtype=np.int64)
        qa[0::2] = (ra + 1) % n
        qa[1::2] = (ra - 1) % n
        # one row per inflection slot, then one per pair: its line's two vertices
        row_a = np.concatenate([np.repeat(ra, 2), ra[pi]])
        row_b = np.concatenate([qa, ra[pk]])
        self._row = np.arange(len(row_a), dtype=np.int64)  # the pending rows
        self._rows_total = len(row_a)
        self._arrs = vertex_pair_arrays(polygon, row_a, row_b) if len(row_a) else None
        self.evaluated = 0  # rows evaluated (a measure, for benchmarks)

    @property
    def pending(self) -> int:
        return len(self._row)

    def _evaluate(self, row: int) -> list[tuple[int, CriticalLine]]:
        P, n, r2 = self.polygon, self.polygon.n, self.inflection_slots
        self.evaluated += 1
        if row < r2:
            rv = self.reflex[row // 2]
            q = (rv + 1) % n if row % 2 == 0 else (rv - 1) % n
            return [(row, _inflection_line(P, self._ray, rv, q))]
        p = row - r2
        u, w = self.reflex[int(self._pi[p])], self.reflex[int(self._pk[p])]
        found = _pair_lines(P, self._ray, self._sees, u, w)
        return [(r2 + 2 * p + j, c) for j, c in enumerate(found)]

    def meeting(self, a: Point, b: Point) -> list[tuple[int, CriticalLine]]:
        """Evaluate every pending slot whose supporting line may meet the closed segment
        ``ab`` (``a == b``: a point; exact coordinates, rational or Real); the new
        ``(slot, line)`` pairs, by slot.  Afterwards every line of :func:`critical_lines`
        meeting ``ab`` is in :attr:`lines`."""
        if not len(self._row):
            return []
        if self._arrs is None:
            hit = np.arange(len(self._row))
        else:
            hit = lines_maybe_meeting(self._arrs, a, b)
        if not len(hit):
            return []
        rows = self._row[hit].tolist()
        keep = np.ones(len(self._row), dtype=bool)
        keep[hit] = False
        self._row = self._row[keep]
        if self._arrs is not None:
            self._arrs = subset_arrays(self._arrs, keep)
        if self.evaluated + len(rows) > self.DENSE_SHARE * self._rows_total:
            rows += self._row.tolist()  # dense: every row now (still in slot order below)
            rows.sort()
            self._row = self._row[:0]
            if self._arrs is not None:
                self._arrs = subset_arrays(self._arrs, np.zeros(len(keep) - len(hit),
                                                                dtype=bool))
        new: list[tuple[int, CriticalLine]] = []
        for row in rows:
            new += self._evaluate(row)
        for slot, c in new:
            self.lines[slot] = c
        return new

    def all(self) -> list[CriticalLine]:
        """Evaluate every pending slot: :func:`critical_lines` (the same list)."""
        rows = self._row.tolist()
        self._row = self._row[:0]
        if self._arrs is not None:
            self._arrs = subset_arrays(self._arrs, np.zeros(len(rows), dtype=bool))
        for row in rows:
            for slot, c in self._evaluate(row):
                self.lines[slot] = c
        return [c for _, c in sorted(self.lines.items())]
