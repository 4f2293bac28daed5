"""The certification report: one self-contained HTML page about one street and its claims.

Based on: docs/design.md sections 1 ("certificate reports", the third front door), 2.7-2.10 (what a
walk is made of) and 3 (the claim ids); the funnel strategy of Tabatabaei and Ghodsi, sections
3.1-3.2 (stages ``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}``).  Layer 9: it reads decisions that
:mod:`exactstreet.claims` took and draws them; it decides nothing itself.

**What the page shows** (stable ids and classes, listed in ``docs/report.md``, which the browser
test looks for):

* ``table#claims``: every decided claim, per strategy, with its verdict and exact figures;
* one section per walked strategy (``section#walk-deterministic``, ``section#walk-randomized``),
  each with a picture of the street (the first one is ``svg#street``): the chains ``R``/``L``
  (``chain-R``/``chain-L``), ``s`` and ``t``, the shortest path (``shortest-path``), the robot's
  path move by move coloured by funnel stage (``path-stage-<i>``; ``path-approach`` for a move
  toward the single known gap, ``path-target`` for the run to the visible ``t``), every event
  point (``event event-<kind>``, ``kind`` one of the world's: ``appearance``, ``disappearance``,
  ``merge``, ``split``, ``reached``, ``target-seen``, ``target-lost``) numbered as in the table,
  zoomed views (``svg.street-zoom``, outlined in the main picture by ``zoom-frame``) of where
  the walk goes and of ``s`` and ``t`` when the walk is lost in the whole street (:func:`zooms`),
  and the visibility region at chosen stops (``svg.visibility-view``);
* ``table#events`` and ``table#moves``: the events and moves of every walk.

**Numbers.**  The coordinates inside the SVG pictures are floats, for drawing only: nothing is
decided from them (:mod:`exactstreet.report.draw` converts them, and only there).  Every number in a
table is either an exact string (a rational, ``"12/5"``) or, for an algebraic number, a decimal
correctly rounded by :func:`~exactstreet.numbers.algebraic.to_decimal` — every printed digit is
proved — marked with ``≈``.  The figures of a verdict are copied as the claim wrote them.

**Funnel stage of a move** is read from the command the strategy gave (the trace keeps it): a
stage command walks ``a_i`` units and the ``a_i`` strictly increase, so the length names ``i``; a
``resume`` command finishes the stage an event interrupted, so it keeps the previous move's
stage.  This assumes the paper's stage lengths (:func:`exactstreet.paper.stage_length`, the
strategy's defaults, which :func:`~exactstreet.claims.walk_for` uses).

The page needs no script and no network: inline CSS and SVG only.  Time: linear in the size of
the walks, plus one visibility region (O(n log n) exact predicates) per chosen stop.
"""

from __future__ import annotations

import html
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, NamedTuple

from ..claims.verdicts import CLAIMS
from ..claims.walks import Decision, WalkParams
from ..numbers.algebraic.real import is_real, to_decimal
from ..numbers.rational import Q, rational_to_str
from ..robot.sensor import MoveToTarget, MoveToward
from ..robot.simulate import Walk
from ..streets.street import Street
from .draw import COLOURS, Svg, outline

__all__ = ["EVENT_COLOURS", "EXTRA_CLAIMS", "STAGE_COLOURS", "WalkView", "choose_stops",
           "claim_order", "move_stages",
           "number_text", "point_text", "render_report", "walk_svg", "visibility_svg",
           "walks_of", "zooms", "Zoom", "ZOOM_MIN"]

#: Colours of the funnel stages 1, 2, 3, ... (cycled), of the other moves and of the events.
STAGE_COLOURS = ("#ff7f0e", "#17a2b8", "#6a3d9a", "#8c564b", "#bcbd22", "#e377c2", "#005f73")
APPROACH_COLOUR = "#555555"
TARGET_COLOUR = "#111111"
SHORTEST_COLOUR = "#7f7f7f"
#: Outline of a zoomed view's frame in the main picture.
ZOOM_COLOUR = "#6a3d9a"
EVENT_COLOURS = {
    "appearance": "#1b9e77",
    "disappearance": "#d95f02",
    "merge": "#7570b3",
    "split": "#e7298a",
    "reached": "#66a61e",
    "target-seen": "#e6ab02",
    "target-lost": "#a6761d",
}

#: At most this many visibility pictures per walk when the caller does not choose the stops.
MAX_STOPS = 4

