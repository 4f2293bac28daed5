"""What the search hunts: a claim's decider and its *margin*, the exact figure the guided search
pushes up (a refutation is a positive margin).

Based on: :mod:`exactstreet.claims` — every verdict here comes from its deciders, none is
re-implemented: ``det-ratio-9`` is :func:`~exactstreet.claims.decide`, the corrected
``det-ratio-9-additive`` is :func:`~exactstreet.claims.det_ratio_additive` (the decider the
claims suite uses, ``tests/claims/test_det_ratio.py``); the minimum-scale form reads the
same walk's ratio with :func:`~exactstreet.claims.ratio_at_most` and its funnels with
:func:`~exactstreet.claims.funnel_runs` (the runs ``lemma-angle`` checks).

The claims (``docs/search.md``, "Objectives"):

``det-ratio-9``
    path <= 9 x shortest path.  Margin: ``ratio - 9``.
``det-ratio-9-additive`` (corrected)
    path <= 9 x shortest + 2u x F, F the funnels started.  Margin: ``(path - 2uF)/shortest
    - 9``, positive exactly when the claim is refuted, and unchanged when street and unit are
    scaled together.
``det-ratio-9-min-scale`` (corrected)
    Corollary D' as proved (proofs/claims/det-ratio-9.md): ratio <= 9 *unless a funnel ends in
    its first stage walked away from t, or in its second stage with M_f < u/4* (``M_f`` the
    largest net length the funnel walked toward the side hiding ``t``; :func:`funnel_scales`).
    A walk with such a funnel satisfies the statement vacuously (``holds``, figure
    ``applies = no``).  Margin, compared lexicographically: ``(1, ratio - 9)`` when it
    applies, else ``(0, g)``, ``g < 0`` the sum over exempt funnels of ``-1`` (first stage) or
    ``4 M_f / u - 1`` (second stage): the climb first leaves the exemptions, then raises the
    ratio.

Margins are exact algebraic numbers; the climb compares them by proved rational enclosures
(:func:`better`), never by floats.  A walk that does not reach ``t`` has no margin (``None``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from ..claims.corrected import CORRECTED, det_ratio_additive
from ..claims.funnels import funnel_runs
from ..claims.verdicts import CLAIMS, Verdict, ratio_at_most
from ..claims.walks import Decision, WalkParams, recorded_walk
from ..errors import InputError, UndecidedError
from ..numbers.algebraic.real import enclosure, sign
from ..numbers.rational import Q
from ..paper import DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT
from ..registry import decide
from ..streets.street import decide_street

__all__ = ["CLIMB_FROM", "MIN_SCALE", "OBJECTIVES", "SEARCH_CLAIMS", "FunnelScale", "Objective",
           "better", "check_search_claim", "decide_min_scale", "decider", "funnel_scales",
           "margin", "promising"]

MIN_SCALE = "det-ratio-9-min-scale"
ADDITIVE = "det-ratio-9-additive"

#: A margin: ``(tier, value)``, compared by tier, then by the exact sign of the difference.
Margin = tuple[int, Any]


@dataclass(frozen=True)
class FunnelScale:
    """One funnel of a walk as Corollary D' reads it (proofs/claims/det-ratio-9.md): its last
    stage, ``N`` (length walked toward the side hiding ``t`` minus the length walked toward the
    other side), ``M = max(0, max N)`` and the exemption, if any: ``"first-stage-away"`` (it
    ended in its first stage, walked away from ``t``) or ``"second-stage-shallow"`` (it ended
    in its second stage with ``M < u/4``), else ``None``."""

    index: int
    last_stage: int
    N: Any
    M: Any
    exempt: str | None


def funnel_scales(street: Any, walk: Any, rec: Any, params: WalkParams, /) -> list[FunnelScale]:
    """the funnel conditions of Corollary D' on a recorded walk, from the runs of
    :func:`~exactstreet.claims.funnel_runs`: a move counts toward ``t``'s side when it heads for
    the vertex of the gap whose pocket holds ``t`` at the move's start (the ground truth), as in
    the proof's audit (``proofs.derivations.det_additive``).  Every comparison is an exact sign.
    Time: one ground-truth query per funnel move."""
    from ..robot.groundtruth import ground_truth

    out: list[FunnelScale] = []
    for run in funnel_runs(walk, rec, params):
        N: Any = 0
        M: Any = 0
        for i in range(run.first, run.last + 1):
            r = walk.steps[i].record
            G = ground_truth(street, r.start)
            hiding = None if G.target_visible else G.pockets[G.target_gap].gap.vertex
            N = N + r.length if hiding is not None and r.toward == hiding else N - r.length
            if sign(N - M) > 0:
                M = N
        stage = rec.records[run.last][1].funnel.stage
        exempt = None
        if stage == 1 and sign(N) < 0:
            exempt = "first-stage-away"
        elif stage == 2 and sign(4 * M - run.factor) < 0:
            exempt = "second-stage-shallow"
        out.append(FunnelScale(run.index, stage, N, M, exempt))
    return out


def decide_min_scale(street: Any, params: WalkParams | None = None, /) -> Decision:
    """``det-ratio-9-min-scale`` on ``street``: Corollary D' as proved (module docstring) —
    ratio <= 9 unless some funnel ends in its first stage walked away from ``t`` or in its
    second stage with ``M_f < u/4``.  Figures: ``ratio``, ``funnels``, ``unit``, ``applies``,
    ``exempt`` (the exempt funnels, 1-based, with the reason).  Time: one recorded walk and
    one ground-truth query per funnel move."""
    claim = MIN_SCALE
    p = replace(params or WalkParams(), strategy="deterministic")
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, p)
    base = ratio_at_most(walk, claim, DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT)
    if not walk.reached:
        return Decision(base, walk)  # undecided, with the walk's reason
    scales = funnel_scales(street, walk, rec, p)
    exempt = [f for f in scales if f.exempt is not None]
    figures = dict(base.figures, funnels=str(len(scales)), unit=str(p.unit))
    figures["applies"] = "no" if exempt else "yes"
    figures["exempt"] = ", ".join(f"{f.index + 1}: {f.exempt}" for f in exempt) or "none"
    if exempt:
        v = Verdict(claim, "holds", f"vacuous: funnel(s) {figures['exempt']} (ratio "
                    f"{figures['ratio']})", figures)
    elif base.status == "refuted":
        v = Verdict(claim, "refuted", f"none of {len(scales)} funnels is exempt (none ends in "
                    f"its first stage walked away from t, none in its second with M < u/4), "
                    f"and the {base.detail}", figures)
    else:
        v = Verdict(claim, base.status, f"{base.detail}; none of {len(scales)} funnels is "
                    "exempt", figures)
    # how far the walk is from the corollary's scope: -1 per first-stage exemption, 4M/u - 1
    # for a second-stage one (the climb's tier 0)
    gap = None
    for f in exempt:
        g = Q(-1) if f.exempt == "first-stage-away" else 4 * f.M / p.unit - 1
        gap = g if gap is None else gap + g
    return ScaleDecision(v, walk, scope_gap=gap)


@dataclass(frozen=True)
class ScaleDecision(Decision):
    """A :class:`~exactstreet.claims.Decision` with how far the walk is from the
    scope: the sum over exempt funnels of ``-1`` (first stage, away) or ``4M/u - 1`` (second
    stage, ``M < u/4``); ``None`` when no funnel is exempt."""

    scope_gap: Any = None


@dataclass(frozen=True)
class Objective:
    """A claim the guided search hunts: its decider and its margin."""

    claim: str
    statement: str
    decide: Callable[[Any, WalkParams], Decision]
    margin: Callable[[Decision, WalkParams], Margin | None]


def _ratio_margin(d: Decision, p: WalkParams) -> Margin | None:
    w = d.walk
    return (1, w.ratio - DETERMINISTIC_BOUND) if w is not None and w.reached else None


def _additive_margin(d: Decision, p: WalkParams) -> Margin | None:
    w = d.walk
    if w is None or not w.reached:
        return None
    F = int(d.verdict.figures["funnels"])
    return (1, (w.length - 2 * p.unit * F) / w.shortest_length - DETERMINISTIC_BOUND)


def _min_scale_margin(d: Decision, p: WalkParams) -> Margin | None:
    w = d.walk
    if w is None or not w.reached:
        return None
    if d.verdict.figures.get("applies") == "yes":
        return (1, w.ratio - DETERMINISTIC_BOUND)
    gap = getattr(d, "scope_gap", None)
    return None if gap is None else (0, gap)


OBJECTIVES: dict[str, Objective] = {
    "det-ratio-9": Objective("det-ratio-9", CLAIMS["det-ratio-9"],
                             lambda s, p: decide(s, "det-ratio-9", p), _ratio_margin),
    ADDITIVE: Objective(ADDITIVE, CORRECTED[ADDITIVE], det_ratio_additive, _additive_margin),
    MIN_SCALE: Objective(MIN_SCALE, f"deterministic path <= {DETERMINISTIC_BOUND_TEXT} x "
                         "shortest path unless a funnel "
                         "ends in its first stage walked away from t or in its second with "
                         "M < u/4 (Corollary D')", decide_min_scale, _min_scale_margin),
}

#: Every claim id ``exactstreet search`` accepts: the paper's (``exactstreet.claims``) and the
#: corrected ones it hunts.
SEARCH_CLAIMS: tuple[str, ...] = tuple(CLAIMS) + tuple(c for c in OBJECTIVES if c not in CLAIMS)


def check_search_claim(claim: str, /) -> str:
    """``claim`` if the search knows it, else an ``InputError`` listing the ids."""
    if claim not in SEARCH_CLAIMS:
        raise InputError(f"unknown claim {claim!r}; known: {', '.join(SEARCH_CLAIMS)}",
                         field="--claim")
    return claim


def decider(claim: str, /) -> Callable[[Any, WalkParams], Decision]:
    """How the search decides ``claim`` on a street."""
    if claim in OBJECTIVES:
        return OBJECTIVES[claim].decide
    return lambda s, p: decide(s, claim, p)


def margin(claim: str, d: Decision, p: WalkParams, /) -> Margin | None:
    """``claim``'s margin on the decision ``d`` (``None``: no figure, or not a guided claim)."""
    obj = OBJECTIVES.get(claim)
    return None if obj is None else obj.margin(d, p)


