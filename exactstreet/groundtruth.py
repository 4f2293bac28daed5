"""Ground truth at a point: the pocket behind each gap, the gap hiding ``t``, Klein's extremes.

The verifier's view; never shown to the robot.  Based on: DESIGN.md section 2.6; R. Klein,
"Walking an unknown street with bounded detour", CGTA 1, 1992, and C. Icking, R. Klein,
E. Langetepe, S. Schuierer, I. Semrau, "An optimal competitive strategy for walking in streets",
SIAM J. Comput. 33(2), 2004, section 2 (the extreme vertices ``v_l``, ``v_r`` and the lemma that
the target hides behind one of them).

**Pocket.**  The window of a gap ``g`` runs from ``g`` along the ray from the robot ``p`` through
``g`` to the first boundary point ``x`` beyond ``g`` that closes the hidden side of ``g`` (see
:func:`_cut`: vertices grazed from the other side and edges seen edge-on are passed).  It
cuts off the part of the polygon hidden behind ``g``: for an ``L`` gap the boundary chain
counter-clockwise from ``x`` to ``g``, for an ``R`` gap the chain counter-clockwise from ``g`` to
``x``.  A pocket is reported by its *hidden vertices*: the
vertices of that chain strictly off the window, a cyclic interval of vertex indices (``None`` for
a pocket shrunk to an edge, when ``p`` stands on the inflection ray of ``g``).  A collinear gap
of the same side cuts the nearer one's window and starts its own pocket there, so pockets of
distinct gaps are disjoint.

**Extremes** (our precise reading of Klein's ``v_l(p)``, ``v_r(p)``, cited above: "the most
advanced visible vertices of ``L`` and ``R`` behind which the chain disappears").  An ``L`` gap
lying on chain ``L`` is exactly a visible vertex of ``L`` whose pocket starts with the next edge of
``L`` towards ``t`` (the pocket chain of an ``L`` gap arrives at ``g`` by edge ``(g - 1, g)``, and
``g - 1`` follows ``g`` on ``L``); symmetrically for ``R``.  So ``v_l(p)`` is the ``L`` gap on ``L``
closest to ``t`` along ``L``, and ``v_r(p)`` the ``R`` gap on ``R`` closest to ``t`` along ``R``;
either may be absent.  Labels are not chain membership: an ``R`` gap on ``L`` hides a part of ``L``
behind ``s``'s side, and is never an extreme.

Theorem 1 of the paper in geometric form — *when ``t`` is invisible from ``p``, the gap hiding
``t`` is ``v_l(p)`` or ``v_r(p)``* — is checked on many points of many streets by the tests, not
assumed here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .gaps import Gap, GapLabel, GapReading, sense_gaps
from .polygon import Polygon
from .rational import Q
from .street import Street

__all__ = [
    "GroundTruth",
    "PocketedGap",
    "SeenPiece",
    "ground_truth",
    "is_seen",
    "pocket_of",
    "pocket_region",
    "swept_pieces",
    "unseen_point",
]


@dataclass(frozen=True)
class PocketedGap:
    """A gap with its pocket: ``cut`` is where the window meets the boundary beyond the gap;
    ``hidden`` is ``(first, last)``, the cyclic interval of the pocket's hidden vertices
    (counter-clockwise), or ``None`` when the pocket holds no vertex."""

    gap: Gap
    cut: Any
    hidden: tuple[int, int] | None

    def hides_vertex(self, k: int, n: int, /) -> bool:
        if self.hidden is None:
            return False
        first, last = self.hidden
        return (k - first) % n <= (last - first) % n


def _cut(polygon: Polygon, p: Any, gap: Gap) -> tuple[Any, int | None, int | None]:
    """Where the window of ``gap`` ends: (point, vertex, edge).

    Walking the ray from ``p`` past the gap vertex ``g``, the window ends at the first boundary
    point that closes the hidden side ``S`` of ``g`` (left for ``L``, right for ``R``): a crossed
    edge or a vertex where the ray leaves the polygon, or a grazed vertex with an edge strictly
    on ``S`` (a collinear gap of the same side: its own pocket starts there).  Vertices grazed
    from the other side, and edges seen edge-on along the ray, do not close ``S``.
    """
    V, n = polygon.vertices, polygon.n
    g = gap.vertex
    gv = V[g]
    d = (gv[0] - p[0], gv[1] - p[1])
    side = 1 if gap.label == GapLabel.L else -1
    for h in polygon.ray_hits(gv, d):
        if h.vertex is None:
            return h.point, None, h.edge
        w = h.vertex
        if not polygon.cone_contains(w, d):
            return h.point, w, None
        for nb in (V[w - 1], V[(w + 1) % n]):
            c = d[0] * (nb[1] - gv[1]) - d[1] * (nb[0] - gv[0])
            if (c > 0 and side > 0) or (c < 0 and side < 0):
                return h.point, w, None
    raise AssertionError("a window always meets the boundary")  # pragma: no cover


def pocket_of(polygon: Polygon, p: Any, gap: Gap) -> PocketedGap:
    """The pocket behind ``gap`` as seen from ``p`` (see the module docstring).  O(n log n)."""
    n = polygon.n
    g = gap.vertex
    point, hv, he = _cut(polygon, p, gap)
    V = polygon.vertices
    gv = V[g]

    def on_window(k: int) -> bool:
        # on the segment from g to the cut point (the window)
        a, b = gv, point
        w = V[k]
        if (b[0] - a[0]) * (w[1] - a[1]) - (b[1] - a[1]) * (w[0] - a[0]) != 0:
            return False
        return min(a[0], b[0]) <= w[0] <= max(a[0], b[0]) and (
            min(a[1], b[1]) <= w[1] <= max(a[1], b[1]))

    if gap.label == GapLabel.L:  # chain counter-clockwise from the cut to g
        first = (hv if hv is not None else he + 1) % n  # type: ignore[operator]
        last = g
    else:  # chain counter-clockwise from g to the cut
        first = g
        last = hv if hv is not None else he  # type: ignore[assignment]
    chain = [(first + i) % n for i in range((last - first) % n + 1)]
    hidden = [k for k in chain if not on_window(k)]
    if not hidden:
        return PocketedGap(gap, point, None)
    return PocketedGap(gap, point, (hidden[0], hidden[-1]))


@dataclass(frozen=True)
class GroundTruth:
    """Everything the verifier knows at ``point`` (see :func:`ground_truth`)."""

    point: Any
    reading: GapReading
    pockets: tuple[PocketedGap, ...]
    target_visible: bool
    #: Index into ``pockets`` of the gap whose pocket holds ``t`` (``None`` when ``t`` is seen).
    target_gap: int | None
    #: Index into ``pockets`` of ``v_l(p)`` / ``v_r(p)``, or ``None``.
    v_l: int | None
    v_r: int | None


def ground_truth(street: Street, p: Any, /) -> GroundTruth:
    """Pockets, the gap hiding ``t``, and Klein's extremes at ``p``.

    ``p`` may have rational or :class:`~exactstreet.algebraic.Real` coordinates (every step is
    generic).  Time: O(g n log n) for ``g`` gaps.  When ``t`` is invisible exactly one pocket
    holds it (the pockets of distinct gaps are disjoint); if none does, an ``AssertionError``
    reports the broken invariant rather than a guess.

    >>> from exactstreet.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> G = ground_truth(Street(P, 1, 4), (3, 1))  # an L-turn; t = (2, 4) is around the corner
    >>> G.target_visible, G.pockets[G.target_gap].gap.vertex, G.v_r, G.v_l
    (False, 3, 0, None)
    """
    polygon, n = street.polygon, street.n
    t = polygon.vertices[street.t]
    reading = sense_gaps(polygon, p, target=t)
    pockets = tuple(pocket_of(polygon, reading.point, g) for g in reading.gaps)
    seen = bool(reading.target_visible)
    target_gap = None
    if not seen:
        holders = [i for i, pk in enumerate(pockets) if pk.hides_vertex(street.t, n)]
        if len(holders) != 1:
            raise AssertionError(f"t is invisible but {len(holders)} pockets hold it")
        target_gap = holders[0]
    left_rank = {k: i for i, k in enumerate(street.left_chain())}
    right_rank = {k: i for i, k in enumerate(street.right_chain())}
    v_l = v_r = None
    if not seen:
        best_l = best_r = -1
        for i, pk in enumerate(pockets):
            g = pk.gap
            if g.label == GapLabel.L and g.vertex in left_rank and left_rank[g.vertex] > best_l:
                best_l, v_l = left_rank[g.vertex], i
            if g.label == GapLabel.R and g.vertex in right_rank and (
                    right_rank[g.vertex] > best_r):
                best_r, v_r = right_rank[g.vertex], i
    return GroundTruth(reading.point, reading, pockets, seen, target_gap, v_l, v_r)


# -- the region seen along a path (the geometric meaning of the primitive flag) ---------------


@dataclass(frozen=True)
class SeenPiece:
    """One piece of the region seen along a path: ``V(source)`` (``cone`` is ``None``), or
    ``V(r) ∩ C`` for a reflex vertex ``r = source`` and the closed cone ``C`` of the rays from
    ``r`` in the directions ``r - q``, ``q`` on a path segment ``ab`` (``cone = (r - a, r - b)``).
    ``segments`` are the piece's boundary segments inside the polygon (windows, cone rays)."""

    source: Any
    cone: tuple[Any, Any] | None
    segments: tuple[tuple[Any, Any], ...]


