"""Ground truth at a point: the pocket behind each gap, the gap hiding ``t``, Klein's extremes.

The verifier's view; never shown to the robot.  Based on: docs/design.md section 2.6; R. Klein,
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
from typing import Any, NamedTuple

from ..geometry.polygon import Polygon
from ..geometry.rayshoot import ray_hits_iter
from ..geometry.visibility import exact_point
from ..numbers.rational import Q
from ..streets.street import Street
from .gaps import Gap, GapLabel, GapReading, read_gaps

__all__ = [
    "GroundTruth",
    "PocketedGap",
    "SeenPiece",
    "StopFacts",
    "ground_truth",
    "ground_truth_at",
    "is_seen",
    "pocket_of",
    "pocket_region",
    "stop_facts_at",
    "swept_pieces",
    "unseen_point",
    "unseen_point_cached",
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
    for h in ray_hits_iter(polygon, gv, d):  # in order, usually stopped at the first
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


def pocket_of(polygon: Polygon, p: Any, gap: Gap,
              cut: tuple[Any, int | None, int | None] | None = None) -> PocketedGap:
    """The pocket behind ``gap`` as seen from ``p`` (see the module docstring).  O(n log n).
    ``cut``: the window's end ``(point, vertex, edge)`` as :func:`_cut` gives it, when the
    caller already knows it (``exactstreet see`` reads it off the visibility sweep)."""
    n = polygon.n
    g = gap.vertex
    point, hv, he = _cut(polygon, p, gap) if cut is None else cut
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

    ``p`` may have rational or :class:`~exactstreet.numbers.algebraic.Real` coordinates (every step
    is generic).  Time: O(g n log n) for ``g`` gaps.  When ``t`` is invisible exactly one pocket
    holds it (the pockets of distinct gaps are disjoint); if none does, an ``AssertionError``
    reports the broken invariant rather than a guess.

    >>> from exactstreet.geometry.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> G = ground_truth(Street(P, 1, 4), (3, 1))  # an L-turn; t = (2, 4) is around the corner
    >>> G.target_visible, G.pockets[G.target_gap].gap.vertex, G.v_r, G.v_l
    (False, 3, 0, None)
    """
    # the boundary: ``p`` is parsed here, once; the walk loop calls ground_truth_at
    return ground_truth_at(street, exact_point(p, "q"))


def ground_truth_at(street: Street, q: Any, /, reading: GapReading | None = None) -> GroundTruth:
    """:func:`ground_truth` at a point the program computed (the robot's position or a stop:
    rational or ``Real`` coordinates): no input parsing.  What ``World.truth`` asks at every
    stop of the walk loop.  ``reading``: the gap reading ``read_gaps(street.polygon, q,
    target=t)`` when the caller has it already (the world read that very point), so it is not
    swept twice.

    >>> from exactstreet.geometry.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> ground_truth_at(Street(P, 1, 4), P.vertices[1]).target_visible
    False
    """
    polygon, n = street.polygon, street.n
    t = polygon.vertices[street.t]
    if reading is None:
        reading = read_gaps(polygon, q, target=t)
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


class StopFacts(NamedTuple):
    """What the walk records of the ground truth at a point (:func:`stop_facts_at`): the
    reading, whether ``t`` is seen, and indices into ``reading.gaps`` of the gap hiding ``t``
    and of Klein's ``v_l``, ``v_r`` (``None`` when absent)."""

    reading: GapReading
    target_visible: bool
    target_gap: int | None
    v_l: int | None
    v_r: int | None


