"""The walk parameters of a certificate: each is re-derived by the checker or reported as
consistency only, and a tampered one is rejected with the failing step named.

Every certificate here is built from a real walk; each test plants one tamper of one parameter
(docs/certificates.md, "Walk parameters").  The first is the one of issue 16: a
``lopsided-funnel`` certificate walked at unit 1 whose ``params.unit`` says 64 — at unit 64 the
walk refutes ``det-ratio-9`` (ratio 10.17), at unit 1 it holds.
"""

import copy
import json
from fractions import Fraction
from pathlib import Path

import pytest

from exactstreet import checker, claims, registry
from exactstreet.certificates import certificate as certificates
from exactstreet.cli import main
from exactstreet.numbers.rational import Q
from exactstreet.streets import examples, formats

PROOFS = Path(__file__).parents[1] / "proofs" / "instances"


def _street(name):
    if name in examples.STREETS:
        return formats.parse_json(examples.load(name)).street()
    # a committed instance of the proofs' dossier
    return formats.parse_json((PROOFS / f"{name}.json").read_text()).street()


def _cert(name, ids, params):
    street = _street(name)
    entries = [(c, params, registry.decide(street, c, params)) for c in ids]
    return json.loads(certificates.dumps(certificates.certificate_for(street, entries)))


def _draw_cert(name, params):
    street = _street(name)
    w = claims.walk_for(street, params)
    d = claims.Decision(claims.rand_ratio(w), w)
    return json.loads(certificates.dumps(certificates.certificate_for(
        street, [("rand-ratio-5.33-draw", params, d)])))


@pytest.fixture(scope="module")
def lopsided():
    return _cert("lopsided-funnel", ("det-ratio-9", "terminates", "target-behind"),
                 claims.WalkParams())


@pytest.fixture(scope="module")
def eps_draw():
    return _draw_cert("lopsided-funnel", claims.WalkParams(strategy="randomized",
                                                           eps=Q(1, 2), first="left"))


@pytest.fixture(scope="module")
def seeded_draw():
    return _draw_cert("lopsided-funnel", claims.WalkParams(strategy="randomized", seed=3))


def _rejected(cert, *needles):
    r = checker.check(cert)
    assert not r.valid, "the tampered certificate was accepted"
    for n in needles:
        assert n in r.failing_step, r.failing_step
    return r.failing_step


def _params(cert, k=0):
    return cert["claims"][k]["params"]


def _walk(cert, k=0):
    return cert["claims"][k]["walk"]


# -- the untampered certificates --------------------------------------------------------------


def test_the_untampered_certificates_are_valid(lopsided, eps_draw, seeded_draw):
    r = checker.check(lopsided)
    assert r.valid, r.failing_step
    assert r.verdicts[0] == ("det-ratio-9", "holds")
    for c in (eps_draw, seeded_draw):
        r = checker.check(c)
        assert r.valid, r.failing_step
        assert any(m["stage"] for m in _walk(c)["moves"]), "the draw walks a funnel"


def test_the_walk_at_unit_64_refutes_and_certifies():
    c = _cert("lopsided-funnel", ("det-ratio-9",), claims.WalkParams(unit=64))
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9", "refuted")]
    assert c["claims"][0]["verdict"]["figures"]["ratio"].startswith("10.17")


# -- one tamper per parameter -----------------------------------------------------------------


def test_unit_changed_from_1_to_64_is_rejected(lopsided):
    # issue 16: this certificate was 'valid', det-ratio-9 'holds (re-derived)'
    for unit in (64, "64", "1/2"):
        c = copy.deepcopy(lopsided)
        _params(c)["unit"] = unit
        _rejected(c, "claims[0].walk.path[1]")


def test_unit_not_positive_or_not_exact_is_rejected(lopsided):
    for unit, needle in (("0", "positive"), ("-1", "positive"), (True, "exact"),
                         ([1], "exact"), ("x", "unit")):
        c = copy.deepcopy(lopsided)
        _params(c)["unit"] = unit
        _rejected(c, "claims[0].params.unit", needle)


def test_first_direction_changed_is_rejected(lopsided):
    c = copy.deepcopy(lopsided)
    _params(c)["first"] = "left"
    _rejected(c, "claims[0].walk.moves[0].stage.side", "params.first")
    c = copy.deepcopy(lopsided)
    _params(c)["first"] = "up"
    _rejected(c, "claims[0].params.first")


