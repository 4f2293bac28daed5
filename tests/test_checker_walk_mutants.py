"""The checker's walk rebuilding (exactstreet/checker/walk.py: ``build_path``, ``_event_line``,
``stage_records``, ``exact_sum``, ``_pair``, ``walk_verdict``, ``_additive_verdict``) pinned
step for step, for mutmut's sixth run (docs/mutation/numbers-fields-walk.md).

Each test tampers one committed certificate in one place and asserts the exact failing step
(or the exact verdict) the checker re-derives; the functions that have no certificate-level
boundary (``exact_sum``, ``_pair``, ``stage_records``) are also called directly.
"""

import copy
from fractions import Fraction
from pathlib import Path

import pytest

from exactstreet import checker
from exactstreet.checker import numbers as N
from exactstreet.checker import walk as cwalk

CERTS = Path(__file__).parents[1] / "proofs" / "certificates"


def _load(name):
    return checker.loads((CERTS / f"{name}.cert.json").read_text())


@pytest.fixture(scope="module")
def certs():
    out = {"ST": _load("det-ratio-9-staircase-rules"), "TB": _load("target-behind-staircase")}
    for c in out.values():
        assert checker.check(c).valid
    return out


def _w(c):
    return c["claims"][0]["walk"]


def _p(c, i):
    return _w(c)["path"][i]


def _m(c, i):
    return _w(c)["moves"][i]


def _line(c, mi, ei, line):
    _m(c, mi)["events"][ei]["line"] = line


def _params(c, **kw):
    c["claims"][0]["params"].update(kw)


W = "claims[0].walk"
UNDECIDED = "claims[0]: could not decide the crossing at claims[0].walk.path[3] within 4096 bits"


def _undecided_crossing(c, toward, line):
    _p(c, 3).update(toward=toward)
    _p(c, 3).pop("approx")
    _line(c, 2, 0, line)

# -- stage_records: the strategy's stage rules, called directly ------------------------------------

def _st(k, i, side, resume=False):
    return {"stage": {"funnel": k, "index": i, "side": side, "resume": resume}}


def _right_first(k, w):
    return "right", "first = right"


def test_stage_records_number_the_stages_and_funnels():
    assert cwalk.stage_records([], _right_first, "w") == ([], 0)
    assert cwalk.stage_records([{"stage": None}, 3, {}], _right_first, "w") == \
        ([None, None, None], 0)
    moves = [_st(0, 1, "right"), _st(0, 1, "right", True), _st(0, 2, "left"), {"stage": None},
             _st(1, 1, "right"), _st(1, 2, "left"), _st(1, 2, "left", True), _st(1, 3, "right")]
    out, funnels = cwalk.stage_records(moves, _right_first, "w")
    assert out == [(0, 1, 0), (0, 1, 0), (0, 2, 2), None, (1, 1, 4), (1, 2, 5), (1, 2, 5),
                   (1, 3, 7)]
    assert funnels == 2


def test_stage_records_ask_each_funnel_for_its_side():
    asked = []

    def first(k, w):
        asked.append((k, w))
        return ("left" if k == 1 else "right"), f"draw {k}"

    moves = [_st(0, 1, "right"), _st(1, 1, "left"), _st(1, 2, "right"), _st(1, 3, "left")]
    out, funnels = cwalk.stage_records(moves, first, "x.walk")
    assert out == [(0, 1, 0), (1, 1, 1), (1, 2, 2), (1, 3, 3)] and funnels == 2
    assert asked == [(0, "x.walk.moves[0]"), (1, "x.walk.moves[1]"), (1, "x.walk.moves[2]"),
                     (1, "x.walk.moves[3]")]


