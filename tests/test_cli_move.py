"""``exactstreet move``: every bundled example that shows an event kind, by name, with the
events at their exact positions, the gaps and the Gap Navigation Tree after each (the world's
classifier), the JSON keys of issue 4, metric lengths and one-line errors."""

import json

import pytest

from exactstreet.cli import main


def _cli(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def _move(capsys, name, start, toward, *extra):
    code, out, err = _cli(capsys, "move", name, "--from", start, "--toward", toward, "--json",
                          *extra)
    assert code == 0, err
    return json.loads(out)


def _events(doc):
    return [(e["kind"], e["vertices"], [c["exact"] for c in e["at"]]) for e in doc["events"]]


def _gaps(row):
    return [(g["vertex"], g["label"], g["primitive"]) for g in row]


def test_keys_and_exact_numbers(capsys):
    doc = _move(capsys, "appearance", "v6", "5")
    assert {"events", "stopped_at", "stop_reason", "gaps_at_start", "gaps_at_stop",
            "gnt_at_stop", "from", "toward"} <= set(doc)
    e = doc["events"][0]
    assert {"at", "kind", "vertices", "gaps_after", "gnt_after", "handles", "line"} <= set(e)
    assert e["at"] == [{"exact": "6", "decimal": "6"}, {"exact": "6", "decimal": "6"}]


def test_move_appearance(capsys):
    doc = _move(capsys, "appearance", "v6", "5")
    assert _events(doc) == [("appearance", [3], ["6", "6"])]
    assert _gaps(doc["events"][0]["gaps_after"]) == [(3, "L", True)]
    assert doc["events"][0]["line"] == {"kind": "inflection", "vertices": [3, 2]}
    assert doc["stop_reason"] == "reached"


def test_move_disappearance(capsys):
    doc = _move(capsys, "disappearance", "v6", "5")
    assert _gaps(doc["gaps_at_start"]) == [(1, "R", False)]
    assert _events(doc) == [("disappearance", [1], ["6", "6"])]
    assert doc["events"][0]["handles"] == {"before": [1], "after": []}
    assert doc["events"][0]["gaps_after"] == []


def test_move_merge(capsys):
    doc = _move(capsys, "merge", "0,6", "0")
    assert _events(doc) == [("appearance", [6], ["18", "18/5"]),
                            ("appearance", [8], ["20", "10/3"]),
                            ("merge", [8, 6], ["390/17", "50/17"])]
    gnt = doc["events"][-1]["gnt_after"]
    assert [(n["vertex"], n["primitive"]) for n in gnt] == [(8, True)]
    assert [k["vertex"] for k in gnt[0]["children"]] == [8, 6]  # remembered for a split


def test_move_split(capsys):
    doc = _move(capsys, "split", "v9", "7")
    assert _events(doc) == [("split", [1, 3], ["120/17", "50/17"]),
                            ("disappearance", [1], ["10", "10/3"]),
                            ("disappearance", [3], ["12", "18/5"])]
    assert _gaps(doc["events"][0]["gaps_after"]) == [(1, "R", False), (3, "R", False)]
    assert doc["events"][0]["handles"] == {"before": [1], "after": [1, 2]}


def test_move_degenerate_collinear(capsys):
    # s = (3, 0) is a flat vertex on the line of a degenerate bitangent: of the two collinear
    # gaps at the start, the far one is seen (not a gap) as soon as the robot moves — a
    # disappearance reported at s, not a merge (it is not hidden behind the near one) — and
    # at t = (8, 4) the robot stands on the inflection ray of (6, 4): a new, primitive gap
    doc = _move(capsys, "degenerate-collinear", "v10", "3")
    assert _gaps(doc["gaps_at_start"]) == [(9, "R", False), (6, "R", False)]
    assert _events(doc) == [("disappearance", [6], ["3", "0"]),
                            ("disappearance", [9], ["6", "12/5"]),
                            ("appearance", [6], ["8", "4"])]
    assert _gaps(doc["gaps_at_stop"]) == [(6, "L", True)]
    assert doc["stop_reason"] == "reached"
    assert [c["exact"] for c in doc["stopped_at"]] == ["8", "4"]


def test_move_text_output(capsys):
    code, text, _ = _cli(capsys, "move", "merge", "--from", "0,6", "--toward", "0")
    assert code == 0
    assert "at (390/17, 50/17) ~ (22.941176470588, 2.941176470588): merge [8, 6]" in text
    assert ("gap 3 at vertex 8, label L (hidden region on the left), primitive; merged from "
            "[gap 2 at vertex 8, label L (hidden region on the left), primitive; gap 1 at vertex "
            "6, label L (hidden region on the left), primitive]") in text  # with its children
    assert "#3:8Lp" not in text
    code, text, _ = _cli(capsys, "move", "merge", "--from", "0,6", "--toward", "0", "--compact")
    assert code == 0
    assert "#3:8Lp(#2:8Lp #1:6Lp)" in text  # the compact form: the merged node, its children


def test_move_text_names_the_gaps_at_start_in_words(capsys):
    code, text, _ = _cli(capsys, "move", "funnel", "--from", "v0", "--toward", "2",
                         "--length", "3")
    assert code == 0
    lines = text.splitlines()
    start = lines.index("  gaps at start:")
    assert lines[start + 1:start + 3] == [
        "    gap 1 at vertex 2, label R (hidden region on the right), non-primitive",
        "    gap 2 at vertex 7, label L (hidden region on the left), non-primitive"]
    assert "label L/R: the region hidden behind a gap lies left/right" in text
    # an algebraic stop in its canonical form, not as the expression built
    assert "stopped at (1 + 3*sqrt(26)/26, -1 + 15*sqrt(26)/26) ~ (1.588348405415, " \
        "1.941742027073): length" in text


def test_move_metric_length(capsys):
    doc = _move(capsys, "appearance", "v6", "5", "--length", "7")
    assert doc["stop_reason"] == "length" and doc["events"] != []
    assert [c["exact"] for c in doc["stopped_at"]] == ["7", "6"]
    doc = _move(capsys, "l-turn", "v0", "3", "--length", "3/2")
    x = doc["stopped_at"][0]
    assert "sqrt" in x["exact"] and x["decimal"].startswith("0.83205029")


@pytest.mark.parametrize(("argv", "message"), [
    (["--from", "v6", "--toward", "99"], "out of range"),
    (["--from", "50,50", "--toward", "5"], "outside"),
    (["--from", "v6", "--toward", "5", "--length", "-1"], ">= 0"),
    (["--from", "v6", "--toward", "5", "--length", "nan"], "not an exact number"),
    (["--from", "1.5e40,0", "--toward", "5"], "too large"),
    (["--from", "v5", "--toward", "5"], "no motion"),
    (["--from", "1,2,3", "--toward", "5"], "X,Y"),
])
def test_move_bad_input(capsys, argv, message):
    code, out, err = _cli(capsys, "move", "appearance", *argv)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1


def test_move_leaving_the_polygon(capsys):
    # in the L-turn, (4, 6) is not seen from s = (0, 0); a short step toward it is fine
    code, out, err = _cli(capsys, "move", "l-turn", "--from", "v0", "--toward", "3")
    assert code == 2 and "leaves the polygon" in err and len(err.strip().splitlines()) == 1
    code, out, err = _cli(capsys, "move", "l-turn", "--from", "v0", "--toward", "3",
                          "--length", "1")
    assert code == 0
