"""Cross-check of ``exactstreet expect`` against search on a line (issue 8, item 2;
docs/expect-line.md).

1. The derivation (proofs/derivations/line_search_random.py): the paper's randomized walk on a
   line has ``E[path/D] = 1 + 3/ln 2 - 2u/(D ln 2)`` for every ``D >= u`` (symbolic in the
   scale), ``1 + u/(D ln 2)`` below; limit and supremum on ``D >= u``: ``1 + 3/ln 2``.
2. The slot funnel (tests/line_streets.py), opening angle ``-> pi``: pointwise, the street
   ratio is at most the line-search ratio to ``D = |sA|`` plus the tail (proved in
   docs/expect-line.md section 2), checked exactly on draws; and close to it (observed).
3. The certified enclosure of the slot funnel against the closed form (slow: minutes per
   member with the current expectation.py; run with ``EXACTSTREET_SLOW=1``).
"""

from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp

from exactstreet.claims import WalkParams, line_search_length, walk_for
from exactstreet.numbers.algebraic import sign
from exactstreet.numbers.rational import Q
from proofs.derivations import line_search_random as L

sys.path.insert(0, str(Path(__file__).resolve().parent))
from line_streets import (  # noqa: E402
    line_expected,
    line_upper_bound,
    slot_distances,
    slot_funnel,
)

# -- 1. the derivation -------------------------------------------------------------------------


def test_expectation_closed_form_r2():
    e = L.expectation(sp.Integer(2))
    # the piecewise integrals (symbolic M, both ranges of g) equal the closed form exactly
    assert e["piece_minus_closed"] == {"g<1": 0, "g>=1": 0}
    assert e["small_minus_closed"] == 0 and e["continuous_at_u"] == 0
    # increasing on D >= u, limit = Kao-Reif-Tate at r = 2, gap exactly 2u/(D ln 2)
    assert sp.simplify(e["d_dD"] - 2 * L.u / (L.D ** 2 * sp.log(2))) == 0
    assert sp.simplify(e["limit_D_to_oo"] - (1 + 3 / sp.log(2))) == 0
    assert e["limit_minus_krt"] == 0
    assert sp.simplify(e["gap_to_limit"] - 2 * L.u / (L.D * sp.log(2))) == 0
    assert e["limit_D_to_0"] == sp.oo


@pytest.mark.parametrize("x", [sp.Rational(1, 5),
                               # ~4 s of sympy; 1/5 and test_expectation_closed_form_r2 stay
                               pytest.param(sp.Integer(5), marks=pytest.mark.slow)])
def test_brute_force_matches_closed_form(x):
    # independent: breakpoints at the given D/u, no symbolic M
    assert sp.simplify(L.brute_force(x) - L.expected_ratio_at(x)) == 0


def test_path_formula_against_exact_line_walk():
    # path = D + 2 (2^(k-1) - 1) m u, the stage k found by the exact zig-zag of claims.py
    for x in (Q(1, 3), Q(3), Q(37, 3)):
        for m in (Q(1), Q(5, 4), Q(7, 4)):
            for first in (True, False):
                exact = line_search_length(x, first, m)
                ks = [k for k in range(1 if first else 2, 40, 2) if 2 ** (k - 1) * m >= x]
                assert exact == x + 2 * (2 ** (ks[0] - 1) - 1) * m, (x, m, first)


@pytest.mark.slow
def test_expectation_general_r():
    e = L.expectation()
    assert e["piece_minus_closed"] == {"g<1": 0, "g>=1": 0}
    assert e["limit_minus_krt"] == 0


# -- 2. the slot funnel, draw by draw ----------------------------------------------------------


@pytest.mark.parametrize("a", [3, 12])
def test_slot_walk_below_line_search_bound(a):
    """R(draw) <= (line path to D = |sA| + |At|)/(D + |At|), decided exactly, and within
    1e-4 relative of it (observed; the slant of the slot is h = 1/100)."""
    street = slot_funnel(a)
    D, T = slot_distances(a)
    for eps in (Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(3, 4)):
        for first in ("left", "right"):  # left: toward A, the target's side
            w = walk_for(street, WalkParams(strategy="randomized", eps=eps, first=first))
            assert w.reached
            line = line_search_length(D, first == "left", _factor(eps))
            bound = (line + T) / (D + T)
            assert sign(bound - w.ratio) >= 0, (a, eps, first)
            assert sign(w.ratio - bound * (1 - Q(1, 10**4))) > 0, (a, eps, first)


def _factor(eps):
    from exactstreet.numbers.algebraic import sqrt

    return {Fraction(0): Q(1), Fraction(1, 4): sqrt(sqrt(Q(2))), Fraction(1, 2): sqrt(Q(2)),
            Fraction(3, 4): sqrt(Q(2)) * sqrt(sqrt(Q(2)))}[eps]


def test_bound_sequence_approaches_krt():
    # the proved upper bound of E[R] on the family rises toward 1 + 3/ln 2 with the scale
    import flint

    krt = 1 + 3 / flint.arb(2).log()
    prev = None
    for a in (3, 12, 48, 192):
        U = line_upper_bound(a)
        assert (U < krt) is True
        # gap = (krt - E_line) D/(D + T) + (krt - 1) T/(D + T) <= 2/(D ln 2) + 5 T/D, T < 3/100
        assert (krt - U < 2 / (a * flint.arb(2).log()) + 5 * flint.arb(3) / (100 * a)) is True
        if prev is not None:
            assert (U > prev) is True
        prev = U
    assert (line_expected(Q(1)) - (1 + 1 / flint.arb(2).log())).contains(0)


# -- 3. the certified enclosure ----------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("a", [3])
def test_enclosure_against_line_bound(a):
    from exactstreet.expectation import expected_ratio
    from exactstreet.expectation.enclosures import to_arb

    e = expected_ratio(slot_funnel(a), tol=Q(1, 100), max_pieces=400)
    U = line_upper_bound(a)
    # proved: E[R] <= U, so the enclosure's lower end cannot exceed U
    assert (to_arb(e.lo) <= U.upper()) is True, (e.lo, U)
    assert e.hi is not None, e.undecided
    # observed convergence: the enclosure lies within 1e-2 of the line-search bound
    assert (U - to_arb(e.hi) < to_arb(Q(1, 100))) is True, (e.hi, U)
