"""Claims ``identify-scan`` and ``identify-adjacent``: the sensor-only reading of "most advanced
non-primitive gap" names Klein's ``v_l``/``v_r`` at ``s``.

REFUTED, both, by the committed regular staircase ``proofs/instances/identify-*-staircase``
(found by the deep run): two ``L`` gaps lie on one ray from ``s`` (a collinear group); both
readings name the nearer, Klein's ``v_l`` is the farther.  Corrected statement, checked as its
own property: *the reading names Klein's extremes up to a collinear group* — where it differs,
the named gap and the true one lie on one ray from ``s`` (tested, not proved).
"""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.claims import Verdict
from exactstreet.numbers.algebraic import sign
from exactstreet.registry import decide

from ._common import budget, load_instance, walk_streets

pytestmark = pytest.mark.claims


@pytest.mark.parametrize("claim", ["identify-scan", "identify-adjacent"])
def test_counterexample_still_refutes(verdicts, claim):
    inst, recorded = load_instance(f"{claim}-staircase")
    v = verdicts.record(decide(inst.street(), claim))
    assert v.status == "refuted", v.detail
    assert v.detail == recorded["detail"]


def _up_to_collinear(decision) -> Verdict:
    """The corrected statement on one walk's start."""
    w = decision.walk
    claim = decision.verdict.claim + "-up-to-collinear"
    if w is None or decision.verdict.status != "refuted":
        return Verdict(claim, decision.verdict.status, decision.verdict.detail)
    V = w.street.polygon.vertices
    s = V[w.street.s]
    for named, true in zip(w.start_policy, (w.start_truth.v_l, w.start_truth.v_r), strict=True):
        if named == true:
            continue
        if named is None or true is None:
            return Verdict(claim, "refuted", f"one of {named}, {true} is missing")
        a, b = V[named], V[true]
        cross = (a[0] - s[0]) * (b[1] - s[1]) - (a[1] - s[1]) * (b[0] - s[0])
        dot = (a[0] - s[0]) * (b[0] - s[0]) + (a[1] - s[1]) * (b[1] - s[1])
        if sign(cross) != 0 or sign(dot) <= 0:
            return Verdict(claim, "refuted", f"vertices {named} and {true} are not on one ray "
                           "from s")
    return Verdict(claim, "holds", "differs only within a collinear group")


@budget(15)
@given(walk_streets(), st.sampled_from(["identify-scan", "identify-adjacent"]))
def test_identify_census_and_correction(verdicts, inst, claim):
    d = decide(inst.street(), claim)
    verdicts.record(d)  # the claim as stated: a census (it is refuted above)
    v = verdicts.record(_up_to_collinear(d))
    assert v.status != "refuted", v.detail


def test_correction_on_the_counterexample(verdicts):
    inst, _ = load_instance("identify-scan-staircase")
    v = verdicts.record(_up_to_collinear(decide(inst.street(), "identify-scan")))
    assert v.status == "holds", v.detail
