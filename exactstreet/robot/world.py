"""The world: an exact robot in a street, its gap sensor through the Gap Navigation Tree, and
the ground truth the verifier keeps beside it.

Based on: docs/design.md §2.5-2.7; the motion primitive of Tabatabaei and Ghodsi, section 2.1
(the robot heads for a gap and moves an arbitrary number of steps; it heads for the target once
visible); Tovar, Murrieta-Cid, LaValle 2007 for the events and the tree.

**Motion model.**  A move goes from the position ``p`` toward a vertex ``v`` for a Euclidean
length, or until ``v`` is reached.  Along ``m(lam) = p + lam (v - p)`` the sensor reading is
constant between consecutive *candidate* parameters: crossings of critical lines (inflection
rays and bitangent complements, each as the segment from its origin to where it leaves the
polygon) and of *target lines* (the rays beyond each reflex vertex away from ``t``, where the
target's visibility changes).  The world compares the reading of consecutive open pieces; where
they differ there is an **event point**, whose change is classified by the critical lines through
it.  The robot **stops at every event point** (the strategy must be able to react) and its
sensor state is then the reading of the open piece *just crossed into* — the robot has crossed
the line — so a strategy sees every change once.  A change between that state and the first open
piece of the next move (the robot turned on a critical line) is reported with the next move's
first stop.

Positions are exact: rational, or :class:`~exactstreet.numbers.algebraic.Real` after a metric step
(a stop at an event stays in the field of the previous point).  The path length is an exact sum.

The events are classified by the one event classifier of exactstreet,
:class:`~exactstreet.robot.classify.EventClassifier`: :meth:`World.walk_toward` (and
:func:`exactstreet.robot.events.motion_events`, ``exactstreet move``) runs it along a whole straight
motion.  The GNT rules for the degenerate cases — neighbours across straight-angle vertices,
the ray along an edge of two reflex vertices, passing through a reflex vertex, degenerate
bitangents decided by the far gap's visibility, stops on an inflection ray (*touch*) — are
tabled, with the reasons found by the stateful property test, in ``docs/events.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ..errors import InputError
from ..geometry import filters as _filters
from ..geometry.critical import CriticalLine, LazyCriticalLines, critical_lines
from ..geometry.filters import (
    SegmentArrays,
    point_floats,
    ray_first_exit_fast,
    segment_arrays,
    segments_maybe_meeting,
)
from ..geometry.kernel import Point
from ..geometry.simplicity import format_point
from ..geometry.visibility import exact_point, is_visible
from ..numbers.algebraic.constructions import distance, exact_sum, point_toward
from ..numbers.algebraic.real import eager_balls, is_real, pow2, sign
from ..numbers.rational import Q
from ..numbers.scalar import Scalar, ScalarPoint
from ..streets.street import Street
from .classify import EventClassifier, WorldEvent, lines_through, on_segment, vertex_at
from .gaps import GapLabel, GapReading, read_gaps
from .gnt import GapNavigationTree
from .groundtruth import stop_facts_at
from .nextevent import ends_at_vertex, group_candidates
from .sensor import (
    Command,
    EventKind,
    EventView,
    GapView,
    MoveToTarget,
    MoveToward,
    Observation,
)

__all__ = ["MoveRecord", "StopTruth", "World", "WorldEvent"]


@dataclass(frozen=True)
class StopTruth:
    """Ground truth at a stop: the gap vertex hiding ``t`` and Klein's ``v_l``, ``v_r``
    (vertices; ``None`` when absent or when ``t`` is visible)."""

    target_visible: bool
    target_vertex: int | None
    v_l: int | None
    v_r: int | None
    #: The paper's g_l, g_r (section 2.2: "the most advanced non-primitive" L / R gap): Klein's
    #: ranking restricted to the gaps the Gap Navigation Tree holds non-primitive (flags whose
    #: geometric meaning the stateful test checks both ways).  ``paper_known`` is False when a
    #: visible gap had no tree node at the point the truth was taken (then both are ``None``).
    g_l: int | None = None
    g_r: int | None = None
    paper_known: bool = True


@dataclass(frozen=True)
class MoveRecord:
    """One executed command (``None`` for a stop of :meth:`World.walk_toward`)."""

    command: Command | None
    start: ScalarPoint
    toward: int | None
    stop: ScalarPoint
    reason: str
    length: Scalar
    events: tuple[WorldEvent, ...]
    truth: StopTruth | None


_MPQ = type(Q(1))


def _point_at(p: Point, v: Point, lam: Scalar) -> Point:
    if not is_real(lam) and lam == 1:  # a rational 1: exactly the vertex
        return v
    return (p[0] + lam * (v[0] - p[0]), p[1] + lam * (v[1] - p[1]))


def _collinear3(a: Point, b: Point, c: Point) -> bool:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) == 0


@dataclass
class World:
    """The robot in ``street`` with step unit ``unit`` (an exact rational)."""

    street: Street
    unit: Scalar = 1
    oracle: bool = False
    record_truth: bool = True
    position: Any = None
    reading: GapReading | None = None
    gnt: GapNavigationTree | None = None
    lines: list[CriticalLine] = field(default_factory=list)
    target_lines: list[tuple[Point, Point]] = field(default_factory=list)
    segments: list[Scalar] = field(default_factory=list)
    path: list[ScalarPoint] = field(default_factory=list)
    trace: list[MoveRecord] = field(default_factory=list)
    remaining: Scalar | None = None
    #: The position is ``anchor + anchor_param * (V[anchor_vertex] - anchor)``: moves that go on
    #: toward the same vertex reuse the anchor, so a straight run of metric steps brings one
    #: square root, not a tower of nested ones.
    anchor: ScalarPoint | None = None
    anchor_vertex: int | None = None
    anchor_param: Scalar | None = None
    #: Every segment a move can meet: ``("line", CriticalLine)``, ``("target", (a, b))`` and
    #: ``("vertex", w)``, with its rational end points.  A list (index = position) when the
    #: critical lines are built up front; with :attr:`LAZY_LINES` a dict from a key to the
    #: segment holding the lines computed so far (the keys in the order of the list's
    #: indices: a line's slot of :class:`~exactstreet.geometry.critical.LazyCriticalLines`,
    #: then the target lines, then the vertices), so every use by index is the same.
    segs: Any = field(default_factory=list)
    #: Indices into ``segs`` of the segments the robot stands on (provenance: known from the
    #: candidate that stopped it, so no exact zero test of a constructed point is ever needed).
    on: frozenset[int] = frozenset()
    #: The stretches ``(lam0, lam1, index)`` of :attr:`segs` the current move runs along.
    _stretches: list[tuple[Scalar, Scalar, int]] = field(default_factory=list, repr=False)
    #: Float arrays of the end points of :attr:`segs` (built on the first move), for the
    #: proven prefilter of :meth:`_candidates` (:func:`~exactstreet.geometry.filters.
    #: segments_maybe_meeting`).
    _seg_arrays: Any = field(default=None, repr=False, compare=False)
    #: Where the sensor state :attr:`reading` holds: ``None`` at the position itself, else
    #: ``(o, v, a, b)``, the open piece ``o + lam (v - o)``, ``a < lam < b``, the robot has just
    #: crossed into (it stopped on the critical line at ``lam = a``).  For the verifier.
    sensed: tuple[ScalarPoint, ScalarPoint, Scalar, Scalar] | None = None
    #: A point where :attr:`reading` holds (the position, or the sample of :attr:`sensed`).
    state_point: Any = None
    #: Where the robot starts: ``None`` (the street's ``s``), an internal vertex index, or a
    #: point of the closed polygon (exact coordinates).  The tree starts from the reading there.
    start: Any = None
    #: Called after every classified change as ``observer(point, events, reading_after)``,
    #: with the tree already updated (``exactstreet move`` records the tree after each event).
    observer: Callable[[ScalarPoint, list[WorldEvent], GapReading], None] | None = None
    #: ``(point, reading)`` of the last few :meth:`_read` calls (see :meth:`_reading_of`).
    _recent: list[tuple[Any, GapReading]] = field(default_factory=list, repr=False,
                                                  compare=False)
    #: ``(anchor, vertex, lo, segments at hi)`` of the open piece ``(lo, hi)`` of the motion
    #: toward ``vertex`` the last move stopped in (at ``lo``, on a critical line), whose
    #: reading the robot holds; ``None`` otherwise.  A move that goes on from there toward the
    #: same vertex starts with that piece and reuses the reading.
    _piece_key: Any = field(default=None, repr=False, compare=False)
    #: Reuse the reading of that piece (``False``: read it again; the reference, for tests
    #: and benchmarks: ``World.REUSE_PIECES = False``).
    REUSE_PIECES: ClassVar[bool] = True
    #: Compute every pocket at every stop and check that exactly one holds ``t`` (the
    #: invariant of :func:`~exactstreet.robot.groundtruth.ground_truth_at`); the walk itself
    #: needs only the holder (:func:`~exactstreet.robot.groundtruth.stop_facts_at`).  Tests
    #: switch it on.
    CHECK_POCKETS: ClassVar[bool] = False
    #: The ground truth of the last :meth:`truth`: ``(point, StopFacts)`` (the start is
    #: asked twice: by the simulator and by the oracle reading of the first observation).
    _truth_memo: Any = field(default=None, repr=False, compare=False)
    #: Build the critical lines lazily (``None``: :attr:`LAZY_LINES`); a caller that passes
    #: :attr:`lines` gets them all, and so does ``False`` (the certificates name lines
    #: from the whole list).
    lazy_lines: bool | None = None
    #: Compute a critical line only when a move's closed piece (or a stop) may meet its
    #: supporting line (:class:`~exactstreet.geometry.critical.LazyCriticalLines`): every
    #: line a move can meet is computed before the move looks for its candidates, and the
    #: segments keep the order of the full list, so the walk is the same, stop by stop
    #: (``tests/test_world.py::test_alternatives_lazy_lines_*``).  ``False``: every line
    #: up front (the reference).
    LAZY_LINES: ClassVar[bool] = True
    #: A motion between rational points meets each segment at a parameter computed on the
    #: rationals directly (``False``: through ``crossing_parameter`` and the algebraic
    #: layer's signs, the reference; the same values and decisions).
    RATIONAL_CANDIDATES: ClassVar[bool] = True
    _lazy: Any = field(default=None, repr=False, compare=False)
    #: The key of each row of :attr:`_seg_arrays` (lazy lines only).
    _seg_keys: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        P = self.street.polygon
        V = P.vertices
        self.unit = self.unit if is_real(self.unit) else Q(self.unit)
        self.position = self._start_point(self.start)
        lazy = self.LAZY_LINES if self.lazy_lines is None else self.lazy_lines
        if not self.lines:  # a caller with many worlds in one street passes them once
            if lazy:
                self._lazy = LazyCriticalLines(P)
            else:
                self.lines = critical_lines(P)
        t = V[self.street.t]
        for w in P.reflex_vertices():
            if w == self.street.t:
                continue
            d = (V[w][0] - t[0], V[w][1] - t[1])
            if P.cone_contains(w, d):
                # the same exact Hit as P.ray_exit (filters' test_alternatives_rays_*)
                self.target_lines.append((V[w], ray_first_exit_fast(P, V[w], d).point))
        if self._lazy is not None:
            base, nt = self._lazy.slots, len(self.target_lines)
            self.segs = {base + j: ("target", tl, tl[0], tl[1])
                         for j, tl in enumerate(self.target_lines)}
            self.segs.update({base + nt + w: ("vertex", w, V[w], V[w]) for w in range(P.n)})
            self._seg_keys = np.fromiter(self.segs, dtype=np.int64, count=len(self.segs))
            self._seg_arrays = segment_arrays([(a, b) for _, _, a, b in self.segs.values()])
        else:
            self.segs = [("line", c, c.origin, c.exit.point) for c in self.lines]
            self.segs += [("target", tl, tl[0], tl[1]) for tl in self.target_lines]
            self.segs += [("vertex", w, V[w], V[w]) for w in range(P.n)]
        self.on = self._segs_through_rational(self.position)
        self.reading = self._read(self.position)
        self.state_point = self.position
        self.gnt = GapNavigationTree((g.vertex, g.label.value) for g in self.reading.gaps)
        self.path = [self.position]

    def _start_point(self, start: Any) -> Point:
        P = self.street.polygon
        if start is None:
            return P.vertices[self.street.s]
        if isinstance(start, int) and not isinstance(start, bool):
            if not 0 <= start < P.n:
                raise InputError(f"start: vertex {start} is out of range 0..{P.n - 1}",
                                 field="start")
            return P.vertices[start]
        p = exact_point(start, "start")
        if not self._is_rational(p):
            raise InputError("start: the world starts at a rational point", field="start")
        if P.locate(p).name == "EXTERIOR":
            raise InputError(f"start {format_point(p)} is outside the polygon", field="start")
        return p

    def _segs_through_rational(self, q: Point) -> frozenset[int]:
        """The indices of :attr:`segs` whose closed segment holds the rational point ``q``.

        Only the segments whose float bounding box holds the double of ``q`` are tested
        exactly: conversion rounds to nearest, which is monotone, so a segment holding ``q``
        has ``q``'s double inside the box of its ends' doubles (docs/filters.md, range (R);
        a segment or a point outside the range is always tested).  Same answer as
        :meth:`_segs_through_reference`, O(#segs) numpy work and exact work on the few
        boxes that hold ``q``."""
        self._ensure_lines(q, q)
        if self._seg_arrays is None:
            self._seg_arrays = segment_arrays([(a, b) for _, _, a, b in self.segs])
        arrs, qf = self._seg_arrays, point_floats(q)
        if qf is None or not _filters.FAST_PATHS:
            return self._segs_through_reference(q)
        x, y = qf
        box = ((np.minimum(arrs.ax, arrs.bx) <= x) & (x <= np.maximum(arrs.ax, arrs.bx))
               & (np.minimum(arrs.ay, arrs.by) <= y) & (y <= np.maximum(arrs.ay, arrs.by)))
        keep = np.flatnonzero(box | ~arrs.ok)
        if self._seg_keys is not None:
            keep = self._seg_keys[keep]
        segs = self.segs
        return frozenset(i for i in keep.tolist() if on_segment(q, segs[i][2], segs[i][3]))

    def _segs_through_reference(self, q: Point) -> frozenset[int]:
        """:meth:`_segs_through_rational` by testing every segment exactly (the reference)."""
        items = self.segs.items() if isinstance(self.segs, dict) else enumerate(self.segs)
        return frozenset(i for i, (_, _, a, b) in items if on_segment(q, a, b))

    def _ensure_lines(self, a: Point, b: Point) -> None:
        """With lazy lines: compute every critical line that may meet the closed segment
        ``ab`` (a point when ``a == b``) and add it to :attr:`segs` and the float arrays."""
        if self._lazy is None:
            return
        new = self._lazy.meeting(a, b)
        if not new:
            return
        for slot, c in new:
            self.segs[slot] = ("line", c, c.origin, c.exit.point)
        add = segment_arrays([(c.origin, c.exit.point) for _, c in new])
        old = self._seg_arrays
        self._seg_arrays = SegmentArrays(*(np.concatenate([getattr(old, f), getattr(add, f)])
                                           for f in ("ax", "ay", "bx", "by", "m", "ok")))
        self._seg_keys = np.concatenate([self._seg_keys,
                                         np.fromiter((k for k, _ in new), dtype=np.int64,
                                                     count=len(new))])

    # -- sensing --------------------------------------------------------------------------------

    def _read(self, p: ScalarPoint) -> GapReading:
        P = self.street.polygon
        with eager_balls():  # a sweep decides the sign of nearly every node it builds
            r = read_gaps(P, p, target=P.vertices[self.street.t])
        # the last few points read, by identity (the truth of a stop is taken at a point the
        # move has just read: the sample of the piece crossed into, or the vertex reached)
        self._recent = [(p, r), *self._recent[:3]]
        return r

    def _reading_of(self, p: ScalarPoint) -> GapReading | None:
        """The reading :meth:`_read` made at this very point object, if it is recent."""
        for q, r in self._recent:
            if q is p:
                return r
        return None

    def truth(self, at: ScalarPoint | None = None) -> StopTruth:
        at = self.position if at is None else at
        if self._truth_memo is not None and self._truth_memo[0] is at:
            F = self._truth_memo[1]  # the geometry of the same point (the tree may differ)
        else:
            with eager_balls():
                # only the pockets needed to find the gap hiding t (stop_facts_at);
                # CHECK_POCKETS computes them all and checks exactly one holds t
                F = stop_facts_at(self.street, at, self._reading_of(at),
                                  all_pockets=self.CHECK_POCKETS)
            self._truth_memo = (at, F)
        gaps = F.reading.gaps

        def vertex(i: int | None) -> int | None:
            return None if i is None else gaps[i].vertex
        g_l, g_r, known = self._most_advanced_non_primitive(F.target_visible, gaps)
        return StopTruth(F.target_visible, vertex(F.target_gap), vertex(F.v_l), vertex(F.v_r),
                         g_l, g_r, known)

    def _most_advanced_non_primitive(self, target_visible: bool, gaps: Any
                                     ) -> tuple[int | None, int | None, bool]:
        """The paper's ``g_l``/``g_r`` at a reading with ``gaps``: among the non-primitive ``L``
        gaps on ``L`` (``R`` on ``R``), the one closest to ``t`` along its chain — Klein's
        ranking (:mod:`exactstreet.robot.groundtruth`) over the gaps the tree holds
        non-primitive."""
        if target_visible:
            return None, None, True
        left = {k: i for i, k in enumerate(self.street.left_chain())}
        right = {k: i for i, k in enumerate(self.street.right_chain())}
        best: dict[str, tuple[int, int | None]] = {"L": (-1, None), "R": (-1, None)}
        for g in gaps:
            node = None if self.gnt is None else self.gnt.nodes.get(g.vertex)
            label = "L" if g.label == GapLabel.L else "R"
            rank = (left if label == "L" else right).get(g.vertex)
            if rank is None:
                continue
            if node is None:
                return None, None, False
            if not node.primitive and rank > best[label][0]:
                best[label] = (rank, g.vertex)
        return best["L"][1], best["R"][1], True

    def observe(self, stop: str = "start", events: tuple[EventView, ...] = ()) -> Observation:
        """The robot's view: handles, labels, order, collinear groups, target flag."""
        assert self.reading is not None and self.gnt is not None
        nodes = self.gnt.ordered([g.vertex for g in self.reading.gaps])
        views = tuple(GapView(n.handle, n.label, n.primitive) for n in nodes)  # type: ignore[arg-type]
        rays: dict[int, list[int]] = {}
        for g, n in zip(self.reading.gaps, nodes, strict=True):
            rays.setdefault(g.ray, []).append(n.handle)
        collinear = tuple(tuple(hs) for hs in rays.values() if len(hs) > 1)
        oracle = None
        if self.oracle:
            # the truth where the sensor state is defined (recorded with the last move)
            tr = self.trace[-1].truth if self.trace and self.trace[-1].truth else self.truth()

            def handle(v: int | None) -> int | None:
                node = None if v is None else self.gnt.nodes.get(v)  # type: ignore[union-attr]
                return None if node is None else node.handle
            oracle = (handle(tr.v_l), handle(tr.v_r))
        return Observation(views, self.reading.cyclic, collinear,
                           bool(self.reading.target_visible), events, stop, oracle)  # type: ignore[arg-type]

    # -- events ---------------------------------------------------------------------------------

    def _lines_through(self, on: frozenset[int]) -> list[CriticalLine]:
        return lines_through(self.segs, on)

    def _vertex_at(self, on: frozenset[int]) -> int | None:
        return vertex_at(self.segs, on)

    def _classify(self, before: GapReading, after: GapReading, m: Point,
                  on: frozenset[int], before_at: Point, after_at: Point,
                  touched: tuple[int, ...] = ()) -> list[WorldEvent]:
        """Classify the change ``before -> after`` at point ``m`` — which lies on the segments
        ``on`` — and apply it to the tree.  ``before_at`` / ``after_at``: points where the
        readings hold (the samples of the pieces on either side).  ``touched``: gaps of
        ``after`` whose inflection ray the robot stops on (see :meth:`_touched`).

        The rules of :class:`~exactstreet.robot.classify.EventClassifier` run in the order of
        its ``RULES``, one per case
        of docs/events.md ("Classification and GNT rules"); each takes the gaps it explains out
        of the vanished and the new ones, and the inflection-ray rules explain what is left (or
        mark it ``unexplained-…``).  Time: O(k) rules for ``k`` gaps and lines through ``m``,
        each pair-line rule one exact visibility test and one pocket test, O(n log n)."""
        assert self.gnt is not None
        out = EventClassifier(self.street, self.segs, self.gnt, before, after, m, on, before_at,
                              after_at, touched).run()
        if self.observer is not None:
            self.observer(m, out, after)
        return out

    def _touched(self, at: GapReading, m: Point, on: frozenset[int]) -> tuple[int, ...]:
        """The gaps seen at the stop ``m`` (reading ``at``) where ``m`` lies on one of their
        inflection rays beyond the vertex: the robot sees that gap's edge edge-on and its
        pocket is empty (the window runs along the edge; what lies beyond is the next gap's),
        so nothing it hides is unseen.  A straight motion meets such a ray without crossing it
        only where it stops (or runs along it)."""
        V = self.street.polygon.vertices
        out = []
        for g in at.gaps:
            w = g.vertex
            if V[w] == m:
                continue
            if any(c.kind == "inflection" and c.vertices[0] == w
                   for c in self._lines_through(on)):
                out.append(w)
        return tuple(out)

    def _candidates(self, o: Point, v: Point, vertex: int | None, lo: Scalar, max_param: Scalar,
                    on: frozenset[int]) -> list[tuple[Scalar, frozenset[int]]]:
        """Where the motion ``o + lam (v - o)``, ``lam`` in ``(lo, max_param]``, meets a segment
        of :attr:`segs`: ``(lam, indices)`` sorted, equal parameters grouped.

        ``on`` are the segments through the start: they are met at ``lo`` itself (or run along,
        and then left at their ends).  Zero tests of constructed points are avoided by
        provenance: a segment through the target vertex is met at ``lam = 1``, decided on its
        rational data; parallel segments not through the start are never met.
        """
        from ..numbers.algebraic.constructions import crossing_parameter

        w = (v[0] - o[0], v[1] - o[1])
        dd = w[0] * w[0] + w[1] * w[1]
        found: list[tuple[Any, int]] = []
        rational = self.RATIONAL_CANDIDATES and all(type(c) is _MPQ for c in (*o, *v))

        def along(a: Point, b: Point) -> bool:
            # for a segment through the start: does the motion run along its line?  (the start
            # is on it by provenance, so only the rational target needs testing)
            return (b[0] - a[0]) * (v[1] - a[1]) - (b[1] - a[1]) * (v[0] - a[0]) == 0

        def proj(q: Point) -> Scalar:
            return ((q[0] - o[0]) * w[0] + (q[1] - o[1]) * w[1]) / dd

        m_lo, m_hi = _point_at(o, v, lo), _point_at(o, v, max_param)
        # lazy lines: every critical line that can meet the closed piece is computed now
        self._ensure_lines(m_lo, m_hi)
        if self._seg_arrays is None:
            self._seg_arrays = segment_arrays([(a, b) for _, _, a, b in self.segs])
        # only segments that may meet the closed piece m(lo)..m(max_param) of the motion: the
        # others are proven disjoint from it (float filter with a proven bound), so the exact
        # tests below would drop them too; the segments through the start are always tested
        near_ix = segments_maybe_meeting(self._seg_arrays, m_lo, m_hi)
        if self._seg_keys is not None:
            near_ix = self._seg_keys[near_ix]
        near = set(near_ix.tolist())
        for i in sorted(near | on):
            kind, payload, a, b = self.segs[i]
            if i in on:
                if kind != "vertex" and along(a, b):
                    ends = sorted((proj(q) for q in (a, b)), key=lambda t: t)
                    found += [(t, i) for t in ends]
                    self._stretches.append((ends[0], ends[1], i))
                continue
            if kind == "vertex":
                if payload == vertex:
                    found.append((Q(1), i))
                elif any(self.segs[j][0] != "vertex" and along(self.segs[j][2], self.segs[j][3])
                         and _collinear3(self.segs[j][2], self.segs[j][3], a) for j in on):
                    found.append((proj(a), i))  # o, v, a on one line known by provenance
                elif sign((a[0] - o[0]) * w[1] - (a[1] - o[1]) * w[0]) == 0:
                    found.append((proj(a), i))
                continue
            if a == v or b == v:
                found.append((Q(1), i))  # the start is not on it: met where the move ends
                continue
            if rational and type(a[0]) is _MPQ and type(a[1]) is _MPQ and (
                    type(b[0]) is _MPQ and type(b[1]) is _MPQ):
                # crossing_parameter and the tests below on rationals, without the
                # algebraic layer's coercions and signs (the same values: rationals are
                # canonical)
                ex, ey = b[0] - a[0], b[1] - a[1]
                den = ex * w[1] - ey * w[0]
                if den == 0:
                    continue
                mu_num = (o[0] - a[0]) * w[1] - (o[1] - a[1]) * w[0]
                if (mu_num > 0 > den) or (mu_num < 0 < den) or abs(mu_num) > abs(den):
                    continue
                found.append(((ex * (a[1] - o[1]) - ey * (a[0] - o[0])) / den, i))
                continue
            lam = crossing_parameter(o, v, a, b)
            if lam is None:
                continue  # parallel and not through the start: never met
            e = (b[0] - a[0], b[1] - a[1])
            den = e[0] * w[1] - e[1] * w[0]
            mu_num = (o[0] - a[0]) * w[1] - (o[1] - a[1]) * w[0]
            ms = sign(mu_num) * sign(den)
            if ms < 0 or sign(abs(mu_num) - abs(den)) > 0:
                continue
            found.append((lam, i))
        # keep lo < lam <= max_param, sort (stably: the first found of equal parameters is
        # the group's representative) and group equal ones, never comparing parameters equal
        # by construction (nextevent, Lemma E1; the old sort is nextevent.group_reference)
        return group_candidates(found, lo, max_param, self.segs, v, on)

    # -- commands -------------------------------------------------------------------------------

    def execute(self, cmd: Command) -> Observation:
        """Carry out one command and return what the robot sees at the stop."""
        assert self.gnt is not None and self.reading is not None
        if isinstance(cmd, MoveToTarget):
            length_limit, vertex = None, self.street.t
        elif isinstance(cmd, MoveToward):
            node = self.gnt.by_handle(cmd.handle)
            if node is None:
                raise ValueError(f"no gap with handle {cmd.handle}")
            vertex = node.vertex
            if cmd.resume:
                length_limit = self.remaining
            elif cmd.length is None:
                length_limit = None
            else:
                if cmd.factor is not None:
                    step = self.unit * Q(cmd.factor.numerator, cmd.factor.denominator)
                elif not cmd.eps:
                    step = self.unit
                else:
                    step = self.unit * pow2(Q(cmd.eps.numerator, cmd.eps.denominator))
                length_limit = Q(cmd.length.numerator, cmd.length.denominator) * step
        else:  # pragma: no cover - the Command union is closed
            raise TypeError(f"unknown command {cmd!r}")
        return self._move(cmd, vertex, length_limit)

    def walk_toward(self, vertex: int, length: Any = None) -> list[MoveRecord]:
        """Walk straight toward internal vertex ``vertex`` for the exact Euclidean ``length``
        (``None``: until the vertex), stopping at every event point and going on from it, until
        the motion ends; the records of the stops, in order.  The straight motion of
        ``exactstreet move``: the same stops, classification and tree as :meth:`execute`
        (its records carry ``command=None``), for any vertex the robot sees, not only a gap.

        Raises :class:`~exactstreet.errors.InputError` when the robot stands on ``vertex``, does
        not see the stop (the motion would leave the polygon: ``vertex`` itself, or the end of
        a shorter metric step toward it) or ``length`` is negative.
        """
        P = self.street.polygon
        V = P.vertices
        if not 0 <= vertex < P.n:
            raise InputError(f"toward: vertex {vertex} is out of range 0..{P.n - 1}",
                             field="toward")
        if self.position == V[vertex]:
            raise InputError(f"the robot stands on vertex {vertex}: no motion", field="toward")
        if length is not None:
            length = exact_point((length, 0), "length")[0]
            if sign(length) < 0:
                raise InputError(f"length: must be >= 0, got {length}", field="length")
        stop = V[vertex]
        if length is not None and sign(length - distance(self.position, stop)) < 0:
            stop = point_toward(self.position, stop, length)  # a metric step short of it
        if not is_visible(P, self.position, stop):
            raise InputError(f"the motion from {format_point(self.position)} toward vertex "
                             f"{vertex} {format_point(V[vertex])} leaves the polygon",
                             field="toward")
        first = len(self.trace)
        limit = length
        while True:
            self._move(None, vertex, limit)
            rec = self.trace[-1]
            if limit is not None:
                limit = self.remaining
            if rec.reason != "event" or (limit is not None and sign(limit) == 0):
                return self.trace[first:]

    def _move(self, cmd: Command | None, vertex: int, length_limit: Scalar | None) -> Observation:
        """The motion primitive: from the position toward ``vertex`` for ``length_limit``
        (``None``: until reached), stopping at the first event point."""
        with eager_balls():  # the same decisions; the balls built as the nodes are
            return self._move_eager(cmd, vertex, length_limit)

    def _move_eager(self, cmd: Command | None, vertex: int,
                    length_limit: Scalar | None) -> Observation:
        P = self.street.polygon
        V = P.vertices
        p = self.position
        target = V[vertex]
        if self._vertex_at(self.on) == vertex:
            return self._arrive_in_place(cmd, vertex)
        # the motion is m(lam) = o + lam (target - o) for lam from lam0 on
        if vertex == self.anchor_vertex and self.anchor is not None and (
                self.anchor_param is not None):  # the three are set and cleared together
            o, lam0 = self.anchor, self.anchor_param
        else:
            o, lam0 = p, Q(0)
        full = distance(o, target)
        max_param: Any = Q(1)
        if length_limit is not None and sign(lam0 + length_limit / full - 1) < 0:
            max_param = lam0 + length_limit / full
        self._stretches = []
        cands = self._candidates(o, target, vertex, lam0, max_param, self.on)
        bounds: list[tuple[Any, frozenset[int]]] = [(lam0, self.on), *cands]
        if not cands or not (cands[-1][0] is max_param or ends_at_vertex(
                cands[-1], max_param, vertex, self.segs) or sign(cands[-1][0] - max_param) == 0):
            bounds.append((max_param, frozenset()))
        events: list[WorldEvent] = []
        current = self.reading
        stop: tuple[Any, frozenset[int]] | None = None
        reason = ""
        truth_at: Any = None
        before_at = self.state_point  # where the reading before the next change holds
        key, self._piece_key = self._piece_key, None
        for i in range(len(bounds) - 1):
            (lo, lo_on), (hi, hi_on) = bounds[i], bounds[i + 1]
            if i == 0 and self.REUSE_PIECES and key is not None and cands and (
                    key[0] is o and key[1] == vertex and key[2] is lo and key[3] == hi_on
                    and hi_on and bounds[1] is cands[0] and not self._stretches):
                # the open piece the last move stopped in, walked on in the same direction
                # from the same anchor: its reading is the one the robot holds, taken at its
                # sample point (the same lo, the same next crossing — the same segments met
                # along the same line — so the same midpoint value): no second sweep
                mid, piece = self.state_point, self.reading
            else:
                mid = _point_at(o, target, (lo + hi) / 2)
                piece = self._read(mid)
            if _signature(piece) != _signature(current):
                events += self._classify(current, piece, self._exact_point(o, target, lo, lo_on),
                                         lo_on, before_at, mid)
                current = piece
                if i > 0:  # a change at the start is the turn itself: report it with the stop
                    stop, reason, truth_at = (lo, lo_on), "event", mid
                    self.sensed, before_at = (o, target, lo, hi), mid
                    if not self._stretches:
                        self._piece_key = (o, vertex, lo, hi_on)
                    break
            # the same gaps: keep the newest reading all the same (its order and collinear
            # groups are what the robot sees now; the signature leaves them out)
            current, before_at = piece, mid
        if stop is None:  # no event on the way: the move ends at max_param
            end_on = bounds[-1][1]
            stop = (max_param, end_on)
            end = self._exact_point(o, target, max_param, end_on)
            at_end: list[WorldEvent] = []
            if end_on:
                final = self._read(end)  # the end is a vertex (rational) or lies on a line
                touched = self._touched(final, end, end_on)
                if _signature(final) != _signature(current) or any(
                        self.gnt.nodes.get(w) is None or not self.gnt.nodes[w].primitive
                        for w in touched):
                    at_end = self._classify(current, final, end, end_on, before_at, end,
                                            touched)
                    current = final
                elif max_param == 1:
                    # reached a vertex with the same gaps: the robot's sensor state is now the
                    # vertex's own reading, whose cyclic order can differ from the last piece's
                    # (gaps on one ray through the vertex collapse into its collinear groups)
                    current = final
            events += at_end
            reached = max_param == 1
            reason = "reached" if reached else ("event" if at_end else "length")
            truth_at = end if (reached or not end_on) else None
            # the sensor state is the last piece's when the robot stops on a segment that
            # changes nothing; else the reading at the stop itself
            self.sensed = (o, target, bounds[-2][0], max_param) if (
                end_on and not at_end and not reached) else None
        self.state_point = before_at if self.sensed is not None else (
            self._exact_point(o, target, stop[0], stop[1]))
        stop_param, stop_on = stop
        # a stop inside a stretch the motion runs along (an inflection ray walked toward its
        # vertex, say) stays on that segment: provenance for the next move's first change
        stop_on = stop_on | {i for lo_s, hi_s, i in self._stretches
                             if sign(stop_param - lo_s) >= 0 and sign(hi_s - stop_param) >= 0}
        walked = full * (stop_param - lam0)
        if length_limit is not None:
            self.remaining = length_limit - walked
        here = self._exact_point(o, target, stop_param, stop_on)
        if self._vertex_at(stop_on) is not None or stop_param == 1:
            # a vertex: the position is rational again, and a new anchor starts there
            self.anchor = self.anchor_vertex = self.anchor_param = None
        else:
            self.anchor, self.anchor_vertex, self.anchor_param = o, vertex, stop_param
        self.position = here
        self.on = self._segs_through_rational(here) if self._is_rational(here) else stop_on
        self.reading = current
        self.segments.append(walked)
        self.path.append(here)
        truth = None
        if self.record_truth:
            # ground truth where the robot's sensor state is defined: at the stop when it is a
            # generic point or a vertex, else in the open piece it has just crossed into
            if truth_at is None:
                nxt = cands[cands.index(stop) + 1][0] if stop in cands and \
                    cands.index(stop) + 1 < len(cands) else max_param
                truth_at = _point_at(o, target, (stop_param + nxt) / 2)
            truth = self.truth(truth_at)
        self.trace.append(MoveRecord(cmd, p, vertex, here, reason, walked, tuple(events), truth))
        views = _event_views(events)
        return self.observe(reason, views)

    def _arrive_in_place(self, cmd: Command | None, vertex: int) -> Observation:
        """The robot already stands on the commanded vertex (it passed through it and the gap
        showed in the piece beyond): a move of length 0 that reaches it."""
        assert self.reading is not None
        self._piece_key = None
        here = self.street.polygon.vertices[vertex]
        final = self._read(here)
        touched = self._touched(final, here, self.on)
        events = self._classify(self.reading, final, here, self.on, self.state_point, here,
                                touched) if (
            _signature(final) != _signature(self.reading) or any(
                not self.gnt.nodes[w].primitive for w in touched if w in self.gnt.nodes)
        ) else []
        self.reading = final
        self.sensed = None
        self.state_point = here
        self.anchor = self.anchor_vertex = self.anchor_param = None
        self.segments.append(Q(0))
        self.path.append(here)
        truth = self.truth(here) if self.record_truth else None
        self.trace.append(MoveRecord(cmd, here, vertex, here, "reached", Q(0), tuple(events),
                                     truth))
        views = _event_views(events)
        return self.observe("reached", views)

    def _exact_point(self, o: Point, v: Point, lam: Scalar, on: frozenset[int]) -> Point:
        """The motion's point at ``lam``: the rational vertex itself when provenance says the
        robot is on one (so later tests there are rational), else the constructed point."""
        w = self._vertex_at(on)
        if w is not None:
            return self.street.polygon.vertices[w]
        return _point_at(o, v, lam)

    @staticmethod
    def _is_rational(q: Point) -> bool:
        return not any(is_real(c) for c in q)

    def unexplained(self) -> list[WorldEvent]:
        """Events no critical line explained (each makes the walk's claims undecided)."""
        return [e for r in self.trace for e in r.events if e.kind.startswith("unexplained")]

    def path_length(self) -> Scalar:
        return exact_sum(self.segments) if self.segments else Q(0)

    def at_target(self) -> bool:
        t = self.street.polygon.vertices[self.street.t]
        return self.position == t


_FOUR = {"appearance", "disappearance", "merge", "split"}


def _event_views(events: list[WorldEvent]) -> tuple[EventView, ...]:
    """What the robot is told of the events: the four kinds, handles only (an unexplained
    change still tells the robot what its sensor saw)."""
    out = []
    for e in events:
        kind = e.kind.removeprefix("unexplained-")
        if e.change is not None and kind in _FOUR:
            out.append(EventView(EventKind(kind), e.change.before, e.change.after, 0))
    return tuple(out)


def _signature(r: GapReading) -> tuple[Any, ...]:
    # the gaps and the target flag; the cyclic order's starting point is a convention of the
    # sensor and changes with no event, so it is left out
    return (frozenset((g.vertex, g.label.value) for g in r.gaps), bool(r.target_visible))