#: Statements of the verdicts that are not claim ids of :data:`~exactstreet.claims.CLAIMS`.
EXTRA_CLAIMS = {
    "rand-ratio-5.33-draw": "one draw of the randomized strategy: path <= (1 + 3/ln 2) x "
                            "shortest path (says nothing of the expectation)",
}


def claim_order(claim: str, /) -> float:
    """Sort key of a claim id: the order of :data:`~exactstreet.claims.CLAIMS`, a ``-draw``
    verdict right after its claim, anything else last."""
    ids = list(CLAIMS)
    if claim in CLAIMS:
        return float(ids.index(claim))
    base = claim.removesuffix("-draw")
    return ids.index(base) + 0.5 if base in CLAIMS else float(len(ids))


# -- exact numbers as text ----------------------------------------------------------------------


def number_text(x: Any, /, digits: int = 9) -> str:
    """An exact number for a table: a rational exactly (``"12/5"``), an algebraic number as its
    correctly rounded decimal with every digit certified, marked ``≈``.

    >>> number_text(Q(12, 5)), number_text(3)
    ('12/5', '3')
    >>> from exactstreet.numbers.algebraic import sqrt
    >>> number_text(sqrt(2), 6)
    '≈1.414214'
    >>> number_text(sqrt(2) * sqrt(8))  # an expression proved equal to 4
    '4'
    """
    if is_real(x):
        from ..errors import UndecidedError
        from ..numbers.algebraic.real import enclosure, sign

        if x.is_rational():
            return rational_to_str(enclosure(x, 0)[0])
        text = to_decimal(x, digits)
        try:
            # a walked length of a whole number of units is often an expression equal to a
            # short decimal: an exact test (not the digits) says when to print it exactly
            if sign(x - Q(Fraction(text))) == 0:
                return rational_to_str(Q(Fraction(text)))
        except UndecidedError:
            pass
        return "≈" + text
    return rational_to_str(Q(x))


def point_text(p: Sequence[Any], /, digits: int = 9) -> str:
    """``(x, y)`` with :func:`number_text` coordinates."""
    return f"({number_text(p[0], digits)}, {number_text(p[1], digits)})"


# -- what a walk is made of ---------------------------------------------------------------------


def move_stages(walk: Walk, /) -> list[str]:
    """The funnel stage of every move: ``"stage-<i>"``, ``"approach"`` (toward the one known
    gap, or the nearer of two collinear ones) or ``"target"`` (toward the visible ``t``).

    Read from the commands (module docstring): a stage command's length is ``a_i``; a resume
    keeps the previous stage.  A length that is no ``a_i`` of the paper's sequence is reported
    as ``"stage-?"`` rather than guessed.
    """
    from ..paper import stage_length

    out: list[str] = []
    for step in walk.steps:
        cmd = step.record.command
        if isinstance(cmd, MoveToTarget):
            out.append("target")
        elif isinstance(cmd, MoveToward) and cmd.resume:
            out.append(out[-1] if out and out[-1].startswith("stage-") else "stage-?")
        elif isinstance(cmd, MoveToward) and cmd.length is not None:
            stage = "stage-?"
            for i in range(1, 64):
                a = stage_length(i)
                if a == cmd.length:
                    stage = f"stage-{i}"
                if a >= cmd.length:
                    break
            out.append(stage)
        else:
            out.append("approach")
    return out


def _stage_colour(stage: str) -> str:
    if stage == "target":
        return TARGET_COLOUR
    if stage == "approach":
        return APPROACH_COLOUR
    tail = stage.removeprefix("stage-")
    return STAGE_COLOURS[(int(tail) - 1) % len(STAGE_COLOURS)] if tail.isdigit() else "#000000"


def _stage_name(stage: str) -> str:
    if stage == "target":
        return "to the visible t"
    if stage == "approach":
        return "toward the one known gap"
    return f"funnel stage {stage.removeprefix('stage-')}"


def choose_stops(walk: Walk, /, limit: int = MAX_STOPS) -> list[int]:
    """Default stops for the visibility pictures (0 is ``s``, ``k`` the stop after move ``k``):
    ``s``, then the stops at event points, then the last stop before ``t``; at most ``limit``."""
    chosen = [0]
    for k, step in enumerate(walk.steps, start=1):
        if step.record.reason == "event" and k not in chosen:
            chosen.append(k)
    if len(walk.steps) >= 2 and len(walk.steps) - 1 not in chosen:
        chosen.append(len(walk.steps) - 1)
    return sorted(chosen[:limit])


