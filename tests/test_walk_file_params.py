"""An instance file carries the walk parameters it was found with (its optional ``walk``
object, docs/format.md), so a saved counterexample reproduces its refutation as it stands:
``walk`` and ``certify`` use them for every option not given, an explicit option overrides the
file and the output says so.

Issue 16: a counterexample saved by ``search`` said ``holds`` under ``exactstreet walk`` (unit
1) while its certificate's unit 31 refutes it.
"""

import json
from fractions import Fraction

import pytest

from exactstreet import checker
from exactstreet.cli import main
from exactstreet.search import RunStore, Task, evaluate_batch
from exactstreet.streets import examples

#: seed 0, candidate 2 of det-ratio-9 refutes it (tests/test_search.py)
CX_INDEX = 2
FAST = {"climb_steps": 3, "minimise_budget": 25}


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A counterexample written by the search's store, as ``search`` writes it."""
    d = tmp_path_factory.mktemp("run")
    r = evaluate_batch(Task("det-ratio-9", 0, (CX_INDEX,), **FAST))[0]
    assert r["status"] == "refuted"
    st = RunStore(d)
    st.create({"claim": "det-ratio-9", "seed": 0})
    (path,) = st.record([CX_INDEX], [r])
    return path, r["counterexample"]["certificate"]


def _walk_json(capsys, *argv):
    code = main(["walk", *argv, "--json"])
    return code, json.loads(capsys.readouterr().out)


def _det_ratio(obj):
    return next(c for c in obj["claims"] if c["claim"] == "det-ratio-9")


def test_the_saved_instance_carries_the_certificates_parameters(saved):
    path, cert = saved
    data = json.loads(open(path).read())
    params = cert["claims"][0]["params"]
    assert data["walk"]["claim"] == "det-ratio-9"
    for k in ("strategy", "reading", "first", "max_moves", "seed"):
        assert data["walk"][k] == params[k]
    assert Fraction(data["walk"]["unit"]) == Fraction(str(params["unit"]))


def test_walk_on_a_saved_counterexample_reproduces_the_refutation(saved, capsys):
    path, cert = saved
    code, obj = _walk_json(capsys, path)
    assert _det_ratio(obj)["status"] == "refuted", _det_ratio(obj)
    assert code == 1
    # the same walk as the certificate's: same ratio, same unit
    figure = cert["claims"][0]["verdict"]["figures"]["ratio"]
    assert abs(Fraction(obj["ratio"]["decimal"]) - Fraction(figure)) < Fraction(1, 10**12)
    assert "unit" in obj["walk_params_from_file"]["from_file"] or \
        Fraction(str(cert["claims"][0]["params"]["unit"])) == 1
    assert checker.check(cert).verdicts == [("det-ratio-9", "refuted")]


@pytest.mark.slow  # ~30 s of CPU: the unit-1 walk of this search street is long
def test_without_its_walk_the_saved_counterexample_does_not_refute(saved, capsys, tmp_path):
    # the issue as it was: the same vertices at the default unit 1 hold (so the test above
    # depends on the saved walk parameters)
    path, _ = saved
    data = json.loads(open(path).read())
    del data["walk"]
    p = tmp_path / "bare.json"
    p.write_text(json.dumps(data))
    code, obj = _walk_json(capsys, str(p))
    assert _det_ratio(obj)["status"] == "holds" and code == 0


def _lopsided(tmp_path, walk):
    data = json.loads(examples.load("lopsided-funnel"))
    data["walk"] = walk
    p = tmp_path / "lf.json"
    p.write_text(json.dumps(data))
    return str(p)


