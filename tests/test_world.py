"""The world and the Gap Navigation Tree: random legal motions in generated streets, with the
ground-truth cross-checks of issue 4 as invariants (a hypothesis state machine), and named
degenerate moves.

Invariants after every move, evaluated at a point ``x`` where the robot's sensor state holds
(the stop itself, or a point of the open piece it has just crossed into, chosen apart from the
world's own sample point):
* the tree tracks exactly the gaps of the world's reading, and that reading equals a fresh
  exact reading at ``x`` (vertices, labels and cyclic order);
* every event's kind matches the critical line that explains it (inflection ray <-> appearance /
  disappearance of its vertex, bitangent complement <-> merge / split of its pair), and no
  change is unexplained;
* the primitive flag has its geometric meaning (docs/design.md section 2.6): a gap is primitive iff
  its pocket at ``x`` holds no point never seen along the path walked so far (the stops, then
  ``x``).  The seen region is the exact swept visibility of the path
  (:func:`exactstreet.robot.groundtruth.swept_pieces`), the pocket an exact polygon, and
  :func:`exactstreet.robot.groundtruth.unseen_point` decides coverage by a vertical decomposition.

``HYPOTHESIS_PROFILE=deep`` (or ``WORLD_EXAMPLES=N``) runs long; the counts of what was checked
are in ``STATS``.
"""

import collections
from fractions import Fraction

from hypothesis import note, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule
from motions import turning_length, turning_target
from profiles import n_examples

from exactstreet.errors import UndecidedError
from exactstreet.geometry.polygon import Polygon
from exactstreet.numbers.algebraic import enclosure, is_real
from exactstreet.numbers.rational import Q
from exactstreet.robot.gaps import sense_gaps
from exactstreet.robot.groundtruth import (
    pocket_of,
    pocket_region,
    swept_pieces,
    unseen_point,
    unseen_point_cached,
)
from exactstreet.robot.sensor import MoveToTarget, MoveToward
from exactstreet.robot.world import World
from exactstreet.streets.street import Street
from exactstreet.testing import StreetInstance, degenerate_streets, streets

STATS: collections.Counter = collections.Counter()


def _between(a, b):
    """A rational a third of the way from ``a`` to ``b`` when both are rational; else a
    rational strictly between them."""
    if not is_real(a) and not is_real(b):
        return a + (b - a) / 3
    prec = 16
    while True:
        _, a_hi = enclosure(a, prec)
        b_lo, _ = enclosure(b, prec)
        if a_hi < b_lo:
            return (Q(a_hi) * 2 + Q(b_lo)) / 3
        prec *= 2


def sensed_point(world):
    """A point where the world's sensor state holds, apart from the world's own sample when
    the piece is rational.  On an algebraic piece the world's own sample is taken: a new
    algebraic point costs the sensor exact zero tests (sympy) that can run for minutes."""
    if world.sensed is None:
        return world.position
    o, v, a, b = world.sensed
    if any(is_real(c) for c in (*o, *v, a, b)):
        return world.state_point
    lam = _between(a, b)
    return (o[0] + lam * (v[0] - o[0]), o[1] + lam * (v[1] - o[1]))


def _cyclic(vertices):
    if not vertices:
        return ()
    k = vertices.index(min(vertices))
    return tuple(vertices[k:] + vertices[:k])


def degenerate_start_handles(world, cache):
    """The handles of the gaps at the start whose pocket holds nothing unseen from the start:
    the robot starts on a critical line of theirs (an inflection ray: the pocket has no area).
    They are non-primitive by the GNT's rule (docs/design.md section 2.5: every gap at the start)
    although they hide nothing: the converse check exempts them and what only they made
    non-primitive (see :func:`follow_exemptions`)."""
    P = world.street.polygon
    x = world.position
    pieces = swept_pieces(P, [x], cache)
    return {world.gnt.nodes[g.vertex].handle for g in world.reading.gaps
            if _unseen(P, pocket_region(P, pocket_of(P, x, g)), pieces, cache, g.vertex)
            is None}