def _stop_point(walk: Walk, k: int) -> Any:
    return walk.path[0] if k == 0 else walk.steps[k - 1].record.stop


@dataclass(frozen=True)
class WalkView:
    """One walk of the report: the strategy that walked it and the stops to show."""

    strategy: str
    params: WalkParams
    walk: Walk
    stops: tuple[int, ...]


def walks_of(entries: Iterable[tuple[str, WalkParams, Decision]], /) -> list[WalkView]:
    """One walk per strategy, taken from the decisions: the walk of the claim ``terminates``
    when decided (it walks the caller's reading), else the first walk with the ``oracle``
    reading, else any."""
    best: dict[str, tuple[int, WalkParams, Walk]] = {}
    for claim, params, decision in entries:
        w = decision.walk
        if w is None:
            continue
        rank = 0 if claim == "terminates" else 1 if params.reading == "oracle" else 2
        if params.strategy not in best or rank < best[params.strategy][0]:
            best[params.strategy] = (rank, params, w)
    order = sorted(best, key=lambda s: (s != "deterministic", s))
    return [WalkView(s, best[s][1], best[s][2], tuple(choose_stops(best[s][2]))) for s in order]


# -- pictures -----------------------------------------------------------------------------------


def _inline(svg: Svg, ident: str, cls: str) -> str:
    """The SVG element of ``svg`` for inlining in HTML (no XML declaration), with an id."""
    text = svg.render()
    body = text[text.index("<svg "):]
    return body.replace("<svg ", f'<svg id="{ident}" class="{cls}" role="img" ', 1)


def _walk_points(street: Street, walk: Walk | None) -> list[Any]:
    pts = list(street.polygon.vertices)
    if walk is not None:
        pts.extend(walk.path)
    return pts


#: A zoomed view is drawn when what it shows is at least this many times smaller (longest sides
#: compared) than the picture around it.
ZOOM_MIN = 3.0


class Zoom(NamedTuple):
    """A zoomed view of a walk picture: ``name`` (``walk`` or ``ends``), its letter in the main
    picture, what it shows, the frame ``(x0, y0, x1, y1)`` (floats: drawing only) and how many
    times the main picture it magnifies."""

    name: str
    letter: str
    caption: str
    frame: tuple[float, float, float, float]
    factor: float


def _box(points: Iterable[Any]) -> tuple[float, float, float, float]:
    pts = [(float(p[0]), float(p[1])) for p in points]  # drawing only
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs), min(ys), max(xs), max(ys)


def _span(box: tuple[float, float, float, float]) -> float:
    return max(box[2] - box[0], box[3] - box[1])


