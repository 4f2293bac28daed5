"""Tests that kill the mutants of the checker's certified expectation
(``exactstreet/checker/expectation.py``; docs/mutation/expectation.md).

Fast and exact: the logarithm and box-probability enclosures against 60-digit decimal
logarithms and their exact grids, the tiling against a brute-force overlap test, every failing
step of an expectation entry named exactly on the small l-turn certificate (one exact piece,
no funnel), and the t-funnel certificate (``proofs/certificates``) once in full and otherwise
reduced to a few of its taylor pieces (the others left ``undecided``: no walk, no upper end)
so that a check costs a fifth of a second.
"""

import copy
import itertools
import json
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path

import pytest

from exactstreet import checker
from exactstreet.checker import expectation as cx
from exactstreet.checker import numbers as cn
from exactstreet.checker.fields import DECIMAL_TOLERANCE
from exactstreet.checker.geometry import Poly
from exactstreet.checker.numbers import Fail, var

CERTS = Path(__file__).parents[1] / "proofs" / "certificates"
F = Fraction

#: rand-ratio-5.33 on the bundled l-turn (no funnel: one exact piece, E[R] = 1, holds), as the
#: pipeline certifies it (``exactstreet certify l-turn``).
LTURN = json.loads("""
{"format": "exactstreet-certificate", "version": 1, "instance": {"vertices": [["0", "0"],
 ["6", "0"], ["6", "6"], ["4", "6"], ["4", "2"], ["0", "2"]], "s": 0, "t": 2},
 "claims": [{"claim": "rand-ratio-5.33", "params": {"strategy": "randomized",
 "reading": "oracle", "unit": 1, "eps": null, "first": "right", "seed": null,
 "max_moves": 200, "arrival": "rules"}, "verdict": {"claim": "rand-ratio-5.33",
 "status": "holds", "detail": "E[ratio] in [1, 1] < 1 + 3/ln 2 (= 5.32808...)",
 "figures": {"enclosure_lo": "1", "enclosure_hi": "1", "pieces": "1",
 "bound": "1 + 3/ln 2 (= 5.32808...)", "funnels": "0", "exact": "1"}},
 "expectation": {"reading": "oracle", "unit": "1", "enclosure": ["1", "1"],
 "shortest": {"vertices": [0, 4, 2], "length": [
 "44289889278573927573756993583/4951760157141521099596496896",
 "44289889278573927574293864497/4951760157141521099596496896"]},
 "pieces": [{"coins": [], "m": [], "kind": "exact", "lo": "1", "hi": "1",
 "probability": ["1", "1"], "ratio": ["1", "1"], "walk": {"reached": true,
 "path": [{"at": "vertex", "vertex": 0}, {"at": "vertex", "vertex": 4},
 {"at": "vertex", "vertex": 2}], "moves": [{"command": "toward", "toward": 4,
 "reason": "reached", "events": [{"kind": "reached", "at": "stop", "vertices": [4],
 "line": null}, {"kind": "target-seen", "at": "stop", "vertices": [2], "line": null}],
 "stage": null}, {"command": "to-target", "toward": 2, "reason": "reached",
 "events": [{"kind": "appearance", "at": "start", "vertices": [4], "line": null}],
 "stage": null}]}}]}}]}
""")
W0 = "claims[0].expectation"


def _ex(c):
    return c["claims"][0]["expectation"]


def _fig(c):
    return c["claims"][0]["verdict"]["figures"]


def lturn():
    return copy.deepcopy(LTURN)


def _fails(c):
    r = checker.check(c)
    assert not r.valid
    return r.failing_step


@pytest.fixture(scope="module")
def tfunnel_full():
    return checker.loads((CERTS / "rand-ratio-5.33-t-funnel-small.cert.json").read_text())


def reduced(full, keep):
    """The t-funnel certificate with only the pieces ``keep`` walked (the others undecided:
    no walk, no upper end, counted ``R >= 1``), its enclosure and figures made consistent."""
    c = copy.deepcopy(full)
    e = _ex(c)
    for k, p in enumerate(e["pieces"]):
        if k not in keep:
            p["kind"], p["hi"] = "undecided", None
            del p["walk"]
            p.pop("ratio", None)
    e["enclosure"] = [str(sum(F(p["lo"]) for p in e["pieces"])), None]
    _fig(c)["enclosure_lo"] = e["enclosure"][0]
    _fig(c)["enclosure_hi"] = "inf"
    return c


@pytest.fixture(scope="module")
def tf3(tfunnel_full):
    """Pieces 0 (coin 0, R = 1), 13, 14, 15 (coin 1) walked: refuted on lower ends alone."""
    return reduced(tfunnel_full, {0, 13, 14, 15})


# -- ln_enclosure, box_probability ----------------------------------------------------------------


def _dec_ln(q):
    with localcontext() as ctx:
        ctx.prec = 60
        return Fraction(Decimal(q.numerator).ln() - Decimal(q.denominator).ln())


@pytest.mark.parametrize("x", [F(1), F(9, 8), F(17, 16), F(3, 2), F(13, 7), F(2), F(5)])
@pytest.mark.parametrize("bits", [1, 4, 20, 80])
def test_ln_enclosure_is_sound_tight_and_on_its_grid(x, bits):
    lo, hi = cx.ln_enclosure(x, bits)
    ln = _dec_ln(x)
    slack = F(1, 10**55)
    assert lo <= ln + slack and ln - slack <= hi
    assert 0 <= hi - lo <= F(1, 1 << bits)
    g = 1 << (bits + 8)
    assert (lo * g).denominator == 1 and (hi * g).denominator == 1
    if x == 1:
        assert (lo, hi) == (0, 0)


def test_ln_enclosure_exact_values():
    # the series to the first tail <= 2^-(bits+2), rounded outward on the grid 2^-(bits+8)
    # (soundness against 60-digit logarithms above; these pin the construction itself)
    assert cx.ln_enclosure(F(2), 4) == (F(2831, 4096), F(1420, 2048))
    assert cx.ln_enclosure(F(3, 2), 10) == (F(106255, 1 << 18), F(106291, 1 << 18))
    assert cx.ln_enclosure(F(5), 3) == (F(3243, 2048), F(3305, 2048))
    assert cx.ln_enclosure(F(17, 16), 6) == (F(496, 8192), F(497, 8192))


def test_ln_enclosure_refuses_below_one():
    with pytest.raises(ValueError, match="^ln_enclosure needs x >= 1$"):
        cx.ln_enclosure(F(99, 100), 10)
    assert cx.ln_enclosure(F(1), 10) == (0, 0)


def _dec_prob(coins, box):
    q = F(1, 2 ** len(coins))
    for a, b in box:
        q *= _dec_ln(b / a) / _dec_ln(F(2))
    return q


@pytest.mark.parametrize("coins,box", [
    ((), []),
    ((1,), [(F(1), F(2))]),
    ((0,), [(F(1), F(9, 8))]),
    ((1, 0), [(F(3, 2), F(13, 8)), (F(1), F(2))]),
    ((0, 1, 1), [(F(1), F(5, 4)), (F(7, 4), F(2)), (F(9, 8), F(17, 16) * 2)]),
])
def test_box_probability_encloses_the_law(coins, box):
    lo, hi = cx.box_probability(coins, box)
    p = _dec_prob(coins, box)
    slack = F(1, 10**50)
    assert lo <= p + slack and p - slack <= hi
    assert 0 <= hi - lo < F(1, 1 << 76)
    if not box:
        assert lo == hi == F(1, 2 ** len(coins))
    lo20, hi20 = cx.box_probability(coins, box, 20)
    assert lo20 <= p + slack and p - slack <= hi20
    if box:
        assert F(1, 1 << 40) < hi20 - lo20 < F(1, 1 << 16)


def test_box_probability_exact_value():
    # 2^-1 * [ln lo / ln2 hi, ln hi / ln2 lo] at 8 bits
    l0, l1 = cn.ln2_enclosure(8)
    r0, r1 = cx.ln_enclosure(F(2), 8)
    assert cx.box_probability((1,), [(F(1), F(2))], 8) == (r0 / l1 / 2, r1 / l0 / 2)
    assert cx.box_probability((1,), [(F(1), F(2))]) == cx.box_probability(
        (1,), [(F(1), F(2))], 80)
    lo, hi = cx.box_probability((0, 1), [(F(1), F(2)), (F(1), F(2))], 8)
    assert (lo, hi) == ((r0 / l1) ** 2 / 4, (r1 / l0) ** 2 / 4)


# -- _parse_box -------------------------------------------------------------------------------


def _pb(raw):
    return cx._parse_box(raw, "P")


def test_parse_box_reads_coins_and_factors_exactly():
    assert _pb({"coins": [], "m": []}) == ((), [])
    assert _pb({"coins": [1, 0], "m": [["1", "2"], ["3/2", "7/4"]]}) == (
        (1, 0), [(F(1), F(2)), (F(3, 2), F(7, 4))])
    got = _pb({"coins": [0], "m": [["1", "1.5"]]})
    assert got == ((0,), [(F(1), F(3, 2))]) and isinstance(got[0], tuple)


