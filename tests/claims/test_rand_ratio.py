"""Claim ``rand-ratio-5.33`` (the paper's Theorem 5): expected randomized path <= (1 + 3/ln 2) x
shortest path, over ``eps ~ U[0, 1)`` and the coin ``X``.

REFUTED, twice independently, on the T-funnel ``proofs/instances/rand-ratio-5.33-t-funnel-small``:

* ``decide(street, "rand-ratio-5.33")`` is the certified expectation (``exactstreet.expectation``
  registers itself): E[ratio] in [15.2807..., 15.2807...];
* an exact lower bound that needs no expectation code: the far corner is more than ``2u`` from ``s``
  and no critical line crosses the room, so with probability 1/2 (``X`` sends the first stage
  the wrong way) stage 1 walks its full ``2^eps u >= u``; then path >= 2^eps u + (2^eps u - L)
  (triangle inequality for geodesic distance, ``L`` the shortest path), ratio >= 2u/L - 1, and
  ratio >= 1 otherwise: E[ratio] >= u/L = 9.90... > 1 + 3/ln 2.  The premise (a full first stage)
  is proved by the construction (tests/claims/funnels.py) and checked on walks below.
* One draw at a time (fixed ``eps``, ``X``): recorded as ``rand-ratio-5.33-draw``, which is not
  the claim (an expectation bound allows single draws above it).
"""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.claims import Decision, Verdict, WalkParams, walk_for
from exactstreet.claims.verdicts import (
    RANDOMIZED_BOUND_TEXT,
    compare_with_randomized_bound,
    rand_ratio,
)
from exactstreet.numbers.algebraic import sign, to_decimal
from exactstreet.numbers.rational import Q, parse_rational
from exactstreet.registry import decide
from exactstreet.testing import corridors, zigzag_funnels

from ._common import DEEP, budget, load_instance, walk_streets

pytestmark = pytest.mark.claims


def test_expectation_lower_bound_refutes(verdicts):
    inst, _ = load_instance("rand-ratio-5.33-t-funnel-small")
    S = inst.street()
    V = S.polygon.vertices
    s = V[S.s]
    # the far corner (b, 0) = (10, 0) is more than 2u from s: stage 1 never reaches it
    far = max(V, key=lambda p: p[0] if p[1] == 0 else -1)
    assert (far[0] - s[0]) ** 2 + (far[1] - s[1]) ** 2 > 4
    for eps in (Q(0), Q(1, 2), Q(3, 4)):
        w = walk_for(S, WalkParams(strategy="randomized", eps=eps, first="right"))
        first = w.steps[0].record
        assert w.reached and first.reason == "length"  # the full 2^eps u, no event
    L = w.shortest_length
    lower = 1 / L  # u = 1
    assert compare_with_randomized_bound(lower) > 0
    # its own row: the same instance is also decided by the certified expectation below
    v = verdicts.record(Verdict("rand-ratio-5.33 (lower bound)", "refuted",
                                f"E[ratio] >= u/L = {to_decimal(lower, 12)} > "
                                f"{RANDOMIZED_BOUND_TEXT}"
                                " (exact lower bound, proofs/claims/rand-ratio-5.33.md)",
                                {"lower_bound": to_decimal(lower, 15)}), street=S,
                        reading="oracle", arrival="rules")
    assert v.status == "refuted"
    assert sign(lower - 9) > 0


def test_certified_expectation_refutes(verdicts):
    """The certified enclosure of E[ratio] (exactstreet.expectation) on the committed
    instance: [15.2807..., 15.2807...] > 1 + 3/ln 2."""
    inst, recorded = load_instance("rand-ratio-5.33-t-funnel-small")
    v = verdicts.record(decide(inst.street(), "rand-ratio-5.33",
                               WalkParams(strategy="randomized")))
    assert v.status == "refuted", v.detail
    # the committed figures came from the same computation; the enclosure's lower end may move
    # as the expectation refines differently, but stays far above the bound
    lo = parse_rational(v.figures["enclosure_lo"], "enclosure_lo")
    assert lo > 15 and parse_rational(recorded["figures"]["enclosure_lo"], "recorded") > 15


@pytest.mark.skipif(not DEEP, reason="the certified expectation takes seconds to minutes per "
                    "street with a funnel: deep profile only")
@budget(1)
@given(st.one_of(corridors(0, 2), zigzag_funnels(1, 2)))
def test_certified_expectation_census(verdicts, inst):
    v = verdicts.record(decide(inst.street(), "rand-ratio-5.33",
                               WalkParams(strategy="randomized")))
    assert v.status in ("holds", "refuted", "undecided")


@budget(10)
@given(walk_streets(), st.sampled_from([Q(0), Q(1, 2)]), st.sampled_from(["right", "left"]))
def test_single_draws(verdicts, inst, eps, first):
    w = walk_for(inst.street(), WalkParams(strategy="randomized", eps=eps, first=first))
    v = verdicts.record(Decision(rand_ratio(w), w))
    if w.reached:
        assert sign(w.length - w.shortest_length) >= 0
    assert v.claim == "rand-ratio-5.33-draw"
