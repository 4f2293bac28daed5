"""Reading and writing streets: exactstreet's JSON format, WKT and GeoJSON, all exact.

Based on: docs/design.md sections 2.1 and 2.2; ``docs/format.md`` is the user-facing description of
everything here.  Three input formats:

* **exactstreet JSON** ``{"vertices": [[x, y], ...], "s": i, "t": j}`` with optional ``"name"``
  and ``"description"``.  A coordinate is a JSON integer or a string holding an integer, a
  fraction ``"p/q"`` or an exact decimal ``"-2.375"``.  A JSON float literal (``0.1``, ``1e3``)
  is refused: this format promises exactness, and a reader that goes through a binary float
  would silently change ``0.1``.
* **WKT** ``POLYGON ((x y, x y, ...))``: decimal numbers, read exactly from their text.  The
  closing point may be repeated or not.  Holes, ``MULTIPOLYGON``, ``Z``/``M`` coordinates and
  ``EMPTY`` are refused.
* **GeoJSON** (RFC 7946): a ``Polygon`` geometry, a ``Feature`` holding one, or a
  ``FeatureCollection`` of exactly one such feature.  GeoJSON coordinates are JSON numbers, so
  here a float literal is accepted and read as the exact decimal its *text* spells (``0.1`` is
  1/10, not the binary double nearest to it): the JSON is parsed with hooks that keep the text.
  ``s``, ``t``, ``name`` and ``description`` may be given in a feature's ``properties`` or as
  top-level members of the GeoJSON object (given in two places, they are refused).

Every refusal is an :class:`~exactstreet.errors.InputError` whose message names the element at
fault in the terms of the file: ``vertices[3][0]``, ``geometry.coordinates[0][5][1]``,
``WKT point 4``, ``line 3, column 17``.  Vertex numbers in polygon errors (``vertex 7 repeats
vertex 3``) are positions in the vertex list as given (a repeated closing point removed).

Indices: ``s`` and ``t`` are always *input* indices (positions in the vertex list as given);
:class:`~exactstreet.geometry.polygon.Polygon` stores vertices counter-clockwise and translates with
:meth:`~exactstreet.geometry.polygon.Polygon.input_index`.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from ..errors import InputError, InvalidPolygonError
from ..files import DuplicateKeyError, strict_json_loads
from ..geometry.kernel import Point
from ..geometry.polygon import Polygon
from ..numbers.rational import MAX_BITS, Q, parse_rational, rational_to_str
from .street import Street

__all__ = [
    "FORMATS",
    "MAX_FILE_BYTES",
    "NATIVE_FIELDS",
    "StreetInput",
    "detect_format",
    "dump_geojson",
    "dump_json",
    "dump_wkt",
    "input_vertices",
    "parse_geojson",
    "parse_json",
    "parse_text",
    "parse_wkt",
    "read_street_file",
]

Format = Literal["json", "wkt", "geojson"]

#: The formats :func:`parse_text` understands.
FORMATS: tuple[Format, ...] = ("json", "wkt", "geojson")

#: Fields of the exactstreet JSON format; any other top-level key is refused (a typo such as
#: ``"vertex"`` must not be ignored silently).
NATIVE_FIELDS = ("vertices", "s", "t", "name", "description", "walk")

#: Largest input file read, in bytes (a 10 000-vertex street is about 200 kB).
MAX_FILE_BYTES = 64 * 2**20

#: Longest number literal kept from JSON text: anything longer is over :data:`MAX_BITS` anyway
#: (a 128-bit integer has 39 digits), and Python refuses to convert integers of over 4300 digits.
_MAX_LITERAL = 200

_EXTENSIONS: dict[str, Format] = {".json": "json", ".geojson": "geojson", ".wkt": "wkt"}
_GEOJSON_TYPES = frozenset({
    "Point", "MultiPoint", "LineString", "MultiLineString", "Polygon", "MultiPolygon",
    "GeometryCollection", "Feature", "FeatureCollection",
})


# -- the result ------------------------------------------------------------------------------


@dataclass(frozen=True)
class StreetInput:
    """A validated polygon read from a file, with the optional ``s`` and ``t`` it names.

    ``s`` and ``t`` are input indices (``None`` when absent: drawing a polygon needs neither);
    when both are present they are distinct and in range.  ``source`` names where it came from
    (a path, ``example funnel``, ``<stdin>``).
    """

    polygon: Polygon
    s: int | None
    t: int | None
    source: str
    format: Format
    name: str | None = None
    description: str | None = None
    #: The optional ``walk`` object of the exactstreet JSON format: the walk parameters an
    #: instance was found with (a saved counterexample), read by ``walk`` and ``certify``
    #: (docs/format.md); ``None`` when absent.
    walk: dict[str, Any] | None = None

    def street(self) -> Street:
        """The street ``(P, s, t)``; raises :class:`InputError` naming a missing ``s``/``t``."""
        for field, value in (("s", self.s), ("t", self.t)):
            if value is None:
                where = {"json": f'a top-level field "{field}"',
                         "geojson": f'"{field}" in the feature\'s "properties" (or as a '
                                    "top-level member of the GeoJSON object)",
                         }.get(self.format)
                how = f"give {where} or --{field}" if where else \
                    f"WKT cannot carry it: give --{field}"
                raise InputError(f"{self.source}: {field} is missing: {how}", field=field)
        return Street.from_input(self.polygon, self.s, self.t)

    @property
    def label(self) -> str:
        """A short name for messages: the ``name`` field, else the source."""
        return self.name or self.source


def input_vertices(polygon: Polygon) -> list[Point]:
    """The vertices in input order (undoing the counter-clockwise normalisation)."""
    return [polygon.vertices[polygon.internal_index(i)] for i in range(polygon.n)]


# -- JSON with exactness-preserving hooks ----------------------------------------------------


class _Literal:
    """A JSON number literal kept as text, so no binary float is ever made from it."""

    __slots__ = ("text", "kind")

    def __init__(self, text: str, kind: str) -> None:
        self.text = text
        self.kind = kind  # "float", "int" (too long to convert) or "constant" (NaN, Infinity)

    def __repr__(self) -> str:
        return self.text


def _parse_int(text: str) -> int | _Literal:
    return _Literal(text, "int") if len(text) > _MAX_LITERAL else int(text)


def _load_json(text: str, source: str) -> Any:
    try:
        return strict_json_loads(
            text,
            parse_float=lambda t: _Literal(t, "float"),
            parse_int=_parse_int,
            parse_constant=lambda t: _Literal(t, "constant"),
        )
    except DuplicateKeyError as exc:
        raise InputError(f"{source}: {exc}", field=exc.field) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{source}: malformed JSON at line {exc.lineno}, column {exc.colno}: "
                         f"{exc.msg}", field="json") from None
    except RecursionError:
        raise InputError(f"{source}: malformed JSON: nested too deeply", field="json") from None


def _describe_type(value: object) -> str:
    if isinstance(value, _Literal):
        return {"float": "a float", "int": "an integer", "constant": value.text}[value.kind]
    return {
        dict: "an object", list: "an array", str: "a string", bool: "a boolean",
        int: "an integer", type(None): "null",
    }.get(type(value), type(value).__name__)


def _number(value: object, field: str, *, floats: bool) -> Any:
    """One exact coordinate.  ``floats``: accept a JSON float literal, exactly from its text."""
    if isinstance(value, _Literal):
        if value.kind == "constant":
            raise InputError(f"{field}: {value.text} is not a finite number", field=field)
        if value.kind == "int":
            raise InputError(f"{field}: integer of {len(value.text)} digits is too large: "
                             f"numerator and denominator must each fit in {MAX_BITS} bits",
                             field=field)
        if not floats:
            raise InputError(
                f"{field}: the JSON float {value.text} is refused (this format is exact); write "
                f'it as a string, "{value.text}", or as "p/q"', field=field)
        return parse_rational(value.text, field)
    if isinstance(value, str) and floats:
        raise InputError(f"{field}: expected a JSON number, got a string", field=field)
    return parse_rational(value, field)


def _vertex_list(raw: object, field: str, *, floats: bool, closed: str) -> list[Point]:
    """Vertices from a JSON array of ``[x, y]`` pairs.

    ``closed``: ``"optional"`` drops a repeated closing point, ``"required"`` demands it
    (GeoJSON linear rings), ``"no"`` keeps every point (the native format).
    """
    if not isinstance(raw, list):
        raise InputError(f"{field}: expected an array of [x, y] pairs, got {_describe_type(raw)}",
                         field=field)
    pts: list[Point] = []
    for i, item in enumerate(raw):
        where = f"{field}[{i}]"
        if not isinstance(item, list):
            raise InputError(f"{where}: expected an [x, y] pair, got {_describe_type(item)}",
                             field=where)
        if len(item) != 2:
            extra = " (only 2D coordinates are accepted)" if len(item) > 2 else ""
            raise InputError(f"{where}: expected 2 coordinates [x, y], got {len(item)}{extra}",
                             field=where)
        pts.append((_number(item[0], f"{where}[0]", floats=floats),
                    _number(item[1], f"{where}[1]", floats=floats)))
    return _close_ring(pts, field, closed)


def _close_ring(pts: list[Point], field: str, closed: str) -> list[Point]:
    if closed == "no" or len(pts) < 2:
        return pts
    if pts[0] == pts[-1]:
        return pts[:-1]
    if closed == "required":
        raise InputError(f"{field}: a GeoJSON linear ring must end with its first point "
                         f"(RFC 7946 section 3.1.6)", field=field)
    return pts


def _index(value: object, field: str, source: str) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"{source}: {field}: expected a vertex index (an integer), got "
                         f"{_describe_type(value)}", field=field)
    return value


def _text(value: object, field: str, source: str) -> str | None:
    if value is None or isinstance(value, str):
        return value
    raise InputError(f"{source}: {field}: expected a string, got {_describe_type(value)}",
                     field=field)


def _sourced(exc: InputError, source: str) -> InputError:
    return InputError(f"{source}: {exc}", field=exc.field)


def _build(pts: list[Point], *, s: object, t: object, source: str, fmt: Format,
           name: str | None = None, description: str | None = None,
           s_field: str = "s", t_field: str = "t") -> StreetInput:
    try:
        polygon = Polygon.from_points(pts)
    except InvalidPolygonError as exc:
        raise InvalidPolygonError(f"{source}: {exc}", vertices=exc.vertices,
                                  edges=exc.edges) from None
    si, ti = _index(s, s_field, source), _index(t, t_field, source)
    n = polygon.n
    for field, value in ((s_field, si), (t_field, ti)):
        if value is not None and not 0 <= value < n:
            raise InputError(f"{source}: {field}: vertex index {value} is out of range "
                             f"0..{n - 1}", field=field)
    if si is not None and si == ti:
        raise InputError(f"{source}: s and t must be distinct vertices, both are {si}",
                         field=t_field)
    return StreetInput(polygon, si, ti, source, fmt, name, description)


# -- the three readers ---------------------------------------------------------------------


def parse_json(text: str, *, source: str = "<json>", s: int | None = None,
               t: int | None = None, extra_fields: Sequence[str] = ()) -> StreetInput:
    """Read the exactstreet JSON format (or GeoJSON, recognised by its ``"type"`` key).

    ``s``/``t`` given here override the file's.  ``extra_fields`` names further top-level keys a
    caller accepts (they are ignored here).  Raises :class:`InputError` naming the field.

    >>> P = parse_json('{"vertices": [[0, 0], ["4", 0], [4, "7/2"]], "s": 0, "t": 2}')
    >>> P.polygon.vertices[2], P.s, P.t
    ((mpq(4,1), mpq(7,2)), 0, 2)
    """
    data = _load_json(text, source)
    if isinstance(data, dict) and "type" in data:
        return _geojson_from(data, source=source, s=s, t=t)
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a JSON object with a \"vertices\" field, got "
                         f"{_describe_type(data)}", field="json")
    allowed = set(NATIVE_FIELDS) | set(extra_fields)
    for key in data:
        if key not in allowed:
            raise InputError(f"{source}: unknown field {key!r} (allowed: "
                             f"{', '.join(sorted(allowed))})", field=str(key))
    if "vertices" not in data:
        raise InputError(f"{source}: missing field \"vertices\"", field="vertices")
    try:
        pts = _vertex_list(data["vertices"], "vertices", floats=False, closed="no")
    except InputError as exc:
        raise _sourced(exc, source) from None
    walk = data.get("walk")
    if walk is not None and not isinstance(walk, dict):
        raise InputError(f"{source}: walk: expected an object of walk parameters, got "
                         f"{_describe_type(walk)}", field="walk")
    out = _build(pts, s=data.get("s") if s is None else s, t=data.get("t") if t is None else t,
                 source=source, fmt="json",
                 name=_text(data.get("name"), "name", source),
                 description=_text(data.get("description"), "description", source))
    return out if walk is None else replace(out, walk=walk)


def parse_geojson(text: str, *, source: str = "<geojson>", s: int | None = None,
                  t: int | None = None) -> StreetInput:
    """Read a GeoJSON ``Polygon``, ``Feature`` or one-feature ``FeatureCollection``.

    Numbers are read exactly from their text (``0.1`` is 1/10).  ``s``, ``t`` come from the
    arguments, else from the feature's ``properties``.

    >>> g = '{"type": "Polygon", "coordinates": [[[0, 0], [0.5, 0], [0, 1], [0, 0]]]}'
    >>> parse_geojson(g, s=0, t=1).polygon.vertices[1]
    (mpq(1,2), mpq(0,1))
    """
    data = _load_json(text, source)
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a GeoJSON object, got {_describe_type(data)}",
                         field="type")
    return _geojson_from(data, source=source, s=s, t=t)


#: Members exactstreet reads from a GeoJSON file besides the geometry.
_GEOJSON_MEMBERS = ("s", "t", "name", "description")


def _geojson_member(places: Sequence[tuple[str, Mapping[str, Any]]], key: str, source: str
                    ) -> tuple[object, str]:
    """``key``'s value and path among the objects that may hold it (the feature's properties,
    or a top-level member of the feature, the collection or the geometry: RFC 7946 section 6.1
    allows foreign members); given in two places, it is refused rather than one picked."""
    hits = [(f"{prefix}{key}", m[key]) for prefix, m in places if key in m]
    if len(hits) > 1:
        raise InputError(f"{source}: {key} is given twice, as {hits[0][0]} and {hits[1][0]}: "
                         "give it once", field=hits[1][0])
    if not hits:
        return None, key
    return hits[0][1], hits[0][0]


def _geojson_from(data: dict, *, source: str, s: int | None, t: int | None) -> StreetInput:
    kind = data.get("type")
    path = ""
    props: Mapping[str, Any] = {}
    places: list[tuple[str, Mapping[str, Any]]] = [("", data)]
    if kind == "FeatureCollection":
        feats = data.get("features")
        if not isinstance(feats, list) or len(feats) != 1:
            count = len(feats) if isinstance(feats, list) else 0
            raise InputError(f"{source}: features: a FeatureCollection must hold exactly one "
                             f"feature, got {count}", field="features")
        data, path = feats[0], "features[0]."
        if not isinstance(data, dict):
            raise InputError(f"{source}: {path[:-1]}: expected a Feature object", field=path[:-1])
        places.append((path, data))
        kind = data.get("type")
    if kind == "Feature":
        props = data.get("properties") or {}
        if not isinstance(props, dict):
            raise InputError(f"{source}: {path}properties: expected an object or null",
                             field=f"{path}properties")
        places.append((f"{path}properties.", props))
        data, path = data.get("geometry"), path + "geometry."
        if not isinstance(data, dict):
            raise InputError(f"{source}: {path[:-1]}: expected a Polygon geometry, got "
                             f"{_describe_type(data)}", field=path[:-1])
        places.append((path, data))
        kind = data.get("type")
    if kind != "Polygon":
        hint = (": give one Polygon" if kind == "MultiPolygon" else "")
        shown = kind if isinstance(kind, str) else _describe_type(kind)
        raise InputError(f"{source}: {path}type: expected a GeoJSON Polygon, got {shown}{hint}",
                         field=f"{path}type")
    field = f"{path}coordinates"
    rings = data.get("coordinates")
    if not isinstance(rings, list) or not rings:
        raise InputError(f"{source}: {field}: expected an array holding one linear ring",
                         field=field)
    if len(rings) > 1:
        raise InputError(f"{source}: {field}: the polygon has {len(rings) - 1} hole(s); only a "
                         f"polygon without holes is accepted", field=field)
    try:
        pts = _vertex_list(rings[0], f"{field}[0]", floats=True, closed="required")
    except InputError as exc:
        raise _sourced(exc, source) from None
    got = {key: _geojson_member(places, key, source) for key in _GEOJSON_MEMBERS}
    return _build(pts, s=got["s"][0] if s is None else s,
                  t=got["t"][0] if t is None else t, source=source, fmt="geojson",
                  name=_text(*got["name"], source),
                  description=_text(*got["description"], source),
                  s_field="s" if s is not None else got["s"][1],
                  t_field="t" if t is not None else got["t"][1])


_WKT_TOKEN = re.compile(
    r"\s*(?:(?P<num>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<word>[A-Za-z]+)"
    r"|(?P<punct>[(),;=])|(?P<bad>\S))")


def _line_col(text: str, pos: int) -> str:
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return f"line {line}, column {col}"


def parse_wkt(text: str, *, source: str = "<wkt>", s: int | None = None,
              t: int | None = None) -> StreetInput:
    """Read a WKT ``POLYGON ((x y, ...))`` (optionally ``SRID=n;`` first), exactly.

    >>> parse_wkt("POLYGON ((0 0, 4 0, 0 3.5, 0 0))", s=0, t=1).polygon.vertices[2]
    (mpq(0,1), mpq(7,2))
    """
    toks: list[tuple[str, str, int]] = []
    pos = 0
    while pos < len(text):
        m = _WKT_TOKEN.match(text, pos)
        if m is None:  # only trailing whitespace is left
            break
        kind = m.lastgroup or "bad"
        if kind == "bad":
            raise InputError(f"{source}: WKT: unexpected character {m[kind]!r} at "
                             f"{_line_col(text, m.start(kind))}", field="wkt")
        toks.append((kind, m[kind], m.start(kind)))
        pos = m.end()
    k = 0

    def where(i: int) -> str:
        return _line_col(text, toks[i][2]) if i < len(toks) else "the end of the text"

    def expect(value: str) -> None:
        nonlocal k
        if k >= len(toks) or toks[k][1] != value:
            got = repr(toks[k][1]) if k < len(toks) else "the end"
            raise InputError(f"{source}: WKT: expected {value!r} at {where(k)}, got {got}",
                             field="wkt")
        k += 1

    if toks[:1] and toks[0][1].upper() == "SRID":
        k = 1
        expect("=")
        if k < len(toks) and toks[k][0] == "num":
            k += 1
        expect(";")
    if k >= len(toks) or toks[k][0] != "word":
        raise InputError(f"{source}: WKT: expected POLYGON at {where(k)}", field="wkt")
    word = toks[k][1].upper()
    if word != "POLYGON":
        hint = ": give one POLYGON" if word == "MULTIPOLYGON" else ""
        raise InputError(f"{source}: WKT: expected POLYGON, got {toks[k][1]}{hint}",
                         field="wkt")
    k += 1
    if k < len(toks) and toks[k][0] == "word":
        extra = toks[k][1].upper()
        if extra == "EMPTY":
            raise InputError(f"{source}: WKT: POLYGON EMPTY has no vertices", field="wkt")
        raise InputError(f"{source}: WKT: POLYGON {toks[k][1]} is refused: only 2D "
                         "coordinates (x y) are accepted", field="wkt")
    expect("(")
    expect("(")
    pts: list[Point] = []
    while True:
        nums = []
        start = k
        while k < len(toks) and toks[k][0] == "num":
            nums.append(toks[k][1])
            k += 1
        i = len(pts)
        if len(nums) != 2:
            raise InputError(f"{source}: WKT point {i}: expected 2 coordinates 'x y' at "
                             f"{where(start)}, got {len(nums)}", field=f"point {i}")
        try:
            pts.append((parse_rational(nums[0], f"WKT point {i} x"),
                        parse_rational(nums[1], f"WKT point {i} y")))
        except InputError as exc:
            raise _sourced(exc, source) from None
        if k < len(toks) and toks[k][1] == ",":
            k += 1
            continue
        expect(")")
        break
    if k < len(toks) and toks[k][1] == ",":
        holes = 0
        depth = 1
        for _kind, value, _pos in toks[k:]:
            if value == "(" and depth == 1:
                holes += 1
            depth += {"(": 1, ")": -1}.get(value, 0)
        raise InputError(f"{source}: WKT: the polygon has {holes} hole(s); only a polygon "
                         "without holes is accepted", field="wkt")
    expect(")")
    if k < len(toks):
        raise InputError(f"{source}: WKT: unexpected {toks[k][1]!r} at {where(k)} after the "
                         "polygon", field="wkt")
    pts = _close_ring(pts, "wkt", "optional")
    return _build(pts, s=s, t=t, source=source, fmt="wkt")


# -- detection and files ---------------------------------------------------------------------


def detect_format(text: str, name: str = "") -> Format:
    """The format of ``text``: by the extension of ``name`` (``.json``, ``.geojson``,
    ``.wkt``), else by content (``{`` starts JSON, a word starts WKT).  A ``.json`` file whose
    object has a ``"type"`` key is read as GeoJSON by :func:`parse_json`."""
    ext = os.path.splitext(name)[1].lower()
    if ext in _EXTENSIONS:
        return _EXTENSIONS[ext]
    head = text.lstrip()[:1]
    if head in ("{", "["):
        return "json"
    if head.isalpha():
        return "wkt"
    raise InputError(f"{name or 'input'}: cannot tell the format: expected JSON (starting with "
                     "'{') or WKT (starting with POLYGON)", field="format")


def parse_text(text: str, *, source: str = "<input>", fmt: Format | None = None,
               s: int | None = None, t: int | None = None) -> StreetInput:
    """Read a street from ``text`` in ``fmt`` (detected when ``None``); see the module doc."""
    fmt = fmt or detect_format(text, source)
    if fmt == "json":
        return parse_json(text, source=source, s=s, t=t)
    if fmt == "geojson":
        return parse_geojson(text, source=source, s=s, t=t)
    if fmt == "wkt":
        return parse_wkt(text, source=source, s=s, t=t)
    raise InputError(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})", field="format")


def read_street_file(path: str | os.PathLike[str], *, fmt: Format | None = None,
                     s: int | None = None, t: int | None = None,
                     source: str | None = None) -> StreetInput:
    """Read a street from a file; every failure is an :class:`InputError` naming the file."""
    p = Path(path)
    name = source or str(path)
    try:
        size = p.stat().st_size
        if p.is_dir():
            raise InputError(f"{name}: is a directory, not a file", field="file")
        if size > MAX_FILE_BYTES:
            raise InputError(f"{name}: file is too large ({size} bytes; at most "
                             f"{MAX_FILE_BYTES})", field="file")
        data = p.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{name}: file not found", field="file") from None
    except PermissionError:
        raise InputError(f"{name}: cannot read the file: permission denied",
                         field="file") from None
    except OSError as exc:
        raise InputError(f"{name}: cannot read the file: {exc.strerror or exc}",
                         field="file") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: not UTF-8 text (byte {exc.start})", field="file") from None
    if not text.strip():
        raise InputError(f"{name}: the file is empty", field="file")
    return parse_text(text, source=name, fmt=fmt or detect_format(text, str(path)), s=s, t=t)


# -- writers ---------------------------------------------------------------------------------


def _exact_decimal(q: Any) -> str | None:
    """The finite decimal text of ``q`` when there is one (denominator ``2^a 5^b``)."""
    num, den = int(q.numerator), int(q.denominator)
    twos = fives = 0
    d = den
    while d % 2 == 0:
        d //= 2
        twos += 1
    while d % 5 == 0:
        d //= 5
        fives += 1
    if d != 1:
        return None
    digits = max(twos, fives)
    if digits == 0:
        return str(num)
    scaled = num * 10**digits // den
    sign = "-" if scaled < 0 else ""
    whole, frac = divmod(abs(scaled), 10**digits)
    return f"{sign}{whole}.{frac:0{digits}d}"


def _decimal_or_fail(q: Any, what: str) -> str:
    text = _exact_decimal(Q(q))
    if text is None:
        raise InputError(f"{what}: {rational_to_str(Q(q))} has no finite decimal expansion, so "
                         "it cannot be written exactly in this format (use exactstreet JSON)",
                         field=what)
    return text


def dump_json(points: Sequence[Point], *, s: int | None = None, t: int | None = None,
              name: str | None = None, description: str | None = None) -> str:
    """The exactstreet JSON text: integers as JSON integers, other rationals as ``"p/q"``."""
    def coord(v: Any) -> int | str:
        q = Q(v)
        return int(q.numerator) if q.denominator == 1 else rational_to_str(q)

    out: dict[str, Any] = {}
    if name is not None:
        out["name"] = name
    if description is not None:
        out["description"] = description
    verts = ",\n    ".join(json.dumps([coord(x), coord(y)]) for x, y in points)
    body = [f'  "{k}": {json.dumps(v)}' for k, v in out.items()]
    body.append(f'  "vertices": [\n    {verts}\n  ]')
    body += [f'  "{k}": {v}' for k, v in (("s", s), ("t", t)) if v is not None]
    return "{\n" + ",\n".join(body) + "\n}\n"


def dump_wkt(points: Sequence[Point]) -> str:
    """WKT ``POLYGON ((...))`` with the closing point repeated; raises :class:`InputError` for a
    coordinate without a finite decimal expansion (WKT has no fractions)."""
    ring = [*points, points[0]]
    body = ", ".join(f"{_decimal_or_fail(x, f'vertex {i % len(points)} x')} "
                     f"{_decimal_or_fail(y, f'vertex {i % len(points)} y')}"
                     for i, (x, y) in enumerate(ring))
    return f"POLYGON (({body}))\n"


def dump_geojson(points: Sequence[Point], *, s: int | None = None, t: int | None = None,
                 name: str | None = None) -> str:
    """A GeoJSON ``Feature`` (ring closed, numbers written as exact decimal literals, ``s``,
    ``t``, ``name`` in its properties).  Raises like :func:`dump_wkt`."""
    ring = [*points, points[0]]
    coords = ", ".join(f"[{_decimal_or_fail(x, f'vertex {i % len(points)} x')}, "
                       f"{_decimal_or_fail(y, f'vertex {i % len(points)} y')}]"
                       for i, (x, y) in enumerate(ring))
    props = {k: v for k, v in (("name", name), ("s", s), ("t", t)) if v is not None}
    return ('{"type": "Feature", "properties": ' + json.dumps(props) +
            ', "geometry": {"type": "Polygon", "coordinates": [[' + coords + "]]}}\n")
