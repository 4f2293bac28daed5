"""Tests that kill the mutants of the checker (exactstreet/checker/; one checker.py in mutmut's
first run, the package in its second) that the other checker tests let survive
(docs/certificates.md, "Mutation testing").

Each test names the mutant class it kills.  They tamper committed certificates
(proofs/certificates) or call one checker function, and assert the exact failing step or value,
so a mutant that changes what is checked, or only what the failure says, fails here.
"""

import copy
import json
from fractions import Fraction
from pathlib import Path

import pytest

from exactstreet import checker
from exactstreet.checker.fields import point_field
from exactstreet.checker.walk import check_arrival_param, check_shortest

CERTS = Path(__file__).parents[1] / "proofs" / "certificates"


def _load(name):
    return checker.loads((CERTS / f"{name}.cert.json").read_text())


def _fails(cert, step):
    r = checker.check(cert)
    assert not r.valid, "the tampered certificate was accepted"
    assert r.failing_step == step, r.failing_step
    return r


# -- loads -------------------------------------------------------------------------------------

def test_loads_names_the_float_literal():
    with pytest.raises(ValueError) as e:
        checker.loads('{"version": 1.0}')
    assert str(e.value) == "float literal 1.0 in a certificate (exact numbers are strings)"


@pytest.mark.parametrize("text", ['{"x": NaN}', '{"x": Infinity}', '{"x": -Infinity}'])
def test_loads_refuses_nan_and_infinity(text):
    # json reads these non-standard constants as floats unless parse_constant refuses them
    with pytest.raises(ValueError, match=r"^float literal -?(NaN|Infinity) in a certificate"):
        checker.loads(text)


def test_loads_names_a_repeated_key_exactly():
    with pytest.raises(ValueError) as e:
        checker.loads('{"a": {"b": 1, "b": 2}}')
    assert str(e.value) == ("the key 'b' appears twice in one object of the certificate "
                            "(give it once)")


# -- the step factors and sides from the parameters -----------------------------------------------

def _params(**kw):
    base = dict(strategy="deterministic", reading="oracle", unit=Fraction(1), eps=None,
                first="right", seed=None, max_moves=200, arrival="rules")
    base.update(kw)
    return checker.Params(**base)


def test_funnel_draws_say_where_the_side_comes_from():
    assert checker.funnel_draws(_params(), 2) == ([1, 1], ["right", "right"], "params.first")
    ms, sides, why = checker.funnel_draws(_params(strategy="randomized", eps=Fraction(1, 2),
                                                   first="left"), 2)
    assert (sides, why) == (["left", "left"], "params.first")
    lo, hi = checker.enclosure(ms[0], 40)  # 2^(1/2)
    assert lo * lo <= 2 <= hi * hi and hi - lo <= Fraction(1, 1 << 40)
    _, _, why = checker.funnel_draws(_params(strategy="randomized", seed=3), 1)
    assert why == "the seed's coin"


def test_seeded_sides_of_both_coins_match_the_strategy():
    # the pipeline's own draws (FunnelStrategy) against the checker's replay, over enough funnels
    # that both coins occur: a replay that never says "right" (or says it for X = 2) differs
    from exactstreet.policies import FunnelStrategy

    for seed in (0, 11):
        pol = FunnelStrategy("oracle", randomized=True, seed=seed)
        mine = [pol._fresh() for _ in range(8)]
        ms, sides, why = checker.funnel_draws(_params(strategy="randomized", seed=seed), 8)
        assert ms == [f.factor for f in mine] and sides == [f.first for f in mine]
        assert set(sides) == {"left", "right"} and why == "the seed's coin"


# -- the walk's stage records (_walk_stages) -------------------------------------------------------

@pytest.fixture(scope="module")
def tfunnel():
    """det-ratio-9 on t-funnel-small: three moves, funnel 0 stages 1 (right, a metric step) and
    2 (left, reaches vertex 7), then the move to t."""
    c = _load("det-ratio-9-t-funnel-small")
    assert checker.check(c).valid
    return c