def stop_facts_at(street: Street, q: Any, /, reading: GapReading | None = None, *,
                  all_pockets: bool = False) -> StopFacts:
    """The parts of :func:`ground_truth_at` a walk records at every stop, computing only the
    pockets it needs: ``v_l`` and ``v_r`` come from the labels and the chains alone (no
    pocket), and the gap hiding ``t`` is found by testing the pockets of ``v_l`` and ``v_r``
    first (Theorem 1 says one of them holds ``t``), then the others in order, until one holds
    ``t``.  The pockets of distinct gaps are disjoint (module docstring), so the first holder
    is the holder: the same answer as :func:`ground_truth_at`, usually for one or two pockets
    instead of one per gap.  Theorem 1 is not assumed: when neither extreme holds ``t`` the
    search goes on and finds the gap that does.

    ``all_pockets=True`` computes every pocket and checks that exactly one holds ``t`` (the
    invariant :func:`ground_truth_at` asserts), for tests (``World.CHECK_POCKETS``).
    """
    if all_pockets:
        G = ground_truth_at(street, q, reading)
        return StopFacts(G.reading, G.target_visible, G.target_gap, G.v_l, G.v_r)
    polygon, n = street.polygon, street.n
    if reading is None:
        reading = read_gaps(polygon, q, target=polygon.vertices[street.t])
    gaps = reading.gaps
    seen = bool(reading.target_visible)
    if seen:
        return StopFacts(reading, True, None, None, None)
    v_l, v_r = _extremes(street, gaps)
    order = [i for i in (v_l, v_r) if i is not None]
    order += [i for i in range(len(gaps)) if i not in order]
    for i in order:
        if pocket_of(polygon, reading.point, gaps[i]).hides_vertex(street.t, n):
            return StopFacts(reading, False, i, v_l, v_r)
    raise AssertionError("t is invisible but 0 pockets hold it")


def _extremes(street: Street, gaps: Sequence[Gap]) -> tuple[int | None, int | None]:
    """Klein's ``v_l``, ``v_r`` among ``gaps`` (indices), as :func:`ground_truth_at` ranks
    them: the ``L`` gap on chain ``L`` closest to ``t`` along it, the same for ``R``."""
    left_rank = {k: i for i, k in enumerate(street.left_chain())}
    right_rank = {k: i for i, k in enumerate(street.right_chain())}
    v_l = v_r = None
    best_l = best_r = -1
    for i, g in enumerate(gaps):
        if g.label == GapLabel.L and g.vertex in left_rank and left_rank[g.vertex] > best_l:
            best_l, v_l = left_rank[g.vertex], i
        if g.label == GapLabel.R and g.vertex in right_rank and right_rank[g.vertex] > best_r:
            best_r, v_r = right_rank[g.vertex], i
    return v_l, v_r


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
    from ..geometry.visibility import windows_of

    # the windows only: no region cycle (whose zero tests at algebraic points are the costly
    # part of a visibility polygon)
    return [(w.point, w.exit) for w in windows_of(polygon, q)[2]]


def _point_key(q: Any) -> tuple[Any, ...]:
    """A cache key for the point ``q``: its value when rational, else the identity of the
    point object (:class:`~exactstreet.numbers.algebraic.Real` is not hashable and its ``==`` is an
    exact zero test).  Identical objects are equal; a caller keying on identity must keep the
    object alive as long as the key (see :func:`_memo`), so that its id is never reused."""
    if _rational_point(q):
        return ("q", q[0], q[1])
    return ("id", id(q))


def _memo(cache: dict[Any, Any], key: Any, keep: Any, build: Any) -> Any:
    """``cache[key]``, built by ``build()`` on first use; ``keep`` (the objects whose ids are in
    ``key``) is stored with the value so those ids stay unique while the entry lives."""
    hit = cache.get(key)
    if hit is None:
        hit = cache[key] = (keep, build())
    return hit[1]


