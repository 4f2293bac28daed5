"""The certified expectation of ``rand-ratio-5.33`` in a certificate, re-verified by the
independent checker (docs/certificates.md, "The certified expectation").

The T-funnel of ``proofs/instances/rand-ratio-5.33-t-funnel-small`` (the bundled ``t-funnel``:
``E[R] ≈ 15.2807 > 1 + 3/ln 2``, refuted) certifies and verifies, and so does a street with no
funnel (``E[R] = 1`` exactly, holds); each named mutation — a box removed, a box probability
changed, a stated lower end raised, a construction length changed, a coin flipped, the verdict
flipped, and more — is rejected with its failing step named.
"""

import copy
import json
from fractions import Fraction
from importlib import resources

import pytest
from test_checker import check_alone

from exactstreet import checker, claims, registry
from exactstreet.certificates import certificate as certificates
from exactstreet.streets import examples, formats

RAND = "rand-ratio-5.33"


def _certify(name):
    street = formats.parse_json(examples.load(name)).street()
    p = claims.WalkParams(strategy="randomized")
    d = registry.decide(street, RAND, p)
    return json.loads(certificates.dumps(certificates.certificate_for(street, [(RAND, p, d)])))


@pytest.fixture(scope="module")
def tfunnel():
    return _certify("t-funnel")


@pytest.fixture(scope="module")
def lturn():
    return _certify("l-turn")


def _ex(cert):
    return cert["claims"][0]["expectation"]


def _rejected(cert, *needles):
    r = checker.check(cert)
    assert not r.valid, "the mutated certificate was accepted"
    for n in needles:
        assert n in r.failing_step, r.failing_step
    return r.failing_step


def _piece_with_stage(cert):
    """The index of a piece whose walk has a funnel stage move, and that move."""
    for k, p in enumerate(_ex(cert)["pieces"]):
        for i, m in enumerate(p.get("walk", {}).get("moves", [])):
            if m["stage"] is not None:
                return k, i
    raise AssertionError("no funnel stage in the certificate")


# -- the unmutated certificates ---------------------------------------------------------------


def test_tfunnel_certifies_and_verifies(tfunnel):
    r = checker.check(tfunnel)
    assert r.valid, r.failing_step
    assert r.verdicts == [(RAND, "refuted")]
    lo, hi, leaves = r.expectations[0]
    # the checker's own enclosure holds the pipeline's figure E = 15.2807...
    assert lo <= Fraction("15.2807178") <= hi and lo > 5
    assert leaves >= len(_ex(tfunnel)["pieces"])
    e = _ex(tfunnel)
    # the pipeline's own subdivision, whatever its piece count (16 since the rational rule)
    assert len(e["pieces"]) >= 2 and {p["kind"] for p in e["pieces"]} == {"taylor"}
    assert {tuple(p["coins"]) for p in e["pieces"]} == {(0,), (1,)}


def test_committed_instance_is_the_bundled_tfunnel():
    root = resources.files("exactstreet").joinpath("..")
    inst = json.loads(root.joinpath("proofs/instances/rand-ratio-5.33-t-funnel-small.json")
                      .read_text())
    bundled = json.loads(examples.load("t-funnel"))
    assert [[str(x), str(y)] for x, y in inst["vertices"]] == \
        [[str(x), str(y)] for x, y in bundled["vertices"]]


def test_no_funnel_street_holds_exactly(lturn):
    r = checker.check(lturn)
    assert r.valid, r.failing_step
    assert r.verdicts == [(RAND, "holds")]
    (piece,) = _ex(lturn)["pieces"]
    assert piece["kind"] == "exact" and piece["coins"] == [] and piece["lo"] == piece["hi"] == "1"
    lo, hi, _ = r.expectations[0]
    assert lo <= 1 <= hi and hi - lo < Fraction(1, 2**60)


def test_schema_validates_the_expectation_certificate(tfunnel, lturn):
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(resources.files("exactstreet.certificates").joinpath(
        "schemas/certificate-1.schema.json").read_text())
    for cert in (tfunnel, lturn):
        jsonschema.validate(cert, schema)
    bad = copy.deepcopy(tfunnel)
    _ex(bad)["pieces"][0]["coins"] = [2]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)


def test_refuted_from_lower_ends_only(tfunnel):
    # boxes left without a walk (kind undecided, no upper end) count R >= 1: the coin-0 boxes
    # (R = 1 there) add nothing to lose, so the refutation stands on the lower ends alone
    c = copy.deepcopy(tfunnel)
    e = _ex(c)
    for p in e["pieces"]:
        if p["coins"] == [0]:
            p["kind"], p["hi"] = "undecided", None
            del p["walk"]
    e["enclosure"][1] = None
    c["claims"][0]["verdict"]["figures"]["enclosure_hi"] = "inf"
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [(RAND, "refuted")] and r.expectations[0][1] is None


def test_unbounded_piece_makes_holds_impossible(lturn):
    c = copy.deepcopy(lturn)
    e = _ex(c)
    (p,) = e["pieces"]
    p["kind"], p["hi"] = "undecided", None
    del p["walk"]
    e["enclosure"][1] = None
    c["claims"][0]["verdict"]["figures"].pop("enclosure_hi", None)
    _rejected(c, "claims[0].verdict.status", "cannot confirm")


def test_checker_alone_verifies_it(tmp_path, tfunnel):
    # checker.py alone in a fresh interpreter (python -I): no exactstreet, gmpy2, flint
    assert check_alone(tmp_path, tfunnel) == "True [('rand-ratio-5.33', 'refuted')] []"


# -- the checker's own numbers ------------------------------------------------------------------