#: The climb starts only from a candidate whose margin is at least this (tier 1: a ratio, or
#: the additive form's corrected ratio, of at least 3; tier 0: the exemptions of Corollary D'
#: summing to at least -1/2, e.g. one second-stage funnel with M >= u/8).  Below, a draw is
#: far from refuting (a corridor's ratio near 1) and a fresh draw is the better use of the
#: time: the random draws refute about a third of the det-ratio-9 candidates, so climbing
#: everything was slower than drawing (docs/search.md).
CLIMB_FROM = {1: Q(-6), 0: Q(-1, 2)}


def promising(m: Margin | None, /) -> bool:
    """Whether the climb should start from a candidate of margin ``m`` (:data:`CLIMB_FROM`;
    decided on a proved enclosure, "no" when it cannot tell at 96 bits)."""
    if m is None:
        return False
    try:
        _, hi = enclosure(m[1], CLIMB_PRECISION)
    except UndecidedError:
        return False
    return hi >= CLIMB_FROM[m[0]]


#: How finely the climb tells two margins apart (bits).
CLIMB_PRECISION = 96


def better(a: Margin | None, b: Margin | None, /) -> bool:
    """``a`` *proved* larger than ``b`` (any margin beats ``None``).

    The climb's acceptance test, not a verdict: it is decided on rational enclosures of width
    ``2^-96`` and answers "not better" when they overlap (a tie, which the exact zero test would
    prove only at great cost — two walks that differ in a vertex the robot never sees give
    equal margins as different expressions — or a gain below ``2^-96``).  So a kept move is
    always a proved gain, and the climb cannot cycle.  Verdicts come from the deciders alone."""
    if a is None:
        return False
    if b is None:
        return True
    if a[0] != b[0]:
        return a[0] > b[0]
    try:
        lo_a, _ = enclosure(a[1], CLIMB_PRECISION)
        _, hi_b = enclosure(b[1], CLIMB_PRECISION)
    except UndecidedError:
        return False
    return lo_a > hi_b
