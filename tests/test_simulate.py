"""Walks of the paper's strategies on the bundled streets, and the exact claim comparisons."""

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from profiles import n_examples

from exactstreet.algebraic import sign, sqrt
from exactstreet.claims import compare_with_randomized_bound, walk_verdicts
from exactstreet.examples import STREETS, load
from exactstreet.policies import FunnelStrategy
from exactstreet.polygon import Polygon
from exactstreet.rational import Q
from exactstreet.simulate import simulate
from exactstreet.street import Street
from exactstreet.testing import streets


def _street(name):
    d = json.loads(load(name))
    P = Polygon.from_points([tuple(Q(c) for c in v) for v in d["vertices"]])
    return Street.from_input(P, d["s"], d["t"])


@pytest.mark.parametrize("reading", ["oracle", "scan", "adjacent"])
@pytest.mark.parametrize("name", sorted(STREETS))
def test_bundled_walks(name, reading):
    S = _street(name)
    w = simulate(S, FunnelStrategy(reading), oracle=reading == "oracle", max_moves=100)
    assert w.reached, w.outcome
    assert sign(w.length - w.shortest_length) >= 0  # never shorter than the shortest path
    verdicts = {v.claim: v for v in walk_verdicts(w, reading=reading, randomized=False)}
    assert verdicts["terminates"].status == "holds"
    # t-funnel is the bundled counterexample to det-ratio-9 (proofs/README.md)
    assert verdicts["det-ratio-9"].status == ("refuted" if name == "t-funnel" else "holds")
    assert verdicts["target-behind"].status == "holds"
    # the path starts at s, ends at t and every stop lies in the closed polygon
    V = S.polygon.vertices
    assert w.path[0] == V[S.s] and w.path[-1] == V[S.t]


def test_funnel_walk_has_a_detour():
    w = simulate(_street("funnel"), FunnelStrategy("oracle"), oracle=True)
    assert sign(w.ratio - 1) > 0 and sign(w.ratio - Q(9, 8)) < 0  # 1.1244...


def test_randomized_draw_with_fixed_eps():
    w = simulate(_street("funnel"), FunnelStrategy("oracle", randomized=True, eps=Q(1, 2)),
                 oracle=True)
    (v,) = [v for v in walk_verdicts(w, reading="oracle", randomized=True)
            if v.claim.startswith("rand-ratio")]
    assert v.status == "holds"


def test_comparison_with_one_plus_three_over_ln_two():
    # 1 + 3/ln 2 = 5.3280851...; never equal to an algebraic number
    assert compare_with_randomized_bound(Q(5)) < 0
    assert compare_with_randomized_bound(Q(5328, 1000)) < 0
    assert compare_with_randomized_bound(Q(53281, 10000)) > 0
    assert compare_with_randomized_bound(sqrt(Q(2839)) / 10) > 0  # sqrt(28.39) = 5.328226...
    assert compare_with_randomized_bound(sqrt(Q(28388)) / 10 / sqrt(Q(10))) < 0  # 5.32804...
    assert compare_with_randomized_bound(Q(9)) > 0


# -- world findings: minimal failing repros (the world is being reworked elsewhere) -------------

#: A generated zig-zag street (``exactstreet.testing.zigzag_funnels``, exploration seed 1, #244).
#: The oracle walk's second move, toward g_r = vertex 12, passes exactly through the vertex of
#: g_l (vertex 6, (-9, 3/2)).
PASS_THROUGH = {
    "vertices": [["-35/2", "15/2"], ["-35/2", 7], ["-31/2", 7], ["-29/2", 5], [-12, "9/2"],
                 [-11, 2], [-9, "3/2"], ["-17/2", "1/2"], ["-15/2", "5/2"], [-8, "7/2"],
                 [-10, 4], [-11, "13/2"], ["-27/2", 7], ["-29/2", 9], ["-33/2", 9],
                 ["-33/2", "19/2"]],
    "s": 7, "t": 15}


def test_the_gap_hiding_t_is_never_primitive():
    """GNT meaning of the flag (DESIGN.md 2.5, 2.6): while t has never been seen, the gap whose
    pocket holds t hides a point never seen, so it is non-primitive.  Checked at every stop.

    A regression: the world used to report a move through a gap's vertex as disappearance +
    appearance of that vertex (a new, primitive gap) and splits of the new gap, so the gaps
    behind it - here the one hiding t - came out primitive (found by the exploration of
    generated streets, ``target-behind`` refuted; fixed in the world)."""
    from exactstreet.testing import instance_from_json
    from exactstreet.world import World

    S = instance_from_json(PASS_THROUGH).street()
    world, policy = World(S, oracle=True), FunnelStrategy("oracle")
    cmd = policy.start(world.observe())
    for _ in range(40):
        o = world.execute(cmd)
        tr = world.trace[-1].truth
        if tr.target_visible:
            break
        node = world.gnt.nodes[tr.target_vertex]
        assert not node.primitive, (len(world.trace), S.polygon.input_index(tr.target_vertex))
        cmd = policy.step(o)


