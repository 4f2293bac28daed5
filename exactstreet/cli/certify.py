"""``exactstreet certify [FILE]``: decide every claim on a street, write its certificate and report.

The whole story on one instance (the README's main job; bare ``exactstreet`` runs it on the
bundled example :data:`exactstreet.streets.examples.DEFAULT`): every claim id of
:data:`exactstreet.claims.CLAIMS` is decided with :func:`exactstreet.claims.decide` for each
strategy asked (``--strategy both``, the default: the deterministic one and the randomized one
with ``--seed`` or a fixed ``--eps``), then

* the certificate (:func:`exactstreet.certificates.certificate.certificate_for`) is written to ``-o
  CERT``
  (default ``exactstreet-out/<name>.cert.json``), atomically;
* the HTML report (:mod:`exactstreet.report.report`) beside it, ``<stem>.report.html``, or to
  ``--report OUT.html`` (``--no-report``: none), atomically;
* a short table of verdicts and the paths written are printed (``--json``: one object, keys in
  ``docs/report.md``).

Which claims per strategy: ``street-check`` once (it is not about a walk); ``det-ratio-9`` with
the deterministic strategy only and ``rand-ratio-5.33`` (the expectation, decided by whatever
decider :func:`~exactstreet.claims.decide` has for it; ``undecided`` when none) with the
randomized one only; every other claim with each strategy.  An exact predicate that cannot be
decided while deciding one claim makes that claim ``undecided`` with the reason; the others are
still decided.

Exit codes (``docs/cli.md``), once the certificate and the report are written: 0 every claim
is decided, ``holds`` or ``refuted`` (the certificate is the product, and a refutation in it is a
finding, not a failure of the command); 1 the input is not a street for ``(s, t)``; 3 a claim is
undecided (also one left out with ``--skip``), each reason printed in full (standard error).
2 on bad input or an unwritable path (one line, no traceback), in which case nothing is written.
Output paths follow ``docs/cli.md``: ``-o`` and ``--report`` must name a file in an existing
directory, or in exactstreet's own ``exactstreet-out/``, which is created.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
from dataclasses import replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from ..claims.verdicts import CLAIMS, Verdict, check_claim_id, rand_ratio
from ..claims.walks import Decision, WalkParams
from ..errors import InputError, UndecidedError
from ..files import DEFAULT_OUTPUT_DIR, check_output_path
from ..numbers.rational import parse_rational
from ..registry import decide
from ..streets.examples import DEFAULT
from ..streets.formats import FORMATS, StreetInput
from .common import (
    EXIT_NOT_STREET,
    EXIT_UNDECIDED,
    emit_json,
    exit_code,
    input_header,
    integer,
    load_input,
    report_undecided,
    write_atomic,
)

__all__ = ["DEFAULT_DIR", "certifiable", "decide_all", "default_paths", "plan", "register", "run"]

#: Where the certificate and the report go when ``-o`` is not given (the one directory
#: exactstreet creates, :data:`exactstreet.files.DEFAULT_OUTPUT_DIR`).
DEFAULT_DIR = DEFAULT_OUTPUT_DIR

STRATEGIES = ("deterministic", "randomized")

#: Stands for the certificate's digest in the report until the certificate is written (the
#: report is rendered first, so that nothing is written when rendering fails).
_DIGEST_SLOT = "@@certificate-sha256@@"


def register(sub: Any) -> None:
    p = sub.add_parser(
        "certify", help="decide every claim on a street; write its certificate and HTML report",
        description="Decide every claim of the paper on the street FILE (default: the bundled "
                    f"example {DEFAULT!r}) with the deterministic and the randomized strategy, "
                    "write the certificate and a self-contained HTML report, and print the "
                    "verdicts and where the files are. Exit 0 when both files were written "
                    "and every claim is decided (a refuted claim is a finding), 1 not a street, "
                    "2 bad input, 3 a claim undecided or skipped.")
    p.add_argument("file", metavar="FILE", nargs="?", default=DEFAULT,
                   help="a .json/.geojson/.wkt file, '-' for stdin, or an example name (see "
                        f"'exactstreet examples'; default {DEFAULT})")
    p.add_argument("--format", choices=FORMATS, default=None,
                   help="input format (default: by extension, else by content)")
    p.add_argument("--s", type=integer, default=None, metavar="I",
                   help="start vertex (input index; overrides the file's s)")
    p.add_argument("--t", type=integer, default=None, metavar="J",
                   help="target vertex (input index; overrides the file's t)")
    # walk options default to None: an option not given takes the file's walk parameters
    p.add_argument("--strategy", choices=("both", *STRATEGIES), default=None,
                   help="which strategies walk (default both, or the file's walk.strategy)")
    p.add_argument("--reading", default=None,
                   help="how the robot names g_l, g_r for the walk claims: oracle (default), "
                        "scan or adjacent; identify-<reading> claims always use their reading")
    p.add_argument("--seed", type=integer, default=None,
                   help="seed of the randomized strategy's draws (default 0)")
    p.add_argument("--eps", default=None, metavar="E",
                   help="a fixed eps in [0, 1) for every funnel of the randomized strategy, "
                        "exact (e.g. 1/2); with --first instead of the seeded coin")
    p.add_argument("--first", choices=("right", "left"), default=None,
                   help="the side of the odd funnel stages (deterministic, or with --eps)")
    p.add_argument("--unit", default=None, metavar="U",
                   help="the step unit u, an exact positive number (default 1)")
    p.add_argument("--max-moves", type=integer, default=None, metavar="N",
                   help="a walk not at t after N moves is undecided (default 200)")
    p.add_argument("--arrival", choices=("rules", "restart"), default=None,
                   help="at the reached vertex of the gap walked toward: the paper's rules 1-3 "
                        "(default) or the variant 'restart' (a new funnel); docs/policies.md")
    p.add_argument("-o", "--output", default=None, metavar="CERT",
                   help=f"the certificate (default {DEFAULT_DIR}/<name>.cert.json)")
    p.add_argument("--report", default=None, metavar="OUT.html",
                   help="the HTML report (default beside the certificate, <stem>.report.html)")
    p.add_argument("--no-report", action="store_true", help="write no report")
    p.add_argument("--visibility-at", default=None, metavar="K,K",
                   help="the stops whose visibility region the report draws (0 is s, K the stop "
                        "after move K; default: s, the event stops, the last stop)")
    p.add_argument("--skip", action="append", default=[], metavar="CLAIM[,CLAIM]",
                   help="leave these claims undecided (recorded as skipped), e.g. --skip "
                        "rand-ratio-5.33 when the certified expectation takes too long")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


# -- arguments ----------------------------------------------------------------------------------


def _params(args: argparse.Namespace) -> WalkParams:
    """The base walk parameters from the options (exact; bad values are ``InputError``)."""
    from ..policies.readings import READINGS

    if args.reading not in READINGS:
        raise InputError(f"--reading {args.reading!r}: known readings are "
                         f"{', '.join(sorted(READINGS))}", field="--reading")
    unit = parse_rational(args.unit, "--unit")
    if unit <= 0:
        raise InputError(f"--unit must be positive, got {args.unit}", field="--unit")
    eps = None
    if args.eps is not None:
        e = parse_rational(args.eps, "--eps")
        if not 0 <= e < 1:
            raise InputError(f"--eps must lie in [0, 1), got {args.eps}", field="--eps")
        eps = Fraction(int(e.numerator), int(e.denominator))
    if args.max_moves < 1:
        raise InputError(f"--max-moves must be at least 1, got {args.max_moves}",
                         field="--max-moves")
    return WalkParams(reading=args.reading, unit=unit, eps=eps, first=args.first,
                      seed=None if eps is not None else args.seed, max_moves=args.max_moves,
                      arrival=getattr(args, "arrival", None) or "rules")


def _stops(text: str | None) -> list[int] | None:
    if text is None:
        return None
    out = []
    for part in text.split(","):
        try:
            k = integer(part)
        except argparse.ArgumentTypeError:
            raise InputError(f"--visibility-at: {part.strip()!r} is not a stop number",
                             field="--visibility-at") from None
        if k < 0:
            raise InputError(f"--visibility-at: stop {k} is negative", field="--visibility-at")
        out.append(k)
    return out


def _name(inp: StreetInput) -> str:
    """A file-name-safe name of the input: its ``name`` field, else the file's stem."""
    raw = inp.name or Path(inp.source.removeprefix("example ")).stem or "street"
    safe = re.sub(r"[^A-Za-z0-9._-]+", "-", raw).strip("-.")
    return safe or "street"


