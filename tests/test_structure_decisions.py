"""Sign decisions by structure (docs/scale.md section 10): the structure keys kept on the nodes
(``real.KEEP_KEYS``), the separation bound kept per structure (``real.bound_bits``), the
decisions kept per structure (``decision.BY_STRUCTURE``) and the tower walking only the nodes
new to it (``tower.PRUNED``), each compared with its reference on generated and constructed
inputs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples
from test_algebraic import exprs
from test_formal_ring import DEGENERATE, _identities

from exactstreet.numbers import algebraic
from exactstreet.numbers.algebraic import decision, real, routes, tower
from exactstreet.numbers.algebraic.real import (
    LEAF,
    ROOT,
    Real,
    bound_bits,
    bound_info,
    collapse_to_zero,
    is_real,
    postorder,
    structure_key,
    structure_key_reference,
)
from exactstreet.numbers.rational import Q

DRAW = Path(__file__).parent / "data" / "regressions" / "randomized-draw-formal-zeros.json"


def _copy(x):
    """A fresh copy of ``x``'s DAG: the same structure, no sign, ball, bound or key kept."""
    new = {}
    for n in postorder(x):
        c = object.__new__(Real)
        c._op, c._k, c._q = n._op, n._k, n._q
        c._args = tuple(new[id(a)] for a in n._args)
        c._sign = ((n._q > 0) - (n._q < 0)) if n._op == LEAF else None
        c._ball, c._prec, c._bits, c._dep, c._sgen = None, 0, None, n._dep, -1
        new[id(n)] = c
    return new[id(x)]


def _inputs(a, b, shift):
    for e in _identities(a, b):
        e = e + shift * Q(1, 2**100)
        if is_real(e) and not e._dep:
            yield e
    (x, _), (y, _) = a, b
    for e in (x, y, x * y - y * x, x - y):
        if is_real(e) and not e._dep:
            yield e


def _constructed():
    return [x for x in DEGENERATE.values() if is_real(x) and not x._dep]