STAGE_FAILS = [
    ([{"stage": {"index": 1, "side": "right", "resume": False}}],
     "w.moves[0].stage: missing field 'funnel'"),
    ([{"stage": {"funnel": "0", "index": 1, "side": "right", "resume": False}}],
     "w.moves[0].stage.funnel: expected int"),
    ([{"stage": {"funnel": False, "index": 1, "side": "right", "resume": False}}],
     "w.moves[0].stage.funnel: expected int"),
    ([{"stage": {"funnel": 0, "side": "right", "resume": False}}],
     "w.moves[0].stage: missing field 'index'"),
    ([{"stage": {"funnel": 0, "index": 1.0, "side": "right", "resume": False}}],
     "w.moves[0].stage.index: expected int"),
    ([{"stage": {"funnel": 0, "index": 1, "resume": False}}],
     "w.moves[0].stage: missing field 'side'"),
    ([{"stage": {"funnel": 0, "index": 1, "side": 1, "resume": False}}],
     "w.moves[0].stage.side: expected str"),
    ([{"stage": {"funnel": 0, "index": 1, "side": "right"}}],
     "w.moves[0].stage: missing field 'resume'"),
    ([{"stage": {"funnel": 0, "index": 1, "side": "right", "resume": 0}}],
     "w.moves[0].stage.resume: expected bool"),
    ([{"stage": []}], "w.moves[0].stage: missing field 'funnel'"),
    ([_st(-1, 1, "right")], "w.moves[0].stage.funnel: funnels are numbered from 0, got -1"),
    ([_st(0, 0, "right")], "w.moves[0].stage.index: stages are 1..512, got 0"),
    ([_st(0, 513, "right")], "w.moves[0].stage.index: stages are 1..512, got 513"),
    ([_st(0, 512, "left")],
     "w.moves[0].stage.index: stage 512 of funnel 0 must directly follow its stage 511"),
    ([_st(0, 1, "right", True)],
     "w.moves[0].stage: a resumed stage must continue the previous move's stage"),
    ([_st(0, 1, "right"), {"stage": None}, _st(0, 1, "right", True)],
     "w.moves[2].stage: a resumed stage must continue the previous move's stage"),
    ([_st(0, 1, "right"), _st(0, 2, "left", True)],
     "w.moves[1].stage: a resumed stage must continue the previous move's stage"),
    ([_st(0, 1, "right"), _st(1, 1, "right", True)],
     "w.moves[1].stage: a resumed stage must continue the previous move's stage"),
    ([_st(1, 1, "right")],
     "w.moves[0].stage.funnel: funnel 1 starts after 0 funnel(s): funnels start in order"),
    ([_st(0, 1, "right"), _st(0, 1, "right")],
     "w.moves[1].stage.funnel: funnel 0 starts after 1 funnel(s): funnels start in order"),
    ([_st(0, 1, "right"), _st(0, 3, "right")],
     "w.moves[1].stage.index: stage 3 of funnel 0 must directly follow its stage 2"),
    ([_st(0, 1, "right"), _st(1, 2, "left")],
     "w.moves[1].stage.index: stage 2 of funnel 1 must directly follow its stage 1"),
    ([_st(0, 1, "right"), {"stage": None}, _st(0, 2, "left")],
     "w.moves[2].stage.index: stage 2 of funnel 0 must directly follow its stage 1"),
    ([_st(0, 2, "left")],
     "w.moves[0].stage.index: stage 2 of funnel 0 must directly follow its stage 1"),
    ([_st(0, 1, "left")],
     "w.moves[0].stage.side: stage 1 of funnel 0 heads 'left', but first = right puts its odd "
     "stages on the right (this stage: right)"),
    ([_st(0, 1, "right"), _st(0, 2, "right")],
     "w.moves[1].stage.side: stage 2 of funnel 0 heads 'right', but first = right puts its "
     "odd stages on the right (this stage: left)"),
    ([_st(0, 1, "right"), _st(0, 2, "left"), _st(0, 3, "left")],
     "w.moves[2].stage.side: stage 3 of funnel 0 heads 'left', but first = right puts its odd "
     "stages on the right (this stage: right)"),
]


@pytest.mark.parametrize("moves, step", STAGE_FAILS)
def test_stage_records_name_every_broken_rule(moves, step):
    with pytest.raises(N.Fail) as e:
        cwalk.stage_records(moves, _right_first, "w")
    assert str(e.value) == step


def test_stage_records_with_left_odd_stages():
    def first(k, w):
        return "left", "the seed"

    out, funnels = cwalk.stage_records([_st(0, 1, "left"), _st(0, 2, "right")], first, "w")
    assert out == [(0, 1, 0), (0, 2, 1)] and funnels == 1
    with pytest.raises(N.Fail) as e:
        cwalk.stage_records([_st(0, 1, "left"), _st(0, 2, "left")], first, "w")
    assert str(e.value) == ("w.moves[1].stage.side: stage 2 of funnel 0 heads 'left', but the "
                            "seed puts its odd stages on the left (this stage: right)")


def test_the_last_stage_is_allowed():
    moves = [_st(0, i, "right" if i % 2 else "left") for i in range(1, cwalk.MAX_STAGE + 1)]
    out, funnels = cwalk.stage_records(moves, _right_first, "w")
    assert out[-1] == (0, 512, 511) and funnels == 1


# -- exact_sum and _pair ------------------------------------------------------------------------

def test_exact_sum_is_exact_and_balanced():
    assert cwalk.exact_sum([]) == 0 and type(cwalk.exact_sum([])) is Fraction
    assert cwalk.exact_sum(iter([])) == 0
    assert cwalk.exact_sum([Fraction(1, 2), Fraction(1, 3), Fraction(1, 6), Fraction(1)]) == 2
    assert cwalk.exact_sum((Fraction(1, 2), Fraction(1, 4), Fraction(1, 8))) == Fraction(7, 8)
    xs = [N.sqrt(Fraction(k)) for k in (2, 3, 5, 6, 7)]
    assert cwalk.exact_sum(xs[:1]) is xs[0]
    s = cwalk.exact_sum(xs)  # ((x0 + x1) + (x2 + x3)) + x4
    assert s.op == "+" and s.args[1] is xs[4]
    left = s.args[0]
    assert left.args[0].args == (xs[0], xs[1]) and left.args[1].args == (xs[2], xs[3])
    s3 = cwalk.exact_sum(xs[:3])  # (x0 + x1) + x2
    assert s3.args[0].args == (xs[0], xs[1]) and s3.args[1] is xs[2]
    lo, hi = N.enclosure(s, 40)
    assert Fraction(10) < lo and hi < Fraction(11)  # 10.477...


