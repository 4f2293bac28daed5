"""Verdicts of the paper's claims on one walk, and the claim ids (docs/design.md §3).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from ..numbers.algebraic.real import sign, to_decimal
from ..numbers.scalar import Rational, Scalar
from ..paper import (
    DETERMINISTIC_BOUND,
    DETERMINISTIC_BOUND_TEXT,
    RANDOMIZED_BOUND_TEXT,
    randomized_bound,
)
from ..robot.simulate import Walk

__all__ = [
    "CLAIMS",
    "Verdict",
    "check_claim_id",
    "walk_verdicts",
]

Status = Literal["holds", "refuted", "undecided"]


@dataclass(frozen=True)
class Verdict:
    """A claim's verdict on one instance."""

    claim: str
    status: Status
    detail: str
    figures: dict[str, str] = field(default_factory=dict)


def undecided_verdict(claim: str, walk: Walk) -> Verdict:
    return Verdict(claim, "undecided", f"the walk ended {walk.outcome}")


def target_behind(walk: Walk) -> Verdict:
    """Theorem 1 for the robot's own g_l/g_r: at every stop where ``t`` is invisible, the gap
    hiding ``t`` is the policy's ``g_l`` or ``g_r``."""
    checked = 0
    for i, step in enumerate(walk.steps):
        tr = step.record.truth
        if tr is None or tr.target_visible:
            continue
        checked += 1
        if tr.target_vertex not in step.policy_after:
            return Verdict("target-behind", "refuted",
                           f"after move {i + 1} t hides behind the gap at vertex "
                           f"{walk.street.polygon.input_index(tr.target_vertex)} but the robot's "
                           f"(g_l, g_r) are at vertices {_inputs(walk, step.policy_after)}",
                           {"move": str(i + 1)})
    if not walk.reached and not checked:
        return undecided_verdict("target-behind", walk)
    return Verdict("target-behind", "holds", f"{checked} stops with t hidden checked")


def update_rules(walk: Walk) -> Verdict:
    """Starting from the true ``g_l``/``g_r`` (the oracle reading at ``s``), rules 1-3 keep them
    equal to the paper's ``g_l``/``g_r`` — "the most advanced non-primitive" ``L``/``R`` gap
    (section 2.2; :attr:`~exactstreet.robot.world.StopTruth.g_l`) — at every stop where ``t`` is
    hidden.  Klein's extremes ``v_l``/``v_r`` are not the reference: an appeared (primitive) gap
    can be Klein's ``v_r`` although it hides only what the robot has seen, and the paper's rules
    rightly ignore it.  At ``s`` every gap is non-primitive, so both agree there."""
    st = walk.start_truth
    if walk.start_policy != (st.v_l, st.v_r):
        return Verdict("update-rules", "undecided",
                       "the walk did not start from the true g_l, g_r (use the oracle reading)")
    unknown = 0
    for i, step in enumerate(walk.steps):
        tr = step.record.truth
        if tr is None or tr.target_visible:
            continue
        if not tr.paper_known:
            unknown += 1
            continue
        if step.policy_after != (tr.g_l, tr.g_r):
            return Verdict("update-rules", "refuted",
                           f"after move {i + 1} the rules give (g_l, g_r) at vertices "
                           f"{_inputs(walk, step.policy_after)}, the most advanced non-primitive "
                           f"gaps are {_inputs(walk, (tr.g_l, tr.g_r))}",
                           {"move": str(i + 1)})
    if unknown:
        return Verdict("update-rules", "undecided",
                       f"at {unknown} stops a visible gap had no tree node where the truth was "
                       "taken: the non-primitive extremes are unknown there")
    return Verdict("update-rules", "holds", f"{len(walk.steps)} moves checked")


def identify(walk: Walk, reading: str) -> Verdict:
    """At ``s`` the reading names Klein's ``v_l``/``v_r``."""
    st = walk.start_truth
    claim = f"identify-{reading}"
    if st.target_visible:
        return Verdict(claim, "holds", "t is visible from s: nothing to identify")
    if walk.start_policy == (st.v_l, st.v_r):
        return Verdict(claim, "holds", "the reading names v_l, v_r at s")
    return Verdict(claim, "refuted", f"at s the reading gives {_inputs(walk, walk.start_policy)}"
                   f", Klein's (v_l, v_r) are {_inputs(walk, (st.v_l, st.v_r))}")


