"""``exactstreet verify CERT [--json]``: exit 0 valid, 1 invalid (failing step named), 2
unreadable; no traceback."""

import copy
import json
from pathlib import Path

import pytest

from exactstreet import claims, registry
from exactstreet.certificates import certificate as certificates
from exactstreet.cli import main
from exactstreet.streets import examples, formats


@pytest.fixture(scope="module")
def cert():
    street = formats.parse_json(examples.load("l-turn")).street()
    ids = ("det-ratio-9", "terminates")
    return json.loads(certificates.dumps(certificates.certificate_for(
        street, [(c, claims.WalkParams(), registry.decide(street, c)) for c in ids])))


def _write(tmp_path, obj, name="c.json"):
    p = tmp_path / name
    p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(p)


def test_valid(tmp_path, capsys, cert):
    path = _write(tmp_path, cert)
    assert main(["verify", path]) == 0
    out, err = capsys.readouterr()
    assert "valid" in out and "det-ratio-9: holds" in out and err == ""


def test_valid_json(tmp_path, capsys, cert):
    assert main(["verify", _write(tmp_path, cert), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["valid"] is True and obj["failing_step"] is None
    assert [{k: v[k] for k in ("claim", "status")} for v in obj["verdicts"]] == \
        [{"claim": "det-ratio-9", "status": "holds"}, {"claim": "terminates", "status": "holds"}]
    for v in obj["verdicts"]:  # what each verdict rests on: re-derived or consistency only
        assert v["basis"]["reading"].startswith("consistency only")
        assert v["basis"]["s"].startswith("re-derived")


def test_invalid_names_the_step(tmp_path, capsys, cert):
    bad = copy.deepcopy(cert)
    bad["claims"][0]["verdict"]["status"] = "refuted"
    assert main(["verify", _write(tmp_path, bad)]) == 1
    out, err = capsys.readouterr()
    assert "claims[0].verdict.status: stated refuted, re-derived holds" in err
    assert "Traceback" not in err
    assert main(["verify", _write(tmp_path, bad), "--json"]) == 1
    obj = json.loads(capsys.readouterr().out)
    assert obj["valid"] is False and obj["failing_step"].startswith("claims[0].verdict")


def test_wrong_version_is_invalid(tmp_path, capsys, cert):
    bad = {**cert, "version": 2}
    assert main(["verify", _write(tmp_path, bad)]) == 1
    assert "version" in capsys.readouterr().err


@pytest.mark.parametrize("content", ["", "{\"format\": ", "\u00ff not json", "[1, 2.5]"])
def test_unreadable(tmp_path, capsys, content):
    assert main(["verify", _write(tmp_path, content)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("exactstreet: error:") and "Traceback" not in err


def test_truncated(tmp_path, capsys, cert):
    text = json.dumps(cert)
    assert main(["verify", _write(tmp_path, text[: len(text) // 2])]) == 2
    assert "not a readable certificate" in capsys.readouterr().err


def test_missing_file_json(tmp_path, capsys):
    assert main(["verify", str(tmp_path / "nope.json"), "--json"]) == 2
    out, err = capsys.readouterr()
    assert json.loads(out)["valid"] is False and "file not found" in err


def test_not_utf8(tmp_path, capsys):
    p = tmp_path / "b.json"
    p.write_bytes(b"\xff\xfe\x00")
    assert main(["verify", str(p)]) == 2
    assert "UTF-8" in capsys.readouterr().err


def test_a_repeated_key_is_unreadable(tmp_path, capsys, cert):
    # json keeps the last of two values silently: the certificate would say what its reader
    # picks, so it is refused (exit 2) naming the key and its object
    text = json.dumps(cert)
    assert text.endswith("}")
    assert main(["verify", _write(tmp_path, text[:-1] + ', "version": 1}')]) == 2
    err = capsys.readouterr().err
    assert "the key 'version' appears twice in the top-level object" in err
    inner = json.dumps({**cert, "instance": {**cert["instance"]}}).replace(
        '"instance": {', '"instance": {"s": 0, ', 1)
    assert main(["verify", _write(tmp_path, inner)]) == 2
    assert "instance.s: the key 's' appears twice" in capsys.readouterr().err


def test_a_repeated_key_is_refused_by_the_checker_and_the_loader(tmp_path, capsys):
    # {"version": 1, ..., "version": 2}: json's last-one-wins would let the two readers differ
    from exactstreet import checker
    from exactstreet.certificates.certificate import load_certificate
    from exactstreet.errors import InputError

    src = (Path(__file__).parents[1] / "proofs" / "certificates"
           / "det-ratio-9-t-funnel-small.cert.json")
    text = src.read_text()
    twice = text.replace('"format":', '"format": "x", "format":', 1)
    with pytest.raises(ValueError, match="'format' appears twice"):
        checker.loads(twice)
    bad = tmp_path / "twice.cert.json"
    bad.write_text(twice)
    with pytest.raises(InputError, match="format"):
        load_certificate(str(bad))
    assert main(["verify", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "twice" in err and "Traceback" not in err
    assert checker.check(checker.loads(text)).valid
