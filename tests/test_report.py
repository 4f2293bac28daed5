"""The HTML report (:mod:`exactstreet.report.report`): funnel stages read from the commands, the
stops drawn, exact table figures, a self-contained page with the documented ids and classes
(``docs/report.md``), and a real headless browser (Debian's ``chromium``) rendering it.

The hand-checked walk: ``funnel`` (a T: ``s = (1, -1)`` at the bottom of the stem, ``t`` at the
far end of the left arm).  From ``s`` both stem corners are gaps (a funnel): the deterministic
strategy walks stage 1 (``a_1 = 1``) toward ``g_r`` = vertex 2, stage 2 (``a_2 = 3``) toward
``g_l`` = vertex 7, stage 3 (``a_3 = 6``) toward ``g_r`` again, cut short where ``t`` comes into
sight; then it walks to ``t``, stopping once at the stem's corner ``(0, 4)`` (where the stem's
gaps change) and once at ``t``.
"""

import html.parser
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
import zlib
from fractions import Fraction
from types import SimpleNamespace

import pytest

from exactstreet import claims, registry
from exactstreet.errors import InputError
from exactstreet.numbers.algebraic import sqrt
from exactstreet.numbers.rational import Q
from exactstreet.report import report
from exactstreet.report.draw import COLOURS
from exactstreet.robot.sensor import MoveToTarget, MoveToward
from exactstreet.streets import examples, formats


def _street(name):
    return formats.parse_json(examples.load(name)).street()


@pytest.fixture(scope="module")
def funnel():
    street = _street("funnel")
    entries = []
    for strategy in ("deterministic", "randomized"):
        p = claims.WalkParams(strategy=strategy, seed=1 if strategy == "randomized" else None)
        wanted = ["terminates", "target-behind"]
        if strategy == "deterministic":
            wanted = ["street-check", *wanted, "det-ratio-9"]
        entries += [(c, p, registry.decide(street, c, p)) for c in wanted]
        if strategy == "randomized":  # one draw against 1 + 3/ln 2 (not the expectation)
            w = entries[-2][2].walk
            entries.append(("rand-ratio-5.33-draw", p, claims.Decision(claims.rand_ratio(w), w)))
    certified = {("det-ratio-9", "deterministic"), ("terminates", "randomized")}
    page = report.render_report(street, entries, title="funnel report", source="example funnel",
                                certificate="funnel.cert.json", certificate_sha256="ab" * 32,
                                certified=certified)
    return SimpleNamespace(street=street, entries=entries, page=page,
                           views=report.walks_of(entries))


class _Collector(html.parser.HTMLParser):
    """Every start tag with its attributes, and the text of each table's cells."""

    def __init__(self):
        super().__init__()
        self.tags = []
        self.tables = {}
        self._table = None
        self._row = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a))
        if tag == "table":
            self._table = self.tables.setdefault(a.get("id"), [])
        elif tag == "tr" and self._table is not None:
            self._row = []
            self._table.append(self._row)
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
            self._row.append(self._cell)

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self._cell = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def _parse(page):
    c = _Collector()
    c.feed(page)
    ids = {a["id"] for _t, a in c.tags if "id" in a}
    classes = {k for _t, a in c.tags for k in a.get("class", "").split()}
    tables = {k: [["".join(cell).strip() for cell in row] for row in rows]
              for k, rows in c.tables.items()}
    return c.tags, ids, classes, tables


# -- what a walk is made of ---------------------------------------------------------------------


def test_funnel_stages(funnel):
    det = funnel.views[0]
    assert det.strategy == "deterministic"
    assert [s.record.command.length if isinstance(s.record.command, MoveToward) else None
            for s in det.walk.steps] == [1, 3, 6, None, None]
    assert report.move_stages(det.walk) == ["stage-1", "stage-2", "stage-3", "target", "target"]
    # s, the stops at event points (t sighted after move 3, the merge at (0, 4) after move 4);
    # move 4's stop is also the last stop before t
    assert [s.record.reason for s in det.walk.steps] == ["length", "length", "event", "event",
                                                        "reached"]
    assert det.stops == (0, 3, 4)