def _frame(box: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    """``box`` padded by a tenth of its longer side and widened to an aspect of at most 3:1, so
    that a thin walk (along a corridor, say) still shows the walls beside it."""
    x0, y0, x1, y1 = box
    side = max(_span(box), 1e-12)
    pad = side / 10
    x0, y0, x1, y1 = x0 - pad, y0 - pad, x1 + pad, y1 + pad
    w, h = x1 - x0, y1 - y0
    if h < w / 3:
        cy = (y0 + y1) / 2
        y0, y1 = cy - w / 6, cy + w / 6
    elif w < h / 3:
        cx = (x0 + x1) / 2
        x0, x1 = cx - h / 6, cx + h / 6
    return x0, y0, x1, y1


def zooms(street: Street, walk: Walk, /) -> list[Zoom]:
    """The zoomed views of ``walk``'s picture: ``walk`` (where the robot goes: its stops and
    event points) when that is :data:`ZOOM_MIN` times smaller than the whole picture, and
    ``ends`` (around ``s`` and ``t``: the shortest path) when that is :data:`ZOOM_MIN` times
    smaller than the walk's view.  On ``t-funnel`` the funnel is 1/10 wide beside a 10-unit arm:
    both are drawn."""
    whole = _span(_box(_walk_points(street, walk)))
    V = street.polygon.vertices
    events = [ev.point for _k, ev in _events(walk)]
    out: list[Zoom] = []
    ref = whole
    for name, caption, pts in (
            ("walk", "where the walk goes", list(walk.path) + events),
            ("ends", "around s and t (the shortest path)", [V[k] for k in walk.shortest])):
        frame = _frame(_box(pts))
        if _span(frame) * ZOOM_MIN <= ref:
            out.append(Zoom(name, "ABC"[len(out)], caption, frame, whole / _span(frame)))
            ref = _span(frame)
    return out


def walk_svg(street: Street, walk: Walk | None, /, *, ident: str = "street",
             title: str | None = None, width: int = 620, zoom: Zoom | None = None,
             marks: Sequence[Zoom] = ()) -> str:
    """The picture of ``street`` with ``walk`` (``None``: the street alone), as an inline
    ``<svg>`` element; classes as in the module docstring.  With ``zoom``, only its frame is
    drawn (the rest is clipped); ``marks`` are zoomed views to outline (``rect.zoom-frame``)."""
    P = street.polygon
    V = P.vertices
    if zoom is None:
        svg = Svg(_walk_points(street, walk), width=width, title=title)
    else:
        x0, y0, x1, y1 = zoom.frame
        svg = Svg([(x0, y0), (x1, y1)], width=width, margin=0, title=title)
    svg.polygon(V, "interior", fill="#f7f7f2", stroke="none")
    outline(svg, P, P.input_index(street.s), P.input_index(street.t))
    if walk is None:
        return _inline(svg, ident, "street")
    svg.polyline([V[k] for k in walk.shortest], "shortest-path", stroke=SHORTEST_COLOUR,
                 stroke_width=2, stroke_dasharray="7,4")
    stages = move_stages(walk)
    for k, (step, stage) in enumerate(zip(walk.steps, stages, strict=True), start=1):
        r = step.record
        svg.line(r.start, r.stop, f"path path-{stage}", stroke=_stage_colour(stage),
                 stroke_width=3.5, stroke_linecap="round", data_move=k)
    for k, step in enumerate(walk.steps, start=1):
        svg.circle(step.record.stop, 2.5, "stop", fill="#000000", data_move=k)
    numbered: list[tuple[Any, list[str], str]] = []  # (point, labels, kind of the first)
    for n, (_k, ev) in enumerate(_events(walk), start=1):
        for p, labels, _kind in numbered:
            if p == ev.point:  # exact equality: events at one point share one label
                labels.append(str(n))
                break
        else:
            numbered.append((ev.point, [str(n)], ev.kind))
        svg.circle(ev.point, 5.5, f"event event-{ev.kind}", fill=EVENT_COLOURS.get(
            ev.kind, "#000000"), stroke="#ffffff", stroke_width=1.5, data_event=n)
    for p, labels, kind in numbered:
        svg.text(p, ",".join(labels), "event-label", dx=7, dy=14,
                 fill=EVENT_COLOURS.get(kind, "#000000"), font_weight="bold")
    for z in marks:
        x0, y0, x1, y1 = z.frame
        svg.polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], "zoom-frame", fill="none",
                    stroke=ZOOM_COLOUR, stroke_width=1.5, stroke_dasharray="4,3",
                    data_zoom=z.name)
        svg.text((x0, y1), z.letter, "zoom-label", dx=-4, dy=-4, fill=ZOOM_COLOUR,
                 font_weight="bold", text_anchor="end")
    if zoom is not None:
        return _inline(svg, ident, "street-zoom")
    return _inline(svg, ident, "street")


def visibility_svg(street: Street, point: Any, /, *, ident: str, caption: str,
                   width: int = 260) -> str:
    """A small picture of the visibility region of ``point`` (exact) in ``street``."""
    from ..geometry.visibility import visibility_polygon

    P = street.polygon
    region = visibility_polygon(P, point).boundary
    svg = Svg(list(P.vertices), width=width, margin=14, title=caption)
    svg.polygon(P.vertices, "interior", fill="#f7f7f2", stroke="none")
    svg.polygon(region, "visibility", fill=COLOURS["visibility"], fill_opacity=0.75,
                stroke="#c9a227", stroke_width=1)
    outline(svg, P, P.input_index(street.s), P.input_index(street.t))
    svg.circle(point, 4.5, "point", fill=COLOURS["point"], stroke="#ffffff", stroke_width=1)
    return _inline(svg, ident, "visibility-view")


def _events(walk: Walk) -> list[tuple[int, Any]]:
    """``(move, event)`` for every event of the walk, in order."""
    return [(k, ev) for k, step in enumerate(walk.steps, start=1) for ev in step.record.events]


# -- HTML ---------------------------------------------------------------------------------------

