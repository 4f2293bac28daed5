"""Reading and writing streets exactly: JSON, WKT, GeoJSON; round trips, detection, orientation."""

import json
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.errors import InputError
from exactstreet.geometry.kernel import Orientation
from exactstreet.numbers.rational import Q
from exactstreet.streets import examples
from exactstreet.streets.formats import (
    detect_format,
    dump_geojson,
    dump_json,
    dump_wkt,
    input_vertices,
    parse_geojson,
    parse_json,
    parse_text,
    parse_wkt,
    read_street_file,
)


def _pts(vs):
    return [(Q(x), Q(y)) for x, y in vs]


def test_native_json_exact_numbers():
    text = json.dumps({"vertices": [[0, 0], ["7/2", "0"], ["3.5", "1e1"], [-1, "0.25"]],
                       "s": 0, "t": 2})
    inp = parse_json(text, source="x")
    assert input_vertices(inp.polygon) == _pts([(0, 0), (Fraction(7, 2), 0),
                                                (Fraction(7, 2), 10), (-1, Fraction(1, 4))])
    assert (inp.s, inp.t, inp.format) == (0, 2, "json")


def test_native_json_refuses_float_literal_geojson_reads_its_text():
    with pytest.raises(InputError, match=r"vertices\[1\]\[0\]: the JSON float 0.1 is refused"):
        parse_json('{"vertices": [[0, 0], [0.1, 0], [0, 1]]}')
    g = parse_geojson('{"type": "Polygon", "coordinates": '
                      '[[[0, 0], [0.1, 0], [0, 1e-1], [0, 0]]]}')
    # 1/10 exactly, not the binary double Fraction(0.1)
    assert input_vertices(g.polygon)[1] == (Q(1, 10), Q(0))
    assert input_vertices(g.polygon)[2] == (Q(0), Q(1, 10))
    assert Q(1, 10) != Q(Fraction(0.1))


def test_optional_fields_and_missing_st():
    inp = parse_json(json.dumps({"vertices": [[0, 0], [1, 0], [0, 1]], "name": "tri",
                                 "description": "a triangle"}))
    assert (inp.s, inp.t, inp.name, inp.description) == (None, None, "tri", "a triangle")
    with pytest.raises(InputError, match="s is missing"):
        inp.street()
    inp = parse_json(json.dumps({"vertices": [[0, 0], [1, 0], [0, 1]]}), s=0, t=2)
    assert inp.street().t == 2


def test_extra_fields_for_later_subcommands():
    text = json.dumps({"vertices": [[0, 0], [1, 0], [0, 1]], "path": []})
    with pytest.raises(InputError, match="unknown field 'path'"):
        parse_json(text)
    assert parse_json(text, extra_fields=("path",)).polygon.n == 3