def _walk_of(*commands):
    return SimpleNamespace(steps=[SimpleNamespace(record=SimpleNamespace(command=c))
                                  for c in commands])


def test_stages_from_commands():
    # a_1 = 1, a_2 = 3, a_3 = 6, a_4 = 12; a resume keeps the stage it interrupts; a length
    # that is no a_i is reported as unknown, never guessed; None: toward the one known gap
    w = _walk_of(MoveToward(1, None), MoveToward(1, Fraction(1)), MoveToward(2, Fraction(3)),
                 MoveToward(3, None, resume=True), MoveToward(1, Fraction(12)),
                 MoveToward(1, Fraction(5)), MoveToward(1, None, resume=True), MoveToTarget())
    assert report.move_stages(w) == ["approach", "stage-1", "stage-2", "stage-2", "stage-4",
                                     "stage-?", "stage-?", "target"]
    # a randomized stage has the same length a_i, scaled by the drawn factor
    w = _walk_of(MoveToward(1, Fraction(1), None, factor=Fraction(3, 2)),
                 MoveToward(2, Fraction(3), None, factor=Fraction(3, 2)))
    assert report.move_stages(w) == ["stage-1", "stage-2"]


def test_number_text_is_exact():
    assert report.number_text(Q(-12, 5)) == "-12/5"
    assert report.number_text(7) == "7"
    assert report.number_text(sqrt(2), 12) == "≈1.414213562373"
    assert report.number_text(sqrt(4)) == "2"  # a root of a rational square folds to it
    assert report.number_text(sqrt(2) * sqrt(2), 3) == "2"  # an expression proved equal to 2
    assert report.number_text(sqrt(2) + Q(1, 10**12), 6) == "≈1.414214"  # rounded, marked
    assert report.point_text((Q(1, 2), sqrt(3)), 3) == "(1/2, ≈1.732)"


# -- the page -----------------------------------------------------------------------------------


def test_page_has_the_documented_elements(funnel):
    tags, ids, classes, tables = _parse(funnel.page)
    assert {"street", "street-randomized", "claims", "events", "moves", "walk-deterministic",
            "walk-randomized", "certificate-path", "certificate-sha256",
            "visibility-deterministic-0", "visibility-deterministic-3"} <= ids
    assert {"chain-L", "chain-R", "s", "t", "shortest-path", "path", "path-stage-1",
            "path-stage-2", "path-stage-3", "path-target", "event", "event-target-seen",
            "visibility", "visibility-view", "verdict-holds"} <= classes
    kinds = {ev.kind for v in funnel.views for s in v.walk.steps for ev in s.record.events}
    assert {f"event-{k}" for k in kinds} <= classes
    svg_ids = [a.get("id") for t, a in tags if t == "svg"]
    assert svg_ids[:2] == ["street", "visibility-deterministic-0"]
    # one drawn segment per move, one marker per event, per walk
    for view in funnel.views:
        sid = "street" if view.strategy == "deterministic" else "street-randomized"
        svg = _svg(funnel.page, sid)
        moves = [e for e in svg.iter() if "path" in e.get("class", "").split()]
        events = [e for e in svg.iter() if "event" in e.get("class", "").split()]
        assert len(moves) == len(view.walk.steps)
        assert len(events) == sum(len(s.record.events) for s in view.walk.steps)


@pytest.fixture(scope="module")
def t_funnel():
    """t-funnel: the funnel is 1/10 wide beside a 10-unit arm, so the whole-street picture shows
    the walk as a thin line; the report adds zoomed views."""
    street = _street("t-funnel")
    p = claims.WalkParams(strategy="deterministic")
    entries = [(c, p, registry.decide(street, c, p)) for c in ("terminates", "det-ratio-9")]
    page = report.render_report(street, entries, title="t-funnel report")
    return SimpleNamespace(street=street, entries=entries, page=page,
                           walk=report.walks_of(entries)[0].walk)