def test_pair_reads_a_gap_pair():
    assert cwalk._pair([1, None], 5, "w") == (1, None)
    assert cwalk._pair([None, 4], 5, "w") == (None, 4)
    assert cwalk._pair([0, 4], 5, "w") == (0, 4) and type(cwalk._pair([0, 4], 5, "w")) is tuple


@pytest.mark.parametrize("raw, step", [
    ((1, 2), "w: expected [g_l, g_r]"), ([1], "w: expected [g_l, g_r]"),
    ([1, 2, 3], "w: expected [g_l, g_r]"), (None, "w: expected [g_l, g_r]"),
    ("12", "w: expected [g_l, g_r]"),
    ([1, 5], "w[1]: expected a vertex index in 0..4"),
    ([5, 1], "w[0]: expected a vertex index in 0..4"),
    ([True, 1], "w[0]: expected a vertex index in 0..4"),
])
def test_pair_names_what_is_wrong(raw, step):
    with pytest.raises(N.Fail) as e:
        cwalk._pair(raw, 5, "w")
    assert str(e.value) == step


# -- build_path from an expectation piece (its first reader of the walk's path) -------------------

@pytest.fixture(scope="module")
def rand_ratio():
    """rand-ratio-5.33 on t-funnel-small (its 16 pieces; checked valid in
    tests/test_checker_expect.py): build_path is the first to read a piece walk's path."""
    return _load("rand-ratio-5.33-t-funnel-small")


def _piece_walk(c):
    return c["claims"][0]["expectation"]["pieces"][0]["walk"]


PW = "claims[0].expectation.pieces[0].walk"


@pytest.mark.parametrize("change, step", [
    (lambda c: _piece_walk(c).pop("path"), f"{PW}: missing field 'path'"),
    (lambda c: _piece_walk(c).update(path={"a": 1}), f"{PW}.path: expected list"),
    (lambda c: _piece_walk(c).update(path="ab"), f"{PW}.path: expected list"),
    (lambda c: _piece_walk(c).pop("moves"), f"{PW}: missing field 'moves'"),
    (lambda c: _piece_walk(c)["path"].pop(), f"{PW}.moves: 2 moves for 1 path segments"),
    (lambda c: _piece_walk(c)["path"][0].update(vertex=1),
     f"{PW}.path[0]: the path does not start at s"),
    (lambda c: _piece_walk(c)["path"][1].pop("at"), f"{PW}.path[1]: missing field 'at'"),
])
def test_a_piece_walk_path_is_read_by_build_path(rand_ratio, change, step):
    c = copy.deepcopy(rand_ratio)
    change(c)
    r = checker.check(c)
    assert (r.valid, r.failing_step) == (False, step)


def test_walk_verdict_without_parameters_is_refused():
    with pytest.raises(N.Fail) as e:
        cwalk.walk_verdict("det-ratio-9", None, 0, 1, {}, "claims[2].walk", {}, None)
    assert str(e.value) == "claims[2].walk: no walk parameters"


# -- build_path called directly: the step length it is given ------------------------------------

def _st_build(certs, step_length):
    """build_path on ST's walk with a chosen step length for its one metric step (path[2],
    from vertex 2 = (3, 1/2) toward vertex 4 = (6, 11/20): full length sqrt(9 + 1/400))."""
    from exactstreet.checker.geometry import Poly
    from exactstreet.checker.numbers import parse_rational
    c = certs["ST"]
    verts = [(parse_rational(x, "x"), parse_rational(y, "y")) for x, y in
             c["instance"]["vertices"]]
    return cwalk.build_path(Poly(verts), 0, 12, copy.deepcopy(_w(c)), "w", step_length,
                            approx=False)


def test_build_path_passes_the_step_its_index_and_segments(certs):
    seen = []

    def step_length(i, node, seg_len, w):
        seen.append((i, node["at"], len(seg_len), w))
        return N.sqrt(Fraction(9 + Fraction(1, 400))) / 2  # half way

    try:  # the rest of the walk may no longer fit: only the call is looked at
        _st_build(certs, step_length)
    except N.Fail:
        pass
    assert seen == [(2, "step", 1, "w.path[2]")]


@pytest.mark.parametrize("d", [
    N.sub(N.mul(N.sqrt(Fraction(2)), N.sqrt(Fraction(2))), 2),  # 0, as no interval decides
    N.sqrt(Fraction(9 + Fraction(1, 400))),  # the full length, as another expression
])
def test_an_undecidable_step_length_names_its_step(certs, d):
    with pytest.raises(N.CheckUndecided) as e:
        _st_build(certs, lambda i, node, seg_len, w: d)
    assert str(e.value) == "could not decide the step length at w.path[2] within 4096 bits"