def _memo(cache, key, build):
    """``build()``, kept in the walk's ``cache`` under ``key`` and the point ``key[1]`` (by value
    when rational, else by identity; the point is kept alive with the entry so that its id is
    not reused); no caching when ``cache`` is ``None``."""
    if cache is None:
        return build()
    q = key[1]
    pk = ("q", q[0], q[1]) if not (is_real(q[0]) or is_real(q[1])) else ("id", id(q))
    k = (key[0], pk, *key[2:])
    if k not in cache:
        cache[k] = (q, build())
    return cache[k][1]


def _unseen(P, region, pieces, cache, hint):
    """:func:`unseen_point` with the walk's ``cache`` (what earlier checks proved, see
    :func:`~exactstreet.robot.groundtruth.unseen_point_cached`), or the plain exhaustive
    decomposition when ``cache`` is ``None`` (the reference)."""
    if cache is None:
        return unseen_point(P, region, pieces, exhaustive=True)
    return unseen_point_cached(P, region, pieces, cache, hint=hint)


def follow_exemptions(world, exempt, events):
    """Carry the exempt handles through a move's events: a merged gap is exempt when each of
    its children is primitive or exempt; a split's new gap inherits the parent's status
    (restored children keep their own)."""
    for e in events:
        ch = e.change
        if ch is None:
            continue
        if e.kind == "merge" and ch.after:
            node = world.gnt.by_handle(ch.after[0])
            if node is not None and node.children and all(
                    k.primitive or k.handle in exempt for k in node.children):
                exempt.add(node.handle)
        elif e.kind == "split" and ch.before and ch.before[0] in exempt:
            exempt.update(h for h in ch.after if h not in ch.before)


def check_flags(world, x, cache, exempt=frozenset(), answers=None):
    """The primitive flag of every tracked gap against the swept visibility of the path to
    ``x``; returns the violations (empty when all agree).  ``exempt``: handles of
    non-primitive gaps that may hide nothing (:func:`degenerate_start_handles`).

    ``cache``: the walk's dict (pieces computed once per walk, and what earlier checks proved:
    :func:`~exactstreet.robot.groundtruth.unseen_point_cached`); ``None`` recomputes everything with
    the exhaustive decomposition (the reference, compared in tests/test_groundtruth.py).
    ``answers``: a list that receives ``(gap vertex, covered)`` per gap (``covered`` is
    ``None`` when undecided)."""
    P = world.street.polygon
    reading = _memo(cache, ("reading", x), lambda: sense_gaps(P, x))
    try:
        pieces = swept_pieces(P, [*world.path, x], cache)
    except UndecidedError:
        STATS["flag-undecided"] += len(reading.gaps)
        if answers is not None:
            answers += [(g.vertex, None) for g in reading.gaps]
        return []
    bad = []
    for g in reading.gaps:
        node = world.gnt.nodes[g.vertex]
        try:
            region = _memo(cache, ("region", x, g.vertex, g.label),
                           lambda g=g: pocket_region(P, pocket_of(P, x, g)))
            u = _unseen(P, region, pieces, cache, g.vertex)
        except UndecidedError:
            # two algebraic coordinates beyond the exact budget: reported, never guessed
            STATS["flag-undecided"] += 1
            if answers is not None:
                answers.append((g.vertex, None))
            continue
        if answers is not None:
            answers.append((g.vertex, u is None))
        STATS["primitive" if node.primitive else "non-primitive"] += 1
        if node.primitive and u is not None:
            bad.append(f"primitive gap {g.vertex} hides {u}, never seen")
        if not node.primitive and u is None:
            if node.handle in exempt:
                STATS["non-primitive-exempt"] += 1
            else:
                bad.append(f"non-primitive gap {g.vertex}: its pocket was seen entirely")
    return bad


def _across_flat(P, a, nb):
    """The far end of the edge from ``a`` through its neighbour ``nb``, passing straight-angle
    vertices (the pair an inflection ray along that edge explains)."""
    step = 1 if nb == (a + 1) % P.n else -1
    k = nb
    while P.is_flat(k) and k != a:
        k = (k + step) % P.n
    return k


