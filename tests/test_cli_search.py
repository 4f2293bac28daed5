"""``exactstreet search`` end to end: exit codes, the closing table, bad input, a corrupt
checkpoint, and SIGTERM that loses nothing."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from exactstreet.cli import main


def test_unknown_claim_is_exit_2(capsys):
    assert main(["search", "--claim", "no-such-claim", "--budget", "1"]) == 2
    err = capsys.readouterr().err
    assert "unknown claim 'no-such-claim'" in err and "det-ratio-9" in err
    assert "Traceback" not in err


def test_budget_run_prints_summary_and_resume(tmp_path, capsys):
    out = str(tmp_path / "o")
    rc = main(["search", "--claim", "street-check", "--budget", "2", "--out", out])
    text = capsys.readouterr().out
    assert rc == 0  # street-check holds on every candidate: none found
    assert "claim" in text and "candidates" in text and "street-check" in text
    assert "no counterexample found to street-check" in text
    rc = main(["search", "--claim", "street-check", "--budget", "3", "--out", out, "--resume",
               "--json"])
    obj = json.loads(capsys.readouterr().out)
    assert rc == 0 and obj["evaluated"] == 3 and obj["ending"] == "complete"


def test_corrupt_checkpoint_is_exit_2_naming_the_line(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    (out / "journal.jsonl").write_text('{"type": "header", "version": 1}\n{not json}\n')
    rc = main(["search", "--claim", "street-check", "--budget", "1", "--out", str(out),
               "--resume"])
    err = capsys.readouterr().err
    assert rc == 2 and "journal.jsonl: line 2 is not JSON" in err


def test_sigterm_finishes_writing_and_exits_143(tmp_path):
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-c", "import sys; from exactstreet.cli import main; "
                             "sys.exit(main())", "search", "--claim",
                             "street-check", "--time", "120", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    journal = out / "journal.jsonl"
    deadline = time.monotonic() + 40
    while time.monotonic() < deadline:  # wait for the first batch on disk
        if journal.exists() and len(journal.read_text().splitlines()) >= 2:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=30)
    assert proc.returncode == 143, stderr
    assert "interrupted; resume with --resume" in stderr
    assert "candidates" in stdout  # the closing table
    lines = journal.read_text().splitlines()
    assert len(lines) >= 2 and all(json.loads(ln) for ln in lines)


def _search(out, budget, *extra):
    return main(["search", "--claim", "street-check", "--seed", "1", "--budget", str(budget),
                 "--out", str(out), *extra])


def test_cut_journal_resumes_again_and_again(tmp_path, capsys):
    out = tmp_path / "o"
    assert _search(out, 2) == 0
    j = out / "journal.jsonl"
    for budget in (3, 4, 5):
        j.write_bytes(j.read_bytes()[:-7])  # a kill in mid-write of the last line
        assert _search(out, budget, "--resume") == 0
        text = capsys.readouterr().out
        assert "was cut short" in text and "partial record" in text and "dropped" in text
        assert all(json.loads(ln) for ln in j.read_text().splitlines())


def test_duplicated_batch_line_is_exit_2(tmp_path, capsys):
    out = tmp_path / "o"
    assert _search(out, 2) == 0
    j = out / "journal.jsonl"
    lines = j.read_text().splitlines()
    j.write_text("\n".join([*lines, lines[1]]) + "\n")
    capsys.readouterr()
    assert _search(out, 3, "--resume") == 2
    err = capsys.readouterr().err
    assert "journal.jsonl: line 4 records candidate 0 again (first on line 2)" in err
    assert "Traceback" not in err


def test_a_corrected_claim_is_searched_and_its_margin_reported(tmp_path, capsys):
    out = tmp_path / "o"
    rc = main(["search", "--claim", "det-ratio-9-min-scale", "--budget", "2", "--climb", "0",
               "--out", str(out), "--json"])
    obj = json.loads(capsys.readouterr().out)
    assert rc in (0, 1) and obj["evaluated"] == 2
    assert obj["best_margin"] is not None and obj["best_margin"]["tier"] in (0, 1)
    assert main(["search", "--claim", "det-ratio-9-min-scale", "--budget", "1", "--climb",
                 "-1", "--out", str(tmp_path / "p")]) == 2
    assert "--climb must be at least 0" in capsys.readouterr().err


# -- the exit-code table of docs/cli.md -----------------------------------------------------

from exactstreet.cli import search as cli_search  # noqa: E402
from exactstreet.search import SearchSummary  # noqa: E402

LONG = ("undecided: sign undecided within 1048576 bits: 125 nodes, 7 distinct radicals, "
        "a reason long enough to be cut by a lazy reporter")


class _NoExecutor:
    workers = 1


@pytest.mark.parametrize("summary, code", [
    (dict(holds=3), 0),
    (dict(holds=2, undecided=1, undecided_reasons={LONG: [1]}), 3),
    (dict(refuted=1, written=1, undecided=1, undecided_reasons={LONG: [1]}), 1),  # 1 before 3
    (dict(refuted=1, written=1), 1),
    (dict(ending="time", holds=2), 0),
    (dict(ending="time", undecided=1, undecided_reasons={LONG: [0]}), 3),
    (dict(ending="incomplete", failed=1, undecided=1, undecided_reasons={LONG: [0]}), 4),
    (dict(ending="incomplete", error="o/journal.jsonl: the disk is full (ENOSPC)",
          written=1), 4),
    (dict(ending="interrupted", signal=15, undecided=1, undecided_reasons={LONG: [0]}), 143),
])
def test_the_exit_code_follows_the_table(tmp_path, capsys, monkeypatch, summary, code):
    s = SearchSummary("street-check", evaluated=3, **summary)
    monkeypatch.setattr(cli_search, "make_executor", lambda *a: _NoExecutor())
    monkeypatch.setattr(cli_search, "run_search", lambda *a, **k: s)
    assert main(["search", "--claim", "street-check", "--budget", "3",
                 "--out", str(tmp_path / "o")]) == code
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("exactstreet: undecided: ")]
    if code == 3:
        assert lines == [f"exactstreet: undecided: candidate {s.undecided_reasons[LONG][0]}: "
                         f"{LONG}"], err
    else:
        assert lines == [], err


def _edit_results(journal, edit):
    lines = journal.read_text().splitlines()
    rows = [json.loads(ln) for ln in lines]
    for row in rows[1:]:
        for r in row["results"]:
            edit(r)
    journal.write_text("".join(json.dumps(r) + "\n" for r in rows))


def test_undecided_candidates_exit_3_one_line_per_reason(tmp_path, capsys):
    out = tmp_path / "o"
    assert _search(out, 3) == 0
    capsys.readouterr()

    def undecide(r):  # what a candidate beyond the precision budget leaves in the journal
        r["status"] = "undecided"
        r["detail"] = LONG if r["index"] != 1 else "no street drawn"
        r.pop("figures", None)

    _edit_results(out / "journal.jsonl", undecide)
    assert _search(out, 3, "--resume") == 3  # nothing left to evaluate: the journal decides
    o, err = capsys.readouterr()
    assert "undecided" in o and "no counterexample found" in o  # the usual output first
    assert [ln for ln in err.splitlines() if "undecided" in ln] == [
        f"exactstreet: undecided: candidates 0, 2: {LONG}",
        "exactstreet: undecided: candidate 1: no street drawn"]
    assert _search(out, 3, "--resume", "--json") == 3
    obj = json.loads(capsys.readouterr().out)
    assert obj["undecided"] == 3 and obj["undecided_reasons"] == {LONG: [0, 2],
                                                                  "no street drawn": [1]}


# -- --out: the output rule of docs/cli.md ---------------------------------------------------


def test_out_in_a_missing_directory_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    def no_work(*a):
        raise AssertionError("an executor was started for a refused --out")

    monkeypatch.setattr(cli_search, "make_executor", no_work)
    target = tmp_path / "typo" / "run"
    assert main(["search", "--claim", "street-check", "--budget", "1",
                 "--out", str(target)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"exactstreet: error: --out {target}: the directory {tmp_path / 'typo'} "
                   "does not exist (exactstreet creates the run directory itself, one level, "
                   "never its parents; create it first)")
    assert not (tmp_path / "typo").exists()
    (tmp_path / "file").write_text("x")
    assert main(["search", "--claim", "street-check", "--budget", "1",
                 "--out", str(tmp_path / "file")]) == 2
    assert "is not a directory" in capsys.readouterr().err


def test_out_is_created_one_level(tmp_path, capsys):
    assert _search(tmp_path / "run", 1) == 0
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["counterexamples",
                                                                    "journal.jsonl"]


# -- numbers on the command line: ASCII digits only ------------------------------------------


@pytest.mark.parametrize("option", ["--budget", "--seed", "--workers", "--batch", "--climb"])
@pytest.mark.parametrize("text", ["\u0662", "\uff12", "2.0", "x"])
def test_integer_options_take_ascii_digits_only(tmp_path, capsys, option, text):
    argv = ["search", "--claim", "street-check", "--out", str(tmp_path / "o"), option, text]
    if option != "--budget":
        argv += ["--budget", "1"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"exactstreet search: error: argument {option}: expected an integer "
                          f"in digits 0-9, got {text!r}"), err
    assert len(err.splitlines()) == 1 and not (tmp_path / "o").exists()


@pytest.mark.parametrize("text", ["\u0662", "\uff11.5", "0", "-1", "inf", "nan", "1e999", "x"])
def test_time_takes_a_positive_finite_ascii_number(tmp_path, capsys, text):
    # with --budget 0 a wrongly accepted time ends the run at once instead of running for ever
    assert main(["search", "--claim", "street-check", "--out", str(tmp_path / "o"),
                 "--budget", "0", "--time", text]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("exactstreet search: error: argument --time: expected a positive "
                          f"finite number of seconds in digits 0-9, got {text!r}"), err
    assert not (tmp_path / "o").exists()


def test_time_reads_ascii_decimals(tmp_path, capsys):
    assert cli_search.seconds(" 1.5 ") == 1.5 and cli_search.seconds("2e-1") == 0.2
    assert cli_search.seconds(".5") == 0.5
