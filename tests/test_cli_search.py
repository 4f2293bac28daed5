"""``exactstreet search`` end to end: exit codes, the closing table, bad input, a corrupt
checkpoint, and SIGTERM that loses nothing."""

import json
import os
import signal
import subprocess
import sys
import time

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