def _walk(cert, k=0):
    return cert["claims"][k]["walk"]


@pytest.mark.parametrize("key, value, step", [
    ("moves", None, "claims[0].walk: missing field 'moves'"),
    ("moves", {"a": 1}, "claims[0].walk.moves: expected list"),
    ("path", None, "claims[0].walk: missing field 'path'"),
    # an object with as many keys as path nodes: read as a list it would fail elsewhere
    ("path", {"a": 1, "b": 2, "c": 3, "d": 4}, "claims[0].walk.path: expected list"),
])
def test_walk_without_its_moves_or_path(tfunnel, key, value, step):
    c = copy.deepcopy(tfunnel)
    if value is None:
        del _walk(c)[key]
    else:
        _walk(c)[key] = value
    _fails(c, step)


# -- tautness of the stated shortest path (check_shortest) -----------------------------------------

def _tfunnel_poly():
    inst = json.loads((Path(__file__).parents[1] / "proofs" / "instances"
                       / "det-ratio-9-t-funnel-small.json").read_text())
    return checker.Poly([point_field([str(x), str(y)], "v") for x, y in inst["vertices"]])


@pytest.mark.parametrize("path", [[4, 2, 3], [0, 7, 8]])
def test_not_taut_by_a_small_margin_on_the_left_turn(path):
    # a left turn (cross > 0) at a reflex vertex whose edge leaves the wedge by a cross product
    # of only 1/100 (1/2000): the sign decides, not the size
    P = _tfunnel_poly()
    with pytest.raises(checker.Fail) as e:
        check_shortest(P, path[0], path[-1], {"vertices": path}, "sp")
    assert str(e.value) == (f"sp.vertices[1]: the path is not taut at vertex {path[1]}: it can "
                            "be shortened")


# -- params.arrival (check_arrival_param) ----------------------------------------------------------

def test_a_missing_arrival_is_named_exactly(tfunnel):
    c = copy.deepcopy(tfunnel)
    del c["claims"][0]["params"]["arrival"]
    _fails(c, "claims[0].params.arrival: expected one of rules, restart, got None")


def test_street_check_needs_no_arrival(tfunnel):
    # street-check does not walk: its parameters need no arrival rule (an undecided entry)
    c = copy.deepcopy(tfunnel)
    c["claims"] = [{"claim": "street-check",
                    "params": {"strategy": "deterministic", "reading": "oracle"},
                    "verdict": {"claim": "street-check", "status": "undecided"}}]
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("street-check", "undecided")]
    assert check_arrival_param("det-ratio-9", None, "p") is None


# -- the ratio's comparison with the randomized bound 1 + 3/ln 2 ----------------------------------

@pytest.fixture(scope="module")
def bound_4096():
    """The checker's own enclosure ``[c_lo, c_hi]`` of ``1 + 3/ln 2`` at its last precision
    (4096 bits = MAX_PRECISION)."""
    assert checker.MAX_PRECISION == 4096
    l0, l1 = checker.ln2_enclosure(4096)
    return 1 + 3 / l1, 1 + 3 / l0


def test_a_ratio_just_below_the_bound_is_below(bound_4096):
    # 2^-100 below the bound: undecided at 64 bits, decided at 128; a wrong upper end of the
    # constant (1 - 3/ln 2, 1 + 3 ln 2) or a precision that stops growing says otherwise
    c_lo, _ = bound_4096
    assert checker.compare_randomized_bound(c_lo - Fraction(1, 1 << 100), "x") == -1
    assert checker.compare_randomized_bound(Fraction(4), "x") == -1
    assert checker.compare_randomized_bound(Fraction(6), "x") == 1


