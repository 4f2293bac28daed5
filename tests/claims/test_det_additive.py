"""The corrected deterministic theorem ``path <= 9 SP + 2u F`` and its proof
(proofs/claims/det-ratio-9.md, proofs/derivations/det_additive.py).

* the zig-zag inequality ``T - N <= 8M + 2u``: the sympy case analysis, and an independent
  sweep over stopping points of the zig-zag itself (both first sides, ten stages);
* the exact audit of the proof on walks: the proved lemmas ``R1`` (rate exactly 1 toward the
  gap hiding ``t``) and ``R2`` (rate at most 1) must hold on every walk; where the hypotheses
  ``A1`` (Theorem 1 for the tracked pair) and ``A3`` (recovery) hold, the zig-zag inequality
  and the conclusion must hold too.  Families: the funnel train, the staircases (both sides),
  the T-tower, T-funnels (one where the sketch's per-funnel form fails), generated streets.
"""

from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import given

from exactstreet.claims import Verdict, WalkParams, det_ratio_additive
from exactstreet.streets.families import funnel_train, staircase
from proofs.derivations.det_additive import M_sym, audit, ell, m_sym, zigzag_inequality

from ._common import budget, load_instance, walk_streets
from .funnels import t_funnel

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from line_streets import t_tower  # noqa: E402

pytestmark = pytest.mark.claims


def test_zigzag_inequality_cases():
    z = zigzag_inequality()
    assert z["toward_stage_1"] == 8 * M_sym + 2
    assert z["toward_stage_2"] == 8 * M_sym
    assert z["toward_stage_m_ge_3"] == 4
    assert z["away_stage_1_worst"] == 0
    # the away slack falls linearly in l, so its minimum over l <= a_m is at l = a_m
    assert sp.diff(z["away_stage_m_ge_2"], ell) == -2
    assert z["away_stage_m_ge_2_worst"] == 4
    assert sp.simplify(z["away_stage_m_ge_2"].subs(ell, 0) - (3 * 2 ** (m_sym - 1) + 4)) == 0


def _stages(n: int) -> list[Fraction]:
    a = [Fraction(1), Fraction(3)]
    while len(a) < n:
        a.append(2 * a[-1])
    return a[:n]


@pytest.mark.parametrize("first_toward_t", [True, False])
def test_zigzag_inequality_sweep(first_toward_t):
    """Stop the zig-zag at 17 points of each of its first ten stages; at each, ``T - N`` must be
    at most ``8M + 2`` (and at most ``8M - 2`` from stage 3 on)."""
    T = N = M = Fraction(0)
    for i, a in enumerate(_stages(10), 1):
        toward = (i % 2 == 1) == first_toward_t
        for j in range(1, 17):
            part = a * j / 16
            n = N + part if toward else N - part
            mm = max(M, n)
            assert T + part - n <= 8 * mm + 2, (i, j)
            if i >= 3:
                assert T + part - n <= 8 * mm - 2, (i, j)
        T, N = T + a, N + a if toward else N - a
        M = max(M, N)


def _check(a, verdicts, name: str, *, may_be_undecided: bool = False) -> None:
    if may_be_undecided and (a.undecided is not None or not a.reached):
        # an exact sign beyond the budget, or a walk that did not finish: reported, not guessed
        verdicts.record(Verdict("det-ratio-9-additive-proof", "undecided",
                                f"{name}: {a.undecided or a.notes}"))
        return
    assert a.reached, (a.notes, a.undecided)
    assert a.R1 and a.R2, a.notes              # proved lemmas: a failure is a bug
    if a.A1 and a.A2:
        assert a.Z, a.notes                    # the zig-zag inequality, given the sides
    if a.A1 and a.A2 and a.A3:
        assert a.conclusion and a.refined, a.notes
        status = "holds"
    else:
        status = "undecided"
    verdicts.record(Verdict("det-ratio-9-additive-proof", status,
                            f"{name}: hypotheses A1={a.A1} A2={a.A2} A3={a.A3}; "
                            f"conclusion {a.conclusion}; per-funnel sketch "
                            f"{a.sketch_per_funnel}"))


CASES = [
    ("funnel-train-2", lambda: funnel_train(2).street(), 1),
    ("staircase-right", lambda: staircase(4).street(), 4),
    ("staircase-left", lambda: staircase(4, side="left").street(), 4),
    ("t-tower-3", lambda: t_tower(3), 16),
    ("t-funnel-small", lambda: load_instance("det-ratio-9-t-funnel-small")[0].street(), 1),
]


@pytest.mark.parametrize(("name", "build", "unit"), CASES, ids=[c[0] for c in CASES])
def test_audit_on_families(verdicts, name, build, unit):
    _check(audit(build(), WalkParams(unit=unit)), verdicts, name)


def test_the_sketchs_per_funnel_form_fails_but_the_theorem_holds(verdicts):
    """T-funnel with ``g_l`` 5/2 and ``g_r`` 3/2 away: stage 3 reaches ``g_r``'s corner, the
    funnel ends there, 4 units behind its best point, and ``T_f = 7.5 > 9 x_f + 2 = -11.5``;
    the direct walk back pays for it: ``path = 11.6 <= 9 * 2.6 + 2``."""
    a = audit(t_funnel("5/2", "3/2", "1/100", "1/10", 1, 1).street())
    assert not a.sketch_per_funnel and a.conclusion
    _check(a, verdicts, "t-funnel 5/2 3/2")


