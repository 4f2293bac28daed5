"""The funnel strategy and the readings on hand-built observations (no geometry).

Scripted sequences check the paper's behaviour (sections 2.3, 3.1, 3.2) step by step; laws
(relabelling, mirroring, rotating a cyclic order, restoring the state) are checked on random
observation sequences built by Hypothesis.
"""

from __future__ import annotations

import doctest
import random
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

import exactstreet.policies.readings as readings_mod
import exactstreet.policies.strategy as strategy_mod
from exactstreet.errors import InputError
from exactstreet.policies import (
    FunnelStage,
    FunnelStrategy,
    LostTarget,
    ReadingUndefined,
    StrategyState,
    adjacent,
    claim_id,
    linearize,
    oracle,
    scan,
)
from exactstreet.robot.sensor import (
    EventKind,
    EventView,
    GapView,
    MoveToTarget,
    MoveToward,
    Observation,
)

F = Fraction


# -- builders ----------------------------------------------------------------------------------

def gaps(spec: str) -> tuple[GapView, ...]:
    """``"R1 L2 r3"``: handle 1 an R gap, 2 an L gap, 3 a primitive R gap (lower case)."""
    out = []
    for tok in spec.split():
        out.append(GapView(int(tok[1:]), tok[0].upper(), tok[0].islower()))
    return tuple(out)


def obs(spec: str, *, cyclic=False, collinear=(), target=False, events=(), stop="event",
        oracle_=None) -> Observation:
    return Observation(gaps(spec), cyclic, tuple(tuple(c) for c in collinear), target,
                       tuple(events), stop, oracle_)


def split(m, a, b, i=0):
    return EventView(EventKind.SPLIT, (m,), (a, b), i)


def gone(h, i=0):
    return EventView(EventKind.DISAPPEAR, (h,), (), i)


def appear(h, i=0):
    return EventView(EventKind.APPEAR, (), (h,), i)


def merge(a, b, m, i=0):
    return EventView(EventKind.MERGE, (a, b), (m,), i)


def toward(h, length=None, eps=0, resume=False):
    return MoveToward(h, None if length is None else F(length), F(eps), resume)


def run(policy, script):
    """Commands of ``policy`` on ``script`` (the first observation goes to ``start``)."""
    out = [policy.start(script[0])]
    out += [policy.step(o) for o in script[1:]]
    return out


# -- (a) a single gap ----------------------------------------------------------------------------

def test_single_gap_walk():
    p = FunnelStrategy()
    script = [
        obs("R1", stop="start"),
        obs("R1 l2", events=[appear(2)]),  # a primitive gap appears: nothing changes
        obs("R1 l2", target=True),
    ]
    assert run(p, script) == [toward(1), toward(1), MoveToTarget()]
    assert p.state().funnel is None and p.state().funnels == 0


def test_single_left_gap_and_target_at_start():
    assert FunnelStrategy().start(obs("L4", stop="start")) == toward(4)
    assert FunnelStrategy().start(obs("L4 R5", stop="start", target=True)) == MoveToTarget()


def test_collinear_pair_walks_toward_the_nearer():
    p = FunnelStrategy()
    assert p.start(obs("R1 L2", stop="start", collinear=[(2, 1)])) == toward(2)
    assert p.state().funnel is None


# -- (b) the funnel's stages ----------------------------------------------------------------------

def _stages(p, n, spec="R1 L2"):
    script = [obs(spec, stop="start")] + [obs(spec, stop="length")] * (n - 1)
    return run(p, script)


def test_funnel_stages_alternate_1_3_6_12():
    assert _stages(FunnelStrategy(), 5) == [
        toward(1, 1), toward(2, 3), toward(1, 6), toward(2, 12), toward(1, 24)]
    p = FunnelStrategy()
    _stages(p, 4)
    assert p.state() == StrategyState(2, 1, FunnelStage(4, F(0), "right"), 1, None)


def test_funnel_parameters_honoured():
    p = FunnelStrategy(a1=2, a2=F(5, 2), ratio=3, first="left")
    assert _stages(p, 4) == [
        toward(2, 2), toward(1, F(5, 2)), toward(2, F(15, 2)), toward(1, F(45, 2))]
    assert [p.stage_length(i) for i in (1, 2, 3)] == [2, F(5, 2), F(15, 2)]


