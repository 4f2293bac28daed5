"""What every ``exactstreet`` subcommand shares: reading the input, exit codes, errors, JSON.

Input: a FILE argument is a path (``.json``, ``.geojson``, ``.wkt``, or detected by content),
``-`` for standard input, or the name of a bundled example (``exactstreet check funnel``); an
existing file wins over an example of the same name.

Errors: every :class:`~exactstreet.errors.ExactStreetError` becomes one line on standard error,
``exactstreet: error: <message>``, and exit code :data:`EXIT_INVALID` (2), never a traceback;
with ``--json`` the same error is also printed as a JSON object with ``"valid": false`` on
standard output, so a script reading the JSON always gets an object.

JSON output is exact: every rational is a string (``"7/2"``), and :func:`emit_json` refuses a
float anywhere in the object, so no later subcommand can leak one by accident.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from collections.abc import Iterable
from typing import Any

from ..errors import ExactStreetError, InputError, InvalidPolygonError, UndecidedError
from ..files import check_output_path, write_atomic  # noqa: F401 - re-exported
from ..geometry.kernel import Point
from ..numbers.rational import Q, rational_to_str
from ..streets import examples
from ..streets.formats import FORMATS, StreetInput, parse_text, read_street_file

__all__ = [
    "EXIT_INVALID",
    "EXIT_NOT_STREET",
    "EXIT_OK",
    "EXIT_UNDECIDED",
    "add_input_arguments",
    "check_output_path",
    "emit_json",
    "error_line",
    "exit_code",
    "handle_error",
    "integer",
    "load_input",
    "point_json",
    "q_json",
    "report_undecided",
    "segment_json",
    "write_atomic",
]

#: The polygon is a street (or, for non-deciding commands, success).
EXIT_OK = 0
#: A valid simple polygon, but not a street (a claim refuted, for claim commands).
EXIT_NOT_STREET = 1
#: Invalid input or usage (argparse's own usage error code).
EXIT_INVALID = 2
#: Something was not decided: an exact predicate beyond the budget, a claim left undecided, a
#: walk that did not reach ``t`` (reported with the reason, never guessed).
EXIT_UNDECIDED = 3


def exit_code(statuses: Iterable[str], *, complete: bool = True) -> int:
    """The exit code of a command that decides claims (the table of ``docs/cli.md``).

    :data:`EXIT_NOT_STREET` (1) when any status is ``refuted``: a refutation is a finding that
    the undecided rest cannot undo; else :data:`EXIT_UNDECIDED` (3) when any is ``undecided``
    or the run is not ``complete`` (a walk that did not reach ``t``); else :data:`EXIT_OK`.
    """
    seen = set(statuses)
    if "refuted" in seen:
        return EXIT_NOT_STREET
    if "undecided" in seen or not complete:
        return EXIT_UNDECIDED
    return EXIT_OK


def report_undecided(reason: str) -> None:
    """The one line on standard error that goes with exit code 3: what was not decided."""
    print(f"exactstreet: undecided: {' '.join(reason.split())}", file=sys.stderr)


def integer(text: str) -> int:
    """An ``argparse`` type: a decimal integer in ASCII digits (``int`` alone also reads
    ``"\u0662"`` or a fullwidth ``"\uff12"`` as 2, which no reader of the command would)."""
    t = text.strip()
    if not (t.isascii() and re.fullmatch(r"[+-]?[0-9]+", t)):
        raise argparse.ArgumentTypeError(f"expected an integer in digits 0-9, got {text!r}")
    return int(t)


def add_input_arguments(parser: argparse.ArgumentParser, *, st: bool = True) -> None:
    """``FILE``, ``--format`` and (when ``st``) ``--s I``, ``--t J`` overriding the file's."""
    parser.add_argument("file", metavar="FILE",
                        help="a .json/.geojson/.wkt file, '-' for stdin, or an example name "
                             "(see 'exactstreet examples')")
    parser.add_argument("--format", choices=FORMATS, default=None,
                        help="input format (default: by extension, else by content)")
    if st:
        parser.add_argument("--s", type=integer, default=None, metavar="I",
                            help="start vertex (input index; overrides the file's s)")
        parser.add_argument("--t", type=integer, default=None, metavar="J",
                            help="target vertex (input index; overrides the file's t)")


