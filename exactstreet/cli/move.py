"""``exactstreet move FILE --from X,Y --toward I [--length Q|all] [--json]``: the critical events
met by one straight motion, in order, at exact positions, with the gaps and the Gap Navigation
Tree after each (the world's classifier: :mod:`exactstreet.robot.events`, ``docs/events.md``).

``--from`` is a point ``X,Y`` (exact numbers: ``3``, ``7/2``, ``-0.25``) or ``vN`` for input
vertex ``N``; ``--toward`` an input vertex index; ``--length`` an exact rational length (the
robot stops early at the vertex) or ``all`` (default: until the vertex).  Output uses input
indices.  Exact forms: rationals as ``"p/q"``, algebraic numbers in the canonical form of
:mod:`exactstreet.numbers.exact_text` (``docs/exact-text.md``), each with a certified decimal for
reading. Gaps are listed in words, one a line (``gap 1 at vertex 2, label R (hidden region on the
right), non-primitive``); ``--compact`` gives the one-line form ``#1:2Rn`` (handle, vertex, label,
``p``/``n``; merged children in parentheses) that ``docs/events.md`` describes.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InputError
from ..geometry.polygon import Polygon
from ..geometry.simplicity import format_point
from ..numbers.algebraic.real import is_real, to_decimal
from ..numbers.exact_text import canonical
from ..numbers.rational import parse_rational, rational_to_str
from ..robot.events import motion_events
from ..robot.gnt import GapNode
from .common import EXIT_OK, add_input_arguments, emit_json, input_header, integer, load_input

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    p = sub.add_parser("move", help="critical events along one straight motion",
                       description="Walk from a point toward a vertex and list the critical "
                                   "events met (appearance, disappearance, merge, split, "
                                   "reached, target sightings), exactly, with the gaps and "
                                   "the Gap Navigation Tree after each.")
    add_input_arguments(p)
    p.add_argument("--from", dest="start", required=True, metavar="X,Y",
                   help="start point 'X,Y' (exact numbers) or 'vN' for input vertex N")
    p.add_argument("--toward", required=True, metavar="I", help="input vertex index to walk to")
    p.add_argument("--length", default="all", metavar="Q",
                   help="exact Euclidean length to walk, or 'all' (default) to reach the vertex")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--compact", action="store_true",
                   help="gaps in the one-line form #handle:vertex label p/n, e.g. #1:2Rn")
    p.set_defaults(func=run)


def _exact(x: Any) -> str:
    return canonical(x).text if is_real(x) else rational_to_str(x)


def _number_json(x: Any) -> dict[str, Any]:
    if not is_real(x):
        return {"exact": rational_to_str(x), "decimal": to_decimal(x, 12)}
    t = canonical(x)
    return {"exact": t.text, "decimal": to_decimal(x, 12),
            **{k: v for k, v in t.json().items() if k != "exact"}}


def _index(text: str, n: int, field: str) -> int:
    try:
        k = integer(text)
    except argparse.ArgumentTypeError:
        raise InputError(f"{field}: expected a vertex index (digits 0-9), got {text!r}",
                         field=field) from None
    if not 0 <= k < n:
        raise InputError(f"{field}: vertex index {k} is out of range 0..{n - 1}", field=field)
    return k


def _start(text: str, polygon: Polygon) -> Any:
    text = text.strip()
    if text[:1] in ("v", "V"):
        return polygon.vertices[polygon.internal_index(_index(text[1:], polygon.n, "--from"))]
    parts = text.split(",")
    if len(parts) != 2:
        raise InputError(f"--from: expected 'X,Y' or 'vN', got {text!r}", field="--from")
    return (parse_rational(parts[0], "--from x"), parse_rational(parts[1], "--from y"))


def _gap_json(P: Polygon, g: Any, node: GapNode) -> dict[str, Any]:
    return {"vertex": P.input_index(g.vertex), "label": g.label.value, "handle": node.handle,
            "primitive": node.primitive}


def _tree_json(P: Polygon, node: GapNode) -> dict[str, Any]:
    """A tracked gap with the children a split would restore (merges remembered)."""
    return {"handle": node.handle, "vertex": P.input_index(node.vertex), "label": node.label,
            "primitive": node.primitive,
            "children": [_tree_json(P, k) for k in node.children]}


_SIDE = {"L": "left", "R": "right"}


def _tree_words(P: Polygon, node: GapNode) -> str:
    """One gap for a newcomer: ``gap 1 at vertex 2, label R (hidden region on the right),
    non-primitive``, with the gaps a merge remembers."""
    flag = "primitive" if node.primitive else "non-primitive"
    side = _SIDE.get(str(node.label), str(node.label))
    text = (f"gap {node.handle} at vertex {P.input_index(node.vertex)}, label {node.label} "
            f"(hidden region on the {side}), {flag}")
    if node.children:
        text += "; merged from [" + "; ".join(_tree_words(P, k) for k in node.children) + "]"
    return text


def _gap_lines(P: Polygon, nodes: Any, compact: bool, head: str) -> list[str]:
    nodes = list(nodes)
    if compact:
        legend = " (#handle:vertex label p=primitive/n, children)" if head != "at start" else ""
        return [f"  gaps {head}{legend}: " + (" ".join(_tree_text(P, n) for n in nodes) or "-")]
    if not nodes:
        return [f"  gaps {head}: none"]
    return [f"  gaps {head}:"] + [f"    {_tree_words(P, n)}" for n in nodes]


def _tree_text(P: Polygon, node: GapNode) -> str:
    flag = "p" if node.primitive else "n"
    kids = "(" + " ".join(_tree_text(P, k) for k in node.children) + ")" if node.children else ""
    return f"#{node.handle}:{P.input_index(node.vertex)}{node.label}{flag}{kids}"


def run(args: argparse.Namespace) -> int:
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    P = inp.polygon
    p = _start(args.start, P)
    v = P.internal_index(_index(args.toward, P.n, "--toward"))
    if P.vertices[v] == p:
        raise InputError(f"--from {format_point(p)} is the vertex walked to: no motion",
                         field="--from")
    length: Any = None
    if args.length.strip().lower() not in ("all", ""):
        length = parse_rational(args.length, "--length")
        if length < 0:
            raise InputError(f"--length: must be >= 0, got {rational_to_str(length)}",
                             field="--length")
    if P.locate(p).name == "EXTERIOR":
        raise InputError(f"--from {format_point(p)} is outside the polygon", field="--from")
    M = motion_events(inp.street(), p, v, length=length)
    rows = []
    for ep in M.points:
        gaps_after = [_gap_json(P, g, node)
                      for g, node in zip(ep.reading_after.gaps, ep.tree_after, strict=True)]
        for e in ep.events:
            rows.append({
                "at": [_number_json(e.point[0]), _number_json(e.point[1])],
                "kind": e.kind,
                "vertices": [P.input_index(k) for k in e.vertices],
                "handles": None if e.change is None else {
                    "before": list(e.change.before), "after": list(e.change.after)},
                "line": None if e.line is None else {
                    "kind": e.line.kind,
                    "vertices": [P.input_index(k) for k in e.line.vertices]},
                "gaps_after": gaps_after,
                "gnt_after": [_tree_json(P, node) for node in ep.tree_after],
            })
    end = M.end
    if args.json:
        emit_json({
            **input_header(inp),
            "from": [_number_json(p[0]), _number_json(p[1])],
            "toward": P.input_index(v),
            "gaps_at_start": [_gap_json(P, g, node) for g, node in
                              zip(M.start_reading.gaps, M.start_tree, strict=True)],
            "events": rows,
            "stopped_at": [_number_json(end[0]), _number_json(end[1])],
            "stop_reason": M.stop_reason,
            "gaps_at_stop": [_gap_json(P, g, node) for g, node in
                             zip(M.final_reading.gaps, M.final_tree, strict=True)],
            "gnt_at_stop": [_tree_json(P, node) for node in M.final_tree],
        })
        return EXIT_OK
    print(f"from {format_point(p)} toward vertex {P.input_index(v)} "
          f"{format_point(P.vertices[v])}:")
    compact = bool(getattr(args, "compact", False))
    if not compact:
        print("  (label L/R: the region hidden behind a gap lies left/right of the line of "
              "sight to its vertex;\n   non-primitive: the gap hides ground never seen yet, "
              "primitive: only ground seen before)")
    for line in _gap_lines(P, M.start_tree, compact, "at start"):
        print(line)
    if not rows:
        print("  no event")
    for ep in M.points:
        for e in ep.events:
            x, y = e.point
            print(f"  at ({_exact(x)}, {_exact(y)}) ~ ({to_decimal(x, 12)}, {to_decimal(y, 12)})"
                  f": {e.kind} {[P.input_index(k) for k in e.vertices]}")
        for line in _gap_lines(P, ep.tree_after, compact, "after"):
            print("  " + line)
    print(f"stopped at ({_exact(end[0])}, {_exact(end[1])}) ~ "
          f"({to_decimal(end[0], 12)}, {to_decimal(end[1], 12)}): {M.stop_reason}")
    return EXIT_OK