def test_interrupted_stage_resumes_toward_the_same_side():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"),
              obs("R1 l3 L2", events=[appear(3)]),   # stage 1 cut short by an event
              obs("R1 l3 L2", stop="length"),
              obs("R1 L2", events=[gone(3)]),        # stage 2 cut short
              obs("R1 L2", stop="length")]
    assert run(p, script) == [toward(1, 1), toward(1, None, resume=True), toward(2, 3),
                              toward(2, None, resume=True), toward(1, 6)]


@pytest.mark.parametrize("kw", [dict(a1=0), dict(ratio=-1), dict(a2=1.5), dict(first="up"),
                                dict(eps=F(1, 2)), dict(seed=3), dict(a1=True),
                                dict(reading="telepathy")])
def test_bad_parameters_are_refused(kw):
    with pytest.raises(InputError):
        FunnelStrategy(**kw)


# -- (c) rule 1 --------------------------------------------------------------------------------

def test_rule1_replaces_g_r_and_the_stage_goes_on():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"),
              obs("R1 R3 L2", events=[split(1, 1, 3)]),  # g_r splits into itself and an R gap
              obs("R1 R3 L2", stop="length"),
              obs("R1 R3 L2", stop="length")]
    assert run(p, script) == [toward(1, 1), toward(3, None, resume=True), toward(2, 3),
                              toward(3, 6)]
    assert p.state().g_r == 3 and p.state().funnels == 1


def test_rule1_for_g_l_during_a_stage_toward_g_r():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"),
              obs("R1 L5 L2", events=[split(2, 2, 5)]),
              obs("R1 L5 L2", stop="length")]
    assert run(p, script) == [toward(1, 1), toward(1, None, resume=True), toward(5, 3)]
    assert p.state().g_l == 5


def test_rule1_on_a_merged_node_restores_its_children():
    # g_r = 7 came from a merge; its split gives back (near 3, far 4): the far one is g_r
    p = FunnelStrategy()
    p.start(obs("R7 L2", stop="start"))
    assert p.step(obs("R3 R4 L2", events=[split(7, 3, 4)])) == toward(4, None, resume=True)
    assert p.state().g_r == 4


# -- (d) rule 2 --------------------------------------------------------------------------------

def test_rule2_ends_the_funnel_and_a_fresh_one_starts():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"), obs("R1 L2", stop="length"),
              obs("R1 L2", stop="length"),                 # stage 3 toward g_r
              obs("R1 L4 L2", events=[split(1, 1, 4)])]     # g_r splits off an L gap
    cmds = run(p, script)
    assert cmds[-1] == toward(1, 1)  # stage 1 of a fresh funnel, not a resumption
    assert p.state() == StrategyState(4, 1, FunnelStage(1, F(0), "right"), 2, None)
    assert p.step(obs("R1 L4 L2", stop="length")) == toward(4, 3)


def test_rule2_with_the_pair_collinear_walks_along_it():
    p = FunnelStrategy()
    p.start(obs("R1 L2", stop="start"))
    p.step(obs("R1 L2", stop="length"))                    # stage 2, toward g_l
    cmd = p.step(obs("R1 L4 L2", events=[split(1, 1, 4)], collinear=[(1, 4)]))
    assert cmd == toward(1) and p.state().g_l == 4 and p.state().funnel is None
    # once the pair is no longer collinear a fresh funnel begins
    assert p.step(obs("R1 L4 L2", events=[appear(9)])) == toward(1, 1)
    assert p.state().funnels == 2


def test_rule2_for_g_l():
    p = FunnelStrategy(first="left")
    p.start(obs("R1 L2", stop="start"))
    assert p.step(obs("R1 R6 L2", events=[split(2, 2, 6)])) == toward(2, 1)
    assert (p.state().g_l, p.state().g_r, p.state().funnels) == (2, 6, 2)


# -- (e) rule 3 --------------------------------------------------------------------------------

def test_rule3_disappearance_ends_the_funnel():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"), obs("R1 L2", stop="length"),
              obs("R1", events=[gone(2)])]
    assert run(p, script)[-1] == toward(1)
    assert p.state() == StrategyState(None, 1, None, 1, None)


def test_rule3_reached_vertex_then_the_other_gap():
    p = FunnelStrategy()
    script = [obs("R1 L2", stop="start"), obs("L2", stop="reached")]
    assert run(p, script)[-1] == toward(2)
    assert p.log == []  # a reached vertex is an ordinary end of its gap