def _marker(svg, cls):
    """Page coordinates of the circle of class ``cls`` (``s`` or ``t``)."""
    (c,) = [e for e in svg.iter() if e.get("class") == cls and e.tag.endswith("circle")]
    return float(c.get("cx")), float(c.get("cy"))


def _px(svg, a, b):
    (x0, y0), (x1, y1) = _marker(svg, a), _marker(svg, b)
    return ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5


def test_thin_walks_get_zoomed_views(t_funnel):
    z = report.zooms(t_funnel.street, t_funnel.walk)
    assert [v.name for v in z] == ["walk", "ends"] and [v.letter for v in z] == ["A", "B"]
    assert all(v.factor >= report.ZOOM_MIN for v in z)
    # frame A holds every stop and event point of the walk, frame B s and t
    x0, y0, x1, y1 = z[0].frame
    for p in t_funnel.walk.path:
        assert x0 <= float(p[0]) <= x1 and y0 <= float(p[1]) <= y1
    V = t_funnel.street.polygon.vertices
    x0, y0, x1, y1 = z[1].frame
    for k in (t_funnel.street.s, t_funnel.street.t):
        assert x0 <= float(V[k][0]) <= x1 and y0 <= float(V[k][1]) <= y1
    _tags, ids, classes, _tables = _parse(t_funnel.page)
    assert {"street-zoom-walk", "street-zoom-ends"} <= ids
    assert {"street-zoom", "zoom-frame", "zoom-label"} <= classes
    main = _svg(t_funnel.page, "street")
    frames = [e.get("data-zoom") for e in main.iter() if e.get("class") == "zoom-frame"]
    assert frames == ["walk", "ends"]
    # s and t, a tenth of a unit apart, are a few pixels apart in the whole picture and some
    # hundreds in zoom B; every move is drawn in the zoomed views too
    ends = _svg(t_funnel.page, "street-zoom-ends")
    assert _px(main, "s", "t") < 8 and _px(ends, "s", "t") > 300
    for ident in ("street-zoom-walk", "street-zoom-ends"):
        lines = [e for e in _svg(t_funnel.page, ident).iter()
                 if "path" in e.get("class", "").split()]
        assert len(lines) == len(t_funnel.walk.steps)
    assert "Zoom B: around s and t (the shortest path)" in t_funnel.page


def test_walks_that_fill_the_picture_get_no_zoom(funnel):
    for view in funnel.views:
        assert report.zooms(funnel.street, view.walk) == []
    assert "street-zoom" not in funnel.page and "zoom-frame" not in funnel.page


def test_page_is_self_contained(funnel):
    tags, _ids, _classes, _tables = _parse(funnel.page)
    names = {t for t, _a in tags}
    assert not names & {"script", "link", "img", "iframe", "object", "embed"}
    for _t, a in tags:
        assert "src" not in a and not a.get("href", "#").strip().startswith(("http", "//"))
    # the only URL is the SVG namespace
    assert set(re.findall(r"https?://[^\s\"'<>]+", funnel.page)) == {"http://www.w3.org/2000/svg"}


def _svg(page, ident):
    m = re.search(rf'<svg id="{ident}".*?</svg>', page, re.S)
    assert m, ident
    return ET.fromstring(m.group(0))


def test_pictures_are_well_formed_svg(funnel):
    for ident in re.findall(r'<svg id="([^"]+)"', funnel.page):
        root = _svg(funnel.page, ident)
        assert root.tag == "{http://www.w3.org/2000/svg}svg"


