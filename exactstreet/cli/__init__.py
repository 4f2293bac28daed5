"""The ``exactstreet`` command line: ``main(argv=None) -> int``, argparse with subcommands.

Each subcommand lives in its own module of this package, which provides ``register(sub)`` (add
its parser, with ``func=run``) and ``run(args) -> int``; :data:`COMMANDS` lists them in help
order.  Shared input handling, exit codes and JSON helpers are in :mod:`.common`.

No traceback for bad input: an :class:`~exactstreet.errors.ExactStreetError` is reported as one
line on standard error and exit code 2; so is a usage error (argparse's code).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from ..errors import ExactStreetError
from ..examples import DEFAULT
from .common import EXIT_INVALID, error_line, handle_error

__all__ = ["COMMANDS", "DEFAULT_ARGV", "build_parser", "main"]

#: Subcommand modules of this package, in the order ``--help`` lists them.
COMMANDS = ("check", "see", "lines", "move", "walk", "expect", "search", "certify", "verify",
            "examples")

#: What bare ``exactstreet`` runs.
DEFAULT_ARGV = ("certify", DEFAULT)


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("exactstreet")
    except Exception:  # pragma: no cover - only when run from an uninstalled tree
        return "unknown"


class _UsageError(Exception):
    def __init__(self, prog: str, message: str) -> None:
        super().__init__(message)
        self.prog = prog


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (and no exit from inside)."""

    def error(self, message: str) -> NoReturn:
        raise _UsageError(self.prog, message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="exactstreet",
        description="Exact verification of walking-in-streets strategies. With no arguments: "
                    f"'exactstreet {' '.join(DEFAULT_ARGV)}'.")
    parser.add_argument("--version", action="version", version=f"exactstreet {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if not args_list:
        args_list = list(DEFAULT_ARGV)
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except _UsageError as exc:
        print(f"{exc.prog}: error: {error_line(exc)} (see '{exc.prog} --help')", file=sys.stderr)
        return EXIT_INVALID
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    if args.command is None:
        parser.print_help()
        return EXIT_INVALID
    try:
        return int(args.func(args))
    except ExactStreetError as exc:
        return handle_error(exc, as_json=bool(getattr(args, "json", False)))
    except KeyboardInterrupt:
        print("exactstreet: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (``exactstreet ... | head``): not an error of ours
        try:
            sys.stdout = open("/dev/null", "w")  # noqa: SIM115 - silence the flush at exit
        except OSError:  # pragma: no cover
            pass
        return 0