def test_arrival_names_the_empty_role_from_the_opened_pocket():
    # walking toward the only gap g_l = 1 the robot reaches its vertex; the gaps behind it come
    # as splits of 1 (an L gap 3 and an R gap 4).  Rules 1-2 would give 4 the role g_r (an R
    # gap split off g_l), so the empty role g_r is named again with the reading, like the lost
    # g_l (exploration: zig-zag streets where t hid behind that R gap, found by target-behind)
    p = FunnelStrategy("oracle")
    p.start(obs("L1", stop="start", oracle_=(1, None)))
    cmd = p.step(obs("L3 R4", stop="reached", events=[split(1, 1, 3), split(1, 1, 4)],
                     oracle_=(3, 4)))
    assert (p.state().g_l, p.state().g_r) == (3, 4)
    assert cmd == toward(4, 1)  # a fresh funnel, stage 1 toward g_r


def test_arrival_names_the_other_role_only_from_the_opened_pocket():
    # the reading names an R gap 5 that was seen before the arrival (not behind the reached
    # vertex): the empty role stays empty, as the rules keep it
    p = FunnelStrategy("oracle")
    p.start(obs("L1 r5", stop="start", oracle_=(1, None)))
    p.step(obs("L3 r5", stop="reached", events=[split(1, 1, 3)], oracle_=(3, 5)))
    assert (p.state().g_l, p.state().g_r) == (3, None)


def test_arrival_rule2_replaces_a_held_g_r():
    # g_l = 1 reached while g_r = 2 is held; an R gap 4 opens behind 1: rule 2 sets it as g_r
    p = FunnelStrategy("oracle")
    p.start(obs("L1 R2", stop="start", oracle_=(1, 2)))
    p.step(obs("L3 R4 R2", stop="reached", events=[split(1, 1, 3), split(1, 1, 4)],
               oracle_=(3, 4)))
    assert (p.state().g_l, p.state().g_r) == (3, 4)


def test_two_splits_of_g_l_at_one_point():
    # the robot passes through g_l's vertex: g_l = 1 splits into 1 and the L gap 3 (rule 1:
    # g_l = 3) and, at the same point, into 1 and the R gap 4: rule 2 still applies to the
    # gap that held g_l there, so 4 is set as g_r (exploration: a zig-zag street where t hid
    # behind 4, found by target-behind)
    p = FunnelStrategy()
    p.start(obs("R2 L1", stop="start"))
    p.step(obs("R2 L1", stop="length"))
    p.step(obs("R2 L3 R4 l5", events=[split(1, 1, 3), split(1, 1, 4), gone(1), appear(5)]))
    assert (p.state().g_l, p.state().g_r) == (3, 4)
    assert p.state().funnel is not None and p.state().funnel.stage == 1  # a fresh funnel


def test_concurrent_split_and_disappearance():
    # point 3 of the paper's figure: g_r splits (rule 1) and its near part vanishes at once
    p = FunnelStrategy()
    p.start(obs("R1 L2", stop="start"))
    cmd = p.step(obs("R3 L2", events=[split(1, 1, 3), gone(1)]))
    assert cmd == toward(3, None, resume=True) and p.state().g_r == 3


def test_both_lost_reidentifies_with_the_reading():
    p = FunnelStrategy()
    p.start(obs("R1", stop="start"))
    cmd = p.step(obs("r5 R6 L7", events=[gone(1)]))
    assert cmd == toward(6, 1) and (p.state().g_l, p.state().g_r) == (7, 6)
    assert any("lost" in line for line in p.log)


def test_nothing_to_walk_toward_is_reported():
    p = FunnelStrategy()
    p.start(obs("R1", stop="start"))
    with pytest.raises(LostTarget):
        p.step(obs("r5", events=[gone(1)]))
    with pytest.raises(LostTarget):
        FunnelStrategy().start(obs("", stop="start"))


def test_merges_the_paper_excludes_are_followed_and_logged():
    p = FunnelStrategy()
    p.start(obs("R1 L2", stop="start"))
    assert p.step(obs("R8 L2", events=[merge(1, 5, 8)])) == toward(8, None, resume=True)
    assert p.state().g_r == 8 and "merged" in p.log[-1]
    p.start(obs("R1 L2", stop="start"))
    assert p.step(obs("L9", events=[merge(2, 1, 9)])) == toward(9)
    assert (p.state().g_l, p.state().g_r) == (9, None)


