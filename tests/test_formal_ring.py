"""The formal route's ring (python-flint ``fmpz_mpoly``, ``routes._FormalRing``) against the
pure-Python dict ring it replaced (``tests/reference/formal_ring_reference.py``): the same
numerator and denominator polynomial (atoms numbered alike, monomials compared term by term),
the same work spent, and the same budget outcome when the budget is set just at or just below
what an expansion needs, on generated and constructed (degenerate) inputs."""

import json
from pathlib import Path

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.formal_ring_reference import formal_fraction_reference
from test_algebraic import (
    _chained_position,
    _orientation_det,
    _two_crossings,
    exprs,
    sympy_sign,
)

from exactstreet.numbers import algebraic
from exactstreet.numbers.algebraic import (
    crossing_parameter,
    distance,
    param,
    point_toward,
    root,
    routes,
    sqrt,
    tower,
)
from exactstreet.numbers.algebraic.real import is_real
from exactstreet.numbers.algebraic.tower import tower_zero
from exactstreet.numbers.rational import Q

#: The production expansion (captured here: the walk test below wraps routes' name).
_PRODUCTION = routes._formal_fraction


def _as_dict(p):
    """An ``fmpz_mpoly`` as the reference's dict: monomial (sorted atom tuple) -> int."""
    return {tuple(t for t, e in enumerate(exps) for _ in range(e)): int(c)
            for exps, c in p.to_dict().items()}


def _same(x, params=False):
    """Both rings on ``x``: equal results and equal work; returns the reference's result and
    its stats."""
    ref_stats, new_stats = {}, {}
    ref = formal_fraction_reference(x, params, stats=ref_stats)
    new = _PRODUCTION(x, params, stats=new_stats)
    assert (ref is None) == (new is None), (ref, new)
    if ref is not None:
        assert _as_dict(new[0]) == ref[0]
        assert _as_dict(new[1]) == ref[1]
        # the unit by identity: a denominator that is the reference's _ONE is the ring's one
        assert (ref[1] is formal_fraction_reference.__globals__["_ONE"]) == new[1].is_one()
        assert new_stats == ref_stats
    return ref, ref_stats


def _identities(a, b):
    """Two identities of the ring, and ``x - y`` written the long way (zero or not)."""
    (x, _), (y, _) = a, b
    yield x * y - y * x + x - y
    yield (x + y) * (x - y) - (x * x - y * y) + sqrt(x * x + 1) ** 2 - x * x - 1
    yield (x - y) / (y * y + 1) - x / (y * y + 1) + y / (y * y + 1)


