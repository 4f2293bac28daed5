"""``exactstreet see`` and ``exactstreet lines``: hand-checked readings on the bundled examples,
clockwise input answering in its own indices, the SVG pictures, and bad input (exit 2, one line,
no traceback).

Conventions checked here (``docs/cli-see.md``): indices are input indices; a pocket is the list
of its hidden vertices in the order met walking along the boundary from the gap vertex into the
pocket; exact numbers are strings."""

import json
import subprocess
import xml.etree.ElementTree as ET

import pytest
from console_script import console_script

from exactstreet.cli import main
from exactstreet.streets import examples

SVG_NS = "{http://www.w3.org/2000/svg}"


def _see(capsys, *argv):
    code = main(["see", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert err == ""
    return json.loads(out)


def _gaps(obj):
    """(vertex, label, pocket vertices, hides_target or None) of each gap, in order."""
    return [(g["vertex"], g["label"], g["pocket"]["vertices"], g.get("hides_target"))
            for g in obj["gaps"]]


def _pts(points):
    return [tuple(p) for p in points]


# -- hand-checked readings ---------------------------------------------------------------------


def test_funnel_at_s(capsys):
    # funnel: s = (1, -1) (vertex 0) at the bottom of the stem, t = (-4, 6) (vertex 5) at the end
    # of the left arm.  From s both stem corners are gaps.  (2, 4), vertex 2: its edges (2, 0)
    # and (6, 4) lie right of the ray s -> (2, 4), label R; the ray (direction (1, 5)) goes on to
    # the ceiling y = 6 at (12/5, 6); the pocket is the right arm, vertices 3 (6, 4), 4 (6, 6).
    # (0, 4), vertex 7: label L, the ray (direction (-1, 5)) meets the ceiling at (-2/5, 6); its
    # pocket, walking from vertex 7 into it, is 6 (-4, 4) then 5 (-4, 6) = t.  Linear order
    # (s is on the boundary): counter-clockwise from the edge towards vertex 1, so (1, 5) first.
    obj = _see(capsys, "funnel", "--at", "1,-1")
    assert obj["location"] == "boundary" and obj["feature"] == {"vertex": 0}
    assert obj["order"] == "linear" and obj["at"] == ["1", "-1"]
    assert _gaps(obj) == [(2, "R", [3, 4], False), (7, "L", [6, 5], True)]
    assert [g["pocket"]["cut"] for g in obj["gaps"]] == [["12/5", "6"], ["-2/5", "6"]]
    assert [g["collinear"] for g in obj["gaps"]] == [False, False]
    # Klein's extremes: L = 0, 8, 7, 6, 5 holds the L gap 7; R = 0, 1, ..., 5 holds the R gap 2
    assert obj["target_visible"] is False and obj["target_gap"] == 7
    assert (obj["v_l"], obj["v_r"]) == (7, 2)
    assert _pts(obj["visibility"]) == [("-2/5", "6"), ("0", "4"), ("0", "0"), ("1", "-1"),
                                       ("2", "0"), ("2", "4"), ("12/5", "6")]
    assert obj["labels"] == "RL" and obj["n_gaps"] == 2


def test_funnel_interior_point(capsys):
    # from (1, 2) in the stem: the same two gaps, now in cyclic order from the positive x-axis
    # ((1, 2) to (2, 4) at about 63 degrees before (-1, 2) at about 117); the rays through the
    # corners meet the ceiling at (3, 6) and (-1, 6)
    obj = _see(capsys, "funnel", "--at", "1,2")
    assert obj["location"] == "interior" and obj["feature"] is None
    assert obj["order"] == "cyclic"
    assert _gaps(obj) == [(2, "R", [3, 4], False), (7, "L", [6, 5], True)]
    assert [g["window"][1] for g in obj["gaps"]] == [["3", "6"], ["-1", "6"]]


def test_l_turn_from_the_lower_arm(capsys):
    # l-turn: from (1, 1) the inner corner (4, 2), vertex 4, is the one gap; the ray (3, 1)
    # goes on to the outer wall x = 6 at (6, 8/3); the upper arm (left of the ray) is hidden:
    # walking from vertex 4 into the pocket, 3 (4, 6) then 2 (6, 6) = t.  v_l = 4 (on L =
    # 0, 5, 4, 3, 2); no R gap, so v_r is null.
    obj = _see(capsys, "l-turn", "--at", "1,1")
    assert _gaps(obj) == [(4, "L", [3, 2], True)]
    assert obj["gaps"][0]["pocket"]["cut"] == ["6", "8/3"]
    assert (obj["target_visible"], obj["v_l"], obj["v_r"]) == (False, 4, None)


def test_l_turn_from_the_upper_arm_sees_t(capsys):
    # from (5, 5) t = (6, 6) is visible; the corner (4, 2) hides the lower-left end, to the
    # right of the ray (-1, -3), which goes on to the floor at (10/3, 0): pocket 5 (0, 2), then
    # 0 (0, 0).  With t visible, Klein's extremes are not defined: null.
    obj = _see(capsys, "l-turn", "--at", "5,5")
    assert _gaps(obj) == [(4, "R", [5, 0], False)]
    assert obj["gaps"][0]["pocket"]["cut"] == ["10/3", "0"]
    assert (obj["target_visible"], obj["target_gap"], obj["v_l"], obj["v_r"]) == (
        True, None, None, None)


def test_notch(capsys):
    # notch: from (1, 2) the mouth corner (4, 0), vertex 1, hides the notch's left wall; the ray
    # (3, -2) goes on to the notch's right wall x = 6 at (6, -4/3): pocket 2 (4, -2), 3 (6, -2).
    # The other mouth corner (6, 0) is seen but the ray leaves the polygon there: no gap.
    obj = _see(capsys, "notch", "--at", "1,2")
    assert _gaps(obj) == [(1, "R", [2, 3], False)]
    assert obj["gaps"][0]["pocket"]["cut"] == ["6", "-4/3"]
    assert obj["target_visible"] is True


def test_merge_on_the_bitangent_complement(capsys):
    # merge: (23, 3) lies on the complement beyond u = (20, 0) (vertex 8) of the same-side
    # bitangent u-w, w = (18, -2) (vertex 6).  Looking down the line (direction (-1, -1)) both
    # corners are gaps on one ray, both L (their edges are left of the ray), nearer first.  The
    # window of u ends at w (w's edge to (18, -4) closes the hidden side): u's pocket is vertex
    # 7 (20, -2) only; w's window goes on to the pocket floor at (16, -4): pocket vertex 5.
    obj = _see(capsys, "merge", "--at", "23,3")
    assert _gaps(obj) == [(8, "L", [7], False), (6, "L", [5], False)]
    assert [g["collinear"] for g in obj["gaps"]] == [True, True]
    assert [g["ray"] for g in obj["gaps"]] == [0, 0]
    assert [g["pocket"]["cut"] for g in obj["gaps"]] == [["18", "-2"], ["16", "-4"]]
    assert obj["target_visible"] is True


def test_split_before_the_split(capsys):
    # split: from s = (0, 2) (vertex 9, on the boundary) w = (12, -2) is hidden behind u =
    # (10, 0) (vertex 1): one gap, R (the pocket lies right of the ray (5, -1)).  Past u the
    # ray y = -(x - 10)/5 passes above both steps and meets the sloping floor (20, -4)-(30, 0),
    # y = -4 + 2(x - 20)/5, at x = 70/3: cut (70/3, -8/3).  The pocket holds 2 (10, -2),
    # 3 (12, -2), 4 (12, -4) and 5 (20, -4).
    obj = _see(capsys, "split", "--at", "0,2")
    assert _gaps(obj) == [(1, "R", [2, 3, 4, 5], False)]
    assert obj["gaps"][0]["pocket"]["cut"] == ["70/3", "-8/3"]


def test_human_output(capsys):
    assert main(["see", "funnel", "--at", "1,-1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "example funnel: 9 vertices, counterclockwise, s = 0, t = 5"
    assert out[1] == "at (1, -1): on the boundary (vertex 0); 2 gaps, linear order"
    assert out[2] == "  1. vertex 2 (2, 4) R: pocket vertices 3, 4, cut at (12/5, 6)"
    assert out[3] == "  2. vertex 7 (0, 4) L: pocket vertices 6, 5, cut at (-2/5, 6)  hides t"
    assert out[4] == "t (vertex 5) is hidden behind the gap at vertex 7"
    assert out[5] == "v_l = vertex 7, v_r = vertex 2"
    assert out[6].startswith("visibility region (7 points, counter-clockwise): (-2/5, 6)")


def test_exact_point_forms(capsys):
    # "p/q" and exact decimals; (1/2, 1/2) is in the funnel's stem, below both corners, and
    # sees the same two gaps
    a = _see(capsys, "funnel", "--at", "1/2,0.5")
    assert a["at"] == ["1/2", "1/2"]
    assert [g["vertex"] for g in a["gaps"]] == [2, 7]
    b = _see(capsys, "funnel", "--at=-1/2,5")  # a negative coordinate needs --at=
    assert b["at"] == ["-1/2", "5"]


# -- without s, t; with t only ---------------------------------------------------------------


def _vertices_only(tmp_path, name, **extra):
    data = json.loads(examples.load(name))
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps({"vertices": data["vertices"], **extra}))
    return str(path)


def test_without_s_and_t_target_fields_are_left_out(tmp_path, capsys):
    obj = _see(capsys, _vertices_only(tmp_path, "funnel"), "--at", "1,2")
    assert obj["s"] is None and obj["t"] is None
    for key in ("target_visible", "target_gap", "v_l", "v_r"):
        assert key not in obj
    assert all("hides_target" not in g for g in obj["gaps"])
    assert [(g["vertex"], g["label"], g["pocket"]["vertices"]) for g in obj["gaps"]] == [
        (2, "R", [3, 4]), (7, "L", [6, 5])]


def test_with_t_only(tmp_path, capsys):
    # t known, s not: visibility of t and the gap hiding it, but no Klein extremes
    obj = _see(capsys, _vertices_only(tmp_path, "funnel"), "--at", "1,2", "--t", "4")
    assert obj["target_visible"] is False and obj["target_gap"] == 2
    assert [g["hides_target"] for g in obj["gaps"]] == [True, False]
    assert "v_l" not in obj and "v_r" not in obj


# -- clockwise input -------------------------------------------------------------------------


def _reversed_file(tmp_path, name):
    """The example given clockwise: input vertex i becomes n - 1 - i."""
    data = json.loads(examples.load(name))
    n = len(data["vertices"])
    path = tmp_path / f"{name}-cw.json"
    path.write_text(json.dumps({"vertices": data["vertices"][::-1], "s": n - 1 - data["s"],
                                "t": n - 1 - data["t"]}))
    return str(path), n


def test_clockwise_l_turn_by_hand(tmp_path, capsys):
    # l-turn reversed: the corner (4, 2) is input vertex 1; walking from it into the pocket
    # meets (4, 6) = vertex 2, then t = (6, 6) = vertex 3
    path, _ = _reversed_file(tmp_path, "l-turn")
    obj = _see(capsys, path, "--at", "1,1")
    assert obj["orientation"] == "clockwise"
    assert _gaps(obj) == [(1, "L", [2, 3], True)]
    assert (obj["v_l"], obj["v_r"]) == (1, None)


@pytest.mark.parametrize(("name", "at"), [
    ("funnel", "1,-1"), ("funnel", "1,2"), ("funnel", "2,2"), ("l-turn", "1,1"),
    ("l-turn", "5,5"), ("notch", "1,2"), ("notch", "5,-1"), ("merge", "23,3"),
    ("split", "0,2"), ("u-turn", "7,1"), ("zigzag", "2,2"), ("spiral", "13,1"),
    ("degenerate-collinear", "7,2"), ("degenerate-collinear", "3,0"),
])
def test_clockwise_input_gives_the_same_answer(tmp_path, capsys, name, at):
    a = _see(capsys, name, "--at", at)
    path, n = _reversed_file(tmp_path, name)
    b = _see(capsys, path, "--at", at)

    def m(i):
        return None if i is None else n - 1 - i

    assert {a["orientation"], b["orientation"]} == {"clockwise", "counterclockwise"}
    assert (a["location"], a["order"], a["labels"]) == (b["location"], b["order"], b["labels"])
    assert [(m(v), lab, [m(k) for k in pk], h) for v, lab, pk, h in _gaps(a)] == _gaps(b)
    assert [g["pocket"]["cut"] for g in a["gaps"]] == [g["pocket"]["cut"] for g in b["gaps"]]
    assert a["visibility"] == b["visibility"]
    assert (m(a["v_l"]), m(a["v_r"]), m(a["target_gap"])) == (b["v_l"], b["v_r"],
                                                               b["target_gap"])
    if a["feature"] is not None and "vertex" in a["feature"]:
        assert b["feature"] == {"vertex": m(a["feature"]["vertex"])}
    elif a["feature"] is not None:  # input edge i (i -> i+1) is edge n - 2 - i reversed
        assert b["feature"] == {"edge": (n - 2 - a["feature"]["edge"]) % n}


# -- SVG ---------------------------------------------------------------------------------------


def _svg_classes(path):
    root = ET.parse(path).getroot()  # raises on malformed XML
    assert root.tag == f"{SVG_NS}svg"
    out = {}
    for el in root.iter():
        cls = el.get("class")
        if cls:
            out.setdefault(cls, []).append(el)
    return root, out


def test_see_svg(tmp_path, capsys):
    out = tmp_path / "view.svg"
    assert main(["see", "funnel", "--at", "1,2", "--svg", str(out)]) == 0
    assert f"picture written to {out}" in capsys.readouterr().out
    root, els = _svg_classes(out)
    assert len(els["visibility"]) == 1 and els["visibility"][0].tag == f"{SVG_NS}polygon"
    assert len(els["pocket"]) == 2 and len(els["gap"]) == 2 and len(els["window"]) == 2
    assert sorted(e.text for e in els["gap-label"]) == ["L 7 (t)", "R 2"]
    assert {e.tag for e in els["chain-L"] + els["chain-R"]} == {f"{SVG_NS}polyline"}
    assert len(els["point"]) == len(els["s"]) == len(els["t"]) == 1
    assert "polygon" not in els  # the two chains are drawn instead
    assert not list(tmp_path.glob(".*.tmp"))  # written atomically: no temporary file left


def test_see_svg_without_s_t_and_with_json(tmp_path, capsys):
    out = tmp_path / "v.svg"
    obj = _see(capsys, _vertices_only(tmp_path, "merge"), "--at", "23,3", "--svg", str(out))
    assert obj["n_gaps"] == 2  # stdout stays pure JSON
    _, els = _svg_classes(out)
    assert len(els["polygon"]) == 1 and "chain-L" not in els and "s" not in els
    assert len(els["gap"]) == 2


def test_lines_svg(tmp_path, capsys):
    out = tmp_path / "lines.svg"
    assert main(["lines", "merge", "--svg", str(out), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    _, els = _svg_classes(out)
    assert len(els["critical-inflection"]) == obj["n_inflection"] == 4
    assert len(els["critical-bitangent"]) == obj["n_bitangent"] == 2
    assert len(els["reflex"]) == 2


# -- lines -------------------------------------------------------------------------------------


def test_lines_json_l_turn_by_hand(capsys):
    # l-turn: one reflex vertex, (4, 2) = vertex 4.  Edge 3-4 ((4, 6) -> (4, 2)) extended runs
    # down to the floor at (4, 0), inside edge 0; edge 5-4 ((0, 2) -> (4, 2)) extended runs
    # right to the outer wall at (6, 2), inside edge 1.  No grazing: end = exit.
    assert main(["lines", "l-turn", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["n_lines"] == 2 and obj["n_bitangent"] == 0
    assert obj["lines"] == [
        {"kind": "inflection", "vertices": [4, 3], "origin": ["4", "2"],
         "direction": ["0", "-4"], "end": {"point": ["4", "0"], "vertex": None, "edge": 0},
         "exit": {"point": ["4", "0"], "vertex": None, "edge": 0}, "bitangent": None,
         "degenerate": False},
        {"kind": "inflection", "vertices": [4, 5], "origin": ["4", "2"],
         "direction": ["4", "0"], "end": {"point": ["6", "2"], "vertex": None, "edge": 1},
         "exit": {"point": ["6", "2"], "vertex": None, "edge": 1}, "bitangent": None,
         "degenerate": False},
    ]


def test_lines_json_clockwise_l_turn(tmp_path, capsys):
    # reversed: the corner is vertex 1; (0, 2) is vertex 0, (4, 6) vertex 2; the floor
    # (6, 0)-(0, 0) is edge 4 and the outer wall (6, 6)-(6, 0) edge 3
    path, _ = _reversed_file(tmp_path, "l-turn")
    assert main(["lines", path, "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert [(c["vertices"], c["end"]["point"], c["end"]["edge"]) for c in obj["lines"]] == [
        ([1, 0], ["6", "2"], 3), ([1, 2], ["4", "0"], 4)]


def test_lines_merge_bitangent(capsys):
    # the same-side bitangent of merge: u = (20, 0) (vertex 8), w = (18, -2) (vertex 6);
    # beyond u up to the ceiling at (26, 6), beyond w down to the pocket floor at (16, -4)
    assert main(["lines", "merge", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    bit = {tuple(c["vertices"]): c for c in obj["lines"] if c["kind"] == "bitangent"}
    assert set(bit) == {(6, 8), (8, 6)}
    assert bit[(8, 6)]["end"]["point"] == ["26", "6"]
    assert bit[(6, 8)]["end"]["point"] == ["16", "-4"]
    assert {c["bitangent"] for c in bit.values()} == {"same-side"}


def test_lines_grazing_and_degenerate(capsys):
    # degenerate-collinear: rays through vertices; every end and exit names a vertex or an
    # edge (input indices in range), and end never lies beyond exit
    assert main(["lines", "degenerate-collinear", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    n = obj["n_vertices"]
    assert obj["orientation"] == "clockwise"
    for c in obj["lines"]:
        for h in (c["end"], c["exit"]):
            assert (h["vertex"] is None) != (h["edge"] is None)
            assert 0 <= (h["vertex"] if h["vertex"] is not None else h["edge"]) < n
    assert any(c["end"]["vertex"] is not None for c in obj["lines"])


def test_lines_human_output(capsys):
    assert main(["lines", "l-turn"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [
        "example l-turn: 6 vertices, counterclockwise; 2 inflection rays, 0 bitangent "
        "complements",
        "  inflection beyond vertex 4 (edge 3-4 extended): from (4, 2) to (4, 0)",
        "  inflection beyond vertex 4 (edge 5-4 extended): from (4, 2) to (6, 2)",
    ]


# -- bad input ---------------------------------------------------------------------------------


BAD = [
    ("outside", ["see", "funnel", "--at", "10,10"], ["--at (10, 10) lies outside the polygon"]),
    ("outside-near", ["see", "funnel", "--at", "3,1"], ["--at (3, 1)", "outside"]),
    ("three-numbers", ["see", "funnel", "--at", "1,2,3"], ["--at: expected X,Y", "'1,2,3'"]),
    ("one-number", ["see", "funnel", "--at", "1"], ["--at: expected X,Y"]),
    ("words", ["see", "funnel", "--at", "a,b"], ["--at[0]", "not an exact number"]),
    ("second-word", ["see", "funnel", "--at", "1,b"], ["--at[1]", "not an exact number"]),
    ("zero-denominator", ["see", "funnel", "--at", "1/0,1"], ["--at[0]", "zero denominator"]),
    ("huge", ["see", "funnel", "--at", f"{10**50},1"], ["--at[0]", "too large"]),
    ("missing-at", ["see", "funnel"], ["required", "--at"]),
    ("no-file", ["see", "no-such-file.json", "--at", "1,1"], ["no-such-file.json",
                                                               "file not found"]),
    ("no-example", ["see", "nosuchexample", "--at", "1,1"], ["no bundled example"]),
    ("bad-s", ["see", "funnel", "--at", "1,2", "--s", "99"], ["out of range"]),
    ("same-s-t", ["see", "funnel", "--at", "1,2", "--s", "5"], ["distinct"]),
    ("lines-no-file", ["lines", "no-such-file.json"], ["file not found"]),
]


@pytest.mark.parametrize(("argv", "needles"), [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_input_exit_2_one_line(capsys, argv, needles):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("exactstreet")
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0]


@pytest.mark.parametrize("text", [
    '{"vertices": [[0, 0], [4, 0]',                                   # malformed JSON
    '{"vertices": [[0, 0], [4, 4], [4, 0], [0, 4]]}',                 # self-intersecting
    '{"vertices": [[0, 0], [4, 0], [4, 0.5], [0, 4]]}',               # a float literal
])
@pytest.mark.parametrize("cmd", ["see", "lines"])
def test_bad_files_exit_2(tmp_path, capsys, text, cmd):
    path = tmp_path / "bad.json"
    path.write_text(text)
    argv = [cmd, str(path)] + (["--at", "1,1"] if cmd == "see" else [])
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1 and "Traceback" not in err


def test_bad_input_with_json_prints_an_error_object(capsys):
    assert main(["see", "funnel", "--at", "10,10", "--json"]) == 2
    out, err = capsys.readouterr()
    obj = json.loads(out)
    assert obj["valid"] is False and obj["field"] == "--at" and "outside" in obj["error"]
    assert len(err.splitlines()) == 1


def test_unwritable_svg_exit_2(tmp_path, capsys):
    # the output rule of docs/cli.md: a missing directory is named, and not created
    out = tmp_path / "no-such-dir" / "x.svg"
    assert main(["see", "funnel", "--at", "1,2", "--svg", str(out)]) == 2
    _, err = capsys.readouterr()
    assert len(err.splitlines()) == 1 and "--svg" in err
    assert f"the directory {out.parent} does not exist" in err
    assert main(["lines", "funnel", "--svg", str(out)]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["walk", "l-turn", "--svg", str(out)]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not out.parent.exists()
    # a directory as the output, and a file where the directory should be
    assert main(["lines", "funnel", "--svg", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    (tmp_path / "f").write_text("x")
    assert main(["lines", "funnel", "--svg", str(tmp_path / "f" / "x.svg")]) == 2
    assert "is not a directory" in capsys.readouterr().err


SCRIPT = console_script()


@pytest.mark.skipif(SCRIPT is None, reason="console script not installed (pip install -e .)")
@pytest.mark.parametrize("argv", [["see", "funnel", "--at", "9,9"], ["see", "funnel"],
                                  ["see", "funnel", "--at", "x,1"]])
def test_console_script_no_traceback(argv):
    proc = subprocess.run([SCRIPT, *argv], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and "Traceback" not in proc.stderr


@pytest.mark.skipif(SCRIPT is None, reason="console script not installed (pip install -e .)")
def test_console_script_lists_the_new_commands():
    proc = subprocess.run([SCRIPT, "--help"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "see" in proc.stdout and "lines" in proc.stdout


def test_svg_honours_the_umask(tmp_path, capsys):
    import os

    old = os.umask(0o002)
    try:
        assert main(["see", "funnel", "--at", "1,2", "--svg", str(tmp_path / "v.svg")]) == 0
    finally:
        os.umask(old)
    assert (tmp_path / "v.svg").stat().st_mode & 0o777 == 0o664


# -- the window cuts read off the sweep against the shots of groundtruth.pocket_of --------------


def _cuts_match(P, q):
    from exactstreet.cli.see import window_cuts
    from exactstreet.geometry import visibility as vis_module
    from exactstreet.geometry.visibility import visibility_polygon
    from exactstreet.robot.gaps import sense_gaps
    from exactstreet.robot.groundtruth import _cut

    vis = visibility_polygon(P, q)
    reading = sense_gaps(P, q)
    cuts = window_cuts(P, vis, reading.gaps)
    for g, c in zip(reading.gaps, cuts, strict=True):
        want = _cut(P, reading.point, g)
        if c is not None:
            assert c == want, (g, c, want)
    vis_module._LAST[0] = None
    return sum(c is not None for c in cuts)


def test_alternatives_window_cuts():
    """Every cut read off the sweep equals the shot's: stars, zig-zags, combs, spirals and spike
    corridors (sheared: rational vertices), queried inside, on edges, at vertices, collinear
    with two vertices, on inflection and bitangent lines; the expansion's records (forced on
    small polygons), the full sweep's and the boundary sweep's (whose cone ends fall back to
    the shot).  Hypothesis drives the instances of tests/reference/visibility_reference.py."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st
    from profiles import n_examples
    from reference.visibility_reference import any_polygon, query_points, spike_polygons

    from exactstreet.geometry import visibility as vis_module

    @st.composite
    def inst(draw):
        P = draw(st.one_of(any_polygon(), spike_polygons()))
        return P, draw(query_points(P)), draw(st.booleans())

    read = []

    @settings(max_examples=n_examples(120), deadline=None,
              suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
    @given(inst())
    def check(x):
        P, q, forced = x
        old = vis_module.FAST_VISIBILITY_THRESHOLD
        if forced:
            vis_module.FAST_VISIBILITY_THRESHOLD = 3
            vis_module._QUERIED.add(P)  # past the first query: the expansion's records
        try:
            read.append(_cuts_match(P, q))
        finally:
            vis_module.FAST_VISIBILITY_THRESHOLD = old

    check()
    assert sum(read) > 0  # the records did answer


def test_window_cut_stops_at_the_crossing_before_a_vertex_on_the_ray():
    """From (1, 1) the window of the tooth foot (4, 2) ends where its ray crosses the tooth's
    right wall, at (5, 7/3); the ray goes on to the straight vertex (10, 4) of the next tooth,
    which the record lists (the first query sweeps every edge) and the cut must not reach."""
    from exactstreet.geometry.polygon import Polygon
    from exactstreet.numbers.rational import Q

    P = Polygon.from_points([(0, 0), (12, 0), (12, 2), (10, 2), (10, 4), (10, 6), (9, 6), (9, 2),
                             (5, 2), (5, 6), (4, 6), (4, 2), (0, 2)])
    assert _cuts_match(P, (Q(1), Q(1))) > 0
    from exactstreet.cli.see import window_cuts
    from exactstreet.geometry.visibility import visibility_polygon
    from exactstreet.robot.gaps import sense_gaps

    q = (Q(1), Q(1))
    gaps = sense_gaps(P, q).gaps
    cuts = window_cuts(P, visibility_polygon(P, q), gaps)
    foot = next(c for g, c in zip(gaps, cuts, strict=True) if P.vertices[g.vertex] == (4, 2))
    assert foot is not None and foot[0] == (5, Q(7, 3)) and foot[1] is None


@pytest.mark.parametrize("n", [160, 400])
def test_alternatives_window_cuts_on_bench_families(n):
    """The benchmark families (collinear tooth corners of the comb, the zig-zag's aligned
    reflex vertices) at their benchmark points and at points collinear with two vertices."""
    import random
    import sys
    from pathlib import Path

    from exactstreet.geometry.polygon import Polygon
    from exactstreet.numbers.rational import Q

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from bench_visibility import comb, star, zigzag

    for pts, q0 in (star(n, random.Random(3)), comb(n), zigzag(n)):
        P = Polygon.from_points(pts)
        V = P.vertices
        qs = [(Q(q0[0]), Q(q0[1]))]
        for k in range(0, P.n, max(1, P.n // 6)):
            a = V[k]
            qs.append((a[0] + Q(1, 2) * (q0[0] - a[0]), a[1] + Q(1, 2) * (q0[1] - a[1])))
        from exactstreet.geometry.polygon import Location

        for q in qs:
            if P.locate(q) == Location.EXTERIOR:
                continue
            _cuts_match(P, q)  # the first query: every edge swept
            _cuts_match(P, q)  # then through the triangulation