def default_paths(inp: StreetInput, output: str | None,
                  report: str | None) -> tuple[Path, Path]:
    """The certificate's and the report's paths: ``exactstreet-out/<name>.cert.json`` and
    the report beside the certificate (``x.cert.json`` -> ``x.report.html``)."""
    cert = Path(output) if output is not None else Path(DEFAULT_DIR) / f"{_name(inp)}.cert.json"
    if report is not None:
        return cert, Path(report)
    stem = cert.name
    for suffix in (".json", ".cert"):
        stem = stem.removesuffix(suffix)
    return cert, cert.with_name(f"{stem or 'street'}.report.html")


# -- deciding -----------------------------------------------------------------------------------


def plan(strategies: tuple[str, ...], base: WalkParams) -> list[tuple[str, WalkParams]]:
    """Which claim with which parameters (module docstring)."""
    first = replace(base, strategy=strategies[0])
    out: list[tuple[str, WalkParams]] = [("street-check", first)]
    for strategy in strategies:
        p = replace(base, strategy=strategy)
        for claim in CLAIMS:
            if claim == "street-check":
                continue
            if claim == "det-ratio-9" and strategy != "deterministic":
                continue
            if claim == "rand-ratio-5.33" and strategy != "randomized":
                continue
            out.append((claim, p))
    return out