class WalkMachine(RuleBasedStateMachine):
    @initialize(inst=st.one_of(streets(), degenerate_streets()))
    def start(self, inst):
        street = inst.street()
        self.skip = street.n > 18
        self.world = None if self.skip else World(street)
        self.obs = None if self.skip else self.world.observe()
        self.done = False
        self.cache = {}
        self.exempt = set() if self.skip else degenerate_start_handles(self.world, self.cache)
        STATS["examples"] += 1

    @rule(pick=st.integers(0, 50), length=st.sampled_from([None, 1, 2, 3, Fraction(1, 2)]))
    def move(self, pick, length):
        if self.skip or self.done:
            return
        if self.obs.target_visible:
            cmd = MoveToTarget()
        elif not self.obs.gaps:
            self.done = True
            return
        else:
            g = self.obs.gaps[pick % len(self.obs.gaps)]
            cmd = MoveToward(g.handle, None if length is None else Fraction(length))
        note(f"{cmd}")
        try:
            self.obs = self.world.execute(cmd)
        except UndecidedError:
            # an exact predicate beyond the algebraic budget after chained metric steps (the
            # known defect of tests/test_simulate.py::test_a_six_stage_zigzag_is_decided): the
            # walk ends undecided, as the simulator reports it (the move was cut short
            # inside, so this world is checked no further)
            STATS["walk-undecided"] += 1
            self.done = self.skip = True
            return
        STATS["moves"] += 1
        for e in self.world.trace[-1].events:
            STATS[f"event:{e.kind}"] += 1
        follow_exemptions(self.world, self.exempt, self.world.trace[-1].events)
        if self.world.at_target():
            self.done = True

    @invariant()
    def tree_matches_a_fresh_reading(self):
        if self.skip:
            return
        w = self.world
        assert set(w.gnt.nodes) == {g.vertex for g in w.reading.gaps}
        x = sensed_point(w)
        P = w.street.polygon
        fresh = sense_gaps(P, x)
        assert {(g.vertex, g.label) for g in fresh.gaps} == {
            (g.vertex, g.label) for g in w.reading.gaps}
        assert _cyclic([g.vertex for g in fresh.gaps]) == _cyclic(
            [g.vertex for g in w.reading.gaps])
        labels = {g.vertex: g.label.value for g in fresh.gaps}
        assert all(n.label == labels[v] for v, n in w.gnt.nodes.items())
        STATS["readings_checked"] += 1

    @invariant()
    def every_change_is_explained(self):
        if self.skip:
            return
        assert not self.world.unexplained(), self.world.unexplained()

    @invariant()
    def events_match_their_lines(self):
        if self.skip or not self.world.trace:
            return
        for e in self.world.trace[-1].events:
            if e.line is None:
                continue
            if e.kind in ("appearance", "disappearance"):
                assert e.line.kind == "inflection" and e.line.vertices[0] == e.vertices[0]
            elif e.kind in ("merge", "split"):
                # a bitangent complement, or the inflection ray of an edge joining two reflex
                # vertices (a degenerate bitangent)
                assert e.line.vertices == e.vertices or (
                    e.line.kind == "inflection" and e.line.vertices[0] == e.vertices[0]
                    and _across_flat(self.world.street.polygon, *e.line.vertices)
                    == e.vertices[1])
                assert e.line.kind == "bitangent" or (
                    self.world.street.polygon.is_reflex(e.vertices[1]))
            STATS["lines_checked"] += 1

    @invariant()
    def primitive_flags_mean_seen_pockets(self):
        if self.skip:
            return
        bad = check_flags(self.world, sensed_point(self.world), self.cache, self.exempt)
        assert not bad, bad


#: 25 walks in the ci profile (about 10 s); 25 times as many under HYPOTHESIS_PROFILE=deep (a
#: walk costs about a second: the exact coverage decisions); WORLD_EXAMPLES=N for any other number
WalkMachine.TestCase.settings = settings(
    settings.default, max_examples=n_examples(25, env="WORLD_EXAMPLES"),
    stateful_step_count=8, deadline=None)
