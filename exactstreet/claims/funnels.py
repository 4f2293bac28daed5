"""The funnels of a recorded walk, and the line search a funnel is compared with.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..numbers.algebraic.real import sign
from ..numbers.scalar import Rational, Scalar, ScalarPoint
from ..paper import STAGE_A1, STAGE_A2, STAGE_RATIO
from ..robot.simulate import Walk
from .walks import Recorder, WalkParams

__all__ = [
    "FunnelRun",
    "funnel_runs",
    "line_search_length",
]

# -- funnels of a recorded walk --------------------------------------------------------------


@dataclass(frozen=True)
class FunnelRun:
    """One funnel of a walk: the moves ``first..last`` (indices into ``walk.steps``) made while
    it ran, where it started and where it ended (the critical point, or ``t``), the path walked
    in it, the side of its last stage and its step factor (``u`` times ``2^eps``)."""

    index: int
    first: int
    last: int
    start: ScalarPoint
    end: ScalarPoint
    length: Scalar
    last_side_is_first: bool
    factor: Scalar


def funnel_runs(walk: Walk, rec: Recorder, params: WalkParams, /) -> list[FunnelRun]:
    """The funnels of a recorded walk, from the policy's states (which move ran in which
    funnel, and at which stage).  Time O(moves)."""
    from ..numbers.algebraic.real import pow2

    runs: list[FunnelRun] = []
    cur: list[int] = []
    key = None

    def close() -> None:
        if not cur:
            return
        i0, i1 = cur[0], cur[-1]
        f = rec.records[i0][1].funnel
        last = rec.records[i1][1].funnel
        assert f is not None and last is not None  # cur holds the moves of a running funnel
        if f.factor is not None:
            factor = params.unit * f.factor
        else:
            factor = params.unit * pow2(f.eps) if f.eps else params.unit
        length = sum((walk.steps[i].record.length for i in cur), 0)
        runs.append(FunnelRun(len(runs), i0, i1, walk.steps[i0].record.start,
                              walk.steps[i1].record.stop, length, last.stage % 2 == 1, factor))
        cur.clear()

    for i in range(len(walk.steps)):
        st = rec.records[i][1] if i < len(rec.records) else None
        f = None if st is None else st.funnel
        k = None if st is None or f is None else st.funnels
        if f is None or k != key:
            close()
        if f is not None:
            cur.append(i)
        key = k
    close()
    return runs


def line_search_length(x: Scalar, on_first_side: bool, factor: Scalar, /, *,
                       a1: Rational = STAGE_A1, a2: Rational = STAGE_A2,
                       ratio: Rational = STAGE_RATIO) -> Scalar:
    """Length of the paper's zig-zag on a line (opening angle pi) until it reaches the point at
    distance ``x > 0`` on the first side (``on_first_side``) or the other one: stage ``i`` walks
    ``factor * a_i`` (``a_1``, ``a_2``, ``a_i = ratio * a_{i-1}``), odd stages toward the first
    side.  Exact (:func:`~exactstreet.numbers.algebraic.sign`).  Based on: Baeza-Yates, Culberson
    and Rawlins' doubling walk, as the proof of the paper's Theorem 2 uses it."""
    pos: Scalar = 0
    walked: Scalar = 0
    i = 1
    target = x if on_first_side else -x
    while True:
        step = factor * (a1 if i == 1 else a2 * ratio ** (i - 2))
        d = 1 if i % 2 == 1 else -1
        ahead = d * (target - pos)
        if sign(ahead) >= 0 and sign(ahead - step) <= 0:
            return walked + ahead
        walked, pos, i = walked + step, pos + d * step, i + 1


def point_distance(p: Any, q: Any) -> Any:
    from ..numbers.algebraic.real import sqrt

    return sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2)