def test_a_ratio_decided_only_at_the_last_precision(bound_4096):
    # 2^-2500 from the bound: only the 4096-bit step decides it (2048 bits cannot), so the
    # precision ladder must be 64, 128, ..., 4096 inclusive
    c_lo, c_hi = bound_4096
    assert checker.compare_randomized_bound(c_hi + Fraction(1, 1 << 2500), "x") == 1
    with pytest.raises(checker.CheckUndecided) as e:
        checker.compare_randomized_bound(c_lo, "the ratio")
    assert str(e.value) == "could not compare the ratio with 1 + 3/ln 2"
    # an end of the constant's enclosure is not past it: the comparisons are strict (a ratio
    # equal to c_hi is undecided too, not "above")
    with pytest.raises(checker.CheckUndecided):
        checker.compare_randomized_bound(c_hi, "the ratio")


# -- the walk parameters (check_params) ------------------------------------------------------------

@pytest.mark.parametrize("change, step", [
    # a message dropped (mutants 3, 38, 114, 129) or the tested type loosened (65: unit True or
    # a list would reach parse_rational, which words it otherwise)
    (["x"], "claims[0].params: expected an object"),
    ({"first": "up"}, "claims[0].params.first: expected one of left, right, got 'up'"),
    ({"seed": [3]}, "claims[0].params.seed: expected an integer, a string or null"),
    ({"max_moves": 0}, "claims[0].params.max_moves: expected a positive integer"),
    ({"unit": True}, "claims[0].params.unit: expected an exact rational"),
    ({"unit": [1]}, "claims[0].params.unit: expected an exact rational"),
    # parse_rational names the parameter (94: where=None)
    ({"eps": "abc"}, "claims[0].params.eps: not an exact rational: 'abc'"),
    # the claim's fixed parameter, named in both places (28, 29, 30)
    ({"strategy": "randomized"}, "claims[0].params.strategy: det-ratio-9 is about the "
                                 "deterministic strategy, the certificate says 'randomized'"),
])
def test_bad_params_are_named_exactly(tfunnel, change, step):
    c = copy.deepcopy(tfunnel)
    if isinstance(change, dict):
        c["claims"][0]["params"].update(change)
    else:
        c["claims"][0]["params"] = change
    _fails(c, step)


def test_identify_claims_fix_the_reading():
    # identify-<r> is about the reading r (mutants 15: no fixed reading, 16: the prefix not
    # removed): the committed identify-scan certificate is valid, and says 'oracle' is refused
    c = _load("identify-scan-staircase")
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.params[0]["reading"].startswith("consistency only: identify-scan is about the scan "
                                             "reading (checked); ")
    c["claims"][0]["params"]["reading"] = "oracle"
    _fails(c, "claims[0].params.reading: identify-scan is about the scan reading, the "
              "certificate says 'oracle'")


def test_max_moves_defaults_to_200_and_may_be_1(tfunnel):
    # the pipeline's default of 200 moves (122: 201), and 1 is a positive integer (126, 127)
    c = copy.deepcopy(tfunnel)
    del c["claims"][0]["params"]["max_moves"]
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.params[0]["max_moves"] == "re-derived: the walk has 3 <= 200 moves"
    base = {"strategy": "deterministic", "reading": "oracle", "arrival": "rules"}
    assert checker.check_params("terminates", dict(base, max_moves=1), "p").max_moves == 1
    c["claims"][0]["params"]["max_moves"] = 1
    _fails(c, "claims[0].walk.moves: 3 moves, but params.max_moves is 1")


@pytest.mark.parametrize("arrival", ["rules", "restart", None])
def test_check_params_returns_the_arrival_rule(arrival):
    # check() overwrites Params.arrival with check_arrival_param's answer, so through check()
    # mutants 132, 133 and 146 (arrival read as None) are masked; the function's own result
    # must still carry the rule it validated
    p = {"strategy": "deterministic", "reading": "oracle", "arrival": arrival}
    assert checker.check_params("terminates", p, "p").arrival == arrival


# -- what a verdict rests on (param_report) --------------------------------------------------------

_SENSOR = ("the checker has no gap sensor: the robot's g_l, g_r under this reading are taken from "
           "the certificate")
_AT_S = " (at s they are checked against the stated extremes)"
_NO_STAGE = "not used: the walk has no funnel stage"
_HOW = "re-derived: every metric step is a_i u m_k, derived by the checker"
_STAGED = {"moves": [{"stage": {"funnel": 0}}, {"stage": None}]}


