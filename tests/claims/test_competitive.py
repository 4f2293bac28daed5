"""Is the deterministic strategy competitive, ``path <= c * shortest + d``?  No: on the funnel
train (:func:`exactstreet.streets.families.funnel_train`) every level adds ``ell(eps) ~ 2u`` to the
path and ``sigma_SP(eps) ~ 5.24 eps`` to the shortest path (proofs/claims/competitive.md).

Checked here, exactly: the train is a street; the walk (paper's rules at arrival, and the
restart variant) adds the same exact algebraic length at every level, equal to the closed form
of ``proofs/derivations/competitive.py`` built in exactstreet's own arithmetic; one funnel per
level under the rules; ``path - 9 * shortest`` grows by ``ell - 9 sigma_SP > 0`` per level; the
sympy lemmas (lower bounds, the choice of ``eps`` for any ``c``, tightness of ``2u``,
locality).  ``EXACTSTREET_SLOW=1`` adds ``eps = 1/20`` and ``1/1000`` and more levels.
"""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy as sp

from exactstreet.claims import (
    Verdict,
    WalkParams,
    degeneracies,
    det_ratio_additive,
    recorded_walk,
)
from exactstreet.numbers.algebraic import distance, enclosure, point_toward, sign, to_decimal
from exactstreet.streets.families import funnel_train
from exactstreet.streets.street import decide_street
from proofs.derivations.competitive import (
    c_sym,
    eps,
    locality,
    lower_bounds,
    per_level,
    tightness,
)

pytestmark = pytest.mark.claims
E = Fraction(1, 100)


def _walk(levels: int, e: Fraction, arrival: str = "rules"):
    S = funnel_train(levels, eps=e).street()
    w, rec = recorded_walk(S, WalkParams(arrival=arrival))
    assert w.reached, w.outcome
    return w, rec.policy.state().funnels


def _closed_form(e: Fraction, arrival: str = "rules"):
    """``ell`` and ``sigma_SP`` of the derivation, built with exactstreet's exact arithmetic
    (so that the comparison with the walk is an exact sign, not a float).  Restart starts a
    fresh funnel at ``p`` (the connector's top), so its first stage walks a whole unit from
    there: ``ell = |c_prev b| + kappa + 1 + |q' c|`` with ``q' = p + (F - p)/|F - p|``."""
    s_, k_, w_, A, H, W = e, e, e, 4 * e, e * e / 10, Fraction(3)
    b, p, F, c = (w_, -k_), (w_, Fraction(0)), (W, s_), (Fraction(0), s_)
    c_prev = (A, s_ - (s_ + H + k_))
    b_next = (-(A - w_), s_ + H)
    if arrival == "rules":
        q = point_toward(p, F, 1 - k_)
        ell = distance(c_prev, b) + 1 + distance(q, c)
    else:
        q = point_toward(p, F, 1)
        ell = distance(c_prev, b) + k_ + 1 + distance(q, c)
    sig = distance(b, c) + distance(c, b_next)
    return ell, sig


@pytest.mark.parametrize("levels", [1, 2, 3])
def test_the_train_is_a_street(levels):
    assert decide_street(funnel_train(levels, eps=E).street()).street


def _check_levels(e: Fraction, top: int, arrival: str, verdicts) -> None:
    ell, sig = _closed_form(e, arrival)
    walks = [_walk(k, e, arrival) for k in range(1, top + 1)]
    for k in range(1, top):
        (w0, _), (w1, _) = walks[k - 1], walks[k]
        # one more level adds exactly ell to the path and sigma_SP to the shortest path
        assert sign(w1.length - w0.length - ell) == 0, (k, to_decimal(w1.length - w0.length))
        assert sign(w1.shortest_length - w0.shortest_length - sig) == 0, k
    for k, (_, F) in enumerate(walks, 1):
        if arrival == "rules":
            assert F == k, (k, F)          # rule 1 at the connector: one funnel per level
    gain = ell - 9 * sig
    assert sign(gain) > 0
    # every train of the family is in general position (G1, G2 of docs/semantics.md section 8),
    # so the scope comes from the arrival rule alone: the paper's (rules), the variant (restart)
    for w, _ in walks:
        assert degeneracies(w.street, w) == [], (len(walks), degeneracies(w.street, w))
    # the family refutes path <= 9 SP + d for every d: the gap grows by `gain` per level; the
    # scope is decided from the top train and its walk
    verdicts.record(Verdict("competitive-9", "refuted",
                            f"{arrival}, eps={e}: path - 9 SP grows by {to_decimal(gain, 12)} "
                            f"per level (exact, levels 1..{top})"), walk=walks[-1][0])
    # and the first stage of every level walks its full unit along the stem: a move of length
    # 1 - kappa from the stem's floor corner p_j (rules: resumed there by rule 1)
    w, _ = walks[-1]
    if arrival == "rules":
        for j in range(1, top):
            pj = (-4 * e * j + e, j * (2 * e + e * e / 10))
            hits = [st for st in w.steps if st.record.start == pj]
            assert hits and sign(hits[0].record.length - (1 - e)) == 0, j
            assert hits[0].record.reason == "length"


