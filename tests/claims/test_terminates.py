"""Claim ``terminates``: the strategy reaches ``t`` after finitely many moves (within the move
bound; a walk that does not is ``undecided``, reported in the table), deterministic and
randomized, every reading."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.claims import WalkParams
from exactstreet.registry import decide

from ._common import budget, walk_streets

pytestmark = pytest.mark.claims

PARAMS = st.one_of(
    st.sampled_from(["oracle", "scan", "adjacent"]).map(lambda r: WalkParams(reading=r)),
    st.integers(0, 3).map(lambda s: WalkParams(strategy="randomized", seed=s)),
)


@budget(15)
@given(walk_streets(), PARAMS)
def test_terminates(verdicts, inst, params):
    v = verdicts.record(decide(inst.street(), "terminates", params))
    assert v.status != "refuted", v.detail
