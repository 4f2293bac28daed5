"""Proven float filters: correctly rounded conversion, the error bounds of docs/filters.md,
certified signs, and each polygon's cached float arrays.

Based on: docs/design.md section 4 and ``docs/filters.md`` (the proofs of the bounds; a summary
is in :mod:`exactstreet.geometry.filters`).  Every filtered predicate of this package
(:func:`exactstreet.geometry.kernel.orientation`,
:mod:`~exactstreet.geometry.simplicity_filtered`, :mod:`~exactstreet.geometry.filters`,
:mod:`~exactstreet.geometry.rayshoot`, :mod:`~exactstreet.geometry.triangulation`,
:mod:`~exactstreet.geometry.visibility`) trusts a float sign only through these bounds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..numbers.rational import Q

__all__ = [
    "FilterStats",
    "STATS",
    "orientation_filter",
]

#: ``64 u`` with ``u = 2**-53``: the orientation filter's bound is ``ORIENT_FACTOR * M**2``.
ORIENT_FACTOR = 2.0**-47
#: ``32 u``: the ray side / projection bound is ``RAY_FACTOR * D * M``.
RAY_FACTOR = 2.0**-48
#: ``64 u``: the same, widened so that one more rounding of ``value -+ bound`` stays outside.
RAY_FACTOR_WIDE = 2.0**-47
#: Range (R) of the proof: nonzero converted magnitudes must lie in ``[_LOW, _HIGH]``.
_LOW, _HIGH = 2.0**-250, 2.0**250

@dataclass
class FilterStats:
    """Counters of the work the filters did (for tests and benchmarks; not thread-safe)."""

    #: Candidate edge pairs that survived bounding-box pruning.
    bbox_pairs: int = 0
    #: Edge pairs the orientation filter could not certify disjoint (decided exactly).
    exact_pairs: int = 0
    #: Vertex turns (spike test) the filter could not certify non-collinear.
    exact_turns: int = 0
    #: Rays shot by the fast ray functions.
    rays: int = 0
    #: Vertex sides (w.r.t. a ray line) the filter could not certify (decided exactly).
    exact_sides: int = 0
    #: Edge hits evaluated exactly (candidates for the first hit).
    exact_hits: int = 0
    #: Calls handed to the exact reference because input is outside range (R).
    reference_fallbacks: int = 0

    def reset(self) -> None:
        for f in fields(self):
            setattr(self, f.name, 0)


#: Module-wide counters; reset with ``STATS.reset()``.
STATS = FilterStats()
# -- conversion --------------------------------------------------------------------------------


def float_above(q: Any) -> float:
    """A float certainly >= the rational ``q`` (the nearest float, one ulp up)."""
    return float(np.nextafter(to_float(Q(q)), np.inf))


def to_float(q: Any) -> float:
    """The double nearest to the rational ``q`` (CPython's ``int / int`` is correctly rounded).

    Raises ``OverflowError`` beyond the double range.
    """
    num, den = int(q.numerator), int(q.denominator)
    return num / den if den != 1 else float(num)


def in_range(f: float) -> bool:
    a = abs(f)
    return a == 0.0 or _LOW <= a <= _HIGH


def in_range_array(values: np.ndarray) -> np.ndarray:
    """Elementwise :func:`in_range` (``False`` for infinities and NaN), over a float array."""
    with np.errstate(invalid="ignore"):
        a = np.abs(values)
        return (a == 0.0) | ((a >= _LOW) & (a <= _HIGH))


def float_array(values: Sequence[Any]) -> np.ndarray | None:
    """Correctly rounded doubles of ``values``, or ``None`` when one is outside range (R)."""
    try:
        arr = np.array([to_float(v) for v in values], dtype=np.float64)
    except OverflowError:
        return None
    a = np.abs(arr)
    if not bool(np.all((a == 0.0) | ((a >= _LOW) & (a <= _HIGH)))):
        return None
    # a non-zero rational that rounds to 0.0 has underflowed: outside range (R) too
    if any(f == 0.0 and v != 0 for f, v in zip(arr.tolist(), values, strict=True)):
        return None
    return arr


def orientation_filter(ax: Any, ay: Any, bx: Any, by: Any, cx: Any, cy: Any) -> np.ndarray:
    """Certified signs of orientation determinants, vectorised over float arrays.

    Arguments are doubles (arrays or scalars) obtained by correctly rounded conversion of
    rationals within range (R).  Returns an ``int8`` array: ``+1``/``-1`` where the sign of
    ``(bx-ax)(cy-ay) - (by-ay)(cx-ax)`` is certified equal to that of the exact determinant of
    the rationals, ``0`` where it is not (the caller decides those exactly).  ``0`` is also the
    answer for an exactly zero determinant: the filter never claims collinearity.

    >>> orientation_filter(0.0, 0.0, 1.0, 0.0, 0.0, 1.0).tolist()
    [1]
    >>> orientation_filter(0.0, 0.0, 1.0, 1.0, 2.0, 2.0).tolist()
    [0]
    """
    ax, ay, bx, by, cx, cy = (np.atleast_1d(np.asarray(v, dtype=np.float64))
                              for v in (ax, ay, bx, by, cx, cy))
    det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    m = np.maximum.reduce([np.abs(v) for v in (ax, ay, bx, by, cx, cy)])
    return certified_sign(det, (m * m) * ORIENT_FACTOR)




def certified_sign(value: np.ndarray, bound: np.ndarray | float) -> np.ndarray:
    # |fl - exact| < bound is proven, so |fl| > bound fixes the exact sign; otherwise 0
    return ((value > bound).astype(np.int8) - (value < -bound).astype(np.int8))


def dyadic_parts(q: Any) -> tuple[int, int] | None:
    """``(k, e)`` with ``q = k * 2**e`` and ``k`` odd (``(0, 0)`` for zero), or ``None``."""
    num, den = int(q.numerator), int(q.denominator)
    if den & (den - 1):
        return None
    if num == 0:
        return (0, 0)
    low = (num & -num).bit_length() - 1
    return (num >> low, low - (den.bit_length() - 1))


def dyadic_span(values: Sequence[Any]) -> tuple[int, int] | None:
    """``(g, top)``: every value is an integer multiple of ``2**g`` and below ``2**top`` in
    magnitude (``g`` as large, ``top`` as small as the values allow), or ``None`` when a value
    is not dyadic.  All zero: ``(0, -1)``."""
    g: int | None = None
    top = -1
    for v in values:
        kd = dyadic_parts(v)
        if kd is None:
            return None
        k, e = kd
        if k:
            g = e if g is None else min(g, e)
            top = max(top, abs(k).bit_length() + e)
    return (0 if g is None else g), top


def dyadic_grid(values: Sequence[Any], bits: int) -> int | None:
    """The grid exponent ``g`` of the values when they all lie below ``2**(g + bits)``, else
    ``None`` (Lemma 3 of ``docs/filters.md``: on such grids the float evaluations are exact)."""
    sp = dyadic_span(values)
    if sp is None or sp[1] - sp[0] > bits:
        return None
    return sp[0]
