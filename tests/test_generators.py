"""Laws of the strategies in :mod:`exactstreet.testing`: every family is valid by construction,
street families are streets, non-street families are not, degenerate families are degenerate,
instances survive the file format, and shrinking reaches small instances."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, Phase, find, given, settings
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument
from profiles import n_examples

from exactstreet import testing as T
from exactstreet.geometry.kernel import cross
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.simplicity import find_simplicity_violation
from exactstreet.numbers.rational import Q
from exactstreet.streets.street import decide_street

FAST = settings(max_examples=n_examples(30), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
# find() shrinks whatever the profile (ci has no shrink phase): the shrink tests below ask it to
FIND = settings(max_examples=n_examples(300), database=None, deadline=None, phases=tuple(Phase),
                suppress_health_check=list(HealthCheck))

STREET_FAMILIES = {
    "corridors": T.corridors(),
    "rooms_with_pockets": T.rooms_with_pockets(),
    "zigzag_funnels": T.zigzag_funnels(),
    "spirals": T.spirals(),
    "random_streets": T.random_streets(),
    "degenerate_streets": T.degenerate_streets(),
    "streets": T.streets(),
}


def _exact(inst: T.StreetInstance) -> bool:
    return all(type(c) is Q or isinstance(c, (int, Fraction)) and not isinstance(c, bool)
               for v in inst.vertices for c in v)


# -- degeneracy measures ------------------------------------------------------------------


def _degeneracies(inst: T.StreetInstance) -> dict[str, bool]:
    P = inst.polygon()
    V, n = P.vertices, P.n
    reflex = P.reflex_vertices()
    ray_through_vertex = False
    for r in reflex:
        p, v, q = V[r - 1], V[r], V[(r + 1) % n]
        for d in ((v[0] - q[0], v[1] - q[1]), (v[0] - p[0], v[1] - p[1])):
            if P.ray_first_hit(v, d).vertex is not None:
                ray_through_vertex = True
    collinear_reflex = any(
        cross(V[u], V[w], V[x]) == 0
        for i, u in enumerate(reflex) for w in reflex[i + 1:] for x in range(n)
        if x not in (u, w))
    S = inst.street()
    return {
        "flat": any(P.is_flat(k) for k in range(n)),
        "ray_through_vertex": ray_through_vertex,
        "reflex_endpoint": P.is_reflex(S.s) or P.is_reflex(S.t),
        "collinear_reflex": collinear_reflex,
    }


# -- validity and street-ness ---------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(STREET_FAMILIES))
def test_street_families_are_valid_streets(name: str) -> None:
    @FAST
    @given(STREET_FAMILIES[name])
    def check(inst: T.StreetInstance) -> None:
        assert _exact(inst)
        street = inst.street()  # validates: raises on a non-simple polygon
        decision = decide_street(street)
        assert decision.street, (inst.family, T.instance_to_json(inst), decision.reason)

    check()


@FAST
@given(T.non_streets())
def test_non_streets_are_not_streets(inst: T.StreetInstance) -> None:
    assert _exact(inst)
    decision = decide_street(inst.street())
    assert not decision.street, (inst.family, T.instance_to_json(inst))
    assert decision.witness is not None


@FAST
@given(T.simple_polygons(max_vertices=24))
def test_simple_polygons_are_simple(vertices: tuple) -> None:
    assert 3 <= len(vertices) <= 24
    Polygon.from_points(vertices)


@FAST
@given(st.integers(3, 12).flatmap(lambda m: st.tuples(st.just(m), T.random_streets(m))))
def test_random_streets_respect_max_vertices(args: tuple) -> None:
    m, inst = args
    assert inst.n <= m
    assert decide_street(inst.street()).street


@FAST
@given(T.zigzag_funnels(min_teeth=1))
def test_zigzags_have_reflex_vertices_on_both_chains(inst: T.StreetInstance) -> None:
    # a funnel needs a gap on each wall: reflex vertices in both chains, turns alternating
    S = inst.street()
    P = S.polygon
    left = [k for k in S.left_chain() if P.is_reflex(k)]
    right = [k for k in S.right_chain() if P.is_reflex(k)]
    assert left and right


def test_families_cover_orientations_and_rationals() -> None:
    seen = {"cw": 0, "ccw": 0, "rational": 0, "total": 0}

    @FAST
    @given(T.streets())
    def collect(inst: T.StreetInstance) -> None:
        seen["total"] += 1
        P = inst.polygon()
        seen["cw" if P.input_orientation.name == "CLOCKWISE" else "ccw"] += 1
        if any(Q(c).denominator != 1 for v in inst.vertices for c in v):
            seen["rational"] += 1

    collect()
    assert seen["cw"] > 0 and seen["ccw"] > 0 and seen["rational"] > 0, seen


# -- degeneracies ---------------------------------------------------------------------------


#: The degeneracy each branch of ``degenerate_streets`` guarantees by construction.
GUARANTEED = {
    "degenerate-room": ("ray_through_vertex", "collinear_reflex"),
    "degenerate-staircase": ("collinear_reflex",),
    "degenerate-flat": ("flat",),
}


def test_degenerate_streets_are_degenerate() -> None:
    counts = {"flat": 0, "ray_through_vertex": 0, "reflex_endpoint": 0, "collinear_reflex": 0}
    total = [0]

    @settings(FAST, max_examples=n_examples(60))
    @given(T.degenerate_streets())
    def collect(inst: T.StreetInstance) -> None:
        found = _degeneracies(inst)
        for key in GUARANTEED[inst.family.split(":")[0]]:
            assert found[key], (key, inst.family, T.instance_to_json(inst))
        total[0] += 1
        for key, hit in found.items():
            counts[key] += hit

    collect()
    share = {k: v / total[0] for k, v in counts.items()}
    # which branch is drawn varies with the seed: ask for a good share of the common kinds only
    assert share["collinear_reflex"] >= 0.5, share
    assert share["ray_through_vertex"] >= 0.3, share
    assert share["reflex_endpoint"] > 0, share


@FAST
@given(T.with_flat_vertices(T.streets()))
def test_flat_vertices_keep_streets(inst: T.StreetInstance) -> None:
    P = inst.polygon()
    assert any(P.is_flat(k) for k in range(P.n))
    assert decide_street(inst.street()).street


def test_rooms_have_mouths_on_the_wall_line() -> None:
    # every notch mouth is a pair of reflex vertices on the wall line: a ray along the wall
    # from one mouth vertex passes exactly through the other
    hits = [0, 0]

    @FAST
    @given(T.rooms_with_pockets(max_pockets=2))
    def collect(inst: T.StreetInstance) -> None:
        found = _degeneracies(inst)
        if inst.polygon().reflex_vertices():
            hits[0] += 1
            hits[1] += found["ray_through_vertex"]

    collect()
    assert hits[1] >= 0.5 * hits[0], hits


# -- the file format --------------------------------------------------------------------------


@FAST
@given(T.streets())
def test_json_round_trip(inst: T.StreetInstance) -> None:
    data = T.instance_to_json(inst)
    text = json.dumps(data)
    assert "." not in text  # no decimal, no float: integers and "p/q" strings only
    back = T.instance_from_json(json.loads(text), family=inst.family)
    assert back == inst
    from exactstreet.streets.formats import parse_json

    parsed = parse_json(text)
    assert (parsed.s, parsed.t) == (inst.s, inst.t)
    assert parsed.polygon.vertices == inst.polygon().vertices


# -- shrinking ------------------------------------------------------------------------------


def test_corridors_shrink_to_a_rectangle() -> None:
    inst = find(T.corridors(), lambda i: True, settings=FIND)
    assert inst.n == 4
    assert T.instance_to_json(inst) == {"vertices": [[0, -1], [4, -1], [4, 1], [0, 1]],
                                        "s": 0, "t": 1}


def test_streets_shrink_to_small_instances() -> None:
    inst = find(T.streets(), lambda i: i.polygon().reflex_vertices() != [], settings=FIND)
    assert inst.n <= 12, T.instance_to_json(inst)
    assert max(abs(c) for v in inst.vertices for c in v) <= 10


@pytest.mark.parametrize(("make", "least"), [
    (T.zigzag_funnels, 8),      # one tooth
    (T.spirals, 8),             # two turns
    (T.degenerate_streets, 5),  # a rectangle (a corridor without turns) with one flat vertex
])
def test_families_reach_their_smallest_member(make, least: int) -> None:
    # A statement about the family, not about how a hypothesis version shrinks (6.177 left a
    # 16-vertex staircase where 6.1xx had reached 12): some member has `least` vertices and
    # generation reaches one (find returns only members satisfying the predicate, so shrinking
    # cannot change the outcome), and no member has fewer (checked on the drawn ones).
    inst = find(make(), lambda i: i.n <= least, settings=FIND)
    assert inst.n == least, (inst.family, T.instance_to_json(inst))
    assert decide_street(inst.street()).street

    @FAST
    @given(make())
    def no_smaller(i: T.StreetInstance) -> None:
        assert i.n >= least, (i.family, T.instance_to_json(i))

    no_smaller()


def test_rooms_shrink_to_one_notch_per_wall() -> None:
    def both_walls(inst: T.StreetInstance) -> bool:
        S = inst.street()
        P = S.polygon
        return all(any(P.is_reflex(k) for k in chain)
                   for chain in (S.left_chain(), S.right_chain()))

    inst = find(T.rooms_with_pockets(), both_walls, settings=FIND)
    assert inst.n <= 12, T.instance_to_json(inst)


def test_non_streets_shrink_small() -> None:
    inst = find(T.non_streets(), lambda i: True, settings=FIND)
    assert inst.n <= 12, T.instance_to_json(inst)
    assert not decide_street(inst.street()).street


# -- argument validation ------------------------------------------------------------------------


@pytest.mark.parametrize("make", [
    lambda: T.corridors(3, 2),
    lambda: T.corridors(-1, 2),
    lambda: T.corridors(0, 2, max_extra=-1),
    lambda: T.corridors(0, 2.5),
    lambda: T.spirals(4, 1),
    lambda: T.zigzag_funnels(2, 1),
    lambda: T.zigzag_funnels(max_step=0),
    lambda: T.rooms_with_pockets(-1),
    lambda: T.rooms_with_pockets(max_floor=0),
    lambda: T.random_streets(2),
    lambda: T.random_streets(True),
    lambda: T.simple_polygons(2),
    lambda: T.non_streets(max_turns=0),
    lambda: T.degenerate_streets(max_pockets=-2),
    lambda: T.streets(max_vertices=1),
    lambda: T.with_flat_vertices(T.corridors(), max_inserted=0),
    lambda: T.with_flat_vertices([]),
])
def test_invalid_arguments_are_refused_before_building(make) -> None:
    with pytest.raises(InvalidArgument):
        make()


# -- deterministic builders -------------------------------------------------------------------

BUILDERS = {
    "zigzag": (T.zigzag_street, lambda k: 4 * k + 2),
    "spiral": (T.spiral_street, lambda k: 2 * k + 4),
    "comb": (T.comb_street, lambda k: 8 * k + 4),
}


@pytest.mark.parametrize("name", sorted(BUILDERS))
@pytest.mark.parametrize("k", [1, 2, 3, 7, 14])
def test_builders_are_streets_small(name: str, k: int) -> None:
    build, count = BUILDERS[name]
    inst = build(k)
    assert inst.n == count(k)
    assert find_simplicity_violation(inst.vertices) is None  # the exact O(n^2) reference
    assert decide_street(inst.street()).street


@pytest.mark.parametrize("name", sorted(BUILDERS))
@pytest.mark.parametrize("n", [1000, 10_000])
def test_builders_are_valid_at_benchmark_sizes(name: str, n: int) -> None:
    build, count = BUILDERS[name]
    k = next(k for k in range(1, n) if count(k) >= n)
    inst = build(k)
    assert n <= inst.n <= n + 8
    S = inst.street()  # the filtered simplicity test of exactstreet.geometry.filters
    if n <= 1000:
        assert decide_street(S).street


def test_builders_refuse_bad_sizes() -> None:
    for build in (T.zigzag_street, T.comb_street):
        with pytest.raises(ValueError):
            build(-1)
    with pytest.raises(ValueError):
        T.zigzag_street(0)
    with pytest.raises(ValueError):
        T.spiral_street(1.5)  # type: ignore[arg-type]
