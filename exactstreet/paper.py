"""The paper's constants, in one home: the stage lengths of its strategy and the bounds it claims.

Based on: Tabatabaei and Ghodsi, *Randomized walking in streets*, section 3.1 ("A deterministic
strategy": ``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}`` for ``i >= 3``; the randomized strategy
scales every step of a funnel by ``2^eps``) and section 3.2 (the deterministic path "at most 9
times longer than shortest path"; the randomized strategy "coincides with Kao et al. strategy
to search a point on a line with ``r = 2``", whose competitive factor is ``1 + (1 + r)/ln r``,
the paper's "5.33").

Every part of the pipeline that states or uses one of these reads it here: the strategy's
default stage lengths (:mod:`exactstreet.policies`), the verdicts of ``det-ratio-9``,
``det-ratio-9-additive`` and ``rand-ratio-5.33-draw`` (:mod:`exactstreet.claims`), the
certified expectation of ``rand-ratio-5.33`` (:mod:`exactstreet.expectation`), the search's
margins (:mod:`exactstreet.search.objectives`) and the scale sweep of ``exactstreet walk``.  The
certificate checker shares no code with the pipeline and keeps its own copy;
``tests/test_paper.py`` checks that the two agree.

The claim ids (``det-ratio-9``, ``rand-ratio-5.33``) are names and keep the paper's figures.
Standard library only: a policy may read the stage lengths (``tests/test_layers.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

__all__ = [
    "DETERMINISTIC_BOUND",
    "DETERMINISTIC_BOUND_TEXT",
    "RANDOMIZED_BOUND_TEXT",
    "STAGE_A1",
    "STAGE_A2",
    "STAGE_RATIO",
    "randomized_bound",
    "stage_length",
]

#: ``a_1``: the first stage of a funnel walks one step ``u`` (times ``2^eps``).
STAGE_A1 = 1
#: ``a_2``: the second stage walks three.
STAGE_A2 = 3
#: ``a_i = STAGE_RATIO * a_{i-1}`` for ``i >= 3``: the doubling; also Kao, Reif and Tate's ``r``.
STAGE_RATIO = 2

#: The deterministic strategy's competitive ratio as the paper states it (claim ``det-ratio-9``).
DETERMINISTIC_BOUND = 9
#: ... as written in verdict figures and certificates.
DETERMINISTIC_BOUND_TEXT = str(DETERMINISTIC_BOUND)
#: The randomized strategy's expected ratio, ``1 + (1 + r)/ln r`` at ``r = STAGE_RATIO``, as
#: written in verdict figures and certificates (the value: :func:`randomized_bound`).
RANDOMIZED_BOUND_TEXT = "1 + 3/ln 2 (= 5.32808...)"


def stage_length(i: int, /) -> Fraction:
    """``a_i`` of the paper's strategy, in units of the step ``u`` (times ``2^eps``).

    Based on: the paper, section 3.1.  Time O(1) big-integer operations.

    >>> [int(stage_length(i)) for i in range(1, 6)]
    [1, 3, 6, 12, 24]
    """
    if i < 1:
        raise ValueError(f"stages start at 1, got {i}")
    if i == 1:
        return Fraction(STAGE_A1)
    return Fraction(STAGE_A2) * STAGE_RATIO ** (i - 2)


def randomized_bound(number: Callable[[int], Any], /) -> Any:
    """``1 + (1 + r)/ln r`` at ``r = STAGE_RATIO`` (``1 + 3/ln 2 = 5.32808...``), computed in
    the number type ``number`` built from an int, with a ``log()`` method — an enclosing ball
    for ``flint.arb`` at the caller's working precision.  The value is transcendental (``ln 2``
    is, by Lindemann), so no algebraic number equals it and rising precision always decides a
    comparison.

    >>> import flint
    >>> randomized_bound(flint.arb).contains(flint.arb("5.328085122666891"))
    True
    """
    r = number(STAGE_RATIO)
    return 1 + (1 + r) / r.log()
