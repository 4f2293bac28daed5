"""The ``exactstreet`` command line: ``main(argv=None) -> int``, argparse with subcommands.

Each subcommand lives in its own module of this package, which provides ``register(sub)`` (add
its parser, with ``func=run``) and ``run(args) -> int``; :data:`COMMANDS` lists them in help
order.  Shared input handling, exit codes and JSON helpers are in :mod:`.common`.

No traceback for bad input: an :class:`~exactstreet.errors.ExactStreetError` is reported as one
line on standard error and exit code 2 (3 when it is an undecided predicate); so is a usage
error (argparse's code).  The exit codes of every command are listed in ``docs/cli.md``.

Start-up: a command imports what it needs when it runs.  ``main`` registers only the subcommand
named on the command line (all of them for ``--help`` or an unknown name, none for
``--version``), so ``exactstreet check`` never loads the modules of ``search`` (dask, ray) or
of the walk (sympy); ``benchmarks/bench_startup.py`` measures it.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from .. import __version__
from ..errors import ExactStreetError

__all__ = ["COMMANDS", "DEFAULT_ARGV", "build_parser", "main"]

#: Subcommand modules of this package, in the order ``--help`` lists them.
COMMANDS = ("check", "see", "lines", "move", "walk", "expect", "search", "certify", "verify",
            "examples")

#: What bare ``exactstreet`` runs: ``certify`` on its default, the bundled example
#: ``exactstreet.streets.examples.DEFAULT``.
DEFAULT_ARGV = ("certify",)

#: Exit code of a usage error (:data:`exactstreet.cli.common.EXIT_INVALID`).
_EXIT_USAGE = 2


class _UsageError(Exception):
    def __init__(self, prog: str, message: str) -> None:
        super().__init__(message)
        self.prog = prog


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (and no exit from inside)."""

    def error(self, message: str) -> NoReturn:
        raise _UsageError(self.prog, message)


def build_parser(commands: Sequence[str] = COMMANDS) -> argparse.ArgumentParser:
    """The parser with the subcommands ``commands`` registered (each module imported)."""
    parser = _Parser(
        prog="exactstreet",
        description="Exact verification of walking-in-streets strategies. With no arguments: "
                    f"'exactstreet {' '.join(DEFAULT_ARGV)}'.")
    parser.add_argument("--version", action="version", version=f"exactstreet {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in commands:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def _needed(args: Sequence[str]) -> Sequence[str]:
    """The subcommands to register for ``args``: the one named first, none for a lone
    ``--version``, every one otherwise (``--help`` lists them; an unknown name is refused with
    the list)."""
    if args and args[0] in COMMANDS:
        return (args[0],)
    if list(args) == ["--version"]:
        return ()
    return COMMANDS


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if not args_list:
        args_list = list(DEFAULT_ARGV)
    parser = build_parser(_needed(args_list))
    try:
        args = parser.parse_args(args_list)
    except _UsageError as exc:
        from .common import error_line

        print(f"{exc.prog}: error: {error_line(exc)} (see '{exc.prog} --help')", file=sys.stderr)
        return _EXIT_USAGE
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    if args.command is None:
        parser.print_help()
        return _EXIT_USAGE
    try:
        return int(args.func(args))
    except ExactStreetError as exc:
        from .common import handle_error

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
