"""Exact planar predicates and constructions on rational and algebraic points.

Based on: the kernel/traits split of CGAL's Kernel_23 — algorithms reach geometry only through
the named predicates (which return enums or bools and never construct) and constructions (which
return exact rationals) of this module.  Every function is exact on rational input: no float is
used, so degenerate configurations (collinear points, touching segments) are decided, not guessed.

A point is a pair ``(x, y)`` of rationals (``Q`` of :mod:`exactstreet.numbers.rational`, or
``int``), or of real algebraic numbers (:class:`~exactstreet.numbers.algebraic.Real`: a robot
position after a metric step).

The orientation predicate is the one home of that decision for both kinds of point
(docs/architecture.md, "The kernel"): on rational points the exact determinant (gmpy2 makes it
cheaper than a per-call float filter; the proven float filters of ``docs/filters.md`` run in the
numpy batch paths); on a point with a ``Real`` coordinate the determinant is built from the
coordinates and its sign decided by :func:`exactstreet.numbers.algebraic.sign`, whose ball
arithmetic is the filter (balls first, exact where they cannot tell).
"""

from __future__ import annotations

from enum import IntEnum
from fractions import Fraction
from typing import Any

from ..numbers.rational import Q

__all__ = [
    "exact_div",
    "Orientation",
    "Point",
    "SegmentsRelation",
    "cross",
    "direction_in_closed_sweep",
    "dot",
    "lines_intersection",
    "on_segment",
    "orientation",
    "ray_segment_hit",
    "segments_relation",
    "squared_distance",
]

Point = tuple[Any, Any]


def exact_div(num: Any, den: Any, /) -> Any:
    """``num / den`` exactly: integers divide into a rational, never a float.

    Every function of the kernel is generic over exact ordered fields — rationals, and the
    algebraic numbers of :mod:`exactstreet.numbers.algebraic` for robot positions after metric steps
    — so divisions go through here rather than through ``Q(...)``.
    """
    if isinstance(num, int) and isinstance(den, int):
        return Q(num, den)
    return num / den


class Orientation(IntEnum):
    """Sign of the turn ``a -> b -> c``."""

    #: ``c`` lies to the right of the directed line ``a -> b``.
    CLOCKWISE = -1
    #: ``a``, ``b``, ``c`` lie on one line (or two of them coincide).
    COLLINEAR = 0
    #: ``c`` lies to the left of the directed line ``a -> b``.
    COUNTERCLOCKWISE = 1


class SegmentsRelation(IntEnum):
    """How two closed segments meet."""

    #: No common point.
    DISJOINT = 0
    #: Exactly one common point, which is an endpoint of at least one segment.
    TOUCH = 1
    #: Exactly one common point, interior to both segments.
    CROSS = 2
    #: Collinear with a common sub-segment of positive length.
    OVERLAP = 3


def cross(o: Point, a: Point, b: Point, /) -> Any:
    """Exact value of ``(a - o) x (b - o)``: twice the signed area of triangle ``o a b``.

    >>> cross((0, 0), (1, 0), (0, 1))
    1
    """
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def dot(o: Point, a: Point, b: Point, /) -> Any:
    """Exact value of ``(a - o) . (b - o)``.

    >>> dot((0, 0), (1, 2), (3, 4))
    11
    """
    return (a[0] - o[0]) * (b[0] - o[0]) + (a[1] - o[1]) * (b[1] - o[1])


def squared_distance(a: Point, b: Point, /) -> Any:
    """Exact squared Euclidean distance.

    >>> squared_distance((0, 0), (3, 4))
    25
    """
    dx, dy = b[0] - a[0], b[1] - a[1]
    return dx * dx + dy * dy


def orientation(a: Point, b: Point, c: Point, /) -> Orientation:
    """Exact orientation of the triple ``a, b, c`` (rational or algebraic coordinates).

    Rational points: the exact determinant (a per-call float filter costs more than it saves
    here, see the comment below).  A point with a ``Real`` coordinate:
    the exact sign of the same determinant through the algebraic sign decision.  The answer is
    an :class:`Orientation`, an ``IntEnum`` (``== 0``, ``> 0``, ``int(...)`` work as on a sign).

    Time: O(1).  Degenerate case: coinciding points are :attr:`Orientation.COLLINEAR`.

    >>> orientation((0, 0), (2, 0), (1, 1))
    <Orientation.COUNTERCLOCKWISE: 1>
    >>> orientation((0, 0), (2, 2), (1, 1))
    <Orientation.COLLINEAR: 0>
    """
    if not (type(a[0]) in _RATIONAL and type(a[1]) in _RATIONAL and type(b[0]) in _RATIONAL
            and type(b[1]) in _RATIONAL and type(c[0]) in _RATIONAL and type(c[1]) in _RATIONAL):
        # a Real coordinate: the algebraic sign decision, imported here so that a command on
        # rational input (``exactstreet check``) does not load flint and the algebraic package
        from ..numbers.algebraic import is_real, sign

        if any(is_real(x) for x in (*a, *b, *c)):
            return _ORIENTATIONS[sign(cross(a, b, c)) + 1]
    # rationals: the exact determinant itself.  A per-call float filter (Lemma 1 of
    # docs/filters.md, as CGAL's filtered predicates have) was measured here at 4x the cost of
    # the gmpy2 determinant on small rationals (6 vs 1.5 us; break-even near 64-bit
    # coordinates): the filters pay in the numpy batch paths, not per triple in Python
    # (docs/architecture.md, "The kernel")
    det = cross(a, b, c)
    return Orientation.COUNTERCLOCKWISE if det > 0 else (
        Orientation.CLOCKWISE if det < 0 else Orientation.COLLINEAR)


