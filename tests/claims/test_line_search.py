"""The line-search facts the paper's Theorems 4 and 5 lean on, derived with sympy
(proofs/derivations/line_search.py) and checked against the paper's statements."""

import pytest
import sympy as sp

from exactstreet.claims import Verdict
from proofs.derivations.line_search import doubling_ratio, k, krt, r, turn_points

pytestmark = pytest.mark.claims


def test_turn_points_double():
    tp = turn_points()
    assert sp.simplify(tp["abs_p_k"] - 2 ** (k - 1)) == 0


def test_doubling_sup_is_9_at_distance_at_least_1(verdicts):
    d = doubling_ratio()
    # decreasing in x on each piece: d/dx ratio * x^2 = 2 - 2^(k+2), and 2^(k+2) >= 8 > 2
    assert sp.simplify(d["d_ratio_dx_times_x2"] - (2 - 2 ** (k + 2))) == 0
    assert all(d["piece_sup_increment"].subs(k, i) > 0 for i in range(1, 40))
    assert d["sup_over_k"] == 9
    # every piece stays strictly below 9 (the sup is not attained) and the pieces with x >= 1
    # below the first turn on the second side stay at most 3
    assert all(d["piece_sup"].subs(k, i) < 9 for i in range(1, 40))
    assert d["near_at_1"] == 3
    verdicts.record(Verdict("line-doubling-9", "holds", "sup = 9 for x >= 1 (sympy)"))


def test_doubling_unbounded_below_1(verdicts):
    d = doubling_ratio()
    assert d["near_limit_x_to_0"] == sp.oo
    # and the additive form: path <= 9x + 2, the 2 being the supremum (x -> 0)
    assert d["additive_piece_sup"] == -2 and d["near_additive_sup"] == 2
    verdicts.record(Verdict("line-doubling-below-1", "holds",
                            "ratio -> oo as x -> 0; path <= 9x + 2 with 2 tight (sympy)"))


def test_krt_at_2_and_minimum(verdicts):
    f = krt()
    assert f["f_at_2"] == 1 + 3 / sp.log(2)
    assert abs(f["f_at_2_N"] - sp.Rational(53281, 10000)) < sp.Rational(1, 10000)
    assert f["bracket_signs"] == (True, True)  # g < 0 at lo, g > 0 at hi, g increasing
    lo, hi = f["bracket"]
    assert lo < f["root_N"] < hi
    assert sp.simplify(f["min_value_expr"] - (1 + r)) == 0
    assert sp.Rational(45911, 10000) <= f["min_value_lo"] and f["min_value_hi"] <= sp.Rational(
        45912, 10000)
    assert f["rand_near_limit"] == sp.oo
    verdicts.record(Verdict("line-krt", "holds", "f(2) = 1 + 3/ln 2, argmin in "
                            "[3.5911, 3.5912], min = 1 + r* (sympy)"))