def test_a_gap_vanishing_without_an_event_is_logged():
    p = FunnelStrategy()
    p.start(obs("R1 L2", stop="start"))
    assert p.step(obs("R1", stop="event")) == toward(1)
    assert "no longer observed" in p.log[-1]


# -- (f) randomized ----------------------------------------------------------------------------

def test_randomized_with_a_schedule():
    p = FunnelStrategy(randomized=True, schedule=[(F(1, 2), 0), (F(1, 3), 1)])
    script = [obs("R1 L2", stop="start"), obs("R1 L2", stop="length"),
              obs("R1 L2", stop="length"),
              obs("R1 L4 L2", events=[split(1, 1, 4)]),   # rule 2: funnel 2
              obs("R1 L4 L2", stop="length")]
    h = F(1, 2)
    assert run(p, script) == [toward(2, 1, h), toward(1, 3, h), toward(2, 6, h),
                              toward(1, 1, F(1, 3)), toward(4, 3, F(1, 3))]
    with pytest.raises(InputError):  # a third funnel has no entry
        p.step(obs("R1 L5 L2", events=[split(1, 1, 5)]))


def test_randomized_with_fixed_eps_and_first():
    p = FunnelStrategy(randomized=True, eps=F(3, 4), first="left")
    assert _stages(p, 3) == [toward(2, 1, F(3, 4)), toward(1, 3, F(3, 4)),
                             toward(2, 6, F(3, 4))]
    assert p.name == "funnel-rand/scan"


def test_seeded_randomized_is_reproducible_and_exact():
    def draws(seed):
        p = FunnelStrategy(randomized=True, seed=seed)
        cmds = []
        for k in range(30):  # 30 funnels, each ended by rule 2
            o = (obs("R1 L2", stop="start") if k == 0 else
                 obs(f"R1 L{k + 2}", events=[split(1, 1, k + 2)]))
            cmds.append(p.start(o) if k == 0 else p.step(o))
        return cmds
    a, b = draws(2024), draws(2024)
    assert a == b and a != draws(7)
    assert all(c.eps is None and type(c.factor) is Fraction and 1 <= c.factor < 2
               and (1 << 64) % c.factor.denominator == 0 for c in a)
    assert {c.handle == 1 for c in a} == {True, False}  # both first directions occur


def test_drawn_factor_follows_the_law_of_two_to_the_eps():
    """P(2^eps < 2^(1/2)) = 1/2: the drawn factors split at sqrt 2 like eps splits at 1/2
    (a binomial test at 4 sigma over 4000 draws; sqrt 2 compared exactly as m^2 < 2)."""
    p = FunnelStrategy(randomized=True, seed=11)
    below = sum(1 for _ in range(4000) if p._draw_factor() ** 2 < 2)
    assert abs(below - 2000) < 4 * (4000 * 0.25) ** 0.5
    # and a uniform factor would not: P(m < sqrt 2) = sqrt 2 - 1 = 0.414 (ln-law: 0.5)
    assert below > 4000 * 0.45


@pytest.mark.parametrize("kw", [dict(eps=0.5), dict(eps=F(1)), dict(eps=F(-1, 2)),
                                dict(schedule=[(F(1, 2), 2)]), dict(schedule=[(0.25, 1)]),
                                dict(schedule=[F(1, 2)]), dict(seed=1, eps=F(1, 2))])
def test_bad_randomization_is_refused(kw):
    with pytest.raises(InputError):
        FunnelStrategy(randomized=True, **kw)


# -- random observation sequences (for the laws) ---------------------------------------------