@pytest.mark.parametrize("raw,msg", [
    ({"m": []}, "P: missing field 'coins'"),
    ({"coins": {}, "m": []}, "P.coins: expected list"),
    ({"coins": []}, "P: missing field 'm'"),
    ({"coins": [], "m": {}}, "P.m: expected list"),
    ({"coins": [1], "m": []}, "P: 1 coins for 0 step-factor intervals"),
    ({"coins": [], "m": [["1", "2"]]}, "P: 0 coins for 1 step-factor intervals"),
    ({"coins": [2], "m": [["1", "2"]]}, "P.coins[0]: a coin is 0 or 1"),
    ({"coins": [0, -1], "m": [["1", "2"], ["1", "2"]]}, "P.coins[1]: a coin is 0 or 1"),
    ({"coins": [0, True], "m": [["1", "2"], ["1", "2"]]}, "P.coins[1]: a coin is 0 or 1"),
    ({"coins": [False], "m": [["1", "2"]]}, "P.coins[0]: a coin is 0 or 1"),
    ({"coins": ["1"], "m": [["1", "2"]]}, "P.coins[0]: a coin is 0 or 1"),
    ({"coins": [2], "m": ["x"]}, "P.coins[0]: a coin is 0 or 1"),
    ({"coins": [1], "m": ["x"]}, "P.m[0]: expected [lo, hi]"),
    ({"coins": [1, 1], "m": [["1", "2"], ["1"]]}, "P.m[1]: expected [lo, hi]"),
    ({"coins": [1], "m": [["1", "3/2", "2"]]}, "P.m[0]: expected [lo, hi]"),
    ({"coins": [1], "m": [("1", "2")]}, "P.m[0]: expected [lo, hi]"),
    ({"coins": [1], "m": [[1, "2"]]}, "P.m[0][0]: expected an exact rational string"),
    ({"coins": [1], "m": [["1", 2]]}, "P.m[0][1]: expected an exact rational string"),
    ({"coins": [1], "m": [["1", "2"], ]}, None),
])
def test_parse_box_failures_named_exactly(raw, msg):
    if msg is None:
        assert _pb(raw) == ((1,), [(F(1), F(2))])
        return
    with pytest.raises(Fail) as e:
        _pb(raw)
    assert str(e.value) == msg


@pytest.mark.parametrize("m,ok", [
    (["1", "2"], True), (["1", "9/8"], True), (["15/8", "2"], True),
    (["1", "1"], False), (["2", "2"], False), (["3/2", "5/4"], False),
    (["99/100", "2"], False), (["1", "201/100"], False), (["0", "1/2"], False),
    (["5/2", "3"], False),
])
def test_parse_box_factor_range(m, ok):
    raw = {"coins": [0, 1], "m": [["1", "2"], m]}
    if ok:
        assert _pb(raw)[1][1] == (F(m[0]), F(m[1]))
    else:
        with pytest.raises(Fail) as e:
            _pb(raw)
        assert str(e.value) == ("P.m[1]: a step-factor interval is [lo, hi] with "
                                "1 <= lo < hi <= 2")


# -- _check_tiling -------------------------------------------------------------------------


def _boxes(*spec):
    """``(coins, [(lo, hi), ...])`` per box from strings."""
    return [(tuple(c), [(F(a), F(b)) for a, b in m]) for c, m in spec]


def _tiling_msg(boxes):
    try:
        cx._check_tiling(boxes, "T")
    except Fail as e:
        return str(e)
    return None


def test_tiling_accepts_tilings():
    assert _tiling_msg(_boxes(((), []))) is None
    assert _tiling_msg(_boxes(((0,), [("1", "2")]), ((1,), [("1", "2")]))) is None
    eighths = [F(8 + i, 8) for i in range(9)]
    bx = [((c,), [(str(a), str(b))]) for c in (0, 1)
          for a, b in zip(eighths, eighths[1:], strict=False)]
    assert _tiling_msg(_boxes(*reversed(bx))) is None
    # nested: depth 2 under coin 1, factor [1, 3/2]; adjacent boxes share an end
    assert _tiling_msg(_boxes(
        ((1, 0), [("1", "3/2"), ("1", "2")]), ((0,), [("1", "2")]),
        ((1, 1), [("1", "3/2"), ("1", "3/2")]), ((1, 1), [("1", "3/2"), ("3/2", "2")]),
        ((1,), [("3/2", "2")]))) is None


def test_tiling_measure_not_one_named_exactly():
    assert _tiling_msg(_boxes(((0,), [("1", "2")]))) == (
        "T: the boxes do not tile the probability space: their uniform measure sums to "
        "1/2, not 1")
    assert _tiling_msg(_boxes(((0,), [("1", "2")]), ((1,), [("1", "3/2")]),
                              ((1, 0), [("3/2", "2"), ("1", "2")]))) == (
        "T: the boxes do not tile the probability space: their uniform measure sums to "
        "7/8, not 1")
    assert _tiling_msg(_boxes(((), []), ((1,), [("1", "2")]))) == (
        "T: the boxes do not tile the probability space: their uniform measure sums to "
        "3/2, not 1")
    assert _tiling_msg([]) == (
        "T: the boxes do not tile the probability space: their uniform measure sums to "
        "0, not 1")


def test_tiling_overlap_named_exactly():
    # measure 1, but boxes 0 and 2 (coin 0) overlap on [5/4, 3/2]; box 1 is coin 1
    b = _boxes(((0,), [("1", "3/2")]), ((1,), [("1", "2")]), ((0,), [("5/4", "7/4")]))
    assert _tiling_msg(b) == ("T: the boxes do not tile the probability space: boxes 0 and 2 "
                              "overlap")
    # listed the other way round: the box with the lower factor is named first
    b = _boxes(((0,), [("5/4", "7/4")]), ((1,), [("1", "2")]), ((0,), [("1", "3/2")]))
    assert _tiling_msg(b) == ("T: the boxes do not tile the probability space: boxes 2 and 0 "
                              "overlap")
    # a deeper box inside a shallow one; the overlap found after a box that does not overlap
    b = _boxes(((1,), [("1", "2")]), ((0,), [("1", "5/4")]), ((0, 1), [("1", "5/4"), ("1", "2")]),
               ((0,), [("5/4", "3/2")]), ((0, 0), [("7/4", "2"), ("1", "2")]),
               ((0, 1), [("3/2", "2"), ("1", "2")]), ((0, 0), [("3/2", "7/4"), ("1", "2")]))
    assert _tiling_msg(b) is None or "overlap" in _tiling_msg(b) or "sums" in _tiling_msg(b)


def _brute_overlap(boxes):
    for (ci, bi), (cj, bj) in itertools.combinations(boxes, 2):
        n = min(len(ci), len(cj))
        if n and all(ci[k] == cj[k] and max(bi[k][0], bj[k][0]) < min(bi[k][1], bj[k][1])
                     for k in range(n)):
            return True
    return False


def test_tiling_against_brute_force():
    # every multiset of boxes of measure 1 drawn from small dyadic boxes of depth 1 and 2
    q = [F(1), F(5, 4), F(3, 2), F(7, 4), F(2)]
    ivs = [(a, b) for a, b in itertools.combinations(q, 2)]
    cands = [((c,), [iv]) for c in (0, 1) for iv in ivs]
    cands += [((1, d), [iv, (F(1), F(2))]) for d in (0, 1) for iv in ivs[:4]]
    seen_overlap = seen_tiling = 0
    for n in (2, 3):
        for combo in itertools.combinations(cands, n):
            boxes = [(c, list(b)) for c, b in combo]
            total = sum(F(1, 2 ** len(c)) * (b[0][1] - b[0][0]) * (
                (b[1][1] - b[1][0]) if len(b) > 1 else 1) for c, b in boxes)
            if total != 1:
                continue
            over = _brute_overlap(boxes)
            for order in (boxes, boxes[::-1], boxes[1:] + boxes[:1]):
                msg = _tiling_msg(order)
                assert (msg is not None) == over, (order, msg)
                if over:
                    assert msg.endswith("overlap")
            seen_overlap += over
            seen_tiling += not over
    assert seen_overlap > 5 and seen_tiling > 5, (seen_overlap, seen_tiling)


# -- _halves, _env, _meets, _show, _BoxMode ---------------------------------------------------


def test_halves_widest_factor_lowest_index():
    b = [(F(1), F(2)), (F(1), F(3, 2))]
    assert cx._halves(b) == ([(F(1), F(3, 2)), (F(1), F(3, 2))],
                             [(F(3, 2), F(2)), (F(1), F(3, 2))])
    b = [(F(1), F(3, 2)), (F(1), F(2)), (F(5, 4), F(3, 2))]
    assert cx._halves(b) == ([(F(1), F(3, 2)), (F(1), F(3, 2)), (F(5, 4), F(3, 2))],
                             [(F(1), F(3, 2)), (F(3, 2), F(2)), (F(5, 4), F(3, 2))])
    b = [(F(1), F(5, 4)), (F(3, 2), F(2)), (F(1), F(3, 2))]  # a tie: the first widest
    assert cx._halves(b) == ([(F(1), F(5, 4)), (F(3, 2), F(7, 4)), (F(1), F(3, 2))],
                             [(F(1), F(5, 4)), (F(7, 4), F(2)), (F(1), F(3, 2))])
    assert cx._halves([(F(9, 8), F(5, 4))]) == ([(F(9, 8), F(19, 16))], [(F(19, 16), F(5, 4))])


def test_env_and_meets_and_show():
    b = [(F(1), F(2)), (F(3, 2), F(7, 4))]
    assert cx._env(b) == {0: (F(1), F(2)), 1: (F(3, 2), F(7, 4))}
    assert cx._env([]) == {}
    m = cx._meets
    assert m(F(1), F(2), F(2), F(3)) and m(F(2), F(3), F(1), F(2))
    assert not m(F(1), F(2), F(3), F(4)) and not m(F(3), F(4), F(1), F(2))
    assert m(F(1), None, F(5), F(6)) and m(F(5), F(6), F(1), None) and m(F(1), None, F(0), None)
    assert not m(F(7), None, F(5), F(6)) and not m(F(5), F(6), F(7), None)
    assert m(F(1), F(1), F(1), F(1))
    assert cx._show(None) == "inf"
    assert cx._show(F(1, 3)) == "0.333333333333" and cx._show(F(2)) == "2"
    assert cx._show(F(123456789012345, 10)) == "1.23456789012e+13"


