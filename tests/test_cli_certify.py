"""``exactstreet certify``: every claim decided with both strategies, a certificate the
independent checker accepts, the report beside it naming the certificate's digest, the bundled
example when no FILE is given, and bad input (exit 2, one line, nothing written).

``--skip rand-ratio-5.33`` keeps these tests fast: the certified expectation is the subject of
its own tests (it is recorded ``undecided``, "skipped", here, so those runs exit 3).

Exit codes (docs/cli.md): 0 every claim holds, 1 a claim refuted or not a street, 3 a claim
undecided (the reason on standard error), 2 bad input.
"""

import contextlib
import hashlib
import io
import json
import os

import pytest

from exactstreet import checker, claims
from exactstreet.cli import main

FAST = ["--skip", "rand-ratio-5.33"]


def _run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["certify", *argv])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def funnel(tmp_path_factory):
    d = tmp_path_factory.mktemp("certify")
    cert = d / "funnel.cert.json"
    code, out, err = _run("funnel", "-o", str(cert), *FAST)
    return code, out, err, cert, d


def test_funnel_writes_certificate_and_report(funnel):
    code, out, err, cert, d = funnel
    # only the skipped claim is undecided: exit 3, and its reason in full on stderr
    assert code == 3, err
    assert err == ("exactstreet: undecided: rand-ratio-5.33 (randomized): not decided: skipped "
                   "(--skip)\n")
    report = d / "funnel.report.html"
    assert sorted(p.name for p in d.iterdir()) == ["funnel.cert.json", "funnel.report.html"]
    lines = out.splitlines()
    assert lines[0] == "funnel: 9 vertices, s = 0, t = 5"
    assert lines[-2:] == [f"certificate written to {cert}", f"report written to {report}"]
    table = {ln.split()[0]: ln.split()[1:] for ln in lines[2:-2]}
    # every claim id appears, with the strategies it is decided for
    assert set(claims.CLAIMS) | {"rand-ratio-5.33-draw"} == set(table)
    assert table["det-ratio-9"][0] == "holds" and table["det-ratio-9"][-1] == "-"
    assert table["rand-ratio-5.33"] == ["-", "undecided"]
    assert table["terminates"] == ["holds", "holds"]
    # the independent checker re-derives every certified verdict
    result = checker.check_file(cert)
    assert result.valid, result.failing_step
    assert ("det-ratio-9", "holds") in result.verdicts
    assert ("rand-ratio-5.33-draw", "holds") in result.verdicts
    # the report names the certificate (relative to itself) and its exact digest
    page = report.read_text(encoding="utf-8")
    digest = hashlib.sha256(cert.read_bytes()).hexdigest()
    assert f'<code id="certificate-sha256">{digest}</code>' in page
    assert '<code id="certificate-path">funnel.cert.json</code>' in page
    assert '<svg id="street"' in page and '<table id="claims">' in page


def test_certificate_holds_only_what_the_checker_rederives(funnel):
    cert = json.loads(funnel[3].read_text(encoding="utf-8"))
    from exactstreet.certificates.certificate import CERTIFIABLE

    entries = cert["claims"]
    assert {e["claim"] for e in entries} <= set(CERTIFIABLE)
    assert {(e["claim"], e["params"]["strategy"]) for e in entries if "walk" in e} >= {
        ("det-ratio-9", "deterministic"), ("terminates", "randomized"),
        ("rand-ratio-5.33-draw", "randomized")}
    assert cert["extra"]["source"] == "example funnel"


def test_no_file_runs_the_bundled_example(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run("--strategy", "deterministic", *FAST)
    assert code == 0, err  # all decided; the refutation of det-ratio-9 is in the certificate
    from exactstreet.streets.examples import DEFAULT

    written = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*")
                     if p.is_file())
    assert written == [f"exactstreet-out/{DEFAULT}.cert.json",
                       f"exactstreet-out/{DEFAULT}.report.html"]
    assert out.splitlines()[-1] == f"report written to exactstreet-out/{DEFAULT}.report.html"


def test_json_and_no_report(tmp_path):
    cert = tmp_path / "c.json"
    code, out, err = _run("zigzag", "-o", str(cert), "--no-report", "--json",
                          "--strategy", "randomized", "--eps", "1/2", "--first", "left", *FAST)
    assert code == 3, err
    obj = json.loads(out)
    assert obj["valid"] is True and obj["report"] is None
    assert obj["certificate"] == str(cert)
    assert obj["certificate_sha256"] == hashlib.sha256(cert.read_bytes()).hexdigest()
    assert [p.name for p in tmp_path.iterdir()] == ["c.json"]
    by = {(v["claim"], v["strategy"]): v for v in obj["verdicts"]}
    assert by[("street-check", None)]["status"] == "holds"
    assert by[("rand-ratio-5.33", "randomized")]["detail"] == "not decided: skipped (--skip)"
    assert by[("terminates", "randomized")]["certified"] is True
    assert by[("memoryless", "randomized")]["certified"] is False
    assert ("det-ratio-9", "randomized") not in by
    params = {e["claim"]: e["params"] for e in json.loads(cert.read_text())["claims"]}
    assert params["terminates"]["eps"] == "1/2" and params["terminates"]["first"] == "left"
    assert checker.check_file(cert).valid


