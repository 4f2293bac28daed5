"""Decide one claim by its id: the explicit table of every claim's decider.

Based on: docs/design.md §3 (one entry point per claim id).  The claims read off one walk are
decided here from :mod:`exactstreet.claims.verdicts`; the others by the decider this table names:
``memoryless`` (:mod:`exactstreet.claims.memory`), ``lemma-angle``
(:mod:`exactstreet.claims.funnel_angle`) and ``rand-ratio-5.33``, the certified expectation
(:mod:`exactstreet.expectation`).  This module sits above both packages, so neither needs the
other to register itself: the table is the one place that knows every claim.
"""

from __future__ import annotations

from typing import Any

from .claims.funnel_angle import lemma_angle
from .claims.memory import memoryless
from .claims.verdicts import (
    CLAIMS,
    Verdict,
    check_claim_id,
    identify,
    ratio_at_most,
    target_behind,
    terminates,
    update_rules,
)
from .claims.walks import Decision, WalkParams, walk_for
from .paper import DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT
from .streets.street import Street

__all__ = ["CLAIMS", "DECIDERS", "check_claim_id", "decide"]


def _rand_ratio(street: Any, params: WalkParams, /) -> Decision:
    # imported when asked: the certified expectation is the one costly module of the table
    from .expectation.verdict import rand_ratio_decider

    return rand_ratio_decider(street, params)


#: The claims not read off one walk: claim id -> ``decider(street, params) -> Decision``.
DECIDERS: dict[str, Any] = {
    "memoryless": memoryless,
    "lemma-angle": lemma_angle,
    "rand-ratio-5.33": _rand_ratio,
}

def _street_check(street: Street, params: WalkParams) -> Decision:
    from .streets.street import decide_street
    from .streets.street_by_visibility import decide_street_by_visibility

    a, b = decide_street(street), decide_street_by_visibility(street)
    figures = {"components": str(a.street).lower(), "visibility": str(b.street).lower()}
    if a.street == b.street:
        return Decision(Verdict("street-check", "holds",
                                f"both methods say {'street' if a.street else 'not a street'}",
                                figures))
    return Decision(Verdict("street-check", "refuted",
                            f"components: {a.reason}; direct visibility: {b.reason}", figures))


def decide(street: Street, claim: str, params: WalkParams | None = None, /) -> Decision:
    """Decide ``claim`` (an id of :data:`CLAIMS`) on ``street`` walked as ``params`` say.

    Walk claims on a polygon that is not a street are ``undecided`` (the paper's claims are
    about streets only).  ``det-ratio-9`` always walks the deterministic strategy and
    ``update-rules`` the oracle reading, whatever ``params`` say of those two fields."""
    from dataclasses import replace

    from .streets.street import decide_street

    check_claim_id(claim)
    p = params or WalkParams()
    if claim == "street-check":
        return _street_check(street, p)
    if claim in DECIDERS:
        return DECIDERS[claim](street, p)
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    if claim == "det-ratio-9":
        p = replace(p, strategy="deterministic")
    if claim == "update-rules":
        p = replace(p, reading="oracle")
    if claim.startswith("identify-"):
        p = replace(p, reading=claim.removeprefix("identify-"))
    if claim in ("rand-ratio-5.33", "lemma-angle", "memoryless"):
        return Decision(Verdict(claim, "undecided",
                                f"claim {claim} is not decided on a single walk yet"))
    walk = walk_for(street, p)
    by_id = {
        "target-behind": target_behind,
        "update-rules": update_rules,
        "terminates": terminates,
        "det-ratio-9": lambda w: ratio_at_most(w, "det-ratio-9", DETERMINISTIC_BOUND,
                                               DETERMINISTIC_BOUND_TEXT),
    }
    if claim.startswith("identify-"):
        return Decision(identify(walk, p.reading), walk)
    return Decision(by_id[claim](walk), walk)