def _cross2(u: Any, v: Any) -> Any:
    return u[0] * v[1] - u[1] * v[0]


def _windows(polygon: Polygon, q: Any) -> list[tuple[Any, Any]]:
    from .visibility import windows_of

    # the windows only: no region cycle (whose zero tests at algebraic points are the costly
    # part of a visibility polygon)
    return [(w.point, w.exit) for w in windows_of(polygon, q)[2]]


def swept_pieces(polygon: Polygon, path: Sequence[Any], /,
                 cache: dict[Any, Any] | None = None) -> list[SeenPiece]:
    """The region seen along the polyline ``path`` (the robot sees from every point of it), as
    a union of pieces: the visibility region ``V(p)`` of every path point ``p``, and for every
    segment ``ab`` and every reflex vertex ``r`` that sees both ``a`` and ``b``, the part
    ``V(r) ∩ C_r`` of ``V(r)`` in the cone ``C_r`` of the rays beyond ``r`` away from ``ab``.

    Based on: closed visibility (DESIGN.md section 2.2) and this argument, written out in
    ``docs/events.md`` ("the swept visibility").  *Sound*: if ``r`` sees ``a`` and ``b`` it sees
    the whole segment (the triangle ``rab`` has its sides in the simply connected polygon, so
    it lies in it), and a point ``y = r + t (r - q)``, ``t >= 0``, seen from ``r`` is seen from
    ``q`` (the segment ``qy`` is ``qr`` followed by ``ry``).  *Complete*: let ``y`` be seen from a
    point of ``ab`` but from neither end; walking from such a point toward ``a``, the last point
    ``q*`` that sees ``y`` has its sight line ``q* y`` blocked just beyond by a reflex vertex ``r``
    on it, which is a gap of the points just before ``q*`` (with several vertices on ``q* y``,
    the nearest to ``q*`` of those blocking the sight lines just past it: one between ``q*``
    and ``r`` blocking ``q r`` would block ``q y`` too); the world stops at every change of
    the gaps, so along the open segment the gap vertices are constant and ``r`` sees all of
    ``ab``; ``y = r + t (r - q*)`` lies in ``V(r) ∩ C_r``.  (A path segment with a change of the
    gaps inside it is not covered by this argument: callers split paths at their event points.)

    ``path`` points may be rational or algebraic.  ``cache``: a dict the caller keeps per
    polygon for the vertex pieces (``V(r)`` depends on ``r`` only).  Time: O(k r n log n) for
    ``k`` path points and ``r`` reflex vertices.
    """
    from .visibility import is_visible

    cache = {} if cache is None else cache
    out: list[SeenPiece] = []
    for p in path:
        out.append(SeenPiece(p, None, tuple(_windows(polygon, p))))
    V = polygon.vertices
    for a, b in zip(path, path[1:], strict=False):
        if a == b:
            continue
        for r in polygon.reflex_vertices():
            rv = V[r]
            if rv == a or rv == b or not is_visible(polygon, rv, a) or not is_visible(
                    polygon, rv, b):
                continue
            if r not in cache:
                cache[r] = tuple(_windows(polygon, rv))
            d1 = (rv[0] - a[0], rv[1] - a[1])
            d2 = (rv[0] - b[0], rv[1] - b[1])
            segs = list(cache[r])
            for d in (d1, d2):  # the cone's sides, up to where they leave the polygon
                if polygon.cone_contains(r, d):
                    segs.append((rv, polygon.ray_exit(rv, d).point))
            out.append(SeenPiece(rv, (d1, d2), tuple(segs)))
    return out