def test_first_direction_of_an_eps_draw_is_rederived(eps_draw):
    c = copy.deepcopy(eps_draw)
    _params(c)["first"] = "right"
    _rejected(c, "stage.side")


def test_strategy_fixed_by_the_claim(lopsided):
    c = copy.deepcopy(lopsided)
    _params(c)["strategy"] = "randomized"
    _rejected(c, "claims[0].params.strategy")


def test_strategy_changed_for_a_claim_that_does_not_fix_it(lopsided):
    # terminates is about any strategy: the randomized one (seed 0) draws a factor != 1
    c = copy.deepcopy(lopsided)
    _params(c, 1)["strategy"] = "randomized"
    _rejected(c, "claims[1].walk")
    c = copy.deepcopy(lopsided)
    _params(c, 1)["strategy"] = "clever"
    _rejected(c, "claims[1].params.strategy")


def test_eps_changed_is_rejected(eps_draw):
    for eps in ("1/3", "0", 0):
        c = copy.deepcopy(eps_draw)
        _params(c)["eps"] = eps
        _rejected(c, "claims[0].walk")
    for eps, needle in (("1", "[0, 1)"), ("-1/2", "[0, 1)"), (0.5, "exact")):
        c = copy.deepcopy(eps_draw)
        _params(c)["eps"] = eps
        _rejected(c, "claims[0].params.eps", needle)


def test_eps_removed_from_an_eps_draw_is_rejected(eps_draw):
    # without eps the draws come from the seed (0), not 2^(1/2) on the left
    c = copy.deepcopy(eps_draw)
    _params(c)["eps"] = None
    _rejected(c, "claims[0].walk")


def test_seed_changed_is_rejected(seeded_draw):
    for seed in (4, None, "3"):
        c = copy.deepcopy(seeded_draw)
        _params(c)["seed"] = seed
        _rejected(c, "claims[0].walk")
    c = copy.deepcopy(seeded_draw)
    _params(c)["seed"] = [3]
    _rejected(c, "claims[0].params.seed")


def test_seeded_draws_replay_the_strategy():
    # the checker's own replay of the draw equals the strategy's (same seed, same law)
    from exactstreet.policies import FunnelStrategy

    pol = FunnelStrategy("oracle", randomized=True, seed=11)
    mine = [pol._fresh() for _ in range(4)]
    theirs = checker.seeded_draws(11, 4)
    assert [(f.factor, f.first) for f in mine] == \
        [(m, "right" if x == 1 else "left") for m, x in theirs]
    assert all(Fraction(1) <= m < 2 for m, _ in theirs)


def test_reading_unknown_or_against_the_claim_is_rejected(lopsided):
    c = copy.deepcopy(lopsided)
    _params(c)["reading"] = "psychic"
    _rejected(c, "claims[0].params.reading")
    street = _street("narrow-funnel")
    p = claims.WalkParams()
    c = json.loads(certificates.dumps(certificates.certificate_for(
        street, [("update-rules", p, registry.decide(street, "update-rules", p))])))
    assert checker.check(c).valid
    _params(c)["reading"] = "scan"
    _rejected(c, "claims[0].params.reading", "oracle")


def test_reading_oracle_names_the_extremes_at_s():
    # staircase: the scan reading misnames g_l, g_r at s (identify-scan is refuted there); a
    # certificate of that walk that says 'oracle' is rejected at the start
    c = _cert("identify-scan-staircase", ("target-behind",), claims.WalkParams(reading="scan"))
    assert checker.check(c).valid
    start = _walk(c)["start"]
    assert start["g"] != start["truth"]["extremes"]
    _params(c)["reading"] = "oracle"
    _rejected(c, "claims[0].walk.start.g", "oracle")


def test_max_moves_below_the_walk_is_rejected(lopsided):
    n = len(_walk(lopsided)["moves"])
    c = copy.deepcopy(lopsided)
    _params(c)["max_moves"] = n - 1
    _rejected(c, "claims[0].walk.moves", "max_moves")
    _params(c)["max_moves"] = n
    assert checker.check(c).valid
    for bad in (0, "200", True):
        _params(c)["max_moves"] = bad
        _rejected(c, "claims[0].params.max_moves")


def test_arrival_rederived_and_required(lopsided):
    # lopsided-funnel's walk never resumes a stage at a reached vertex, so both rules give it;
    # a misstated rule where they differ is rejected in tests/test_arrival_certificates.py
    for value in ("rules", "restart"):
        c = copy.deepcopy(lopsided)
        _params(c)["arrival"] = value
        r = checker.check(c)
        assert r.valid, r.failing_step
        assert r.params[0]["arrival"].startswith("re-derived")
    for bad in ("teleport", None):
        c = copy.deepcopy(lopsided)
        _params(c)["arrival"] = bad
        _rejected(c, "claims[0].params.arrival")
    c = copy.deepcopy(lopsided)
    del _params(c)["arrival"]
    _rejected(c, "claims[0].params.arrival")