def test_box_mode_sets_and_restores_the_cap():
    before = cn.box_cap[0]
    with cx._BoxMode():
        assert cn.box_cap[0] == cn.BOX_PRECISION == 256
        cn.box_cap[0] = 7
    assert cn.box_cap[0] == before is None
    cn.box_cap[0] = 5
    try:
        with cx._BoxMode():
            assert cn.box_cap[0] == 256
        assert cn.box_cap[0] == 5
    finally:
        cn.box_cap[0] = None


# -- _range_over, _close_at -------------------------------------------------------------------


def test_range_over_is_the_interval_at_96_bits():
    box = [(F(1), F(2)), (F(5, 4), F(3, 2))]
    x = cn.div(cn.add(cn.sqrt(cn.mul(var(0, *box[0]), 3)), var(1, *box[1])), 7)
    got = cx._range_over(x, box, "x")
    assert got == cn.interval_over(x, cx._env(box), 96)
    assert got != cn.interval_over(x, cx._env(box), 97)
    sub = [(F(1), F(3, 2)), (F(5, 4), F(3, 2))]
    assert cx._range_over(x, sub, "x") == cn.interval_over(x, cx._env(sub), 96)
    assert cx._range_over(F(5, 3), box, "x") == (F(5, 3), F(5, 3))


def test_range_over_raises_more_precision_then_gives_up(monkeypatch):
    seen = []

    def interval_over(x, env, p):
        seen.append(p)
        if p < 384:
            raise cn.NeedMore
        return (F(p), F(p))

    monkeypatch.setattr(cx, "interval_over", interval_over)
    assert cx._range_over(F(1), [], "x") == (F(384), F(384))
    assert seen == [96, 192, 384]

    def never(x, env, p):
        seen.append(p)
        raise cn.NeedMore

    seen.clear()
    monkeypatch.setattr(cx, "interval_over", never)
    with pytest.raises(cn.CheckUndecided) as e:
        cx._range_over(F(1), [], "the ratio")
    assert str(e.value) == "no interval of the ratio over the box"
    assert seen == [96, 192, 384, 768, 1536, 3072]


def test_close_at_tolerance_exactly():
    x = cn.add(var(0, F(1), F(2)), F(1, 3))
    centre = [(F(3, 2), F(3, 2))]
    v = F(3, 2) + F(1, 3)
    cx._close_at(x, centre, str(v), "W", "coordinate")
    cx._close_at(F(11, 6), [], str(v + DECIMAL_TOLERANCE), "W", "coordinate")
    cx._close_at(F(11, 6), [], str(v - DECIMAL_TOLERANCE), "W", "coordinate")
    cx._close_at(x, centre, "1.833333333333", "W", "coordinate")
    for d in (v + DECIMAL_TOLERANCE + F(1, 10**15), v - DECIMAL_TOLERANCE - F(1, 10**15),
              v + F(1, 1000)):
        for xx, cc in ((x, centre), (F(11, 6), [])):
            with pytest.raises(Fail) as e:
                cx._close_at(xx, cc, str(d), "W", "coordinate")
            assert str(e.value) == (f"W: the stated coordinate {d} disagrees with the "
                                    "construction at the box centre")
    with pytest.raises(Fail) as e:
        cx._close_at(x, centre, "1.9", "W", "ratio")
    assert str(e.value) == ("W: the stated ratio 1.9 disagrees with the construction at the box "
                            "centre")
    with pytest.raises(Fail) as e:
        cx._close_at(x, centre, "x", "W", "ratio")
    assert str(e.value) == "W: not an exact rational: 'x'"


def test_close_at_precision_ladder(monkeypatch):
    seen = []

    def interval_over(x, env, p):
        seen.append((p, env))
        if p == 64:
            raise cn.NeedMore
        w = F(1, 1 << 43) if p < 512 else F(1, 1 << 44)
        return (F(1) - w / 2, F(1) + w / 2)

    monkeypatch.setattr(cx, "interval_over", interval_over)
    cx._close_at(F(0), [(F(1), F(1))], "1", "W", "v")
    assert [p for p, _ in seen] == [64, 128, 256, 512]
    assert seen[0][1] == {0: (F(1), F(1))}

    def wide(x, env, p):
        seen.append((p, env))
        return (F(0), F(1))

    seen.clear()
    monkeypatch.setattr(cx, "interval_over", wide)
    with pytest.raises(cn.CheckUndecided) as e:
        cx._close_at(F(0), [], "1", "W.x", "coordinate")
    assert str(e.value) == "no enclosure of the coordinate at W.x"
    assert [p for p, _ in seen] == [64, 128, 256, 512, 1024, 2048, 4096]


# -- expectation_verdict on the l-turn certificate ----------------------------------------------


def test_lturn_holds_exactly():
    r = checker.check(lturn())
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "holds")]
    assert r.expectations == {0: (F(1), F(2**96 + 1, 2**96), 1)}
    out = []
    P = Poly([cn_point(x, y) for x, y in LTURN["instance"]["vertices"]])
    e = lturn()["claims"][0]
    assert cx.expectation_verdict(P, 0, 2, e, "claims[0]", e["verdict"], out) == "holds"
    assert out == [(F(1), F(2**96 + 1, 2**96), 1)]
    assert cx.expectation_verdict(P, 0, 2, e, "claims[0]", e["verdict"]) == "holds"
    assert cx.expectation_verdict(P, 0, 2, e, "claims[0]", None) == "holds"


def cn_point(x, y):
    from exactstreet.checker.fields import point_field
    return point_field([x, y], "p")


def _lt(edit):
    c = lturn()
    edit(c["claims"][0], _ex(c), _ex(c)["pieces"][0], _fig(c))
    return c


def _set(d, **kv):
    d.update(kv)