def _in_cone(cone: tuple[Any, Any], v: Any) -> bool:
    from .algebraic import sign

    d1, d2 = cone
    c = sign(_cross2(d1, d2))
    if c == 0:  # r on the segment's line: the rays r + t d1 (and r - t d1 if r lies inside)
        return sign(_cross2(d1, v)) == 0
    return sign(_cross2(v, d2)) * c >= 0 and sign(_cross2(d1, v)) * c >= 0


def is_seen(polygon: Polygon, pieces: Sequence[SeenPiece], y: Any, /) -> bool:
    """Whether point ``y`` lies in the union of ``pieces`` (exact).  O(len(pieces) n)."""
    from .visibility import is_visible

    for pc in pieces:
        if pc.cone is not None:
            v = (y[0] - pc.source[0], y[1] - pc.source[1])
            if not _in_cone(pc.cone, v):
                continue
        if is_visible(polygon, pc.source, y):
            return True
    return False


def pocket_region(polygon: Polygon, pk: PocketedGap, /) -> list[Any]:
    """The pocket of ``pk`` as a counter-clockwise polygon: the boundary chain it cuts off and
    the window from the gap vertex to the cut point (``[]`` for a pocket with no vertex)."""
    if pk.hidden is None:
        return []
    V, n = polygon.vertices, polygon.n
    g = pk.gap.vertex
    if pk.gap.label == GapLabel.L:  # chain counter-clockwise from the cut to g
        first, last = pk.hidden[0], g
        pts = [pk.cut] + [V[(first + i) % n] for i in range((last - first) % n + 1)]
    else:  # chain counter-clockwise from g to the cut
        first, last = g, pk.hidden[1]
        pts = [V[(first + i) % n] for i in range((last - first) % n + 1)] + [pk.cut]
    out: list[Any] = []
    for q in pts:  # the cut may be the chain's end vertex (decided without a zero test)
        if not out or not _same(q, out[-1]):
            out.append(q)
    if len(out) > 1 and _same(out[0], out[-1]):
        out.pop()
    return out