def test_unknown_parameter_is_rejected_naming_it(lopsided):
    for key in ("a2", "schedule", "step_ratio"):
        c = copy.deepcopy(lopsided)
        _params(c)[key] = "4"
        _rejected(c, f"claims[0].params.{key}", "unknown walk parameter")


def test_params_not_an_object(lopsided):
    c = copy.deepcopy(lopsided)
    c["claims"][0]["params"] = ["deterministic"]
    _rejected(c, "claims[0].params")


# -- the strategy's decisions against the stated stop facts ----------------------------------


def test_a_stage_must_head_for_the_robots_gap_of_its_side(lopsided):
    c = copy.deepcopy(lopsided)
    m = _walk(c)["moves"][0]
    m["g_before"] = list(reversed(m["g_before"]))
    _rejected(c, "claims[0].walk.moves[0].toward", "g_r")


def test_a_step_stop_is_a_length_stop(lopsided):
    c = copy.deepcopy(lopsided)
    w = _walk(c)
    i = next(i for i, n in enumerate(w["path"]) if n["at"] == "step")
    w["moves"][i - 1]["reason"] = "event"
    _rejected(c, f"claims[0].walk.moves[{i - 1}].reason")
    for reason in ("reached", None):
        c = copy.deepcopy(lopsided)
        w = _walk(c)
        w["moves"][i - 1]["reason"] = reason
        _rejected(c, f"claims[0].walk.moves[{i - 1}].reason")
    # a stage that ends exactly at a vertex is a 'length' stop at the vertex; a crossing is not
    c = copy.deepcopy(lopsided)
    w = _walk(c)
    j = next(j for j, n in enumerate(w["path"]) if n["at"] == "vertex" and j > 0)
    w["moves"][j - 1]["reason"] = "length"
    r = checker.check(c)
    assert r.valid or "reason" not in r.failing_step, r.failing_step


def test_a_missing_stage_record_is_rejected(lopsided):
    c = copy.deepcopy(lopsided)
    del _walk(c)["moves"][0]["stage"]
    _rejected(c, "claims[0].walk.moves[0].stage", "missing")


def test_a_metric_step_outside_a_stage_is_rejected(lopsided):
    c = copy.deepcopy(lopsided)
    w = _walk(c)
    for m in w["moves"]:
        m["stage"] = None
    _rejected(c, "claims[0].walk.path[1]", "outside a funnel stage")


def test_a_stage_that_walks_past_its_end_is_rejected(lopsided):
    # stage 2 (3 units) ends at a vertex; stated as stage 1 of a new funnel it would have
    # walked 1 unit at most
    c = copy.deepcopy(lopsided)
    w = _walk(c)
    st = w["moves"][1]["stage"]
    assert st["index"] == 2 and w["path"][2]["at"] == "vertex"
    w["moves"][1]["stage"] = {"funnel": 1, "index": 1, "side": "right", "resume": False}
    w["moves"][1]["g_before"] = [w["moves"][1]["g_before"][0], w["moves"][1]["toward"]]
    _rejected(c, "claims[0].walk.path[2]", "past the end of its funnel stage")


# -- the report: re-derived or consistency only, never silently -------------------------------


def test_every_parameter_is_reported(lopsided, eps_draw, seeded_draw):
    for c in (lopsided, eps_draw, seeded_draw):
        r = checker.check(c)
        for rep in r.params:
            assert set(checker.PARAM_FIELDS) <= set(rep), rep
            assert {"s", "t", "verdict", "decisions"} <= set(rep)
            for text in rep.values():
                assert text.startswith(("re-derived", "consistency only", "not used")), text
            assert rep["reading"].startswith("consistency only")
            assert rep["arrival"].startswith("re-derived")
            assert rep["decisions"].startswith("consistency only")
    r = checker.check(lopsided)
    assert r.params[0]["unit"].startswith("re-derived")
    assert r.params[0]["first"].startswith("re-derived")
    assert checker.check(eps_draw).params[0]["eps"].startswith("re-derived")
    assert checker.check(seeded_draw).params[0]["seed"].startswith("re-derived")


