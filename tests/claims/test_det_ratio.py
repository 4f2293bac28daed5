"""Claim ``det-ratio-9`` (the paper's Theorem 4): deterministic path <= 9 x shortest path.

REFUTED: the committed T-funnel ``proofs/instances/det-ratio-9-t-funnel-small`` has ratio
20.79...: the funnel's critical point lies 1/20 from ``s`` while the first stage walks a full
unit the other way (the line-search ratio is unbounded below the unit,
proofs/derivations/line_search.py).  The corrected statements, each its own property:

* ``det-ratio-9-additive``: path <= 9 x shortest + 2u x (funnels started) — tested, not proved;
* ``det-ratio-9`` with the scale bounded below (T-funnels whose critical corner is at least
  ``u`` from ``s``) — tested, not proved.
"""

import pytest
from hypothesis import example, given

from exactstreet.claims import WalkParams, det_ratio_additive
from exactstreet.numbers.algebraic import sign
from exactstreet.registry import decide

from ._common import budget, load_instance, walk_streets
from .funnels import t_funnel, t_funnels

pytestmark = pytest.mark.claims


def test_counterexample_still_refutes(verdicts):
    inst, recorded = load_instance("det-ratio-9-t-funnel-small")
    d = decide(inst.street(), "det-ratio-9", WalkParams())
    v = verdicts.record(d)
    assert v.status == "refuted", v.detail
    assert sign(d.walk.ratio - 20) > 0  # 20.79...
    assert v.figures["ratio"] == recorded["figures"]["ratio"]


@budget(15)
@given(walk_streets())
def test_census_on_generated_streets(verdicts, inst):
    """The claim as stated, over the generators: recorded in the table (the claim is already
    refuted above, so a refutation here is counted, not a failure); the additive correction
    must hold on every instance."""
    S = inst.street()
    verdicts.record(decide(S, "det-ratio-9"))
    v = verdicts.record(det_ratio_additive(S))
    assert v.status != "refuted", v.detail


@budget(15)
@given(t_funnels(min_a=1))
@example(t_funnel(1, 10, "1/100", "1/10", 1, 1))
@example(t_funnel("41/10", 10, "1/100", "1/10", 1, 1))
def test_ratio_9_when_the_funnel_is_at_least_a_unit_wide(verdicts, inst):
    v = verdicts.record(decide(inst.street(), "det-ratio-9"))
    assert v.status != "refuted", v.detail


def test_additive_correction_on_the_counterexample(verdicts):
    inst, _ = load_instance("det-ratio-9-t-funnel-small")
    v = verdicts.record(det_ratio_additive(inst.street()))
    assert v.status == "holds", v.detail