LTURN_FAILS = [
    (lambda e, x, p, f: e.pop("expectation"),
     "claims[0].expectation: a holds verdict needs its expectation"),
    (lambda e, x, p, f: e.update(expectation=[]), "claims[0].expectation: expected dict"),
    (lambda e, x, p, f: x.pop("unit"), f"{W0}: missing field 'unit'"),
    (lambda e, x, p, f: _set(x, unit=1), f"{W0}.unit: expected an exact rational string"),
    (lambda e, x, p, f: _set(x, unit="0"), f"{W0}.unit: the step unit must be positive"),
    (lambda e, x, p, f: _set(x, unit="-1"), f"{W0}.unit: the step unit must be positive"),
    (lambda e, x, p, f: _set(x, unit="2"), f"{W0}.unit: differs from params.unit 1"),
    (lambda e, x, p, f: e["params"].update(unit="1/2"),
     f"{W0}.unit: differs from params.unit '1/2'"),
    (lambda e, x, p, f: e["params"].update(unit="x"),
     "claims[0].params.unit: not an exact rational: 'x'"),
    (lambda e, x, p, f: x.pop("pieces"), f"{W0}: missing field 'pieces'"),
    (lambda e, x, p, f: _set(x, pieces={}), f"{W0}.pieces: expected list"),
    (lambda e, x, p, f: _set(x, pieces=[]), f"{W0}.pieces: no pieces"),
    (lambda e, x, p, f: _set(p, coins=[0]), f"{W0}.pieces[0]: 1 coins for 0 step-factor "
                                            "intervals"),
    (lambda e, x, p, f: x["pieces"].append(copy.deepcopy(p)),
     f"{W0}.pieces: the boxes do not tile the probability space: their uniform measure sums "
     "to 2, not 1"),
    (lambda e, x, p, f: p.pop("lo"), f"{W0}.pieces[0]: missing field 'lo'"),
    (lambda e, x, p, f: _set(p, lo=1), f"{W0}.pieces[0].lo: expected an exact rational string"),
    (lambda e, x, p, f: p.pop("hi"), f"{W0}.pieces[0]: missing field 'hi'"),
    (lambda e, x, p, f: _set(p, hi=1), f"{W0}.pieces[0].hi: expected an exact rational string"),
    (lambda e, x, p, f: _set(p, lo="-1/10"),
     f"{W0}.pieces[0]: the stated contribution [lo, hi] is not an interval of [0, inf)"),
    (lambda e, x, p, f: _set(p, hi="99/100"),
     f"{W0}.pieces[0]: the stated contribution [lo, hi] is not an interval of [0, inf)"),
    (lambda e, x, p, f: x.pop("enclosure"), f"{W0}: missing field 'enclosure'"),
    (lambda e, x, p, f: _set(x, enclosure="1"), f"{W0}.enclosure: expected list"),
    (lambda e, x, p, f: _set(x, enclosure=["1"]), f"{W0}.enclosure: expected [lo, hi]"),
    (lambda e, x, p, f: _set(x, enclosure=["1", "1", "1"]), f"{W0}.enclosure: expected [lo, hi]"),
    (lambda e, x, p, f: _set(x, enclosure=[1, "1"]),
     f"{W0}.enclosure[0]: expected an exact rational string"),
    (lambda e, x, p, f: _set(x, enclosure=["1", 1]),
     f"{W0}.enclosure[1]: expected an exact rational string"),
    (lambda e, x, p, f: _set(x, enclosure=["1", "2"]),
     f"{W0}.enclosure: is not the sum of the pieces' stated contributions"),
    (lambda e, x, p, f: _set(x, enclosure=["1/2", "1"]),
     f"{W0}.enclosure: is not the sum of the pieces' stated contributions"),
    (lambda e, x, p, f: _set(x, enclosure=["1", None]),
     f"{W0}.enclosure: is not the sum of the pieces' stated contributions"),
    (lambda e, x, p, f: _set(p, hi=None),
     f"{W0}.enclosure: is not the sum of the pieces' stated contributions"),
    (lambda e, x, p, f: p.pop("probability"), f"{W0}.pieces[0]: missing field 'probability'"),
    (lambda e, x, p, f: _set(p, probability="1"), f"{W0}.pieces[0].probability: expected list"),
    (lambda e, x, p, f: _set(p, probability=["1"]),
     f"{W0}.pieces[0].probability: expected [lo, hi]"),
    (lambda e, x, p, f: _set(p, probability=["1", "1", "1"]),
     f"{W0}.pieces[0].probability: expected [lo, hi]"),
    (lambda e, x, p, f: _set(p, probability=[1, "1"]),
     f"{W0}.pieces[0].probability[0]: expected an exact rational string"),
    (lambda e, x, p, f: _set(p, probability=["1", 1]),
     f"{W0}.pieces[0].probability[1]: expected an exact rational string"),
    (lambda e, x, p, f: _set(p, probability=["1/2", "9/10"]),
     f"{W0}.pieces[0].probability: the stated probability [0.5, 0.9] disagrees with the "
     "checker's [1, 1]"),
    (lambda e, x, p, f: _set(p, probability=["11/10", "2"]),
     f"{W0}.pieces[0].probability: the stated probability [1.1, 2] disagrees with the "
     "checker's [1, 1]"),
    (lambda e, x, p, f: x.pop("shortest"), f"{W0}: missing field 'shortest'"),
    (lambda e, x, p, f: x["shortest"].pop("length"), f"{W0}.shortest: missing field 'length'"),
    (lambda e, x, p, f: x["shortest"].update(length=["1", "2"]),
     f"{W0}.shortest.length: the recomputed shortest path length is not in the stated "
     "enclosure"),
    (lambda e, x, p, f: x["shortest"].update(vertices=[0, 1, 2]),
     f"{W0}.shortest.vertices[1]: the path is not taut at vertex 1: it can be shortened"),
    (lambda e, x, p, f: p.pop("kind"), f"{W0}.pieces[0]: missing field 'kind'"),
    (lambda e, x, p, f: _set(p, kind=1), f"{W0}.pieces[0].kind: expected str"),
    (lambda e, x, p, f: _set(p, kind="exactly"), f"{W0}.pieces[0].kind: unknown kind 'exactly'"),
    (lambda e, x, p, f: _set(p, kind="taylor"),
     f"{W0}.pieces[0].kind: an exact piece is the one box of a walk with no funnel, a taylor "
     "or forked piece draws a funnel"),
    (lambda e, x, p, f: _set(p, kind="forked"),
     f"{W0}.pieces[0].kind: an exact piece is the one box of a walk with no funnel, a taylor "
     "or forked piece draws a funnel"),
    (lambda e, x, p, f: _set(p, kind="undecided"),
     f"{W0}.pieces[0].walk: a undecided piece has no single walk"),
    (lambda e, x, p, f: p.pop("walk"), f"{W0}.pieces[0].walk: a exact piece needs its walk"),
    (lambda e, x, p, f: _set(p, walk=[]), f"{W0}.pieces[0].walk: a exact piece needs its walk"),
    (lambda e, x, p, f: p["walk"].pop("moves"), f"{W0}.pieces[0].walk: missing field 'moves'"),
    (lambda e, x, p, f: p["walk"].update(moves={}),
     f"{W0}.pieces[0].walk.moves: expected list"),
    (lambda e, x, p, f: _set(p, ratio="1"), f"{W0}.pieces[0].ratio: expected [lo, hi]"),
    (lambda e, x, p, f: _set(p, ratio=["1"]), f"{W0}.pieces[0].ratio: expected [lo, hi]"),
    (lambda e, x, p, f: _set(p, ratio=["1", "1", "1"]),
     f"{W0}.pieces[0].ratio: expected [lo, hi]"),
    (lambda e, x, p, f: _set(p, ratio=[1, "1"]),
     f"{W0}.pieces[0].ratio[0]: expected an exact rational string"),
    (lambda e, x, p, f: _set(p, ratio=["1", 1]),
     f"{W0}.pieces[0].ratio[1]: expected an exact rational string"),
    (lambda e, x, p, f: _set(p, ratio=["1/2", "99/100"]),
     f"{W0}.pieces[0].ratio: the stated ratio range [0.5, 0.99] misses the checker's [1, 1]"),
    (lambda e, x, p, f: _set(p, ratio=["11/10", "2"]),
     f"{W0}.pieces[0].ratio: the stated ratio range [1.1, 2] misses the checker's [1, 1]"),
    (lambda e, x, p, f: _set(p, lo="11/10", hi="2") or _set(x, enclosure=["11/10", "2"]),
     f"{W0}.pieces[0].lo: the stated contribution [1.1, 2] does not meet the checker's [1, 1]"),
    (lambda e, x, p, f: _set(p, lo="1/2", hi="99/100") or _set(x, enclosure=["1/2", "99/100"]),
     f"{W0}.pieces[0].lo: the stated contribution [0.5, 0.99] does not meet the checker's "
     "[1, 1]"),
    (lambda e, x, p, f: e["verdict"].update(figures=[]),
     "claims[0].verdict.figures: expected an object"),
    (lambda e, x, p, f: f.update(bound="1 + 3/ln 2"),
     "claims[0].verdict.figures.bound: the bound of rand-ratio-5.33 is "
     "'1 + 3/ln 2 (= 5.32808...)'"),
    (lambda e, x, p, f: f.update(pieces="2"),
     "claims[0].verdict.figures.pieces: the certificate has 1 pieces"),
    (lambda e, x, p, f: f.update(pieces=1),
     "claims[0].verdict.figures.pieces: the certificate has 1 pieces"),
    (lambda e, x, p, f: f.update(enclosure_lo="1.000000000001"),
     "claims[0].verdict.figures.enclosure_lo: the stated enclosure_lo 1.000000000001 is not "
     "the enclosure's end rounded outward"),
    (lambda e, x, p, f: f.update(enclosure_lo="0.999999999998"),
     "claims[0].verdict.figures.enclosure_lo: the stated enclosure_lo 0.999999999998 is not "
     "the enclosure's end rounded outward"),
    (lambda e, x, p, f: f.update(enclosure_hi="0.999999999999"),
     "claims[0].verdict.figures.enclosure_hi: the stated enclosure_hi 0.999999999999 is not "
     "the enclosure's end rounded outward"),
    (lambda e, x, p, f: f.update(enclosure_hi="1.000000000002"),
     "claims[0].verdict.figures.enclosure_hi: the stated enclosure_hi 1.000000000002 is not "
     "the enclosure's end rounded outward"),
    (lambda e, x, p, f: f.update(enclosure_lo="x"),
     "claims[0].verdict.figures.enclosure_lo: not an exact rational: 'x'"),
    (lambda e, x, p, f: f.update(enclosure_hi=1),
     "claims[0].verdict.figures.enclosure_hi: expected an exact rational string"),
    (lambda e, x, p, f: e["verdict"].update(status="refuted"),
     "claims[0].verdict.status: stated refuted, re-derived holds"),
    (lambda e, x, p, f: e["verdict"].update(status="undecided"),
     "claims[0].verdict.status: stated undecided, but the certificate decides it: holds"),
]


@pytest.mark.parametrize("k", range(len(LTURN_FAILS)))
def test_lturn_failing_steps_named_exactly(k):
    edit, msg = LTURN_FAILS[k]
    assert _fails(_lt(edit)) == msg


@pytest.mark.parametrize("edit", [
    lambda e, x, p, f: e["params"].pop("unit"),
    lambda e, x, p, f: e["params"].update(unit="1.0"),
    lambda e, x, p, f: _set(x, unit="2/2"),
    lambda e, x, p, f: p.pop("ratio"),
    lambda e, x, p, f: _set(p, ratio=["1", "1"]),
    lambda e, x, p, f: _set(p, ratio=["0", "1"]),
    lambda e, x, p, f: _set(p, ratio=["1", "2"]),
    lambda e, x, p, f: _set(p, probability=["1", "2"]),
    lambda e, x, p, f: _set(p, probability=["0", "1"]),
    lambda e, x, p, f: (_set(p, lo="0", hi="1") or _set(x, enclosure=["0", "1"])
                        or f.update(enclosure_lo="0")),
    lambda e, x, p, f: (_set(p, lo="1", hi="9") or _set(x, enclosure=["1", "9"])
                        or f.update(enclosure_hi="9")),
    lambda e, x, p, f: (_set(p, lo="1/2", hi="1") or _set(x, enclosure=["1/2", "1"])
                        or f.pop("enclosure_lo")),
    lambda e, x, p, f: e["verdict"].update(figures={}),
    lambda e, x, p, f: e["verdict"].pop("figures"),
    lambda e, x, p, f: f.update(enclosure_lo="0.999999999999", enclosure_hi="1.000000000001"),
    lambda e, x, p, f: f.update(enclosure_lo="0.9999999999995"),
    lambda e, x, p, f: f.update(enclosure_hi="1"),
    lambda e, x, p, f: f.update(pieces="1", bound="1 + 3/ln 2 (= 5.32808...)"),
    lambda e, x, p, f: e["params"].update(arrival="rules"),
    lambda e, x, p, f: e["params"].update(arrival="restart"),
])
def test_lturn_accepted_variants(edit):
    r = checker.check(_lt(edit))
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33", "holds")]


