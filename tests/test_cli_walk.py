"""``exactstreet walk``: both strategies on every bundled street, the JSON keys and exact numbers,
the scale sweep, the picture, and bad input (exit 2, one line, no traceback)."""

import json
import xml.etree.ElementTree as ET

import pytest

from exactstreet.cli import main
from exactstreet.numbers.algebraic import sign, sqrt
from exactstreet.numbers.rational import Q, parse_rational
from exactstreet.streets import examples

SVG_NS = "{http://www.w3.org/2000/svg}"


def _walk(capsys, *argv, code=None):
    """The JSON of ``exactstreet walk ... --json``.  With ``code=None`` the exit code must agree
    with the verdicts (docs/cli.md): 1 when a claim is refuted, else 3 when t is not reached or
    a claim is undecided, else 0."""
    got = main(["walk", *argv, "--json"])
    out, err = capsys.readouterr()
    obj = json.loads(out)
    if code is None:
        status = {c["status"] for c in obj.get("claims", [])}
        expected = 1 if "refuted" in status else \
            3 if "undecided" in status or not obj["reached"] else 0
        assert got == expected, err
    else:
        assert got == code, err
    return obj


def _number(obj):
    assert set(obj) <= {"exact", "decimal", "exact_complete", "exact_form", "exact_note",
                        "minimal_polynomial", "isolating_interval"}
    assert isinstance(obj["exact"], str) and isinstance(obj["decimal"], str)
    return obj


#: Walks that end undecided today, with why (strict: they fail the suite once decided).
UNDECIDED: dict[tuple[str, str], str] = {}


def _params():
    for name in examples.STREETS:
        for strategy in ("deterministic", "randomized"):
            why = UNDECIDED.get((name, strategy))
            marks = [pytest.mark.xfail(strict=True, reason=why)] if why else []
            yield pytest.param(name, strategy, marks=marks, id=f"{name}-{strategy}")


@pytest.mark.parametrize("name, strategy", list(_params()))
def test_every_bundled_street_is_walked(capsys, name, strategy):
    obj = _walk(capsys, name, "--strategy", strategy)
    assert obj["valid"] and obj["street"] and obj["reached"], obj["outcome"]
    for key in ("path", "path_length", "shortest_path", "shortest_length", "ratio", "events",
                "claims"):
        assert key in obj
    for p in obj["path"]:
        _number(p[0]), _number(p[1])
    ratio = _number(obj["ratio"])
    # at least 12 certified digits after the point (trailing zeros are dropped: 1 is "1")
    assert ratio["decimal"] == "1" or len(ratio["decimal"].split(".")[1]) >= 12
    claims = {c["claim"]: c["status"] for c in obj["claims"]}
    last = "det-ratio-9" if strategy == "deterministic" else "rand-ratio-5.33-draw"
    assert set(claims) == {"target-behind", "terminates", "update-rules", last}
    # t-funnel is the bundled counterexample to det-ratio-9 (proofs/README.md); every other
    # bundled street keeps the ratio at most 9
    expected_last = "refuted" if (name, last) == ("t-funnel", "det-ratio-9") else "holds"
    assert claims["terminates"] == "holds" and claims[last] == expected_last
    assert claims["target-behind"] == "holds"  # Theorem 1 on every bundled street
    # the path starts at s and ends at t; the shortest path too
    P = [(p[0]["exact"], p[1]["exact"]) for p in obj["path"]]
    sp = obj["shortest_path"]
    assert sp[0]["vertex"] == obj["s"] and sp[-1]["vertex"] == obj["t"]
    assert P[0] == tuple(c["exact"] for c in sp[0]["point"])
    assert P[-1] == tuple(c["exact"] for c in sp[-1]["point"])
    assert len(obj["moves"]) == obj["n_moves"] == len(P) - 1


