"""``exactstreet check FILE``: is the polygon a street for ``s``, ``t``?

Exit codes: 0 street, 1 a valid simple polygon that is not a street, 2 invalid input.  With
``--all-pairs``: every ``(s, t)`` for which it is a street is listed; the exit code is that of
the given ``s``, ``t`` when both are known, else 0 when some pair is a street and 1 when none is.

Every index printed is an input index (a position in the vertex list as given), whatever the
orientation of the input.  ``--json`` keys are listed in ``docs/format.md``.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..geometry.polygon import Polygon
from ..streets.formats import StreetInput
from ..streets.street import Street, StreetDecision, Witness, decide_street, street_pairs
from .common import (
    EXIT_NOT_STREET,
    EXIT_OK,
    add_input_arguments,
    emit_json,
    input_header,
    load_input,
    point_json,
    segment_json,
)

__all__ = ["METHODS", "decide", "register", "run", "witness_json"]

#: ``components``: the characterisation of Das, Heffernan and Narasimhan (fast, the default);
#: ``visibility``: the independent exact method of :mod:`exactstreet.streets.street_by_visibility`
#: (slow).
METHODS = ("components", "visibility")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "check", help="decide whether a polygon is a street for s and t",
        description="Decide exactly whether the polygon with vertices s, t is a street "
                    "(exit 0: street, 1: not a street, 2: invalid input).")
    add_input_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--all-pairs", action="store_true",
                   help="list every (s, t) for which the polygon is a street")
    p.add_argument("--method", choices=METHODS, default="components",
                   help="decision method (default: components)")
    p.set_defaults(func=run)


def decide(street: Street, method: str = "components") -> StreetDecision:
    """The street decision by ``method`` (the reference method is imported only when used)."""
    if method == "visibility":
        from ..streets.street_by_visibility import decide_street_by_visibility

        return decide_street_by_visibility(street)
    return decide_street(street)


def _pairs(polygon: Polygon, method: str) -> list[tuple[int, int]]:
    """Street pairs as sorted input-index pairs."""
    if method == "visibility":
        internal = [(s, t) for s in range(polygon.n) for t in range(polygon.n)
                    if s != t and decide(Street(polygon, s, t), method).street]
    else:
        internal = street_pairs(polygon)
    return sorted((polygon.input_index(s), polygon.input_index(t)) for s, t in internal)


def witness_json(polygon: Polygon, w: Witness | None) -> dict[str, Any] | None:
    if w is None:
        return None
    out: dict[str, Any] = {"chain": w.chain, "point": point_json(w.point),
                           "segment": segment_json(*w.segment), "component": None}
    if w.component is not None:
        c = w.component
        out["component"] = {
            "kind": c.kind, "reflex_vertex": polygon.input_index(c.reflex),
            "hit": point_json(c.hit.point),
        }
    return out


def _header(inp: StreetInput) -> str:
    P = inp.polygon
    where = inp.source if inp.name is None or inp.name in inp.source else \
        f"{inp.name} ({inp.source})"
    st = "" if inp.s is None and inp.t is None else f", s = {inp.s}, t = {inp.t}"
    return f"{where}: {P.n} vertices, {P.input_orientation.name.lower()}{st}"


def run(args: argparse.Namespace) -> int:
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    P = inp.polygon
    decision: StreetDecision | None = None
    if not args.all_pairs or (inp.s is not None and inp.t is not None):
        decision = decide(inp.street(), args.method)
    pairs = _pairs(P, args.method) if args.all_pairs else None

    if decision is not None:
        code = EXIT_OK if decision.street else EXIT_NOT_STREET
    else:
        code = EXIT_OK if pairs else EXIT_NOT_STREET

    if args.json:
        out: dict[str, Any] = {
            **input_header(inp),
            "street": None if decision is None else decision.street,
            "s": inp.s,
            "t": inp.t,
            "method": args.method,
            "reason": None if decision is None else decision.reason,
            "witness": None if decision is None else witness_json(P, decision.witness),
        }
        if pairs is not None:
            out["pairs"] = [list(p) for p in pairs]
            out["n_pairs"] = len(pairs)
        emit_json(out)
        return code

    print(_header(inp))
    if decision is not None:
        print(decision.reason)
    if pairs is not None:
        unordered = [(s, t) for s, t in pairs if s < t]
        print(f"street for {len(unordered)} of {P.n * (P.n - 1) // 2} vertex pairs "
              "(symmetric in s, t):")
        by_s: dict[int, list[int]] = {}
        for s, t in unordered:
            by_s.setdefault(s, []).append(t)
        for s, ts in by_s.items():
            print(f"  s = {s}: t in {', '.join(map(str, ts))}")
    return code