def test_lturn_unbounded_piece_is_undecided():
    def edit(e, x, p, f):
        _set(p, kind="undecided", hi=None)
        p.pop("walk")
        x["enclosure"] = ["1", None]
        f["enclosure_hi"] = "inf"
        e["verdict"]["status"] = "undecided"
    r = checker.check(_lt(edit))
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "undecided")]
    assert r.expectations == {0: (F(1), None, 0)}
    for status in ("holds", "refuted"):
        def edit2(e, x, p, f, status=status):
            edit(e, x, p, f)
            e["verdict"]["status"] = status
        assert _fails(_lt(edit2)) == (
            f"claims[0].verdict.status: stated {status}, but the checker's enclosure [1, inf] "
            "of E[R] does not decide it against 1 + 3/ln 2 (cannot confirm)")

    def edit3(e, x, p, f):
        edit(e, x, p, f)
        f["enclosure_hi"] = "1"
    assert _fails(_lt(edit3)) == ("claims[0].verdict.figures.enclosure_hi: the enclosure has no "
                                  "upper end")

    def edit4(e, x, p, f):
        edit(e, x, p, f)
        p["kind"] = "forked"
    assert _fails(_lt(edit4)) == (
        f"{W0}.pieces[0].kind: an exact piece is the one box of a walk with no funnel, a taylor "
        "or forked piece draws a funnel")

    def edit5(e, x, p, f):
        edit(e, x, p, f)
        p["walk"] = {}
    assert _fails(_lt(edit5)) == f"{W0}.pieces[0].walk: a undecided piece has no single walk"

    def edit6(e, x, p, f):
        edit(e, x, p, f)
        _set(p, lo="2")
        x["enclosure"] = ["2", None]
        f["enclosure_lo"] = "2"
    r = checker.check(_lt(edit6))  # [2, inf] and the checker's [1, inf] meet
    assert r.valid and r.expectations == {0: (F(1), None, 0)}

    def edit7(e, x, p, f):
        edit(e, x, p, f)
        _set(p, lo="1/2")
        x["enclosure"] = ["1/2", None]
        f.pop("enclosure_lo")
    r = checker.check(_lt(edit7))
    assert r.valid, r.failing_step


def test_lturn_walk_not_ending_at_t_or_past_its_stage():
    def edit(e, x, p, f):
        p["walk"]["moves"][0]["stage"] = {"funnel": 0, "index": 1, "side": "right",
                                          "resume": False}
    assert _fails(_lt(edit)) == (f"{W0}.pieces[0].walk.moves[0].stage.funnel: funnel 0, but the "
                                 "box draws 0 funnel(s)")


# -- the t-funnel certificate ------------------------------------------------------------------


def test_tfunnel_full_refuted_exactly(tfunnel_full):
    r = checker.check(copy.deepcopy(tfunnel_full))
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "refuted")]
    lo, hi, n = r.expectations[0]
    assert n == 40
    # the checker's own enclosure, wider than the pipeline's [15.28071784, 15.28071796]
    assert lo < F("15.2807178") < F("15.2807180") < hi
    assert cx._show(lo) == "15.1265821865" and cx._show(hi) == "15.4360161027"


def test_tfunnel_reduced_refuted_on_lower_ends(tf3):
    r = checker.check(copy.deepcopy(tf3))
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33", "refuted")]
    lo, hi, n = r.expectations[0]
    assert hi is None and n == 13
    assert cx._show(lo) == "6.30940500473"


def _setup(cert):
    from exactstreet.checker.fields import point_field
    from exactstreet.checker.walk import check_shortest
    P = Poly([point_field(v, "v") for v in cert["instance"]["vertices"]])
    s, t = cert["instance"]["s"], cert["instance"]["t"]
    return P, s, t, check_shortest(P, s, t, _ex(cert)["shortest"], "S")


def _leaves(cert, k):
    P, s, t, S = _setup(cert)
    p = _ex(cert)["pieces"][k]
    coins, box = cx._parse_box(p, "W")
    st = cx._piece_stages(p["walk"]["moves"], coins, "W")
    with cx._BoxMode():
        return cx._piece_leaves(P, s, t, p["walk"], st, box, F(1), S, "W")


def test_piece_stages_exactly(tfunnel_full):
    pieces = _ex(tfunnel_full)["pieces"]
    assert cx._piece_stages(pieces[0]["walk"]["moves"], (0,), "W") == [(0, 1, 0), None]
    moves = pieces[8]["walk"]["moves"]
    assert cx._piece_stages(moves, (1,), "W") == [(0, 1, 0), (0, 2, 1), None]
    for coins, msg in [
        ((), "W.moves[0].stage.funnel: funnel 0, but the box draws 0 funnel(s)"),
        ((1, 1), "W.moves: the walk starts 1 funnel(s), the box draws 2"),
        ((0,), "W.moves[0].stage.side: stage 1 of funnel 0 heads 'right', but coin X = 0 puts "
               "its odd stages on the left (this stage: left)"),
    ]:
        with pytest.raises(Fail) as e:
            cx._piece_stages(moves, coins, "W")
        assert str(e.value) == msg


def test_piece_leaves_halve_where_undecided(tfunnel_full):
    got = _leaves(tfunnel_full, 0)
    assert [b for b, _, _ in got] == [[(F(1), F(9, 8))]]
    lo, hi = cx._range_over(got[0][2], got[0][0], "r")  # R = 1 on the coin-0 box
    assert lo <= 1 <= hi and hi - lo < F(1, 1 << 90)
    got = _leaves(tfunnel_full, 13)
    assert [b for b, _, _ in got] == [[(F(13, 8), F(53, 32))], [(F(53, 32), F(27, 16))],
                                      [(F(27, 16), F(55, 32))], [(F(55, 32), F(7, 4))]]
    shown = [cx._show(x) for b, _, R in got for x in cx._range_over(R, b, "r")]
    assert shown == ["33.1717347849", "33.7906043374", "33.7906013111", "34.4094709935",
                     "34.4094680327", "35.0283378369", "35.0283349394", "35.647204858"]
    # each leaf's rebuilt walk: the path's end is t, its points enclose the box's walks
    for _b, W, _R in got:
        assert W.reached and len(W.pts) == 4


def test_box_splits_limit(tfunnel_full, monkeypatch):
    c = reduced(tfunnel_full, {0, 13, 14, 15})
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 1)
    assert _fails(copy.deepcopy(c)) == (
        f"{W0}.pieces[13].walk: a sign on {W0}.pieces[13].walk.path[2] (segment from path[1]): "
        "undecided over sub-boxes 1 halvings deep")
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 2)
    r = checker.check(copy.deepcopy(c))
    assert r.valid and r.expectations[0][1:] == (None, 13)


def test_refinement_spends_its_budget_on_the_widest(tfunnel_full, monkeypatch):
    # two taylor pieces (14, 15) walked, the rest unbounded: E[R] >= 4.54, never
    # decided; each refinement halves the widest leaf and costs 2 of the budget
    c = reduced(tfunnel_full, {14, 15})
    c["claims"][0]["verdict"]["status"] = "undecided"
    for budget, shown, n in ((0, "4.54072258859", 8), (1, "4.54268921085", 9),
                             (2, "4.54268921085", 9), (6, "4.54652145213", 11)):
        monkeypatch.setattr(cx, "REFINE_BUDGET", budget)
        r = checker.check(copy.deepcopy(c))
        assert r.valid and r.verdicts == [("rand-ratio-5.33", "undecided")]
        lo, hi, leaves = r.expectations[0]
        assert (cx._show(lo), hi, leaves) == (shown, None, n)


# -- survivors of the subset (docs/mutation/expectation.md) ------------------------------------


def test_tiling_overlap_behind_a_box_that_ends_later():
    # _check_tiling 35 (boxes sorted by their first factor's upper end): box 0 = coin 0 on
    # [1, 5/4] overlaps box 2 = coins (0, 1) on [1, 2] x [1, 2]; box 1 = coins (0, 0) on
    # [3/2, 7/4] ends between them and starts after box 0 ends
    b = _boxes(((0,), [("1", "5/4")]), ((0, 0), [("3/2", "7/4"), ("1", "2")]),
               ((0, 1), [("1", "2"), ("1", "2")]), ((0, 0), [("7/4", "2"), ("1", "2")]),
               ((1,), [("1", "2")]))
    total = sum(F(1, 2 ** len(c)) * (m[0][1] - m[0][0]) for c, m in b)
    assert total == 1 and _brute_overlap(b)
    assert _tiling_msg(b) == ("T: the boxes do not tile the probability space: boxes 0 and 2 "
                              "overlap")


def test_lturn_metric_step_outside_a_stage():
    # _piece_over 44-47: the step's own failing step and message
    def edit(e, x, p, f):
        p["walk"]["path"][1] = {"at": "step", "toward": 4}
    assert _fails(_lt(edit)) == (f"{W0}.pieces[0].walk.path[1]: a metric step outside a funnel "
                                 "stage (its move has no stage)")


def test_lturn_target_seen_line_is_checked_against_t():
    # _piece_over 71 (check_events without t): a target-seen line is the ray beyond a reflex
    # vertex away from t; from vertex 4 = (4, 2) away from t = (6, 6) it leaves at (3, 0)
    def edit(e, x, p, f, b):
        p["walk"]["moves"][0]["events"][1]["line"] = [["4", "2"], b]
    assert _fails(_lt(lambda *a: edit(*a, ["4", "0"]))) == (
        f"{W0}.pieces[0].walk.moves[0].events[1].line: not a critical segment of a "
        "target-seen: the line does not end where its ray leaves the polygon")
    r = checker.check(_lt(lambda *a: edit(*a, ["3", "0"])))
    assert r.valid, r.failing_step