def _rational_between(a: Any, b: Any) -> Any:
    """A small rational strictly between ``a < b``."""
    from .algebraic import enclosure, is_real

    if not is_real(a) and not is_real(b):
        return (a + b) / 2
    prec = 16
    while True:
        _, a_hi = enclosure(a, prec)
        b_lo, _ = enclosure(b, prec)
        if a_hi < b_lo:
            return (Q(a_hi) + Q(b_lo)) / 2
        prec *= 2


def _rational_point(q: Any) -> bool:
    from .algebraic import is_real

    return not is_real(q[0]) and not is_real(q[1])


def _same(a: Any, b: Any) -> bool:
    """Equal points decided without an exact zero test: rational ones by value, algebraic
    ones by identity (an equal algebraic point built twice only costs a redundant x)."""
    if a is b:
        return True
    return _rational_point(a) and _rational_point(b) and a == b


def _compare(a: Any, b: Any) -> int | None:
    """The sign of ``a - b``: equal rationals and identical objects at once, disjoint
    enclosures next, then the exact routes that are quick (a linear form of square roots, a
    separation bound within budget); ``None`` when those cannot decide (an equality of two
    algebraic expressions the budget cannot certify)."""
    from .algebraic import decide_sign, enclosure, is_real
    from .errors import UndecidedError

    if a is b:
        return 0
    if not is_real(a) and not is_real(b):
        return (a > b) - (a < b)
    a_lo, a_hi = enclosure(a, 64)
    b_lo, b_hi = enclosure(b, 64)
    if a_hi < b_lo:
        return -1
    if b_hi < a_lo:
        return 1
    try:
        return decide_sign(a - b, routes=("linear", "bound")).sign
    except (UndecidedError, ValueError):  # ValueError: the undecided message's own printing
        return None


def _key(x: Any) -> Any:
    from .algebraic import enclosure, is_real

    if not is_real(x):
        return x
    lo, hi = enclosure(x, 128)
    return (Q(lo) + Q(hi)) / 2


def _sorted_groups(values: list[Any]) -> tuple[list[Any], bool]:
    """``values`` sorted, equal ones merged; and whether two neighbours could not be told
    apart (then they are merged too, and the caller's answer is undecided unless found)."""
    vals = sorted(values, key=_key)
    out: list[Any] = []
    ambiguous = False
    for v in vals:
        if out:
            c = _compare(out[-1], v)
            if c is None or c > 0:
                ambiguous = True
                continue
            if c == 0:
                continue
        out.append(v)
    return out, ambiguous