test_walks = WalkMachine.TestCase


# -- named regressions found by the machine ---------------------------------------------------


def _world(points, s, t):
    inst = StreetInstance(vertices=tuple((Q(a), Q(b)) for a, b in points), s=s, t=t,
                          family="regression")
    return World(inst.street())


def test_arrival_sees_past_a_flat_vertex():
    # a corridor whose reflex corner (3, -1) is joined to the reflex corner (3, -3) by an edge
    # split by the flat vertex (3, -2).  Reaching (3, -1) the robot sees along that edge the gap
    # at (3, -3), which hides t: it splits off the reached gap and keeps its flag
    # (non-primitive).  It was an appearance (primitive) when only direct neighbours counted.
    w = _world([(0, -1), (3, -1), (3, -2), (3, -3), (-4, -3), (-4, -5), (5, -5), (5, 1), (0, 1)],
               0, 4)
    w.execute(MoveToward(w.observe().gaps[0].handle, None))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [("split", (1, 3)),
                                                                   ("reached", (1,))]
    assert not w.gnt.nodes[3].primitive
    assert check_flags(w, sensed_point(w), {}) == []


def test_crossing_the_ray_along_an_edge_of_two_reflex_vertices():
    # (-1, 0) and (0, -1) are reflex and joined by an edge.  Crossing the ray that extends that
    # edge beyond (-1, 0), the gap at (0, -1) goes behind (-1, 0) as the gap at (-1, 0) appears:
    # an appearance and a merge (the merged gap keeps the flag of (0, -1)); it was an
    # unexplained disappearance.
    w = _world([(1, 0), (0, 1), (-3, 1), (-1, 0), (0, -1), (1, -3)], 0, 2)
    w.execute(MoveToTarget())
    w.execute(MoveToTarget())
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [("appearance", (3,)),
                                                                   ("merge", (3, 4))]
    assert not w.unexplained()
    node = w.gnt.nodes[3]
    assert [k.vertex for k in node.children] == [3, 4]
    assert check_flags(w, sensed_point(w), {}) == []


def test_passing_through_a_reflex_vertex_flips_its_gap():
    # the L-shape's diagonal grazes the reflex corner (2, 2): the gap there disappears and a new
    # one appears on the other side, primitive (its label flips; the tree follows)
    P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    w = World(Street(P, 5, 1))
    assert not w.gnt.nodes[3].primitive and w.gnt.nodes[3].label == "L"
    recs = w.walk_toward(1)
    assert [(e.kind, e.vertices) for e in recs[0].events] == [("disappearance", (3,)),
                                                               ("appearance", (3,))]
    assert recs[0].stop == (2, 2)
    assert w.gnt.nodes[3].primitive and w.gnt.nodes[3].label == "R"


def test_non_primitive_pocket_is_unseen_and_primitive_pocket_seen():
    # the L-shape from (3, 1): the gap at (2, 2) hides the top arm; from (1, 1) all is seen
    P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    x = (Q(3), Q(1))
    region = pocket_region(P, pocket_of(P, x, sense_gaps(P, x).gaps[0]))
    assert region == [(2, 2), (2, 4), (0, 4)]
    assert unseen_point(P, region, swept_pieces(P, [x])) == (1, Q(7, 2))
    assert unseen_point(P, region, swept_pieces(P, [(Q(1), Q(1)), x])) is None
    # along a segment the sweep sees what neither end sees: from (4, 1) and (3, 0)... use the
    # segment (3, 1) -> (1, 3): its ends see the arm only in part, the swept cones of (2, 2)
    # cover the rest
    a, b = (Q(3), Q(1)), (Q(1), Q(3))
    assert unseen_point(P, region, swept_pieces(P, [a, b])) is None