def _report(claim, expect=False, data=_STAGED, **kw):
    return checker.param_report(claim, _params(**kw), data, expect)


def test_param_report_of_a_deterministic_staged_walk_in_full():
    assert _report("det-ratio-9") == {
        "verdict": "re-derived: from the rebuilt walk and the stated stop facts",
        "strategy": "re-derived: det-ratio-9 is about the deterministic strategy",
        "eps": "not used: the deterministic strategy does not draw",
        "seed": "not used: the deterministic strategy does not draw",
        "first": "re-derived: odd stages head for the right",
        "unit": _HOW,
        "max_moves": "re-derived: the walk has 2 <= 200 moves",
        "reading": "consistency only: " + _SENSOR + _AT_S,
        "arrival": ("re-derived: at every stop where a funnel stage reaches its gap's vertex, "
                    "whether the next move resumes the stage follows from the checker's own "
                    "labels of the gaps there (rules 1-3; a stop whose labels it cannot decide "
                    "is left unchecked)"),
        "s": "re-derived: the path and the shortest path start at s",
        "t": "re-derived: a reached walk ends at t; the shortest path ends at t",
        "decisions": ("consistency only: when funnels start and end, which gaps the robot holds, "
                      "and that the listed events are all the events along the path, are taken "
                      "from the certificate (its stage records are checked against the "
                      "strategy's rules)"),
    }


_UNSTAGED = {"moves": [{}, {"stage": None}]}  # a move without a stage key is no stage either


@pytest.mark.parametrize("claim, kw, data, want", [
    # a claim that fixes nothing (mutant 55), a walk without stages (15, 17, 30), no moves at
    # all (19, 21, 53), a reading other than the oracle (63, 65, 67), the restart rule (71)
    ("terminates", dict(reading="scan", arrival="restart"), {},
     {"strategy": "re-derived: step factor m_k = 1 in every funnel", "first": _NO_STAGE,
      "unit": _NO_STAGE, "max_moves": "re-derived: the walk has 0 <= 200 moves",
      "reading": "consistency only: " + _SENSOR,
      "arrival": ("re-derived: no move after a reached gap vertex resumes its stage (the restart "
                  "variant)")}),
    ("terminates", {}, _UNSTAGED, {"first": _NO_STAGE, "unit": _NO_STAGE}),
    # eps given (32, 35, 37, 38, 52); no arrival rule (74)
    ("terminates", dict(strategy="randomized", eps=Fraction(1, 2), first="left", arrival=None),
     _STAGED,
     {"strategy": "re-derived: step factor m_k = 2^eps in every funnel",
      "eps": "re-derived: m_k = 2^1/2", "first": "re-derived: odd stages head for the left",
      "seed": "not used: eps is given", "unit": _HOW,
      "arrival": "not used: the claim does not walk"}),
    ("terminates", dict(strategy="randomized", eps=Fraction(1, 2)), _UNSTAGED,
     {"eps": _NO_STAGE, "first": _NO_STAGE, "unit": _NO_STAGE}),
    # seeded (40, 43-47)
    ("terminates", dict(strategy="randomized"), _STAGED,
     {"strategy": "re-derived: every funnel draws (m_k, X_k) from the seed",
      "seed": "re-derived: the checker replays the draws of random.Random(0)",
      "eps": "not used: the seed draws the step factors",
      "first": "not used: the seed's coin X_k names the side"}),
    ("terminates", dict(strategy="randomized", seed=3), _STAGED,
     {"seed": "re-derived: the checker replays the draws of random.Random(3)"}),
    ("terminates", dict(strategy="randomized", seed="3"), _STAGED,
     {"seed": "re-derived: the checker replays the draws of random.Random('3')"}),
    ("terminates", dict(strategy="randomized", seed=3), _UNSTAGED, {"seed": _NO_STAGE}),
    # the claims that fix the reading (2, 3, 5, 61, 62)
    ("identify-scan", dict(reading="scan"), _STAGED,
     {"reading": "consistency only: identify-scan is about the scan reading (checked); "
                 + _SENSOR}),
    ("update-rules", {}, _STAGED,
     {"reading": "consistency only: update-rules is about the oracle reading (checked); "
                 + _SENSOR + _AT_S}),
    ("rand-ratio-5.33-draw", dict(strategy="randomized", seed=3), _STAGED,
     {"strategy": "re-derived: rand-ratio-5.33-draw is about the randomized strategy"}),
])
def test_param_report_per_parameter(claim, kw, data, want):
    got = _report(claim, data=data, **kw)
    assert {k: got[k] for k in want} == want