def decide_all(street: Any, todo: list[tuple[str, WalkParams]], *,
               skip: frozenset[str] = frozenset()) -> list[tuple[str, WalkParams, Decision]]:
    """Decide every ``(claim, params)``; an undecidable predicate makes that claim undecided,
    and so does ``skip`` (with that reason).  After the randomized strategy's per-walk claims
    comes ``rand-ratio-5.33-draw``: that one draw's ratio against ``1 + 3/ln 2``
    (:func:`exactstreet.claims.rand_ratio`; it says nothing of the expectation)."""
    out = []
    for claim, params in todo:
        if claim in skip:
            out.append((claim, params, Decision(Verdict(claim, "undecided",
                                                        "not decided: skipped (--skip)"))))
            continue
        try:
            decision = decide(street, claim, params)
        except UndecidedError as exc:
            decision = Decision(Verdict(claim, "undecided",
                                        f"an exact predicate was not decided: {exc}"))
        out.append((claim, params, decision))
        if claim == "terminates" and params.strategy == "randomized" and decision.walk:
            draw = "rand-ratio-5.33-draw"
            out.append((draw, params, Decision(rand_ratio(decision.walk), decision.walk)))
    return out


def certifiable(entries: list[tuple[str, WalkParams, Decision]], names: tuple[str, ...]
                ) -> list[tuple[str, WalkParams, Decision]]:
    """The entries a certificate holds: the claims the checker re-derives (``names``), with
    their walks (``rand-ratio-5.33``: with its expectation's subdivision, which
    :func:`exactstreet.certificates.certificate.certificate_for` writes), or ``undecided``,
    asserting nothing.  The others are reported, not certified
    (:func:`exactstreet.certificates.certificate.certificate_for` refuses a decided one, and the
    checker refuses any entry of a claim it cannot re-derive)."""
    return [e for e in entries if e[0] in names
            and (e[2].walk is not None or e[2].verdict.status == "undecided"
                 or e[0] == "rand-ratio-5.33")]


# -- output -------------------------------------------------------------------------------------


def _prepare_dir(path: Path, option: str) -> None:
    """The output rule of :func:`exactstreet.files.check_output_path`: the parent must exist,
    except exactstreet's own output directory, which is created now."""
    check_output_path(path, option, create=True)


def _write(path: Path, option: str, write: Any) -> None:
    try:
        write()
    except OSError as exc:
        raise InputError(f"{option} {path}: cannot write: {exc.strerror or exc}",
                         field=option) from None


def _table(entries: list[tuple[str, WalkParams, Decision]],
           strategies: tuple[str, ...]) -> list[str]:
    from ..report.report import claim_order

    cells: dict[str, dict[str, str]] = {}
    for claim, params, d in entries:
        v = d.verdict
        text = v.status
        if "ratio" in v.figures:
            text += f" (ratio {v.figures['ratio']})"
        if v.status == "refuted" and claim != "street-check":
            from ..certificates.certificate import effective_params
            from ..claims.scope import scope_of

            ep = effective_params(claim, params)
            text += f" [{scope_of(d, street=None, reading=ep.reading, arrival=ep.arrival)[0]}]"
        cells.setdefault(claim, {})["all" if claim == "street-check" else params.strategy] = text
    cells = dict(sorted(cells.items(), key=lambda kv: claim_order(kv[0])))
    width = max(len(c) for c in cells) + 2
    col = max([len(s) for s in strategies] + [len(t) for row in cells.values()
                                              for t in row.values()]) + 2
    lines = ["claim".ljust(width) + "".join(s.ljust(col) for s in strategies).rstrip()]
    for claim, row in cells.items():
        if "all" in row:
            lines.append((claim.ljust(width) + row["all"]).rstrip())
        else:
            lines.append((claim.ljust(width) + "".join(row.get(s, "-").ljust(col)
                                                       for s in strategies)).rstrip())
    return lines


