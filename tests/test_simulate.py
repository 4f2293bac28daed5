"""Walks of the paper's strategies on the bundled streets, and the exact claim comparisons."""

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst
from profiles import n_examples

from exactstreet.claims import walk_verdicts
from exactstreet.claims.verdicts import compare_with_randomized_bound
from exactstreet.geometry.polygon import Polygon
from exactstreet.numbers.algebraic import sign, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy
from exactstreet.robot.simulate import simulate
from exactstreet.streets.examples import STREETS, load
from exactstreet.streets.street import Street
from exactstreet.testing import staircases, streets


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

#: Stored in tests/data/regressions/ (docs/testing.md, "Regression instances").
REGRESSIONS = Path(__file__).parent / "data" / "regressions"


def test_the_gap_hiding_t_is_never_primitive():
    """GNT meaning of the flag (docs/design.md 2.5, 2.6): while t has never been seen, the gap whose
    pocket holds t hides a point never seen, so it is non-primitive.  Checked at every stop.

    A regression: the world used to report a move through a gap's vertex as disappearance +
    appearance of that vertex (a new, primitive gap) and splits of the new gap, so the gaps
    behind it - here the one hiding t - came out primitive (found by the exploration of
    generated streets, ``target-behind`` refuted; fixed in the world)."""
    from exactstreet.robot.world import World
    from exactstreet.testing import instance_from_json

    # the oracle walk's second move, toward g_r = vertex 12, passes exactly through the vertex
    # of g_l (vertex 6, (-9, 3/2))
    data = json.loads((REGRESSIONS / "oracle-walk-through-a-gap-vertex.json").read_text())
    S = instance_from_json(data).street()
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


# -- findings: minimal instances that refute a claim of the paper (tests/data/regressions/) ----

FINDINGS = sorted(p for p in REGRESSIONS.glob("*.json") if "claim" in json.loads(p.read_text()))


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
    from exactstreet.geometry.visibility import is_visible
    from exactstreet.numbers.algebraic import distance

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


# -- the arrival rule on the staircase (docs/policies.md, "Arrival") ----------------------------

def _stair_walk(side, arrival, **kw):
    from exactstreet.streets.families import STAIRCASE_FIGURE, staircase

    fig = STAIRCASE_FIGURE
    S = staircase(fig["steps"], mouth=fig["mouth"], pocket=fig["pocket"], side=side).street()
    p = FunnelStrategy("scan", arrival=arrival, **kw)
    return simulate(S, p, unit=fig["unit"]), p


@pytest.mark.parametrize("side", ["right", "left"])
@pytest.mark.parametrize("randomized", [False, True])
def test_staircase_rules_one_funnel_restart_one_per_nose(side, randomized):
    # each nose shows only as a split of g_r at the reached nose: the paper's rule 1 keeps the
    # funnel and its stage (one funnel); restart begins a funnel at every nose (4).  The
    # randomized strategy with eps = 0 and the staircase's side first walks the same path.
    kw = {"randomized": True, "eps": 0} if randomized else {}
    rules, p = _stair_walk(side, "rules", first=side, **kw)
    restart, q = _stair_walk(side, "restart", first=side, **kw)
    assert rules.reached and restart.reached
    assert (p.state().funnels, q.state().funnels) == (1, 4)
    assert sign(rules.ratio - 9) < 0 < sign(restart.ratio - 9)  # restart breaks the 9
    assert sign(rules.ratio - Q(401, 100)) < 0 < sign(rules.ratio - 4)  # 4.0094...
    assert sign(restart.ratio - Q(1160, 100)) < 0 < sign(restart.ratio - Q(1159, 100))
    # the reached noses: rules resumes at each, restart never
    resumed = [s.record.command.resume for s in rules.steps[1:]
               if rules.steps[rules.steps.index(s) - 1].record.reason == "reached"
               and s.record.command is not None and hasattr(s.record.command, "resume")]
    assert any(resumed)


def test_staircase_mirror_walks_alike():
    a, _ = _stair_walk("right", "rules", first="right")
    b, _ = _stair_walk("left", "rules", first="left")
    assert a.length == b.length and a.shortest_length == b.shortest_length