_CSS = """
:root { --ink: #1d1d1f; --muted: #5f6368; --rule: #dadce0; --holds: #1e7b34;
        --refuted: #b3261e; --undecided: #9a6700; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
       color: var(--ink); background: #fbfbf9; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 32px 48px; }
h1 { font-size: 26px; margin: 0 0 4px; }
h2 { font-size: 19px; margin: 32px 0 10px; padding-bottom: 4px;
     border-bottom: 1px solid var(--rule); }
h3 { font-size: 16px; margin: 18px 0 8px; }
p.lede { color: var(--muted); margin: 0 0 12px; }
code, .num { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace;
             font-size: 13px; }
.summary { display: flex; flex-wrap: wrap; gap: 10px; margin: 14px 0; }
.badge { border: 1px solid var(--rule); border-radius: 8px; padding: 6px 12px; background: #fff; }
.badge b { display: block; font-size: 20px; }
.verdict { font-weight: 600; border-radius: 4px; padding: 1px 7px; white-space: nowrap; }
.verdict-holds { color: var(--holds); background: #e6f4ea; }
.verdict-refuted { color: var(--refuted); background: #fce8e6; }
.verdict-undecided { color: var(--undecided); background: #fef7e0; }
table { border-collapse: collapse; width: 100%; background: #fff; margin: 6px 0 12px; }
th, td { text-align: left; vertical-align: top; padding: 5px 9px;
         border-bottom: 1px solid var(--rule); }
th { font-size: 13px; color: var(--muted); font-weight: 600; background: #f4f4f1; }
th[scope="row"] { background: #fff; color: var(--ink); font-weight: 400; width: 34%; }
th[scope="row"] code { font-weight: 600; font-size: 14px; }
.statement, .detail { color: var(--muted); font-size: 13px; }
td.cell .detail { margin-top: 3px; }
td.cell .figure { font-size: 13px; }
td.not-decided { color: #aaa; font-size: 13px; }
.cert { font-size: 12px; margin-top: 3px; }
.cert-checked { color: var(--holds); }
.cert-reported { color: #888; }
.walk { display: grid; grid-template-columns: minmax(0, 640px) minmax(0, 1fr); gap: 22px;
        align-items: start; }
figure { margin: 0; }
figure svg { max-width: 100%; height: auto; border: 1px solid var(--rule); border-radius: 6px;
             background: #fff; }
figcaption { color: var(--muted); font-size: 13px; margin-top: 4px; }
dl.figures { display: grid; grid-template-columns: auto 1fr; gap: 3px 12px; margin: 0 0 12px; }
dl.figures dt { color: var(--muted); }
dl.figures dd { margin: 0; }
ul.legend { list-style: none; padding: 0; margin: 0; columns: 2; font-size: 13px; }
ul.legend li { margin: 2px 0; break-inside: avoid; }
.swatch { display: inline-block; width: 22px; height: 0; vertical-align: middle;
          margin-right: 6px; border-top: 4px solid; }
.swatch.dashed { border-top-style: dashed; border-top-width: 3px; }
.dot { display: inline-block; width: 11px; height: 11px; border-radius: 50%;
       vertical-align: middle; margin: 0 8px 0 5px; }
.zooms { display: flex; flex-wrap: wrap; gap: 14px; }
.zooms figure { width: 562px; }
.stops { display: flex; flex-wrap: wrap; gap: 14px; }
.stops figure { width: 262px; }
footer { margin-top: 36px; color: var(--muted); font-size: 13px; }
"""


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _verdict_span(status: str) -> str:
    return f'<span class="verdict verdict-{_e(status)}">{_e(status)}</span>'


def _params_text(p: WalkParams) -> str:
    bits = [f"reading {p.reading}", f"unit {number_text(p.unit)}"]
    if p.strategy == "randomized":
        if p.eps is not None:
            bits.append(f"eps {number_text(p.eps)}, first {p.first}")
        else:
            bits.append(f"seed {p.seed if p.seed is not None else 0}")
    else:
        bits.append(f"first {p.first}")
    return ", ".join(bits)


def _verdict_cell(v: Any, certified: bool | None) -> str:
    figures = "".join(f'<div class="figure"><span class="key">{_e(k)}</span> = '
                      f'<span class="num">{_e(val)}</span></div>' for k, val in v.figures.items()
                      if k != "bound")
    note = ""
    if certified:
        note = '<div class="cert cert-checked">✓ re-checkable from the certificate</div>'
    elif certified is not None and v.status != "undecided":
        note = ('<div class="cert cert-reported" title="the certificate checker does not '
                're-derive this claim">not in the certificate</div>')
    return (f'<td class="cell verdict-cell-{_e(v.status)}">{_verdict_span(v.status)}'
            f'<div class="detail">{_e(v.detail)}</div>{figures}{note}</td>')