@st.composite
def scripts(draw):
    """A start observation and up to 12 moves with random events (splits, disappearances,
    appearances, merges) on the gaps seen, sometimes a collinear pair or the target.  The events
    come from a seeded ``random.Random``, so Hypothesis shrinks the seed, the number of gaps
    and of moves, not single events."""
    rnd = random.Random(draw(st.integers(0, 2**32)))
    nxt = [1]

    def new(label=None, prim=None):
        h = nxt[0]
        nxt[0] += rnd.randint(1, 3)
        return GapView(h, label or rnd.choice("LR"),
                       rnd.random() < 0.2 if prim is None else prim)

    cyclic = draw(st.booleans())
    cur = [new(prim=False) for _ in range(draw(st.integers(1, 5)))]
    out = [Observation(tuple(cur), cyclic, (), False, (), "start", None)]
    for _ in range(draw(st.integers(0, 12))):
        events = []
        for _ in range(rnd.randint(0, 2)):
            kind = rnd.choice(["split", "split", "gone", "appear", "merge"])
            if kind == "split" and cur:
                i = rnd.randrange(len(cur))
                parent = cur[i]
                b = new(prim=parent.primitive)
                cur.insert(i + rnd.randint(0, 1), b)
                events.append(split(parent.handle, parent.handle, b.handle))
            elif kind == "gone" and len(cur) > 1:
                g = cur.pop(rnd.randrange(len(cur)))
                events.append(gone(g.handle))
            elif kind == "appear":
                g = new(prim=True)
                cur.insert(rnd.randint(0, len(cur)), g)
                events.append(appear(g.handle))
            elif kind == "merge" and len(cur) > 1:
                i = rnd.randrange(len(cur) - 1)
                a, b = cur[i], cur[i + 1]
                m = new(label=a.label, prim=a.primitive and b.primitive)
                cur[i:i + 2] = [m]
                events.append(merge(a.handle, b.handle, m.handle))
        collinear = ()
        if len(cur) >= 2 and rnd.random() < 0.2:
            i = rnd.randrange(len(cur) - 1)
            collinear = ((cur[i].handle, cur[i + 1].handle),)
        stop = rnd.choice(["length", "event", "reached"]) if events else "length"
        target = rnd.random() < 0.05
        out.append(Observation(tuple(cur), cyclic, collinear, target, tuple(events), stop,
                               None))
    return out


def outcome(policy, script):
    """Commands up to the first error, and the error's type (the laws hold for failures too)."""
    cmds = []
    try:
        cmds.append(policy.start(script[0]))
        for o in script[1:]:
            cmds.append(policy.step(o))
    except (LostTarget, ReadingUndefined) as e:
        return cmds, type(e)
    return cmds, None


def relabel(o: Observation, f) -> Observation:
    ev = tuple(EventView(e.kind, tuple(map(f, e.before)), tuple(map(f, e.after)), e.point_index)
               for e in o.events)
    orc = None if o.oracle is None else tuple(None if h is None else f(h) for h in o.oracle)
    return Observation(tuple(GapView(f(g.handle), g.label, g.primitive) for g in o.gaps),
                       o.cyclic, tuple(tuple(map(f, c)) for c in o.collinear),
                       o.target_visible, ev, o.stop, orc)


def mirror(o: Observation) -> Observation:
    sw = {"L": "R", "R": "L"}
    orc = None if o.oracle is None else (o.oracle[1], o.oracle[0])
    return Observation(tuple(GapView(g.handle, sw[g.label], g.primitive)
                             for g in reversed(o.gaps)),
                       o.cyclic, o.collinear, o.target_visible, o.events, o.stop, orc)


def rotate(o: Observation, k: int) -> Observation:
    if not o.cyclic or not o.gaps:
        return o
    k %= len(o.gaps)
    return Observation(o.gaps[k:] + o.gaps[:k], o.cyclic, o.collinear, o.target_visible,
                       o.events, o.stop, o.oracle)


def _cmd_map(c, f):
    return c if isinstance(c, MoveToTarget) else MoveToward(f(c.handle), c.length, c.eps,
                                                            c.resume, c.factor)


# -- (g) invariance ----------------------------------------------------------------------------

@pytest.mark.parametrize("reading", ["scan", "adjacent"])
@given(script=scripts(), seed=st.integers(0, 2**16))
def test_relabelling_handles_relabels_commands(reading, script, seed):
    handles = sorted({h for o in script for g in o.gaps for h in [g.handle]}
                     | {h for o in script for e in o.events for h in e.before + e.after})
    perm = handles[:]
    random.Random(seed).shuffle(perm)
    f = {**dict(zip(handles, perm, strict=True))}.__getitem__
    cmds, err = outcome(FunnelStrategy(reading), script)
    cmds2, err2 = outcome(FunnelStrategy(reading), [relabel(o, f) for o in script])
    assert err == err2 and cmds2 == [_cmd_map(c, f) for c in cmds]


@pytest.mark.parametrize("reading", ["scan", "adjacent"])
@given(script=scripts())
def test_mirroring_swaps_first_right_and_first_left(reading, script):
    a = outcome(FunnelStrategy(reading, first="right"), script)
    b = outcome(FunnelStrategy(reading, first="left"), [mirror(o) for o in script])
    assert a == b