def test_param_report_of_the_certified_expectation():
    # expect: E[R] over every draw (7, 9, 10, 11), the oracle's check at s is a walk's (66, 68)
    got = _report("rand-ratio-5.33", expect=True, data={}, strategy="randomized")
    assert {k: got[k] for k in ("verdict", "strategy", "unit", "eps", "first", "seed",
                                "max_moves", "reading")} == {
        "verdict": "re-derived: E[R] enclosed over the checked boxes of every draw",
        "strategy": "re-derived: rand-ratio-5.33 is about the randomized strategy",
        "unit": ("re-derived: every metric step of every box's walk is a_i u m_k, derived by "
                 "the checker"),
        "eps": "not used: E[R] is over all draws (coins and step factors: the boxes)",
        "first": "not used: E[R] is over all draws (coins and step factors: the boxes)",
        "seed": "not used: E[R] is over all draws (coins and step factors: the boxes)",
        "max_moves": "not used: every box's walk is checked to reach t, in any number of moves",
        "reading": "consistency only: " + _SENSOR,
    }


# -- the arrival rule at a reached vertex (arrival_checks) -----------------------------------------

@pytest.mark.parametrize("name, stated, step", [
    # the first reached stop is move 2 of 16 (47): every move up to the last but one is looked
    # at (mutants 2, 3), a move that is no reached stop is skipped, not the end (10, 19, 28),
    # and the failing move is the next one (21, 22)
    ("det-ratio-9-additive-staircase-rules", "restart",
     "claims[0].walk.moves[3]: arrival=restart starts a new funnel at the reached vertex 2, but "
     "this move resumes the stage"),
    ("det-ratio-9-additive-staircase-restart", "rules",
     "claims[0].walk.moves[3]: arrival=rules: at the reached vertex 2 every gap split off it has "
     "its label R (rule 1), so the stage goes on, but this move starts a new one"),
])
def test_the_other_arrival_rule_fails_at_the_first_reached_vertex(name, stated, step):
    c = _load(name)
    assert checker.check(c).valid
    c["claims"][0]["params"]["arrival"] = stated
    _fails(c, step)


@pytest.mark.parametrize("n, step", [
    # 512 funnels (0..511) pass the funnel limit and fail later; the 513th is refused there,
    # named exactly (_walk_stages 50: `k > MAX_STAGE`, 51-55: the step or message changed)
    (512, "claims[0].walk.moves[0].reason: a move that stops at a metric step is a 'length' "
          "stop, and a 'length' stop is no crossing; stated None at a 'step' stop"),
    (513, "claims[0].walk.moves[512].stage.funnel: funnels are 0..511, got 512"),
])
def test_at_most_512_funnels(tfunnel, n, step):
    assert checker.walk.MAX_STAGE == 512
    c = copy.deepcopy(tfunnel)
    c["claims"][0]["params"]["max_moves"] = 1000
    _walk(c)["moves"] = [{"stage": {"funnel": k, "index": 1, "side": "right", "resume": False}}
                         for k in range(n)]
    _fails(c, step)


def _set(key, value, k=None):
    def change(e):
        obj = e["walk"] if k is None else e["walk"]["moves"][k]
        if value is None:
            del obj[key]
        else:
            obj[key] = value
    return change