def _scaled(cert, k):
    """The certificate with the plane scaled by ``k`` and the step unit multiplied by ``k``:
    the same walks, scaled, and the same ratios, probabilities and verdict."""
    c = copy.deepcopy(cert)

    def sc(v):
        return str(F(v) * k)

    c["instance"]["vertices"] = [[sc(x), sc(y)] for x, y in c["instance"]["vertices"]]
    e = _ex(c)
    e["unit"] = sc(e["unit"])
    c["claims"][0]["params"]["unit"] = e["unit"]
    e["shortest"]["length"] = [sc(v) for v in e["shortest"]["length"]]
    for p in e["pieces"]:
        for node in p.get("walk", {}).get("path", []):
            if "approx" in node:
                node["approx"] = [sc(v) for v in node["approx"]]
        for m in p.get("walk", {}).get("moves", []):
            for ev in m["events"]:
                if ev["line"] is not None:
                    ev["line"] = [[sc(x), sc(y)] for x, y in ev["line"]]
    return c


def test_the_step_unit_scales_the_stages(tf3):
    # _piece_over 34 (a_i / u for a_i u): with u = 2 on the plane scaled by 2 the walks are
    # the same, scaled; a_i / u builds other walks
    r = checker.check(_scaled(tf3, 2))
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33", "refuted")]
    assert cx._show(r.expectations[0][0]) == "6.30940500473" and r.expectations[0][1:] == (
        None, 13)
    c = _scaled(tf3, 2)
    _ex(c)["unit"] = c["claims"][0]["params"]["unit"] = "1"
    assert _fails(c).startswith(f"{W0}.pieces[13].walk.path[")


def test_a_stage_that_ends_inside_the_box(tf3, monkeypatch):
    # _piece_over 89, 91 (the name of the sign "stage left"): the plane scaled by 21, the unit
    # kept at 1: s -> vertex 7 is 21/20 long, inside coin 0's box [1, 9/8] of stage-1
    # lengths m, so whether stage 1 reaches vertex 7 is undecided over the box
    c = _scaled(tf3, 21)
    _ex(c)["unit"] = c["claims"][0]["params"]["unit"] = "1"
    assert _fails(copy.deepcopy(c)) == (f"{W0}.pieces[0].walk.path[1]: the move walks past the "
                                        "end of its funnel stage")
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 0)
    assert _fails(c) == (f"{W0}.pieces[0].walk: the stage left at {W0}.pieces[0].walk.path[1]: "
                         "undecided over sub-boxes 0 halvings deep")


def test_lturn_walk_that_stops_short_of_t():
    # _piece_over 108-111: the walk's failing step and message
    def edit(e, x, p, f):
        del p["walk"]["path"][2:], p["walk"]["moves"][1:]
    assert _fails(_lt(edit)) == f"{W0}.pieces[0].walk.path: the piece's walk does not end at t"


def _splitting_piece_over(undecided, message, seen):
    """A stand-in for ``_piece_over``: undecided (``SplitBox(message)``) on every box
    ``[(a, b)]`` where ``undecided(a, b)``, else a piece ``("R", a, b)``; records each call's
    low end and ``where`` in ``seen``."""
    def piece_over(P, s, t, walk, stages, box, unit, S, where):
        seen.append((box[0], where))
        (a, b), = box
        if undecided(a, b):
            raise cn.SplitBox(message)
        return "W", ("R", a, b)
    return piece_over


def test_piece_leaves_depth_and_order(monkeypatch):
    # _piece_leaves 47-49 (the low half's recursion without its `where`, without `depth + 1`,
    # or with `depth - 1`): a stand-in for _piece_over undecided on every box that starts at 1
    # and is wider than 1/8 (only the low side needs halving)
    seen = []
    monkeypatch.setattr(cx, "_piece_over", _splitting_piece_over(
        lambda a, b: a == 1 and b - a > F(1, 8), "a sign on X", seen))
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 3)
    got = cx._piece_leaves(None, 0, 1, None, [], [(F(1), F(2))], F(1), None, "W")
    assert [b for b, _, _ in got] == [[(F(1), F(9, 8))], [(F(9, 8), F(5, 4))],
                                      [(F(5, 4), F(3, 2))], [(F(3, 2), F(2))]]
    assert [r for _, _, r in got] == [("R", F(1), F(9, 8)), ("R", F(9, 8), F(5, 4)),
                                      ("R", F(5, 4), F(3, 2)), ("R", F(3, 2), F(2))]
    assert {w for _, w in seen} == {"W"} and len(seen) == 7
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 2)
    with pytest.raises(Fail) as e:
        cx._piece_leaves(None, 0, 1, None, [], [(F(1), F(2))], F(1), None, "W")
    assert str(e.value) == "W: a sign on X: undecided over sub-boxes 2 halvings deep"


def test_piece_leaves_depth_on_the_high_side(monkeypatch):
    # _piece_leaves 69-71 (the high half's recursion without `where`, without `depth + 1`, or
    # with `depth - 1`): undecided on every box that ends at 2 and is wider than 1/8
    seen = []
    monkeypatch.setattr(cx, "_piece_over", _splitting_piece_over(
        lambda a, b: b == 2 and b - a > F(1, 8), "a sign on Y", seen))
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 3)
    got = cx._piece_leaves(None, 0, 1, None, [], [(F(1), F(2))], F(1), None, "W")
    assert [b for b, _, _ in got] == [[(F(1), F(3, 2))], [(F(3, 2), F(7, 4))],
                                      [(F(7, 4), F(15, 8))], [(F(15, 8), F(2))]]
    assert {w for _, w in seen} == {"W"} and len(seen) == 7
    monkeypatch.setattr(cx, "MAX_BOX_SPLITS", 2)
    with pytest.raises(Fail) as e:
        cx._piece_leaves(None, 0, 1, None, [], [(F(1), F(2))], F(1), None, "W")
    assert str(e.value) == "W: a sign on Y: undecided over sub-boxes 2 halvings deep"


def test_halves_by_width_not_position():
    # _halves 8 (the factor with the largest lo + hi halved)
    b = [(F(3, 2), F(7, 4)), (F(1), F(3, 2))]
    assert cx._halves(b) == ([(F(3, 2), F(7, 4)), (F(1), F(5, 4))],
                             [(F(3, 2), F(7, 4)), (F(5, 4), F(3, 2))])


def test_the_arrival_rule_reaches_the_pieces(tfunnel_full, monkeypatch):
    # expectation_verdict 11-14 (the arrival rule read as None or always "rules"): piece 8's
    # stage 2 reaches vertex 7 (no split there: the funnel ends), and its last move made to
    # resume stage 2 is refused by each rule in its own words.  No refinement budget: the
    # failure comes before the refinement, and a mutant that lets the move pass (357, 359:
    # `resumed` all None or all False) then fails at once instead of after the 4,000 halvings
    # an undecided enclosure would spend
    monkeypatch.setattr(cx, "REFINE_BUDGET", 0)
    c = reduced(tfunnel_full, {8})
    _ex(c)["pieces"][8]["walk"]["moves"][2]["stage"] = {"funnel": 0, "index": 2,
                                                        "side": "left", "resume": True}
    w = f"{W0}.pieces[8].walk.moves[2]"
    for arrival, msg in (("restart", "arrival=restart starts a new funnel at the reached vertex "
                                     "7, but this move resumes the stage"),
                         ("rules", "arrival=rules: at the reached vertex 7 the funnel ends "
                                   "(rule 3), but this move resumes the stage")):
        c["claims"][0]["params"]["arrival"] = arrival
        assert _fails(copy.deepcopy(c)) == f"{w}: {msg}"


def test_the_probability_message_names_both_ends(tf3, monkeypatch):
    # expectation_verdict 235 (the checker's upper end shown twice): at PROB_BITS the two ends
    # print alike; the checker's own enclosure at 8 bits is used instead, so they differ
    real = cx.box_probability
    monkeypatch.setattr(cx, "box_probability", lambda coins, box, bits=8: real(coins, box, 8))
    lo, hi = real((1,), [(F(13, 8), F(7, 4))], 8)
    assert cx._show(lo) != cx._show(hi)
    c = copy.deepcopy(tf3)
    _ex(c)["pieces"][13]["probability"] = ["1/2", "1"]
    assert _fails(c) == (f"{W0}.pieces[13].probability: the stated probability [0.5, 1] "
                         f"disagrees with the checker's [{cx._show(lo)}, {cx._show(hi)}]")


def test_lturn_moves_of_the_wrong_kind():
    # expectation_verdict 320, 324 (the kind of the piece's `moves` not checked)
    for bad in (5, None, True):
        assert _fails(_lt(lambda e, x, p, f, bad=bad: p["walk"].update(moves=bad))) == (
            f"{W0}.pieces[0].walk.moves: expected list")


def test_open_boxes_count_their_lower_probability(tfunnel_full):
    # expectation_verdict 308 (an open box counted at its upper probability): with every box
    # open, E[R] >= sum of the lower ends of the box probabilities, which is below 1 (the
    # probabilities sum to exactly 1, each enclosed by a nondegenerate interval)
    c = reduced(tfunnel_full, set())
    c["claims"][0]["verdict"]["status"] = "undecided"
    r = checker.check(c)
    assert r.valid, r.failing_step
    lo, hi, n = r.expectations[0]
    pieces = [cx._parse_box(p, "P") for p in _ex(c)["pieces"]]
    assert lo == sum(cx.box_probability(cs, b)[0] for cs, b in pieces) and lo < 1
    assert 1 < sum(cx.box_probability(cs, b)[1] for cs, b in pieces)
    assert (hi, n) == (None, 0)