def load_input(spec: str, *, fmt: str | None = None, s: int | None = None,
               t: int | None = None) -> StreetInput:
    """Read a street from a path, ``-`` (stdin) or a bundled example name."""
    if spec == "-":
        try:
            text = sys.stdin.read()
        except UnicodeDecodeError:
            raise InputError("<stdin>: not UTF-8 text", field="file") from None
        if not text.strip():
            raise InputError("<stdin>: no input", field="file")
        return parse_text(text, source="<stdin>", fmt=fmt, s=s, t=t)  # type: ignore[arg-type]
    if not os.path.lexists(spec) and spec in examples.names():
        return parse_text(examples.load(spec), source=f"example {spec}", fmt="json", s=s, t=t)
    if not os.path.lexists(spec):
        hint = "" if os.sep in spec or "." in spec else \
            " (and no bundled example of that name; see 'exactstreet examples')"
        raise InputError(f"{spec}: file not found{hint}", field="file")
    return read_street_file(spec, fmt=fmt, s=s, t=t)  # type: ignore[arg-type]


# -- JSON ----------------------------------------------------------------------------------


def input_header(inp: StreetInput) -> dict[str, Any]:
    """The keys every subcommand's JSON starts with: what was read and how it was oriented."""
    P = inp.polygon
    return {
        "valid": True,
        "source": inp.source,
        "name": inp.name,
        "format": inp.format,
        "n_vertices": P.n,
        "orientation": P.input_orientation.name.lower(),
    }


def q_json(value: Any) -> str:
    """An exact rational as JSON text (``"3"``, ``"-7/2"``)."""
    return rational_to_str(Q(value))


def point_json(p: Point) -> list[str]:
    return [q_json(p[0]), q_json(p[1])]


def segment_json(a: Point, b: Point) -> list[list[str]]:
    return [point_json(a), point_json(b)]


def _no_float(obj: Any, where: str = "$") -> None:
    if isinstance(obj, float):
        raise TypeError(f"float in JSON output at {where}: exactstreet output is exact")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _no_float(v, f"{where}.{k}")
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _no_float(v, f"{where}[{i}]")


def emit_json(obj: Any, *, stream: Any = None) -> None:
    """Print ``obj`` as one JSON document (indented); a float anywhere is a bug (TypeError)."""
    _no_float(obj)
    print(json.dumps(obj, indent=2), file=stream or sys.stdout)


# -- errors --------------------------------------------------------------------------------


def error_line(exc: BaseException) -> str:
    """The one-line message of an error (newlines folded)."""
    return " ".join(str(exc).split()) or type(exc).__name__


def handle_error(exc: ExactStreetError, *, prog: str = "exactstreet",
                 as_json: bool = False) -> int:
    """Report ``exc`` (one line on stderr; also a JSON object when ``as_json``); the exit code."""
    msg = error_line(exc)
    undecided = isinstance(exc, UndecidedError)
    if as_json:
        out: dict[str, Any] = {"valid": not isinstance(exc, InputError), "street": None,
                               "undecided": undecided, "error": msg}
        if isinstance(exc, InputError) and exc.field:
            out["field"] = exc.field
        if isinstance(exc, InvalidPolygonError):
            out["vertices"] = list(exc.vertices)
            out["edges"] = list(exc.edges)
        emit_json(out)
    print(f"{prog}: {'undecided' if undecided else 'error'}: {msg}", file=sys.stderr)
    return EXIT_UNDECIDED if undecided else EXIT_INVALID