@pytest.mark.parametrize("change, step", [
    # a path shorter than the moves (_walk_stages 83, 86, 88, 91: path[mi + 1] read past its end)
    (lambda e: e["walk"].update(path=e["walk"]["path"][:3]),
     "claims[0].walk.moves: 3 moves for 2 path segments"),
    # the last move's stop is a metric step (87: the last node not looked at)
    (lambda e: e["walk"]["path"][3].update(at="step"),
     "claims[0].walk.moves[2].reason: a move that stops at a metric step is a 'length' stop, and "
     "a 'length' stop is no crossing; stated 'reached' at a 'step' stop"),
    # the stage move's stated gaps and target, named exactly (112, 118, 131)
    (_set("g_before", None, 0), "claims[0].walk.moves[0]: missing field 'g_before'"),
    (_set("g_before", [1], 0), "claims[0].walk.moves[0].g_before: expected [g_l, g_r]"),
    (_set("toward", None, 0), "claims[0].walk.moves[0]: missing field 'toward'"),
    # the ratio's stated enclosure and figure (walk_verdict 245, 246, 253, 260)
    (_set("ratio", None), "claims[0].walk: missing field 'ratio'"),
    (_set("ratio", ["1", "2"]), "claims[0].walk.ratio: the recomputed ratio is not in the stated "
                                "enclosure"),
    (lambda e: e["verdict"]["figures"].update(ratio="99.0"),
     "claims[0].verdict.figures.ratio: the stated ratio 99.0 disagrees with the recomputed "
     "value"),
])
def test_tampered_walk_facts_are_named_exactly(tfunnel, change, step):
    c = copy.deepcopy(tfunnel)
    change(c["claims"][0])
    _fails(c, step)


def eps0_draw(cert):
    """A copy of a det-ratio-9 certificate's first claim restated as the randomized draw with
    eps = 0 (m_k = 2^0 = 1: the same walk), its verdict's bound figure dropped."""
    c = copy.deepcopy(cert)
    e = c["claims"][0]
    e["claim"] = e["verdict"]["claim"] = "rand-ratio-5.33-draw"
    e["params"].update(strategy="randomized", eps="0")
    del e["verdict"]["figures"]["bound"]
    return c, e


def test_a_draw_above_the_randomized_bound_is_refuted(tfunnel):
    # the t-funnel walk drawn with eps = 0 (m_k = 2^0 = 1) is the deterministic one, ratio 20.79
    # > 1 + 3/ln 2: rand-ratio-5.33-draw is refuted (walk_verdict 278: `or True`, always holds)
    c, e = eps0_draw(tfunnel)
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33-draw", "refuted")]
    e["verdict"]["status"] = "holds"
    _fails(c, "claims[0].verdict.status: stated holds, re-derived refuted")


# -- the strategy at a reached vertex (arrival_checks) ---------------------------------------------
#
# No committed certificate has a funnel stage that reaches its vertex with a rule 2 or 3 ending
# (target-behind-arrival-two-l-children reaches vertex 2 with a rule-2 split, but on the move
# from s, which has no stage, so the check skips it; a stage given to that move is refused
# earlier, by the stage records).  These tests call arrival_checks on that stop's own geometry:
# the polygon of target-behind-arrival-two-l-children, the move from s = vertex 1 to vertex 2,
# whose own label is R, and the gaps split off 2 there, 4 (R) and 8, 10 (L).

@pytest.fixture(scope="module")
def two_l():
    """The polygon of target-behind-arrival-two-l-children and its move 0's stop events."""
    from exactstreet.checker.geometry import Poly
    from exactstreet.checker.walk import _label_seen

    c = _load("target-behind-arrival-two-l-children")
    P = Poly([(Fraction(x), Fraction(y)) for x, y in c["instance"]["vertices"]])
    m = c["claims"][0]["walk"]["moves"][0]
    assert (m["toward"], m["reason"], m["stage"]) == (2, "reached", None)
    # the labels the cases below rest on, the checker's own
    assert _label_seen(P, P.pts[1], 2) == "R"
    assert [_label_seen(P, P.pts[2], b) for b in (4, 8, 10)] == ["R", "L", "L"]
    return P, m["events"]