def terminates(walk: Walk) -> Verdict:
    if walk.reached:
        return Verdict("terminates", "holds", f"t reached after {len(walk.steps)} moves")
    return undecided_verdict("terminates", walk)


def ratio_at_most(walk: Walk, claim: str, bound: Any, bound_text: str) -> Verdict:
    if not walk.reached:
        return undecided_verdict(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": bound_text,
               "path_length": to_decimal(walk.length, 15),
               "shortest_length": to_decimal(walk.shortest_length, 15)}
    if sign(walk.ratio - bound) <= 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} <= {bound_text}", figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {bound_text}", figures)


def _inputs(walk: Walk, pair: tuple[int | None, int | None]) -> tuple[int | None, ...]:
    P = walk.street.polygon
    return tuple(None if v is None else P.input_index(v) for v in pair)


def compare_with_randomized_bound(x: Scalar, /) -> int:
    """Exact sign of ``x - (1 + 3/ln 2)`` for an algebraic ``x``.

    ``1 + 3/ln 2`` is transcendental (``ln 2`` is, by Lindemann), so it never equals an algebraic
    number and rising-precision balls always separate them: the loop terminates, and each answer
    is proved by disjoint enclosures (``arb`` for the constant,
    :func:`~exactstreet.numbers.algebraic. enclosure` for ``x``).
    """
    import flint

    from ..numbers.algebraic.real import enclosure

    def ball(q: Rational) -> Any:  # an exact rational as an arb (exact when it is dyadic)
        return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))

    prec = 64
    while True:
        lo, hi = enclosure(x, prec)
        old = flint.ctx.prec
        flint.ctx.prec = prec + 16
        try:
            c = randomized_bound(flint.arb)
            c_lo = flint.arb(c.mid()) - c.rad()
            c_hi = flint.arb(c.mid()) + c.rad()
            # the enclosure's ends, rounded outward by arb's own rounding of the rationals
            if (ball(hi) < c_lo) is True:
                return -1
            if (ball(lo) > c_hi) is True:
                return 1
        finally:
            flint.ctx.prec = old
        prec *= 2


def rand_ratio(walk: Walk) -> Verdict:
    """One draw of the randomized strategy against ``1 + 3/ln 2``.  A single draw says nothing
    about the expectation; the claim ``rand-ratio-5.33`` proper needs the certified expectation."""
    claim = "rand-ratio-5.33-draw"
    if not walk.reached:
        return undecided_verdict(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": RANDOMIZED_BOUND_TEXT}
    if compare_with_randomized_bound(walk.ratio) < 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} < {RANDOMIZED_BOUND_TEXT}",
                       figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {RANDOMIZED_BOUND_TEXT}",
                   figures)


def walk_verdicts(walk: Walk, *, reading: str, randomized: bool) -> list[Verdict]:
    """The per-walk claims of docs/design.md section 3 for this walk."""
    out = [target_behind(walk), terminates(walk)]
    out.append(update_rules(walk) if reading == "oracle" else identify(walk, reading))
    out.append(rand_ratio(walk) if randomized else ratio_at_most(
        walk, "det-ratio-9", DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT))
    return out


#: Claim ids of docs/design.md section 3 that :func:`decide` knows, with the paper's words.
CLAIMS: dict[str, str] = {
    "street-check": "the street decision agrees with an independent method",
    "target-behind": "while t is invisible it lies in the pocket of the robot's g_l or g_r "
                     "(Theorem 1)",
    "update-rules": "starting from the true g_l, g_r, rules 1-3 applied to sensor events keep "
                    "them true",
    "identify-scan": "the reading 'scan' of the most advanced non-primitive gap equals the "
                     "ground truth",
    "identify-adjacent": "the reading 'adjacent' of the most advanced non-primitive gap equals "
                         "the ground truth",
    "terminates": "the strategy reaches t after finitely many moves",
    "det-ratio-9": f"deterministic path <= {DETERMINISTIC_BOUND_TEXT} x shortest path",
    "rand-ratio-5.33": "expected randomized path <= (1 + 3/ln 2) x shortest path",
    "lemma-angle": "in a funnel, the detour grows with the opening angle",
    "memoryless": "the strategy's state is g_l, g_r and counters only",
}

def check_claim_id(claim: str, /) -> str:
    """``claim`` if :func:`decide` knows it, else an ``InputError`` listing the known ids."""
    from ..errors import InputError

    if claim not in CLAIMS:
        raise InputError(f"unknown claim {claim!r}; known: {', '.join(CLAIMS)}", field="claim")
    return claim
