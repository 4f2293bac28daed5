"""The checker re-derives the arrival rule (docs/policies.md, "Arrival"; docs/certificates.md):
``params.arrival`` is required, and a certificate that states the other rule than the one its
walk shows is rejected at the move where they part."""

from __future__ import annotations

import copy
import json

import pytest

from exactstreet import checker
from exactstreet.certificates.certificate import certificate_for, dumps
from exactstreet.claims import WalkParams
from exactstreet.registry import decide
from exactstreet.streets.families import STAIRCASE_FIGURE, staircase


@pytest.fixture(scope="module")
def certs():
    fig = STAIRCASE_FIGURE
    S = staircase(fig["steps"], mouth=fig["mouth"], pocket=fig["pocket"]).street()
    out = {}
    for arrival in ("rules", "restart"):
        p = WalkParams(reading="scan", unit=fig["unit"], arrival=arrival)
        d = decide(S, "det-ratio-9", p)
        out[arrival] = (d, json.loads(dumps(certificate_for(S, [("det-ratio-9", p, d)]))))
    return out


def test_both_rules_certify_and_verify(certs):
    (dr, cr), (dx, cx) = certs["rules"], certs["restart"]
    assert (dr.verdict.status, dx.verdict.status) == ("holds", "refuted")
    for c in (cr, cx):
        r = checker.check(c)
        assert r.valid, r.failing_step
    assert cr["claims"][0]["params"]["arrival"] == "rules"
    assert cx["claims"][0]["verdict"]["scope"]["kind"] == "variant"


@pytest.mark.parametrize("arrival", ["rules", "restart"])
def test_misstated_arrival_is_rejected(certs, arrival):
    bad = copy.deepcopy(certs[arrival][1])
    bad["claims"][0]["params"]["arrival"] = "restart" if arrival == "rules" else "rules"
    r = checker.check(bad)
    assert not r.valid and ".walk.moves[" in r.failing_step
    assert "arrival=" in r.failing_step


@pytest.mark.parametrize("value", [None, "again"])
def test_omitted_or_unknown_arrival_is_rejected(certs, value):
    bad = copy.deepcopy(certs["rules"][1])
    if value is None:
        del bad["claims"][0]["params"]["arrival"]
    else:
        bad["claims"][0]["params"]["arrival"] = value
    r = checker.check(bad)
    assert not r.valid and r.failing_step.startswith("claims[0].params.arrival")


def test_a_forged_resume_flag_is_rejected(certs):
    # the walk says rules, but a move after a rule-1 arrival claims a fresh stage
    bad = copy.deepcopy(certs["rules"][1])
    moves = bad["claims"][0]["walk"]["moves"]
    i = next(k for k, m in enumerate(moves[:-1]) if m["reason"] == "reached"
             and (moves[k + 1].get("stage") or {}).get("resume") is True)
    moves[i + 1]["stage"]["resume"] = False
    r = checker.check(bad)
    assert not r.valid and f"moves[{i + 1}]" in r.failing_step
