"""The event candidates' order by crossing classes (exactstreet/robot/nextevent.py) against the old
pairwise sort kept as the reference (``nextevent.group_reference``), move by move.

Every move of every walk below computes both orders on the same candidates and requires the
same groups, in the same order, with the same representative *object* (the walk goes on with
its expression) and the same segment sets; then the whole walk is compared with a walk on the
reference path (stops, reasons, events).  Streets: generated ones (random, degenerate:
collinear reflex vertices, flat vertices, reflex end points), the bundled examples and small
members of the benchmark families (zig-zag, comb, spiral), deterministic and randomized with a
fixed ``eps`` (algebraic steps).  No timing here: ``benchmarks/bench_nextevent.py`` times both.
"""

import json
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.numbers.algebraic import to_decimal
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy
from exactstreet.robot import nextevent
from exactstreet.robot import world as world_module
from exactstreet.robot.nextevent import (
    group_reference,
    line_key,
    restoring_first,
    restoring_first_reference,
)
from exactstreet.robot.simulate import simulate
from exactstreet.streets import examples
from exactstreet.streets.builders import (
    comb_street,
    instance_from_json,
    spiral_street,
    zigzag_street,
)
from exactstreet.testing import degenerate_streets, streets


def test_line_key_names_the_supporting_line():
    k = line_key((Q(0), Q(0)), (Q(2), Q(4)))
    assert k == line_key((Q(3), Q(6)), (Q(1), Q(2)))  # same line, other points, other sense
    assert k == (2, -1, 0)
    assert line_key((Q(1, 2), Q(0)), (Q(1, 2), Q(5))) == (2, 0, 1) == line_key(
        (Q(1, 2), Q(7)), (Q(1, 2), Q(-1)))
    assert line_key((Q(0), Q(1)), (Q(1), Q(1))) != line_key((Q(0), Q(2)), (Q(1), Q(2)))


class _Compare:
    """Wraps ``World``'s call of ``group_candidates``: both orders on the same candidates."""

    def __init__(self) -> None:
        self.moves = 0
        self.groups = 0
        self.fast = nextevent.group_candidates

    def __call__(self, found, lo, max_param, segs, v, on):
        got = self.fast(found, lo, max_param, segs, v, on)
        ref = group_reference(found, lo, max_param)
        assert len(got) == len(ref), (got, ref)
        for (lg, ig), (lr, ir) in zip(got, ref, strict=True):
            assert lg is lr, "another representative"
            assert ig == ir
        self.moves += 1
        self.groups += len(got)
        return got


def _summary(w):
    out = [w.outcome]
    for s in w.steps:
        r = s.record
        out.append((r.reason, r.toward, tuple(to_decimal(c, 30) for c in r.stop),
                    to_decimal(r.length, 30),
                    tuple((e.kind, e.vertices, tuple(to_decimal(c, 30) for c in e.point))
                          for e in r.events)))
    return out


def _walks(street, monkeypatch, policy, *, full=True, max_moves=60):
    """The walk on the new path with both orders compared at every move, and (``full``) the
    walk on the reference path; their summaries must agree.  (Equal groups at every move make
    equal walks by induction; the second walk checks that end to end.)"""
    cmp = _Compare()
    monkeypatch.setattr(world_module, "group_candidates", cmp)
    fast = _summary(simulate(street, policy(), oracle=True, max_moves=max_moves))
    monkeypatch.setattr(world_module, "group_candidates", nextevent.group_candidates)
    if not full:
        return cmp
    monkeypatch.setattr(nextevent, "USE_REFERENCE", True)
    ref = _summary(simulate(street, policy(), oracle=True, max_moves=60))
    monkeypatch.setattr(nextevent, "USE_REFERENCE", False)
    assert fast == ref
    return cmp


def _det():
    return FunnelStrategy("oracle")


def _rand():
    return FunnelStrategy("oracle", randomized=True, eps=Q(1, 2))


@pytest.mark.parametrize("name", examples.STREETS)
def test_examples_same_groups_and_walk(name, monkeypatch):
    inst = instance_from_json(json.loads(examples.load(name)))
    cmp = _walks(inst.street(), monkeypatch, _det)
    assert cmp.moves > 0


@pytest.mark.parametrize("build", [lambda: zigzag_street(2), lambda: zigzag_street(4),
                                   lambda: comb_street(1), lambda: comb_street(2),
                                   lambda: spiral_street(4), lambda: spiral_street(8)])
@pytest.mark.parametrize("policy", [_det, _rand])
def test_families_same_groups_and_walk(build, policy, monkeypatch):
    cmp = _walks(build().street(), monkeypatch, policy)
    assert cmp.moves > 0 and cmp.groups > 0


def test_zigzag_groups_lines_through_the_target(monkeypatch):
    """The zig-zag's collinear reflex vertices put many critical lines through the vertex the
    robot heads for and several segments on one supporting line: classes that hold more than
    one candidate occur (what makes the new order cheaper), and still agree with the old."""
    seen = []
    fast = nextevent.group_candidates

    def spy(found, lo, max_param, segs, v, on):
        got = fast(found, lo, max_param, segs, v, on)
        seen.append(max((len(ix) for _, ix in got), default=0))
        return got

    monkeypatch.setattr(world_module, "group_candidates", spy)
    simulate(zigzag_street(4).street(), _det(), oracle=True, max_moves=60)
    assert max(seen) >= 3