def test_funnel_walk_figures(capsys):
    obj = _walk(capsys, "funnel")
    assert obj["policy"] == "funnel-det/oracle" and obj["first"] == "right"
    assert [s["vertex"] for s in obj["shortest_path"]] == [0, 7, 5]
    assert obj["shortest_length"]["exact"] == "2*sqrt(5) + sqrt(26)"  # canonical
    assert obj["shortest_length"]["decimal"] == "9.571155468592364"
    assert obj["ratio"]["decimal"] == "1.12448716661803"
    assert [m["command"]["length"] for m in obj["moves"][:3]] == ["1", "3", "6"]
    assert [m["stop"] for m in obj["moves"]] == ["length", "length", "event", "event", "reached"]
    assert {"move": 3, "kind": "target-seen", "vertices": [5]} == {
        k: v for k, v in obj["events"][0].items() if k != "at"}
    assert obj["path"][0] == [{"exact": "1", "decimal": "1"}, {"exact": "-1", "decimal": "-1"}]


def test_exact_forms_are_exact(capsys):
    # split: every stop is rational; the length is sqrt(916) = the shortest path
    obj = _walk(capsys, "split")
    pts = [tuple(parse_rational(c["exact"]) for c in p) for p in obj["path"]]
    assert pts[1] == (Q(120, 17), Q(50, 17))
    assert obj["ratio"]["decimal"] == "1" and obj["ratio"]["exact"] == "1"  # canonical
    assert obj["shortest_length"]["exact"] == "2*sqrt(229)"
    built = _walk(capsys, "split", "--construction")  # the expressions as the walk built them
    assert built["ratio"]["exact"].endswith(") / sqrt(916)")
    assert built["shortest_length"]["exact"] == "sqrt(916)"
    assert sign(sqrt(916) - Q(obj["path_length"]["decimal"])) != 0  # a decimal, not the value


def test_text_report(capsys):
    assert main(["walk", "wide-funnel", "--reading", "scan"]) == 0
    out = capsys.readouterr().out
    assert "ratio: 7.02016" in out and "det-ratio-9: holds" in out
    assert "1. toward vertex 2, 1 unit" in out


def test_randomized_with_eps_and_first(capsys):
    obj = _walk(capsys, "funnel", "--strategy", "randomized", "--eps", "1/2", "--first", "left")
    assert obj["eps"] == "1/2" and obj["first"] == "left"
    first = obj["moves"][0]["command"]
    assert first["toward"] == 7 and first["eps"] == "1/2"  # stage 1 toward g_l = vertex 7
    # stage 1 walks 2^(1/2) units: the first stop is at distance sqrt(2) from s
    x, y = (parse_rational(c["decimal"]) for c in obj["path"][1])
    assert abs((x - 1) ** 2 + (y + 1) ** 2 - 2) < Q(1, 10**10)


def test_seeded_draws_are_reproducible(capsys):
    a = _walk(capsys, "funnel", "--strategy", "randomized", "--seed", "7")
    b = _walk(capsys, "funnel", "--strategy", "randomized", "--seed", "7")
    assert a["reached"] and a["seed"] == 7
    assert a["path"] == b["path"] and a["ratio"] == b["ratio"]
    assert "factor" in a["moves"][0]["command"]


def test_scale_sweep_keys(capsys, monkeypatch):
    import exactstreet.cli.walk as walk_cli

    monkeypatch.setattr(walk_cli, "SWEEP", (-6, 0))  # the full k = -6..6 is for the user
    obj = _walk(capsys, "narrow-funnel", "--scale-sweep")
    rows = obj["scale_sweep"]
    assert [r["k"] for r in rows] == [-6, 0] and [r["scale"] for r in rows] == ["1/64", "1"]
    assert rows[1]["ratio"] == obj["ratio"] and rows[1]["above_9"] is False


def test_scale_sweep_shows_the_ratio_above_9_below_the_unit():
    # lopsided-funnel scaled by 1/64: the first stage (1 unit) overshoots to the far corner B
    # and the robot comes back the whole width: (sqrt(404) + 23)/(sqrt(5) + 2) = 10.17... > 9;
    # wide-funnel: (|sB| + |BA| + 2)/(|sA| + 2) = 4.11...
    from exactstreet.cli.common import load_input
    from exactstreet.cli.walk import WalkOptions, scale_sweep

    opts = WalkOptions(reading="scan")
    (row,) = scale_sweep(load_input("lopsided-funnel"), opts, ks=(-6,))
    assert row["ratio"]["decimal"] == "10.174471106500066" and row["above_9"] is True
    (row,) = scale_sweep(load_input("wide-funnel"), opts, ks=(-6,))
    assert row["ratio"]["decimal"].startswith("4.11122847887") and row["above_9"] is False


