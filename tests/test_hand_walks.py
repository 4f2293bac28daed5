"""Walks computed by hand, checked for exact equality of every path vertex and of the length.

Based on: Tabatabaei and Ghodsi, section 3.1 (stages ``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}``,
odd stages toward ``g_r``) and docs/design.md section 2.7 (the robot stops at every event point).
Each expected point is derived in the docstring from the geometry alone - a metric step
``p + d (g - p) / |g - p|`` toward a named vertex, or the crossing of the motion with a named
line - and built here with :mod:`exactstreet.numbers.algebraic` (``sqrt`` and field operations
only), never read from the simulator.  Equality is exact: ``sign(a - b) == 0``.
"""

from __future__ import annotations

import json

import pytest

from exactstreet.numbers.algebraic import exact_sum, sign, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy
from exactstreet.robot.simulate import simulate
from exactstreet.streets.examples import load
from exactstreet.streets.formats import parse_json


def _street(name):
    return parse_json(load(name)).street()


def _toward(p, g, d):
    """The point ``d`` along the segment from ``p`` toward ``g``."""
    dx, dy = g[0] - p[0], g[1] - p[1]
    n = sqrt(dx * dx + dy * dy)
    return (p[0] + d * dx / n, p[1] + d * dy / n)


def _dist(p, q):
    return sqrt((q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2)


def _cross_line(p, q, a, b):
    """Where the line ``p -> q`` meets the line through ``a`` and ``b``."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    wx, wy = q[0] - p[0], q[1] - p[1]
    lam = ((a[0] - p[0]) * ey - (a[1] - p[1]) * ex) / (wx * ey - wy * ex)
    return (p[0] + lam * wx, p[1] + lam * wy)


def _assert_path(walk, expected, legs):
    """Every stop equals ``expected`` and every move walked its leg of ``legs`` (exactly); the
    path length is the sum of the legs.

    A leg given as ``None`` is the distance between two consecutive stops, taken between the
    walk's own stops once they are proved equal to the hand-computed ones: mathematically the
    same number, but an expression the exact zero test can decide (two independently built
    towers of nested roots of depth 5 exceed the separation-bound budget of
    :mod:`exactstreet.numbers.algebraic`)."""
    assert walk.reached, walk.outcome
    assert len(walk.path) == len(expected), [tuple(map(str, p)) for p in walk.path]
    for i, (got, want) in enumerate(zip(walk.path, expected, strict=True)):
        assert sign(got[0] - want[0]) == 0 and sign(got[1] - want[1]) == 0, (i, got, want)
    assert len(legs) == len(walk.steps)
    legs = [_dist(walk.path[i], walk.path[i + 1]) if leg is None else leg
            for i, leg in enumerate(legs)]
    for i, (step, leg) in enumerate(zip(walk.steps, legs, strict=True)):
        assert sign(step.record.length - leg) == 0, (i, step.record.length, leg)
    # the length is the exact sum of the legs just proved (the same sum, term by term)
    assert sign(walk.length - exact_sum([st.record.length for st in walk.steps])) == 0


def _walk(name, **kw):
    return simulate(_street(name), FunnelStrategy("oracle", **kw), oracle=True)


def test_funnel_small_opening_angle():
    """``funnel`` (T shape): s = (1, -1), g_r = B = (2, 4), g_l = A = (0, 4), t = (-4, 6).

    The opening angle at s is that of (1, 5) and (-1, 5), about 22.6 degrees.
    Stage 1: 1 unit toward B, p1 = s + (1, 5)/sqrt(26).  Stage 2: 3 units toward A,
    p2 = p1 + 3 (A - p1)/|A - p1| (|A - p1| > 3, a 'length' stop).  Stage 3 (6 units toward
    B) is cut where t comes into view: the target line beyond A, the line through t and A,
    y = 4 - x/2; p3 = that crossing.  Then the robot walks to t; since p3, A, t are collinear
    it passes exactly through the vertex A, where gap A disappears (a stop, p4 = A), and
    ends at p5 = t.  Length 1 + 3 + |p3 - p2| + |t - p3|; shortest sqrt(26) + sqrt(20).
    """
    s, A, B, t = (Q(1), Q(-1)), (Q(0), Q(4)), (Q(2), Q(4)), (Q(-4), Q(6))
    p1 = _toward(s, B, 1)
    p2 = _toward(p1, A, 3)
    p3 = _cross_line(p2, B, t, A)
    w = _walk("funnel")
    _assert_path(w, [s, p1, p2, p3, A, t], [1, 3, None, None, _dist(A, t)])
    assert sign(w.shortest_length - sqrt(26) - sqrt(20)) == 0
    assert [r.record.reason for r in w.steps] == ["length", "length", "event", "event",
                                                  "reached"]


def test_wide_funnel_large_opening_angle():
    """``wide-funnel``: s = (0, -1), g_l = A = (-8, 1), g_r = B = (16, 1), opening angle about
    159 degrees; t = (-9, 0) at the bottom of the shaft behind A, whose corner is C = (-9, 1).

    Stages 1-4 walk 1, 3, 6, 12 units toward B, A, B, A ('length' stops p1..p4: each stage is
    shorter than the distance to its corner).  Stage 5 (24 units toward B) reaches B, as
    |B - p4| < 24: p5 = B.  There rule 3 drops g_r and the oracle names C for g_l; the walk
    toward C runs along y = 1 and stops at A (p6 = A: the gaps at A change, an event), then
    reaches C (p7) and, with t in view, t (p8).  Length 22 + |B - p4| + 24 + 1 + 1.
    Shortest: s, A, C, t = sqrt(68) + 1 + 1.  Ratio 7.0201... < 9.
    """
    s, A, B = (Q(0), Q(-1)), (Q(-8), Q(1)), (Q(16), Q(1))
    C, t = (Q(-9), Q(1)), (Q(-9), Q(0))
    p1 = _toward(s, B, 1)
    p2 = _toward(p1, A, 3)
    p3 = _toward(p2, B, 6)
    p4 = _toward(p3, A, 12)
    w = _walk("wide-funnel")
    _assert_path(w, [s, p1, p2, p3, p4, B, A, C, t], [1, 3, 6, 12, None, 24, 1, 1])
    assert sign(w.shortest_length - sqrt(68) - 2) == 0
    assert sign(w.ratio - 7) > 0 and sign(w.ratio - Q(7021, 1000)) < 0


def test_narrow_funnel_small_detour():
    """``narrow-funnel``: s = (0, -1), g_l = A = (-1, 8), g_r = B = (1, 8), opening angle about
    13 degrees; t = (-2, 5) down the shaft behind A, with corner C = (-2, 8).

    Stage 1: 1 unit toward B (p1); stage 2: 3 units toward A (p2); stage 3 (6 units toward B)
    reaches B since |B - p2| < 6: p3 = B.  Then toward C along y = 8: a stop at A (p4 = A),
    C (p5), and t (p6).  Length 4 + |B - p2| + 2 + 1 + 3.
    """
    s, A, B = (Q(0), Q(-1)), (Q(-1), Q(8)), (Q(1), Q(8))
    C, t = (Q(-2), Q(8)), (Q(-2), Q(5))
    p1 = _toward(s, B, 1)
    p2 = _toward(p1, A, 3)
    w = _walk("narrow-funnel")
    _assert_path(w, [s, p1, p2, B, A, C, t], [1, 3, None, 2, 1, 3])
    assert sign(w.ratio - 1) > 0 and sign(w.ratio - Q(117, 100)) < 0


def test_funnel_split_replaces_g_r():
    """``funnel-split``: the T funnel with a step: g_r = B = (2, 4) (vertex 2), g_l = A = (0, 4)
    (vertex 9), the step corner D = (4, 5) (vertex 4) on the same-side bitangent B D of slope
    1/2, t = (-4, 7) (vertex 7).

    Stages 1, 2: 1 toward B, 3 toward A (p1, p2, as in ``funnel``).  Stage 3 toward B is cut
    where t comes into view, on the line through t and A (y = 4 - 3x/4): p3.  Walking to t the
    robot crosses the bitangent complement beyond B (the line y = 4 + (x - 2)/2) at
    p4 = (4/5, 17/5): g_r splits into B and D, and by rule 1 g_r becomes D.  Then, on the
    segment p3 -> t, which passes through A, the robot stops at A (p5: the gap A changes), then
    where it crosses the inflection ray extending D's edge D (6, 5) beyond D (the line y = 5):
    p6 = (-4/3, 5), where D disappears; then t (p7).  The walked legs are 1, 3, then the
    distances between these stops.
    """
    s, A, B = (Q(1), Q(-1)), (Q(0), Q(4)), (Q(2), Q(4))
    D, t = (Q(4), Q(5)), (Q(-4), Q(7))
    p1 = _toward(s, B, 1)
    p2 = _toward(p1, A, 3)
    p3 = _cross_line(p2, B, t, A)
    p4 = _cross_line(p3, t, B, D)
    assert p4 == (Q(4, 5), Q(17, 5))
    p6 = _cross_line(A, t, D, (Q(6), Q(5)))
    assert p6 == (Q(-4, 3), Q(5))
    w = _walk("funnel-split")
    _assert_path(w, [s, p1, p2, p3, p4, A, p6, t],
                 [1, 3, None, None, None, _dist(A, p6), _dist(p6, t)])
    P = w.street.polygon
    splits = [e for e in w.steps[3].record.events if e.kind == "split"]
    assert [[P.input_index(v) for v in e.vertices] for e in splits] == [[2, 4]]
    assert [None if v is None else P.input_index(v) for v in w.steps[3].policy_after] == [9, 4]


def test_disappearance_on_a_straight_walk():
    """``disappearance``: s = (0, 6) sees t = (12, 6) along the top wall; the robot walks
    straight to t and stops once, at (6, 6), where it crosses the inflection ray x = 6 of the
    pocket's vertical wall and the gap at (6, 0) disappears.  Path (0, 6), (6, 6), (12, 6);
    length 12 = the shortest path; ratio exactly 1."""
    w = _walk("disappearance")
    _assert_path(w, [(Q(0), Q(6)), (Q(6), Q(6)), (Q(12), Q(6))], [6, 6])
    assert w.ratio == 1
    assert [e.kind for e in w.steps[0].record.events] == ["disappearance"]


def test_split_on_a_straight_walk():
    """``split``: s = (0, 2) sees t = (30, 6); the straight walk y = 2 + 2x/15 stops at the
    bitangent complement beyond u = (10, 0) (the line through u and (4, 6), x + y = 10):
    (120/17, 50/17); then on the inflection rays x = 10 and x = 12: (10, 10/3), (12, 18/5).
    Length sqrt(916) = the shortest path."""
    w = _walk("split")
    pts = [(Q(0), Q(2)), (Q(120, 17), Q(50, 17)), (Q(10), Q(10, 3)), (Q(12), Q(18, 5)),
           (Q(30), Q(6))]
    assert _cross_line(pts[0], pts[-1], (Q(10), Q(0)), (Q(4), Q(6))) == pts[1]
    _assert_path(w, pts, [_dist(a, b) for a, b in zip(pts, pts[1:], strict=False)])
    assert sign(w.length - sqrt(916)) == 0
    assert w.ratio == 1


@pytest.mark.parametrize("name", ["funnel", "narrow-funnel"])
def test_first_left_mirrors_the_stage_sides(name):
    """With ``first="left"`` stage 1 goes 1 unit toward g_l: p1 = s + (A - s)/|A - s|."""
    d = json.loads(load(name))
    s = tuple(Q(c) for c in d["vertices"][d["s"]])
    A = (Q(0), Q(4)) if name == "funnel" else (Q(-1), Q(8))
    w = simulate(_street(name), FunnelStrategy("oracle", first="left"), oracle=True)
    p1 = _toward(s, A, 1)
    assert sign(w.path[1][0] - p1[0]) == 0 and sign(w.path[1][1] - p1[1]) == 0


def test_lopsided_funnel_below_the_unit():
    """``lopsided-funnel`` with unit 64 (the street scaled by 1/64): s = (0, -1), g_l = A =
    (-1, 1), g_r = B = (20, 1), t = (-2, 0) behind A's shaft corner C = (-2, 1).

    Stage 1 is 64 units toward B, more than |s B| = sqrt(404): the robot reaches B (rule 3; the
    oracle names C for g_l).  Toward C along y = 1 it stops at A (the gaps at A change), then
    reaches C and, t in view, t.  Legs sqrt(404), 21, 1, 1; shortest sqrt(5) + 2; ratio
    (sqrt(404) + 23)/(sqrt(5) + 2) = 10.17... > 9: the doubling bound needs the target at
    least one unit away (tests/data/regressions/det-ratio-9-street-below-the-unit.json)."""
    s, A, B = (Q(0), Q(-1)), (Q(-1), Q(1)), (Q(20), Q(1))
    C, t = (Q(-2), Q(1)), (Q(-2), Q(0))
    w = simulate(_street("lopsided-funnel"), FunnelStrategy("oracle"), unit=64, oracle=True)
    _assert_path(w, [s, B, A, C, t], [sqrt(404), 21, 1, 1])
    assert sign(w.ratio - (sqrt(404) + 23) / (sqrt(5) + 2)) == 0 and sign(w.ratio - 9) > 0


#: A generated zig-zag street (tests/test_simulate.py::PASS_THROUGH), input indices.
ZIGZAG = {
    "vertices": [["-35/2", "15/2"], ["-35/2", 7], ["-31/2", 7], ["-29/2", 5], [-12, "9/2"],
                 [-11, 2], [-9, "3/2"], ["-17/2", "1/2"], ["-15/2", "5/2"], [-8, "7/2"],
                 [-10, 4], [-11, "13/2"], ["-27/2", 7], ["-29/2", 9], ["-33/2", 9],
                 ["-33/2", "19/2"]],
    "s": 7, "t": 15}


def test_separating_split_ends_the_funnel():
    """Rule 2 on a generated zig-zag street: s = (-17/2, 1/2) (vertex 7); g_l = A = (-9, 3/2)
    (vertex 6), g_r = (-10, 4) (vertex 10): a funnel.  Stage 1 (1 unit toward g_r) is cut where
    the robot crosses the separating bitangent of A and D = (-27/2, 7) (vertex 12): g_l splits
    into itself and the R gap D, which is set as g_r; the funnel ends there and a fresh one
    starts with stage 1 (1 unit) toward the new g_r.  The stop p1 is the crossing of the line
    s -> (-10, 4) with the line A D: with w = (-3/2, 7/2), e = D - A = (-9/2, 11/2),
    (s - A + lambda w) x e = -7/4 + (15/2) lambda = 0, so lambda = 7/30 and p1 = (-177/20, 79/60),
    after (7/30) sqrt(29/2) < 1 unit."""
    from exactstreet.testing import instance_from_json

    s, G, A, D = (Q(-17, 2), Q(1, 2)), (Q(-10), Q(4)), (Q(-9), Q(3, 2)), (Q(-27, 2), Q(7))
    p1 = _cross_line(s, G, A, D)
    assert p1 == (Q(-177, 20), Q(79, 60))
    S = instance_from_json(ZIGZAG).street()
    P = S.polygon
    w = simulate(S, FunnelStrategy("oracle"), oracle=True)
    assert w.path[1] == p1 and w.steps[0].record.reason == "event"
    assert sign(w.steps[0].record.length - Q(7, 30) * sqrt(Q(29, 2))) == 0
    first = w.steps[0]
    assert [(e.kind, [P.input_index(v) for v in e.vertices]) for e in first.record.events] == [
        ("split", [6, 12])]
    assert [P.input_index(v) for v in first.policy_before] == [6, 10]
    assert [P.input_index(v) for v in first.policy_after] == [6, 12]
    second = w.steps[1].record.command
    assert second.length == 1 and not second.resume  # a fresh funnel: stage 1 again
    assert P.input_index(w.steps[1].record.toward) == 12
