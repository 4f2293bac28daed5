"""The checker re-derives the corrected deterministic claim ``det-ratio-9-additive``
(path <= 9 SP + 2uF, proofs/claims/det-ratio-9.md, Theorem D) on the committed staircase pair:
refuted under the restart variant, holds under the paper's rules."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from exactstreet import checker

CERTS = Path(__file__).resolve().parents[1] / "proofs" / "certificates"


def _cert(arrival: str) -> dict:
    return json.loads((CERTS / f"det-ratio-9-additive-staircase-{arrival}.cert.json").read_text())


@pytest.mark.parametrize("arrival,status", [("restart", "refuted"), ("rules", "holds")])
def test_the_additive_claim_is_rederived(arrival, status):
    r = checker.check(_cert(arrival))
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9-additive", status)]
    assert r.params[0]["funnels"].startswith("consistency only")
    assert r.params[0]["verdict"].startswith("re-derived")


def test_a_flipped_verdict_is_rejected():
    c = _cert("restart")
    c["claims"][0]["verdict"]["status"] = "holds"
    r = checker.check(c)
    assert not r.valid and r.failing_step.startswith("claims[0].verdict.status")


def test_a_misstated_funnel_count_is_rejected():
    c = _cert("restart")
    figures = c["claims"][0]["verdict"]["figures"]
    figures["funnels"] = str(int(figures["funnels"]) - 1)
    r = checker.check(c)
    assert not r.valid and "figures.funnels" in r.failing_step


def test_a_misstated_bound_is_rejected():
    c = _cert("restart")
    c["claims"][0]["verdict"]["figures"]["bound"] = "80"  # above the path: would read "holds"
    r = checker.check(c)
    assert not r.valid and "figures.bound" in r.failing_step


def test_the_claim_is_about_the_deterministic_strategy():
    c = copy.deepcopy(_cert("rules"))
    c["claims"][0]["params"]["strategy"] = "randomized"
    r = checker.check(c)
    assert not r.valid and r.failing_step.startswith("claims[0].params.strategy")