def test_ln_and_probability_enclosures():
    import math

    for x in (Fraction(1), Fraction(17, 16), Fraction(3, 2), Fraction(2)):
        lo, hi = checker.ln_enclosure(x, 60)
        assert lo <= Fraction(math.log(x)) + Fraction(1, 2**50)
        assert Fraction(math.log(x)) - Fraction(1, 2**50) <= hi and hi - lo < Fraction(1, 2**58)
    lo, hi = checker.box_probability((1,), [(Fraction(1), Fraction(2))])
    assert lo <= Fraction(1, 2) <= hi and hi - lo < Fraction(1, 2**70)
    assert [int(checker.stage_length(i)) for i in range(1, 5)] == [1, 3, 6, 12]


# -- mutations: each rejected with its failing step named ---------------------------------------


def test_mutation_box_removed(tfunnel):
    c = copy.deepcopy(tfunnel)
    del _ex(c)["pieces"][3]
    _rejected(c, "expectation.pieces", "do not tile")


def test_mutation_box_interval_moved(tfunnel):
    c = copy.deepcopy(tfunnel)
    _ex(c)["pieces"][0]["m"][0][1] = "5/4"  # now overlaps its neighbour
    _rejected(c, "expectation.pieces", "do not tile")


def test_mutation_box_probability_changed(tfunnel):
    c = copy.deepcopy(tfunnel)
    pr = _ex(c)["pieces"][2]["probability"]
    _ex(c)["pieces"][2]["probability"] = [str(Fraction(x) * Fraction(11, 10)) for x in pr]
    _rejected(c, "expectation.pieces[2].probability", "disagrees with the checker's")


def test_mutation_enclosure_lower_end_raised(tfunnel):
    c = copy.deepcopy(tfunnel)
    e = _ex(c)
    e["enclosure"][0] = str(Fraction(e["enclosure"][0]) + Fraction(1, 10**6))
    _rejected(c, "expectation.enclosure", "not the sum")


def test_mutation_piece_lower_end_raised(tfunnel):
    # raised above what the checker can enclose, with the sums kept consistent
    c = copy.deepcopy(tfunnel)
    e = _ex(c)
    p = e["pieces"][9]
    delta = 2 * Fraction(p["hi"]) + 1
    for key in ("lo", "hi"):
        p[key] = str(Fraction(p[key]) + delta)
    e["enclosure"] = [str(Fraction(x) + delta) for x in e["enclosure"]]
    c["claims"][0]["verdict"]["figures"] = {}
    _rejected(c, "expectation.pieces[9].lo", "does not meet the checker's")


def test_mutation_construction_length_changed(tfunnel):
    # the stage index sets the step length a_i u m_k: stage 1 written as stage 2
    c = copy.deepcopy(tfunnel)
    k, i = _piece_with_stage(c)
    _ex(c)["pieces"][k]["walk"]["moves"][i]["stage"]["index"] = 2
    _rejected(c, f"expectation.pieces[{k}].walk.moves[{i}].stage.index", "must directly follow")


def test_mutation_unit_changed(tfunnel):
    # every stage length a_i u m_k changes with u: the rebuilt path no longer matches
    c = copy.deepcopy(tfunnel)
    _ex(c)["unit"] = "3/2"
    c["claims"][0]["params"]["unit"] = "3/2"
    _rejected(c, "expectation.pieces[")


def test_mutation_coin_flipped(tfunnel):
    c = copy.deepcopy(tfunnel)
    p = _ex(c)["pieces"][0]
    p["coins"][0] = 1 - p["coins"][0]
    _rejected(c, "expectation.pieces", "do not tile")


def test_mutation_every_coin_flipped(tfunnel):
    # the tiling survives; the stages' sides no longer follow the coins
    c = copy.deepcopy(tfunnel)
    for p in _ex(c)["pieces"]:
        p["coins"] = [1 - x for x in p["coins"]]
    _rejected(c, "stage.side", "puts its odd stages")


def test_mutation_verdict_flipped(tfunnel, lturn):
    c = copy.deepcopy(tfunnel)
    c["claims"][0]["verdict"]["status"] = "holds"
    _rejected(c, "claims[0].verdict.status", "stated holds, re-derived refuted")
    c = copy.deepcopy(lturn)
    c["claims"][0]["verdict"]["status"] = "refuted"
    _rejected(c, "claims[0].verdict.status", "stated refuted, re-derived holds")


def test_mutation_approx_moved(tfunnel):
    c = copy.deepcopy(tfunnel)
    k, i = next((k, i) for k, p in enumerate(_ex(c)["pieces"])
                for i, n in enumerate(p["walk"]["path"]) if "approx" in n)
    node = _ex(c)["pieces"][k]["walk"]["path"][i]
    node["approx"][0] = str(Fraction(node["approx"][0]) + Fraction(1, 1000))
    _rejected(c, f"expectation.pieces[{k}].walk.path[{i}].approx[0]", "box centre")


def test_mutation_event_line_dropped(tfunnel):
    c = copy.deepcopy(tfunnel)
    for k, p in enumerate(_ex(c)["pieces"]):
        for i, m in enumerate(p["walk"]["moves"]):
            for j, ev in enumerate(m["events"]):
                if ev["line"] is not None:
                    ev["line"][1] = ["5", "1/2"]
                    _rejected(c, f"expectation.pieces[{k}].walk.moves[{i}].events[{j}]")
                    return
    raise AssertionError("no event with a line")


def test_mutation_shortest_path_detour(tfunnel):
    c = copy.deepcopy(tfunnel)
    sp = _ex(c)["shortest"]["vertices"]
    sp.insert(1, 8)
    _rejected(c, "expectation.shortest")


def test_mutation_missing_expectation(tfunnel):
    c = copy.deepcopy(tfunnel)
    del c["claims"][0]["expectation"]
    _rejected(c, "claims[0].expectation", "needs its expectation")
