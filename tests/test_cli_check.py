"""``exactstreet check``: verdicts, exit codes, JSON keys, input indices, --all-pairs."""

import json
import subprocess

import pytest
from console_script import console_script
from reference.all_pairs_reference import all_pairs_reference

from exactstreet.cli import main
from exactstreet.geometry.polygon import Polygon
from exactstreet.streets import examples
from exactstreet.streets.formats import dump_json, input_vertices, parse_json

KEYS = {"valid", "street", "n_vertices", "orientation", "reason", "witness", "s", "t",
        "method", "source", "name", "format"}


def _check_json(capsys, *argv):
    code = main(["check", *argv, "--json"])
    out, err = capsys.readouterr()
    assert err == ""
    return code, json.loads(out)


@pytest.mark.parametrize("name", examples.names())
def test_examples_exit_codes_and_json(capsys, name):
    code, obj = _check_json(capsys, name)
    street = name in examples.STREETS
    assert code == (0 if street else 1)
    assert KEYS <= set(obj)
    assert obj["valid"] is True and obj["street"] is street
    data = json.loads(examples.load(name))
    assert (obj["s"], obj["t"], obj["n_vertices"]) == (data["s"], data["t"],
                                                       len(data["vertices"]))
    if street:
        assert obj["witness"] is None
    else:
        w = obj["witness"]
        assert w["chain"] in ("L", "R")
        assert all(isinstance(c, str) for c in w["point"])
        assert all(isinstance(c, str) for p in w["segment"] for c in p)
        r = w["component"]["reflex_vertex"]
        P = Polygon.from_points([tuple(v) for v in data["vertices"]])
        assert P.is_reflex(P.internal_index(r))  # an input index of a reflex vertex