def _square_step(d):
    """build_path on a square of side 4: from vertex 0 a metric step of length ``d`` toward
    vertex 1 (distance exactly 4)."""
    from exactstreet.checker.geometry import Poly
    P = Poly([(Fraction(0), Fraction(0)), (Fraction(4), Fraction(0)), (Fraction(4), Fraction(4)),
              (Fraction(0), Fraction(4))])
    walk = {"path": [{"at": "vertex", "vertex": 0}, {"at": "step", "toward": 1}], "moves": [{}]}
    return cwalk.build_path(P, 0, 2, walk, "w", lambda i, node, seg_len, w: d)


def test_approx_coordinates_are_compared_only_when_asked():
    from exactstreet.checker.geometry import Poly
    P = Poly([(Fraction(0), Fraction(0)), (Fraction(4), Fraction(0)), (Fraction(4), Fraction(4)),
              (Fraction(0), Fraction(4))])
    walk = {"path": [{"at": "vertex", "vertex": 0},
                     {"at": "step", "toward": 1, "approx": ["9", "9"]}], "moves": [{}]}
    W = cwalk.build_path(P, 0, 2, walk, "w", lambda *a: Fraction(3), approx=False)
    assert W.pts[1].q() == (3, 0)
    with pytest.raises(N.Fail) as e:
        cwalk.build_path(P, 0, 2, walk, "w", lambda *a: Fraction(3))
    assert str(e.value) == ("w.path[1].approx[0]: the stated coordinate 9 disagrees with the "
                            "recomputed value")


def test_a_step_is_strictly_between_its_start_and_its_vertex():
    W = _square_step(Fraction(3))
    assert W.pts[1].q() == (3, 0) and W.seg_len == [3] and W.reached is False
    for d, why in ((Fraction(0), "the step length left is not positive"),
                   (Fraction(-1), "the step length left is not positive"),
                   (Fraction(4), "the step reaches or passes the vertex (a stop at the vertex "
                                 "is written as the vertex)"),
                   (Fraction(5), "the step reaches or passes the vertex (a stop at the vertex "
                                 "is written as the vertex)")):
        with pytest.raises(N.Fail) as e:
            _square_step(d)
        assert str(e.value) == f"w.path[1]: {why}"


# -- build_path and _event_line: every failing step of the rebuilt path ---------------------------

