"""Building, writing and reading certificates (the checker's side is tests/test_checker.py)."""

import json
import os
from importlib import resources

import pytest

from exactstreet import checker, registry
from exactstreet.certificates import certificate as certificates
from exactstreet.claims import Decision, Verdict, WalkParams
from exactstreet.errors import InputError
from exactstreet.streets import examples, formats


@pytest.fixture(scope="module")
def funnel_street():
    return formats.parse_json(examples.load("funnel")).street()


@pytest.fixture(scope="module")
def funnel_cert(funnel_street):
    d = registry.decide(funnel_street, "det-ratio-9")
    return certificates.certificate_for(funnel_street, [("det-ratio-9", WalkParams(), d)],
                                        extra={"by": "test"})


def test_layout(funnel_cert, funnel_street):
    c = funnel_cert
    assert c["format"] == "exactstreet-certificate" and c["version"] == certificates.CERT_VERSION
    data = json.loads(examples.load("funnel"))
    assert c["instance"]["s"] == data["s"] and c["instance"]["t"] == data["t"]
    assert [[str(x), str(y)] for x, y in data["vertices"]] == c["instance"]["vertices"]
    (entry,) = c["claims"]
    assert entry["claim"] == "det-ratio-9" and entry["verdict"]["status"] == "holds"
    assert entry["params"]["strategy"] == "deterministic"
    w = entry["walk"]
    assert w["path"][0] == {"at": "vertex", "vertex": data["s"]}
    assert w["path"][-1]["at"] == "vertex" and w["path"][-1]["vertex"] == data["t"]
    assert len(w["moves"]) == len(w["path"]) - 1
    assert {n["at"] for n in w["path"]} == {"vertex", "step", "cross"}
    assert c["extra"] == {"by": "test"}


def test_no_float_anywhere(funnel_cert):
    def walk(o):
        assert not isinstance(o, float)
        if isinstance(o, dict):
            for v in o.values():
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)
    walk(funnel_cert)
    with pytest.raises(TypeError):
        certificates.dumps({"x": 0.5})


def test_enclosures_strictly_contain_the_figures(funnel_cert):
    from fractions import Fraction

    w = funnel_cert["claims"][0]["walk"]
    fig = funnel_cert["claims"][0]["verdict"]["figures"]
    for enc, key in ((w["length"], "path_length"), (w["ratio"], "ratio"),
                     (w["shortest"]["length"], "shortest_length")):
        lo, hi = map(Fraction, enc)
        assert lo < hi and hi - lo < Fraction(1, 2**60)
        assert abs(Fraction(fig[key]) - lo) < Fraction(1, 10**14)


def test_write_and_load_round_trip(tmp_path, funnel_cert):
    path = tmp_path / "c.json"
    certificates.write_certificate(path, funnel_cert)
    assert certificates.load_certificate(path) == json.loads(json.dumps(funnel_cert))
    assert checker.check_file(path).valid
    assert [p.name for p in tmp_path.iterdir()] == ["c.json"]  # no temporary file left


def test_write_is_atomic(tmp_path, funnel_cert):
    path = tmp_path / "c.json"
    path.write_text("old")
    with pytest.raises(TypeError):
        certificates.write_certificate(path, {**funnel_cert, "extra": 1.5})
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["c.json"]


@pytest.mark.parametrize("text, field", [
    ("{", "file"),
    ('{"format": "exactstreet-certificate", "version": 1.0}', "file"),
    ("[]", "$"),
    ('{"format": "other", "version": 1}', "format"),
    ('{"format": "exactstreet-certificate", "version": 7}', "version"),
    ('{"format": "exactstreet-certificate", "version": 1, "claims": []}', "instance"),
])
def test_load_names_the_field(tmp_path, text, field):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(InputError) as e:
        certificates.load_certificate(path)
    assert e.value.field == field


def test_load_missing_file(tmp_path):
    with pytest.raises(InputError) as e:
        certificates.load_certificate(tmp_path / "none.json")
    assert e.value.field == "file"


def test_uncheckable_claims_are_refused(funnel_street):
    v = Verdict("street-check", "holds", "both say street")
    with pytest.raises(InputError) as e:
        certificates.certificate_for(funnel_street,
                                     [("street-check", WalkParams(), Decision(v))])
    assert e.value.field == "claim"
    # an undecided verdict asserts nothing: it is written without a walk, and checks
    u = Verdict("lemma-angle", "undecided", "not decided on a single walk yet")
    c = certificates.certificate_for(funnel_street, [("lemma-angle", WalkParams(),
                                                      Decision(u))])
    r = checker.check(json.loads(certificates.dumps(c)))
    assert r.valid and r.verdicts == [("lemma-angle", "undecided")]


def test_claim_and_verdict_must_agree(funnel_street):
    d = registry.decide(funnel_street, "terminates")
    with pytest.raises(InputError):
        certificates.certificate_for(funnel_street, [("det-ratio-9", WalkParams(), d)])


def test_effective_params_follow_decide():
    p = WalkParams(strategy="randomized", reading="scan")
    assert certificates.effective_params("det-ratio-9", p).strategy == "deterministic"
    assert certificates.effective_params("update-rules", p).reading == "oracle"
    assert certificates.effective_params("identify-adjacent", p).reading == "adjacent"


def test_schema_validates_real_certificates(funnel_cert):
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(resources.files("exactstreet.certificates").joinpath(
        "schemas/certificate-1.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(json.loads(certificates.dumps(funnel_cert)), schema)
    bad = json.loads(certificates.dumps(funnel_cert))
    bad["claims"][0]["walk"]["path"][1]["at"] = "teleport"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