def test_human_output(capsys):
    assert main(["check", "l-pocket"]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "example l-pocket: 10 vertices, counterclockwise, s = 0, t = 8"
    assert out[1].startswith("not a street: the point")
    assert len(out) == 2


def test_bare_command_runs_the_default_example(capsys, tmp_path, monkeypatch):
    # the main job: certify the default example into ./exactstreet-out/
    monkeypatch.chdir(tmp_path)
    # exit 0: every claim decided; for certify a refutation is a result (docs/cli.md)
    assert main([]) == 0
    assert capsys.readouterr().out.startswith(f"{examples.DEFAULT}:")
    assert (tmp_path / "exactstreet-out" / f"{examples.DEFAULT}.cert.json").is_file()


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("exactstreet ")


def test_examples_command(capsys):
    assert main(["examples"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in examples.names())
    assert main(["examples", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == examples.names()
    assert main(["examples", "funnel"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "funnel"


def _reverse(data):
    """The same street given clockwise: vertex i becomes n - 1 - i."""
    n = len(data["vertices"])
    return {"vertices": data["vertices"][::-1], "s": n - 1 - data["s"], "t": n - 1 - data["t"]}


@pytest.mark.parametrize("name", ["funnel", "spiral", "l-pocket", "comb-pocket",
                                  "degenerate-collinear"])
def test_reversed_input_same_verdict_input_indices(tmp_path, capsys, name):
    data = json.loads(examples.load(name))
    rev = _reverse(data)
    path = tmp_path / "rev.json"
    path.write_text(json.dumps(rev))
    _, a = _check_json(capsys, name)
    _, b = _check_json(capsys, str(path))
    assert a["street"] == b["street"]
    assert {a["orientation"], b["orientation"]} == {"clockwise", "counterclockwise"}
    assert (b["s"], b["t"]) == (rev["s"], rev["t"])
    if b["witness"]:
        r = b["witness"]["component"]["reflex_vertex"]
        P = Polygon.from_points([tuple(v) for v in rev["vertices"]])
        assert P.is_reflex(P.internal_index(r))
        # the chain is geometric (the wall right of the walk s -> t), not orientation-bound
        assert a["witness"]["chain"] == b["witness"]["chain"]


def test_options_override_s_t(capsys):
    code, obj = _check_json(capsys, "spiral", "--s", "1", "--t", "3")
    assert code == 1 and (obj["s"], obj["t"]) == (1, 3)
    code, obj = _check_json(capsys, "spiral-wrong-st", "--s", "0", "--t", "7")
    assert code == 0


@pytest.mark.parametrize("name", ["l-turn", "funnel", "notch", "u-turn", "degenerate-collinear",
                                  "l-pocket"])
@pytest.mark.parametrize("reverse", [False, True])
def test_alternatives_all_pairs(tmp_path, capsys, name, reverse):
    data = json.loads(examples.load(name))
    if reverse:
        data = _reverse(data)
    verts = [tuple(v) for v in data["vertices"]]
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"vertices": data["vertices"]}))  # no s, t needed
    code, obj = _check_json(capsys, str(path), "--all-pairs")
    expected = all_pairs_reference(verts)
    assert [tuple(p) for p in obj["pairs"]] == expected
    assert obj["street"] is None and obj["n_pairs"] == len(expected)
    assert code == (0 if expected else 1)


def test_all_pairs_with_given_pair_and_human_output(capsys):
    assert main(["check", "l-pocket", "--all-pairs"]) == 1  # l-pocket's own s, t fail
    out = capsys.readouterr().out
    assert "vertex pairs" in out and "  s = 0: t in" in out


def test_method_visibility_agrees(capsys):
    pytest.importorskip("exactstreet.streets.street_by_visibility")
    for name in ("funnel", "l-pocket", "notch"):
        a = _check_json(capsys, name)
        b = _check_json(capsys, name, "--method", "visibility")
        assert a[0] == b[0] and b[1]["method"] == "visibility"


def test_method_visibility_all_pairs(capsys):
    pytest.importorskip("exactstreet.streets.street_by_visibility")
    _, a = _check_json(capsys, "l-turn", "--all-pairs")
    _, b = _check_json(capsys, "l-turn", "--all-pairs", "--method", "visibility")
    assert a["pairs"] == b["pairs"]


def test_formats_through_the_cli(tmp_path, capsys):
    inp = parse_json(examples.load("funnel"))
    pts = input_vertices(inp.polygon)
    from exactstreet.streets.formats import dump_geojson, dump_wkt

    (tmp_path / "f.wkt").write_text(dump_wkt(pts))
    (tmp_path / "f.geojson").write_text(dump_geojson(pts, s=inp.s, t=inp.t))
    (tmp_path / "f.json").write_text(dump_json(pts, s=inp.s, t=inp.t))
    code, obj = _check_json(capsys, str(tmp_path / "f.wkt"), "--s", "0", "--t", "5")
    assert code == 0 and obj["format"] == "wkt"
    code, obj = _check_json(capsys, str(tmp_path / "f.geojson"))
    assert code == 0 and obj["format"] == "geojson" and obj["s"] == 0
    assert _check_json(capsys, str(tmp_path / "f.json"))[0] == 0


def test_json_output_is_exact(tmp_path, capsys):
    # l-pocket scaled by 1/3: the witness has non-integer coordinates, written as "p/q"
    data = json.loads(examples.load("l-pocket"))
    verts = [[f"{x}/3", f"{y}/3"] for x, y in data["vertices"]]
    path = tmp_path / "q.json"
    path.write_text(json.dumps({"vertices": verts, "s": data["s"], "t": data["t"]}))
    code, obj = _check_json(capsys, str(path))
    assert code == 1
    w = obj["witness"]
    coords = [*w["point"], *w["segment"][0], *w["segment"][1]]
    assert all(isinstance(c, str) for c in coords) and any("/" in c for c in coords)
    assert "." not in "".join(coords)


SCRIPT = console_script()


@pytest.mark.skipif(SCRIPT is None, reason="console script not installed (pip install -e .)")
def test_console_script(tmp_path):
    proc = subprocess.run([SCRIPT, "check", "comb-pocket", "--json"], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 1 and json.loads(proc.stdout)["street"] is False
    proc = subprocess.run([SCRIPT], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 0 and "street" in proc.stdout and "refuted" in proc.stdout
