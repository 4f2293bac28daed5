"""Claim ``update-rules``: from the true ``g_l``/``g_r`` at ``s`` (oracle start), the paper's
rules 1-3 applied to the sensor's events keep them equal to the paper's ``g_l``/``g_r``, the most
advanced NON-PRIMITIVE ``L``/``R`` gaps (section 2.2).

REFUTED by the committed ``proofs/instances/update-rules-replaced-g_r`` (7 vertices): rule 1
replaces ``g_r`` by the gap split off it, that gap disappears, and no rule gives the old ``g_r``
(still non-primitive, again the most advanced) back.  Over the
generators the claim is a census; the weaker statement the strategy needs, that ``t`` stays
behind the maintained ``g_l`` or ``g_r`` (``target-behind``, oracle reading), is asserted in
test_target_behind.py.
"""

import pytest
from hypothesis import example, given

from exactstreet.registry import decide
from exactstreet.testing import instance_from_json

from ._common import budget, load_instance, walk_streets

pytestmark = pytest.mark.claims


#: Refuted both claims with an earlier world (2026-12-14, during parallel work on the world's
#: events); holds now.  Kept as a regression (STYLE.md item 8).
STAIRCASE = instance_from_json({"vertices": [[1, -1], [2, -1], [2, 1], [3, 1], [3, 3], [4, 3],
                                             [2, 5], [1, 5], [1, 3], [0, 3], [0, 1], [-1, 1]],
                                "s": 11, "t": 5}, "degenerate-staircase")


@budget(15)
@given(walk_streets())
@example(STAIRCASE)
def test_update_rules_census(verdicts, inst):
    verdicts.record(decide(inst.street(), "update-rules"))


#: Refuted the claim while it compared with Klein's v_r, an appeared (primitive) gap here; the
#: paper's g_r is non-primitive by definition and the rules keep it right.  A regression.
ZIGZAG = instance_from_json({"vertices": [[1, -3], [2, -3], [2, -2], [4, -2], [6, 5], [9, 6],
                                          [7, 12], [4, 11], [2, 4], [0, 4], [0, 3], [-1, 3]],
                             "s": 11, "t": 6}, "zigzag")


def test_a_primitive_klein_extreme_is_not_g_r(verdicts):
    v = verdicts.record(decide(ZIGZAG.street(), "update-rules"))
    assert v.status == "holds", v.detail


def test_counterexample_still_refutes(verdicts):
    inst, recorded = load_instance("update-rules-replaced-g_r")
    v = verdicts.record(decide(inst.street(), "update-rules"))
    assert v.status == "refuted", v.detail
    assert v.detail == recorded["detail"]
    t = decide(inst.street(), "target-behind")  # the weaker statement still holds here
    assert t.verdict.status == "holds", t.verdict.detail