def test_tables_are_exact(funnel):
    _tags, _ids, _classes, tables = _parse(funnel.page)
    number = re.compile(r"^(≈-?\d+(\.\d+)?|-?\d+(/\d+)?)$")
    point = re.compile(r"^\((.+), (.+)\)$")
    det = funnel.views[0].walk
    # the events table: one row per event of each walk, in order, points exact or certified
    rows = tables["events"][1:]
    assert len(rows) == sum(len(s.record.events) for v in funnel.views for s in v.walk.steps)
    det_rows = [r for r in rows if r[0] == "deterministic"]
    assert [r[3] for r in det_rows] == [ev.kind for s in det.steps for ev in s.record.events]
    # t is sighted during move 3 at an algebraic point; what happens next, on the way to t,
    # happens at the stem's corner (0, 4), a rational point printed exactly
    assert det_rows[0][2:4] == ["3", "target-seen"] and det_rows[0][6].startswith("(≈")
    assert {r[2] for r in det_rows[1:]} == {"4"} and {r[6] for r in det_rows[1:]} == {"(0, 4)"}
    for r in rows:
        assert all(number.match(x) for x in point.match(r[6]).groups()), r
    # the moves table: exact lengths (a_1 = 1 and a_2 = 3 units of u = 1)
    moves = [r for r in tables["moves"][1:] if r[0] == "deterministic"]
    assert [r[5] for r in moves[:2]] == ["1", "3"]
    assert all(number.match(r[5]) for r in tables["moves"][1:])
    assert moves[-1][6] == "(-4, 6)"  # t
    # the claims table: one row per claim, the verdicts of the decisions
    claims_rows = {}
    for r in tables["claims"][1:]:  # the first cell is the claim id, then its statement
        claim = max((c for c, _p, _d in funnel.entries if r[0].startswith(c)), key=len)
        claims_rows[claim] = r
    assert set(claims_rows) == {c for c, _p, _d in funnel.entries}
    ratio = next(d.verdict for c, _p, d in funnel.entries if c == "det-ratio-9")
    assert ratio.status == "holds" and f"ratio = {ratio.figures['ratio']}" in \
        claims_rows["det-ratio-9"][1]
    # columns: claim, deterministic, randomized; street-check spans both
    assert tables["claims"][0] == ["claim", "deterministic", "randomized"]
    assert len(claims_rows["street-check"]) == 2
    assert list(claims_rows) == ["street-check", "target-behind", "terminates", "det-ratio-9",
                                 "rand-ratio-5.33-draw"]  # the order of claims.CLAIMS
    # what the certificate lets a reader re-check is marked, and only that
    assert "re-checkable" in claims_rows["det-ratio-9"][1]
    assert "re-checkable" in claims_rows["terminates"][2]
    assert "not in the certificate" in claims_rows["terminates"][1]
    draw = claims_rows["rand-ratio-5.33-draw"]
    assert draw[1] == "not decided for this strategy" and draw[2].startswith("holds")


def test_no_walk_draws_the_street():
    street = _street("l-pocket")  # not a street: no walk is decided
    entries = [(c, claims.WalkParams(), registry.decide(street, c)) for c in
               ("street-check", "terminates")]
    assert entries[1][2].walk is None
    page = report.render_report(street, entries, title="l-pocket")
    _tags, ids, classes, tables = _parse(page)
    assert {"street", "claims", "events"} <= ids
    assert "chain-L" in classes and "path" not in classes
    assert tables["events"][1:] == [["no event"]]


def test_bad_stops(funnel):
    with pytest.raises(InputError, match="visibility-at 9"):
        report.render_report(funnel.street, funnel.entries, title="x",
                             stops={"deterministic": [0, 9]})
    page = report.render_report(funnel.street, funnel.entries, title="x",
                                stops={"deterministic": [5]})
    _tags, ids, _classes, _tables = _parse(page)
    assert "visibility-deterministic-5" in ids and "visibility-deterministic-0" not in ids


# -- a real browser -----------------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (Debian: apt-get install chromium); "
                             ".ci/run installs it")


def _chromium(tmp_path, *args):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--disable-dev-shm-usage", f"--user-data-dir={tmp_path / 'profile'}",
           *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=True)


