"""Corrected statements (not the paper's; checked as their own properties).
"""

from __future__ import annotations

from ..numbers.algebraic.real import sign, to_decimal
from ..paper import DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT
from ..streets.street import Street
from .verdicts import Verdict, undecided_verdict
from .walks import Decision, WalkParams, recorded_walk

__all__ = [
    "CORRECTED",
    "det_ratio_additive",
]

# -- corrected statements (not the paper's; checked as their own properties) -------------------

#: Statements exactstreet checks where a claim of the paper fails (see proofs/README.md).
CORRECTED: dict[str, str] = {
    "det-ratio-9-additive": f"deterministic path <= {DETERMINISTIC_BOUND_TEXT} x shortest path "
                            "+ 2u x (number of funnels)",
}


def det_ratio_additive(street: Street, params: WalkParams | None = None, /) -> Decision:
    """``det-ratio-9-additive``: path <= 9 * shortest + 2 * u * F (F = funnels started).

    Why 2u: on a line, the zig-zag 1, 3, 6, 12, ... (units u) reaching a point at distance
    ``x < u`` behind its first move walks ``2u + x <= 9x + 2u``, and ``2u - 8x -> 2u`` as
    ``x -> 0``, so no smaller additive constant per funnel works; for ``x >= u`` the path is
    below ``9x`` (proofs/derivations/line_search.py).  That this carries over to streets, one
    term per funnel, is *tested, not proved*."""
    from dataclasses import replace

    from ..streets.street import decide_street

    claim = "det-ratio-9-additive"
    p = replace(params or WalkParams(), strategy="deterministic")
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, p)
    if not walk.reached:
        return Decision(undecided_verdict(claim, walk), walk)
    F = rec.policy.state().funnels
    bound = DETERMINISTIC_BOUND * walk.shortest_length + 2 * p.unit * F
    figures = {"path_length": to_decimal(walk.length, 15),
               "shortest_length": to_decimal(walk.shortest_length, 15),
               "funnels": str(F), "unit": str(p.unit), "bound": to_decimal(bound, 15)}
    if sign(walk.length - bound) <= 0:
        return Decision(Verdict(claim, "holds", f"path {figures['path_length']} <= "
                                f"{DETERMINISTIC_BOUND_TEXT} x "
                                f"{figures['shortest_length']} + 2u x {F}", figures), walk)
    return Decision(Verdict(claim, "refuted", f"path {figures['path_length']} > "
                            f"{DETERMINISTIC_BOUND_TEXT} x "
                            f"{figures['shortest_length']} + 2u x {F}", figures), walk)
