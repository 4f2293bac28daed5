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
    ratio <= 9 *when every funnel of the walk is at least u deep*: the straight distance from
    where a funnel starts to where it ends (its critical point, or ``t``) is at least ``u``.
    In a T-funnel this is the distance from the robot to the critical corner, the form the
    claims suite tests on ``t_funnels(min_a=1)``.  A walk with a shallower funnel satisfies the
    statement vacuously (``holds``, figure ``applies = no``).  Margin, compared
    lexicographically: ``(1, ratio - 9)`` when it applies, else ``(0, min depth / u - 1)``
    (the climb first deepens the funnels, then raises the ratio).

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
from ..numbers.algebraic.real import enclosure, sign, to_decimal
from ..numbers.rational import Q
from ..numbers.scalar import Scalar, ScalarPoint
from ..paper import DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT
from ..registry import decide
from ..streets.street import decide_street

__all__ = ["CLIMB_FROM", "MIN_SCALE", "OBJECTIVES", "SEARCH_CLAIMS", "Objective", "better",
           "check_search_claim", "decide_min_scale", "decider", "margin", "promising"]

MIN_SCALE = "det-ratio-9-min-scale"
ADDITIVE = "det-ratio-9-additive"

#: A margin: ``(tier, value)``, compared by tier, then by the exact sign of the difference.
Margin = tuple[int, Any]


def _distance(p: ScalarPoint, q: ScalarPoint) -> Scalar:
    from ..numbers.algebraic.real import sqrt

    return sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2)


def decide_min_scale(street: Any, params: WalkParams | None = None, /) -> Decision:
    """``det-ratio-9-min-scale`` on ``street`` (module docstring): the deterministic walk, its
    funnels' depths against the unit, and its ratio against 9.  Figures: ``ratio``,
    ``funnels``, ``min_depth``, ``shallowest`` (1-based), ``unit``, ``applies``.
    Time: one recorded walk, O(moves) more."""
    claim = MIN_SCALE
    p = replace(params or WalkParams(), strategy="deterministic")
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, p)
    if not walk.reached:
        # undecided, with the walk's reason
        v = ratio_at_most(walk, claim, DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT)
        return Decision(v, walk)
    runs = funnel_runs(walk, rec, p)
    depths = [_distance(r.start, r.end) for r in runs]
    shallowest = None
    for k, d in enumerate(depths):
        if shallowest is None or sign(d - depths[shallowest]) < 0:
            shallowest = k
    base = ratio_at_most(walk, claim, DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT)
    figures = dict(base.figures, funnels=str(len(runs)), unit=str(p.unit))
    if shallowest is not None:
        figures["min_depth"] = to_decimal(depths[shallowest], 15)
        figures["shallowest"] = str(shallowest + 1)
    applies = shallowest is None or sign(depths[shallowest] - p.unit) >= 0
    figures["applies"] = "yes" if applies else "no"
    if not applies:
        v = Verdict(claim, "holds", f"vacuous: funnel {shallowest + 1} is "
                    f"{figures['min_depth']} deep, less than the unit {p.unit} (ratio "
                    f"{figures['ratio']})", figures)
    elif base.status == "refuted":
        v = Verdict(claim, "refuted", f"every one of {len(runs)} funnels is at least the unit "
                    f"{p.unit} deep, and the {base.detail}", figures)
    else:
        v = Verdict(claim, base.status, f"{base.detail}; every one of {len(runs)} funnels is "
                    f"at least the unit {p.unit} deep", figures)
    return ScaleDecision(v, walk, min_depth=None if shallowest is None else depths[shallowest])


@dataclass(frozen=True)
class ScaleDecision(Decision):
    """A :class:`~exactstreet.claims.Decision` with the exact depth of the shallowest funnel
    (the JSON figures hold only its decimal text)."""

    min_depth: Any = None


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
    depth = getattr(d, "min_depth", None)
    return None if depth is None else (0, depth / p.unit - 1)


OBJECTIVES: dict[str, Objective] = {
    "det-ratio-9": Objective("det-ratio-9", CLAIMS["det-ratio-9"],
                             lambda s, p: decide(s, "det-ratio-9", p), _ratio_margin),
    ADDITIVE: Objective(ADDITIVE, CORRECTED[ADDITIVE], det_ratio_additive, _additive_margin),
    MIN_SCALE: Objective(MIN_SCALE, f"deterministic path <= {DETERMINISTIC_BOUND_TEXT} x "
                         "shortest path when every funnel is at least u deep", decide_min_scale,
                         _min_scale_margin),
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
#: the additive form's corrected ratio, of at least 3; tier 0: a shallowest funnel at least
#: half the unit deep).  Below, a draw is far from refuting (a corridor's ratio near 1) and a
#: fresh draw is the better use of the time: the random draws refute about a third of the
#: det-ratio-9 candidates, so climbing everything was slower than drawing (docs/search.md).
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