def swept_pieces(polygon: Polygon, path: Sequence[Any], /,
                 cache: dict[Any, Any] | None = None) -> list[SeenPiece]:
    """The region seen along the polyline ``path`` (the robot sees from every point of it), as
    a union of pieces: the visibility region ``V(p)`` of every path point ``p``, and for every
    segment ``ab`` and every reflex vertex ``r`` that sees both ``a`` and ``b``, the part
    ``V(r) ∩ C_r`` of ``V(r)`` in the cone ``C_r`` of the rays beyond ``r`` away from ``ab``.

    Based on: closed visibility (docs/design.md section 2.2) and this argument, written out in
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
    polygon (per walk) so that every piece is computed once: ``V(r)`` of a vertex depends on
    ``r`` only, the piece of a path point on that point only, the pieces of a segment on its
    two ends only (all pure functions of the polygon and exact points; points are keyed by
    value when rational and by identity otherwise, see :func:`_point_key`).  A walk's path
    only grows, so with the cache each check computes the pieces of its new points and
    segments only, and returns the *same* piece objects as before for the old ones
    (:func:`unseen_point_cached` relies on that).  ``cache=None`` computes everything afresh
    (the reference).  Time: O(k r n log n) for ``k`` new path points and ``r`` reflex vertices.
    """
    from ..geometry.visibility import is_visible

    cache = {} if cache is None else cache
    V = polygon.vertices
    reflex = polygon.reflex_vertices()

    def vertex_windows(r: int) -> tuple[tuple[Any, Any], ...]:
        if r not in cache:
            cache[r] = tuple(_windows(polygon, V[r]))
        return cache[r]  # type: ignore[no-any-return]

    def point_piece(p: Any) -> SeenPiece:
        return _memo(cache, ("piece", _point_key(p)), p,
                     lambda: SeenPiece(p, None, tuple(_windows(polygon, p))))

    def sees(r: int, q: Any) -> bool:
        return _memo(cache, ("sees", r, _point_key(q)), q,  # type: ignore[no-any-return]
                     lambda: is_visible(polygon, V[r], q))

    def segment_pieces(a: Any, b: Any) -> tuple[SeenPiece, ...]:
        out: list[SeenPiece] = []
        for r in reflex:
            rv = V[r]
            if rv == a or rv == b or not sees(r, a) or not sees(r, b):
                continue
            d1 = (rv[0] - a[0], rv[1] - a[1])
            d2 = (rv[0] - b[0], rv[1] - b[1])
            segs = list(vertex_windows(r))
            for d in (d1, d2):  # the cone's sides, up to where they leave the polygon
                if polygon.cone_contains(r, d):
                    segs.append((rv, polygon.ray_exit(rv, d).point))
            out.append(SeenPiece(rv, (d1, d2), tuple(segs)))
        return tuple(out)

    out: list[SeenPiece] = [point_piece(p) for p in path]
    for a, b in zip(path, path[1:], strict=False):
        if a == b:
            continue
        out += _memo(cache, ("segment", _point_key(a), _point_key(b)), (a, b),
                     lambda a=a, b=b: segment_pieces(a, b))
    return out


def _in_cone(cone: tuple[Any, Any], v: Any) -> bool:
    from ..numbers.algebraic.real import sign

    d1, d2 = cone
    c = sign(_cross2(d1, d2))
    if c == 0:  # r on the segment's line: the rays r + t d1 (and r - t d1 if r lies inside)
        return sign(_cross2(d1, v)) == 0
    return sign(_cross2(v, d2)) * c >= 0 and sign(_cross2(d1, v)) * c >= 0


def is_seen(polygon: Polygon, pieces: Sequence[SeenPiece], y: Any, /) -> bool:
    """Whether point ``y`` lies in the union of ``pieces`` (exact).  O(len(pieces) n)."""
    return _seen_by(polygon, pieces, y) is not None


def _seen_by(polygon: Polygon, pieces: Sequence[SeenPiece], y: Any, /) -> int | None:
    """The index of the first of ``pieces`` that contains ``y``, or ``None`` (exact; what
    :func:`is_seen` decides)."""
    from ..geometry.visibility import is_visible

    for k, pc in enumerate(pieces):
        if pc.cone is not None:
            v = (y[0] - pc.source[0], y[1] - pc.source[1])
            if not _in_cone(pc.cone, v):
                continue
        if is_visible(polygon, pc.source, y):
            return k
    return None


def _real_interval(x: Any) -> tuple[float, float] | None:
    from ..geometry.filters import real_interval

    return real_interval(x, 48)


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
    from ..numbers.algebraic.real import enclosure, is_real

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
    from ..numbers.algebraic.real import is_real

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
    from ..errors import UndecidedError
    from ..numbers.algebraic.real import decide_sign, enclosure, is_real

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
    from ..numbers.algebraic.real import enclosure, is_real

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


class _FloatBox(NamedTuple):
    """Certified doubles ``(lo, hi)`` around the least and the greatest ``x`` and ``y`` of a
    set of exact points (a proven filter: ``lo <= value <= hi``)."""

    min_x: tuple[float, float]
    max_x: tuple[float, float]
    min_y: tuple[float, float]
    max_y: tuple[float, float]