def test_walk_uses_the_files_unit_and_says_so(tmp_path, capsys):
    # lopsided-funnel: det-ratio-9 holds at unit 1 and is refuted at unit 64 (ratio 10.17)
    path = _lopsided(tmp_path, {"strategy": "deterministic", "unit": "64", "claim": "det-ratio-9"})
    code, obj = _walk_json(capsys, path)
    assert code == 1 and _det_ratio(obj)["status"] == "refuted"
    assert obj["ratio"]["decimal"].startswith("10.17")
    assert obj["walk_params_from_file"]["from_file"] == ["strategy", "unit"]
    assert main(["walk", path]) == 1
    out = capsys.readouterr().out
    assert out.startswith("walk parameters from the file: strategy deterministic, unit 64")


def test_an_explicit_option_overrides_the_file_and_says_so(tmp_path, capsys):
    path = _lopsided(tmp_path, {"unit": 64})
    code, obj = _walk_json(capsys, path, "--unit", "1")
    assert code == 0 and _det_ratio(obj)["status"] == "holds"
    assert obj["walk_params_from_file"]["overridden"] == ["unit"]
    main(["walk", path, "--unit", "1"])
    assert "overridden on the command line: --unit" in capsys.readouterr().out


def test_a_changed_strategy_drops_the_files_draw(tmp_path, capsys):
    path = _lopsided(tmp_path, {"strategy": "randomized", "seed": 5})
    code, obj = _walk_json(capsys, path, "--strategy", "deterministic")
    assert code in (0, 1) and obj["strategy"] == "deterministic"
    assert "seed" in obj["walk_params_from_file"]["overridden"]
    code, obj = _walk_json(capsys, path, "--eps", "1/2")
    assert obj["strategy"] == "randomized" and "seed" in obj["walk_params_from_file"]["overridden"]


def test_without_walk_the_defaults(tmp_path, capsys):
    data = json.loads(examples.load("lopsided-funnel"))
    p = tmp_path / "plain.json"
    p.write_text(json.dumps(data))
    code, obj = _walk_json(capsys, str(p))
    assert code == 0 and obj["unit"] == "1"
    assert obj["walk_params_from_file"] == {"from_file": [], "overridden": [], "unused": []}


@pytest.mark.parametrize("walk, needle", [
    ({"step": 2}, "walk.step"),
    ({"unit": 6.5}, "walk.unit"),
    ({"max_moves": "9"}, "walk.max_moves"),
    ({"first": 1}, "walk.first"),
    (["unit", 64], "walk"),
])
def test_a_bad_walk_object_is_refused_naming_the_field(tmp_path, capsys, walk, needle):
    path = _lopsided(tmp_path, walk)
    assert main(["walk", path]) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err


def test_walk_takes_the_files_arrival_rule(tmp_path, capsys):
    path = _lopsided(tmp_path, {"unit": "1", "arrival": "restart"})
    code, obj = _walk_json(capsys, path)
    assert obj["walk_params_from_file"]["from_file"] == ["unit", "arrival"]
    assert obj["walk_params_from_file"]["unused"] == []
    assert obj["arrival"] == "restart"


def test_a_key_this_command_has_no_option_for_is_reported(tmp_path):
    import argparse

    from exactstreet.cli.common import load_input
    from exactstreet.cli.walkfile import apply_file_walk

    inp = load_input(_lopsided(tmp_path, {"unit": "1", "arrival": "rules"}))
    used = apply_file_walk(argparse.Namespace(unit=None), inp, {"unit": "1"})
    assert used == {"from_file": ["unit"], "overridden": [], "unused": ["arrival"]}


def test_certify_uses_the_files_walk(tmp_path, capsys):
    path = _lopsided(tmp_path, {"strategy": "deterministic", "unit": "64"})
    out = tmp_path / "c.cert.json"
    assert main(["certify", path, "-o", str(out), "--no-report",
                 "--skip", "rand-ratio-5.33"]) == 0
    assert "walk parameters from the file: strategy deterministic, unit 64" in \
        capsys.readouterr().out
    cert = json.loads(out.read_text())
    r = checker.check(cert)
    assert r.valid, r.failing_step
    assert ("det-ratio-9", "refuted") in r.verdicts
    assert {str(e["params"]["unit"]) for e in cert["claims"]} == {"64"}
