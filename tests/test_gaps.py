"""The gap sensor: hand-checked readings at degenerate points, the definition by brute force,
and the labelling laws."""

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from reference.visibility_reference import (
    any_polygon,
    critical_rays_reference,
    gaps_reference,
    query_points,
    segment_in_polygon_reference,
    spike_polygons,
)

from exactstreet.errors import InputError
from exactstreet.geometry.polygon import Polygon
from exactstreet.robot.gaps import GapLabel, sense_gaps, target_visible

L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
SPIKES = [(0, 0), (3, 0), (4, 2), (5, 0), (5, 4), (4, 4), (3, 2), (2, 4), (0, 4)]
# CGAL's test_simple_polygon_3 shape: reflex vertices (4,2), (7,2), (11,2) on the line y = 2
SAW = [(0, 0), (13, 0), (13, 4), (11, 2), (9, 4), (7, 2), (4, 2), (0, 5)]
SETTINGS = settings(max_examples=n_examples(25, full=80),
                    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


def reading(pts, p, **kw):
    R = sense_gaps(Polygon.from_points(pts), p, **kw)
    return [((int(g.point[0]), int(g.point[1])), g.label.value, g.ray, g.collinear)
            for g in R.gaps]


@pytest.mark.parametrize(("p", "expected"), [
    ((1, 1), []),                                 # sees the whole L
    ((3, 1), [((2, 2), "R", 0, False)]),          # hidden arm to the right of the ray
    ((1, 3), [((2, 2), "L", 0, False)]),
    ((0, 2), [((2, 2), "L", 0, False)]),          # on the inflection ray of edge (2,2)-(4,2)
    ((2, 0), [((2, 2), "R", 0, False)]),          # on the inflection ray of edge (2,2)-(2,4)
    ((2, 2), []),                                 # at the reflex vertex itself
    ((4, 2), [((2, 2), "R", 0, False)]),          # at a convex neighbour, along the edge
    (("3/2", "5/2"), [((2, 2), "L", 0, False)]),  # the ray through (2, 2) ends at corner (4, 0)
])
def test_l_shape(p, expected):
    assert reading(L_SHAPE, p) == expected


def test_inflection_point_gap_has_positive_jump():
    # on the inflection ray the window runs along the edge (2,2)-(4,2) to its far end (4, 2)
    R = sense_gaps(Polygon.from_points(L_SHAPE), (0, 2))
    (g,) = R.gaps
    assert g.window == ((2, 2), (4, 2))
    assert not R.cyclic  # (0, 2) lies on an edge: the order is linear


def test_separating_bitangent_gives_collinear_l_and_r():
    # the tips (3, 2) and (4, 2) on the line y = 2 through p: an L and an R gap at one angle
    assert reading(SPIKES, (1, 2)) == [((3, 2), "L", 0, True), ((4, 2), "R", 0, True)]
    R = sense_gaps(Polygon.from_points(SPIKES), (1, 2))
    assert {g.window[1] for g in R.gaps} == {(5, 2)}
    assert R.cyclic and R.labels() == "LR"


def test_same_side_collinear_gaps_on_a_saw():
    # from (2, 2) on the line y = 2: three reflex vertices, each with its edges above the line
    assert reading(SAW, (2, 2)) == [((4, 2), "L", 0, True), ((7, 2), "L", 0, True),
                                    ((11, 2), "L", 0, True)]
    # from the vertex (9, 4), the saw's peak (CGAL's case 9): looking along its own edges, its
    # reflex neighbours are gaps (the rays run on to (5, 0) and (13, 0)); the linear order runs
    # counter-clockwise from the edge leaving (9, 4), towards (7, 2)
    assert reading(SAW, (9, 4)) == [((7, 2), "R", 0, False), ((11, 2), "L", 1, False)]


def test_target_flag_and_errors():
    P = Polygon.from_points(L_SHAPE)
    assert sense_gaps(P, (3, 1), target=(1, 3)).target_visible is True
    assert sense_gaps(P, (3, 1), target=(1, 4)).target_visible is False
    assert sense_gaps(P, (3, 1)).target_visible is None
    assert target_visible(P, (0, 0), (2, 4)) is True
    with pytest.raises(InputError, match=r"\(3, 3\) lies outside"):
        sense_gaps(P, (3, 3))
    with pytest.raises(InputError, match=r"q \(9, 9\) lies outside"):
        target_visible(P, (1, 1), (9, 9))


# -- against the definition, by brute force ---------------------------------------------------


@st.composite
def instances(draw):
    P = draw(st.one_of(any_polygon(), spike_polygons()))
    return P, draw(query_points(P))


@SETTINGS
@given(instances())
@example((Polygon.from_points(SAW), (2, 2)))
@example((Polygon.from_points(SAW), (9, 4)))
@example((Polygon.from_points(SPIKES), (3, 2)))
def test_alternatives_gaps(inst):
    P, p = inst
    R = sense_gaps(P, p)
    assert [(g.vertex, g.label.value, g.window[1]) for g in R.gaps] == gaps_reference(P.vertices, p)
    for g in R.gaps:
        assert g.window[0] == g.point == P.vertices[g.vertex]
        assert segment_in_polygon_reference(P.vertices, p, g.window[1])


@SETTINGS
@given(instances())
def test_gaps_are_exactly_the_depth_jumps(inst):
    """A direction carries a gap iff the depth jumps there (the boundary's limits from the two
    sides differ); for a single gap, the near side is the label's side."""
    P, p = inst
    R = sense_gaps(P, p)
    rays = critical_rays_reference(P.vertices, p)
    gap_vertices = {g.vertex for g in R.gaps}
    for _, vs, before, after, _ in rays:
        here = [v for v in vs if v in gap_vertices]
        if before is None or after is None:
            continue  # a boundary direction of the cone: only one side exists
        assert bool(here) == (before != after)
        if len(here) == 1:
            (g,) = [g for g in R.gaps if g.vertex == here[0]]
            d = (g.point[0] - p[0], g.point[1] - p[1])

            def t(x, d=d):
                return (x[0] - p[0]) * d[0] + (x[1] - p[1]) * d[1]

            # L: far clockwise (before), near counter-clockwise (after)
            assert (t(after) < t(before)) == (g.label == GapLabel.L)


@SETTINGS
@given(instances())
def test_mirror_swaps_labels_and_reverses_order(inst):
    P, p = inst
    M = Polygon.from_points([(-x, y) for x, y in P.vertices])
    a = sense_gaps(P, p)
    b = sense_gaps(M, (-p[0], p[1]))
    mirrored = sorted(((-g.point[0], g.point[1]), "R" if g.label.value == "L" else "L")
                      for g in a.gaps)
    assert sorted((g.point, g.label.value) for g in b.gaps) == mirrored
    if not a.cyclic:
        # linear order: the mirror runs the cone the other way; collinear gaps stay by distance
        groups_a = [[g.point for g in a.gaps if g.ray == r]
                    for r in sorted({g.ray for g in a.gaps})]
        groups_b = [[(-x, y) for x, y in (g.point for g in b.gaps if g.ray == r)]
                    for r in sorted({g.ray for g in b.gaps})]
        assert groups_b == groups_a[::-1]


@SETTINGS
@given(instances())
def test_collinear_flags_and_order(inst):
    P, p = inst
    R = sense_gaps(P, p)
    rays = [g.ray for g in R.gaps]
    assert rays == sorted(rays)
    for g in R.gaps:
        assert g.collinear == (rays.count(g.ray) > 1)
    for g, h in zip(R.gaps, R.gaps[1:], strict=False):
        if g.ray == h.ray:  # same angle: by distance
            assert (g.point[0] - p[0]) ** 2 + (g.point[1] - p[1]) ** 2 < (
                (h.point[0] - p[0]) ** 2 + (h.point[1] - p[1]) ** 2)


# -- input is parsed at the boundary, never in the walk loop (issue 19) -------------------------


def _street(name="wide-funnel"):
    import json

    from exactstreet.numbers.rational import Q
    from exactstreet.streets.examples import load
    from exactstreet.streets.street import Street

    d = json.loads(load(name))
    P = Polygon.from_points([tuple(Q(c) for c in v) for v in d["vertices"]])
    return Street.from_input(P, d["s"], d["t"])


def _stop_walk():
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate

    S = _street()
    return S, simulate(S, FunnelStrategy("scan", randomized=True, seed=3))


def test_walk_loop_parses_no_input(monkeypatch):
    """A whole walk (readings, events, ground truth at every stop) with the input parsers made
    to fail: the loop passes exact points to read_gaps / windows_at / visible_between /
    ground_truth_at, and only the boundary (sense_gaps, is_visible, ...) parses."""
    from exactstreet.geometry import visibility
    from exactstreet.robot import gaps, groundtruth, world

    def refuse(*args):
        raise AssertionError(f"input parsed inside the walk loop: {args!r}")

    S = _street()  # the street is built (parsed) before the patch
    for mod in (visibility, gaps, groundtruth, world):
        if hasattr(mod, "exact_point"):
            monkeypatch.setattr(mod, "exact_point", refuse)
    monkeypatch.setattr(visibility, "parse_rational", refuse)
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate

    w = simulate(S, FunnelStrategy("scan", randomized=True, seed=3))
    assert w.reached and len(w.steps) > 2


def test_alternatives_read_gaps():
    """The loop's entry points answer as the boundary's do, at every stop of a walk (Real
    stops after metric steps included) and toward every vertex."""
    from exactstreet.geometry.visibility import is_visible, visible_between, windows_at, windows_of
    from exactstreet.numbers.algebraic import is_real
    from exactstreet.robot.gaps import read_gaps
    from exactstreet.robot.groundtruth import ground_truth, ground_truth_at

    S, w = _stop_walk()
    P, V = S.polygon, S.polygon.vertices
    assert any(is_real(c) for p in w.path for c in p)
    for q in w.path:
        t = V[S.t]
        a, b = read_gaps(P, q, target=t), sense_gaps(P, q, target=t)
        assert (a.point, a.location, a.gaps, a.target_visible) == \
            (b.point, b.location, b.gaps, b.target_visible)
        assert windows_at(P, q) == windows_of(P, q)
        assert ground_truth_at(S, q) == ground_truth(S, q)
        for v in V:
            assert visible_between(P, q, v) == is_visible(P, q, v)