def _float_box(points: Sequence[Any]) -> _FloatBox | None:
    """The :class:`_FloatBox` of ``points``, or ``None`` when a coordinate has no certified
    double enclosure (then the callers decide exactly)."""
    xs, ys = [], []
    for q in points:
        ix, iy = _real_interval(q[0]), _real_interval(q[1])
        if ix is None or iy is None:
            return None
        xs.append(ix)
        ys.append(iy)
    return _FloatBox((min(i[0] for i in xs), min(i[1] for i in xs)),
                     (max(i[0] for i in xs), max(i[1] for i in xs)),
                     (min(i[0] for i in ys), min(i[1] for i in ys)),
                     (max(i[0] for i in ys), max(i[1] for i in ys)))


def unseen_point(polygon: Polygon, region: Sequence[Any], pieces: Sequence[SeenPiece], /, *,
                 exhaustive: bool = False, cache: dict[Any, Any] | None = None) -> Any | None:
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

    Proven filters (certified double enclosures,
    :func:`~exactstreet.geometry.filters.real_interval`) skip work that cannot change the answer: a
    segment's box test against the region's box is decided by the doubles when they are conclusive
    (else exactly, as before); a pair of segments whose boxes are proven apart does not cross, and a
    crossing, which lies in both boxes, is dropped when their common part is proven outside the
    region's box (so outside the closed region); a slab proven outside the region's ``x`` range is
    skipped (no region edge spans it: nothing is sampled there, nothing found ambiguous).  Dropping
    critical ``x`` outside the closed region keeps the decomposition's argument: in a slab free of
    segment ends and of the arrangement's vertices that lie *in the closed region*, every
    segment piece inside the region spans the slab (it cannot end, cross a segment or leave
    the region there), so each face of the region still meets the sampled vertical line.
    The samples are tested against the pieces in move-to-front order (a union: same answer).
    The filters never change a decided answer's kind; with other slabs, an algebraic
    near-tie may be decided where it was not, or the reverse (whether the budget decides a
    tie also depends on what earlier decisions left cached on the expressions).
    ``exhaustive=True`` turns the filters off (the reference the tests compare with);
    ``cache`` (a walk's dict, see :func:`swept_pieces`) keeps the segments' double boxes.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> from exactstreet.robot.gaps import sense_gaps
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

    def meets_box_exact(s: tuple[Any, Any]) -> bool:
        (ax, ay), (bx, by) = s
        return not (max(ax, bx) <= lo_x or min(ax, bx) >= hi_x or max(ay, by) <= lo_y
                    or min(ay, by) >= hi_y)

    box = None if exhaustive else _float_box(region)

    boxes: dict[Any, Any] = {} if cache is None else cache

    def seg_box(s: tuple[Any, Any]) -> _FloatBox | None:
        if box is None:
            return None
        return _memo(boxes, ("box", id(s)), s, lambda: _float_box(s))  # type: ignore[no-any-return]

    def meets_box(s: tuple[Any, Any]) -> bool:
        sb = seg_box(s)
        if sb is not None:
            # the exact test's four conditions, each decided by certified doubles when they
            # are conclusive (hi < lo' proves value < value'), else exactly as before
            if (sb.max_x[1] < box.min_x[0] or sb.min_x[0] > box.max_x[1]
                    or sb.max_y[1] < box.min_y[0] or sb.min_y[0] > box.max_y[1]):
                return False
            if (sb.max_x[0] > box.min_x[1] and sb.min_x[1] < box.max_x[0]
                    and sb.max_y[0] > box.min_y[1] and sb.min_y[1] < box.max_y[0]):
                return True
        return meets_box_exact(s)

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

    sboxes = [seg_box(sg) for sg, _ in segs]
    xs = list(xs_r)
    for (a, b), _ in segs:
        xs += [a[0], b[0]]  # every end stays critical: xm is never an end's x
    for i in range(len(segs)):
        (a, b), _ = segs[i]
        e = (b[0] - a[0], b[1] - a[1])
        bi = sboxes[i]
        for j in range(i + 1, len(segs)):
            (c, d), _ = segs[j]
            bj = sboxes[j]
            if bi is not None and bj is not None and box is not None:
                # a crossing lies in both segments' boxes: none if they are apart, and none
                # in the closed region if their common part is outside the region's box
                lo_cx, hi_cx = max(bi.min_x[0], bj.min_x[0]), min(bi.max_x[1], bj.max_x[1])
                lo_cy, hi_cy = max(bi.min_y[0], bj.min_y[0]), min(bi.max_y[1], bj.max_y[1])
                if (hi_cx < lo_cx or hi_cy < lo_cy or hi_cx < box.min_x[0]
                        or lo_cx > box.max_x[1] or hi_cy < box.min_y[0]
                        or lo_cy > box.max_y[1]):
                    continue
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
    order = list(pieces)  # move-to-front: the piece that saw the last sample is tried first
    for x1, x2 in zip(xs, xs[1:], strict=False):
        if box is not None and (_compare(x2, lo_x) in (-1, 0) or _compare(x1, hi_x) in (0, 1)):
            continue  # outside the region's x range: no region edge spans this slab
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
            k = _seen_by(polygon, order, pt)
            if k is None:
                return pt
            if k and not exhaustive:
                order.insert(0, order.pop(k))
    if ambiguous:
        from ..errors import UndecidedError

        raise UndecidedError("coverage of a pocket: two algebraic coordinates of the seen "
                             "region's boundary could not be told apart within the budget")
    return None


def _strictly_inside(region: Sequence[Any], u: Any, /) -> bool | None:
    """Whether the rational point ``u`` lies strictly inside the polygon ``region`` (the
    even-odd rule of :func:`unseen_point`'s sweep, exact): ``False`` on its boundary, ``None``
    when a sign could not be decided within the budget."""
    inside = False
    k = len(region)
    for i in range(k):
        p, q = region[i], region[(i + 1) % k]
        o = _compare(_cross2((q[0] - p[0], q[1] - p[1]), (u[0] - p[0], u[1] - p[1])), 0)
        cp, cq = _compare(p[1], u[1]), _compare(q[1], u[1])
        if o is None or cp is None or cq is None:
            return None
        if o == 0:
            cx1, cx2 = _compare(p[0], u[0]), _compare(q[0], u[0])
            if cx1 is None or cx2 is None:
                return None
            if cx1 * cx2 <= 0 and cp * cq <= 0:
                return False  # on the edge
            continue
        if (cp > 0) != (cq > 0):  # the edge straddles the horizontal line through u
            if (o > 0) == (cq > 0):  # upward with u on its left, or downward with u right
                inside = not inside
    return inside


def unseen_point_cached(polygon: Polygon, region: Sequence[Any], pieces: Sequence[SeenPiece],
                        cache: dict[Any, Any], /, *, hint: Any = None) -> Any | None:
    """:func:`unseen_point` with what a walk's earlier checks proved, kept in ``cache`` (the
    dict given to :func:`swept_pieces` for the same polygon; ``pieces`` should come from it,
    so that old pieces are the same objects).  Decides the same question:

    * the same ``region`` (points equal by value, or identical) and the same pieces
      (identical objects, same order): the stored answer (the function is deterministic);
    * the same region, proven covered by pieces that are all among the current ones: covered
      (a union only grows);
    * a point found unseen by an earlier check under the same ``hint`` (the caller's label,
      e.g. the gap vertex) that is strictly inside the current region (exact even-odd test)
      and in no current piece (exact :func:`is_seen`): that point, a proof by itself;
    * else the full decomposition.  Coverage (``None``) is only ever returned with a proof:
      a full decomposition of this region by these pieces or by a subset of them.

    An earlier witness may differ from the one the full decomposition would find (any point
    answers), and may answer where the decomposition would be undecided.
    """
    rkey = tuple(_point_key(q) for q in region)
    pcs = tuple(pieces)
    ids = tuple(id(pc) for pc in pcs)
    exact_key = ("unseen", rkey, ids)
    if exact_key in cache:
        return cache[exact_key][1]
    keep = (tuple(region), pcs)  # keeps the ids in the keys unique while the entries live
    idset = frozenset(ids)
    covered = cache.setdefault(("covered", rkey), [])
    if any(old <= idset for _, old in covered):
        return None
    witnesses = cache.setdefault(("witness", hint), [])
    for u in reversed(witnesses[-4:]):
        if _strictly_inside(region, u) and not is_seen(polygon, pcs, u):
            cache[exact_key] = (keep, u)
            return u
    u = unseen_point(polygon, region, pcs, cache=cache)
    cache[exact_key] = (keep, u)
    if u is None:
        covered.append((keep, idset))
    else:
        witnesses.append(u)
    return u
