"""Claim ``street-check``: the component decision agrees with direct weak visibility
(docs/design.md section 2.2), on streets, non-streets and degenerate streets."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.registry import decide
from exactstreet.testing import degenerate_streets, non_streets, random_streets

from ._common import budget
from .funnels import t_funnels

pytestmark = pytest.mark.claims


@budget(12)
@given(st.one_of(random_streets(10), non_streets(max_pockets=0, max_turns=2, max_vertices=10),
                 degenerate_streets(max_pockets=1), t_funnels()))
def test_street_check(verdicts, inst):
    v = verdicts.record(decide(inst.street(), "street-check"))
    assert v.status == "holds", v.detail