@pytest.mark.parametrize("reading", ["scan", "adjacent"])
@given(script=scripts(), k=st.integers(0, 7))
def test_rotating_a_cyclic_order_changes_nothing(reading, script, k):
    # the world starts a cyclic order at the positive x-axis, a convention the robot cannot see
    a = outcome(FunnelStrategy(reading), script)
    b = outcome(FunnelStrategy(reading), [rotate(o, k + i) for i, o in enumerate(script)])
    assert a == b


def test_mirroring_a_scripted_funnel():
    script = [obs("R1 L2", stop="start"), obs("R1 L2", stop="length"),
              obs("R1 R3 L2", events=[split(1, 1, 3)]), obs("R1 R3 L2", stop="length")]
    right = run(FunnelStrategy(), script)
    left = run(FunnelStrategy(first="left"), [mirror(o) for o in script])
    assert right == left == [toward(1, 1), toward(2, 3), toward(2, None, resume=True),
                             toward(3, 6)]


# -- memoryless --------------------------------------------------------------------------------

@given(script=scripts(), seed=st.integers(0, 100))
def test_memoryless_state_is_all_the_memory(script, seed):
    kw = dict(reading="adjacent", randomized=True, seed=seed)
    p = FunnelStrategy(**kw)
    for k, o in enumerate(script):
        q = FunnelStrategy(**kw)
        before = p.state()
        q.restore(before)
        try:
            c = p.start(o) if k == 0 else p.step(o)
        except (LostTarget, ReadingUndefined) as e:
            with pytest.raises(type(e)):
                q.start(o) if k == 0 else q.step(o)
            return
        assert (q.start(o) if k == 0 else q.step(o)) == c
        assert q.state() == p.state()


def test_the_policy_keeps_no_other_attribute():
    p = FunnelStrategy(randomized=True, seed=1)
    _stages(p, 3)
    config = {"a1", "a2", "ratio", "first", "randomized", "eps_bits", "eps", "schedule",
              "name", "_reading", "_rng", "log", "arrival"}
    state = {"_gl", "_gr", "_funnel", "_funnels"}
    assert set(vars(p)) == config | state
    assert set(StrategyState.__dataclass_fields__) == {"g_l", "g_r", "funnel", "funnels", "rng"}


# -- (h) readings --------------------------------------------------------------------------------

@pytest.mark.parametrize("spec, cyclic, heading, expect_scan, expect_adj", [
    # linear at s: R's boundary then L's; most advanced R last, most advanced L first
    ("R1 R2 L3 L4", False, None, (3, 2), (3, 2)),
    ("R1 r2 l3 L4", False, None, (4, 1), (4, 1)),           # primitive gaps skipped
    ("R1 R2", False, None, (None, 2), (None, 2)),
    ("L1 L2", False, None, (1, None), (1, None)),
    ("", False, None, (None, None), (None, None)),
    # interleaved labels: the readings differ
    ("R1 L2 R3", False, None, (2, 3), (2, 1)),
    ("R1 R2 L3 R4 L5", False, None, (3, 4), (3, 4)),        # two R->L pairs: scan's answer
    ("R1 R2 L3 R4 L5", False, 2, (3, 4), (3, 2)),           # ... the heading picks one
    ("L1 R2", False, None, (1, 2), (1, 2)),                 # no R->L pair
    # cyclic, cut at the heading: R heading comes last, L heading first
    ("L2 R3 R1 L4", True, 1, (4, 1), (4, 1)),
    ("L2 R3 R1 L4", True, 4, (4, 1), (4, 1)),
    ("R1 L2 L3 R4", True, 4, (2, 4), (2, 1)),               # heading 4: cut just after it
    # cyclic, no heading: two label blocks give one mouth
    ("L2 L4 R5 R1", True, None, (2, 1), (2, 1)),
    ("R5 R1 l9 L2 L4", True, None, (2, 1), (2, 1)),
    ("R1 L2 R3 L4", True, 1, (2, 1), (2, 1)),
])
def test_readings_on_hand_made_orders(spec, cyclic, heading, expect_scan, expect_adj):
    o = obs(spec, cyclic=cyclic, oracle_=(99, 98))  # a wrong oracle: never looked at
    assert scan(o, heading=heading) == expect_scan
    assert adjacent(o, heading=heading) == expect_adj