# small streets and short walks: every move also pays for the old sort (zero tests included)
_SETTINGS = settings(max_examples=n_examples(5, full=10), deadline=None,
                     suppress_health_check=[HealthCheck.too_slow,
                                            HealthCheck.function_scoped_fixture])


@_SETTINGS
@given(inst=streets(max_vertices=12))
def test_generated_same_groups_and_walk(inst, monkeypatch_session):
    _walks(inst.street(), monkeypatch_session, _det, full=False, max_moves=16)


@_SETTINGS
@given(inst=degenerate_streets())
def test_degenerate_same_groups_and_walk(inst, monkeypatch_session):
    _walks(inst.street(), monkeypatch_session, _det, full=False, max_moves=16)
    _walks(inst.street(), monkeypatch_session, _rand, full=False, max_moves=16)


@pytest.fixture
def monkeypatch_session():
    # hypothesis runs many examples in one test call: one MonkeyPatch, undone at the end
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


@settings(max_examples=n_examples(200), deadline=None)
@given(lines=st.lists(st.one_of(st.none(), st.tuples(st.integers(0, 4), st.integers(0, 4))
                               .filter(lambda p: p[0] != p[1])), max_size=14),
       start=st.dictionaries(st.integers(0, 4), st.integers(0, 4), max_size=5),
       seed=st.integers(0, 2**32))
def test_restoring_first_matches_the_scan(lines, start, seed):
    """The indexed order of ``World._classify``'s pending lines against the old scan, on
    random pair lines and random trees that change, between the steps, only at the vertices
    of the line just taken (as the classifier's appear / merge / split do)."""
    items = [(k, pr) for k, pr in enumerate(lines)]  # distinct objects, in order
    runs = []
    for impl in (restoring_first, restoring_first_reference):
        state = dict(start)
        rng = random.Random(seed)
        gen = impl(items, lambda c: c[1], lambda x, state=state: state.get(x))
        order = []
        for c in gen:
            order.append(c[0])
            if c[1] is not None:
                for x in c[1]:
                    r = rng.randrange(3)
                    state[x] = None if r == 0 else rng.randrange(5) if r == 1 else \
                        state.get(x)
        runs.append(order)
    assert runs[0] == runs[1]
    assert sorted(runs[0]) == list(range(len(lines)))


def test_ends_at_vertex_only_where_the_last_group_is_at_one(monkeypatch):
    """``ends_at_vertex`` answers by provenance; where it says yes the exact comparison the
    world skipped must give zero (checked here, on walks whose groups meet the target)."""
    from exactstreet.numbers.algebraic import sign

    said = []
    real = nextevent.ends_at_vertex

    def spy(group, max_param, vertex, segs):
        got = real(group, max_param, vertex, segs)
        if got:
            assert sign(group[0] - max_param) == 0
        said.append(got)
        return got

    monkeypatch.setattr(world_module, "ends_at_vertex", spy)
    for inst in (zigzag_street(4), comb_street(2), spiral_street(6)):
        simulate(inst.street(), _det(), oracle=True, max_moves=60)
        simulate(inst.street(), _rand(), oracle=True, max_moves=60)
    assert any(said) and not all(said)


def test_sweep_first_ray_changes_no_reading(monkeypatch):
    """The sweep's first ray at an algebraic query (``visibility._between_clear``) against
    plain ``_between``: the same gaps, labels and cyclic order at every sample point a
    zig-zag walk reads (towers of square roots, rays parallel to edges by construction)."""
    from exactstreet.geometry import visibility
    from exactstreet.numbers.algebraic import is_real
    from exactstreet.robot.gaps import sense_gaps

    inst = zigzag_street(5)
    street = inst.street()
    points = []
    read = world_module.World._read

    def spy(self, p):
        if any(is_real(c) for c in p):
            points.append(p)
        return read(self, p)

    monkeypatch.setattr(world_module.World, "_read", spy)
    simulate(street, _det(), oracle=True, max_moves=60)
    assert len(points) > 5
    P, t = street.polygon, street.polygon.vertices[street.t]

    def gaps(p):
        r = sense_gaps(P, p, target=t)
        return [(g.vertex, g.label.value) for g in r.gaps], bool(r.target_visible)

    new = [gaps(p) for p in points]
    monkeypatch.setattr(visibility, "_between_clear", lambda u, v, edges: visibility._between(u, v))
    old = [gaps(p) for p in points]
    assert new == old


def test_ends_at_vertex_needs_the_targets_own_segment_and_one():
    segs = [("vertex", 3, (Q(0), Q(0)), (Q(0), Q(0))), ("vertex", 5, (Q(1), Q(0)), (Q(1), Q(0))),
            ("line", None, (Q(0), Q(0)), (Q(2), Q(2)))]
    assert nextevent.ends_at_vertex((Q(1), frozenset({1, 2})), Q(1), 5, segs)
    assert not nextevent.ends_at_vertex((Q(1), frozenset({0, 2})), Q(1), 5, segs)
    assert not nextevent.ends_at_vertex((Q(1), frozenset({1})), Q(1, 2), 5, segs)
    assert not nextevent.ends_at_vertex((Q(1), frozenset({1})), 1, 5, segs)  # not a Q: exact
