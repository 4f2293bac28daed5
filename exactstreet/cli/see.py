"""``exactstreet see FILE --at X,Y``: what the gap sensor reports at a point, and the ground truth.

Prints, at the exact point ``X,Y`` of the closed polygon: the gaps in the sensor's angular order
(vertex, exact position, label ``L``/``R``, the pocket hidden behind it), the visibility region,
and — when the input names ``t`` — whether ``t`` is visible and which gap hides it; when it names
both ``s`` and ``t``, Klein's extremes ``v_l`` and ``v_r`` (:mod:`exactstreet.robot.groundtruth`).

Every index printed is an input index.  A pocket is given as the list of its hidden vertices in
the order met walking along the boundary from the gap vertex into the pocket: a geometric order,
so a clockwise input gives the same list (in its own indices) as the same polygon given
counter-clockwise.  ``--json`` keys are listed in ``docs/cli-see.md``.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..geometry.kernel import Point
from ..geometry.polygon import Location, Polygon
from ..geometry.simplicity import format_point
from ..geometry.visibility import VisibilityRegion, visibility_polygon
from ..numbers.rational import parse_rational
from ..robot.gaps import GapLabel, GapReading, sense_gaps
from ..robot.groundtruth import PocketedGap, ground_truth, pocket_of
from ..streets.formats import StreetInput
from ..streets.street import Street
from .common import (
    EXIT_OK,
    add_input_arguments,
    check_output_path,
    emit_json,
    input_header,
    load_input,
    point_json,
    write_atomic,
)

__all__ = ["View", "check_svg", "draw_view", "observe", "parse_point", "pocket_vertices",
           "register", "run", "view_json", "window_cuts", "write_svg"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "see", help="the gaps, pockets and visibility region at a point",
        description="Report what the gap sensor sees at the exact point X,Y of the polygon "
                    "(gaps in angular order with labels and pockets, the visibility region), "
                    "and the ground truth for t (visible or hidden behind which gap; v_l, v_r) "
                    "when the input names s and t. For a negative first coordinate write "
                    "--at=-1,2.")
    add_input_arguments(p)
    p.add_argument("--at", required=True, metavar="X,Y",
                   help='the point, two exact numbers (integers, "p/q" or decimals)')
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--svg", metavar="OUT", default=None, help="also draw the view into OUT")
    p.set_defaults(func=run)


def parse_point(text: str, name: str = "--at") -> Point:
    """``"X,Y"`` as an exact point; :class:`InputError` naming ``name`` or ``name[i]``.

    >>> parse_point("1/2, -3")
    (mpq(1,2), mpq(-3,1))
    """
    parts = text.split(",")
    if len(parts) != 2:
        raise InputError(f"{name}: expected X,Y (two exact numbers separated by a comma), got "
                         f"{text[:60]!r}", field=name)
    return (parse_rational(parts[0], f"{name}[0]"), parse_rational(parts[1], f"{name}[1]"))


@dataclass(frozen=True)
class View:
    """Everything ``see`` reports at ``point`` (internal indices; translated on output)."""

    point: Point
    reading: GapReading
    pockets: tuple[PocketedGap, ...]
    region: tuple[Point, ...]
    #: Internal indices of ``s`` and ``t`` (``None`` when the input does not name them).
    s: int | None
    t: int | None
    target_visible: bool | None
    #: Index into ``pockets`` of the gap hiding ``t`` (``None``: ``t`` seen or not given).
    target_gap: int | None
    #: Indices into ``pockets`` of ``v_l``, ``v_r``; only meaningful when ``street``.
    v_l: int | None
    v_r: int | None
    street: bool


def observe(inp: StreetInput, p: Point) -> View:
    """Sensor reading, pockets, visibility region and ground truth at ``p``.

    Raises :class:`InputError` when ``p`` lies outside the closed polygon.
    """
    P = inp.polygon
    if P.locate(p) == Location.EXTERIOR:
        raise InputError(f"--at {format_point(p)} lies outside the polygon", field="--at")
    s = None if inp.s is None else P.internal_index(inp.s)
    t = None if inp.t is None else P.internal_index(inp.t)
    vis = visibility_polygon(P, p)
    region = vis.boundary
    if s is not None and t is not None:
        G = ground_truth(Street(P, s, t), p)
        return View(p, G.reading, G.pockets, region, s, t, G.target_visible, G.target_gap,
                    G.v_l, G.v_r, True)
    reading = sense_gaps(P, p, target=None if t is None else P.vertices[t])
    cuts = window_cuts(P, vis, reading.gaps)
    pockets = tuple(pocket_of(P, reading.point, g, cut=c) for g, c in zip(reading.gaps, cuts,
                                                                          strict=True))
    target_gap = None
    if t is not None and not reading.target_visible:
        # as in ground_truth: the pockets of distinct gaps are disjoint and one holds t
        holders = [i for i, pk in enumerate(pockets) if pk.hides_vertex(t, P.n)]
        if len(holders) != 1:
            raise AssertionError(f"t is invisible but {len(holders)} pockets hold it")
        target_gap = holders[0]
    return View(p, reading, pockets, region, s, t, reading.target_visible, target_gap,
                None, None, False)


def window_cuts(P: Polygon, vis: VisibilityRegion, gaps: Any) -> list[Any]:
    """Where each gap's window ends, ``(point, vertex, edge)`` as
    :func:`~exactstreet.robot.groundtruth.pocket_of` finds it by shooting the ray beyond the
    gap vertex, read instead off the sweep's record of that ray (``None``: not read, shoot).

    The shot walks the boundary points of the ray beyond the gap vertex ``g`` in order and stops
    at the first crossing inside an edge, at a vertex whose cone does not hold the ray, or at a
    grazed vertex with an edge strictly on the hidden side.  The record has them: the vertices
    on the ray by distance (every one before the exit is seen, so it is among them also on the
    expansion's path), and the exit, which is the first crossing inside an edge
    (``exit_edge``) or the first vertex whose cone stops the ray.  The same decisions on the
    same points, so the same cut (``tests/test_cli_see.py::test_alternatives_window_cuts``).
    """
    V, n = P.vertices, P.n
    q = vis.query
    ray_of: dict[int, Any] = {}
    for r in vis.rays:
        for v in r.vertices:
            ray_of[v] = r
    out: list[Any] = []
    for gap in gaps:
        g = gap.vertex
        r = ray_of.get(g)
        if r is None:
            out.append(None)
            continue
        gv = V[g]
        d = (gv[0] - q[0], gv[1] - q[1])
        side = 1 if gap.label == GapLabel.L else -1
        cut = None
        t_exit = None
        if r.exit_vertex is None:
            ex = r.exit
            t_exit = (ex[0] - gv[0]) * d[0] + (ex[1] - gv[1]) * d[1]
        for w in r.vertices[r.vertices.index(g) + 1:]:
            wv = V[w]
            if t_exit is not None and (wv[0] - gv[0]) * d[0] + (wv[1] - gv[1]) * d[1] > t_exit:
                break  # beyond the crossing
            if not P.cone_contains(w, d):
                cut = (wv, w, None)
                break
            for nb in (V[w - 1], V[(w + 1) % n]):
                c = d[0] * (nb[1] - gv[1]) - d[1] * (nb[0] - gv[0])
                if (c > 0 and side > 0) or (c < 0 and side < 0):
                    cut = (wv, w, None)
                    break
            if cut is not None:
                break
        if cut is None and r.exit_edge is not None:
            cut = (r.exit, None, r.exit_edge)
        out.append(cut)
    return out


def pocket_vertices(P: Polygon, pk: PocketedGap) -> list[int]:
    """Hidden vertices of a pocket (internal indices), walking from the gap into the pocket.

    The pocket of an ``R`` gap is the counter-clockwise chain from the gap to the cut, that of
    an ``L`` gap the counter-clockwise chain from the cut to the gap (walked backwards here)."""
    if pk.hidden is None:
        return []
    first, last = pk.hidden
    ccw = [(first + i) % P.n for i in range((last - first) % P.n + 1)]
    return ccw if pk.gap.label == GapLabel.R else ccw[::-1]


def _feature(P: Polygon, p: Point) -> dict[str, int] | None:
    feat = P.boundary_feature(p)
    if feat is None:
        return None
    kind, k = feat
    return {"vertex": P.input_index(k)} if kind == "vertex" else {"edge": P.input_edge(k)}


def view_json(inp: StreetInput, v: View) -> dict[str, Any]:
    """The ``--json`` object (keys in ``docs/cli-see.md``)."""
    P = inp.polygon
    gaps = []
    for i, pk in enumerate(v.pockets):
        g = pk.gap
        obj: dict[str, Any] = {
            "vertex": P.input_index(g.vertex),
            "point": point_json(g.point),
            "label": g.label.value,
            "ray": g.ray,
            "collinear": g.collinear,
            "window": [point_json(g.window[0]), point_json(g.window[1])],
            "pocket": {"vertices": [P.input_index(k) for k in pocket_vertices(P, pk)],
                       "cut": point_json(pk.cut)},
        }
        if v.t is not None:
            obj["hides_target"] = i == v.target_gap
        gaps.append(obj)
    out: dict[str, Any] = {
        **input_header(inp),
        "s": inp.s,
        "t": inp.t,
        "at": point_json(v.point),
        "location": "interior" if v.reading.location == Location.INTERIOR else "boundary",
        "feature": _feature(P, v.point),
        "order": "cyclic" if v.reading.cyclic else "linear",
        "gaps": gaps,
        "n_gaps": len(gaps),
        "labels": v.reading.labels(),
    }
    if v.t is not None:
        out["target_visible"] = bool(v.target_visible)
        out["target_gap"] = (None if v.target_gap is None
                             else P.input_index(v.pockets[v.target_gap].gap.vertex))
    if v.street:
        for key, idx in (("v_l", v.v_l), ("v_r", v.v_r)):
            out[key] = None if idx is None else P.input_index(v.pockets[idx].gap.vertex)
    out["visibility"] = [point_json(q) for q in v.region]
    return out


def _text(inp: StreetInput, v: View) -> list[str]:
    P = inp.polygon
    where = inp.source if inp.name is None or inp.name in inp.source else \
        f"{inp.name} ({inp.source})"
    st = "" if inp.s is None and inp.t is None else f", s = {inp.s}, t = {inp.t}"
    lines = [f"{where}: {P.n} vertices, {P.input_orientation.name.lower()}{st}"]
    feat = _feature(P, v.point)
    loc = "interior" if feat is None else \
        f"on the boundary ({', '.join(f'{k} {i}' for k, i in feat.items())})"
    count = len(v.pockets)
    lines.append(f"at {format_point(v.point)}: {loc}; {count} gap{'s' * (count != 1)}"
                 + (f", {'cyclic' if v.reading.cyclic else 'linear'} order" if count else ""))
    for i, pk in enumerate(v.pockets):
        g = pk.gap
        hidden = [P.input_index(k) for k in pocket_vertices(P, pk)]
        pocket = ("vertices " + ", ".join(map(str, hidden))) if hidden else "no vertex"
        flags = " (collinear)" if g.collinear else ""
        if v.t is not None and i == v.target_gap:
            flags += "  hides t"
        lines.append(f"  {i + 1}. vertex {P.input_index(g.vertex)} {format_point(g.point)} "
                     f"{g.label.value}: pocket {pocket}, cut at {format_point(pk.cut)}{flags}")
    if v.t is not None:
        if v.target_visible:
            lines.append(f"t (vertex {inp.t}) is visible")
        else:
            hider = P.input_index(v.pockets[v.target_gap].gap.vertex)  # type: ignore[index]
            lines.append(f"t (vertex {inp.t}) is hidden behind the gap at vertex {hider}")
    if v.street:
        def name(idx: int | None) -> str:
            return "none" if idx is None else \
                f"vertex {P.input_index(v.pockets[idx].gap.vertex)}"
        lines.append(f"v_l = {name(v.v_l)}, v_r = {name(v.v_r)}")
    lines.append(f"visibility region ({len(v.region)} points, counter-clockwise): "
                 + ", ".join(format_point(q) for q in v.region))
    return lines


def draw_view(inp: StreetInput, v: View) -> str:
    """The SVG picture of the view."""
    from ..report.draw import COLOURS, Svg, outline

    P = inp.polygon
    V = P.vertices
    svg = Svg(list(V), title=f"exactstreet see {inp.label} at {format_point(v.point)}")
    svg.polygon(v.region, "visibility", fill=COLOURS["visibility"], fill_opacity=0.6,
                stroke="none")
    hatch = svg.hatch("pocket-hatch", COLOURS["pocket"])
    for pk in v.pockets:
        pts = [pk.gap.point, *(V[k] for k in pocket_vertices(P, pk)), pk.cut]
        if len(pts) >= 3:
            svg.polygon(pts, "pocket", fill=hatch, stroke=COLOURS["pocket"], stroke_width=1)
    outline(svg, P, inp.s, inp.t)
    for i, pk in enumerate(v.pockets):
        g = pk.gap
        colour = COLOURS[f"gap-{g.label.value}"]
        svg.line(g.window[0], g.window[1], "window", stroke=colour, stroke_width=1.5,
                 stroke_dasharray="5,3")
        svg.circle(g.point, 5, "gap", fill=colour, stroke="none")
        tag = f"{g.label.value} {P.input_index(g.vertex)}"
        if v.t is not None and i == v.target_gap:
            tag += " (t)"
        svg.text(g.point, tag, "gap-label", fill=colour)
    svg.circle(v.point, 5, "point", fill=COLOURS["point"])
    svg.text(v.point, "p", "point-label")
    return svg.render()


def write_svg(path: str, text: str) -> None:
    """Write a picture atomically; an unwritable path is bad input (exit 2), not a traceback."""
    try:
        check_output_path(path, "--svg", create=True)
        write_atomic(path, text)
    except OSError as exc:
        raise InputError(f"--svg {path}: cannot write: {exc.strerror or exc}",
                         field="--svg") from None


def check_svg(args: argparse.Namespace) -> None:
    """Refuse a ``--svg`` path that cannot be written before any work (``docs/cli.md``)."""
    if args.svg is not None:
        check_output_path(args.svg, "--svg")


def run(args: argparse.Namespace) -> int:
    check_svg(args)
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    v = observe(inp, parse_point(args.at))
    if args.svg is not None:
        write_svg(args.svg, draw_view(inp, v))
    if args.json:
        emit_json(view_json(inp, v))
    else:
        for line in _text(inp, v):
            print(line)
        if args.svg is not None:
            print(f"picture written to {args.svg}")
    return EXIT_OK