def test_cyclic_order_without_reference_is_undefined():
    o = obs("R1 L2 R3 L4", cyclic=True)
    with pytest.raises(ReadingUndefined):
        scan(o)
    with pytest.raises(ReadingUndefined):
        adjacent(o)  # two R->L pairs and no heading to choose
    with pytest.raises(ReadingUndefined):
        scan(obs("R1 R2", cyclic=True))
    assert scan(obs("R1 r2", cyclic=True)) == (None, 1)  # one non-primitive gap needs no cut
    assert adjacent(obs("R1 R2 L3", cyclic=True)) == (3, 2)


def test_linearize_the_heading_cut():
    o = obs("L1 R2 R3 L4", cyclic=True)
    assert [g.handle for g in linearize(o, heading=3)] == [4, 1, 2, 3]
    assert [g.handle for g in linearize(o, heading=1)] == [1, 2, 3, 4]
    assert [g.handle for g in linearize(o, heading=77)] == [4, 1, 2, 3]  # absent: the mouth
    assert [g.handle for g in linearize(obs("R3 L1"), heading=3)] == [3, 1]  # linear: as is


def test_oracle_reading():
    o = obs("R1 L2 R3", oracle_=(2, 1))
    assert oracle(o) == (2, 1)
    with pytest.raises(ReadingUndefined):
        oracle(obs("R1"))
    p = FunnelStrategy("oracle")
    assert p.start(obs("R1 L2 R3", stop="start", oracle_=(2, 1))) == toward(1, 1)
    assert p.name == "funnel-det/oracle"
    assert claim_id("oracle") == "identify-oracle" and claim_id("adjacent") == "identify-adjacent"


@st.composite
def observations(draw):
    n = draw(st.integers(0, 7))
    labels = draw(st.lists(st.sampled_from("LR"), min_size=n, max_size=n))
    prim = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    handles = draw(st.permutations(range(1, n + 1)))
    cyclic = draw(st.booleans())
    heading = draw(st.one_of(st.none(), st.integers(1, n + 1)))
    gv = tuple(GapView(h, lab, p) for h, lab, p in zip(handles, labels, prim, strict=True))
    return Observation(gv, cyclic, (), False), heading


def _safe(reading, o, heading):
    try:
        return reading(o, heading=heading)
    except ReadingUndefined:
        return "undefined"


@pytest.mark.parametrize("reading", [scan, adjacent])
@given(case=observations(), k=st.integers(0, 6))
def test_reading_laws(reading, case, k):
    o, heading = case
    r = _safe(reading, o, heading)
    assert _safe(reading, rotate(o, k), heading) == r
    m = _safe(reading, mirror(o), heading)
    assert m == (r if r == "undefined" else (r[1], r[0]))
    if r != "undefined":
        labels = {g.handle: (g.label, g.primitive) for g in o.gaps}
        assert r[0] is None or labels[r[0]] == ("L", False)
        assert r[1] is None or labels[r[1]] == ("R", False)
        # an answer exists whenever a non-primitive gap of that label does
        for h, lab in zip(r, "LR", strict=True):
            assert (h is None) == all(g.primitive or g.label != lab for g in o.gaps)


@given(case=observations())
def test_readings_agree_on_sorted_linear_scans(case):
    o, _ = case
    o = Observation(tuple(sorted(o.gaps, key=lambda g: g.label == "L")), False, (), False)
    assert scan(o) == adjacent(o)


def test_doctests():
    for mod in (readings_mod, strategy_mod):
        assert doctest.testmod(mod).failed == 0


# -- arrival: the paper's rules at a reached vertex (default) and the variant "restart" ---------

def _at_nose(arrival, events, seen="L1 R3", **kw):
    # a funnel g_l = 1, g_r = 2; stage 1 walks toward g_r and reaches its vertex, where the
    # world reports the splits of 2 (the reached gap is no longer observed)
    p = FunnelStrategy(arrival=arrival, **kw)
    p.start(obs("L1 R2", stop="start"))
    return p, p.step(obs(seen, stop="reached", events=events))


def test_arrival_rule1_the_stage_goes_on():
    p, cmd = _at_nose("rules", [split(2, 2, 3)])
    assert cmd == toward(3, None, resume=True)  # the remainder of stage 1, toward the new g_r
    assert (p.state().g_l, p.state().g_r, p.state().funnels) == (1, 3, 1)
    assert p.state().funnel.stage == 1


def test_arrival_rule1_is_the_default():
    assert FunnelStrategy().arrival == "rules"
    p = FunnelStrategy()
    p.start(obs("L1 R2", stop="start"))
    assert p.step(obs("L1 R3", stop="reached", events=[split(2, 2, 3)])) == \
        toward(3, None, resume=True)