def test_lturn_approx_coordinates():
    # expectation_verdict 406-413 and the approx loop: a stated approx of a path node is
    # [x, y], each within the tolerance of the construction at the box centre (l-turn's
    # path[1] is vertex 4 = (4, 2))
    def with_approx(ap):
        return _lt(lambda e, x, p, f: p["walk"]["path"][1].update(approx=ap))

    w = f"{W0}.pieces[0].walk.path[1].approx"
    assert checker.check(with_approx(["4", "2"])).valid
    assert checker.check(with_approx(["4.0000000000001", "1.9999999999999"])).valid
    for bad in ("ab", ["4"], ["4", "2", "0"], {"x": "4", "y": "2"}, None):
        assert _fails(with_approx(bad)) == f"{w}: expected [x, y]"
    assert _fails(with_approx(["4.1", "2"])) == (
        f"{w}[0]: the stated coordinate 4.1 disagrees with the construction at the box centre")
    assert _fails(with_approx(["4", "2.1"])) == (
        f"{w}[1]: the stated coordinate 2.1 disagrees with the construction at the box centre")
    assert _fails(with_approx(["4", 2])) == f"{w}[1]: expected an exact rational string"

    def edit(e, x, p, f):
        p["walk"]["path"][2]["approx"] = ["6", "5"]
    assert _fails(_lt(edit)) == (f"{W0}.pieces[0].walk.path[2].approx[1]: the stated coordinate "
                                 "5 disagrees with the construction at the box centre")


def test_a_piece_of_two_leaves_counts_each_half(tf3):
    # expectation_verdict 431 (`len(got) == 2` for `== 1`: both halves of a piece split once
    # would count the whole box's probability): piece 13's box cut into [13/8, 27/16] and
    # [27/16, 7/4], each walked over two leaves of width 1/32
    c = copy.deepcopy(tf3)
    e = _ex(c)
    p13 = e["pieces"][13]
    halves = [copy.deepcopy(p13), copy.deepcopy(p13)]
    for h, m in zip(halves, (["13/8", "27/16"], ["27/16", "7/4"]), strict=True):
        h["m"] = [m]
        lo, hi = cx.box_probability((1,), [(F(m[0]), F(m[1]))])
        h["probability"] = [str(lo), str(hi)]
        h["lo"], h["hi"] = "0", None
        h.pop("ratio", None)
        for node in h["walk"]["path"]:
            node.pop("approx", None)  # stated at the whole box's centre
    e["pieces"][13:14] = halves
    e["enclosure"] = [str(sum(F(p["lo"]) for p in e["pieces"])), None]
    _fig(c)["enclosure_lo"] = e["enclosure"][0]
    _fig(c)["pieces"] = "17"
    assert [len(_leaves(c, k)) for k in (13, 14)] == [2, 2]
    r = checker.check(c)
    assert r.valid, r.failing_step
    lo, hi, n = r.expectations[0]
    assert (hi, n) == (None, 13)
    # the same four leaves as piece 13 walked whole: the same lower end, exactly
    assert lo == checker.check(copy.deepcopy(tf3)).expectations[0][0]


def test_no_interval_of_the_ratio_is_named(monkeypatch):
    # expectation_verdict 439 (the ratio's name in _range_over's message): an interval
    # evaluation that always needs more precision (a stand-in: the real S > 0 is decided)
    def need_more(x, env, p):
        raise cn.NeedMore

    monkeypatch.setattr(cx, "interval_over", need_more)
    assert _fails(lturn()) == "claims[0]: no interval of the ratio over the box"


def test_lturn_ratio_range_meets_at_an_end():
    # expectation_verdict 480, 481 (`a < r_hi`, `r_lo < b`): the checker's ratio range on
    # l-turn is [1 - 2^-96, 1 + 2^-96]; a stated range meets it at either end
    top, bottom = F(2**96 + 1, 2**96), F(2**96 - 1, 2**96)
    for ratio in ([str(top), "2"], ["0", str(bottom)], [str(top), str(top)]):
        r = checker.check(_lt(lambda e, x, p, f, ratio=ratio: _set(p, ratio=ratio)))
        assert r.valid, r.failing_step
    assert _fails(_lt(lambda e, x, p, f: _set(p, ratio=[str(top + F(1, 2**200)), "2"]))) == (
        f"{W0}.pieces[0].ratio: the stated ratio range [1, 2] misses the checker's [1, 1]")
    assert _fails(_lt(lambda e, x, p, f: _set(p, ratio=["0", str(bottom - F(1, 2**200))]))) == (
        f"{W0}.pieces[0].ratio: the stated ratio range [0, 1] misses the checker's [1, 1]")


def _lturn_ratio(monkeypatch, r0, r1, status):
    """l-turn with its one piece's ratio range replaced by ``[r0, r1]`` (a stand-in for
    _range_over), the stated contribution and enclosure made to match."""
    monkeypatch.setattr(cx, "_range_over", lambda x, box, what: (r0, r1))

    def edit(e, x, p, f):
        _set(p, lo=str(r0), hi=str(r1), ratio=[str(r0), str(r1)])
        x["enclosure"] = [str(r0), str(r1)]
        e["verdict"].update(figures={}, status=status)
    return checker.check(_lt(edit))


def test_the_verdict_against_the_bound(monkeypatch):
    # expectation_verdict 494-496 and the comparisons with c_lo, c_hi (the checker's 80-bit
    # enclosure of 1 + 3/ln 2 = 5.328...): E[R] in [4, 4] holds, [5, 6] is undecided, [6, 6]
    # is refuted; an end equal to an end of the enclosure decides nothing
    l0, l1 = cn.ln2_enclosure(80)
    c_lo, c_hi = 1 + 3 / l1, 1 + 3 / l0
    bound = 1 + 3 / _dec_ln(F(2))
    assert c_lo < bound < c_hi and c_hi - c_lo < F(1, 2**70)
    for r0, r1, got in ((F(4), F(4), "holds"), (F(5), F(6), "undecided"),
                        (F(6), F(6), "refuted"), (F(3), c_lo, "undecided"),
                        (c_hi, F(9), "undecided"), (c_lo - F(1, 2**90), c_lo - F(1, 2**90),
                                                    "holds"),
                        (c_hi + F(1, 2**90), F(7), "refuted"), (F(31, 10), F(31, 10), "holds"),
                        (F(5), F(13, 2), "undecided"), (F(5), F(27, 4), "undecided")):
        r = _lturn_ratio(monkeypatch, r0, r1, got)
        assert r.valid, (r0, r1, r.failing_step)
        assert r.verdicts == [("rand-ratio-5.33", got)]
        assert r.expectations[0] == (r0, r1, 1)


def test_the_contribution_message_names_both_ends(monkeypatch):
    # expectation_verdict 632 (the checker's upper end shown twice): ratio range [5, 6]
    monkeypatch.setattr(cx, "_range_over", lambda x, box, what: (F(5), F(6)))

    def edit(e, x, p, f):
        _set(p, lo="7", hi="8", ratio=["5", "6"])
        x["enclosure"] = ["7", "8"]
        e["verdict"].update(figures={}, status="undecided")
    assert _fails(_lt(edit)) == (f"{W0}.pieces[0].lo: the stated contribution [7, 8] does not "
                                 "meet the checker's [5, 6]")


def test_lturn_enclosure_hi_checked_without_enclosure_lo():
    # expectation_verdict 682 (`break` for `continue` when enclosure_lo is not stated)
    def edit(e, x, p, f):
        f.pop("enclosure_lo")
        f["enclosure_hi"] = "2"
    assert _fails(_lt(edit)) == ("claims[0].verdict.figures.enclosure_hi: the stated "
                                 "enclosure_hi 2 is not the enclosure's end rounded outward")


def test_undecided_without_a_verdict_object():
    # expectation_verdict 715 (the status read from a verdict that is not an object): called
    # directly with no verdict, an undecided entry is undecided
    e = lturn()["claims"][0]
    p = e["expectation"]["pieces"][0]
    _set(p, kind="undecided", hi=None)
    p.pop("walk")
    e["expectation"]["enclosure"] = ["1", None]
    P = Poly([cn_point(x, y) for x, y in LTURN["instance"]["vertices"]])
    assert cx.expectation_verdict(P, 0, 2, e, "claims[0]", None) == "undecided"
    assert cx.expectation_verdict(P, 0, 2, e, "claims[0]", "x") == "undecided"


def test_cannot_confirm_names_a_finite_enclosure(monkeypatch):
    # expectation_verdict 723 (the upper end of the enclosure shown as inf)
    r = _lturn_ratio(monkeypatch, F(5), F(6), "holds")
    assert r.failing_step == ("claims[0].verdict.status: stated holds, but the checker's "
                              "enclosure [5, 6] of E[R] does not decide it against 1 + 3/ln 2 "
                              "(cannot confirm)")


# -- the open survivors of the first record, resolved in its re-verification -------------------


def test_a_metric_step_ending_the_second_to_last_move(tfunnel_full):
    # _piece_over 38 (`i + 1 >= len(stages)`: a metric step that ends the second-to-last move
    # refused as outside a stage): piece 0's stage 1 (length m in [1, 9/8]) and piece 8's
    # stage 2 (length 2m) both reach vertex 7; written as a step toward it, the checker derives
    # the step's length from the stage and finds it reaches the vertex
    for k, i in ((0, 1), (8, 2)):
        c = reduced(tfunnel_full, {k})
        _ex(c)["pieces"][k]["walk"]["path"][i] = {"at": "step", "toward": 7}
        assert len(_ex(c)["pieces"][k]["walk"]["moves"]) == i + 1
        assert _fails(c) == (f"{W0}.pieces[{k}].walk.path[{i}]: the step reaches or passes the "
                             "vertex (a stop at the vertex is written as the vertex)")


