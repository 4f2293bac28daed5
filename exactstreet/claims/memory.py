"""Claim ``memoryless`` (paper abstract and section 2.3: "without memorizing any portion of the
scene").
"""

from __future__ import annotations

from ..streets.street import Street
from .verdicts import Verdict
from .walks import Decision, WalkParams, recorded_walk

__all__ = [
    "memoryless",
]

# -- memoryless (paper abstract and section 2.3: "without memorizing any portion of the scene") --


def memoryless(street: Street, params: WalkParams, /) -> Decision:
    """Claim ``memoryless`` on the walk ``params`` describe.

    Checked at every observation of the walk: a fresh policy built with the same parameters and
    ``restore``-d to the original's ``state()`` (``g_l``, ``g_r``, the running funnel's stage,
    ``eps`` and side, the funnel count and the RNG state — nothing else) answers with the same
    command, or raises the same exception, ends in the same state, and holds no instance
    attribute that differs from the original's (the write-only diagnostic ``log`` aside).  So
    every decision is a function of the observation and that state.  Time: twice the walk's
    policy work.  A walk that ends early is checked on the observations it had.
    """
    from ..streets.street import decide_street

    claim = "memoryless"
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, params, twin=True)
    figures = {"observations": str(rec.checked), "outcome": walk.outcome}
    if rec.mismatch is not None:
        return Decision(Verdict(claim, "refuted", rec.mismatch, figures), walk)
    if rec.checked == 0 and not walk.reached:
        return Decision(Verdict(claim, "undecided", f"no observation checked; the walk ended "
                                f"{walk.outcome}", figures), walk)
    return Decision(Verdict(claim, "holds", f"{rec.checked} observations answered alike by a "
                            "restored twin", figures), walk)
