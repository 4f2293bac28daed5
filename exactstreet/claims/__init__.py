"""The paper's claims (docs/design.md §3), one module per claim family, decided on one walk:
``holds``, ``refuted`` (with the exact figures that refute it) or ``undecided`` (with why).

Based on: Tabatabaei and Ghodsi, Theorem 1 (``target-behind``), section 2.3 (``update-rules``),
section 3.1 (``identify-<reading>``, ``terminates``, ``det-ratio-9``), Theorem 2 for a fixed
``eps`` and coin (``rand-ratio-5.33`` per draw; the expectation is a separate computation,
:mod:`exactstreet.expectation`), Lemma 3 (``lemma-angle``: per funnel against
the line search of angle pi, and :func:`lemma_angle_family` over a family), the abstract and
section 2.3 (``memoryless``: a restored twin policy at every observation).  Corrected statements
where a claim fails are in :data:`CORRECTED` (``det-ratio-9-additive``), kept apart from the
paper's ids.  Every comparison with a constant is exact (:mod:`exactstreet.numbers.algebraic`).

The modules: :mod:`.verdicts` (the verdict of one walk per claim, the claim ids),
:mod:`.walks` (how a claim walks: parameters, the recorded walk), :mod:`.memory` (``memoryless``),
:mod:`.funnels`, :mod:`.funnel_angle` (``lemma-angle``), :mod:`.corrected` and :mod:`.scope`.  One
claim id is decided by the explicit table of :mod:`exactstreet.registry`
(:func:`exactstreet.registry.decide`), which sits above this package and
:mod:`exactstreet.expectation`.
"""

from __future__ import annotations

from .corrected import CORRECTED, det_ratio_additive
from .funnel_angle import lemma_angle, lemma_angle_family, opening_angle_cos
from .funnels import FunnelRun, funnel_runs, line_search_length
from .memory import memoryless
from .scope import SCOPES, degeneracies, scope_of
from .verdicts import (
    CLAIMS,
    RANDOMIZED_BOUND_TEXT,
    Verdict,
    check_claim_id,
    compare_with_randomized_bound,
    identify,
    rand_ratio,
    ratio_at_most,
    target_behind,
    terminates,
    update_rules,
    walk_verdicts,
)
from .walks import Decision, Recorder, WalkParams, policy_factory, recorded_walk, walk_for

__all__ = [
    "CLAIMS",
    "CORRECTED",
    "RANDOMIZED_BOUND_TEXT",
    "SCOPES",
    "Decision",
    "FunnelRun",
    "Recorder",
    "Verdict",
    "WalkParams",
    "check_claim_id",
    "compare_with_randomized_bound",
    "degeneracies",
    "det_ratio_additive",
    "funnel_runs",
    "identify",
    "lemma_angle",
    "lemma_angle_family",
    "line_search_length",
    "memoryless",
    "opening_angle_cos",
    "policy_factory",
    "rand_ratio",
    "ratio_at_most",
    "recorded_walk",
    "scope_of",
    "target_behind",
    "terminates",
    "update_rules",
    "walk_for",
    "walk_verdicts",
]