def test_verify_prints_what_is_consistency_only(tmp_path, capsys, lopsided):
    p = tmp_path / "c.json"
    p.write_text(json.dumps(lopsided))
    assert main(["verify", str(p)]) == 0
    out = capsys.readouterr().out
    assert "(re-derived)" not in out
    assert "reading: consistency only" in out and "unit: re-derived" in out
    assert main(["verify", str(p), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["verdicts"][0]["basis"]["arrival"].startswith("re-derived")


# -- defaults and the stage records' own rules -------------------------------------------------


def test_missing_parameters_take_the_pipelines_defaults(lopsided):
    # unit 1, first right, max_moves 200: the walk of lopsided-funnel
    # (arrival has no default: the two rules walk differently, test_arrival_rederived_and_required)
    for key in ("unit", "first", "max_moves", "eps", "seed"):
        c = copy.deepcopy(lopsided)
        _params(c).pop(key, None)
        r = checker.check(c)
        assert r.valid, (key, r.failing_step)
    for key in ("strategy", "reading"):
        c = copy.deepcopy(lopsided)
        del _params(c)[key]
        _rejected(c, f"claims[0].params.{key}")


def test_seed_true_is_not_a_seed(seeded_draw):
    c = copy.deepcopy(seeded_draw)
    _params(c)["seed"] = True
    _rejected(c, "claims[0].params.seed")


def _stage_move(cert):
    return next(m for m in _walk(cert)["moves"] if m["stage"])


@pytest.mark.parametrize("change, needle", [
    ({"funnel": -1}, "stage.funnel"),
    ({"funnel": 1}, "funnels start in order"),
    ({"index": 0}, "stage.index"),
    ({"index": checker.MAX_STAGE + 1}, "stage.index"),
    ({"index": 2}, "must directly follow"),
    ({"resume": True}, "resumed stage"),
    ({"side": "left"}, "stage.side"),
])
def test_a_tampered_stage_record_is_rejected(lopsided, change, needle):
    c = copy.deepcopy(lopsided)
    _stage_move(c)["stage"].update(change)
    _rejected(c, "claims[0].walk.moves[0]", needle)


def test_a_stage_record_that_is_not_an_object(lopsided):
    for bad in ("stage 1", {"funnel": 0, "index": 1, "side": "right"},
                {"funnel": "0", "index": 1, "side": "right", "resume": False}):
        c = copy.deepcopy(lopsided)
        _stage_move(c)["stage"] = bad
        _rejected(c, "claims[0].walk.moves[0]")


def test_funnel_draws_follow_the_parameters():
    det = checker.Params("deterministic", "oracle", Fraction(1), None, "left", None, 200, None)
    ms, sides, why = checker.funnel_draws(det, 3)
    assert ms == [1, 1, 1] and sides == ["left"] * 3 and why == "params.first"
    eps = checker.Params("randomized", "oracle", Fraction(1), Fraction(1, 2), "right", None, 200,
                         None)
    ms, sides, _ = checker.funnel_draws(eps, 2)
    lo, hi = checker.enclosure(ms[0], 60)
    assert abs(lo - Fraction(14142135623730950488, 10**19)) < Fraction(1, 10**18)
    assert lo * lo < 2 < hi * hi and sides == ["right", "right"]
    seeded = checker.Params("randomized", "oracle", Fraction(1), None, "right", None, 200, None)
    ms, sides, why = checker.funnel_draws(seeded, 2)
    assert (ms, sides) == ([m for m, _ in checker.seeded_draws(0, 2)],
                           ["right" if x else "left" for _, x in checker.seeded_draws(0, 2)])
    assert why == "the seed's coin"


def test_two_to_a_rational_power():
    for eps, want in ((Fraction(0), Fraction(1)), (Fraction(5, 2), None), (Fraction(3, 4), None)):
        got = checker.two_to(eps)
        lo, hi = checker.enclosure(got, 80)
        x = (lo + hi) / 2
        # x^(den) = 2^(num), to 20 digits
        assert abs(x ** eps.denominator - 2 ** eps.numerator) < Fraction(1, 10**15)
        if want is not None:
            assert got == want


def test_a_crossing_is_no_length_stop():
    c = _cert("funnel", ("det-ratio-9",), claims.WalkParams())
    w = _walk(c)
    i = next(i for i, n in enumerate(w["path"]) if n["at"] == "cross")
    w["moves"][i - 1]["reason"] = "length"
    _rejected(c, f"claims[0].walk.moves[{i - 1}].reason", "no crossing")