@settings(max_examples=n_examples(60), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_alternatives_formal_ring_generated(a, b, shift):
    for e in _identities(a, b):
        e = e + shift * Q(1, 2**100)
        if is_real(e):
            _same(e)


def _crossing_pair(steps):
    l1, l2 = _two_crossings(_chained_position(steps), (Q(11), Q(-2)))
    return l1 - l2


def _orientation_zero(steps):
    p, v = _chained_position(steps), (Q(11), Q(-2))
    return _orientation_det(p, v, point_toward(p, v, Q(7, 3)))


def _step_length_zero():
    # |p - q| - 2 for q two units from p toward v (tests/test_algebraic.py
    # ::test_undecided_is_reported_not_guessed): the radicand of the distance reduces to the
    # constant 4 in the tower; in the quotient ring it stays an atom
    p = (Q(0), Q(0))
    for v in [(5, 1), (3, 7)]:
        p = point_toward(p, v, Q(1))
    return distance(p, point_toward(p, (7, 3), Q(2))) - 2


def _degenerate_cases():
    r = sqrt(5 + sqrt(3))
    s2, s3 = sqrt(2), sqrt(3)
    cases = {
        "radicand squared": r * r - 5 - s3,
        "inverse of a radical": 1 / r - r / (5 + s3),
        "small square out": sqrt(8) * r - 2 * s2 * r,
        "cube root to the fourth": root(2, 3) ** 4 - 2 * root(2, 3),
        "rational radicand inverted": (1 / sqrt(Q(7, 3))) ** 2 - Q(3, 7),
        "not formally zero: dependent atoms": s2 * s3 * r - sqrt(6) * r,
        "monomial denominator rationalised": 1 / (s2 * s3) - s2 * s3 / 6,
        "negative denominators": (1 - s2) / (s3 - 2) - (s2 - 1) / (2 - s3),
        "nested tower": sqrt(1 + sqrt(1 + sqrt(1 + s2))) ** 2 - 1 - sqrt(1 + sqrt(1 + s2)),
        "not formally zero: sqrt of a square": sqrt((s2 - 3) * (s2 - 3)) - (3 - s2),
        "one radicand two ways": sqrt(2 + s3) - sqrt(s3 + 2),
        "equal denominators": s2 / (1 + s3) + s3 / (1 + s3) - (s2 + s3) / (1 + s3),
        "not formally zero: near miss": _orientation_zero(2) + Q(1, 2**200),
        "tower only: the length of a step": _step_length_zero(),
    }
    for steps in (1, 2, 3, 4):
        cases[f"orientation of a constructed point, {steps} steps"] = _orientation_zero(steps)
    for steps in (3, 4):
        cases[f"crossing parameter two ways, {steps} steps"] = _crossing_pair(steps)
    p = point_toward((Q(0), Q(0)), (Q(3), Q(1)), sqrt(2))
    cases["crossing at an algebraic start"] = crossing_parameter(
        p, (Q(5), Q(5)), (Q(0), Q(4)), (Q(4), Q(0))) - crossing_parameter(
        p, (Q(5), Q(5)), (Q(4), Q(0)), (Q(0), Q(4)))
    return cases


DEGENERATE = _degenerate_cases()


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_alternatives_formal_ring_degenerate(name):
    algebraic.clear_zero_cache()
    ref, stats = _same(DEGENERATE[name])
    assert ref is not None
    if name.startswith(("not formally zero", "tower only")):
        assert ref[0]  # proves nothing
    else:
        assert not ref[0], name  # each is an identity of the reduction


@pytest.mark.parametrize("name", [n for n in sorted(DEGENERATE) if "steps" in n])
def test_alternatives_formal_ring_budget_edges(name, monkeypatch):
    # with exactly the work an expansion needs both rings finish it; one less, both give up
    x = DEGENERATE[name]
    _, stats = _same(x)
    assert stats["work"] > 0
    monkeypatch.setattr(routes, "FORMAL_MAX_WORK", stats["work"])
    assert _same(x)[0] is not None
    monkeypatch.setattr(routes, "FORMAL_MAX_WORK", stats["work"] - 1)
    assert _same(x)[0] is None
    # the term cap: at the smallest cap the reference finishes under, and one below it
    monkeypatch.setattr(routes, "FORMAL_MAX_WORK", 1 << 18)

    def finishes(cap):
        monkeypatch.setattr(routes, "FORMAL_MAX_POLY_TERMS", cap)
        return formal_fraction_reference(x) is not None

    lo, hi = 0, 1  # finishes(hi), not finishes(lo)
    while not finishes(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if finishes(mid) else (mid, hi)
    assert hi > 1
    monkeypatch.setattr(routes, "FORMAL_MAX_POLY_TERMS", hi)
    assert _same(x)[0] is not None
    monkeypatch.setattr(routes, "FORMAL_MAX_POLY_TERMS", hi - 1)
    assert _same(x)[0] is None


def test_alternatives_formal_ring_parameters():
    # parameters are free atoms (params=True); without it, no expansion.  The nested radical
    # of tests/test_expectation.py::test_formal_zero_with_parameters_as_free_atoms
    m = param("m", 1, 2)
    c = m / sqrt(26) + 1
    y = sqrt(c * c + (4 - 5 * m / sqrt(26)) ** 2)
    zero = (y * y - c * c) * 3 / (c + 2) - 3 * (4 - 5 * m / sqrt(26)) ** 2 / (c + 2)
    for x, is_zero in ((zero, True), (y * y - c * c, False), ((m + sqrt(2)) * (m - sqrt(2))
                                                             - m * m + 2, True)):
        assert formal_fraction_reference(x, False) is None
        assert routes._formal_fraction(x, False) is None
        ref, _ = _same(x, params=True)
        assert (not ref[0]) == is_zero


def test_formal_ring_atoms_are_the_references():
    # the same atoms in the same order: the rational radicands and the tower's
    x = DEGENERATE["nested tower"]
    ref, stats = _same(x)
    assert stats["atoms"] == 4
    e = sympy.Integer(0)  # sympy agrees the identity holds
    s2 = sympy.sqrt(2)
    e = sympy.sqrt(1 + sympy.sqrt(1 + sympy.sqrt(1 + s2))) ** 2 - 1 - sympy.sqrt(
        1 + sympy.sqrt(1 + s2))
    assert sympy.simplify(e) == 0


#: The slowest randomized draw of tests/claims/test_rand_ratio.py::test_single_draws
#: (tests/data/regressions/README.md): its zero tests are the formal route's.
DRAW = Path(__file__).parent / "data" / "regressions" / "randomized-draw-formal-zeros.json"


class _Enough(Exception):
    pass


def test_alternatives_formal_ring_on_a_walk(monkeypatch):
    # the first expansions a randomized draw of a random zig-zag asks for (positions after
    # metric steps, each a zero by construction), both rings on each, then the walk stops
    from exactstreet.claims import WalkParams, walk_for
    from exactstreet.testing import instance_from_json

    seen = []

    def both(x, params=False, stats=None):
        ref, _ = _same(x, params)
        seen.append(ref is not None and not ref[0])
        if len(seen) == 4:
            raise _Enough
        return _PRODUCTION(x, params, stats)

    algebraic.clear_zero_cache()
    monkeypatch.setattr(routes, "FORMAL_TOWER", False)  # the quotient ring decides them
    monkeypatch.setattr(routes, "_formal_fraction", both)
    street = instance_from_json(json.loads(DRAW.read_text())).street()
    with pytest.raises(_Enough):
        walk_for(street, WalkParams(strategy="randomized", eps=Q(0), first="left"))
    assert seen == [True] * 4  # each proved zero by both
    algebraic.clear_zero_cache()


# -- the tower (exactstreet/numbers/algebraic/tower.py): sound, and the ring's zeros ----------


@settings(max_examples=n_examples(60), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_tower_proves_identities_and_nothing_else(a, b, shift):
    # identities of the ring are zero in the tower (unless a divisor is a zero divisor there:
    # then the tower gives up and the ring, compared above, still proves them); 2^-100 off
    # they are not
    for e in list(_identities(a, b))[1:]:
        e = e + shift * Q(1, 2**100)
        if not is_real(e):
            continue
        if shift:
            assert not tower_zero(e)
        else:
            f = _PRODUCTION(e)
            assert tower_zero(e) or (f is not None and not f[0])


@settings(max_examples=n_examples(60), deadline=None)
@given(exprs, exprs)
def test_tower_zero_is_sound_on_random_differences(a, b):
    (x, sx), (y, sy) = a, b
    for e, se in ((x - y, sx - sy), (x * y - x * x, sx * sy - sx * sx),
                  (x / (y * y + 1) - y, sx / (sy * sy + 1) - sy)):
        if is_real(e) and tower_zero(e):
            assert sympy_sign(se) == 0


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_tower_on_the_degenerate_cases(name):
    # every zero the ring proves here, the tower proves; and one more: a step's length, whose
    # radicand is the constant 4 once reduced (the ring keeps it an atom).  Neither denests:
    # sqrt((s2 - 3)**2) = sqrt(11 - 6 s2) stays an atom in both
    x = DEGENERATE[name]
    f = _PRODUCTION(x)
    ring = f is not None and not f[0]
    if name.startswith("tower only"):
        assert not ring and tower_zero(x)
    elif name.startswith("not formally zero"):
        assert not ring and not tower_zero(x)
    else:
        assert ring and tower_zero(x)


def test_tower_budget_gives_up(monkeypatch):
    x = DEGENERATE["orientation of a constructed point, 4 steps"]
    tower.clear_tower()
    assert tower_zero(x)
    assert tower_zero(x)  # again, from the shared elements
    monkeypatch.setattr(tower, "TOWER_MAX_WORK", 10)
    assert tower_zero(x)  # known: nothing new to spend on
    tower.clear_tower()
    assert not tower_zero(x)
    assert not tower_zero(x)  # the node that gave up is remembered
    monkeypatch.setattr(tower, "TOWER_MAX_WORK", 1 << 18)
    tower.clear_tower()
    monkeypatch.setattr(tower, "TOWER_MAX_TERMS", 1)
    assert not tower_zero(x)
    tower.clear_tower()


def test_tower_shared_across_expansions_and_replaced_when_full(monkeypatch):
    # one tower for many expansions: the same answers as a fresh tower for each, also when
    # the shared one runs out of variables and starts again
    xs = [DEGENERATE[n] for n in sorted(DEGENERATE)]
    fresh = []
    for x in xs:
        tower.clear_tower()
        fresh.append(tower_zero(x))
    for nvars in (64, 3):
        monkeypatch.setattr(tower, "TOWER_VARS", nvars)
        tower.clear_tower()
        assert [tower_zero(x) for x in xs] == fresh
        assert [tower_zero(x) for x in reversed(xs)] == fresh[::-1]
    tower.clear_tower()


def test_tower_proofs_on_a_walk_are_the_rings(monkeypatch):
    # the draw's first tower proofs, each checked by the quotient ring: none is a zero the
    # ring alone would not have proved (routes.FORMAL_CHECK_RING), so the draw's decisions
    # are the ring's
    from exactstreet.claims import WalkParams, walk_for
    from exactstreet.testing import instance_from_json

    proofs = []
    tower_zero_ = routes.tower_zero

    def counted(x):
        got = tower_zero_(x)
        proofs.append(got)
        if len(proofs) == 6:
            raise _Enough
        return got

    algebraic.clear_zero_cache()
    monkeypatch.setattr(routes, "FORMAL_CHECK_RING", True)
    monkeypatch.setattr(routes, "FORMAL_TOWER_ONLY", [])
    monkeypatch.setattr(routes, "tower_zero", counted)
    street = instance_from_json(json.loads(DRAW.read_text())).street()
    with pytest.raises(_Enough):
        walk_for(street, WalkParams(strategy="randomized", eps=Q(0), first="left"))
    assert proofs == [True] * 6
    assert routes.FORMAL_TOWER_ONLY == []
    algebraic.clear_zero_cache()


def test_tower_node_keys_are_the_structure_keys():
    # the shared tower files every node under real.structure_key's key, computed node by node
    from exactstreet.numbers.algebraic.real import postorder, structure_key

    for x in DEGENERATE.values():
        order = postorder(x)
        assert tower._node_keys(order) == [structure_key(n) for n in order]