def _claims_table(entries: Sequence[tuple[str, WalkParams, Decision]],
                  certified: Collection[tuple[str, str]] | None) -> str:
    """One row per claim, one column per strategy (``street-check`` spans them: it is not
    about a walk); each cell a ``td.cell`` with the verdict, why, the exact figures and, when
    ``certified`` is given, whether the certificate lets a reader re-check it."""
    strategies: list[str] = []
    by_claim: dict[str, dict[str, Any]] = {}
    for claim, params, decision in entries:
        if claim != "street-check" and params.strategy not in strategies:
            strategies.append(params.strategy)
        by_claim.setdefault(claim, {})[params.strategy] = decision.verdict
    strategies.sort(key=lambda s: (s != "deterministic", s))
    by_claim = dict(sorted(by_claim.items(), key=lambda kv: claim_order(kv[0])))

    def mark(claim: str, strategy: str) -> bool | None:
        return None if certified is None else (claim, strategy) in certified

    rows = []
    for claim, cells in by_claim.items():
        statement = CLAIMS.get(claim) or EXTRA_CLAIMS.get(claim, "")
        head = (f'<th scope="row"><code>{_e(claim)}</code>'
                f'<div class="statement">{_e(statement)}</div></th>')
        if claim == "street-check":
            strategy, v = next(iter(cells.items()))
            body = _verdict_cell(v, mark(claim, strategy)).replace(
                "<td ", f'<td colspan="{max(1, len(strategies))}" ', 1)
        else:
            body = "".join(_verdict_cell(cells[s], mark(claim, s)) if s in cells else
                           '<td class="cell not-decided">not decided for this strategy</td>'
                           for s in strategies)
        statuses = " ".join(sorted({f"has-{v.status}" for v in cells.values()}))
        rows.append(f'<tr class="claim {statuses}" data-claim="{_e(claim)}">{head}{body}</tr>')
    cols = "".join(f"<th>{_e(s)}</th>" for s in strategies) or "<th>verdict</th>"
    return ('<table id="claims"><thead><tr><th>claim</th>' + cols + "</tr></thead><tbody>"
            + "".join(rows) + "</tbody></table>")


def _vertex(street: Street, k: int | None) -> str:
    return "—" if k is None else str(street.polygon.input_index(k))


def _pair(street: Street, pair: tuple[int | None, int | None]) -> str:
    return f"{_vertex(street, pair[0])}, {_vertex(street, pair[1])}"


def _legend(stages: Iterable[str], kinds: Iterable[str]) -> str:
    items = [f'<li><span class="swatch" style="border-color:{COLOURS["R"]}"></span>'
             "chain R (right wall)</li>",
             f'<li><span class="swatch" style="border-color:{COLOURS["L"]}"></span>'
             "chain L (left wall)</li>",
             f'<li><span class="swatch dashed" style="border-color:{SHORTEST_COLOUR}"></span>'
             "shortest path</li>"]
    order = sorted(set(stages), key=lambda s: (s == "target", s != "approach",
                                                 int(s[6:]) if s[6:].isdigit() else 0))
    items += [f'<li><span class="swatch" style="border-color:{_stage_colour(s)}"></span>'
              f"{_e(_stage_name(s))}</li>" for s in order]
    items += [f'<li><span class="dot" style="background:{EVENT_COLOURS.get(k, "#000")}">'
              f"</span>{_e(k)}</li>" for k in sorted(set(kinds))]
    return '<ul class="legend">' + "".join(items) + "</ul>"