# ST: det-ratio-9 on the staircase (rules): path[1] vertex 2, path[2] a metric step toward 4,
# path[3..8] crossings toward 13 (path[3] names event 0 of move 2).  TB: target-behind on the
# other staircase: s = (-1, -1), path[1] crosses y = 0 (event 0 of move 0) toward (-1, 2).
CASES = [
    ("ST", lambda c: _p(c, 0).update(vertex=1), f"{W}.path[0]: the path does not start at s"),
    ("ST", lambda c: _p(c, 0).update(at="step"), f"{W}.path[0]: the path does not start at s"),
    ("ST", lambda c: _p(c, 0).update(vertex=99),
     f"{W}.path[0].vertex: expected a vertex index in 0..13"),
    ("ST", lambda c: _p(c, 0).pop("vertex"), f"{W}.path[0]: missing field 'vertex'"),
    ("ST", lambda c: _p(c, 0).update(at=1), f"{W}.path[0].at: expected str"),
    ("ST", lambda c: _p(c, 2).update(at=None), f"{W}.path[2].at: expected str"),
    ("ST", lambda c: _p(c, 2).pop("at"), f"{W}.path[2]: missing field 'at'"),
    ("ST", lambda c: _w(c)["path"].__setitem__(3, 5), f"{W}.path[3]: missing field 'at'"),
    ("ST", lambda c: _p(c, 1).update(vertex=99),
     f"{W}.path[1].vertex: expected a vertex index in 0..13"),
    ("ST", lambda c: _p(c, 1).pop("vertex"), f"{W}.path[1]: missing field 'vertex'"),
    ("ST", lambda c: _p(c, 2).update(toward=99),
     f"{W}.path[2].toward: expected a vertex index in 0..13"),
    ("ST", lambda c: _p(c, 2).pop("toward"), f"{W}.path[2]: missing field 'toward'"),
    ("ST", lambda c: _p(c, 2).update(toward=2),
     f"{W}.path[2]: a move toward the vertex the robot stands on"),
    ("ST", lambda c: _p(c, 3).pop("event"), f"{W}.path[3]: missing field 'event'"),
    ("ST", lambda c: _p(c, 3).update(event=5),
     f"{W}.path[3].event: the crossing names event 5, which move 2 does not list"),
    ("ST", lambda c: _p(c, 3).update(event=1),
     f"{W}.path[3].event: the crossing names event 1, which move 2 does not list"),
    ("ST", lambda c: _p(c, 3).update(event=-1),
     f"{W}.path[3].event: the crossing names event -1, which move 2 does not list"),
    ("ST", lambda c: _p(c, 3).update(event=True),
     f"{W}.path[3].event: the crossing names event True, which move 2 does not list"),
    ("ST", lambda c: _p(c, 3).update(event="0"),
     f"{W}.path[3].event: the crossing names event '0', which move 2 does not list"),
    ("ST", lambda c: _m(c, 2).pop("events"), f"{W}.path[3]: its move: missing field 'events'"),
    ("ST", lambda c: _m(c, 2).update(events={}), f"{W}.path[3]: its move.events: expected list"),
    ("ST", lambda c: _m(c, 2)["events"].__setitem__(0, 3),
     f"{W}.path[3].event: the named event is not an object"),
    ("ST", lambda c: _m(c, 2)["events"][0].update(at="start"),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0].pop("at"),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0].pop("line"),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0].update(line=None),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0].update(line={"a": 1, "b": 2}),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0]["line"].append(["0", "0"]),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _m(c, 2)["events"][0]["line"].pop(),
     f"{W}.path[3].event: the named event has no critical line at the stop"),
    ("ST", lambda c: _line(c, 2, 0, [["6", "11/20"], ["6", "11/20"]]),
     f"{W}.path[3].event: the event's line is a single point"),
    ("ST", lambda c: _m(c, 2)["events"][0]["line"].__setitem__(0, ["6"]),
     f"{W}.path[3]: event line[0]: expected a point [x, y]"),
    ("ST", lambda c: _m(c, 2)["events"][0]["line"].__setitem__(1, ["x", "1"]),
     f"{W}.path[3]: event line[1][0]: not an exact rational: 'x'"),
    ("ST", lambda c: _m(c, 2)["events"][0]["line"].__setitem__(1, ["1", "y"]),
     f"{W}.path[3]: event line[1][1]: not an exact rational: 'y'"),
    ("ST", lambda c: _p(c, 3).update(at="crossing"),
     f"{W}.path[3].at: unknown construction 'crossing'"),
    ("ST", lambda c: _p(c, 1).update(approx="3"), f"{W}.path[1].approx: expected [x, y]"),
    ("ST", lambda c: _p(c, 1).update(approx=["3"]), f"{W}.path[1].approx: expected [x, y]"),
    ("ST", lambda c: _p(c, 1).update(approx=["3", "0.5", "0"]),
     f"{W}.path[1].approx: expected [x, y]"),
    ("ST", lambda c: _p(c, 1).update(approx=("3", "0.5")), f"{W}.path[1].approx: expected [x, y]"),
    ("ST", lambda c: _p(c, 1).update(approx=["4", "0.5"]),
     f"{W}.path[1].approx[0]: the stated coordinate 4 disagrees with the recomputed value"),
    ("ST", lambda c: _p(c, 1).update(approx=["3", "0.6"]),
     f"{W}.path[1].approx[1]: the stated coordinate 0.6 disagrees with the recomputed value"),
    ("ST", lambda c: _p(c, 2)["approx"].__setitem__(0, "3.95848562"),
     f"{W}.path[2].approx[0]: the stated coordinate 3.95848562 disagrees with the recomputed "
     "value"),
    ("ST", lambda c: _p(c, 3)["approx"].__setitem__(1, "0.54624"),
     f"{W}.path[3].approx[1]: the stated coordinate 0.54624 disagrees with the recomputed value"),
    ("ST", lambda c: (_w(c).update(path=[]), _w(c).update(moves=[])),
     f"{W}.moves: 0 moves for -1 path segments"),
    ("ST", lambda c: _w(c)["moves"].pop(), f"{W}.moves: 9 moves for 10 path segments"),
    ("ST", lambda c: _w(c)["path"].pop(), f"{W}.moves: 10 moves for 9 path segments"),
    ("ST", lambda c: _w(c).update(path={}), f"{W}.path: expected list"),
    ("ST", lambda c: _w(c).pop("path"), f"{W}: missing field 'path'"),
    ("ST", lambda c: _params(c, unit=3), f"{W}.path[2]: the step length left is not positive"),
    ("ST", lambda c: _params(c, unit=8),
     f"{W}.path[2]: the step reaches or passes the vertex (a stop at the vertex is written as "
     "the vertex)"),
    ("ST", lambda c: (_p(c, 1).update(vertex=3), _p(c, 1).pop("approx")),
     f"{W}.path[1] (segment from path[0]): the segment crosses edge (1, 2): it leaves the "
     "polygon"),
    ("ST", lambda c: _w(c).pop("reached"), f"{W}: missing field 'reached'"),
    ("ST", lambda c: (_p(c, 10).update(vertex=11), _p(c, 10).pop("approx")),
     f"{W}.reached: stated true, but the path does not end at t"),
    ("ST", lambda c: _w(c).update(reached=False),
     "claims[0].verdict.status: stated holds, re-derived undecided"),
    # from the irrational step point of path[2] (on the edge from vertex 2 toward vertex 4):
    # a line along that edge and a motion along it (parallel, no interval decides it); the
    # line through the start or through vertex 13 (the crossing at an end of the motion)
    ("ST", lambda c: _undecided_crossing(c, 4, [["3", "1/2"], ["6", "11/20"]]), UNDECIDED),
    ("ST", lambda c: _undecided_crossing(c, 13, [["3", "1/2"], ["6", "11/20"]]), UNDECIDED),
    ("ST", lambda c: _undecided_crossing(c, 13, [["1/2", "1"], ["1/2", "5"]]), UNDECIDED),
    ("ST", lambda c: _undecided_crossing(c, 13, [["0", "1"], ["1", "1"]]), UNDECIDED),
    # a crossing exactly at an end of the stated segment: the rational point (9/2, 21/40) of
    # the edge from vertex 2 to vertex 4, reached from the irrational step point along it
    ("ST", lambda c: _undecided_crossing(c, 4, [["9/2", "21/40"], ["9/2", "1"]]), UNDECIDED),
    ("ST", lambda c: _undecided_crossing(c, 4, [["9/2", "0"], ["9/2", "21/40"]]), UNDECIDED),
    ("ST", lambda c: _undecided_crossing(c, 4, [["9/2", "0"], ["9/2", "1"]]),
     f"{W}.path[4].approx[0]: the stated coordinate 3.715366476800613 disagrees with the "
     "recomputed value"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "0"], ["-2", "1"]]),
     f"{W}.path[1]: the motion is parallel to the stated line"),
    ("TB", lambda c: _line(c, 0, 0, [["-1", "5"], ["-1", "7"]]),
     f"{W}.path[1]: the motion is parallel to the stated line"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "3"], ["0", "3"]]),
     f"{W}.path[1]: the crossing is not strictly between the start and the vertex"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "-1"], ["0", "-1"]]),
     f"{W}.path[1]: the crossing is not strictly between the start and the vertex"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "2"], ["0", "2"]]),
     f"{W}.path[1]: the crossing is not strictly between the start and the vertex"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "-2"], ["0", "-2"]]),
     f"{W}.path[1]: the crossing is not strictly between the start and the vertex"),
    ("TB", lambda c: _line(c, 0, 0, [["0", "0"], ["1", "0"]]),
     f"{W}.path[1]: the crossing is not on the stated critical segment"),
    ("TB", lambda c: _line(c, 0, 0, [["-3", "0"], ["-2", "0"]]),
     f"{W}.path[1]: the crossing is not on the stated critical segment"),
    # a crossing at either end of the segment is on it (the events then refuse the line)
    ("TB", lambda c: _line(c, 0, 0, [["-1", "0"], ["0", "0"]]),
     f"{W}.moves[0].events[0].line: not a critical segment of a disappearance: not an "
     "inflection ray of vertex 2"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "0"], ["-1", "0"]]),
     f"{W}.moves[0].events[0].line: not a critical segment of a disappearance: not an "
     "inflection ray of vertex 2"),
    ("TB", lambda c: _line(c, 0, 0, [["-2", "-1"], ["0", "1"]]),
     f"{W}.moves[0].events[0].line: not a critical segment of a disappearance: not an "
     "inflection ray of vertex 2"),
    ("TB", lambda c: _p(c, 1).update(approx=["-1", "0.001"]),
     f"{W}.path[1].approx[1]: the stated coordinate 0.001 disagrees with the recomputed value"),
]