def test_svg(tmp_path, capsys):
    out = tmp_path / "walk.svg"
    assert main(["walk", "funnel", "--svg", str(out)]) == 0
    root = ET.parse(out).getroot()
    classes = [el.get("class") for el in root.iter()]
    assert "path" in classes and "shortest" in classes and classes.count("stop") == 4
    assert "picture written" in capsys.readouterr().out


def test_not_a_street(capsys):
    obj = _walk(capsys, "l-pocket", code=1)
    assert obj["street"] is False and obj["reason"]


@pytest.mark.parametrize("argv, field", [
    (["--eps", "1/2"], "--eps"),
    (["--strategy", "randomized", "--eps", "1"], "--eps"),
    (["--strategy", "randomized", "--eps", "1/2", "--seed", "3"], "--seed"),
    (["--unit", "0"], "--unit"),
    (["--unit", "x"], "--unit"),
    (["--reading", "nope"], "--reading"),
    (["--max-moves", "0"], "--max-moves"),
])
def test_bad_input(capsys, argv, field):
    assert main(["walk", "funnel", *argv]) == 2
    out, err = capsys.readouterr()
    assert err.startswith("exactstreet: error:") and err.count("\n") == 1 and field in err
    assert "Traceback" not in err


def test_t_not_reached_is_exit_3(capsys):
    # issue 16: --max-moves 1 used to exit 0 although t was not reached
    assert main(["walk", "wide-funnel", "--max-moves", "1"]) == 3
    out, err = capsys.readouterr()
    assert "ratio: none (t not reached)" in out
    assert err.splitlines()[0] == ("exactstreet: undecided: t not reached after 1 move (the "
                                   "--max-moves limit)")
    assert "exactstreet: undecided: terminates: the walk ended max-moves" in err
    obj = _walk(capsys, "wide-funnel", "--max-moves", "1", code=3)
    assert obj["reached"] is False and obj["outcome"] == "max-moves"


def test_a_sweep_scale_not_reached_is_exit_3(capsys, monkeypatch):
    # the walk at scale 1 reaches t in 8 moves, the one at scale 4 needs 10: exit 3, and the
    # reason of the scale in full (the text used to cut it at 60 characters)
    import exactstreet.cli.walk as walk_cli

    monkeypatch.setattr(walk_cli, "SWEEP", (0, 2))
    assert main(["walk", "wide-funnel", "--max-moves", "8", "--scale-sweep"]) == 3
    out, err = capsys.readouterr()
    assert err == "exactstreet: undecided: scale 2^2: t not reached: max-moves\n"
    assert "k =  0 (x 1): ratio 7.020163678003048, 8 moves, reached" in out
    assert "k =  2 (x 4): ratio -, 8 moves, max-moves" in out
    obj = _walk(capsys, "wide-funnel", "--max-moves", "8", "--scale-sweep", code=3)
    assert obj["reached"] and [r["outcome"] for r in obj["scale_sweep"]] == ["reached",
                                                                             "max-moves"]
    long = "undecided: " + "x" * 300
    text = "\n".join(walk_cli._sweep_text([{"k": 3, "scale": "8", "ratio": None,
                                            "n_moves": 7, "outcome": long, "above_9": None}]))
    assert text.endswith(long)


def test_a_sweep_scale_above_9_is_a_refutation(capsys, monkeypatch):
    # det-ratio-9 fails on lopsided-funnel scaled by 1/64 (ratio 10.17): exit 1, as for any
    # refuted claim
    import exactstreet.cli.walk as walk_cli

    monkeypatch.setattr(walk_cli, "SWEEP", (-6,))
    obj = _walk(capsys, "lopsided-funnel", "--scale-sweep", code=1)
    assert obj["scale_sweep"][0]["above_9"] is True
    assert {c["status"] for c in obj["claims"]} == {"holds"}
    obj = _walk(capsys, "lopsided-funnel", "--scale-sweep", "--strategy", "randomized",
                code=0)  # one draw of the randomized strategy is no refutation of a bound 9
