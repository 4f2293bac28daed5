"""The walk's lazy critical lines and rational candidate paths against today's engine.

* ``critical.LazyCriticalLines``: every line that meets a query segment is computed by
  the query (checked exactly against :func:`critical_lines`), and evaluating every slot gives
  :func:`critical_lines` itself;
* ``World.LAZY_LINES``, ``World.RATIONAL_CANDIDATES`` and ``nextevent.RATIONAL_SORT``: the same
  walk, stop by stop (reasons, stops, events, readings, ground truth, the policy's state), as
  with every switch off (the engine before them), on generated streets, degenerate ones and
  the bundled examples;
* ``nextevent.group_rational`` against ``group_reference`` on rational candidates with ties.

docs/scale.md §9.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from motions import turning_length, turning_target
from profiles import n_examples

from exactstreet.geometry.critical import LazyCriticalLines, critical_lines
from exactstreet.geometry.kernel import SegmentsRelation, segments_relation
from exactstreet.numbers.rational import Q
from exactstreet.robot import nextevent
from exactstreet.robot import world as world_mod
from exactstreet.testing import (
    comb_street,
    degenerate_streets,
    spiral_street,
    streets,
    zigzag_street,
)

SETTINGS = settings(deadline=None, max_examples=n_examples(8, full=40))

SWITCHES = ("LAZY_LINES", "RATIONAL_CANDIDATES")


# -- the lazy lines against critical_lines -----------------------------------------------------


def _meets(c, a, b) -> bool:
    """Whether the closed segment of line ``c`` (origin to exit) meets the closed segment
    ``ab`` (``a == b``: a point), exactly."""
    o, e = c.origin, c.exit.point
    if a == b:
        from exactstreet.geometry.kernel import on_segment

        return on_segment(a, o, e)
    return segments_relation(o, e, a, b) != SegmentsRelation.DISJOINT


def _check_lazy(P, queries) -> None:
    full = critical_lines(P)
    L = LazyCriticalLines(P)
    L.DENSE_SHARE = 2.0  # never all at once: each query evaluates only what it may meet
    for a, b in queries:
        L.meeting(a, b)
        have = {id(c) for c in L.lines.values()}
        got = {(c.kind, c.vertices) for c in L.lines.values()}
        assert len(have) == len(got)
        for c in full:
            if _meets(c, a, b):
                assert (c.kind, c.vertices) in got, (c.vertices, a, b)
    # slots are in the order of critical_lines, and the lines computed are its lines
    done = [c for _, c in sorted(L.lines.items())]
    assert done == [c for c in full if (c.kind, c.vertices) in
                    {(d.kind, d.vertices) for d in done}]
    assert L.all() == full
    assert L.pending == 0


def _queries(P, rng: random.Random, k: int = 6):
    V = P.vertices
    out = []
    for _ in range(k):
        i, j = rng.randrange(P.n), rng.randrange(P.n)
        a, b = V[i], V[j]
        mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        out += [(a, b), (mid, mid), (a, a)]
    return out


@SETTINGS
@given(streets(max_vertices=14))
def test_alternatives_lazy_critical_lines_streets(inst):
    P = inst.polygon()
    _check_lazy(P, _queries(P, random.Random(P.n)))


@SETTINGS
@given(degenerate_streets())
def test_alternatives_lazy_critical_lines_degenerate(inst):
    P = inst.polygon()
    _check_lazy(P, _queries(P, random.Random(P.n)))


def test_alternatives_lazy_critical_lines_families():
    for inst in (zigzag_street(4), comb_street(2), spiral_street(6)):
        P = inst.polygon()
        _check_lazy(P, _queries(P, random.Random(1), 10))


# -- group_rational against group_reference ------------------------------------------------


def test_alternatives_group_rational():
    rng = random.Random(7)
    for _ in range(300):
        k = rng.randrange(0, 25)
        found = [(Q(rng.randrange(-3, 12), rng.choice((1, 2, 3, 4))), i) for i in range(k)]
        rng.shuffle(found)
        lo, hi = Q(rng.randrange(-2, 3), 2), Q(rng.randrange(2, 9), 3)
        got = nextevent.group_rational(found, lo, hi)
        ref = nextevent.group_reference(found, lo, hi)
        assert got == ref
        # the representative is the very object the reference keeps (the first found)
        assert all(g[0] is r[0] for g, r in zip(got, ref, strict=True))


# -- whole walks, every switch against the engine before them --------------------------------


def _trace(street, on: bool, max_moves: int = 80, dense: float = 2.0):
    """The walk with every switch ``on`` or off; ``dense``: the lazy lines'
    ``DENSE_SHARE`` (2.0: never all at once, the lazy path proper; 0.5: the default)."""
    from exactstreet.numbers.algebraic import to_decimal
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate

    old = {s: getattr(world_mod.World, s) for s in SWITCHES}
    old_sort, old_dense = nextevent.RATIONAL_SORT, LazyCriticalLines.DENSE_SHARE
    try:
        for s in SWITCHES:
            setattr(world_mod.World, s, on)
        nextevent.RATIONAL_SORT = on
        LazyCriticalLines.DENSE_SHARE = dense
        w = simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=max_moves)
    finally:
        for s, v in old.items():
            setattr(world_mod.World, s, v)
        nextevent.RATIONAL_SORT = old_sort
        LazyCriticalLines.DENSE_SHARE = old_dense
    out = [(s.record.reason, s.record.toward, tuple(to_decimal(c, 40) for c in s.record.stop),
            tuple(to_decimal(c, 40) for c in s.record.start), to_decimal(s.record.length, 40),
            tuple((e.kind, e.vertices, e.change) for e in s.record.events),
            s.record.truth, s.record.command, s.policy_before, s.policy_after) for s in w.steps]
    return w.outcome, out, w.start_truth


def _assert_same_walk(street, dense: float = 2.0) -> None:
    fast, ref = _trace(street, True, dense=dense), _trace(street, False)
    assert fast == ref


@pytest.mark.parametrize("inst", [zigzag_street(3), zigzag_street(6), comb_street(2),
                                  spiral_street(8)], ids=["zz3", "zz6", "comb2", "spiral8"])
def test_alternatives_lazy_lines_on_family_walks(inst):
    _assert_same_walk(inst.street())


def test_alternatives_lazy_lines_dense_on_a_comb():
    """The default dense switch (a comb's first moves evaluate most rows: the rest at once)."""
    _assert_same_walk(comb_street(3).street(), dense=0.5)


def test_alternatives_lazy_lines_on_examples():
    """The bundled examples that are streets (degenerate ones among them: collinear
    vertices, a funnel split, a ray along an edge)."""
    from exactstreet.streets import examples, formats

    n = 0
    for k, name in enumerate(sorted(examples.STREETS)):
        # the lazy path proper, and every other example with the default dense switch
        _assert_same_walk(formats.parse_json(examples.load(name)).street(),
                          dense=2.0 if k % 2 == 0 else 0.5)
        n += 1
    assert n >= 10


@SETTINGS
@given(degenerate_streets())
def test_alternatives_lazy_lines_on_degenerate_walks(inst):
    _assert_same_walk(inst.street())


@settings(deadline=None, max_examples=n_examples(6, full=30))
@given(streets(max_vertices=14))
def test_alternatives_lazy_lines_on_generated_walks(inst):
    _assert_same_walk(inst.street())


def _ident(seg):
    kind, payload, _, _ = seg
    return (kind, payload.vertices) if kind == "line" else (kind, payload)


def _turning_moves(inst, on: bool, moves: int = 14):
    """Motion primitives that stop inside pieces and turn on lines (not a strategy's walk),
    with the lazy lines and rational paths on or off."""
    from exactstreet.numbers.algebraic import to_decimal
    from exactstreet.robot.world import World

    old = {s: getattr(World, s) for s in SWITCHES}
    old_sort, old_dense = nextevent.RATIONAL_SORT, LazyCriticalLines.DENSE_SHARE
    try:
        for s in SWITCHES:
            setattr(World, s, on)
        nextevent.RATIONAL_SORT = on
        LazyCriticalLines.DENSE_SHARE = 2.0
        S = inst.street()
        w = World(S, record_truth=True)
        out = []
        for i in range(moves):
            k = turning_target(w, i)
            if k is None:
                break
            w._move(None, k, turning_length(i))
            r = w.trace[-1]
            out.append((r.toward, r.reason, tuple(to_decimal(c, 30) for c in r.stop),
                        tuple((e.kind, e.vertices, e.change) for e in r.events), r.truth,
                        [_ident(w.segs[j]) for j in sorted(w.on)]))
            out.append((tuple((g.vertex, g.label.value) for g in w.reading.gaps),
                        bool(w.reading.target_visible)))
            if w.at_target():
                break
        return out
    finally:
        for s, v in old.items():
            setattr(World, s, v)
        nextevent.RATIONAL_SORT = old_sort
        LazyCriticalLines.DENSE_SHARE = old_dense


def test_alternatives_lazy_lines_on_turning_motions():
    for inst in (zigzag_street(3), comb_street(2), spiral_street(5)):
        fast, ref = _turning_moves(inst, True, 10), _turning_moves(inst, False, 10)
        assert fast == ref


@pytest.mark.parametrize("inst", [zigzag_street(3), comb_street(2), spiral_street(5)],
                         ids=["zigzag", "comb", "spiral"])
def test_alternatives_lazy_lines_through_a_point(inst):
    """The segments through a rational point (the robot's stops) with lazy lines: the same
    segments as the exact scan of the whole list, at every vertex and at the ends and
    midpoints of segments (points where many critical lines meet)."""
    from exactstreet.robot.world import World

    old = LazyCriticalLines.DENSE_SHARE
    LazyCriticalLines.DENSE_SHARE = 2.0
    try:
        street = inst.street()
        ref = World(street, record_truth=False, lazy_lines=False)
        lazy = World(street, record_truth=False, lazy_lines=True)
        assert lazy._lazy.pending > 0  # at the start only the lines through s are built
        pts = list(street.polygon.vertices)
        for _, _, a, b in ref.segs[::3]:
            mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
            pts += [a, b, mid]
        hits = 0
        for q in pts:
            want = [_ident(ref.segs[i]) for i in sorted(ref._segs_through_reference(q))]
            got = [_ident(lazy.segs[i]) for i in sorted(lazy._segs_through_rational(q))]
            assert got == want, q
            hits += len(want)
        assert hits > len(pts)
    finally:
        LazyCriticalLines.DENSE_SHARE = old