def test_a_stop_inside_a_stretch_run_along_stays_on_its_line():
    # s = (-7, -7) lies on the inflection ray of (-9, -11) (the extension of the wall from
    # (-11, -15)); a metric step toward (-9, -11) runs along that ray and stops inside it at an
    # algebraic point.  Turning there, the gap at (-9, -11) vanishes: explained by the ray
    # the robot still stands on (it was an unexplained disappearance: provenance was lost)
    w = _world([(-5, -9), (-7, -7), (-11, -9), (-13, -13), (-20, -16), (-23, -24), (-27, -26),
                (-29, -29), (-34, -32), (-32, -34), (-27, -31), (-25, -28), (-21, -26),
                (-18, -18), (-11, -15), (-9, -11)], 1, 9)
    handles = {n.vertex: n.handle for n in w.gnt.nodes.values()}
    w.execute(MoveToward(handles[15], Fraction(1, 2)))
    assert is_real(w.position[0])
    assert any(w.segs[i][0] == "line" and w.segs[i][1].vertices == (15, 14) for i in w.on)
    w.execute(MoveToward(handles[3], Fraction(1, 2)))
    assert [(e.kind, e.vertices, e.line.vertices) for e in w.trace[-1].events] == [
        ("disappearance", (15,), (15, 14))]
    assert not w.unexplained()


def test_reading_order_is_the_newest_along_a_complement():
    # after a split the robot walks along the complement (2, 10) toward 2: the gaps stay the
    # same, but on the line 2 and 10 are seen collinear; the world kept the older reading (its
    # order and collinear groups stale, since the stop signature leaves them out)
    w = _world([(6, 31), (1, 28), (0, 24), (-4, 22), (2, 16), (6, 18), (7, 22), (12, 25),
                (15, 30), (17, 30), (17, 34), (19, 34), (16, 37), (13, 40), (11, 40), (11, 36),
                (9, 36), ("15/2", "67/2")], 3, 13)
    obs = w.observe()
    obs = w.execute(MoveToward(obs.gaps[22 % len(obs.gaps)].handle, Fraction(3)))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [("split", (2, 10))]
    w.execute(MoveToward(obs.gaps[10 % len(obs.gaps)].handle, Fraction(1)))
    fresh = sense_gaps(w.street.polygon, sensed_point(w))
    assert [(g.vertex, g.ray) for g in w.reading.gaps] == [(g.vertex, g.ray) for g in fresh.gaps]


#: Found by the deep run of this stop (2026-12-14, 844th example of a fresh run): a zig-zag in
#: which the reflex vertices 2 = (22/3, 4/3), 12 = (26/3, 7/3) and 4 = (10, 10/3) lie on one
#: line.  After five full moves the robot reaches 2 from 14; at 2 it sees 4 along the line,
#: grazing 12.  Just before, 4 was in the pocket of 12 (non-primitive), not of 2 (primitive,
#: its pocket the triangle 2, 3, (29/3, 5/2)), but the split was attributed to the first pair
#: line through the stop, (2, 4), so 4 came out primitive although its pocket holds
#: (31/3, 85/24), seen from no point of the path (checked exactly in
#: test_collinear_reflex_vertices_split_off_the_holder).
_ZIGZAG_FLAG = [("16/3", "-1/3"), ("22/3", "1/3"), ("22/3", "4/3"), ("28/3", "5/3"),
                (10, "10/3"), ("32/3", "11/3"), (11, "17/3"), (12, "19/3"), ("34/3", 7),
                ("31/3", "19/3"), (10, "13/3"), ("28/3", 4), ("26/3", "7/3"), ("20/3", 2),
                ("20/3", 1), ("14/3", "1/3")]


def _zigzag_machine(picks):
    from exactstreet.numbers.rational import parse_rational

    inst = StreetInstance(tuple((parse_rational(str(x)), parse_rational(str(y)))
                                for x, y in _ZIGZAG_FLAG), 0, 8, "zigzag")
    state = WalkMachine()
    state.start(inst=inst)
    for pick in picks:
        state.events_match_their_lines()
        state.every_change_is_explained()
        state.primitive_flags_mean_seen_pockets()
        state.tree_matches_a_fresh_reading()
        state.move(length=None, pick=pick)
    state.events_match_their_lines()
    state.every_change_is_explained()
    state.primitive_flags_mean_seen_pockets()
    state.tree_matches_a_fresh_reading()
    return state