@pytest.mark.parametrize("base, change, step", CASES)
def test_every_path_step_is_named(certs, base, change, step):
    c = copy.deepcopy(certs[base])
    change(c)
    r = checker.check(c)
    assert (r.valid, r.failing_step, r.verdicts) == (False, step, [])


def test_a_crossing_on_the_last_moves_names_its_own_move():
    # update-rules-replaced-g_r: path[5] (of 7) crosses the line of move 4's event 1
    c = _load("update-rules-replaced-g_r")
    r = checker.check(c)
    assert r.valid and r.verdicts == [("update-rules", "refuted")]
    _p(c, 5)["event"] = 9
    assert checker.check(c).failing_step == (
        f"{W}.path[5].event: the crossing names event 9, which move 4 does not list")


def test_a_path_without_approx_coordinates_is_rebuilt_alone(certs):
    c = copy.deepcopy(certs["TB"])
    for node in _w(c)["path"]:
        node.pop("approx", None)
    r = checker.check(c)
    assert r.valid and r.verdicts == [("target-behind", "refuted")]


# -- _additive_verdict: L <= 9 S + 2 u F -----------------------------------------------------------

@pytest.fixture(scope="module")
def additive():
    out = {"rules": _load("det-ratio-9-additive-staircase-rules")}
    for c in out.values():
        assert checker.check(c).valid
    return out


def _fig(c):
    return c["claims"][0]["verdict"]["figures"]


@pytest.mark.parametrize("arrival, change, step", [
    ("rules", lambda c: _fig(c).update(funnels=1),
     "claims[0].verdict.figures.funnels: the stage records number 1 funnels, the verdict "
     "says 1"),
    ("rules", lambda c: _fig(c).update(funnels="2"),
     "claims[0].verdict.figures.funnels: the stage records number 1 funnels, the verdict says "
     "'2'"),
    ("rules", lambda c: _fig(c).update(bound="47.3455630648"),
     "claims[0].verdict.figures.bound: the stated bound 47.3455630648 disagrees with the "
     "recomputed value"),
    ("rules", lambda c: _fig(c).update(shortest_length="5.0383958960"),
     "claims[0].verdict.figures.shortest_length: the stated shortest_length 5.0383958960 "
     "disagrees with the recomputed value"),
    ("rules", lambda c: _w(c).pop("shortest"), f"{W}: missing field 'shortest'"),
    ("rules", lambda c: _w(c)["shortest"].pop("length"), f"{W}.shortest: missing field 'length'"),
    ("rules", lambda c: _w(c)["shortest"].update(length=["5", "5.01"]),
     f"{W}.shortest.length: the recomputed shortest path length is not in the stated "
     "enclosure"),
    ("rules", lambda c: _w(c)["shortest"].update(vertices=[99]),
     f"{W}.shortest.vertices[0]: expected a vertex index in 0..17"),
])
def test_the_additive_verdict_names_every_step(additive, arrival, change, step):
    c = copy.deepcopy(additive[arrival])
    change(c)
    r = checker.check(c)
    assert (r.valid, r.failing_step) == (False, step)


