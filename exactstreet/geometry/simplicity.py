"""Whether a closed chain of points bounds a simple polygon, and messages that name the fault.

Based on: docs/design.md §2.2.  Exact predicates of :mod:`exactstreet.geometry.kernel` on every
pair of edges (the reference method); :mod:`exactstreet.geometry.polygon` validates with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..numbers.rational import Q, rational_to_str
from .kernel import (
    Point,
    SegmentsRelation,
    cross,
    dot,
    on_segment,
    segments_relation,
)

__all__ = [
    "find_simplicity_violation",
    "format_point",
]

def format_point(p: Point) -> str:
    """Exact text ``(x, y)`` of a point, for messages."""
    return f"({_num_str(p[0])}, {_num_str(p[1])})"


def _num_str(x: Any) -> str:
    if isinstance(x, int) or type(x) is Q:
        return rational_to_str(Q(x))
    return str(x)  # an algebraic number prints its own exact form


def describe_violation(kind: SegmentsRelation, i: int, j: int, pts: Sequence[Point]) -> str:
    n = len(pts)
    ai, bi, aj, bj = pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]
    if kind == SegmentsRelation.OVERLAP:
        return f"edges {i} and {j} overlap (self-touching)"
    if kind == SegmentsRelation.CROSS:
        from .kernel import lines_intersection

        x = lines_intersection(ai, bi, aj, bj)
        return f"edges {i} and {j} cross at {format_point(x)} (self-intersection)"
    for v, seg, idx in ((i, (aj, bj), j), ((i + 1) % n, (aj, bj), j),
                        (j, (ai, bi), i), ((j + 1) % n, (ai, bi), i)):
        if on_segment(pts[v], *seg):
            return f"vertex {v} {format_point(pts[v])} touches edge {idx} (self-touching)"
    return f"edges {i} and {j} touch (self-touching)"  # pragma: no cover - unreachable


def adjacent_violation(pts: Sequence[Point], k: int) -> str | None:
    """At vertex ``k``: do its two edges fold back onto each other (a spike)?"""
    n = len(pts)
    u, w, v = pts[k - 1], pts[k], pts[(k + 1) % n]
    if cross(w, u, v) == 0 and dot(w, u, v) > 0:
        return (f"vertex {k} {format_point(w)} is a spike: edges {(k - 1) % n} and {k} "
                "overlap (self-touching)")
    return None


def find_simplicity_violation(pts: Sequence[Point]) -> tuple[str, tuple[int, ...]] | None:
    """The first reason the closed chain ``pts`` is not simple, with the edges at fault, or
    ``None``.  Reference method: every pair of edges, exact predicates, O(n^2).

    Assumes at least 3 pairwise distinct points.
    """
    n = len(pts)
    for k in range(n):
        msg = adjacent_violation(pts, k)
        if msg:
            return msg, ((k - 1) % n, k)
    for i in range(n):
        ai, bi = pts[i], pts[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # adjacent through vertex 0
            kind = segments_relation(ai, bi, pts[j], pts[(j + 1) % n])
            if kind != SegmentsRelation.DISJOINT:
                return describe_violation(kind, i, j, pts), (i, j)
    return None
