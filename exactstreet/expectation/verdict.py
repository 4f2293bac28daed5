"""Claim ``rand-ratio-5.33`` from the certified expectation (the decider
:data:`exactstreet.registry.DECIDERS` names).
"""

from __future__ import annotations

from typing import Any

from ..claims.verdicts import Verdict
from ..claims.walks import Decision, WalkParams
from ..numbers.rational import Q
from ..streets.street import Street, decide_street
from .enclosures import compare_enclosure
from .runs import expected_ratio

__all__ = [
    "rand_ratio_decider",
]

def rand_ratio_decider(street: Street, params: WalkParams, /) -> Decision:
    """Claim ``rand-ratio-5.33`` from the enclosure: refine only until it is decided (the
    enclosure's ends on one side of ``1 + 3/ln 2``), down to ``tol = 1e-9``; a box with no
    proved upper end stops the refinement (``undecided``, with the proved conditional bound).
    Time: the initial subdivision always runs (one exact walk per box: minutes on ``funnel``,
    one walk on a street without funnel)."""
    if not decide_street(street).street:
        return Decision(Verdict("rand-ratio-5.33", "undecided",
                                "the polygon is not a street for (s, t)"))

    def decided(lo: Any, hi: Any) -> bool:
        # an unbounded box cannot be narrowed by refining the others: stop there too
        return hi is None or compare_enclosure(lo, hi) != "undecided"

    # the old subdivision (renewal=False, range_split=False): the decision's expectation goes
    # into certificates, whose checker re-derives taylor, exact and forked pieces only
    # (docs/expect.md sections 10, 11)
    e = expected_ratio(street, reading=params.reading, unit=params.unit, tol=Q(1, 10**9),
                       max_moves=params.max_moves, stop=decided, arrival=params.arrival,
                       renewal=False, range_split=False)
    return Decision(e.verdict(), expectation=e)
