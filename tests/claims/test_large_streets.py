"""The claims on streets of 200-1,000 vertices (issue 18: "the property suite gets a profile
that walks streets of 200-1,000 vertices"): run only under ``HYPOTHESIS_PROFILE=large``.

Each example is one street of a family, at a size drawn from 200-1,000 vertices: the built
zig-zag, spiral and comb (``exactstreet.streets.builders``: rational stops on the spiral and
the comb, towers of square roots at the zig-zag's funnels) and the random spirals and
corridors of ``exactstreet.testing`` (general edge directions, rational presentation).  On
each: the street decision says street (the fast one of ``streets.street``; the claim
``street-check`` also runs the direct-visibility method, quadratic and more, which the small
streets of the default run cross-check), the deterministic walk terminates, and the corrected claim
``det-ratio-9-additive`` is not refuted; the paper's ``det-ratio-9`` is recorded in the table
(it is refuted elsewhere).  A walk of 1,000 vertices takes from seconds to minutes
(benchmarks/bench_walk.py, docs/scale.md section 7), so the profile's budget is small: the six
examples took 12 minutes on the 2-core machine (2026-12-25, with a mutation run beside them;
all held).  ``LARGE_EXAMPLES`` sets the count.
"""

import pytest
from hypothesis import given
from hypothesis import strategies as st
from profiles import PROFILE, budget

from exactstreet.claims import WalkParams, det_ratio_additive
from exactstreet.registry import decide
from exactstreet.streets.builders import comb_street, spiral_street, zigzag_street
from exactstreet.streets.street import decide_street
from exactstreet.testing import corridors, spirals

pytestmark = [
    pytest.mark.claims,
    pytest.mark.skipif(PROFILE != "large",
                       reason="large streets: HYPOTHESIS_PROFILE=large runs them "
                              "(docs/testing.md)"),
]

#: Vertex counts of the profile.
MIN_N, MAX_N = 200, 1000
#: The move bound of a walk, per vertex of its street.
MOVES_PER_VERTEX = 4


def _built(family: str, n: int):
    # the smallest member with at least n vertices
    if family == "zigzag":  # 4k + 2 vertices
        return zigzag_street(-(-(n - 2) // 4))
    if family == "spiral":  # 2k + 4
        return spiral_street(-(-(n - 4) // 2))
    return comb_street(-(-(n - 4) // 8))  # 8k + 4


def large_streets() -> st.SearchStrategy:
    built = st.builds(_built, st.sampled_from(["zigzag", "spiral", "comb"]),
                      st.integers(MIN_N, MAX_N))
    # 2 (turns + 2) vertices for both generated families
    turns = ((MIN_N // 2) - 2, (MAX_N // 2) - 2)
    return st.one_of(built, spirals(*turns), corridors(*turns))


@budget(6, env="LARGE_EXAMPLES")
@given(large_streets())
def test_claims_on_large_streets(verdicts, inst):
    assert MIN_N <= inst.n < MAX_N + 8, inst.n
    S = inst.street()
    street = decide_street(S)
    assert street.street, street.reason
    # the default move bound (200) is for small streets; a corridor of n vertices turns about
    # n / 2 times, each turn a move or two
    p = WalkParams(max_moves=MOVES_PER_VERTEX * inst.n)
    v = verdicts.record(decide(S, "terminates", p))
    assert v.status == "holds", v.detail
    verdicts.record(decide(S, "det-ratio-9", p))
    v = verdicts.record(det_ratio_additive(S, p))
    assert v.status != "refuted", v.detail