def test_the_additive_figures_are_optional(additive, arrival="rules"):
    c = copy.deepcopy(additive[arrival])
    status = c["claims"][0]["verdict"]["status"]
    c["claims"][0]["verdict"]["figures"] = {}
    r = checker.check(c)
    assert r.valid and r.verdicts == [("det-ratio-9-additive", status)]


def _additive(monkeypatch, L, S=Fraction(2), unit=Fraction(2), figures=None, reached=True):
    """``_additive_verdict`` on chosen lengths: S = 2, u = 2 and F = 2 funnels (stage records
    of funnels 0 and 1, one stage-less move), so 9 S + 2 u F = 26."""
    from types import SimpleNamespace
    monkeypatch.setattr(cwalk, "check_shortest", lambda *a: S)
    monkeypatch.setattr(cwalk, "check_within", lambda *a: None)
    stages = [(0, 1, 0), (0, 2, 1), None, (1, 1, 3), (1, 1, 3)]
    return cwalk._additive_verdict(None, 0, 1, {"shortest": {"length": None}},
                                   SimpleNamespace(reached=reached), L, stages,
                                   SimpleNamespace(unit=unit), figures or {}, "w")


def test_the_additive_bound_is_9s_plus_2uf(monkeypatch):
    assert _additive(monkeypatch, Fraction(26)) == "holds"
    assert _additive(monkeypatch, Fraction(25)) == "holds"
    assert _additive(monkeypatch, Fraction(26) + Fraction(1, 1 << 80)) == "refuted"
    assert _additive(monkeypatch, Fraction(40)) == "refuted"
    assert _additive(monkeypatch, Fraction(40), reached=False) == "undecided"
    assert _additive(monkeypatch, Fraction(20), figures={"bound": "26", "funnels": "2",
                                                         "path_length": "20",
                                                         "shortest_length": "2"}) == "holds"
    with pytest.raises(N.Fail) as e:
        _additive(monkeypatch, Fraction(20), figures={"bound": "25"})
    assert str(e.value) == ("w.verdict.figures.bound: the stated bound 25 disagrees with the "
                            "recomputed value")
    with pytest.raises(N.Fail) as e:
        _additive(monkeypatch, Fraction(20), figures={"path_length": "21"})
    assert str(e.value) == ("w.verdict.figures.path_length: the stated path_length 21 "
                            "disagrees with the recomputed value")
    # an irrational path length exactly at the bound: no interval decides it
    r = N.sqrt(Fraction(2))
    with pytest.raises(N.CheckUndecided) as e:
        _additive(monkeypatch, N.add(N.mul(r, r), 24))
    assert str(e.value) == "could not decide path - (9 SP + 2uF) within 4096 bits"


# -- walk_verdict: the stage ends, the oracle's start, the reached flag, length and figures -------

def _v(c):
    return c["claims"][0]["verdict"]


def _rename(c, claim, status):
    c["claims"][0]["claim"] = _v(c)["claim"] = claim
    _v(c)["status"] = status
    _v(c).pop("figures", None)


@pytest.fixture(scope="module")
def tfunnel():
    """det-ratio-9 on t-funnel-small, read by the oracle (Klein's extremes [7, 2] at s)."""
    c = _load("det-ratio-9-t-funnel-small")
    assert checker.check(c).valid
    return c