def test_deep_run_primitive_flag_in_a_zigzag(monkeypatch):
    monkeypatch.setitem(globals(), "note", lambda *_: None)  # outside hypothesis: no notes
    w = _zigzag_machine((1, 2, 1, 3, 0)).world
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [
        ("appearance", (14,)), ("split", (12, 4)), ("reached", (2,))]
    assert not w.gnt.nodes[4].primitive


def test_collinear_reflex_vertices_split_off_the_holder(monkeypatch):
    # the degenerate case behind the zig-zag above, on both sides of the stop at vertex 2:
    # arriving, 4 splits off 12 (whose pocket held it), not off 2 (the pair line (2, 4) passes
    # through the stop too); leaving toward 14, 4 merges into 12 (not into 2, which appears
    # there), and coming back the split restores the merged children
    monkeypatch.setitem(globals(), "note", lambda *_: None)
    state = _zigzag_machine((1, 2, 1, 3, 0))
    w = state.world
    P = w.street.polygon
    V = P.vertices
    a, mid, b = V[2], V[12], V[4]
    assert (mid[0] - a[0]) * (b[1] - a[1]) == (mid[1] - a[1]) * (b[0] - a[0])
    # the point the old classification called seen: no point of the path sees it (along each
    # segment visibility of u changes only where a line through u and a vertex crosses it)
    from exactstreet.geometry.visibility import is_visible

    u = (Q(31, 3), Q(85, 24))
    assert pocket_of(P, w.position, next(g for g in w.reading.gaps if g.vertex == 4)
                     ).hidden == (5, 5)  # the triangle 4, 5, (674/63, 27/7), holding u
    for p, q in zip(w.path, w.path[1:], strict=False):
        d = (q[0] - p[0], q[1] - p[1])
        ts = {Q(0), Q(1)}
        for x in V:
            c0 = (x[0] - u[0]) * (p[1] - u[1]) - (x[1] - u[1]) * (p[0] - u[0])
            c1 = (x[0] - u[0]) * d[1] - (x[1] - u[1]) * d[0]
            if c1 != 0 and 0 <= -c0 / c1 <= 1:
                ts.add(-c0 / c1)
        ts = sorted(ts)
        for t in ts + [(s + r) / 2 for s, r in zip(ts, ts[1:], strict=False)]:
            assert not is_visible(P, (p[0] + t * d[0], p[1] + t * d[1]), u)
    h12 = w.gnt.nodes[12].handle
    w.execute(MoveToward(w.gnt.nodes[14].handle, None))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [
        ("appearance", (2,)), ("merge", (12, 4)), ("reached", (14,))]
    merged = w.gnt.nodes[12]
    assert [k.vertex for k in merged.children] == [12, 4] and not merged.primitive
    assert check_flags(w, sensed_point(w), state.cache, state.exempt) == []
    w.execute(MoveToward(w.gnt.nodes[2].handle, None))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [
        ("appearance", (14,)), ("split", (12, 4)), ("reached", (2,))]
    assert w.gnt.nodes[12].handle == h12 and not w.gnt.nodes[4].primitive
    assert check_flags(w, sensed_point(w), state.cache, state.exempt) == []


def test_reaching_t_with_no_event_reads_at_t():
    # found by a deep run (2026-12-15): a degenerate staircase; the fifth move reaches t with
    # no event, and the reading kept was the last piece's (gap order 2, 4, 10) although the
    # robot stands on t, where the order is 2, 10, 4
    w = _world([(-2, -2), (-5, -2), (-5, 1), (-8, 1), (-8, 4), (-11, 4), (-7, 8), (-4, 8),
                (-4, 5), (-1, 5), (-1, 2), (2, 2)], 0, 6)
    for _ in range(5):
        if w.at_target():
            break
        w.execute(MoveToTarget())
    fresh = sense_gaps(w.street.polygon, sensed_point(w))
    assert [g.vertex for g in w.reading.gaps] == [g.vertex for g in fresh.gaps]


