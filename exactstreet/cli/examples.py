"""``exactstreet examples [NAME] [--json]``: list the bundled examples, or print one."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InputError
from ..streets import examples
from .common import EXIT_OK, emit_json, load_input

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    p = sub.add_parser("examples", help="list the bundled examples, or print one",
                       description="List the bundled examples (name, built verdict, summary); "
                                   "with NAME, print that example's JSON file.")
    p.add_argument("name", nargs="?", metavar="NAME", help="print this example's file")
    p.add_argument("--json", action="store_true", help="machine-readable list")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.name is not None:
        if args.name not in examples.names():
            raise InputError(f"no bundled example {args.name!r} (known: "
                             f"{', '.join(examples.names())})", field="name")
        print(examples.load(args.name), end="")
        return EXIT_OK
    rows = []
    for name in examples.names():
        inp = load_input(name)
        rows.append({"name": name, "street": name in examples.STREETS,
                     "n_vertices": inp.polygon.n, "s": inp.s, "t": inp.t,
                     "description": inp.description or ""})
    if args.json:
        emit_json(rows)
        return EXIT_OK
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        verdict = "street    " if r["street"] else "not street"
        summary = r["description"].split(". ")[0].rstrip(".")
        print(f"{r['name']:<{width}}  {verdict}  n={r['n_vertices']:<3} {summary}")
    return EXIT_OK