def test_not_a_street_is_a_finding(tmp_path):
    cert = tmp_path / "l.cert.json"
    code, out, err = _run("l-pocket", "-o", str(cert), "--strategy", "deterministic", *FAST)
    assert code == 1, err  # not a street: as check and walk
    table = {ln.split()[0]: ln.split()[1:] for ln in out.splitlines()[2:-2]}
    assert table["street-check"] == ["holds"]  # both methods agree: not a street
    assert table["terminates"] == ["undecided"]
    assert checker.check_file(cert).valid
    page = (tmp_path / "l.report.html").read_text(encoding="utf-8")
    assert '<svg id="street"' in page and "No walk was decided" in page


@pytest.mark.parametrize("argv, field", [
    (["no-such-file"], "file not found"),
    (["--eps", "1"], "--eps must lie in [0, 1)"),
    (["--eps", "0.5x"], "--eps"),
    (["--unit", "0"], "--unit must be positive"),
    (["--reading", "psychic"], "known readings"),
    (["--skip", "no-such-claim"], "unknown claim"),
    (["--visibility-at", "x"], "--visibility-at"),
    (["--max-moves", "0"], "--max-moves"),
    (["l-pocket", "--s", "99"], "99"),
])
def test_bad_input(tmp_path, monkeypatch, argv, field):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(*argv, *FAST)
    assert code == 2
    assert out == ""
    assert err.startswith("exactstreet: error: ") and field in err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_unwritable_or_clashing_paths(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for argv, what in ((["-o", str(blocker / "c.json")], f"{blocker} is not a directory"),
                       (["-o", str(tmp_path / "new" / "c.json")],
                        f"the directory {tmp_path / 'new'} does not exist"),
                       (["-o", str(tmp_path / "c.json"), "--report",
                         str(tmp_path / "new" / "r.html")], "--report"),
                       (["-o", str(tmp_path / "c.json"), "--report", str(tmp_path / "c.json")],
                        "the same file as the certificate"),
                       (["-o", str(tmp_path)], "is a directory")):
        code, out, err = _run("straight-corridor", *argv, *FAST)
        assert code == 2 and what in err and len(err.splitlines()) == 1, err
    assert sorted(os.listdir(tmp_path)) == ["file"]


def test_bad_stop_writes_nothing(tmp_path):
    # the stop is known to be out of range only after the walk: still nothing is written
    code, out, err = _run("straight-corridor", "-o", str(tmp_path / "c.json"), "--strategy",
                          "deterministic", "--visibility-at", "0,99", *FAST)
    assert code == 2 and "--visibility-at 99" in err, err
    assert list(tmp_path.iterdir()) == []


def test_every_claim_holds_exit_0(tmp_path):
    # a street without a funnel: every claim decided, the expectation exactly 1
    code, out, err = _run("straight-corridor", "-o", str(tmp_path / "c.json"), "--no-report")
    assert code == 0 and err == "", err
    assert "undecided" not in out and "refuted" not in out


def test_default_directory_is_created_only_there(tmp_path, monkeypatch):
    # the tool's own default output directory is made (one level); any other is refused
    monkeypatch.chdir(tmp_path)
    code, _, err = _run("straight-corridor", "--report", "elsewhere/r.html", *FAST)
    assert code == 2 and "elsewhere does not exist" in err
    assert list(tmp_path.iterdir()) == []
    code, _, err = _run("straight-corridor", *FAST)
    assert code == 3, err
    assert sorted(p.name for p in (tmp_path / "exactstreet-out").iterdir()) == [
        "straight-corridor.cert.json", "straight-corridor.report.html"]
    # named explicitly, exactstreet's own directory is made too (the README's tour does this)
    sub = tmp_path / "sub"
    sub.mkdir()
    code, _, err = _run("straight-corridor", "-o", str(sub / "exactstreet-out" / "w.json"), *FAST)
    assert code == 3 and (sub / "exactstreet-out" / "w.report.html").is_file(), err


@pytest.mark.parametrize("umask", [0o022, 0o007])
def test_written_files_honour_the_umask(tmp_path, umask):
    # they used to be 0600 (mkstemp's mode) whatever the umask
    old = os.umask(umask)
    try:
        code, _, err = _run("straight-corridor", "-o", str(tmp_path / "c.json"), *FAST)
    finally:
        os.umask(old)
    assert code == 3, err
    for name in ("c.json", "c.report.html"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask, name
