"""The gap sensor: the depth discontinuities a point robot sees, labelled and in angular order.

Based on: docs/design.md section 2.3; B. Tovar, L. Guilamo, S. M. LaValle, "Gap Navigation Trees:
minimal representation for visibility-based tasks", WAFR 2004 (gaps as depth discontinuities,
``L``/``R`` labels); Tabatabaei and Ghodsi, section 2.1 (the sensing model of the paper).

A **gap** at ``p`` is a reflex vertex ``v != p`` that ``p`` sees (closed visibility) such that the
ray from ``p`` through ``v`` continues past ``v`` inside the closed polygon.  For such a vertex the
boundary at ``v`` continues on one side of the line ``pv`` only (an edge of ``v`` lying along that
line counts as on neither side): the exterior wedge at ``v`` is narrower than pi and contains
neither the direction back to ``p`` nor the direction onward, so it lies in one closed half-plane.
On that side the depth drops to ``|pv|``; on the other side it stays beyond ``v`` — the depth jump
has positive size.  Label ``L`` iff ``v``'s edges (the hidden part) lie to the left of the ray
``p -> v``: in a counter-clockwise scan the depth jumps from far to near.

Degenerate positions, decided exactly:

* ``p`` on an **inflection ray** of ``v`` (on the line of an edge ``v w``, with ``v`` between
  ``p`` and ``w``): the ray from ``p`` runs along ``v w`` (grazing, so inside the closed polygon)
  and the jump is still of positive size, at least ``|vw|``.  So ``v`` **is** a gap there; the
  gap exists on the closed side of the inflection ray and vanishes only strictly beyond it.
* several reflex vertices on one ray from ``p`` (``p`` on a **bitangent** line): each one that
  satisfies the definition is a gap; they share one angular position, are listed by increasing
  distance and carry ``collinear=True`` (a same-side pair has one label, a separating pair an
  ``L`` and an ``R``).  Their windows end at the same exit point.
* ``p`` on the boundary: directions are those of the closed cone into the polygon at ``p``; the
  neighbours of a vertex ``p`` and the endpoints of an edge through ``p`` can be gaps (seen along
  an edge).  A vertex ``p`` itself is never a gap of ``p``.

Order: **interior** ``p`` — cyclic, counter-clockwise, starting at the direction of the positive
``x``-axis (included); **boundary** ``p`` — linear, counter-clockwise from the direction of the
polygon edge leaving ``p`` (for ``p`` inside edge ``k``: towards vertex ``k + 1``) to the direction
of the edge arriving at ``p`` (towards vertex ``k``).  The positive ``x``-axis start is a
convention of this module; only the cyclic order is geometric.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from ..geometry.kernel import Point
from ..geometry.polygon import Location, Polygon
from ..geometry.visibility import Side, exact_point, is_visible, visible_between, windows_at

__all__ = ["Gap", "GapLabel", "GapReading", "read_gaps", "sense_gaps", "target_visible"]


class GapLabel(StrEnum):
    """Which side of the ray ``p -> v`` the hidden part behind a gap lies on."""

    #: Hidden part to the left (counter-clockwise scan: far-to-near jump).
    L = "L"
    #: Hidden part to the right (counter-clockwise scan: near-to-far jump).
    R = "R"


@dataclass(frozen=True, slots=True)
class Gap:
    """One gap: reflex vertex ``vertex`` (internal index) at ``point``, its label, and its window
    from ``point`` to the exit of the ray from the sensing point through it.

    ``ray`` numbers the distinct angular positions of the reading from 0; gaps with the same
    ``ray`` are collinear with the sensing point, and then ``collinear`` is true for each."""

    vertex: int
    point: Point
    label: GapLabel
    window: tuple[Point, Point]
    ray: int
    collinear: bool


@dataclass(frozen=True)
class GapReading:
    """What the gap sensor reports at ``point`` (ground-truth coordinates included; the policy
    layer strips them).  ``cyclic`` is true for an interior point (the order wraps around)."""

    point: Point
    location: Location
    cyclic: bool
    gaps: tuple[Gap, ...]
    #: Whether the target is visible, when one was given to :func:`sense_gaps`.
    target_visible: bool | None = None

    def labels(self) -> str:
        """The labels in order, e.g. ``"LRR"`` (collinear gaps are not marked)."""
        return "".join(g.label.value for g in self.gaps)


def sense_gaps(polygon: Polygon, p: Any, /, *, target: Any = None) -> GapReading:
    """The gaps seen from ``p``, in exact angular order, with labels and windows.

    Based on: docs/design.md section 2.3 and the module docstring (definition, degenerate positions,
    order).  Time: O(n log n), one rotational sweep (:func:`~exactstreet.geometry.visibility.
    windows_of`), plus O(n) for the target test.

    ``p`` is any exact point of the closed polygon (rational or
    :class:`~exactstreet.numbers.algebraic.Real` coordinates, e.g. after a metric step);
    :class:`~exactstreet.errors.InputError` names it (or the target) when it lies outside.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> R = sense_gaps(P, (3, 1), target=(1, 3))
    >>> [(tuple(int(c) for c in g.point), g.label.value) for g in R.gaps], R.target_visible
    ([((2, 2), 'R')], True)
    >>> sense_gaps(P, (1, 3)).labels()  # from the other arm the same corner hides to the left
    'L'
    >>> sense_gaps(P, (1, 1)).gaps  # (1, 1) sees the whole L-shape
    ()
    >>> [g.label.value for g in sense_gaps(P, (0, 2)).gaps]  # on the inflection ray of (2, 2)
    ['L']
    """
    # the boundary: input is parsed here, once; the walk loop calls read_gaps with exact points
    q = exact_point(p, "q")
    return read_gaps(polygon, q, target=None if target is None else exact_point(target, "q"))


def read_gaps(polygon: Polygon, q: Point, /, *, target: Point | None = None) -> GapReading:
    """:func:`sense_gaps` at a point the program computed (the robot's position: rational or
    ``Real`` coordinates) and an exact target: no input parsing.  What ``World`` reads at every
    stop of the walk loop.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> R = read_gaps(P, P.vertices[1], target=P.vertices[4])  # from (4, 0), t = (2, 4)
    >>> R.labels(), R.target_visible
    ('R', False)
    """
    q, location, windows = windows_at(polygon, q)
    gaps: list[Gap] = []
    ray_of: list[Any] = []
    for w in windows:
        label = GapLabel.L if w.side == Side.LEFT else GapLabel.R
        d = (w.point[0] - q[0], w.point[1] - q[1])
        # windows come grouped by direction: compare with the previous one only
        same = bool(ray_of) and ray_of[-1][0] * d[1] - ray_of[-1][1] * d[0] == 0 and (
            ray_of[-1][0] * d[0] + ray_of[-1][1] * d[1] > 0)
        if not same:
            ray_of.append(d)
        gaps.append(Gap(w.vertex, w.point, label, (w.point, w.exit), len(ray_of) - 1, False))
    counts: dict[int, int] = {}
    for g in gaps:
        counts[g.ray] = counts.get(g.ray, 0) + 1
    gaps = [Gap(g.vertex, g.point, g.label, g.window, g.ray, counts[g.ray] > 1) for g in gaps]
    seen = None if target is None else visible_between(polygon, q, target)
    return GapReading(q, location, location == Location.INTERIOR, tuple(gaps), seen)


def target_visible(polygon: Polygon, p: Any, t: Any, /) -> bool:
    """Whether the robot at ``p`` sees the target ``t`` (closed visibility; O(n)).

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> target_visible(P, (3, 1), (1, 3)), target_visible(P, (3, 1), (1, 4))
    (True, False)
    """
    return is_visible(polygon, p, t)