VERDICT_CASES = [
    # ST's move 7 has no stage: a metric step there has no length to derive
    ("ST", lambda c: (_w(c)["path"].__setitem__(8, {"at": "step", "toward": 13}),
                      _m(c, 7).update(reason="length")),
     f"{W}.path[8]: a metric step outside a funnel stage (its move has no stage)"),
    # TB's first move stops on its crossing at length 1 = a_1 u: a shorter unit is passed
    ("TB", lambda c: _params(c, unit="999/1000"),
     f"{W}.path[1]: the move walks past the end of its funnel stage"),
    ("TF", lambda c: _w(c).pop("start"), f"{W}: missing field 'start'"),
    ("TF", lambda c: _w(c).update(start=[]), f"{W}.start: expected dict"),
    ("TF", lambda c: _w(c)["start"].update(g=[2, 7]),
     f"{W}.start.g: the oracle reading names Klein's extremes [7, 2] at s, the certificate "
     "[2, 7]"),
    ("TF", lambda c: _w(c)["start"].update(g=[None, 2]),
     f"{W}.start.g: the oracle reading names Klein's extremes [7, 2] at s, the certificate "
     "[None, 2]"),
    ("TF", lambda c: _w(c)["start"]["truth"].update(extremes=[2, 7]),
     f"{W}.start.g: the oracle reading names Klein's extremes [2, 7] at s, the certificate "
     "[7, 2]"),
    ("TF", lambda c: _w(c)["start"].pop("g"), f"{W}.start: missing field 'g'"),
    ("TF", lambda c: _w(c)["start"].update(g=[7]), f"{W}.start.g: expected [g_l, g_r]"),
    ("TF", lambda c: _w(c)["start"].update(g=[7, 99]),
     f"{W}.start.g[1]: expected a vertex index in 0..8"),
    ("TF", lambda c: _w(c)["start"]["truth"].pop("extremes"),
     f"{W}.start.truth: missing field 'extremes'"),
    ("TF", lambda c: _w(c)["start"]["truth"].update(extremes=[7, 99]),
     f"{W}.start.truth.extremes[1]: expected a vertex index in 0..8"),
    ("ST", lambda c: _v(c).update(figures=[]),
     f"{W.removesuffix('.walk')}.verdict.figures: expected an object"),
    ("ST", lambda c: _v(c)["figures"].update(bound="8"),
     f"{W.removesuffix('.walk')}.verdict.figures.bound: the bound of det-ratio-9 is '9', not '8'"),
    ("ST", lambda c: _v(c)["figures"].update(bound=9),
     f"{W.removesuffix('.walk')}.verdict.figures.bound: the bound of det-ratio-9 is '9', not 9"),
    ("ST", lambda c: (_rename(c, "terminates", "holds"), _v(c).update(figures={"bound": "9"})),
     f"{W.removesuffix('.walk')}.verdict.figures.bound: the bound of terminates is None, not '9'"),
    ("ST", lambda c: _w(c).pop("length"), f"{W}: missing field 'length'"),
    ("ST", lambda c: _w(c).pop("shortest"), f"{W}: missing field 'shortest'"),
    ("ST", lambda c: _w(c)["shortest"].pop("length"), f"{W}.shortest: missing field 'length'"),
    ("ST", lambda c: _w(c)["shortest"].update(length=["2", "2.1"]),
     f"{W}.shortest.length: the recomputed shortest path length is not in the stated "
     "enclosure"),
    ("ST", lambda c: _w(c)["shortest"].update(vertices=[99]),
     f"{W}.shortest.vertices[0]: expected a vertex index in 0..13"),
    ("ST", lambda c: _w(c).update(length=["8", "8.4"]),
     f"{W}.length: the recomputed path length is not in the stated enclosure"),
    ("ST", lambda c: _w(c).update(reached=1), f"{W}.reached: expected bool"),
]


@pytest.mark.parametrize("base, change, step", VERDICT_CASES)
def test_every_verdict_step_is_named(certs, tfunnel, base, change, step):
    c = copy.deepcopy(tfunnel if base == "TF" else certs[base])
    change(c)
    r = checker.check(c)
    assert (r.valid, r.failing_step, r.verdicts) == (False, step, [])


@pytest.mark.parametrize("base, change, verdict", [
    # the oracle's start is compared only when the target is not visible from s
    ("TF", lambda c: (_w(c)["start"]["truth"].update(target_visible=True),
                      _w(c)["start"].update(g=[2, 7])), ("det-ratio-9", "refuted")),
    ("TF", lambda c: (_w(c)["start"].pop("truth"), _w(c)["start"].update(g=[2, 7])),
     ("det-ratio-9", "refuted")),
    ("ST", lambda c: _v(c).pop("figures"), ("det-ratio-9", "holds")),
    ("ST", lambda c: _v(c)["figures"].pop("bound"), ("det-ratio-9", "holds")),
    ("ST", lambda c: _rename(c, "terminates", "holds"), ("terminates", "holds")),
    ("ST", lambda c: (_rename(c, "terminates", "undecided"), _w(c).update(reached=False)),
     ("terminates", "undecided")),
    ("ST", lambda c: (_v(c).update(status="undecided"), _w(c).update(reached=False)),
     ("det-ratio-9", "undecided")),
])
def test_verdicts_re_derived_after_a_change(certs, tfunnel, base, change, verdict):
    c = copy.deepcopy(tfunnel if base == "TF" else certs[base])
    change(c)
    r = checker.check(c)
    assert r.valid and r.verdicts == [verdict], r.failing_step


def test_the_stage_end_comparisons_are_named(certs, monkeypatch):
    """The name an undecided sign would print (no committed walk stops exactly at a stage's
    end with an irrational length): each stop of a stage move that is no metric step is
    compared with the stage left, under its own path index."""
    names = []
    real = cwalk.sign

    def sign(x, what="a sign"):
        names.append(what)
        return real(x, what)

    monkeypatch.setattr(cwalk, "sign", sign)
    r = checker.check(copy.deepcopy(certs["ST"]))
    assert r.valid
    assert sorted(n for n in names if n is None or "stage left" in n or n == "a sign") == \
        [f"the stage left at claims[0].walk.path[{k}]" for k in (1, 3, 4, 5, 6, 7)]