def _walk_section(street: Street, view: WalkView, first: bool) -> str:
    w = view.walk
    name = view.strategy
    ident = "street" if first else f"street-{name}"
    views = zooms(street, w)
    picture = walk_svg(street, w, ident=ident, title=f"{name} walk", marks=views)
    zoomed = []
    for z in views:
        svg = walk_svg(street, w, ident=f"{ident}-zoom-{z.name}", zoom=z, width=560,
                       title=f"{name} walk, zoom {z.letter}")
        zoomed.append(f'<figure class="zoom">{svg}<figcaption>Zoom {z.letter}: '
                      f"{_e(z.caption)}, about {z.factor:.0f} times the picture above (its "
                      f"dashed frame {z.letter})</figcaption></figure>")
    figures = [("strategy", f"{w.policy} ({_params_text(view.params)})"),
               ("outcome", w.outcome), ("moves", str(len(w.steps))),
               ("events", str(len(_events(w)))),
               ("path length", number_text(w.length)),
               ("shortest path", " → ".join(_vertex(street, k) for k in w.shortest)),
               ("shortest length", number_text(w.shortest_length)),
               ("ratio", "—" if w.ratio is None else number_text(w.ratio, 12))]
    dl = "".join(f"<dt>{_e(k)}</dt><dd class=\"num\">{_e(v)}</dd>" for k, v in figures)
    stages = move_stages(w)
    stops = []
    for k in view.stops:
        p = _stop_point(w, k)
        caption = "at s" if k == 0 else f"after move {k} ({w.steps[k - 1].record.reason})"
        view_svg = visibility_svg(street, p, ident=f"visibility-{name}-{k}", caption=caption)
        stops.append(f"<figure>{view_svg}"
                     f"<figcaption>{_e(caption)}: <span class=\"num\">{_e(point_text(p, 6))}"
                     "</span></figcaption></figure>")
    zoom_html = f'<h3>Zoomed in</h3><div class="zooms">{"".join(zoomed)}</div>' if zoomed else ""
    return (f'<section id="walk-{_e(name)}" class="walk-section"><h2>The {_e(name)} walk</h2>'
            f'<div class="walk"><figure>{picture}<figcaption>Moves coloured by funnel stage; '
            "numbered dots are the event points of the events table.</figcaption></figure>"
            f'<div><dl class="figures">{dl}</dl>'
            f"{_legend(stages, (ev.kind for _k, ev in _events(w)))}</div></div>"
            f"{zoom_html}"
            f"<h3>Visibility at chosen stops</h3><div class=\"stops\">{''.join(stops)}</div>"
            "</section>")


def _events_table(street: Street, views: Sequence[WalkView]) -> str:
    rows = []
    for view in views:
        for n, (k, ev) in enumerate(_events(view.walk), start=1):
            verts = ", ".join(_vertex(street, v) for v in ev.vertices)
            line = "" if ev.line is None else f"{ev.line.kind}"
            rows.append(
                f'<tr class="event-row event-{_e(ev.kind)}" data-walk="{_e(view.strategy)}">'
                f"<td>{_e(view.strategy)}</td><td>{n}</td><td>{k}</td>"
                f'<td><span class="dot" style="background:{EVENT_COLOURS.get(ev.kind, "#000")}">'
                f"</span>{_e(ev.kind)}</td><td>{_e(verts)}</td><td>{_e(line)}</td>"
                f'<td class="num">{_e(point_text(ev.point))}</td></tr>')
    if not rows:
        rows.append('<tr><td colspan="7">no event</td></tr>')
    return ('<table id="events"><thead><tr><th>walk</th><th>#</th><th>move</th><th>kind</th>'
            "<th>vertices</th><th>critical line</th><th>point</th></tr></thead><tbody>"
            + "".join(rows) + "</tbody></table>")


def _command_text(street: Street, step: Any) -> str:
    cmd = step.record.command
    if isinstance(cmd, MoveToTarget):
        return "to t"
    assert isinstance(cmd, MoveToward)
    how = ("the rest of the stage" if cmd.resume else "until an event" if cmd.length is None
           else f"{number_text(cmd.length)} units")
    if cmd.factor is not None:
        how += f" × {number_text(cmd.factor)}"
    elif cmd.eps:
        how += f" × 2^{number_text(cmd.eps)}"
    return f"toward vertex {_vertex(street, step.record.toward)}, {how}"


def _moves_table(street: Street, views: Sequence[WalkView]) -> str:
    rows = []
    for view in views:
        stages = move_stages(view.walk)
        for k, (step, stage) in enumerate(zip(view.walk.steps, stages, strict=True), start=1):
            r = step.record
            tr = r.truth
            seen = "—" if tr is None else ("yes" if tr.target_visible else "no")
            rows.append(
                f'<tr class="move-row path-{_e(stage)}" data-walk="{_e(view.strategy)}">'
                f"<td>{_e(view.strategy)}</td><td>{k}</td>"
                f'<td><span class="swatch" style="border-color:{_stage_colour(stage)}"></span>'
                f"{_e(_stage_name(stage))}</td><td>{_e(_command_text(street, step))}</td>"
                f"<td>{_e(r.reason)}</td><td class=\"num\">{_e(number_text(r.length))}</td>"
                f'<td class="num">{_e(point_text(r.stop))}</td>'
                f"<td>{_e(_pair(street, step.policy_after))}</td><td>{seen}</td></tr>")
    if not rows:
        rows.append('<tr><td colspan="9">no move</td></tr>')
    return ('<table id="moves"><thead><tr><th>walk</th><th>move</th><th>stage</th>'
            "<th>command</th><th>stop</th><th>length</th><th>stop point</th>"
            "<th>g_l, g_r after</th><th>t seen</th></tr></thead><tbody>"
            + "".join(rows) + "</tbody></table>")


