"""Critical events along motions, through the world's classifier (exactstreet.robot.events): the
bundled event examples at their exact positions, each degenerate motion by name, and properties
over generated streets (every change explained, kinds match the lines, the reading and tree
after an event point are those of a fresh reading just after it, the gap sets change exactly as
the events say)."""


import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import n_examples
from test_world import _across_flat

from exactstreet.cli.common import load_input
from exactstreet.errors import InputError
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.visibility import is_visible
from exactstreet.numbers.algebraic import is_real, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.robot.events import motion_events, param_for_length
from exactstreet.robot.gaps import sense_gaps
from exactstreet.streets.street import Street
from exactstreet.testing import degenerate_streets, streets

L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
NOTCH = [(0, 0), (4, 0), (4, -3), (6, -3), (6, 0), (10, 0), (10, 10), (0, 10)]
#: the walls (3,-2)-(4,0) and (7,-2)-(6,0) extended beyond (4,0) and (6,0) cross at (5, 2)
CROSSED = [(0, 0), (4, 0), (3, -2), (7, -2), (6, 0), (10, 0), (10, 10), (0, 10)]


def street(points, s=0, t=None):
    P = Polygon.from_points(points)
    return Street(P, s, P.n // 2 if t is None else t)


def kinds(M, polygon=None):
    f = (lambda k: k) if polygon is None else polygon.input_index
    return [(ep.point, [(e.kind, tuple(f(k) for k in e.vertices)) for e in ep.events])
            for ep in M.points]


def tree(nodes):
    return [(n.vertex, n.label, n.primitive) for n in nodes]


def example_motion(name):
    inp = load_input(name)
    P = inp.polygon
    s, t = P.internal_index(inp.s), P.internal_index(inp.t)
    return P, motion_events(inp.street(), s, t)


# -- the bundled examples, at their exact positions -------------------------------------------


def test_example_appearance():
    P, M = example_motion("appearance")
    assert kinds(M, P) == [((6, 6), [("appearance", (3,))])]
    ev = M.points[0].events[0]
    assert ev.line.kind == "inflection" and ev.change.after == (1,)
    assert tree(M.points[0].tree_after) == [(P.internal_index(3), "L", True)]


def test_example_disappearance():
    P, M = example_motion("disappearance")
    assert [g.vertex for g in M.start_reading.gaps] == [P.internal_index(1)]
    assert [n.primitive for n in M.start_tree] == [False]
    assert kinds(M, P) == [((6, 6), [("disappearance", (1,))])]


def test_example_merge():
    P, M = example_motion("merge")
    assert kinds(M, P) == [((18, Q(18, 5)), [("appearance", (6,))]),
                           ((20, Q(10, 3)), [("appearance", (8,))]),
                           ((Q(390, 17), Q(50, 17)), [("merge", (8, 6))])]
    merge = M.points[2].events[0]
    assert merge.line.kind == "bitangent" and merge.line.bitangent == "same-side"
    node = M.points[2].tree_after[0]  # the merged gap remembers its children
    assert [k.vertex for k in node.children] == [P.internal_index(8), P.internal_index(6)]
    assert node.primitive and merge.change.before == (2, 1) and merge.change.after == (3,)


def test_example_split():
    P, M = example_motion("split")
    assert kinds(M, P) == [((Q(120, 17), Q(50, 17)), [("split", (1, 3))]),
                           ((10, Q(10, 3)), [("disappearance", (1,))]),
                           ((12, Q(18, 5)), [("disappearance", (3,))])]
    # a split of a start gap: both parts non-primitive, the near one keeps its handle
    assert tree(M.points[0].tree_after) == [(P.internal_index(1), "R", False),
                                            (P.internal_index(3), "R", False)]
    assert M.points[0].events[0].change.before == (1,)
    assert M.points[0].events[0].change.after == (1, 2)


def test_split_restores_the_children_of_a_merge():
    # walk the merge example forward, then back: the split restores the merged gaps' handles
    inp = load_input("merge")
    P = inp.polygon
    from exactstreet.robot.world import World

    w = World(inp.street())
    w.walk_toward(P.internal_index(0), Q(26))  # past the merge at x = 390/17
    merged = w.gnt.nodes[P.internal_index(8)]
    kids = [(k.handle, k.vertex) for k in merged.children]
    w.walk_toward(P.internal_index(2))  # back to s: crosses the complement again
    split = [e for r in w.trace for e in r.events if e.kind == "split"]
    assert split and split[0].change.before == (merged.handle,)
    assert sorted(split[0].change.after) == sorted(h for h, _ in kids)


# -- degenerate motions, by name ---------------------------------------------------------------


def test_motion_through_a_vertex():
    # the L-shape's diagonal from (3, 1) toward the corner (0, 4) runs exactly through the
    # reflex vertex (2, 2) (grazing: closed visibility); the gap at (2, 2) disappears there and
    # a new one appears on the other side, primitive, with the other label
    M = motion_events(street(L_SHAPE, 0, 4), (3, 1), 5)
    assert kinds(M) == [((2, 2), [("disappearance", (3,)), ("appearance", (3,)),
                                  ("target-seen", (4,))])]
    assert [g.label.value for g in M.start_reading.gaps] == ["R"]
    assert tree(M.points[0].tree_after) == [(3, "L", True)]
    assert M.stop_reason == "reached" and M.end == (0, 4)


def test_motion_along_an_inflection_ray():
    # in the L-shape the line y = 2 left of (2, 2) is the inflection ray of edge (2,2)-(4,2):
    # walking along it the gap at (2, 2) stays (edge-on, its pocket empty) until reached
    S = street(L_SHAPE, 0, 4)
    M = motion_events(S, (0, 2), 3)  # vertex 3 is (2, 2)
    assert M.start_reading.gaps[0].vertex == 3
    assert kinds(M) == [((2, 2), [("reached", (3,))])]
    # part-way: nothing changes, yet the line is met all along (a stretch, no crossing)
    M2 = motion_events(S, ("1/2", 2), 3, length=Q(1, 2))
    assert M2.points == () and [g.vertex for g in M2.final_reading.gaps] == [3]
    assert M2.end == (1, 2) and M2.stop_reason == "length"


def test_motion_along_a_bitangent():
    # the split example: walk along the bitangent complement from (4, 6) to u = (10, 0); both
    # gaps are seen collinear all the way and the robot arrives at u
    inp = load_input("split")
    P = inp.polygon
    u = P.internal_index(1)
    M = motion_events(inp.street(), (4, 6), u)
    mid = sense_gaps(P, (7, 3))
    assert [g.collinear for g in mid.gaps] == [True, True]
    assert kinds(M, P) == [((10, 0), [("reached", (1,))])]
    assert tree(M.final_tree) == [(P.internal_index(3), "R", False)]


def test_motion_starting_on_a_critical_line():
    # start on x = 6, the inflection ray of (6, 0) in the notch room, moving left: the gap at
    # (6, 0) disappears at once, reported at the start point
    M = motion_events(street(NOTCH, 0, 7), (6, 5), 7)  # toward (0, 10)
    first = M.points[0]
    assert first.point == (6, 5)
    assert [(e.kind, e.vertices) for e in first.events] == [("disappearance", (4,))]
    assert first.events[0].line.vertices[0] == 4  # vertex 4 is (6, 0)
    assert kinds(M)[1] == ((4, Q(20, 3)), [("appearance", (1,))])


def test_two_events_at_one_point():
    # the inflection rays of (4, 0) and (6, 0) cross at (5, 2); the motion from (15/4, 0)
    # toward (10, 10) passes exactly there: one event point, both events
    M = motion_events(street(CROSSED, 0, 6), ("15/4", 0), 6)
    hit = [ep for ep in M.points if ep.point == (5, 2)]
    assert len(hit) == 1
    assert [(e.kind, e.vertices) for e in hit[0].events] == [("disappearance", (1,)),
                                                             ("appearance", (4,))]
    assert tree(hit[0].tree_after) == [(4, "L", True)]


def test_motion_from_a_vertex():
    _, M = example_motion("appearance")  # from s = (0, 6), a vertex
    assert M.start_reading.location.name == "BOUNDARY" and not M.start_reading.cyclic
    assert M.start == (0, 6)


def test_motion_reaching_its_vertex():
    M = motion_events(street(L_SHAPE, 0, 4), (3, 1), 3)
    assert M.stop_reason == "reached" and M.end == (2, 2)
    assert [e.kind for e in M.points[-1].events] == ["reached", "target-seen"]
    assert M.final_reading.gaps == ()


def test_metric_step_and_param_for_length():
    lam = param_for_length((3, 1), (2, 2), 1)
    assert is_real(lam) and lam == 1 / sqrt(2)
    M = motion_events(street(L_SHAPE, 0, 4), (3, 1), 3, length=1)
    assert M.stop_reason == "length" and M.points == ()
    assert M.end[0] == 3 - 1 / sqrt(2)
    assert param_for_length((3, 1), (2, 2), 5) == 1
    with pytest.raises(ValueError):
        param_for_length((3, 1), (2, 2), -1)
    assert motion_events(street(L_SHAPE, 0, 4), (3, 1), 3, length=0).points == ()


def test_target_sighting():
    M = motion_events(street(L_SHAPE, 0, 4), (3, 1), 5)  # t = (2, 4) comes into view
    seen = [(ep.point, e.kind) for ep, e in M.events() if e.kind.startswith("target")]
    assert seen == [((2, 2), "target-seen")]


def test_bad_input():
    S = street(L_SHAPE, 0, 4)
    with pytest.raises(InputError, match="out of range"):
        motion_events(S, (3, 1), 9)
    with pytest.raises(InputError, match="outside"):
        motion_events(S, (3, 3), 0)
    with pytest.raises(InputError, match="leaves"):
        motion_events(S, (3, 1), 4)  # (2, 4) is not seen from (3, 1)
    with pytest.raises(InputError, match="float"):
        motion_events(S, (3, 1), 0, length=0.5)
    with pytest.raises(InputError, match=">= 0"):
        motion_events(S, (3, 1), 0, length=-1)
    with pytest.raises(InputError, match="no motion"):
        motion_events(S, (0, 0), 0)


# -- properties over generated streets --------------------------------------------------------


def _apply(gaps, events):
    out = set(gaps)
    for e in events:
        if e.kind.removeprefix("unexplained-") in ("disappearance", "reached"):
            out.discard(e.vertices[0])
        elif e.kind == "merge":
            out.discard(e.vertices[1])
        elif e.kind.removeprefix("unexplained-") == "appearance":
            out.add(e.vertices[0])
        elif e.kind == "split":
            out.add(e.vertices[1])
    return out


@st.composite
def motions(draw, family):
    inst = draw(family)
    S = inst.street()
    P = S.polygon
    V = P.vertices
    k = draw(st.integers(0, P.n - 1))
    if draw(st.booleans()):
        p = V[k]
    else:
        a, b, c = V[k - 1], V[k], V[(k + 1) % P.n]
        p = ((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3)
        if P.locate(p).name != "INTERIOR":
            p = ((b[0] + c[0]) / 2, (b[1] + c[1]) / 2)
    targets = [j for j in range(P.n) if V[j] != p and is_visible(P, p, V[j])
               and (P.is_reflex(j) or j == S.t)]
    if not targets:
        return draw(st.nothing())
    j = draw(st.sampled_from(targets))
    length = Q(draw(st.integers(1, 12)), 4) if draw(st.booleans()) else None
    return S, p, j, length


def _check_motion(S, p, j, length):
    P = S.polygon
    M = motion_events(S, p, j, length=length)
    gaps = {g.vertex for g in M.start_reading.gaps}
    pts = [ep.point for ep in M.points] + [M.end]
    for idx, ep in enumerate(M.points):
        for e in ep.events:
            assert not e.kind.startswith("unexplained"), (e, ep.point)
            if e.line is None:
                continue
            if e.kind in ("appearance", "disappearance"):
                assert e.line.kind == "inflection" and e.line.vertices[0] == e.vertices[0]
            if e.kind in ("merge", "split"):
                # a bitangent complement, or the inflection ray along an edge of two reflex
                # vertices (the degenerate bitangent)
                # (across straight-angle vertices: the edge 8-9-10 with 9 flat explains (8, 10))
                assert e.line.vertices == e.vertices or (
                    e.line.kind == "inflection" and e.line.vertices[0] == e.vertices[0]
                    and _across_flat(P, *e.line.vertices) == e.vertices[1])
                assert e.line.kind == "bitangent" or P.is_reflex(e.vertices[1])
        # the gap sets change as the events say, and the tree tracks the reading after
        gaps = _apply(gaps, ep.events)
        assert gaps == {g.vertex for g in ep.reading_after.gaps}
        assert [n.vertex for n in ep.tree_after] == [g.vertex for g in ep.reading_after.gaps]
        # the reading after the point is a fresh one a third of the way to the next point
        a, b = pts[idx], pts[idx + 1]
        if a != b:
            x = (a[0] + (b[0] - a[0]) / 3, a[1] + (b[1] - a[1]) / 3)
            fresh = sense_gaps(P, x)
            assert {(g.vertex, g.label) for g in fresh.gaps} == {
                (g.vertex, g.label) for g in ep.reading_after.gaps}
    assert gaps == {g.vertex for g in M.final_reading.gaps}
    if M.stop_reason == "reached":
        assert M.end == P.vertices[j]


#: 60 examples per family in the default run; EVENTS_EXAMPLES=1500 for a deep one
PROPS = settings(max_examples=n_examples(30, env="EVENTS_EXAMPLES", full=60),
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@PROPS
@given(motions(streets(max_vertices=20)))
def test_events_explain_every_change(m):
    _check_motion(*m)


@PROPS
@given(motions(degenerate_streets()))
def test_events_explain_every_change_degenerate(m):
    _check_motion(*m)


def test_every_row_of_the_rule_table_is_one_named_rule():
    """docs/events.md, "Classification and GNT rules": every row of the table is named (in
    quotes) by the docstring of a rule of ``classify.EventClassifier``, every rule names a row,
    and the rules run in ``EventClassifier.RULES`` (the pair-line ones through
    ``along_pair_lines``)."""
    import re
    from pathlib import Path

    from exactstreet.robot.classify import EventClassifier

    def plain(text):
        return " ".join(text.replace("``", "").replace("`", "").replace("**", "").split())

    page = (Path(__file__).resolve().parents[1] / "docs" / "events.md").read_text()
    table = page.split("## Classification and GNT rules")[1].split("\n### ")[0]
    rows = {plain(line.split("|")[1]) for line in table.splitlines()
            if line.startswith("| ") and not line.startswith("| change") and "---" not in line}
    assert len(rows) == 10, rows
    rules = list(EventClassifier.RULES) + [EventClassifier.appears_along_its_edge,
                                           EventClassifier.merge_along,
                                           EventClassifier.split_along]
    named = {}
    for rule in rules:
        head = plain(rule.__doc__.split("\n\n")[0])
        quoted = set(re.findall(r'"([^"]+)"', head))
        assert head.startswith("Row") and quoted, f"{rule.__name__} names no row of the table"
        assert quoted <= rows, f"{rule.__name__} names rows not in the table: {quoted - rows}"
        for row in quoted:
            named.setdefault(row, []).append(rule.__name__)
    assert set(named) == rows, f"rows no rule names: {rows - set(named)}"