def _ev(kind, *vertices, at="stop"):
    return {"kind": kind, "at": at, "vertices": list(vertices), "line": None}


def _stop(events, toward=2):
    m = {"command": "toward", "toward": toward, "reason": "reached"}
    if events is not None:
        m["events"] = events
    return m


_NEXT = {"command": "toward", "toward": 4, "reason": "length", "events": []}
_RULE1 = [_ev("split", 2, 4), _ev("reached", 2)]   # 4 has 2's label R: the stage goes on
_RULE3 = [_ev("reached", 2)]                        # no split: the funnel ends
_ENDS = ("arrival=rules: at the reached vertex 2 the funnel ends (rule {}), but this move "
         "resumes the stage")
_GOES_ON = ("arrival=rules: at the reached vertex 2 every gap split off it has its label R "
            "(rule 1), so the stage goes on, but this move starts a new one")


def _arrive(P, moves, resumed, pts=None, arrival="rules"):
    from exactstreet.checker.walk import arrival_checks

    if pts is None:
        pts = [P.pts[1], P.pts[2]] + [P.pts[2]] * (len(moves) - 1)
    arrival_checks(P, pts, moves, arrival, resumed, "w")


def _arrive_fails(P, moves, resumed, message, **kw):
    with pytest.raises(checker.Fail) as e:
        _arrive(P, moves, resumed, **kw)
    assert str(e.value) == message


def test_rule2_split_ends_the_funnel(two_l):
    # the certificate's own split (4 R, 8 and 10 L): a resumed next stage is refused, at the next
    # move, with rule 2 (3: the last but one move not looked at; 84: `bool(kids) or`, read as
    # rule 1; 98-102: the step, the message, the rule number); not resuming is accepted
    P, events = two_l
    _arrive_fails(P, [_stop(events), _NEXT], [False, True], "w.moves[1]: " + _ENDS.format(2))
    _arrive(P, [_stop(events), _NEXT], [False, False])


@pytest.mark.parametrize("events", [_RULE3, [], None], ids=["reached-only", "none", "no-events"])
def test_rule3_no_split_ends_the_funnel(two_l, events):
    # no split off 2: rule 3 (103: the rule number; 31, 33: a move without `events` read as None)
    P, _ = two_l
    _arrive_fails(P, [_stop(events), _NEXT], [False, True], "w.moves[1]: " + _ENDS.format(3))


def test_rule1_split_goes_on(two_l):
    P, _ = two_l
    _arrive(P, [_stop(_RULE1), _NEXT], [False, True])
    _arrive_fails(P, [_stop(_RULE1), _NEXT], [False, False], "w.moves[1]: " + _GOES_ON)


def test_arrival_of_a_move_without_a_stage_is_not_checked(two_l):
    # the certificate's own case: move 0 has no stage (5: `and` for `or`, checked anyway)
    P, events = two_l
    _arrive(P, [_stop(events), _NEXT], [None, True])


def test_arrival_with_no_next_stage_or_no_vertex_is_not_checked(two_l):
    # 16 (`and` for `or`): a next move without a stage (rule 1 would otherwise demand a resume),
    # and a `toward` that is not a vertex index (restart would otherwise refuse the resume)
    P, _ = two_l
    _arrive(P, [_stop(_RULE1), _NEXT], [False, None])
    _arrive(P, [_stop(_RULE1, toward="2"), _NEXT], [False, True], arrival="restart")


def test_skipped_arrivals_do_not_end_the_check(two_l):
    # a stop that is skipped, then a checked rule-2 stop whose next move resumes: refused at
    # moves[2] (19: `break` after a non-vertex `toward`; 82: `break` after an undecided label)
    P, events = two_l
    moves = [_stop(_RULE1, toward=None), _stop(events), _NEXT]
    _arrive_fails(P, moves, [False, False, True], "w.moves[2]: " + _ENDS.format(2),
                  pts=[P.pts[0], P.pts[1], P.pts[2], P.pts[2]])
    # move 0 starts at its vertex 2 itself: 2's label seen from there is undecided
    moves = [_stop(events), _stop(events), _NEXT]
    _arrive_fails(P, moves, [False, False, True], "w.moves[2]: " + _ENDS.format(2),
                  pts=[P.pts[2], P.pts[1], P.pts[2], P.pts[2]])