def test_an_edge_through_a_flat_vertex_explains_a_merge():
    # found by the deep run of 2026-12-15: 8, 9, 10 collinear (9 flat), 8 and 10 reflex.
    # Crossing the ray that extends the edge 10-9-8 beyond 8, the gap at 10 goes behind 8 as
    # 8's gap appears: appearance of 8 and a merge of 10 into it (it was an unexplained
    # disappearance: the ray's second vertex is the flat 9, not 10)
    w = _world([("1/6", "-11/6"), ("10/3", -3), ("7/2", -1), ("13/3", "-1/6"), ("14/3", "1/2"),
                (4, "5/3"), ("14/3", 3), ("23/6", "14/3"), ("25/6", "16/3"), ("31/6", "13/2"),
                ("37/6", "23/3"), ("20/3", "47/6"), ("11/2", "53/6"), ("11/3", "41/6"),
                ("-7/6", "1/2"), (-2, "1/2"), ("-1/2", "-2/3")], 10, 15)
    for h, length in ((1, None), (3, 3), (1, None), (1, None), (8, None)):
        w.execute(MoveToward(h, None if length is None else Fraction(length)))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [("appearance", (8,)),
                                                                   ("merge", (8, 10))]
    assert not w.unexplained()
    assert check_flags(w, sensed_point(w), {}) == []


def test_two_splits_at_one_point_undo_the_merges_last_in_first_out():
    # found by the deep run of 2026-12-15: 9 merged into 8 (both primitive), then 4 into that
    # node; reaching 8 both split off at once.  In index order split (8, 9) came first, found
    # no merge of its own and gave 9 the outer node's flag (non-primitive, though its pocket
    # was seen); the outer merge's split must go first and restore the children
    w = _world([("16/5", "11/5"), ("7/5", "19/5"), ("-1/5", "17/5"), (0, "16/5"), ("6/5", 3),
                ("7/5", 0), (3, "1/5"), ("12/5", "3/5"), ("9/5", "7/5"), (2, "8/5")], 5, 3)
    for h, length in ((2, None), (3, None), (2, None), (5, 2), (5, 3), (5, 3), (9, None)):
        w.execute(MoveToward(h, None if length is None else Fraction(length)))
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [
        ("appearance", (7,)), ("split", (8, 4)), ("split", (8, 9)), ("reached", (8,))]
    assert w.gnt.nodes[9].primitive and not w.gnt.nodes[4].primitive
    assert w.gnt.nodes[4].handle == 2  # restored: the gap tracked since the start
    assert check_flags(w, sensed_point(w), {}) == []


def test_a_gap_shown_edge_on_along_its_own_edge_appears():
    # found by the deep run of 2026-12-15: the robot walks from s = (1, -4/3) toward t and
    # crosses the line through 8 = (3, -11/3), 2 = (16/3, -6) and 3 = (19/3, -7): the
    # bitangent complement (8, 2) and 2's own inflection ray along its edge to the convex 3.
    # 2 was hidden behind 8, but what it hides just past the line is the wedge between its
    # edge and the sight line, swept as the robot crosses: an appearance (primitive), not a
    # split of 8 (which made 2 non-primitive with its pocket seen entirely)
    w = _world([(2, "-14/3"), ("13/3", "-20/3"), ("16/3", -6), ("19/3", -7), ("23/3", -6),
                (9, "-14/3"), ("28/3", -4), (8, "-8/3"), (3, "-11/3"), (1, "-4/3"),
                ("-1/3", "-7/3"), ("-4/3", -4), ("1/3", "-16/3"), ("2/3", "-14/3"),
                ("4/3", -5), ("5/3", "-16/3")], 9, 1)
    w.execute(MoveToTarget())
    assert [(e.kind, e.vertices) for e in w.trace[-1].events] == [("appearance", (2,))]
    assert w.gnt.nodes[2].primitive
    assert check_flags(w, sensed_point(w), {}) == []


# -- the reading of the piece a move stopped in, reused by the next move (World.REUSE_PIECES) --


