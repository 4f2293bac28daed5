"""Shared timing for the benchmark scripts: the median wall time of repeated calls.

Timings are floats: measurements, not geometry.  This machine is noisy (2 cores), so every
script quotes medians over repeats and ratios against a baseline timed in the same run.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from typing import Any


def median_time(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """The median of ``repeats`` timings of ``fn()`` in seconds, and the last result."""
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def fitted_exponent(points: list[tuple[int, float]]) -> float | None:
    """The least-squares slope of log t against log n (``None`` below two sizes)."""
    if len(points) < 2:
        return None
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx if sxx else None