def test_options_override_file_indices():
    text = json.dumps({"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "s": 0, "t": 2})
    inp = parse_json(text, s=1, t=3)
    assert (inp.s, inp.t) == (1, 3)


@pytest.mark.parametrize("closing", [True, False])
def test_wkt(closing):
    ring = "0 0, 4 0, 4 3.25, -0.5 3"
    if closing:
        ring += ", 0 0"
    inp = parse_wkt(f"polygon(({ring}))", s=0, t=2)
    assert input_vertices(inp.polygon) == _pts([(0, 0), (4, 0), (4, Fraction(13, 4)),
                                                (Fraction(-1, 2), 3)])
    assert inp.polygon.n == 4


def test_wkt_srid_and_whitespace():
    text = "SRID=4326;\n  POLYGON (\n (0 0,\r\n 1 0, 0 1e0 ) )\n"
    assert parse_wkt(text).polygon.n == 3


def test_geojson_feature_and_collection_properties():
    geom = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
    feat = {"type": "Feature", "properties": {"s": 1, "t": 3, "name": "sq"}, "geometry": geom}
    inp = parse_geojson(json.dumps(feat))
    assert (inp.s, inp.t, inp.name, inp.format) == (1, 3, "sq", "geojson")
    coll = {"type": "FeatureCollection", "features": [feat]}
    assert parse_geojson(json.dumps(coll)).s == 1
    # a GeoJSON object in a .json file is recognised by its "type" key
    assert parse_json(json.dumps(feat)).format == "geojson"
    # options win over properties
    assert parse_geojson(json.dumps(feat), s=0, t=2).s == 0


def test_detect_format():
    assert detect_format("", "a.WKT") == "wkt"
    assert detect_format("", "a.geojson") == "geojson"
    assert detect_format("{}", "noext") == "json"
    assert detect_format("  POLYGON ((", "noext") == "wkt"
    with pytest.raises(InputError, match="cannot tell the format"):
        detect_format("42", "a.txt")


def test_read_file_bom_and_content_detection(tmp_path):
    p = tmp_path / "street"
    p.write_bytes(b"\xef\xbb\xbf" + json.dumps({"vertices": [[0, 0], [1, 0], [0, 1]],
                                                "s": 0, "t": 1}).encode())
    assert read_street_file(p).source == str(p)
    w = tmp_path / "street.txt"
    w.write_text("POLYGON ((0 0, 1 0, 0 1))")
    assert read_street_file(w, s=0, t=1).format == "wkt"


# -- round trips ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", examples.names())
def test_examples_round_trip_all_formats(name):
    inp = parse_json(examples.load(name))
    pts = input_vertices(inp.polygon)
    back = parse_json(dump_json(pts, s=inp.s, t=inp.t, name=inp.name,
                                description=inp.description))
    assert input_vertices(back.polygon) == pts
    assert (back.s, back.t, back.name, back.description) == (inp.s, inp.t, inp.name,
                                                             inp.description)
    assert input_vertices(parse_wkt(dump_wkt(pts)).polygon) == pts
    g = parse_geojson(dump_geojson(pts, s=inp.s, t=inp.t, name=inp.name))
    assert input_vertices(g.polygon) == pts and (g.s, g.t) == (inp.s, inp.t)


def _convex(xs):
    """Points on the parabola y = x^2 (distinct x): a convex polygon, counter-clockwise."""
    xs = sorted(set(xs))
    return [(x, x * x) for x in xs]


@given(st.lists(st.fractions(min_value=-1000, max_value=1000, max_denominator=10**6),
                min_size=3, max_size=12, unique=True), st.booleans())
def test_json_round_trip_rationals(xs, reverse):
    pts = _convex(xs)
    if reverse:
        pts.reverse()
    pts = _pts(pts)
    inp = parse_json(dump_json(pts, s=0, t=len(pts) - 1))
    assert input_vertices(inp.polygon) == pts
    assert inp.polygon.input_orientation == (Orientation.CLOCKWISE if reverse
                                             else Orientation.COUNTERCLOCKWISE)


@given(st.lists(st.integers(-10**6, 10**6), min_size=3, max_size=12, unique=True),
       st.integers(0, 6))
def test_decimal_round_trip_wkt_geojson(ints, places):
    pts = _pts(_convex([Fraction(i, 10**places) for i in ints]))
    assert input_vertices(parse_wkt(dump_wkt(pts)).polygon) == pts
    assert input_vertices(parse_text(dump_geojson(pts), fmt="geojson").polygon) == pts
    assert input_vertices(parse_text(dump_wkt(pts)).polygon) == pts


def test_non_decimal_cannot_be_written_as_wkt():
    with pytest.raises(InputError, match="vertex 1 x: 1/3 has no finite decimal"):
        dump_wkt(_pts([(0, 0), (Fraction(1, 3), 0), (0, 1)]))


def test_clockwise_input_keeps_input_indices():
    ccw = [(0, 0), (4, 0), (4, 4), (0, 4)]
    cw = list(reversed(ccw))
    inp = parse_json(dump_json(_pts(cw), s=1, t=3))
    P = inp.polygon
    assert P.input_orientation == Orientation.CLOCKWISE
    assert input_vertices(P) == _pts(cw)
    street = inp.street()
    assert P.vertices[street.s] == _pts(cw)[1] and P.vertices[street.t] == _pts(cw)[3]


# -- issue 16: repeated keys, digits, where GeoJSON keeps s and t, how files are written -------


def test_a_repeated_key_is_refused_naming_it():
    text = '{"vertices": [[0, 0], [1, 0], [0, 1]], "s": 0, "t": 2, "s": 1}'
    with pytest.raises(InputError, match=r"s: the key 's' appears twice") as info:
        parse_json(text)
    assert info.value.field == "s"
    nested = ('{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": '
              '{"name": "a", "name": "b"}, "geometry": null}]}')
    with pytest.raises(InputError, match=r"appears twice in features\[0\]\.properties") as info:
        parse_geojson(nested)
    assert info.value.field == "features[0].properties.name"
    # the same key in two different objects is no repetition
    ok = {"type": "Feature", "properties": {"type": "x"},
          "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1], [0, 0]]]}}
    assert parse_geojson(json.dumps(ok)).polygon.n == 3


@pytest.mark.parametrize("digit", ["\u0662", "\uff12", "\u0968", "\U0001d7da"])
def test_digits_other_than_ascii_are_refused(digit):
    # int("\u0662") == 2: without the rule these read as the number 2
    assert int(digit) == 2
    for text in (digit, f"1/{digit}", f"{digit}.5", f"1e{digit}"):
        data = {"vertices": [[0, 0], [text, 0], [0, 1]]}
        with pytest.raises(InputError, match=r"vertices\[1\]\[0\].*only ASCII digits"):
            parse_json(json.dumps(data))
        data = {"vertices": [[0, 0], [text, 0], [0, 1]]}
        with pytest.raises(InputError):
            parse_json(json.dumps(data, ensure_ascii=False))


def test_geojson_s_t_at_the_top_level_or_in_properties():
    geom = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
    # issue 16: a Feature with top-level s/t used to say "s is missing"
    feat = {"type": "Feature", "s": 1, "t": 3, "properties": None, "geometry": geom}
    assert (parse_geojson(json.dumps(feat)).s, parse_geojson(json.dumps(feat)).t) == (1, 3)
    assert parse_geojson(json.dumps({**geom, "s": 0, "t": 2})).street().t == 2
    coll = {"type": "FeatureCollection", "s": 2, "t": 0,
            "features": [{"type": "Feature", "properties": {"name": "sq"}, "geometry": geom}]}
    inp = parse_geojson(json.dumps(coll))
    assert (inp.s, inp.t, inp.name) == (2, 0, "sq")
    # in two places: refused, not one picked
    both = {**feat, "properties": {"t": 3}}
    with pytest.raises(InputError, match=r"t is given twice, as t and properties\.t"):
        parse_geojson(json.dumps(both))
    # an error names the place it was read from
    with pytest.raises(InputError, match=r"features\[0\]\.t: vertex index 9 is out of range"):
        parse_geojson(json.dumps({"type": "FeatureCollection", "features": [
            {"type": "Feature", "t": 9, "properties": {}, "geometry": geom}]}))
    # missing: the message says where s and t go
    with pytest.raises(InputError, match=r"s is missing: give \"s\" in the feature's "
                                         r"\"properties\" \(or as a top-level member"):
        parse_geojson(json.dumps(geom)).street()


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002, 0o027])
def test_written_files_honour_the_umask(tmp_path, umask):
    import os

    from exactstreet.files import current_umask, write_atomic

    old = os.umask(umask)
    try:
        assert current_umask() == umask
        write_atomic(tmp_path / "a.txt", "text")
        write_atomic(tmp_path / "b.bin", b"\x00")
        write_atomic(tmp_path / "a.txt", "again")  # replacing keeps the rule
    finally:
        os.umask(old)
    for name in ("a.txt", "b.bin"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask
    assert (tmp_path / "a.txt").read_text() == "again"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin"]  # no temporary left


def test_output_path_rule(tmp_path, monkeypatch):
    from exactstreet.files import DEFAULT_OUTPUT_DIR, check_output_path

    assert check_output_path(tmp_path / "x.svg", "--svg") == tmp_path / "x.svg"
    with pytest.raises(InputError, match=r"--svg .*: the directory .*/no/such does not exist"):
        check_output_path(tmp_path / "no" / "such" / "x.svg", "--svg", create=True)
    assert not (tmp_path / "no").exists()
    with pytest.raises(InputError, match="is a directory"):
        check_output_path(tmp_path, "-o")
    # only exactstreet's own directory is created, one level, and only when asked to
    own = tmp_path / DEFAULT_OUTPUT_DIR / "c.json"
    check_output_path(own, "-o")
    assert not own.parent.exists()
    check_output_path(own, "-o", create=True)
    assert own.parent.is_dir()
    with pytest.raises(InputError, match=f"the directory .*a/{DEFAULT_OUTPUT_DIR} does not"):
        check_output_path(tmp_path / "a" / DEFAULT_OUTPUT_DIR / "c.json", "-o", create=True)
    assert not (tmp_path / "a").exists()
