"""``exactstreet expect``: enclosure, verdict, exit codes, JSON keys, plot files, bad input."""

import json

import pytest

from exactstreet.cli import main

KEYS = {"valid", "street", "enclosure", "enclosure_exact", "width", "exact", "verdict",
        "bound", "pieces", "piece_kinds", "funnels", "split_mass", "forked_mass", "walks",
        "undecided", "monte_carlo", "tol", "reading", "unit", "bounded_part_hi",
        "unbounded_mass", "transition_mass"}


def _run(capsys, *argv):
    code = main(["expect", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_street_without_funnel_is_exact(capsys):
    code, out, err = _run(capsys, "l-turn", "--json", "--mc", "2")
    obj = json.loads(out)
    assert code == 0 and err == ""
    assert KEYS <= set(obj)
    assert obj["enclosure"] == ["1", "1"] and obj["enclosure_exact"] == ["1", "1"]
    assert obj["verdict"]["status"] == "holds" and obj["verdict"]["claim"] == "rand-ratio-5.33"
    assert obj["pieces"] == 1 and obj["funnels"] == 0
    assert obj["monte_carlo"]["overlaps_enclosure"] is True


def test_text_output(capsys):
    code, out, _ = _run(capsys, "straight-corridor")
    assert code == 0
    assert "enclosure: [1, 1]" in out and "HOLDS" in out


@pytest.mark.parametrize("argv, field", [
    (["l-turn", "--tol", "abc"], "tol"),
    (["l-turn", "--tol", "-1"], "tol"),
    (["l-turn", "--plot", "x.pdf"], "plot"),
    (["no-such-file.json"], "file"),
])
def test_bad_input_one_line_exit_2(capsys, argv, field):
    code, out, err = _run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err


def test_not_a_street_exit_1(capsys):
    code, out, err = _run(capsys, "l-pocket")
    assert code == 1 and "not a street" in err


@pytest.mark.parametrize("suffix", [".svg", ".png"])
def test_plot_is_written(tmp_path, capsys, suffix):
    pytest.importorskip("matplotlib")
    target = tmp_path / f"ratio{suffix}"
    code, out, _ = _run(capsys, "l-turn", "--plot", str(target))
    assert code == 0 and target.exists() and target.stat().st_size > 0
    head = target.read_bytes()[:8]
    assert head.startswith(b"\x89PNG") if suffix == ".png" else b"<" in head
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


# -- long runs: --checkpoint, --time-limit, --jobs (docs/expect.md section 9) ----------------


def test_checkpoint_twice_second_run_reuses(tmp_path, capsys):
    cp = tmp_path / "t.json"
    argv = ["t-funnel", "--tol", "1e-2", "--checkpoint", str(cp), "--json"]
    code, out, err = _run(capsys, *argv)
    first = json.loads(out)
    assert code == 1 and err == "" and first["walks"] > 0 and first["resumed_pieces"] == 0
    assert first["stopped"] is None and first["checkpoint"] == str(cp) and cp.exists()
    code, out, _ = _run(capsys, *argv)
    second = json.loads(out)
    assert code == 1 and second["walks"] == 0 and second["resumed_pieces"] == first["pieces"]
    assert second["enclosure_exact"] == first["enclosure_exact"]
    assert [p.name for p in tmp_path.iterdir()] == ["t.json"]


def test_checkpoint_of_another_street_exit_2(tmp_path, capsys):
    cp = tmp_path / "t.json"
    _run(capsys, "t-funnel", "--tol", "1e-2", "--checkpoint", str(cp), "--json")
    code, out, err = _run(capsys, "l-turn", "--checkpoint", str(cp))
    assert code == 2 and err.count("\n") == 1 and "street" in err and "Traceback" not in err


def test_interrupt_exit_130_then_resume(tmp_path, capsys, monkeypatch):
    import exactstreet.expectation.runs as ex

    calls = {"n": 0}
    real = ex.evaluate_box

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 6:
            raise KeyboardInterrupt  # Ctrl-C inside a box's walk
        return real(*a, **k)

    monkeypatch.setattr(ex, "evaluate_box", flaky)
    cp = tmp_path / "t.json"
    code, out, err = _run(capsys, "t-funnel", "--tol", "1e-2", "--checkpoint", str(cp))
    assert code == 130 and err.count("\n") == 1
    assert str(cp) in err and "resume" in err
    assert [p.name for p in tmp_path.iterdir()] == ["t.json"]
    code, out, _ = _run(capsys, "t-funnel", "--tol", "1e-2", "--checkpoint", str(cp), "--json")
    obj = json.loads(out)
    assert code == 1 and obj["resumed_pieces"] > 0 and obj["walks"] < 17


def test_time_limit_zero_is_undecided_with_stopped(capsys):
    code, out, _ = _run(capsys, "t-funnel", "--time-limit", "0", "--json")
    obj = json.loads(out)
    assert code == 3 and obj["stopped"] == "time limit" and obj["enclosure"][1] == "inf"
    assert obj["verdict"]["status"] == "undecided" and obj["unbounded_mass"] == "1"


@pytest.mark.parametrize("argv, option", [
    (["t-funnel", "--time-limit", "-1"], "--time-limit"),
    (["t-funnel", "--time-limit", "soon"], "--time-limit"),
    (["t-funnel", "--jobs", "0"], "--jobs"),
    (["t-funnel", "--checkpoint", "/no/such/dir/x.json"], "--checkpoint"),
])
def test_bad_long_run_options_exit_2(capsys, argv, option):
    code, out, err = _run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and option in err and "Traceback" not in err
