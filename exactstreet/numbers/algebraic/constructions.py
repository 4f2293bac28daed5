"""Geometry-facing constructions on exact points: sums, distances, a point at a distance along
a direction and crossing parameters.

The orientation predicate is not here: :func:`exactstreet.geometry.kernel.orientation` is its
one home, for rational and algebraic points alike (it decides a ``Real`` determinant through
:func:`~.real.sign`).  These constructions stay in ``numbers/`` (issue 19 asked whether they
should move to the kernel): they build new numbers from coordinates (a square root of a sum of
squares, a quotient, a balanced sum) and decide nothing geometric, so they need only this
package's ``sqrt``, ``sign`` and ``as_number``; their one production caller,
:mod:`exactstreet.robot.world`, sits above both layers.  Moving them would only re-export them
from ``geometry/`` (the tests import them from here) without removing a hop from a robot step.
"""

from __future__ import annotations

from typing import Any

from ..rational import Q
from .real import Real, as_number, sign, sqrt

__all__ = [
    "crossing_parameter",
    "distance",
    "exact_sum",
    "length_sum",
    "point_toward",
]

# -- geometry-facing constructions -------------------------------------------------------------


def _point(p: Any, what: str) -> tuple[Any, Any]:
    try:
        x, y = p
    except (TypeError, ValueError):
        raise TypeError(f"{what}: expected a point (x, y), got {p!r}") from None
    return as_number(x, f"{what}[0]"), as_number(y, f"{what}[1]")


def exact_sum(values: Any, /) -> Any:
    """The exact sum of rationals and Reals, added as a balanced tree (depth O(log n), so
    balls lose little precision), rational terms first folded into one.

    >>> exact_sum([1, Q(1, 2), sqrt(2), sqrt(2)]) == Q(3, 2) + sqrt(8)
    True
    """
    rational: Any = Q(0)
    reals: list[Any] = []
    for i, value in enumerate(values):
        v = as_number(value, f"values[{i}]")
        if type(v) is Real:
            reals.append(v)
        else:
            rational += v
    while len(reals) > 1:
        reals = [reals[i] + reals[i + 1] if i + 1 < len(reals) else reals[i]
                 for i in range(0, len(reals), 2)]
    return rational + reals[0] if reals else rational


def distance(p: Any, q: Any, /) -> Any:
    """Exact Euclidean distance (a rational when the squared distance is a rational square).

    >>> distance((0, 0), (3, 4)), distance((0, 0), (1, 1)) == sqrt(2)
    (mpq(5,1), True)
    """
    px, py = _point(p, "p")
    qx, qy = _point(q, "q")
    dx, dy = qx - px, qy - py
    return sqrt(dx * dx + dy * dy)


def length_sum(points: Any, /) -> Any:
    """Exact length of the polygonal path through ``points`` (a sum of square roots; 0 for fewer
    than two points), summed by :func:`exact_sum`.

    Based on: docs/design.md section 2.9 (a shortest path is a vertex chain; its length is a sum of
    square roots).  Time: O(n) constructions.

    >>> length_sum([(0, 0), (3, 4), (3, 5)])
    mpq(6,1)
    >>> length_sum([(0, 0), (1, 1), (2, 0)]) == 2 * sqrt(2)
    True
    """
    pts = [_point(p, f"points[{i}]") for i, p in enumerate(points)]
    return exact_sum(distance(pts[i], pts[i + 1]) for i in range(len(pts) - 1))


def point_toward(p: Any, v: Any, d: Any, /) -> tuple[Any, Any]:
    """The point at Euclidean distance ``d`` from ``p`` on the ray from ``p`` through ``v``:
    ``p + d*(v - p)/|v - p|``.

    Based on: docs/design.md section 2.7 (a metric step of length ``d`` toward a vertex).  No
    clipping: ``d > |v - p|`` lands beyond ``v``.  ``d == 0`` returns ``p``.  Raises
    ``ValueError`` if ``p == v`` (no direction) or ``d < 0`` (both decided exactly).
    ``distance(p, point_toward(p, v, d)) == d`` holds exactly.

    >>> point_toward((0, 0), (6, 8), 5)
    (mpq(3,1), mpq(4,1))
    >>> x, y = point_toward((0, 0), (1, 1), 1)
    >>> x == y == sqrt(2) / 2
    True
    """
    px, py = _point(p, "p")
    vx, vy = _point(v, "v")
    dd = as_number(d, "d")
    s = sign(dd)
    if s < 0:
        raise ValueError(f"point_toward: negative length {dd}")
    dx, dy = vx - px, vy - py
    n2 = dx * dx + dy * dy
    if sign(n2) == 0:
        raise ValueError("point_toward: p equals v, there is no direction")
    if s == 0:
        return px, py
    f = dd / sqrt(n2)
    return px + f * dx, py + f * dy


def crossing_parameter(p: Any, v: Any, a: Any, b: Any, /) -> Any | None:
    """The parameter ``lam`` where the motion ``p + lam*(v - p)`` meets the line through
    ``a != b``, or ``None`` when the motion is parallel to that line (including motion along
    it).  Any real ``lam`` is returned (negative: behind ``p``; above 1: beyond ``v``).

    Based on: docs/design.md section 2.5 (events along a motion segment are crossings of critical
    lines).  Time: O(1) constructions and one exact sign.  Raises ``ValueError`` if ``p == v``
    or ``a == b``.

    >>> crossing_parameter((0, 0), (2, 0), (1, -1), (1, 5))
    mpq(1,2)
    >>> crossing_parameter((0, 0), (2, 0), (0, 1), (1, 1)) is None
    True
    """
    px, py = _point(p, "p")
    vx, vy = _point(v, "v")
    ax, ay = _point(a, "a")
    bx, by = _point(b, "b")
    wx, wy = vx - px, vy - py
    ex, ey = bx - ax, by - ay
    if sign(wx * wx + wy * wy) == 0:
        raise ValueError("crossing_parameter: p equals v, the motion has no direction")
    if sign(ex * ex + ey * ey) == 0:
        raise ValueError("crossing_parameter: a equals b, there is no line")
    # p + lam*w lies on the line iff cross(e, p + lam*w - a) = 0
    den = ex * wy - ey * wx
    if sign(den) == 0:
        return None
    return (ex * (ay - py) - ey * (ax - px)) / den
