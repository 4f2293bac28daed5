"""The filtered, vectorised simplicity test (the fast path of
:func:`exactstreet.geometry.simplicity.find_simplicity_violation`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .floats import ORIENT_FACTOR, STATS, certified_sign, float_array, orientation_filter
from .kernel import Point, SegmentsRelation, segments_relation
from .simplicity import (
    adjacent_violation,
    describe_violation,
    find_simplicity_violation,
)

__all__ = [
    "find_simplicity_violation_fast",
]

#: Candidate edge pairs handled per numpy block in the simplicity test.
_PAIR_BLOCK = 1 << 20
# -- simplicity ---------------------------------------------------------------------------------


def _candidate_blocks(lo: np.ndarray, hi: np.ndarray):
    """Yield blocks ``(I, J)`` of index pairs ``I != J`` whose closed intervals ``[lo, hi]``
    intersect, each unordered pair once (sort by ``lo``, then a searchsorted sweep)."""
    n = len(lo)
    order = np.argsort(lo, kind="stable")
    slo, shi = lo[order], hi[order]
    end = np.searchsorted(slo, shi, side="right")
    cnt = end - np.arange(n) - 1
    csum = np.cumsum(cnt)
    start = 0
    while start < n:
        # the largest stop with at most _PAIR_BLOCK pairs in [start, stop), at least one position
        base = int(csum[start - 1]) if start else 0
        stop = int(np.searchsorted(csum, base + _PAIR_BLOCK, side="right"))
        stop = min(max(stop, start + 1), n)
        c = cnt[start:stop]
        tot = int(c.sum())
        if tot:
            pos = np.repeat(np.arange(start, stop), c)
            first = np.repeat(np.cumsum(c) - c, c)
            other = pos + 1 + (np.arange(tot) - first)
            yield order[pos], order[other]
        start = stop


def _pair_count(lo: np.ndarray, hi: np.ndarray) -> int:
    slo = np.sort(lo)
    return int((np.searchsorted(slo, hi, side="right")
                - np.searchsorted(slo, lo, side="left")).sum())


def find_simplicity_violation_fast(pts: Sequence[Point]) -> tuple[str, tuple[int, ...]] | None:
    """The reason the closed chain ``pts`` is not simple, with the edges at fault, or ``None``.

    Same contract and the same verdict as
    :func:`exactstreet.geometry.polygon.find_simplicity_violation` (the O(n^2) exact reference):
    ``pts`` holds at least 3 pairwise distinct rational points, not all collinear.  A spike is found
    first, and it is the reference's spike (the lowest vertex index).  Among several violating
    edge pairs the one reported may differ from the reference's, but it does violate: every
    report comes from the exact kernel.

    Method: candidate pairs by bounding-box overlap (sort-and-sweep along the axis with fewer
    overlaps, in numpy blocks; exact, because rounding to nearest is monotone), then a float
    orientation filter with a proven error bound certifies most pairs disjoint; the rest go to
    :func:`~exactstreet.geometry.kernel.segments_relation`.  Input outside range (R) of
    ``docs/filters.md`` goes to the reference.

    Time: O(n log n + K) numpy work for K bounding-box overlaps (O(n^2) in the worst case),
    plus exact work on the pairs the filter cannot certify.

    >>> find_simplicity_violation_fast([(0, 0), (2, 0), (2, 2), (0, 2)]) is None
    True
    >>> find_simplicity_violation_fast([(0, 0), (2, 2), (2, 0), (0, 2)])[1]
    (0, 2)
    """
    n = len(pts)
    xs = float_array([p[0] for p in pts])
    ys = float_array([p[1] for p in pts])
    if xs is None or ys is None:
        STATS.reference_fallbacks += 1
        return find_simplicity_violation(pts)
    mv = np.maximum(np.abs(xs), np.abs(ys))

    # spikes: a fold-back needs a zero turn at the vertex, which the filter never certifies
    prev = np.roll(np.arange(n), 1)
    nxt = np.roll(np.arange(n), -1)
    turn = orientation_filter(xs, ys, xs[prev], ys[prev], xs[nxt], ys[nxt])
    unsure = np.flatnonzero(turn == 0)
    STATS.exact_turns += len(unsure)
    for k in unsure.tolist():
        msg = adjacent_violation(pts, k)
        if msg:
            return msg, ((k - 1) % n, k)

    bx, by = xs[nxt], ys[nxt]
    ex, ey = bx - xs, by - ys  # the first roundings of the determinant, shared by all pairs
    xlo, xhi = np.minimum(xs, bx), np.maximum(xs, bx)
    ylo, yhi = np.minimum(ys, by), np.maximum(ys, by)
    me = np.maximum(mv, mv[nxt])
    if _pair_count(ylo, yhi) < _pair_count(xlo, xhi):
        xlo, xhi, ylo, yhi = ylo, yhi, xlo, xhi

    for ii, jj in _candidate_blocks(xlo, xhi):
        gap = np.abs(ii - jj)
        keep = (ylo[ii] <= yhi[jj]) & (ylo[jj] <= yhi[ii]) & (gap != 1) & (gap != n - 1)
        ii, jj = ii[keep], jj[keep]
        if not len(ii):
            continue
        STATS.bbox_pairs += len(ii)
        m = np.maximum(me[ii], me[jj])
        bound = (m * m) * ORIENT_FACTOR
        # Lemma (docs/filters.md): if both ends of one segment are certified strictly on one
        # side of the other's line, the exact relation is DISJOINT
        ax, ay, exi, eyi = xs[ii], ys[ii], ex[ii], ey[ii]
        o1 = certified_sign(exi * (ys[jj] - ay) - eyi * (xs[jj] - ax), bound)
        o2 = certified_sign(exi * (by[jj] - ay) - eyi * (bx[jj] - ax), bound)
        rest = (o1 * o2) <= 0
        ii, jj, bound = ii[rest], jj[rest], bound[rest]
        if not len(ii):
            continue
        cx, cy, exj, eyj = xs[jj], ys[jj], ex[jj], ey[jj]
        o3 = certified_sign(exj * (ys[ii] - cy) - eyj * (xs[ii] - cx), bound)
        o4 = certified_sign(exj * (by[ii] - cy) - eyj * (bx[ii] - cx), bound)
        rest = (o3 * o4) <= 0
        ii, jj = ii[rest], jj[rest]
        if not len(ii):
            continue
        lo, hi = np.minimum(ii, jj), np.maximum(ii, jj)
        for i, j in sorted(zip(lo.tolist(), hi.tolist(), strict=True)):
            STATS.exact_pairs += 1
            kind = segments_relation(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
            if kind != SegmentsRelation.DISJOINT:
                return describe_violation(kind, i, j, pts), (i, j)
    return None