_ORIENTATIONS = (Orientation.CLOCKWISE, Orientation.COLLINEAR, Orientation.COUNTERCLOCKWISE)
#: The exact rational types of a coordinate (the kernel's ``Q``, ``Fraction``, ``int``): a
#: triple of these never needs the algebraic sign decision.
_RATIONAL = frozenset({int, Fraction, type(Q(0))})


def on_segment(p: Point, a: Point, b: Point, /) -> bool:
    """Whether ``p`` lies on the closed segment ``ab`` (``a == b`` allowed).

    >>> on_segment((1, 1), (0, 0), (2, 2)), on_segment((3, 3), (0, 0), (2, 2))
    (True, False)
    """
    if cross(a, b, p) != 0:
        return False
    return (min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))


def segments_relation(a: Point, b: Point, c: Point, d: Point, /) -> SegmentsRelation:
    """Exact relation of the closed segments ``ab`` and ``cd`` (both of positive length).

    Time: O(1).

    >>> segments_relation((0, 0), (2, 2), (0, 2), (2, 0)).name
    'CROSS'
    >>> segments_relation((0, 0), (2, 0), (2, 0), (3, 1)).name
    'TOUCH'
    >>> segments_relation((0, 0), (2, 0), (1, 0), (3, 0)).name
    'OVERLAP'
    """
    o1, o2 = orientation(a, b, c), orientation(a, b, d)
    o3, o4 = orientation(c, d, a), orientation(c, d, b)
    if o1 == o2 == Orientation.COLLINEAR:
        # all four on one line: compare projections on the dominant axis
        axis = 0 if a[0] != b[0] else 1
        lo1, hi1 = sorted((a[axis], b[axis]))
        lo2, hi2 = sorted((c[axis], d[axis]))
        lo, hi = max(lo1, lo2), min(hi1, hi2)
        if lo > hi:
            return SegmentsRelation.DISJOINT
        return SegmentsRelation.TOUCH if lo == hi else SegmentsRelation.OVERLAP
    if o1 * o2 > 0 or o3 * o4 > 0:
        return SegmentsRelation.DISJOINT
    if o1 * o2 < 0 and o3 * o4 < 0:
        return SegmentsRelation.CROSS
    # one orientation is zero and the segments are not collinear: an endpoint lies on the other
    # segment's line, and (sign test above) within it, so they meet at that endpoint
    return SegmentsRelation.TOUCH


def lines_intersection(a: Point, b: Point, c: Point, d: Point, /) -> Point:
    """The common point of the non-parallel lines ``ab`` and ``cd`` (exact construction).

    Raises ``ValueError`` when the lines are parallel.

    >>> lines_intersection((0, 0), (2, 2), (0, 2), (2, 0))
    (mpq(1,1), mpq(1,1))
    """
    den = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
    if den == 0:
        raise ValueError("parallel lines have no single intersection")
    lam = (c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])
    return _point_along(a, b, lam, den)


def _point_along(a: Point, b: Point, num: Any, den: Any) -> Point:
    # a + (num/den)(b - a) without building a fraction when the result is integral
    if num == 0:
        return a
    if num == den:
        return b
    t = exact_div(num, den)
    return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))


def ray_segment_hit(o: Point, d: Point, a: Point, b: Point, /) -> Any | None:
    """Parameter ``lam > 0`` where the ray ``o + lam*d`` crosses the segment ``ab`` at a single
    point, or ``None`` (no hit, or the ray is parallel to ``ab``: collinear contact is reported
    through the endpoints by the callers, which test vertices separately).

    ``d`` is a direction vector (not a point).  Time: O(1).

    >>> ray_segment_hit((0, 0), (1, 0), (2, -1), (2, 1))
    mpq(2,1)
    """
    ex, ey = b[0] - a[0], b[1] - a[1]
    den = d[0] * ey - d[1] * ex
    if den == 0:
        return None
    wx, wy = a[0] - o[0], a[1] - o[1]
    lam_num = wx * ey - wy * ex
    mu_num = wx * d[1] - wy * d[0]
    if den < 0:
        den, lam_num, mu_num = -den, -lam_num, -mu_num
    if lam_num <= 0 or mu_num < 0 or mu_num > den:
        return None
    return exact_div(lam_num, den)


def direction_in_closed_sweep(u: Point, v: Point, d: Point, /) -> bool:
    """Whether direction ``d`` lies in the closed angular sweep going counter-clockwise from
    direction ``u`` to direction ``v`` (all three non-zero vectors).

    The sweep from ``u`` to the same direction ``u`` is taken as the single direction ``u`` (a
    zero angle); a simple polygon never asks for it.  No angle is computed: only signs of cross
    products, so the answer is exact.

    >>> direction_in_closed_sweep((1, 0), (0, 1), (1, 1))
    True
    >>> direction_in_closed_sweep((1, 0), (0, 1), (-1, -1))
    False
    >>> direction_in_closed_sweep((0, 1), (1, 0), (-1, -1))  # a reflex sweep of 270 degrees
    True
    """
    o = (0, 0)
    c_uv = cross(o, u, v)
    if c_uv > 0:
        return cross(o, u, d) >= 0 and cross(o, d, v) >= 0
    if c_uv < 0:
        return not (cross(o, v, d) > 0 and cross(o, d, u) > 0)
    if dot(o, u, v) > 0:  # same direction: zero sweep
        return cross(o, u, d) == 0 and dot(o, u, d) > 0
    return cross(o, u, d) >= 0  # opposite directions: the half-plane left of u, closed
