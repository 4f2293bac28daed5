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