def test_every_level_adds_the_same_exact_length_rules(verdicts):
    _check_levels(E, 3, "rules", verdicts)


def test_every_level_adds_the_same_exact_length_restart(verdicts):
    _check_levels(E, 3, "restart", verdicts)


@pytest.mark.slow  # about a minute
@pytest.mark.parametrize("e", [Fraction(1, 20), Fraction(1, 100), Fraction(1, 1000)])
def test_every_level_adds_the_same_exact_length_slow(verdicts, e):
    for arrival in ("rules", "restart"):
        if e == Fraction(1, 20):
            ell, sig = _closed_form(e, arrival)
            assert sign(ell - 9 * sig) < 0 < sign(ell - 8 * sig)  # grows only for c < 8.2
            ws = [_walk(k, e, arrival)[0] for k in (1, 2, 3)]
            assert all(sign(b.length - a.length - ell) == 0
                       and sign(b.shortest_length - a.shortest_length - sig) == 0
                       for a, b in zip(ws, ws[1:], strict=False))
            continue
        _check_levels(e, 5, arrival, verdicts)


def test_additive_correction_holds_on_the_train(verdicts):
    """``path <= 9 SP + 2u F`` (F funnels started) still holds on the train — with ``eps``
    small it is nearly tight (``ell - 9 sigma_SP -> 2u``)."""
    v = verdicts.record(det_ratio_additive(funnel_train(3, eps=E).street()).verdict)
    assert v.status == "holds", v.detail


def test_closed_form_agrees_with_sympy():
    ell, sig = _closed_form(E)
    pl = per_level(sp.Rational(1, 100))
    for exact, symbolic in ((ell, pl["ell"]), (sig, pl["sigma_SP"])):
        lo, hi = (sp.Rational(str(b)) for b in enclosure(exact, 120))
        v = sp.Rational(str(sp.N(symbolic, 50)))
        assert lo - sp.Rational(1, 10 ** 30) <= v <= hi + sp.Rational(1, 10 ** 30)
    assert sp.simplify(per_level()["sigma_SP"] - per_level()["sigma_SP_closed"]) == 0


def test_growth_for_every_c():
    lb = lower_bounds()
    assert sp.simplify(lb["ell_lower"] - lb["ell_lower_expected"]) == 0
    assert lb["sigma_SP_upper_holds_eps_le_1_20"]
    # ell - c sigma_SP - 1 >= (2 - sqrt 2 + 3c/4)/(3 + 6c) > 0 for every c > 0
    assert sp.simplify(lb["gain_minus_1_numerator"]
                       - lb["gain_minus_1_numerator_expected"]) == 0
    assert sp.simplify(lb["gain_minus_1_numerator"].subs(c_sym, 0)) > 0
    assert sp.diff(lb["gain_minus_1_numerator"], c_sym) > 0
    # eps_c <= 1/20 for c >= 3 (the range where the sigma_SP bound was checked)
    assert sp.solve(lb["eps_c"] - sp.Rational(1, 20), c_sym) == [sp.Rational(17, 6)]


def test_the_additive_2u_is_tight():
    t = tightness()
    assert t["limit_ell_minus_9_sigma"] == 2 and t["limit_ell"] == 2


def test_locality():
    lo = locality()
    assert sp.simplify(lo["margin"] - eps * (20 - eps) / 10) == 0
    assert lo["margin_positive_below"] == [20]


@pytest.mark.parametrize("pattern", [(1, 0), (7, 3)])
def test_the_growth_survives_moving_every_vertex(pattern):
    """The refutation is not a coincidence of the train's right angles: with every vertex moved
    by ``10^-8`` (``exactstreet.claims.perturb.jitter``) each level still adds more than 3/2 to
    ``path - 9 SP``, one funnel per level, each train in general position, scope ``paper``.
    All 64 patterns and sizes: ``python3 -m proofs.make_perturbations --train``
    (proofs/perturbations.md)."""
    from proofs.make_perturbations import train_growth

    row = train_growth(pattern, "1/100000000", levels=3)
    assert row["status"] == "refuted", row
    assert row["scope"] == "paper" and row["degeneracies"] == [], row
    assert row["funnels"] == [1, 2, 3]
