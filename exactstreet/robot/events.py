"""The critical events of one straight motion, through the world's classifier.

Based on: docs/design.md sections 2.4, 2.5 and 2.7; B. Tovar, R. Murrieta-Cid, S. M. LaValle,
"Distance-optimal navigation in an unknown environment without sensing distances", IEEE T-RO
23(3), 2007, section III (the gap reading changes only where the robot crosses an inflection ray
— appearance, disappearance — or a bitangent complement — merge, split).  The model is written
out in ``docs/events.md``.

There is one event model in exactstreet, the world's (:mod:`exactstreet.robot.world`): the motion is
cut at every candidate parameter (a critical line, a target line or a vertex met), the readings
of consecutive open pieces are compared, and each change is classified by the segments the robot
stands on — known by provenance — and applied to the Gap Navigation Tree.  This module runs a
world from any start point along one straight motion, stopping at every event point and going
on (:meth:`~exactstreet.robot.world.World.walk_toward`), and records each event point with the
reading and the tree just after it: what ``exactstreet move`` prints.

Every point is exact: rational, or an :class:`~exactstreet.numbers.algebraic.Real` after a metric
step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..geometry.critical import CriticalLine
from ..geometry.kernel import Point, exact_div
from ..numbers.algebraic.constructions import distance
from ..numbers.rational import Q
from ..streets.street import Street
from .classify import WorldEvent
from .gaps import GapReading
from .gnt import GapNode
from .world import World

__all__ = ["EventPoint", "Motion", "motion_events", "param_for_length"]


@dataclass(frozen=True)
class EventPoint:
    """The events classified at one point of the motion, in order, with the reading of the
    open piece just after (at the end of the motion: the reading at the stop) and the tracked
    gaps then, in the reading's order (tree nodes: handle, label, primitive flag and, for a
    merged gap, the children a split would restore)."""

    point: Point
    events: tuple[WorldEvent, ...]
    reading_after: GapReading
    tree_after: tuple[GapNode, ...]


@dataclass(frozen=True)
class Motion:
    """The event points met by the motion from ``start`` toward vertex ``toward``, in order;
    ``start_reading`` and ``start_tree`` at the start, ``final_reading`` and ``final_tree`` at
    the stop ``end``; ``stop_reason`` ``"reached"`` or ``"length"``."""

    start: Point
    toward: int
    points: tuple[EventPoint, ...]
    start_reading: GapReading
    start_tree: tuple[GapNode, ...]
    end: Point
    stop_reason: str
    final_reading: GapReading
    final_tree: tuple[GapNode, ...]

    def events(self) -> list[tuple[EventPoint, WorldEvent]]:
        """Every event with its point, in order along the motion."""
        return [(ep, e) for ep in self.points for e in ep.events]


def param_for_length(p: Any, v: Any, d: Any, /) -> Any:
    """The parameter ``min(d / |v - p|, 1)`` of a metric step of Euclidean length ``d`` from
    ``p`` toward ``v`` (the robot stops at ``v`` if the step is longer).

    Based on: docs/design.md section 2.7.  Exact: a rational when ``|v - p|`` is, else a
    :class:`~exactstreet.numbers.algebraic.Real`.  Raises ``ValueError`` if ``d < 0`` or ``p == v``.
    Time: O(1) exact operations.

    >>> param_for_length((0, 0), (6, 8), 5), param_for_length((0, 0), (6, 8), 20)
    (mpq(1,2), mpq(1,1))
    >>> param_for_length((0, 0), (1, 1), 1) ** 2 == Q(1, 2)
    True
    """
    if d < 0:
        raise ValueError(f"a step length must be >= 0, got {d}")
    length = distance(p, v)
    if length == 0:
        raise ValueError("p equals v: the motion has no direction")
    lam = exact_div(d, length)
    return Q(1) if lam >= 1 else lam



# -- where a motion meets a segment (the cell test of tests/test_generic_points.py) ------


def _meet(p: Point, w: Point, max_param: Any, a: Point, b: Point
          ) -> tuple[str, Any, Any] | None:
    """How the motion ``p + lam*w``, ``lam`` in ``[0, max_param]``, meets the closed segment
    ``ab``: ``("cross", lam, lam)`` at one point, ``("along", lam0, lam1)`` when they overlap in
    a stretch (possibly a single point, ``lam0 == lam1``), or ``None``.

    Decided by signs of cross products only (no division before the answer is known)."""
    sa = w[0] * (a[1] - p[1]) - w[1] * (a[0] - p[0])
    sb = w[0] * (b[1] - p[1]) - w[1] * (b[0] - p[0])
    if (sa > 0 and sb > 0) or (sa < 0 and sb < 0):
        return None  # the segment lies strictly on one side of the motion's line
    ww = w[0] * w[0] + w[1] * w[1]
    if sa == 0 and sb == 0:
        # collinear: the parameters of a and b along the motion, clipped to [0, max_param]
        ta = exact_div((a[0] - p[0]) * w[0] + (a[1] - p[1]) * w[1], ww)
        tb = exact_div((b[0] - p[0]) * w[0] + (b[1] - p[1]) * w[1], ww)
        lo, hi = (ta, tb) if ta <= tb else (tb, ta)
        lo = lo if lo >= 0 else Q(0)
        hi = hi if hi <= max_param else max_param
        if lo > hi:
            return None
        return ("along", lo, hi)
    # the lines meet at one point; lam along the motion, inside the segment by the signs above
    ex, ey = b[0] - a[0], b[1] - a[1]
    den = w[0] * ey - w[1] * ex
    num = (a[0] - p[0]) * ey - (a[1] - p[1]) * ex
    if den < 0:
        den, num = -den, -num
    if num < 0 or num > max_param * den:
        return None
    lam = exact_div(num, den)
    return ("cross", lam, lam)


def motion_events(street: Street, p: Any, v: int, /, *, length: Any = None,
                  lines: Sequence[CriticalLine] | None = None) -> Motion:
    """The event points of the straight motion from ``p`` toward internal vertex ``v`` for the
    exact Euclidean ``length`` (``None``: until ``v``), classified by the world.

    Based on: Tovar, Murrieta-Cid and LaValle 2007, section III; docs/design.md sections 2.5 and
    2.7; the world's model (:mod:`exactstreet.robot.world`, ``docs/events.md``).

    ``p``: a rational point of the closed polygon or an internal vertex index; the tree starts
    from the reading there (every gap non-primitive).  ``lines``: the critical lines, if
    already computed.  Degenerate motions are handled by the world, exactly: a start on a
    critical line (its changes are the first event point, at ``p``), a motion through a vertex
    (the gap there disappears and reappears, primitive), along an edge or a critical line,
    several lines crossing at one point (one event point).  ``length == 0`` gives no event.

    Raises :class:`~exactstreet.errors.InputError` for a start outside the polygon, on ``v``,
    a ``v`` it does not see, or a negative length.  Time: per event point, one piece reading
    per candidate parameter crossed (O(n log n) each) after O(c) segment tests for ``c``
    critical lines.

    >>> from exactstreet.geometry.polygon import Polygon
    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> M = motion_events(Street(P, 5, 1), (3, 1), 5)  # through the reflex corner (2, 2)
    >>> [(ep.point, [(e.kind, e.vertices) for e in ep.events]) for ep in M.points]
    [((mpq(2,1), mpq(2,1)), [('disappearance', (3,)), ('appearance', (3,))])]
    >>> [(n.vertex, n.label, n.primitive) for n in M.final_tree], M.stop_reason
    ([(3, 'L', True)], 'reached')
    """
    points: list[EventPoint] = []
    world: World

    def record(m: Point, events: list[WorldEvent], after: GapReading) -> None:
        if events:
            tree = tuple(world.gnt.ordered([g.vertex for g in after.gaps]))  # type: ignore
            points.append(EventPoint(m, tuple(events), after, tree))

    world = World(street, start=p, record_truth=False, observer=record,
                  lines=list(lines) if lines is not None else [])
    assert world.reading is not None and world.gnt is not None

    def tree() -> tuple[GapNode, ...]:
        return tuple(world.gnt.ordered([g.vertex for g in world.reading.gaps]))  # type: ignore

    start, start_reading, start_tree = world.position, world.reading, tree()
    if length is not None and length == 0:
        return Motion(start, v, (), start_reading, start_tree, start, "length", start_reading,
                      start_tree)
    recs = world.walk_toward(v, length)
    reason = "reached" if world.position == street.polygon.vertices[v] else "length"
    del recs
    return Motion(start, v, tuple(points), start_reading, start_tree, world.position, reason,
                  world.reading, tree())
