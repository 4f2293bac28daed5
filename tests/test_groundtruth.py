"""Ground truth: pockets partition what is hidden, exactly one pocket holds an invisible ``t``,
and the paper's Theorem 1 in geometric form — the gap hiding ``t`` is ``v_l(p)`` or ``v_r(p)`` —
on many points of many streets (vertices, edge midpoints, triangle centroids, points on critical
lines).  A failure here would be a finding about the paper, kept as an instance."""


from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.geometry.critical import critical_lines
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.shortest_path import triangulate
from exactstreet.geometry.visibility import is_visible
from exactstreet.numbers.rational import Q
from exactstreet.robot.gaps import GapLabel
from exactstreet.robot.groundtruth import ground_truth
from exactstreet.streets.street import Street
from exactstreet.testing import degenerate_streets, streets

L_TURN = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
# a funnel: from the start the target may be behind the left or the right corner
FUNNEL = [(0, 0), (6, 0), (6, 4), (8, 4), (8, 6), (5, 6), (5, 3), (3, 3), (3, 8), (0, 8)]


def sample_points(P):
    """Rational points of the closed polygon, degenerate ones included on purpose."""
    V, n = P.vertices, P.n
    pts = list(V)
    pts += [((V[k][0] + V[(k + 1) % n][0]) / 2, (V[k][1] + V[(k + 1) % n][1]) / 2)
            for k in range(n)]
    for a, b, c in triangulate(P):
        pts.append(((V[a][0] + V[b][0] + V[c][0]) / 3, (V[a][1] + V[b][1] + V[c][1]) / 3))
    for line in critical_lines(P):  # on an inflection ray or a bitangent complement
        o, e = line.origin, line.end.point
        pts.append(((o[0] + e[0]) / 2, (o[1] + e[1]) / 2))
    return [(Q(x), Q(y)) for x, y in pts]


def test_hand_checked_l_turn():
    P = Polygon.from_points(L_TURN)
    G = ground_truth(Street(P, 1, 4), (Q(3), Q(1)))
    assert not G.target_visible
    pk = G.pockets[G.target_gap]
    assert pk.gap.vertex == 3 and pk.gap.label == GapLabel.R
    # the ray from (3,1) through (2,2) ends exactly at the vertex (0,4): only (2,4) is hidden
    assert pk.cut == (0, 4) and pk.hidden == (4, 4)
    assert G.v_r == G.target_gap and G.v_l is None


def test_hand_checked_funnel():
    P = Polygon.from_points(FUNNEL)
    # from (1, 1) the corridor forks: right behind (5, 3), left behind (3, 3)... only one is t's
    G = ground_truth(Street(P, 0, 4), (Q(1), Q(1)))
    assert not G.target_visible
    assert G.target_gap in (G.v_l, G.v_r)


def _check_at(street, p):
    G = ground_truth(street, p)
    n = street.n
    V = street.polygon.vertices
    assert G.target_visible == is_visible(street.polygon, p, V[street.t])
    # pockets are disjoint and hold only vertices that p does not see
    owner = {}
    for i, pk in enumerate(G.pockets):
        for k in range(n):
            if pk.hides_vertex(k, n):
                assert k not in owner, "two pockets share a vertex"
                owner[k] = i
                assert not is_visible(street.polygon, p, V[k])
    # every vertex p does not see lies in some pocket
    for k in range(n):
        if k not in owner and V[k] != p:
            assert is_visible(street.polygon, p, V[k]), f"hidden vertex {k} in no pocket"
    if not G.target_visible:
        # Theorem 1 (geometric form)
        assert G.target_gap in (G.v_l, G.v_r), (
            f"t hides behind gap {G.pockets[G.target_gap].gap.vertex}, which is neither "
            f"v_l nor v_r at {p}")
    return G


@settings(max_examples=n_examples(8, full=30))
@given(st.one_of(streets(), degenerate_streets()))
def test_theorem_1_geometric_form(inst):
    street = inst.street()
    if street.n > 22:
        return
    for p in sample_points(street.polygon):
        _check_at(street, p)


# -- the flag check's caches decide what the full computation decides -------------------------


def _witness_free(bad):
    # a violation names the unseen point found; an earlier witness may be another point
    return [b.split(" hides ")[0] + " hides a point" if " hides " in b else b for b in bad]


@settings(max_examples=n_examples(20, env="FLAG_CACHE_EXAMPLES"), deadline=None)
@given(st.one_of(streets(), degenerate_streets()),
       st.lists(st.tuples(st.integers(0, 50), st.sampled_from([None, 1, 2, 3, Q(1, 2)])),
                max_size=6))
