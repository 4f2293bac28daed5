"""PLACEHOLDER being built (replace this whole module): ``exactstreet verify``."""

from __future__ import annotations

import argparse

from ..errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("verify", help="(being built)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    raise InputError("exactstreet verify is being built")
