"""The sympy lemmas of the corrected randomized statements (proofs/claims/rand-ratio-5.33.md,
Theorems R1 and R2; proofs/derivations/rand_corrected.py).  Theorem R1's walks are audited in
``test_det_additive.py::test_audit_randomized_draws``."""

import pytest
import sympy as sp

from proofs.derivations.line_search_random import D, u
from proofs.derivations.rand_corrected import closed_forms_agree, excess_slack

pytestmark = pytest.mark.claims


@pytest.mark.slow  # re-derives the line closed forms, about 15 s
def test_line_closed_forms_are_the_derived_ones():
    assert closed_forms_agree()


def test_expected_step_factor_is_1_over_ln_2():
    assert sp.simplify(excess_slack()["E_factor"] - 1 / sp.log(2)) == 0


def test_line_excess_is_at_most_3_over_ln2_times_X_from_a_third_of_the_unit():
    s = excess_slack()
    assert sp.simplify(s["slack_X_ge_u"] - 2 * u / sp.log(2)) == 0       # > 0
    assert sp.simplify(s["slack_X_lt_u"] - (3 * D - u) / sp.log(2)) == 0  # >= 0 iff X >= u/3
    assert s["slack_X_lt_u_zero_at"] == [u / 3]
