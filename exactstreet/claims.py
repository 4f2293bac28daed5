"""The paper's claims (DESIGN.md section 3), decided on one walk: ``holds``, ``refuted`` (with the
exact figures that refute it) or ``undecided`` (with why).

Based on: Tabatabaei and Ghodsi, Theorem 1 (``target-behind``), section 2.3 (``update-rules``),
section 3.1 (``identify-<reading>``, ``terminates``, ``det-ratio-9``), Theorem 2 for a fixed
``eps`` and coin (``rand-ratio-5.33`` per draw; the expectation is a separate computation).
Every comparison with a constant is exact (:mod:`exactstreet.algebraic`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from .algebraic import sign, to_decimal
from .simulate import Walk

__all__ = ["CLAIMS", "Decision", "Verdict", "WalkParams", "check_claim_id", "decide", "register",
           "walk_for", "walk_verdicts"]

Status = Literal["holds", "refuted", "undecided"]


@dataclass(frozen=True)
class Verdict:
    """A claim's verdict on one instance."""

    claim: str
    status: Status
    detail: str
    figures: dict[str, str] = field(default_factory=dict)


def _undecided(claim: str, walk: Walk) -> Verdict:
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
        return _undecided("target-behind", walk)
    return Verdict("target-behind", "holds", f"{checked} stops with t hidden checked")


def update_rules(walk: Walk) -> Verdict:
    """Starting from the true ``g_l``/``g_r`` (the oracle reading at ``s``), rules 1-3 keep them
    equal to Klein's ``v_l``/``v_r`` at every stop where ``t`` is hidden."""
    st = walk.start_truth
    if walk.start_policy != (st.v_l, st.v_r):
        return Verdict("update-rules", "undecided",
                       "the walk did not start from the true g_l, g_r (use the oracle reading)")
    for i, step in enumerate(walk.steps):
        tr = step.record.truth
        if tr is None or tr.target_visible:
            continue
        if step.policy_after != (tr.v_l, tr.v_r):
            return Verdict("update-rules", "refuted",
                           f"after move {i + 1} the rules give (g_l, g_r) at vertices "
                           f"{_inputs(walk, step.policy_after)}, the truth is "
                           f"{_inputs(walk, (tr.v_l, tr.v_r))}", {"move": str(i + 1)})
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
    return _undecided("terminates", walk)


def ratio_at_most(walk: Walk, claim: str, bound: Any, bound_text: str) -> Verdict:
    if not walk.reached:
        return _undecided(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": bound_text,
               "path_length": to_decimal(walk.length, 15),
               "shortest_length": to_decimal(walk.shortest_length, 15)}
    if sign(walk.ratio - bound) <= 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} <= {bound_text}", figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {bound_text}", figures)


def _inputs(walk: Walk, pair: tuple[int | None, int | None]) -> tuple[int | None, ...]:
    P = walk.street.polygon
    return tuple(None if v is None else P.input_index(v) for v in pair)


def compare_with_randomized_bound(x: Any, /) -> int:
    """Exact sign of ``x - (1 + 3/ln 2)`` for an algebraic ``x``.

    ``1 + 3/ln 2`` is transcendental (``ln 2`` is, by Lindemann), so it never equals an algebraic
    number and rising-precision balls always separate them: the loop terminates, and each answer
    is proved by disjoint enclosures (``arb`` for the constant, :func:`~exactstreet.algebraic.
    enclosure` for ``x``).
    """
    import flint

    from .algebraic import enclosure

    def ball(q: Any) -> Any:  # an exact rational as an arb (exact when it is dyadic)
        return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))

    prec = 64
    while True:
        lo, hi = enclosure(x, prec)
        old = flint.ctx.prec
        flint.ctx.prec = prec + 16
        try:
            c = 1 + 3 / flint.arb(2).log()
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


#: The paper's "5.33": Kao, Reif and Tate's ratio ``1 + (1 + r)/ln r`` at ``r = 2``.
RANDOMIZED_BOUND_TEXT = "1 + 3/ln 2 (= 5.32808...)"


def rand_ratio(walk: Walk) -> Verdict:
    """One draw of the randomized strategy against ``1 + 3/ln 2``.  A single draw says nothing
    about the expectation; the claim ``rand-ratio-5.33`` proper needs the certified expectation."""
    claim = "rand-ratio-5.33-draw"
    if not walk.reached:
        return _undecided(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": RANDOMIZED_BOUND_TEXT}
    if compare_with_randomized_bound(walk.ratio) < 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} < {RANDOMIZED_BOUND_TEXT}",
                       figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {RANDOMIZED_BOUND_TEXT}",
                   figures)