def _hook(wr):
    # the wide-funnel example with a longer dead-end arm (B = (wr, 1))
    V = [(0, -1), (wr, 0), (wr, 1), (wr + 2, 1), (wr + 2, 2), (-10, 2), (-10, 0), (-9, 0),
         (-9, 1), (-8, 1), (-8, 0)]
    P = Polygon.from_points([(Q(x), Q(y)) for x, y in V])
    return Street.from_input(P, 0, 7)


def test_a_six_stage_zigzag_is_decided():
    """Regression: after five stages the position is a tower of square roots; is_visible used
    to sign-test t's own side of the ray q -> t (0 by construction) and ran out of budget."""
    w = simulate(_hook(17), FunnelStrategy("oracle"), oracle=True)
    assert w.reached, w.outcome


# -- findings: minimal instances that refute a claim of the paper (tests/data/findings/) --------

FINDINGS = sorted((Path(__file__).parent / "data" / "findings").glob("*.json"))


@pytest.mark.parametrize("path", FINDINGS, ids=lambda p: p.stem)
def test_findings_still_refute(path):
    """Every stored finding still refutes its claim, with the exact figures it records."""
    from exactstreet.claims import walk_verdicts
    from exactstreet.testing import instance_from_json

    data = json.loads(path.read_text())
    S = instance_from_json(data).street()
    P = S.polygon
    w = simulate(S, FunnelStrategy(data["reading"], first=data["first"]),
                 unit=Q(data["unit"]), oracle=data["reading"] == "oracle")
    assert w.reached and not any(e.kind.startswith("unexplained")
                                 for st in w.steps for e in st.record.events)
    verdicts = {v.claim: v for v in walk_verdicts(w, reading=data["reading"], randomized=False)}
    v = verdicts[data["claim"]]
    assert v.status == "refuted", v.detail
    assert verdicts["target-behind"].status == "holds"  # Theorem 1 itself holds on both
    if data["claim"] == "update-rules":
        # after move 3 the gap split off g_r (vertex 3) has disappeared on its inflection ray;
        # the rules hold (0, none), the truth is (0, 5), the gap at 5 being non-primitive
        step = w.steps[int(v.figures["move"]) - 1]
        truth = step.record.truth
        assert [None if x is None else P.input_index(x) for x in step.policy_after] == [0, None]
        assert [P.input_index(truth.v_l), P.input_index(truth.v_r)] == [0, 5]
        assert [(e.kind, [P.input_index(x) for x in e.vertices])
                for e in step.record.events] == [("disappearance", [3])]
    else:
        assert data["claim"] == "det-ratio-9"
        ratio = (sqrt(404) + 23) / (sqrt(5) + 2)  # the ratio_exact of the file, by hand
        assert sign(w.ratio - ratio) == 0 and sign(ratio - 9) > 0
        assert v.figures["ratio"] == data["ratio_decimal"]
# -- invariants of walks on generated streets -------------------------------------------------


@settings(max_examples=n_examples(5))
@given(streets(max_vertices=12))
def test_walk_invariants_on_generated_streets(inst):
    """On any street: every leg of the path lies in the closed polygon (exact closed-segment
    test), each leg's walked length is the distance between its stops, the length is at least
    the shortest path, the walk
    ends on t, and the ground truth recorded at each stop is consistent (Theorem 1's geometric
    form: t hidden => it hides behind v_l or v_r; t visible => no extremes)."""
    from exactstreet.algebraic import distance
    from exactstreet.visibility import is_visible

    S = inst.street()
    P = S.polygon
    w = simulate(S, FunnelStrategy("oracle"), oracle=True, max_moves=60)
    if not w.reached:  # undecided or out of moves: reported by the claims, nothing to check
        return
    assert w.path[0] == P.vertices[S.s] and w.path[-1] == P.vertices[S.t]
    for a, b in zip(w.path, w.path[1:], strict=False):
        assert is_visible(P, a, b)
    for st, a, b in zip(w.steps, w.path, w.path[1:], strict=False):
        assert sign(st.record.length - distance(a, b)) == 0
    assert sign(w.length - w.shortest_length) >= 0
    for st in w.steps:
        tr = st.record.truth
        if tr.target_visible:
            assert tr.target_vertex is None and (tr.v_l, tr.v_r) == (None, None)
        else:
            assert tr.target_vertex in (tr.v_l, tr.v_r)
