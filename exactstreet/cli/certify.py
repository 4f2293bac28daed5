"""PLACEHOLDER being built (replace this whole module): ``exactstreet certify``."""

from __future__ import annotations

import argparse

from ..errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("certify", help="(being built)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    raise InputError("exactstreet certify is being built")