def _check_keys(x):
    ref = structure_key_reference(x)
    assert structure_key(x) == ref
    assert structure_key(x) == ref  # kept, and still the same number
    order = postorder(x)
    for n in order[:: max(1, len(order) // 8)]:  # a sample of the nodes below
        assert structure_key(n) == structure_key_reference(n)


@settings(max_examples=n_examples(30), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_alternatives_structure_keys_generated(a, b, shift):
    for e in _inputs(a, b, shift):
        _check_keys(e)
        _check_keys(_copy(e))


def test_alternatives_structure_keys_constructed_and_after_clearing():
    for x in _constructed():
        _check_keys(x)
    xs = _constructed()
    keys = [structure_key(x) for x in xs]
    algebraic.clear_zero_cache()  # numbers re-used from 0: every kept key is stale
    for x in reversed(xs):
        _check_keys(x)
    assert [structure_key(x) for x in xs] != keys or len(xs) < 2
    # a node proved zero is the leaf 0 from then on
    z = _copy(DEGENERATE["orientation of a constructed point, 2 steps"])
    structure_key(z)
    collapse_to_zero(z)
    assert structure_key(z) == structure_key_reference(z) == structure_key_reference(Real(0))


def _check_bound(x):
    bits, nested = bound_bits(x)
    assert bits == bound_info(_copy(x)).bits
    assert nested == any(n._op == ROOT and (n._k != 2 or n._args[0]._op != LEAF)
                         for n in postorder(x))
    if nested:
        assert routes.linear_zero(_copy(x)) is None  # what the decision skips


@settings(max_examples=n_examples(40), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_alternatives_bound_bits_generated(a, b, shift):
    for e in _inputs(a, b, shift):
        _check_bound(e)


def test_alternatives_bound_bits_constructed():
    for x in _constructed():
        _check_bound(x)
        _check_bound(_copy(x))  # the second time from the table
    algebraic.clear_zero_cache()
    for x in _constructed():
        _check_bound(x)


def _balls(x):
    return [(n._prec, str(n._ball)) for n in postorder(x)]


def _decide(x, by_structure, monkeypatch):
    monkeypatch.setattr(decision, "BY_STRUCTURE", by_structure)
    return decision.decide_routes(x)


def _check_decisions(xs, monkeypatch):
    """Every input decided three ways: the reference (fresh copies, ``BY_STRUCTURE`` off), the
    new path on a first copy and on a second (answered by structure): the same signs, and the
    second copy gets the first copy's decision."""
    for x in xs:
        r0 = _copy(x)
        ref = _decide(r0, False, monkeypatch)
        c1, c2 = _copy(x), _copy(x)
        first = _decide(c1, True, monkeypatch)
        second = _decide(c2, True, monkeypatch)
        assert first.sign == second.sign == ref.sign, (x.summary(), ref, first, second)
        # the balls left behind are the reference's (later enclosures, a certificate's
        # intervals, are computed from them)
        assert _balls(c2) == _balls(r0) == _balls(c1), x.summary()
        if first.route not in ("ball", "cached"):
            assert second == first
        for c in (c1, c2):
            assert c._sign == ref.sign
            assert c._op == LEAF or ref.sign != 0  # a zero is collapsed, as the routes do


@settings(max_examples=n_examples(30), deadline=None)
@given(exprs, exprs, st.sampled_from([0, 1, -1]))
def test_alternatives_decisions_by_structure_generated(a, b, shift):
    with pytest.MonkeyPatch.context() as mp:
        _check_decisions(list(_inputs(a, b, shift)), mp)


def test_alternatives_decisions_by_structure_constructed(monkeypatch):
    algebraic.clear_zero_cache()
    _check_decisions(_constructed(), monkeypatch)
    # near misses: one bit away from the zeros, non-zero, the same signs both ways
    _check_decisions([x + Q(1, 2**300) for x in _constructed()], monkeypatch)
    _check_decisions([x - Q(1, 2**300) for x in _constructed()], monkeypatch)
    algebraic.clear_zero_cache()


def _tower_run(xs, pruned, monkeypatch):
    monkeypatch.setattr(tower, "PRUNED", pruned)
    tower.clear_tower()
    got = [tower.tower_zero(x) for x in xs]
    elements = {k: (None if f is None else str(f)) for k, f in tower._ELEMENTS.items()}
    return got, elements


def _sequence():
    """Constructed zeros and near misses, each asked twice (a second copy: the same
    structure), in one order: the shared tower sees known nodes from the second input on."""
    xs = []
    for x in _constructed():
        xs += [x, _copy(x), x + Q(1, 2**200)]
    return xs


@pytest.mark.parametrize("tower_vars", [64, 3])
def test_alternatives_tower_pruned_constructed(tower_vars, monkeypatch):
    # with 3 variables the shared tower starts again mid-way (the pruned walk then takes the
    # whole DAG: every node is new to the new tower)
    monkeypatch.setattr(tower, "TOWER_VARS", tower_vars)
    algebraic.clear_zero_cache()
    xs = _sequence()
    for x in xs:
        structure_key(x)
    ref = _tower_run(xs, False, monkeypatch)
    new = _tower_run(xs, True, monkeypatch)
    assert new[0] == ref[0]
    if tower_vars == 64:
        assert new == ref  # no restart: the very same elements
    assert any(ref[0]) and not all(ref[0])
    algebraic.clear_zero_cache()


@settings(max_examples=n_examples(20), deadline=None)
@given(st.lists(st.tuples(exprs, exprs, st.sampled_from([0, 1])), min_size=1, max_size=3))
def test_alternatives_tower_pruned_generated(cases):
    with pytest.MonkeyPatch.context() as mp:
        xs = [e for a, b, s in cases for e in _inputs(a, b, s)]
        xs += [_copy(x) for x in xs]
        for x in xs:
            structure_key(x)
        assert _tower_run(xs, True, mp) == _tower_run(xs, False, mp)
    tower.clear_tower()


def test_alternatives_by_structure_on_the_draw(monkeypatch):
    # the randomized draw of docs/scale.md sections 8 and 10 (218 zero tests, 70 structures),
    # walked with every switch of section 10 off and on: the same walk, and the new path asks
    # the routes only once per structure
    from exactstreet.claims import WalkParams, walk_for
    from exactstreet.testing import instance_from_json

    street = instance_from_json(json.loads(DRAW.read_text())).street()
    params = WalkParams(strategy="randomized", eps=Q(0), first="left")
    walks, costs = [], []
    for on in (False, True):
        monkeypatch.setattr(decision, "BY_STRUCTURE", on)
        monkeypatch.setattr(real, "KEEP_KEYS", on)
        monkeypatch.setattr(tower, "PRUNED", on)
        algebraic.clear_zero_cache()
        decision.DECISION_COST.reset()
        w = walk_for(street, params)
        walks.append((w.outcome, str(w.length), [str(p) for p in w.path], str(w.ratio)))
        costs.append({k: v[0] for k, v in decision.DECISION_COST.by_route.items()})
    algebraic.clear_zero_cache()
    assert walks[0] == walks[1]
    ref, new = costs
    assert sum(ref.values()) == sum(new.values())  # the same decisions asked
    assert new.get("structure", 0) > 0 and new.get("formal", 0) < ref["formal"]


@pytest.mark.slow
def test_the_tower_budget_decides_a_deep_zero():
    # a randomized draw that ended undecided while the tower's budget was 2**18 (its one deep
    # zero needs 424,812): reached now, and undecided again with the old budget
    from exactstreet.claims import WalkParams, walk_for
    from exactstreet.testing import instance_from_json

    path = DRAW.parent / "randomized-draw-tower-budget.json"
    street = instance_from_json(json.loads(path.read_text())).street()
    params = WalkParams(strategy="randomized", eps=Q(0), first="right")
    algebraic.clear_zero_cache()
    assert walk_for(street, params).reached
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(tower, "TOWER_MAX_WORK", 1 << 18)
        algebraic.clear_zero_cache()
        assert walk_for(street, params).outcome.startswith("undecided")
    algebraic.clear_zero_cache()


def test_the_pruned_order_stops_at_known_nodes():
    # the walk goes no deeper than a node the tower already holds (its operands are not
    # listed unless reachable another way); the full postorder lists them
    from exactstreet.numbers.algebraic import sqrt
    from exactstreet.numbers.algebraic.real import postorder, structure_key

    a = sqrt(2) + sqrt(3)
    x = a * a + 1
    below = {id(c) for c in a._args}
    order = tower._pruned_order(x, {structure_key(a): None})
    assert any(n is a for n in order) and not any(id(n) in below for n in order)
    assert below <= {id(n) for n in postorder(x)}
