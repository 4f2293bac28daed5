"""``exactstreet lines FILE``: the critical lines of a polygon (inflection rays, bitangent
complements), with their exact ends.

Each line is a ray ``origin + lam * direction``; ``end`` is its first boundary point (a grazing
touch counts) and ``exit`` the point where it leaves the closed polygon
(:mod:`exactstreet.geometry.critical`).  Every index printed is an input index; the lines are listed
inflection rays first, then bitangent complements, each sorted by their ``vertices`` (input
indices), so a clockwise input lists the same lines as the counter-clockwise one, renumbered.
``--json`` keys are listed in ``docs/cli-see.md``.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..geometry.critical import CriticalLine, critical_lines
from ..geometry.polygon import Hit, Polygon
from ..geometry.simplicity import format_point
from ..streets.formats import StreetInput
from .common import EXIT_OK, add_input_arguments, emit_json, input_header, load_input, point_json
from .see import check_svg, write_svg

__all__ = ["draw_lines", "line_json", "register", "run", "sorted_lines"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "lines", help="the critical lines: inflection rays and bitangent complements",
        description="List the critical lines of the polygon (inflection rays beyond each reflex "
                    "vertex, complements of every bitangent) with their exact first boundary "
                    "point (end) and exit point.")
    add_input_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--svg", metavar="OUT", default=None, help="also draw the lines into OUT")
    p.set_defaults(func=run)


def _hit_json(P: Polygon, h: Hit) -> dict[str, Any]:
    return {"point": point_json(h.point),
            "vertex": None if h.vertex is None else P.input_index(h.vertex),
            "edge": None if h.edge is None else P.input_edge(h.edge)}


def line_json(P: Polygon, c: CriticalLine) -> dict[str, Any]:
    """One critical line as a JSON object, input indices."""
    return {
        "kind": c.kind,
        "vertices": [P.input_index(k) for k in c.vertices],
        "origin": point_json(c.origin),
        "direction": point_json(c.direction),
        "end": _hit_json(P, c.end),
        "exit": _hit_json(P, c.exit),
        "bitangent": c.bitangent,
        "degenerate": c.degenerate,
    }


def sorted_lines(P: Polygon) -> list[CriticalLine]:
    """The critical lines in output order: kind (inflection first), then input vertices."""
    rank = {"inflection": 0, "bitangent": 1}
    return sorted(critical_lines(P), key=lambda c: (rank[c.kind],
                                                    [P.input_index(k) for k in c.vertices]))


def _text(inp: StreetInput, lines: list[CriticalLine]) -> list[str]:
    P = inp.polygon
    where = inp.source if inp.name is None or inp.name in inp.source else \
        f"{inp.name} ({inp.source})"
    n_inf = sum(c.kind == "inflection" for c in lines)
    out = [f"{where}: {P.n} vertices, {P.input_orientation.name.lower()}; "
           f"{n_inf} inflection rays, {len(lines) - n_inf} bitangent complements"]
    for c in lines:
        a, b = (P.input_index(k) for k in c.vertices)
        if c.kind == "inflection":
            what = f"inflection beyond vertex {a} (edge {b}-{a} extended)"
        else:
            what = f"bitangent {c.bitangent} beyond vertex {a} (line {b}-{a})"
        if c.degenerate:
            what += " [degenerate]"
        ends = f"to {format_point(c.end.point)}"
        if c.exit.point != c.end.point:
            ends += f", grazing on to the exit {format_point(c.exit.point)}"
        out.append(f"  {what}: from {format_point(c.origin)} {ends}")
    return out


def draw_lines(inp: StreetInput, lines: list[CriticalLine]) -> str:
    from ..report.draw import COLOURS, Svg, outline

    P = inp.polygon
    svg = Svg(list(P.vertices), title=f"exactstreet lines {inp.label}")
    for c in lines:
        colour = COLOURS[c.kind]
        cls = f"critical-{c.kind}"
        svg.line(c.origin, c.end.point, cls, stroke=colour, stroke_width=1.5)
        if c.exit.point != c.end.point:
            svg.line(c.end.point, c.exit.point, f"{cls}-beyond", stroke=colour,
                     stroke_width=1, stroke_dasharray="4,3")
        if c.kind == "bitangent":  # the bitangent segment itself, once per pair
            u, w = c.vertices
            if P.input_index(u) < P.input_index(w):
                svg.line(P.vertices[u], P.vertices[w], "bitangent-segment", stroke=colour,
                         stroke_width=1, stroke_dasharray="1,3")
    outline(svg, P, inp.s, inp.t)
    for k in P.reflex_vertices():
        svg.circle(P.vertices[k], 4, "reflex", fill=COLOURS["polygon"])
        svg.text(P.vertices[k], str(P.input_index(k)), "reflex-label")
    return svg.render()


def run(args: argparse.Namespace) -> int:
    check_svg(args)
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    P = inp.polygon
    lines = sorted_lines(P)
    if args.svg is not None:
        write_svg(args.svg, draw_lines(inp, lines))
    if args.json:
        n_inf = sum(c.kind == "inflection" for c in lines)
        emit_json({
            **input_header(inp),
            "lines": [line_json(P, c) for c in lines],
            "n_lines": len(lines),
            "n_inflection": n_inf,
            "n_bitangent": len(lines) - n_inf,
        })
    else:
        for line in _text(inp, lines):
            print(line)
        if args.svg is not None:
            print(f"picture written to {args.svg}")
    return EXIT_OK