def _png_rows(data):
    """The raw bytes of a PNG (8-bit, non-interlaced): (width, height, channels, filtered
    scanlines) — stdlib only."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, head = 8, b"", None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            head = body
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    width, height = int.from_bytes(head[0:4], "big"), int.from_bytes(head[4:8], "big")
    depth, colour, interlace = head[8], head[9], head[12]
    assert depth == 8 and interlace == 0
    return width, height, {2: 3, 6: 4}[colour], zlib.decompress(idat)


@needs_chromium
def test_browser_renders_the_report(funnel, tmp_path):
    page = tmp_path / "funnel.report.html"
    page.write_text(funnel.page, encoding="utf-8")
    dom = _chromium(tmp_path, "--dump-dom", page.as_uri()).stdout
    # the browser built the page: the DOM it serialises has the pictures and tables
    for needle in ('<svg id="street"', 'id="claims"', 'id="events"', 'id="moves"',
                   'class="chain-R"', 'class="chain-L"', 'class="shortest-path"',
                   'class="path path-stage-1"', 'class="event event-target-seen"',
                   'class="visibility-view"', "verdict-holds"):
        assert needle in dom, needle
    shot = tmp_path / "shot.png"
    _chromium(tmp_path, f"--screenshot={shot}", "--window-size=1200,2000", page.as_uri())
    width, height, channels, raw = _png_rows(shot.read_bytes())
    assert (width, height) == (1200, 2000)
    assert len(raw) == height * (1 + width * channels)
    # not blank: a page of one colour filters to a handful of byte values
    assert len(set(raw)) > 64
    try:
        from matplotlib.image import imread
    except ImportError:  # pragma: no cover - matplotlib is in the test extras
        return
    pixels = (imread(str(shot))[:, :, :3] * 255).round().astype(int)
    colours = {tuple(int(c) for c in p) for p in pixels.reshape(-1, 3)[::7]}
    assert len(colours) > 50
    # the chains were painted: their exact stroke colours occur
    for name in ("R", "L"):
        rgb = tuple(int(COLOURS[name][i:i + 2], 16) for i in (1, 3, 5))
        assert ((pixels == rgb).all(axis=2)).sum() > 100, name


@needs_chromium
def test_browser_paints_the_zoomed_views(t_funnel, tmp_path):
    """t-funnel in the browser: the zoomed views are in the DOM, zoom B paints the walk near s
    and t with many more pixels than the whole picture does, and clips the rest of the street
    to its frame (nothing painted outside the picture)."""
    page = tmp_path / "t-funnel.report.html"
    page.write_text(t_funnel.page, encoding="utf-8")
    dom = _chromium(tmp_path, "--dump-dom", page.as_uri()).stdout
    for needle in ('<svg id="street-zoom-walk"', '<svg id="street-zoom-ends"',
                   'class="zoom-frame"', "Zoom A: where the walk goes"):
        assert needle in dom, needle
    from matplotlib.image import imread

    walk_colours = {tuple(int(report._stage_colour(s)[i:i + 2], 16) for i in (1, 3, 5))
                    for s in report.move_stages(t_funnel.walk)}
    painted = {}
    for ident in ("street", "street-zoom-ends"):
        m = re.search(rf'<svg id="{ident}".*?</svg>', t_funnel.page, re.S)
        one = tmp_path / f"{ident}.html"
        one.write_text('<!DOCTYPE html><html><body style="margin:0;background:#fff">'
                       f"{m.group(0)}</body></html>", encoding="utf-8")
        shot = tmp_path / f"{ident}.png"
        _chromium(tmp_path, f"--screenshot={shot}", "--window-size=800,800", one.as_uri())
        pixels = (imread(str(shot))[:, :, :3] * 255).round().astype(int)
        painted[ident] = sum(int((pixels == rgb).all(axis=2).sum()) for rgb in walk_colours)
        root = _svg(t_funnel.page, ident)
        w, h = int(root.get("width")), int(root.get("height"))
        outside = pixels[:, w + 2:, :] if w + 2 < 800 else pixels[h + 2:, :, :]
        assert (outside == 255).all(), f"{ident} painted outside its {w}x{h} box"
    assert painted["street-zoom-ends"] > 3 * painted["street"] > 0, painted
