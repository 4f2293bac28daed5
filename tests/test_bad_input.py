"""Every kind of bad input: exit code 2, one line on stderr naming the element, no traceback.

Run through ``main([...])`` (most cases) and through the installed console script (a few)."""

import json
import os
import subprocess

import pytest
from console_script import console_script

from exactstreet.cli import main

SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]


def _json(obj) -> str:
    return json.dumps(obj)


def _street(**kw) -> str:
    data = {"vertices": SQUARE, "s": 0, "t": 2}
    data.update(kw)
    return _json(data)


# (id, file name, file text, extra CLI args, substrings the one-line error must contain)
CASES = [
    ("malformed-json", "a.json", '{"vertices": [[0, 0], [4, 0]\n  "s": 0}', [],
     ["malformed JSON", "line 2, column 3"]),
    ("trailing-garbage", "a.json", _street() + " x", [], ["malformed JSON", "line 1"]),
    ("empty-file", "a.json", "", [], ["empty"]),
    ("not-an-object", "a.json", "[1, 2]", [], ["expected a JSON object"]),
    ("missing-vertices", "a.json", '{"s": 0, "t": 1}', [], ['missing field "vertices"']),
    ("unknown-field", "a.json", _json({"vertex": SQUARE, "s": 0, "t": 1}), [],
     ["unknown field 'vertex'"]),
    ("vertices-not-array", "a.json", _json({"vertices": {"a": 1}, "s": 0, "t": 1}), [],
     ["vertices: expected an array"]),
    ("vertex-not-pair", "a.json", _street(vertices=[[0, 0], [4, 0, 1], [4, 4]]), [],
     ["vertices[1]", "2 coordinates", "2D"]),
    ("vertex-not-array", "a.json", _street(vertices=[[0, 0], 4, [4, 4]]), [],
     ["vertices[1]", "expected an [x, y] pair"]),
    ("float", "a.json", '{"vertices": [[0, 0], [4, 0], [4, 0.1], [0, 4]], "s": 0, "t": 2}',
     [], ["vertices[2][1]", "0.1", "refused"]),
    ("float-exponent", "a.json", '{"vertices": [[0, 0], [1e3, 0], [4, 4]], "s": 0, "t": 2}',
     [], ["vertices[1][0]", "1e3"]),
    ("float-integral", "a.json", '{"vertices": [[0, 0], [4.0, 0], [4, 4]], "s": 0, "t": 2}',
     [], ["vertices[1][0]", "4.0"]),
    ("nan", "a.json", '{"vertices": [[0, 0], [NaN, 0], [4, 4]], "s": 0, "t": 2}', [],
     ["vertices[1][0]", "NaN", "not a finite number"]),
    ("infinity", "a.json", '{"vertices": [[0, 0], [4, -Infinity], [4, 4]], "s": 0, "t": 2}',
     [], ["vertices[1][1]", "-Infinity"]),
    ("nan-string", "a.json", _street(vertices=[[0, 0], ["nan", 0], [4, 4]]), [],
     ["vertices[1][0]", "not an exact number"]),
    ("boolean", "a.json", _street(vertices=[[0, 0], [True, 0], [4, 4]]), [],
     ["vertices[1][0]", "boolean"]),
    ("null", "a.json", _street(vertices=[[0, 0], [None, 0], [4, 4]]), [],
     ["vertices[1][0]", "NoneType"]),
    ("huge-int", "a.json", _street(vertices=[[0, 0], [10**100, 0], [4, 4]]), [],
     ["vertices[1][0]", "too large", "128 bits"]),
    ("huge-decimal", "a.json", _street(vertices=[[0, 0], ["1e100", 0], [4, 4]]), [],
     ["vertices[1][0]", "too large"]),
    ("huge-denominator", "a.json", _street(vertices=[[0, 0], [f"1/{10**40}", 0], [4, 4]]), [],
     ["vertices[1][0]", "too large"]),
    ("giant-literal", "a.json",
     '{"vertices": [[0, 0], [' + "9" * 5000 + ', 0], [4, 4]], "s": 0, "t": 2}', [],
     ["vertices[1][0]", "5000 digits", "too large"]),
    ("zero-denominator", "a.json", _street(vertices=[[0, 0], ["1/0", 0], [4, 4]]), [],
     ["vertices[1][0]", "zero denominator"]),
    ("bad-number-string", "a.json", _street(vertices=[[0, 0], ["four", 0], [4, 4]]), [],
     ["vertices[1][0]", "'four'"]),
    ("too-few-vertices", "a.json", _street(vertices=[[0, 0], [4, 0]], t=1), [],
     ["at least 3 vertices"]),
    ("repeated-vertex", "a.json", _street(vertices=[[0, 0], [4, 0], [4, 4], [4, 0], [0, 4]]),
     [], ["vertex 3 repeats vertex 1"]),
    ("zero-area", "a.json", _street(vertices=[[0, 0], [1, 1], [2, 2], [3, 3]]), [],
     ["zero area", "collinear"]),
    ("self-intersection", "a.json", _street(vertices=[[0, 0], [4, 4], [4, 0], [0, 4]]), [],
     ["edges 0 and 2 cross", "(2, 2)", "self-intersection"]),
    ("self-touching", "a.json",
     _street(vertices=[[0, 0], [8, 0], [8, 8], [4, 0], [0, 8]]), [],
     ["vertex 3", "touches edge 0", "self-touching"]),
    ("spike", "a.json", _street(vertices=[[0, 0], [4, 0], [2, 0], [2, 4]]), [],
     ["spike"]),
    ("s-equals-t", "a.json", _street(t=0), [], ["s and t must be distinct", "0"]),
    ("s-out-of-range", "a.json", _street(s=4), [], ["s: vertex index 4 is out of range 0..3"]),
    ("t-negative", "a.json", _street(t=-1), [], ["t: vertex index -1 is out of range"]),
    ("s-string", "a.json", _street(s="0"), [], ["s: expected a vertex index", "string"]),
    ("s-float", "a.json", '{"vertices": [[0, 0], [4, 0], [4, 4]], "s": 1.0, "t": 2}', [],
     ["s: expected a vertex index", "float"]),
    ("s-missing", "a.json", _json({"vertices": SQUARE, "t": 2}), [], ["s is missing"]),
    ("name-not-string", "a.json", _street(name=3), [], ["name: expected a string"]),
    ("option-s-out-of-range", "a.json", _street(), ["--s", "9"],
     ["s: vertex index 9 is out of range"]),
    ("option-s-equals-t", "a.json", _street(), ["--s", "2"], ["s and t must be distinct"]),
    ("wkt-hole", "a.wkt", "POLYGON ((0 0, 9 0, 9 9, 0 9, 0 0), (1 1, 2 1, 2 2, 1 1))", [],
     ["1 hole(s)"]),
    ("wkt-multipolygon", "a.wkt", "MULTIPOLYGON (((0 0, 9 0, 9 9, 0 0)))", [],
     ["MULTIPOLYGON", "give one POLYGON"]),
    ("wkt-syntax", "a.wkt", "POLYGON ((0 0, 9 0 9 9, 0 9))", [],
     ["WKT point 1", "2 coordinates"]),
    ("wkt-unclosed-paren", "a.wkt", "POLYGON ((0 0, 9 0, 9 9)", [],
     ["expected ')'", "end of the text"]),
    ("wkt-z", "a.wkt", "POLYGON Z ((0 0 1, 9 0 1, 9 9 1))", [], ["only 2D"]),
    ("wkt-empty", "a.wkt", "POLYGON EMPTY", [], ["EMPTY"]),
    ("wkt-bad-char", "a.wkt", "POLYGON ((0 0, 9 0, 9 9, 0 #))", [],
     ["unexpected character '#'", "column 28"]),
    ("wkt-self-intersection", "a.wkt", "POLYGON ((0 0, 4 4, 4 0, 0 4))", [],
     ["edges 0 and 2 cross"]),
    ("geojson-multipolygon", "a.geojson",
     _json({"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [0, 1], [0, 0]]]]}), [],
     ["expected a GeoJSON Polygon, got MultiPolygon"]),
    ("geojson-hole", "a.geojson",
     _json({"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9], [0, 0]],
                                               [[1, 1], [2, 1], [1, 2], [1, 1]]]}), [],
     ["coordinates", "1 hole(s)"]),
    ("geojson-open-ring", "a.geojson",
     _json({"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9]]]}), [],
     ["coordinates[0]", "must end with its first point"]),
    ("geojson-string-coordinate", "a.geojson",
     _json({"type": "Polygon", "coordinates": [[[0, 0], ["9", 0], [0, 9], [0, 0]]]}), [],
     ["coordinates[0][1][0]", "expected a JSON number"]),
    ("geojson-nan", "a.geojson",
     '{"type": "Polygon", "coordinates": [[[0, 0], [NaN, 0], [0, 9], [0, 0]]]}', [],
     ["coordinates[0][1][0]", "NaN"]),
    ("geojson-feature-point", "a.geojson",
     _json({"type": "Feature", "properties": {}, "geometry": {"type": "Point",
                                                             "coordinates": [0, 0]}}), [],
     ["geometry.type", "got Point"]),
    ("geojson-two-features", "a.geojson",
     _json({"type": "FeatureCollection", "features": [{}, {}]}), [], ["exactly one", "got 2"]),
    ("geojson-property-t", "a.geojson",
     _json({"type": "Feature", "properties": {"s": 0, "t": 7},
            "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9], [0, 0]]]}}),
     [], ["properties.t: vertex index 7 is out of range"]),
    ("undetectable-format", "a.txt", "12 34", [], ["cannot tell the format"]),
    ("wrong-format-option", "a.json", _street(), ["--format", "wkt"],
     ["WKT", "unexpected character"]),
    ("deep-nesting", "a.json", "[" * 100000 + "]" * 100000, [], ["malformed JSON"]),
    ("not-utf8", "a.json", b"\xff\xfe\x00{", [], ["not UTF-8"]),
    # issue 16: the last of two values used to win silently; digits int() reads but no one else
    ("duplicate-key", "a.json", '{"vertices": [[0, 0], [4, 0], [4, 4]], "s": 0, "t": 2, "s": 1}',
     [], ["s: the key 's' appears twice in the top-level object"]),
    ("duplicate-key-nested", "a.geojson",
     '{"type": "Feature", "properties": {"t": 1, "t": 2}, "geometry": {"type": "Polygon", '
     '"coordinates": [[[0, 0], [9, 0], [0, 9], [0, 0]]]}}', [],
     ["properties.t: the key 't' appears twice in properties"]),
    ("arabic-indic-digit", "a.json", _street(vertices=[[0, 0], ["\u0662", 0], [4, 4]]), [],
     ["vertices[1][0]", "only ASCII digits"]),
    ("fullwidth-digit", "a.json", _street(vertices=[[0, 0], [4, 0], [4, "\uff12/3"]]), [],
     ["vertices[2][1]", "only ASCII digits"]),
    ("geojson-s-twice", "a.geojson",
     _json({"type": "Feature", "s": 0, "properties": {"s": 1, "t": 2},
            "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9], [0, 0]]]}}),
     [], ["s is given twice, as s and properties.s"]),
]


def _one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("exactstreet: error: "), err
    return lines[0]


@pytest.mark.parametrize("name,fname,text,extra,needles", CASES, ids=[c[0] for c in CASES])
def test_bad_input(tmp_path, capsys, name, fname, text, extra, needles):
    path = tmp_path / fname
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    code = main(["check", str(path), *extra])
    out, err = capsys.readouterr()
    assert code == 2
    assert "Traceback" not in out + err
    line = _one_line_error(err)
    for needle in needles:
        assert needle in line, line
    assert str(path) in line  # names the file


@pytest.mark.parametrize("name,fname,text,extra,needles", CASES[:12],
                         ids=[c[0] for c in CASES[:12]])
def test_bad_input_json_output(tmp_path, capsys, name, fname, text, extra, needles):
    path = tmp_path / fname
    path.write_text(text)
    assert main(["check", str(path), "--json", *extra]) == 2
    out, err = capsys.readouterr()
    obj = json.loads(out)
    assert obj["valid"] is False and obj["street"] is None
    assert all(n in obj["error"] for n in needles)
    _one_line_error(err)


def test_invalid_polygon_json_names_edges(tmp_path, capsys):
    path = tmp_path / "bow.json"
    path.write_text(_street(vertices=[[0, 0], [4, 4], [4, 0], [0, 4]]))
    assert main(["check", str(path), "--json"]) == 2
    obj = json.loads(capsys.readouterr().out)
    assert obj["edges"] == [0, 2] and obj["field"] == "vertices"


def test_file_not_found(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nope.json")]) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert "nope.json: file not found" in line


def test_unknown_example_name(capsys):
    assert main(["check", "no-such-example"]) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert "no-such-example: file not found" in line and "exactstreet examples" in line


def test_directory(tmp_path, capsys):
    assert main(["check", str(tmp_path)]) == 2
    assert "is a directory" in _one_line_error(capsys.readouterr().err)


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="root reads files whatever their mode")
def test_unreadable(tmp_path, capsys):
    path = tmp_path / "secret.json"
    path.write_text(_street())
    path.chmod(0)
    try:
        assert main(["check", str(path)]) == 2
    finally:
        path.chmod(0o600)
    assert "permission denied" in _one_line_error(capsys.readouterr().err)


@pytest.mark.parametrize("argv", [
    ["check"], ["check", "funnel", "--method", "guess"], ["check", "funnel", "--s", "x"],
    ["frobnicate"], ["check", "funnel", "--bogus"], ["--bogus"],
    # int() reads these as 1 and 2; the options take ASCII digits only
    ["check", "funnel", "--s", "\uff11"], ["walk", "funnel", "--max-moves", "\u0662"],
    ["walk", "funnel", "--unit", "\u0662"], ["expect", "funnel", "--tol", "\uff11/9"],
    ["expect", "funnel", "--time-limit", "\uff11"], ["move", "funnel", "--from", "v0",
                                                       "--toward", "\u0662"],
    ["search", "--claim", "street-check", "--budget", "\u0662"],
    ["search", "--claim", "street-check", "--seed", "\uff11"],
    ["search", "--claim", "street-check", "--workers", "\u0662"],
    ["search", "--claim", "street-check", "--batch", "\uff11"],
    ["search", "--claim", "street-check", "--climb", "\u0662"],
    ["search", "--claim", "street-check", "--budget", "0", "--time", "\u0662"],
    ["search", "--claim", "street-check", "--budget", "0", "--time", "nan"],
    ["search", "--claim", "street-check", "--budget", "1", "--out", "/nonexistent/dir/run"],
])
def test_usage_errors(capsys, argv):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and ": error: " in lines[0]
    if any(not a.isascii() for a in argv):
        assert "digit" in lines[0] or "not an exact number" in lines[0], lines[0]


def test_examples_unknown_name(capsys):
    assert main(["examples", "nope"]) == 2
    assert "no bundled example 'nope'" in _one_line_error(capsys.readouterr().err)


# -- through the installed console script ------------------------------------------------------

SCRIPT = console_script()
needs_script = pytest.mark.skipif(SCRIPT is None, reason="console script not installed "
                                  "(pip install -e .)")


def _run(*args, stdin=None):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, input=stdin,
                          timeout=120)


@needs_script
@pytest.mark.parametrize("name", ["float", "self-intersection", "s-equals-t", "wkt-hole",
                                  "giant-literal", "deep-nesting"])
def test_console_script_bad_input(tmp_path, name):
    _, fname, text, extra, needles = next(c for c in CASES if c[0] == name)
    path = tmp_path / fname
    path.write_text(text)
    proc = _run("check", str(path), *extra)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("exactstreet: error: ")
    assert all(n in lines[0] for n in needles)


@needs_script
def test_console_script_missing_file_and_usage():
    proc = _run("check", "/nonexistent/street.json")
    assert proc.returncode == 2 and "file not found" in proc.stderr
    assert "Traceback" not in proc.stderr
    proc = _run("check", "funnel", "--method", "nope")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


@needs_script
def test_console_script_stdin():
    proc = _run("check", "-", stdin='{"vertices": [[0, 0], [1, 0], [0, 0.5]], "s": 0, "t": 1}')
    assert proc.returncode == 2 and "<stdin>: vertices[2][1]" in proc.stderr