def _walk_trace(street, reuse: bool, max_moves: int = 60):
    from exactstreet.numbers.algebraic import to_decimal
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot import world as world_mod
    from exactstreet.robot.simulate import simulate

    reads = [0]
    orig = world_mod.World._read

    def counted(self, p):
        reads[0] += 1
        return orig(self, p)

    old = world_mod.World.REUSE_PIECES
    world_mod.World.REUSE_PIECES = reuse
    world_mod.World._read = counted
    try:
        w = simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=max_moves)
    finally:
        world_mod.World.REUSE_PIECES = old
        world_mod.World._read = orig
    out = [(s.record.reason, s.record.toward, tuple(to_decimal(c, 40) for c in s.record.stop),
            tuple((e.kind, e.vertices) for e in s.record.events), s.record.truth,
            s.policy_before, s.policy_after) for s in w.steps]
    return (w.outcome, out, w.start_truth), reads[0]


def _reuse_cases():
    from exactstreet.streets import examples, formats
    from exactstreet.testing import comb_street, zigzag_street

    cases = [zigzag_street(3).street(), zigzag_street(6).street(), comb_street(2).street()]
    for name in ("degenerate-collinear", "funnel-split", "lopsided-funnel"):
        cases.append(formats.parse_json(examples.load(name)).street())
    return cases


def test_alternatives_piece_reuse_on_walks():
    """A move that goes on toward the same vertex from the critical line it stopped on starts
    in the piece it stopped in; reusing that piece's reading gives the same walk (stops, events,
    truths, the policy's extremes) as reading it again, on zig-zags (algebraic stops), a comb
    and degenerate examples (collinear vertices, a funnel split), and saves sweeps."""
    saved = 0
    for street in _reuse_cases():
        (fast, n_fast), (slow, n_slow) = _walk_trace(street, True), _walk_trace(street, False)
        assert fast == slow
        assert n_fast <= n_slow
        saved += n_slow - n_fast
    assert saved > 5


def _zigzag_moves(inst, reuse: bool, moves: int = 12):
    """Alternate short metric steps toward the two farthest visible reflex vertices, and back
    toward ``s`` after a stop at an event (turning on the critical line it stopped on, back
    into the piece before it), and record what the robot holds after each."""
    from exactstreet.geometry.visibility import is_visible
    from exactstreet.numbers.algebraic import to_decimal
    from exactstreet.robot import world as world_mod

    old = world_mod.World.REUSE_PIECES
    world_mod.World.REUSE_PIECES = reuse
    try:
        S = inst.street()
        P = S.polygon
        w = World(S, record_truth=False)
        out = []
        for i in range(moves):
            k = turning_target(w, i)  # three moves one way, then the other
            if k is None:
                break
            if w.trace and w.trace[-1].reason == "event" and P.vertices[S.s] != w.position and (
                    is_visible(P, w.position, P.vertices[S.s])):
                k = S.s  # back toward s: across the line just crossed, into the piece before
            # one motion primitive (walk_toward would go on past the event stops): the next
            # command may head for another vertex from the line the robot stopped on
            w._move(None, k, turning_length(i))
            r = w.trace[-1]
            out.append((r.toward, r.reason, tuple(to_decimal(c, 30) for c in r.stop),
                        tuple((e.kind, e.vertices) for e in r.events)))
            out.append((tuple((g.vertex, g.label.value) for g in w.reading.gaps),
                        bool(w.reading.target_visible)))
            if w.at_target():
                break
        return out
    finally:
        world_mod.World.REUSE_PIECES = old


def test_alternatives_piece_reuse_on_turning_motions():
    """Short steps that stop inside pieces, stops at events followed by moves toward another
    vertex (a turn on the line: the piece reused must be the one walked on, never the old
    one), on zig-zags and a comb: the same stops, events and readings either way."""
    from exactstreet.testing import comb_street, zigzag_street

    for inst in (zigzag_street(3), zigzag_street(5), comb_street(2)):
        assert _zigzag_moves(inst, True) == _zigzag_moves(inst, False)