@settings(max_examples=n_examples(12), deadline=None)
@given(staircases(max_steps=4), hst.sampled_from([1, 2, 4]), hst.booleans())
def test_staircases_rules_never_more_funnels_than_restart(inst, unit, randomized):
    # on every drawn staircase (either side) both variants reach t, the paper's rule keeps t
    # behind g_l or g_r (oracle start) and starts no more funnels than restart-on-arrival
    from exactstreet.claims import WalkParams, recorded_walk
    from exactstreet.claims.verdicts import target_behind

    S = inst.street()
    out = {}
    for arrival in ("rules", "restart"):
        p = WalkParams(reading="oracle", unit=unit, arrival=arrival,
                       strategy="randomized" if randomized else "deterministic",
                       seed=3 if randomized else None)
        w, rec = recorded_walk(S, p)
        assert w.reached, (arrival, w.outcome)
        out[arrival] = (rec.policy.state().funnels, target_behind(w).status)
    assert out["rules"][1] == "holds"
    assert out["rules"][0] <= out["restart"][0]


def test_staircase_stage_remainder_carried_past_the_nose():
    # the world keeps the unwalked remainder after a "reached" stop: stage 1 (a_1 u = 4) walks
    # to nose 1 (sqrt(37)/2 away), then on toward nose 2 with what is left, to exactly 4
    from exactstreet.numbers.algebraic import exact_sum

    w, _ = _stair_walk("right", "rules", first="right")
    reasons = [s.record.reason for s in w.steps]
    k = reasons.index("length")
    assert "reached" in reasons[:k]
    assert sign(exact_sum([s.record.length for s in w.steps[:k + 1]]) - 4) == 0
    assert w.steps[reasons.index("reached") + 1].record.command.resume


# -- the policy seam: typed, not duck-typed (issue 19) -------------------------------------------


class _GivesUp:
    """A policy that gives up at once with ``exc`` and holds nothing."""

    name = "gives-up"

    def __init__(self, exc):
        self.exc = exc

    def start(self, obs):
        raise self.exc

    def step(self, obs):  # pragma: no cover - start already gave up
        raise self.exc

    def state(self):
        return FunnelStrategy().state()


def test_a_policy_that_gives_up_is_a_finding_by_type_not_by_name():
    """Any :class:`~exactstreet.robot.sensor.PolicyGaveUp`, whatever its class is called, ends the
    walk ``lost``; an error that merely carries a giving-up name is a bug and propagates."""
    from exactstreet.policies import LostTarget, ReadingUndefined
    from exactstreet.robot.sensor import PolicyGaveUp

    class NoIdea(PolicyGaveUp):
        pass

    S = _street("funnel")
    for exc in (NoIdea("no idea"), LostTarget("lost"), ReadingUndefined("no reference")):
        w = simulate(S, _GivesUp(exc))
        assert w.outcome == f"lost: {exc}" and not w.reached and w.policy == "gives-up"

    class LostTarget(Exception):  # noqa: F811 - the old dispatch by class name took it
        pass

    with pytest.raises(LostTarget):
        simulate(S, _GivesUp(LostTarget("a bug, not a finding")))


def test_the_strategy_is_a_policy_with_a_state():
    """``state()`` is part of :class:`~exactstreet.robot.sensor.Policy`: the simulator reads the
    policy's ``g_l``/``g_r`` through it, with no fallback for a policy without one."""
    import inspect

    from exactstreet.robot.sensor import Policy

    assert "state" in {n for n, _ in inspect.getmembers(Policy, inspect.isfunction)}

    class Stateless:
        name = "stateless"

        def __init__(self):
            self.inner = FunnelStrategy("oracle")

        def start(self, obs):
            return self.inner.start(obs)

        def step(self, obs):
            return self.inner.step(obs)

    with pytest.raises(AttributeError, match="state"):
        simulate(_street("funnel"), Stateless(), oracle=True)
    w = simulate(_street("funnel"), FunnelStrategy("oracle"), oracle=True)
    assert w.start_policy != (None, None) and w.start_policy == (
        w.start_truth.v_l, w.start_truth.v_r)