def test_restart_checks_every_arrival(two_l):
    # 28 (`break` after the first arrival under restart)
    P, events = two_l
    moves = [_stop(events), _stop(events), _NEXT]
    _arrive_fails(P, moves, [False, False, True], "w.moves[2]: arrival=restart starts a new "
                  "funnel at the reached vertex 2, but this move resumes the stage",
                  pts=[P.pts[0], P.pts[1], P.pts[2], P.pts[2]], arrival="restart")


@pytest.mark.parametrize("extra", [_ev("appearance", 2, at="start"), "a text"],
                         ids=["start-event", "not-an-object"])
def test_events_not_at_the_stop_are_not_the_stops(two_l, extra):
    # 34 (`or` for `and`: an event at the move's start, or not an object, counted at the stop)
    P, _ = two_l
    _arrive_fails(P, [_stop([extra, *_RULE1]), _NEXT], [False, False], "w.moves[1]: " + _GOES_ON)


@pytest.mark.parametrize("odd", [_ev("split", 2, 4, 8), _ev("merge", 2, 4)],
                         ids=["three-vertices", "not-a-split"])
def test_only_splits_of_two_vertices_are_children(two_l, odd):
    # 40 (a split of three vertices), 41 (an event of another kind naming [2, 4]) read as the
    # rule-1 split [2, 4]: the stop is a rule-3 one (no split of v into one gap)
    P, _ = two_l
    _arrive_fails(P, [_stop([odd, *_RULE3]), _NEXT], [False, True],
                  "w.moves[1]: " + _ENDS.format(3))


@pytest.mark.parametrize("other", [
    _ev("target-seen", 7),                                   # 48, 49: others read as empty
    _ev("split", 4, 8),                                      # 53, 54: a split of another vertex
    {"kind": "split", "at": "stop", "line": None},           # 56, 58: a split without vertices
], ids=["target-seen", "split-elsewhere", "split-without-vertices"])
def test_rule1_with_other_stop_events_may_start_anew(two_l, other):
    # something else happens at the stop: rule 1 alone does not decide, a new stage is accepted
    P, _ = two_l
    _arrive(P, [_stop([*_RULE1, other]), _NEXT], [False, False])


def test_undecided_labels_leave_the_stop_unchecked(two_l):
    # a label seen from the vertex itself is undecided (both sides' orientations are 0); the
    # stops below would be refused (rule 2, resumed) with the labels decided.  78: 2's own label
    # undecided (the move starts at 2); 77: the child 8's label undecided (seen from 8 itself)
    from exactstreet.checker.walk import _label_seen

    P, events = two_l
    assert _label_seen(P, P.pts[2], 2) is None and _label_seen(P, P.pts[8], 8) is None
    _arrive(P, [_stop(events), _NEXT], [False, True], pts=[P.pts[2], P.pts[2], P.pts[2]])
    _arrive(P, [_stop([_ev("split", 2, 8)]), _NEXT], [False, True],
            pts=[P.pts[1], P.pts[8], P.pts[8]])


def test_a_stage_move_after_a_move_without_a_stage_is_checked():
    # target-behind-arrival-two-l-children: move 0 (from s) has no stage, move 1 is funnel 0's
    # first stage; its heading is still checked against g_before (_walk_stages 107: `break`
    # for `continue` after the stage-less move)
    c = _load("target-behind-arrival-two-l-children")
    m = c["claims"][0]["walk"]["moves"]
    assert m[0]["stage"] is None and m[1]["stage"]["side"] == "right" and m[1]["toward"] == 4
    m[1]["g_before"] = [8, 10]
    _fails(c, "claims[0].walk.moves[1].toward: a stage toward the right heads for the robot's "
              "g_r = 10 (g_before), not 4")