def test_arrival_restart_starts_a_new_funnel():
    p, cmd = _at_nose("restart", [split(2, 2, 3)])
    assert cmd == toward(3, 1)  # stage 1 of a fresh funnel
    assert (p.state().g_l, p.state().g_r, p.state().funnels) == (1, 3, 2)


def test_arrival_rule2_ends_the_funnel():
    # the reached g_r splits into an L gap 3: rule 2 sets it as g_l, the reached g_r is gone
    p, cmd = _at_nose("rules", [split(2, 2, 3)], seen="L1 L3")
    assert (p.state().g_l, p.state().g_r) == (3, None)
    assert cmd == toward(3)  # one gap: no funnel, no resumed stage


def test_arrival_rules_1_and_2_at_once():
    # an R gap 3 and an L gap 4 split off the reached g_r: g_r = 3 (rule 1), g_l = 4 (rule 2,
    # a critical point): a fresh funnel, never the old stage
    p, cmd = _at_nose("rules", [split(2, 2, 3), split(2, 2, 4)], seen="L1 L4 R3")
    assert (p.state().g_l, p.state().g_r, p.state().funnels) == (4, 3, 2)
    assert cmd == toward(3, 1)


def test_arrival_rule3_nothing_behind():
    p, cmd = _at_nose("rules", [], seen="L1")
    assert (p.state().g_l, p.state().g_r) == (1, None) and cmd == toward(1)


def test_arrival_two_children_of_the_label_the_reading_chooses():
    # two R gaps split off the reached g_r; scan (linear order at a boundary point) takes the
    # last R gap, 4, and the choice is logged
    p, cmd = _at_nose("rules", [split(2, 2, 3), split(2, 2, 4)], seen="L1 R3 R4")
    assert p.state().g_r == 4 and cmd == toward(4, None, resume=True)
    assert any("children of its label" in line for line in p.log)


def test_arrival_two_children_of_the_other_label_the_reading_chooses():
    # two L gaps split off the reached g_r (rule 2 for each, read one at a time the last, 5,
    # would be g_l); the reading (scan: here the first L gap, 4) chooses, logged; rule 2 ends
    # the funnel and a fresh one starts toward the new g_r (regression:
    # proofs/instances/target-behind-arrival-two-l-children)
    p, cmd = _at_nose("rules", [split(2, 2, 3), split(2, 2, 4), split(2, 2, 5)],
                      seen="L4 L5 R3")
    assert (p.state().g_l, p.state().g_r) == (4, 3) and cmd == toward(3, 1)
    assert any("children of the other label L [4, 5]; gl = 4" in line for line in p.log)
    # the reading's choice, not the world's order: with the L gaps seen the other way it is 5
    q, _ = _at_nose("rules", [split(2, 2, 3), split(2, 2, 4), split(2, 2, 5)],
                    seen="L5 L4 R3")
    assert q.state().g_l == 5


def test_arrival_rules_randomized_keeps_the_draw():
    p = FunnelStrategy(randomized=True, eps=F(1, 2), arrival="rules")
    p.start(obs("L1 R2", stop="start"))
    cmd = p.step(obs("L1 R3", stop="reached", events=[split(2, 2, 3)]))
    assert cmd == MoveToward(3, None, F(1, 2), resume=True)
    q = FunnelStrategy(randomized=True, eps=F(1, 2), arrival="restart")
    q.start(obs("L1 R2", stop="start"))
    assert q.step(obs("L1 R3", stop="reached", events=[split(2, 2, 3)])) == \
        MoveToward(3, F(1), F(1, 2))


def test_arrival_variants_agree_away_from_arrivals():
    # no reached stop: the variants give the same commands (the rules are one implementation)
    script = [obs("R1 L2", stop="start"), obs("R1 L2", stop="length"),
              obs("R3 L2", events=[split(1, 1, 3)]), obs("R3 L2", stop="length"),
              obs("R3", events=[gone(2)])]
    assert run(FunnelStrategy(arrival="rules"), script) == \
        run(FunnelStrategy(arrival="restart"), script)


def test_arrival_name_and_bad_value():
    assert FunnelStrategy(arrival="restart").name == "funnel-det/scan/restart"
    assert FunnelStrategy().name == "funnel-det/scan"
    with pytest.raises(InputError, match="arrival"):
        FunnelStrategy(arrival="again")