def render_report(street: Street, entries: Sequence[tuple[str, WalkParams, Decision]], /, *,
                  title: str, source: str | None = None, description: str | None = None,
                  certificate: str | None = None, certificate_sha256: str | None = None,
                  certified: Collection[tuple[str, str]] | None = None,
                  stops: dict[str, Sequence[int]] | None = None) -> str:
    """The complete HTML page for the decisions ``entries`` on ``street``.

    ``certificate`` is the path of the certificate file the page belongs to (and
    ``certificate_sha256`` its digest), shown so that a reader can re-check it; ``certified``
    the ``(claim, strategy)`` pairs the certificate lets a reader re-check (each verdict is then
    marked re-checkable or reported only; ``None``: no marks); ``stops`` maps
    a strategy to the stops whose visibility is drawn (0 is ``s``, ``k`` the stop after move
    ``k``; default :func:`choose_stops`).  Stops out of range are an
    :class:`~exactstreet.errors.InputError` naming them.
    """
    from dataclasses import replace

    from ..errors import InputError

    views = walks_of(entries)
    for i, view in enumerate(views):
        if stops is not None and view.strategy in stops:
            chosen = tuple(sorted(set(stops[view.strategy])))
            bad = [k for k in chosen if not 0 <= k <= len(view.walk.steps)]
            if bad:
                raise InputError(f"--visibility-at {bad[0]}: the {view.strategy} walk has "
                                 f"stops 0..{len(view.walk.steps)}", field="--visibility-at")
            views[i] = replace(view, stops=chosen)
    P = street.polygon
    counts: dict[str, int] = {}
    for _c, _p, d in entries:
        counts[d.verdict.status] = counts.get(d.verdict.status, 0) + 1
    badges = [("vertices", str(P.n)), ("s, t", f"{P.input_index(street.s)}, "
                                                f"{P.input_index(street.t)}")]
    badges += [(status, str(counts.get(status, 0))) for status in ("holds", "refuted",
                                                                     "undecided")]
    badge_html = "".join(f'<div class="badge badge-{_e(k)}"><b>{_e(v)}</b>{_e(k)}</div>'
                         for k, v in badges)
    head = f"<h1>{_e(title)}</h1>"
    lede = []
    if source:
        lede.append(f"Input: <code>{_e(source)}</code>.")
    if description:
        lede.append(_e(description))
    if certificate:
        digest = "" if certificate_sha256 is None else \
            f" (sha256 <code id=\"certificate-sha256\">{_e(certificate_sha256)}</code>)"
        lede.append(f"Certificate: <code id=\"certificate-path\">{_e(certificate)}</code>"
                    f"{digest}; re-check it with <code>exactstreet verify "
                    f"{_e(certificate)}</code>.")
    if views:
        walks = "".join(_walk_section(street, v, i == 0) for i, v in enumerate(views))
    else:
        walks = ('<section id="walk-none"><h2>The street</h2><figure>'
                 f"{walk_svg(street, None, ident='street', title=title)}<figcaption>No walk "
                 "was decided on this input (see the claims).</figcaption></figure></section>")
    body = (f"<main>{head}<p class=\"lede\">{' '.join(lede)}</p>"
            f'<div class="summary">{badge_html}</div>'
            f"<h2>Claims</h2>{_claims_table(entries, certified)}{walks}"
            f"<h2>Events</h2>{_events_table(street, views)}"
            f"<h2>Moves</h2>{_moves_table(street, views)}"
            "<footer>Made by exactstreet. The coordinates inside the pictures are floats, for "
            "drawing only; every number in the tables is exact (a rational) or a correctly "
            "rounded decimal of an exact algebraic number whose every digit is certified "
            "(marked ≈). Verdicts are holds, refuted (with the exact figures) or undecided "
            "(with why).</footer></main>")
    return ('<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{_e(title)}</title><style>{_CSS}</style></head>"
            f"<body>{body}</body></html>\n")