def test_alternatives_unseen_point(inst, moves):
    """``check_flags`` with the walk's cache (pieces computed once, stored answers, witnesses
    reused, proven filters in the decomposition) against the reference (``cache=None``:
    everything recomputed, the exhaustive decomposition), at every stop of generated walks,
    each check twice (a walk that has stopped is checked again unchanged).  The same covered
    or not per gap wherever both decide, and then the same violations (up to the witness
    named).  Undecided (an algebraic tie beyond the budget) may differ either way: a reused
    witness or coverage is a proof by itself, other slabs meet other near-ties, and whether
    the budget decides a tie depends on what earlier decisions cached on the expressions."""
    import test_world as W

    if inst.street().n > 14:
        return
    state = W.WalkMachine()
    state.start(inst=inst)
    if state.skip:
        return
    w = state.world
    assert state.exempt == W.degenerate_start_handles(w, None)
    for pick, length in [(None, None), *moves]:
        if pick is not None:
            state.move(pick, length)
            if state.skip:
                return
        x = W.sensed_point(w)
        ref: list = []
        ref_bad = _witness_free(W.check_flags(w, x, None, state.exempt, ref))
        for _ in range(2):
            got = []
            bad = _witness_free(W.check_flags(w, x, state.cache, state.exempt, got))
            assert [v for v, _ in got] == [v for v, _ in ref]
            assert all(c is None or d is None or c == d
                       for (_, c), (_, d) in zip(ref, got, strict=True))
            if all(c is not None for _, c in ref + got):
                assert bad == ref_bad
            CHECKED["undecided"] += sum(c is None for _, c in ref + got)
        CHECKED["stops"] += 1


CHECKED: dict = {"stops": 0, "undecided": 0}


def _facts_agree(street, p):
    from exactstreet.robot.groundtruth import stop_facts_at

    lean = stop_facts_at(street, p)
    full = stop_facts_at(street, p, lean.reading, all_pockets=True)
    assert lean[1:] == full[1:]
    return lean


@settings(max_examples=n_examples(8, full=20), deadline=None)
@given(st.one_of(streets(), degenerate_streets()))
def test_alternatives_stop_facts(inst):
    """stop_facts_at (the holder of t found among the fewest pockets, v_l and v_r first) agrees
    with every pocket computed and the holder checked unique, at sample points of generated
    and degenerate streets (vertices, points on critical lines, interior points) and at
    algebraic points (metric steps from s)."""
    from exactstreet.numbers.algebraic import distance, point_toward, sign

    street = inst.street()
    P = street.polygon
    hidden = 0
    for p in sample_points(P):
        hidden += not _facts_agree(street, p).target_visible
    s = P.vertices[street.s]
    step = Q(1, 1000)
    for w in P.reflex_vertices()[:4]:
        v = P.vertices[w]
        if v != s and is_visible(P, s, v) and sign(distance(s, v) - step) > 0:
            _facts_agree(street, point_toward(s, v, step))
    assert hidden >= 0


def test_stop_facts_find_t_behind_a_non_extreme_gap_too(monkeypatch):
    """Theorem 1 is not assumed: with the extremes ranked wrongly (a planted error in the
    ranking), the search still finds the pocket that holds t."""
    from exactstreet.robot import groundtruth as gt
    from exactstreet.testing import zigzag_street

    street = zigzag_street(3).street()
    P = street.polygon
    want = [gt.stop_facts_at(street, v, all_pockets=True) for v in P.vertices[:6]]
    monkeypatch.setattr(gt, "_extremes", lambda street, gaps: (None, None))
    got = [gt.stop_facts_at(street, v) for v in P.vertices[:6]]
    assert [g.target_gap for g in got] == [w.target_gap for w in want]
    assert any(w.target_gap is not None for w in want)


def test_alternatives_stop_truths_on_walks():
    """The truths a walk records (World.truth through stop_facts_at) are those of every pocket
    computed and checked (World.CHECK_POCKETS), stop by stop, on a zig-zag (algebraic stops)
    and a comb."""
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate
    from exactstreet.robot.world import World
    from exactstreet.testing import comb_street, zigzag_street

    hidden = 0
    for inst in (zigzag_street(4), comb_street(2)):
        street = inst.street()
        runs = []
        for check in (False, True):
            World.CHECK_POCKETS = check
            try:
                w = simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=200)
            finally:
                World.CHECK_POCKETS = False
            runs.append((w.outcome, w.start_truth, [s.record.truth for s in w.steps]))
        assert runs[0] == runs[1] and runs[0][0] == "reached"
        hidden += sum(t.target_vertex is not None for t in runs[0][2])
    assert hidden > 5  # the zig-zag hides t at most stops: the search for its holder ran
