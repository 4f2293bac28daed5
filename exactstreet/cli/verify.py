"""``exactstreet verify CERT``: re-check a certificate with the independent checker.

Exit codes: 0 the certificate is valid (every verdict re-derived as stated), 1 invalid (the first
failing step is named on standard error, or in ``failing_step`` with ``--json``), 2 unreadable
(no such file, not UTF-8, not JSON — e.g. truncated —, or an object that repeats a key, which
JSON readers resolve differently).  The exit code is about the certificate: a valid certificate
whose verdicts are ``undecided`` or ``refuted`` exits 0, and lists them (``docs/cli.md``).
The check itself is :func:`exactstreet.checker.check`, which uses only the Python standard
library and none of the pipeline; this command only reads the file and reports.  ``-`` reads
standard input.

``--json`` prints ``{"valid", "certificate", "failing_step", "verdicts": [{"claim",
"status", "basis"}]}``, ``basis`` saying per walk parameter (and ``s``, ``t``, the verdict, the
strategy's decisions) whether the checker re-derived it, checked only its consistency, or the
verdict does not use it; the text output prints the same.  The certificate format is
``docs/certificates.md``.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .. import checker
from ..errors import InputError
from ..files import DuplicateKeyError, strict_json_loads
from .common import EXIT_NOT_STREET, EXIT_OK, emit_json

__all__ = ["EXIT_INVALID_CERT", "read_text", "register", "run"]

#: The certificate was read but does not check.
EXIT_INVALID_CERT = EXIT_NOT_STREET


def register(sub: Any) -> None:
    p = sub.add_parser(
        "verify", help="re-check a certificate with the independent checker",
        description="Re-derive every verdict of a certificate with exactstreet's independent "
                    "checker (standard library only). Exit 0: valid, 1: invalid (the first "
                    "failing step is named), 2: unreadable.")
    p.add_argument("cert", metavar="CERT", help="a certificate file ('-' for stdin)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def read_text(spec: str) -> str:
    """The certificate's text; :class:`InputError` (exit 2) when it cannot be read."""
    try:
        if spec == "-":
            return sys.stdin.read()
        with open(spec, encoding="utf-8") as fh:
            return fh.read()
    except FileNotFoundError:
        raise InputError(f"{spec}: file not found", field="cert") from None
    except UnicodeDecodeError:
        raise InputError(f"{spec}: not UTF-8 text", field="cert") from None
    except OSError as exc:
        raise InputError(f"{spec}: cannot read: {exc.strerror or exc}", field="cert") from None


def run(args: argparse.Namespace) -> int:
    text = read_text(args.cert)
    try:
        # the checker's own reader keeps the last of a repeated key; refuse the file first
        strict_json_loads(text)
    except DuplicateKeyError as exc:
        raise InputError(f"{args.cert}: {exc}", field=exc.field) from None
    except ValueError:
        pass  # not JSON: the checker's reader says so below
    try:
        cert = checker.loads(text)
    except ValueError as exc:  # json.JSONDecodeError is a ValueError
        raise InputError(f"{args.cert}: not a readable certificate: {exc}",
                         field="cert") from None
    result = checker.check(cert)
    code = EXIT_OK if result.valid else EXIT_INVALID_CERT
    if args.json:
        emit_json({"valid": result.valid, "certificate": args.cert,
                   "failing_step": result.failing_step,
                   "verdicts": [{"claim": c, "status": s, "basis": b} for (c, s), b
                                in zip(result.verdicts, result.params, strict=False)]})
        return code
    if result.valid:
        print(f"{args.cert}: valid")
        for (claim, status), basis in zip(result.verdicts, result.params, strict=False):
            # what the checker re-derived and what it only checked for consistency
            print(f"  {claim}: {status}")
            for key, text in basis.items():
                print(f"    {key}: {text}")
    else:
        print(f"{args.cert}: INVALID: {result.failing_step}")
        print(f"exactstreet: invalid certificate: {result.failing_step}", file=sys.stderr)
    return code