def unseen_point(polygon: Polygon, region: Sequence[Any], pieces: Sequence[SeenPiece], /
                 ) -> Any | None:
    """A rational point strictly inside the polygon ``region`` that no piece contains, or
    ``None`` when the pieces cover it (exact).

    The region's edges and the pieces' boundary segments cut the plane into faces on each of
    which membership in the region and in every piece is constant (each piece is closed and
    bounded by its segments and by the polygon's edges; points of the region are inside the
    polygon).  An uncovered part of the region is relatively open, so it has interior points in
    some face; a vertical decomposition visits one sample point per face piece: a rational
    ``x`` strictly inside each slab between consecutive critical ``x`` (segment ends and
    crossings), a rational ``y`` strictly between consecutive segments met there.  Time:
    O(m^2) crossings for ``m`` segments meeting the region's bounding box, and O(m) samples per
    slab, each tested against the pieces.  Raises
    :class:`~exactstreet.errors.UndecidedError` when two algebraic coordinates cannot be told
    apart (an exact zero test beyond the budget): reported, never guessed.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> x = (Q(3), Q(1))  # in the lower arm; the gap at (2, 2) hides part of the upper arm
    >>> region = pocket_region(P, pocket_of(P, x, sense_gaps(P, x).gaps[0]))
    >>> unseen_point(P, region, swept_pieces(P, [x]))
    (mpq(1,1), mpq(7,2))
    >>> unseen_point(P, region, swept_pieces(P, [(Q(3), Q(1)), (Q(1), Q(3))])) is None
    True
    """
    k = len(region)
    if k < 3:
        return None
    edges = [(region[i], region[(i + 1) % k]) for i in range(k)]
    xs_r = [q[0] for q in region]
    ys_r = [q[1] for q in region]
    lo_x, hi_x = min(xs_r), max(xs_r)
    lo_y, hi_y = min(ys_r), max(ys_r)

    def meets_box(s: tuple[Any, Any]) -> bool:
        (ax, ay), (bx, by) = s
        return not (max(ax, bx) <= lo_x or min(ax, bx) >= hi_x or max(ay, by) <= lo_y
                    or min(ay, by) >= hi_y)

    segs = [(s, True) for s in edges]
    seen_segs: set[tuple[Any, Any]] = set()
    for pc in pieces:
        for s in pc.segments:
            if _same(s[0], s[1]) or not meets_box(s):
                continue
            key = (s[0], s[1]) if _rational_point(s[0]) and _rational_point(s[1]) else (
                id(s[0]), id(s[1]))
            if key in seen_segs:
                continue  # the same window of a vertex piece, met again
            seen_segs.add(key)
            segs.append((s, False))
    ambiguous = False
    xs = list(xs_r)
    for (a, b), _ in segs:
        xs += [a[0], b[0]]
    for i in range(len(segs)):
        (a, b), _ = segs[i]
        e = (b[0] - a[0], b[1] - a[1])
        for j in range(i + 1, len(segs)):
            (c, d), _ = segs[j]
            if _same(a, c) or _same(a, d) or _same(b, c) or _same(b, d):
                continue  # they meet at a shared end, already a critical x
            f = (d[0] - c[0], d[1] - c[1])
            den = _cross2(e, f)
            sd = _compare(den, 0)
            if sd is None:
                ambiguous = True  # parallel or not: a crossing may hide inside a slab
                continue
            if sd == 0:
                continue
            ca = (c[0] - a[0], c[1] - a[1])
            s_num, t_num = _cross2(ca, f), _cross2(ca, e)
            if sd < 0:
                den, s_num, t_num = -den, -s_num, -t_num
            # an undecided end test keeps the crossing: an extra critical x costs one slab
            if any(_compare(u, v) == 1 for u, v in ((0, s_num), (s_num, den), (0, t_num),
                                                   (t_num, den))):
                continue
            xs.append(a[0] + e[0] * s_num / den)
    xs, tie = _sorted_groups(xs)
    ambiguous = ambiguous or tie
    for x1, x2 in zip(xs, xs[1:], strict=False):
        xm = _rational_between(x1, x2)
        ys: list[tuple[Any, bool]] = []
        for (a, b), is_edge in segs:
            if _compare(a[0], xm) == _compare(b[0], xm):
                continue  # not spanning xm (a vertical segment never does: xm is no critical x)
            ys.append((a[1] + (b[1] - a[1]) * (xm - a[0]) / (b[0] - a[0]), is_edge))
        ys.sort(key=lambda u: _key(u[0]))
        inside = False
        for (y1, e1), (y2, _) in zip(ys, ys[1:], strict=False):
            if e1:
                inside = not inside
            if not inside:
                continue
            c = _compare(y1, y2)
            if c is None or c > 0:
                ambiguous = True
            if c != -1:
                continue
            pt = (xm, _rational_between(y1, y2))
            if not is_seen(polygon, pieces, pt):
                return pt
    if ambiguous:
        from .errors import UndecidedError

        raise UndecidedError("coverage of a pocket: two algebraic coordinates of the seen "
                             "region's boundary could not be told apart within the budget")
    return None