#: The walk options and their defaults; an option not given takes the input file's
#: ``walk.<option>`` first (docs/format.md).
OPTION_DEFAULTS = {"strategy": "both", "reading": "oracle", "seed": 0, "eps": None,
                   "first": "right", "unit": "1", "max_moves": 200,
                   "arrival": "rules"}


def run(args: argparse.Namespace) -> int:
    from ..certificates import certificate as certificates
    from ..report.report import render_report
    from .walkfile import apply_file_walk, describe

    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    used = apply_file_walk(args, inp, OPTION_DEFAULTS)
    base = _params(args)
    skip = frozenset(c.strip() for part in args.skip for c in part.split(",") if c.strip())
    for c in sorted(skip):
        check_claim_id(c)
    stops = _stops(args.visibility_at)
    street = inp.street()
    cert_path, report_path = default_paths(inp, args.output, args.report)
    if not args.no_report and report_path.resolve() == cert_path.resolve():
        raise InputError(f"--report {report_path}: the same file as the certificate",
                         field="--report")
    for path, option in ((cert_path, "-o"), (report_path, "--report")):
        if option == "-o" or not args.no_report:
            check_output_path(path, option)  # before any work; directories made when writing
    strategies = STRATEGIES if args.strategy == "both" else (args.strategy,)
    entries = decide_all(street, plan(strategies, base), skip=skip)
    in_cert = certifiable(entries, certificates.CERTIFIABLE)
    cert = certificates.certificate_for(street, in_cert, extra={
        "command": "certify", "source": inp.source, "name": inp.name})
    checked = {(c, p.strategy) for c, p, d in in_cert
               if d.walk is not None or (c == "rand-ratio-5.33"
                                         and d.verdict.status != "undecided")}
    report_html = None
    if not args.no_report:
        # the report is built before anything is written: a failure leaves no file behind
        title = f"exactstreet certify: {inp.label}"
        report_html = render_report(
            street, entries, title=title, source=inp.source, description=inp.description,
            certificate=os.path.relpath(cert_path, report_path.parent),
            certificate_sha256=_DIGEST_SLOT, certified=checked,
            stops=None if stops is None else {s: stops for s in strategies})
    _prepare_dir(cert_path, "-o")
    if report_html is not None:
        _prepare_dir(report_path, "--report")
    _write(cert_path, "-o", lambda: certificates.write_certificate(cert_path, cert))
    digest = hashlib.sha256(cert_path.read_bytes()).hexdigest()
    if report_html is not None:
        # the report names the digest of the certificate file exactly as written
        page = report_html.replace(_DIGEST_SLOT, digest)
        try:
            _write(report_path, "--report", lambda: write_atomic(report_path, page))
        except InputError:
            cert_path.unlink(missing_ok=True)  # no certificate without its report
            raise
    if args.json:
        emit_json({
            **input_header(inp),
            "s": inp.s, "t": inp.t,
            "strategies": list(strategies),
            "walk_params_from_file": used,
            "verdicts": [{"claim": c, "strategy": None if c == "street-check" else p.strategy,
                          "status": d.verdict.status, "certified": (c, p.strategy) in checked,
                          "detail": d.verdict.detail, "figures": dict(d.verdict.figures)}
                         for c, p, d in entries],
            "certificate": str(cert_path),
            "certificate_sha256": digest,
            "report": None if report_html is None else str(report_path),
        })
        return _exit(street, entries)
    P = inp.polygon
    print(f"{inp.label}: {P.n} vertices, s = {inp.s}, t = {inp.t}")
    note = describe(used, args)
    if note:
        print(note)
    for line in _table(entries, strategies):
        print("  " + line)
    print(f"certificate written to {cert_path}")
    if report_html is not None:
        print(f"report written to {report_path}")
    return _exit(street, entries)


def _exit(street: Any, entries: list[tuple[str, WalkParams, Decision]]) -> int:
    """The exit code (module docstring); each undecided claim's reason on standard error."""
    from ..streets.street import decide_street

    if not decide_street(street).street:
        return EXIT_NOT_STREET
    # a refutation is written into the certificate: for certify it is a result like 'holds'
    code = exit_code(d.verdict.status for _, _, d in entries if d.verdict.status != "refuted")
    if code == EXIT_UNDECIDED:
        for claim, params, d in entries:
            if d.verdict.status == "undecided":
                who = "" if claim == "street-check" else f" ({params.strategy})"
                report_undecided(f"{claim}{who}: {d.verdict.detail}")
    return code