def test_a_division_by_zero_in_a_piece_is_named(monkeypatch):
    # expectation_verdict 351-354 (the failure's step and message): a stand-in _piece_leaves
    # that divides by zero (no certificate was found that does: build_path names its own
    # divisions, and `div` raises only for an exact zero divisor)
    def piece_leaves(*args, **kw):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(cx, "_piece_leaves", piece_leaves)
    assert _fails(lturn()) == f"{W0}.pieces[0].walk: division by zero"


def test_no_interval_of_the_ratio_in_the_refinement_is_named(tfunnel_full, monkeypatch):
    # expectation_verdict 578 (the ratio's name in the refinement's _range_over): piece 0 walked
    # (one leaf, its box [1, 9/8]), the rest unbounded: the refinement halves the leaf, and a
    # stand-in interval evaluation needs more precision on every box but the piece's own and
    # the box centres of its approx checks
    real = cx.interval_over

    def interval_over(x, env, p):
        if env != {0: (F(1), F(9, 8))} and any(a < b for a, b in env.values()):
            raise cn.NeedMore
        return real(x, env, p)

    monkeypatch.setattr(cx, "interval_over", interval_over)
    c = reduced(tfunnel_full, {0})
    assert _fails(c) == "claims[0]: no interval of the ratio over the box"


@pytest.fixture(scope="module")
def merged(tfunnel_full):
    """t-funnel with two pieces, every walk: coin 0 on [1, 2] (piece 0's walk, one leaf) and
    coin 1 on [1, 2] (piece 8's walk, 32 leaves of width 1/32); stated contributions [0, inf),
    status holds. Returns the certificate and its pieces' leaves, computed once."""
    c = copy.deepcopy(tfunnel_full)
    e = _ex(c)
    ps = []
    for k in (0, 8):
        p = copy.deepcopy(e["pieces"][k])
        p["m"] = [["1", "2"]]
        lo, hi = cx.box_probability(tuple(p["coins"]), [(F(1), F(2))])
        p["probability"] = [str(lo), str(hi)]
        p["lo"], p["hi"] = "0", None
        p.pop("ratio", None)
        for node in p["walk"]["path"]:
            node.pop("approx", None)
        ps.append(p)
    e["pieces"] = ps
    e["enclosure"] = ["0", None]
    _fig(c).update(enclosure_lo="0", enclosure_hi="inf", pieces="2")
    c["claims"][0]["verdict"]["status"] = "holds"
    got = {f"{W0}.pieces[{k}].walk": _leaves(c, k) for k in (0, 1)}
    assert [len(v) for v in got.values()] == [1, 32]
    return c, got


def _refine(merged, monkeypatch, ranges, budget=cx.REFINE_BUDGET, status="holds"):
    """Check ``merged`` with its leaves as computed once and a stand-in ratio range per
    sub-box: ``ranges(coin, box)`` or ``(1, 1)`` (the coin told by the leaf's ``R``, which
    the refinement passes on to the halves)."""
    c, got = merged
    r_coin0 = got[f"{W0}.pieces[0].walk"][0][2]
    monkeypatch.setattr(cx, "_piece_leaves", lambda P, s, t, walk, stages, box, unit, S, where:
                        got[where])
    monkeypatch.setattr(cx, "_range_over", lambda x, box, what:
                        ranges(0 if x is r_coin0 else 1, tuple(box)) or (F(1), F(1)))
    monkeypatch.setattr(cx, "REFINE_BUDGET", budget)
    c = copy.deepcopy(c)
    c["claims"][0]["verdict"]["status"] = status
    return checker.check(c)


def _leaf_probs(merged):
    """Every leaf's box probability as the verdict counts it: a one-leaf piece at its box."""
    _, got = merged
    return [(tuple(b), cx.box_probability((k,), b)) for k, w in enumerate(got)
            for b, _, _ in got[w]]


C_LO = 1 + 3 / cn.ln2_enclosure(80)[1]
C_HI = 1 + 3 / cn.ln2_enclosure(80)[0]
A = ((F(1), F(2)),)  # the coin-0 leaf
H0, H1 = ((F(1), F(3, 2)),), ((F(3, 2), F(2)),)


def _inside(box, outer):
    return box != outer and all(a <= x and y <= b for (x, y), (a, b) in
                                zip(box, outer, strict=True))


def _cannot_confirm(r, status):
    assert not r.valid and r.failing_step.startswith(
        f"claims[0].verdict.status: stated {status}, but the checker's enclosure [")
    assert r.failing_step.endswith("(cannot confirm)")


def test_an_upper_end_equal_to_the_bound_is_refined(merged, monkeypatch):
    # expectation_verdict 545 (`hi_ <= c_lo` stops the refinement): the coin-0 leaf's ratio
    # range [1, r1] puts the upper end exactly at c_lo; its halves at [1, 1] decide holds
    probs = dict(_leaf_probs(merged))
    rest = sum(p[1] for b, p in probs.items() if b != A)
    r1 = (C_LO - rest) / probs[A][1]

    def ranges(coin, box):
        if coin == 0 and box == A:
            return F(1), r1
        return None

    _cannot_confirm(_refine(merged, monkeypatch, ranges, budget=0), "holds")
    r = _refine(merged, monkeypatch, ranges, budget=0, status="undecided")
    assert r.valid and r.expectations[0][1:] == (C_LO, 33)
    r = _refine(merged, monkeypatch, ranges)
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "holds")], r.failing_step
    assert r.expectations[0][1] < C_LO and r.expectations[0][2] == 34


def test_a_lower_end_equal_to_the_bound_is_refined(merged, monkeypatch):
    # expectation_verdict 542 (`lo_ >= c_hi` stops the refinement): the coin-0 leaf's ratio
    # range [r0, r0 + 1] puts the lower end exactly at c_hi; its halves at 2 r0 decide refuted
    probs = dict(_leaf_probs(merged))
    rest = sum(p[0] for b, p in probs.items() if b != A)
    r0 = (C_HI - rest) / probs[A][0]

    def ranges(coin, box):
        if coin == 0 and box == A:
            return r0, r0 + 1
        if coin == 0 and _inside(box, A):
            return 2 * r0, 2 * r0
        return None

    r = _refine(merged, monkeypatch, ranges, budget=0, status="undecided")
    assert r.valid and r.expectations[0][0] == C_HI and r.expectations[0][2] == 33
    r = _refine(merged, monkeypatch, ranges, status="refuted")
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "refuted")], r.failing_step
    assert r.expectations[0][0] > C_HI and r.expectations[0][2] == 34


def test_the_refinement_halves_the_widest_not_the_largest(merged, monkeypatch):
    # expectation_verdict 563 (the leaf chosen by hi + lo): leaf A (coin 0) is the widest,
    # [1, XA], its halves [1, 1]; leaf B (coin 1's first) is narrow with the larger sum, its
    # halves as narrow; one refinement (budget 2): halving A decides holds, halving B nothing
    probs = dict(_leaf_probs(merged))
    B = ((F(1), F(33, 32)),)
    rest = sum(p[1] for b, p in probs.items() if b not in (A, B))
    d = F(1, 1000)
    yb = 3 / probs[B][1] - d
    xa = (C_LO - rest - 3 + F(1, 100)) / probs[A][1]

    def ranges(coin, box):
        if coin == 0 and box == A:
            return F(1), xa
        if coin == 1 and (box == B or _inside(box, B)):
            return yb, yb + d
        return None

    pa = (probs[A][0], probs[A][1] * xa)
    pb = (probs[B][0] * yb, probs[B][1] * (yb + d))
    assert pa[1] - pa[0] > pb[1] - pb[0] and pb[1] + pb[0] > pa[1] + pa[0]
    _cannot_confirm(_refine(merged, monkeypatch, ranges, budget=0), "holds")
    r = _refine(merged, monkeypatch, ranges, budget=2)
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "holds")], r.failing_step
    assert r.expectations[0][2] == 34


def test_a_leaf_refined_twice_keeps_its_low_half(merged, monkeypatch):
    # expectation_verdict 586 (`leaves[i] = new[1]`: the halved leaf's place holds the high
    # half, its parts the low half's): the coin-0 leaf A is halved, its low half H0 stays the
    # widest and is halved again (budget 4): H0's halves at [1, 1] decide holds; H1's halves
    # (which the mutant would halve) are wide
    probs = dict(_leaf_probs(merged))
    rest = sum(p[1] for b, p in probs.items() if b != A)
    p_h0, p_h1 = cx.box_probability((0,), list(H0)), cx.box_probability((0,), list(H1))
    xa = (C_LO - rest + F(1, 100)) / probs[A][1]
    x0 = (C_LO - rest - p_h1[1] + F(1, 100)) / p_h0[1]

    def ranges(coin, box):
        if coin == 0 and box == A:
            return F(1), xa
        if coin == 0 and box == H0:
            return F(1), x0
        if coin == 0 and _inside(box, H1):
            return F(1), F(100)
        return None

    for budget in (0, 2):
        _cannot_confirm(_refine(merged, monkeypatch, ranges, budget=budget), "holds")
    r = _refine(merged, monkeypatch, ranges, budget=4)
    assert r.valid and r.verdicts == [("rand-ratio-5.33", "holds")], r.failing_step
    assert r.expectations[0][2] == 35