@pytest.mark.parametrize(("a", "at_scale"), [("1/10", False), ("1/4", True), ("1/2", True),
                                             ("1", True)])
def test_minimum_scale_corollary(verdicts, a, at_scale):
    """A T-funnel whose corner ``g_l`` lies ``a`` from ``s``: the funnel ends in stage 2 with
    ``M = a``; for ``a >= u/4``, ``beta <= 0`` and so ``path <= 9 SP`` (the dossier's
    scale-``u`` form needs only a quarter of the unit); at ``a = 1/10`` both fail."""
    from exactstreet.numbers.algebraic import sign

    au = audit(t_funnel(a, 10, "1/100", "1/10", 1, 1).street())
    _check(au, verdicts, f"t-funnel a={a}")
    (fa,) = au.funnels
    assert (sign(fa.T - fa.N - 8 * fa.M) <= 0) == at_scale
    assert (sign(9 * au.shortest - au.path) >= 0) == at_scale


@budget(8)
@given(walk_streets())
def test_audit_on_generated_streets(verdicts, inst):
    _check(audit(inst.street()), verdicts, inst.family, may_be_undecided=True)


DRAWS = [(0, "left"), (Fraction(1, 2), "right"), (Fraction(1, 2), "left")]


@pytest.mark.parametrize(("eps", "first"), DRAWS)
@pytest.mark.parametrize(("name", "build", "unit"), CASES[:3], ids=[c[0] for c in CASES[:3]])
def test_audit_randomized_draws(verdicts, name, build, unit, eps, first):
    """The randomized strategy with a fixed draw ``(eps, X)`` is the deterministic one with the
    unit ``2^eps u`` and first side ``X``: the same proof gives, for *every* draw,
    ``path <= 9 SP + 2 * 2^eps u F <= 9 SP + 4u F`` (proofs/claims/rand-ratio-5.33.md)."""
    p = WalkParams(strategy="randomized", eps=eps, first=first, unit=unit)
    _check(audit(build(), p), verdicts, f"{name} eps={eps} first={first}")


def test_the_restart_variant_refutes_theorem_d_where_lemma_5_fails(verdicts):
    """proofs/claims/det-ratio-9.md, "The restart variant": on the committed staircase each
    funnel restarts at the next nose (the other gap's vertex) in stage 3, so A3 fails and with
    it both conclusions, while every proved lemma, A1 and the zig-zag inequality still hold;
    under the paper's rules the same street satisfies everything."""
    inst, rec = load_instance("det-ratio-9-additive-staircase-restart")
    assert rec["status"] == "refuted" and rec["params"]["arrival"] == "restart"
    street = inst.street()
    a = audit(street, WalkParams(unit=1, arrival="restart"))
    assert a.R1 and a.R2 and a.A1 and a.A2 and a.Z, a.notes
    assert not a.A3 and len(a.funnels) == 6
    assert not a.conclusion and not a.refined
    _check(a, verdicts, "staircase restart (A3 fails)")
    rules = WalkParams(unit=1, arrival="rules")
    d = det_ratio_additive(street, rules)
    assert d.verdict.status == "holds" and d.verdict.figures["funnels"] == "1"
    # the audit's D at every stop can exceed the algebraic budget here (an exact sign it
    # then reports undecided, never guesses); when it finishes, everything must hold
    r = audit(street, rules)
    if r.undecided is None:
        assert r.A3 and r.conclusion and r.refined and len(r.funnels) == 1
    _check(r, verdicts, "staircase rules", may_be_undecided=True)


@pytest.mark.parametrize(("a", "applies"), [("1/10", False), ("1/4", True), ("1/2", True)])
def test_the_search_objective_is_corollary_d_prime(a, applies):
    """``det-ratio-9-min-scale`` (exactstreet.search.objectives) exempts exactly the funnels
    Corollary D' exempts: a T-funnel ending in stage 2 with ``M = a`` is exempt iff
    ``a < u/4`` (``a = 1/4`` is the boundary, not exempt)."""
    from exactstreet.search.objectives import decide_min_scale

    d = decide_min_scale(t_funnel(a, 10, "1/100", "1/10", 1, 1).street(), WalkParams())
    assert d.verdict.figures["applies"] == ("yes" if applies else "no"), d.verdict.detail
    assert d.verdict.status == "holds"
    if not applies:
        assert "second-stage-shallow" in d.verdict.figures["exempt"]


def test_corollary_d_prime_refuted_under_restart_only():
    from exactstreet.search.objectives import decide_min_scale

    street = load_instance("det-ratio-9-additive-staircase-restart")[0].street()
    d = decide_min_scale(street, WalkParams(unit=1, arrival="restart"))
    assert d.verdict.figures["applies"] == "yes" and d.verdict.status == "refuted"
    assert decide_min_scale(street, WalkParams(unit=1)).verdict.status == "holds"
    # the dossier's unit-4 figure: every funnel ends in its first stage walked away from t
    from exactstreet.streets.families import STAIRCASE_FIGURE as F

    fig = staircase(F["steps"], mouth=F["mouth"], pocket=F["pocket"]).street()
    d = decide_min_scale(fig, WalkParams(unit=F["unit"], arrival="restart"))
    assert d.verdict.figures["applies"] == "no" and "first-stage-away" in \
        d.verdict.figures["exempt"]