def walk_verdicts(walk: Walk, *, reading: str, randomized: bool) -> list[Verdict]:
    """The per-walk claims of DESIGN.md section 3 for this walk."""
    out = [target_behind(walk), terminates(walk)]
    out.append(update_rules(walk) if reading == "oracle" else identify(walk, reading))
    out.append(rand_ratio(walk) if randomized else ratio_at_most(walk, "det-ratio-9", 9, "9"))
    return out


# -- one entry point per claim id (DESIGN.md section 3) ----------------------------------------


@dataclass(frozen=True)
class WalkParams:
    """How the robot walks for a claim: strategy, reading and the strategy's parameters.

    ``eps``/``first`` fix the randomized strategy's draw for every funnel; ``seed`` draws it
    (:class:`~exactstreet.policies.FunnelStrategy`).  The defaults are the paper's."""

    strategy: Literal["deterministic", "randomized"] = "deterministic"
    reading: str = "oracle"
    unit: Any = 1
    eps: Any = None
    first: Literal["left", "right"] = "right"
    seed: Any = None
    max_moves: int = 200


@dataclass(frozen=True)
class Decision:
    """A claim's verdict on one instance, with the walk it was read from (``None`` when the
    claim is not about a walk)."""

    verdict: Verdict
    walk: Walk | None = None


#: Claim ids of DESIGN.md section 3 that :func:`decide` knows, with the paper's words.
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
    "det-ratio-9": "deterministic path <= 9 x shortest path",
    "rand-ratio-5.33": "expected randomized path <= (1 + 3/ln 2) x shortest path",
    "lemma-angle": "in a funnel, the detour grows with the opening angle",
    "memoryless": "the strategy's state is g_l, g_r and counters only",
}

#: Extra deciders registered by other modules (``register``): claim id -> function.
_DECIDERS: dict[str, Any] = {}


def register(claim: str, decider: Any, /) -> None:
    """Let ``decider(street, params) -> Decision`` decide ``claim`` (a module above the
    simulator, e.g. the certified expectation, wires itself in here)."""
    if claim not in CLAIMS:
        raise KeyError(claim)
    _DECIDERS[claim] = decider


def check_claim_id(claim: str, /) -> str:
    """``claim`` if :func:`decide` knows it, else an ``InputError`` listing the known ids."""
    from .errors import InputError

    if claim not in CLAIMS:
        raise InputError(f"unknown claim {claim!r}; known: {', '.join(CLAIMS)}", field="claim")
    return claim


def walk_for(street: Any, params: WalkParams, /) -> Walk:
    """Simulate the walk ``params`` describe (the oracle reading gets the ground truth)."""
    from .policies import FunnelStrategy
    from .simulate import simulate

    randomized = params.strategy == "randomized"
    kw: dict[str, Any] = {}
    if randomized:
        if params.eps is not None:
            kw = {"eps": params.eps, "first": params.first}
        else:
            kw = {"seed": 0 if params.seed is None else params.seed}
    else:
        kw = {"first": params.first}
    policy = FunnelStrategy(params.reading, randomized=randomized, **kw)
    return simulate(street, policy, unit=params.unit, max_moves=params.max_moves,
                    oracle=params.reading == "oracle")


def _street_check(street: Any, params: WalkParams) -> Decision:
    from .street import decide_street
    from .street_reference import decide_street_by_visibility

    a, b = decide_street(street), decide_street_by_visibility(street)
    figures = {"components": str(a.street).lower(), "visibility": str(b.street).lower()}
    if a.street == b.street:
        return Decision(Verdict("street-check", "holds",
                                f"both methods say {'street' if a.street else 'not a street'}",
                                figures))
    return Decision(Verdict("street-check", "refuted",
                            f"components: {a.reason}; direct visibility: {b.reason}", figures))


def decide(street: Any, claim: str, params: WalkParams | None = None, /) -> Decision:
    """Decide ``claim`` (an id of :data:`CLAIMS`) on ``street`` walked as ``params`` say.

    Walk claims on a polygon that is not a street are ``undecided`` (the paper's claims are
    about streets only).  ``det-ratio-9`` always walks the deterministic strategy and
    ``update-rules`` the oracle reading, whatever ``params`` say of those two fields."""
    from dataclasses import replace

    from .street import decide_street

    check_claim_id(claim)
    p = params or WalkParams()
    if claim == "street-check":
        return _street_check(street, p)
    if claim == "rand-ratio-5.33" and claim not in _DECIDERS:
        try:  # the certified expectation registers its decider on import
            from . import expectation  # noqa: F401
        except ImportError:
            pass
    if claim in _DECIDERS:
        return _DECIDERS[claim](street, p)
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
        "det-ratio-9": lambda w: ratio_at_most(w, "det-ratio-9", 9, "9"),
    }
    if claim.startswith("identify-"):
        return Decision(identify(walk, p.reading), walk)
    return Decision(by_id[claim](walk), walk)
