"""Claim ``target-behind`` (the paper's Theorem 1 for the robot's own ``g_l``/``g_r``), per
reading: at every stop with ``t`` hidden, the gap hiding ``t`` is the robot's ``g_l`` or
``g_r``.

Oracle reading: a plain property.  Readings ``scan`` and ``adjacent``: REFUTED by the committed
staircase ``proofs/instances/target-behind-staircase`` (the start names the nearer gap of a
collinear pair, see test_identify.py; after move 1 the robot has no ``g_l`` while ``t`` hides
behind vertex 4); over the generators they are a census.
"""

from dataclasses import replace

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from exactstreet.claims import WalkParams
from exactstreet.registry import decide
from exactstreet.testing import _regular_staircase, instance_from_json

from ._common import budget, load_instance, walk_streets

pytestmark = pytest.mark.claims


#: Refuted both claims with an earlier world (2026-12-14, during parallel work on the world's
#: events); holds now.  Kept as a regression (STYLE.md item 8).
STAIRCASE = instance_from_json({"vertices": [[1, -1], [2, -1], [2, 1], [3, 1], [3, 3], [4, 3],
                                             [2, 5], [1, 5], [1, 3], [0, 3], [0, 1], [-1, 1]],
                                "s": 11, "t": 5}, "degenerate-staircase")


def _per_reading(decision, reading):
    """Each reading is its own claim (docs/design.md section 2.8): its own row in the table (the
    decision keeps its walk, so the table can give the refutation its scope)."""
    return replace(decision, verdict=replace(decision.verdict,
                                             claim=f"target-behind ({reading})"))


@budget(10)
@given(walk_streets())
@example(STAIRCASE)
def test_target_behind_oracle(verdicts, inst):
    v = verdicts.record(_per_reading(decide(inst.street(), "target-behind",
                                            WalkParams(reading="oracle")), "oracle"))
    assert v.status != "refuted", v.detail


def test_counterexample_still_refutes(verdicts):
    inst, recorded = load_instance("target-behind-staircase")
    for reading in ("scan", "adjacent"):
        v = verdicts.record(_per_reading(decide(inst.street(), "target-behind",
                                                WalkParams(reading=reading)), reading))
        assert v.status == "refuted", v.detail
    assert recorded["params"]["reading"] == "scan"


@budget(10)
@given(walk_streets(), st.sampled_from(["scan", "adjacent"]))
def test_target_behind_sensor_readings_census(verdicts, inst, reading):
    verdicts.record(_per_reading(decide(inst.street(), "target-behind",
                                        WalkParams(reading=reading)), reading))


def test_arrival_with_two_l_children_names_the_one_hiding_t(verdicts):
    """Regression (proofs/instances/target-behind-arrival-two-l-children): the first move
    reaches ``g_r`` = vertex 2, whose pocket opens into the R gap 4 and the L gaps 10
    (primitive) and 8 (hiding ``t``), three splits at one point.  Read one split at a time,
    rule 2 gave ``g_l`` to the last, 10, and ``t`` was lost behind 8 (target-behind and
    update-rules refuted with the oracle reading, in general position).  The reading chooses
    among the children of one label (exactstreet.policies.strategy, ``_arrival_choice``)."""
    from exactstreet.claims import degeneracies, recorded_walk

    inst, recorded = load_instance("target-behind-arrival-two-l-children")
    S = inst.street()
    P = S.polygon
    w, rec = recorded_walk(S, WalkParams(reading="oracle"))
    first = w.steps[0]
    assert first.record.reason == "reached"
    assert [P.input_index(h) if h is not None else None for h in first.policy_before] \
        == [None, 2]
    assert [P.input_index(h) for h in first.policy_after] == [8, 4]
    assert any("children of the other label L" in line for line in rec.policy.log), rec.policy.log
    assert degeneracies(S, w) == []
    for claim in ("target-behind", "update-rules"):
        v = verdicts.record(_per_reading(decide(S, claim, WalkParams(reading="oracle")),
                                         "oracle") if claim == "target-behind"
                            else decide(S, claim, WalkParams(reading="oracle")))
        assert v.status == "holds", (claim, v.detail)
    assert recorded["status"] == "holds"


@budget(10)
@given(_regular_staircase())
def test_target_behind_oracle_regular_staircases(verdicts, inst):
    """Regular staircases, where the first move reaches a reflex vertex whose pocket opens into
    several gaps of one label (before the fix of the regression above, 6 of 120 derandomized
    draws refuted target-behind with the oracle after move 1: python3 -m
    proofs.check_regular_staircases)."""
    v = verdicts.record(_per_reading(decide(inst.street(), "target-behind",
                                            WalkParams(reading="oracle")), "oracle"))
    assert v.status != "refuted", v.detail
