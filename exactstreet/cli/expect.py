"""``exactstreet expect FILE``: the certified expected ratio of the randomized strategy.

Prints the proved enclosure ``[lo, hi]`` of ``E[path length] / shortest path`` over the
strategy's ``eps ~ U[0, 1)`` and coin ``X`` (fresh per funnel), the verdict of claim
``rand-ratio-5.33`` (``hi < 1 + 3/ln 2``: holds; ``lo > 1 + 3/ln 2``: refuted; else undecided),
how many pieces the subdivision has and how much of eps-space needed splitting.  ``--mc N``
adds a Monte Carlo cross-check (``N`` walks of the policy's own seeded draw; a 99.9 % CLT
interval, which must overlap the enclosure).  ``--plot FILE.png|FILE.svg`` draws the path ratio
as a function of ``eps`` for both coins (floats for the drawing only).

Long runs (docs/expect.md section 9): ``--checkpoint F.json`` keeps every evaluated box in
``F.json`` (rewritten atomically every few seconds, at the end and on Ctrl-C) and resumes from
it when it exists (same street and options, else exit 2 naming the option); ``--time-limit S``
stops evaluating boxes after ``S`` seconds and reports the ones left as unbounded (a proved
``[lo, inf)``; ``"stopped": "time limit"`` in the JSON; the checkpoint keeps them pending);
``--jobs N`` evaluates boxes in ``N`` worker processes (same pieces and enclosure as one job).

Exit codes (``docs/cli.md``): 0 the claim holds, 1 refuted or not a street (as ``check`` and
``walk``), 2 invalid input (or a checkpoint of another run or corrupt, or an output path in a
missing directory), 3 undecided (also after a time limit that leaves it open), 130 interrupted
(Ctrl-C; with ``--checkpoint`` the message says where the run is kept and how to resume it).
The method and its proofs: ``docs/expect.md``.
"""

from __future__ import annotations

import argparse
import io
import math
import sys
from fractions import Fraction
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..numbers.rational import Q, rational_to_str
from .common import (
    EXIT_NOT_STREET,
    EXIT_OK,
    EXIT_UNDECIDED,
    add_input_arguments,
    check_output_path,
    emit_json,
    input_header,
    integer,
    load_input,
    report_undecided,
    write_atomic,
)

__all__ = ["EXIT_INTERRUPTED", "parse_seconds", "parse_tol", "register", "run", "write_plot"]

#: Interrupted by Ctrl-C (as ``exactstreet search`` and the top-level handler).
EXIT_INTERRUPTED = 130


def register(sub: Any) -> None:
    p = sub.add_parser(
        "expect", help="certified expected ratio of the randomized strategy",
        description="Enclose E[path]/shortest path of the randomized strategy over eps and the "
                    "coin, with every bound proved, and decide claim rand-ratio-5.33 "
                    "(exit 0 holds, 1 refuted, 2 invalid input, 3 undecided).")
    add_input_arguments(p)
    p.add_argument("--tol", default="1e-6", metavar="Q",
                   help="width of the enclosure (exact: '1e-6', '1/1000000'; default 1e-6)")
    p.add_argument("--reading", default="oracle",
                   help="how the robot names g_l, g_r: oracle (default), scan, adjacent")
    p.add_argument("--unit", default="1", metavar="Q", help="step unit u (exact rational)")
    p.add_argument("--arrival", choices=("rules", "restart"), default="rules",
                   help="at the reached vertex of the gap walked toward: the paper's rules 1-3 "
                        "(default) or the variant 'restart' (a new funnel); docs/policies.md")

    p.add_argument("--max-pieces", type=integer, default=4000, metavar="N",
                   help="stop refining at N pieces (default 4000)")
    p.add_argument("--mc", type=integer, default=0, metavar="N",
                   help="also a Monte Carlo cross-check with N walks (default: none)")
    p.add_argument("--seed", type=integer, default=0, help="first seed of the Monte Carlo walks")
    p.add_argument("--plot", default=None, metavar="FILE",
                   help="draw the ratio against eps for both coins (.png or .svg)")
    p.add_argument("--checkpoint", default=None, metavar="F.json",
                   help="keep the evaluated boxes in F.json and resume from it if it exists")
    p.add_argument("--time-limit", default=None, metavar="SECONDS",
                   help="stop evaluating boxes after SECONDS (the rest reported unbounded)")
    p.add_argument("--jobs", type=integer, default=1, metavar="N",
                   help="evaluate boxes in N worker processes (default 1)")
    p.add_argument("--no-renewal", dest="renewal", action="store_false",
                   help="re-subdivide every later funnel in every box (the reference; "
                        "default: the renewal at a funnel's entry, docs/expect.md section 10)")
    p.add_argument("--no-range-split", dest="range_split", action="store_false",
                   help="split the box at every sign the ball and the mean value form do not "
                        "show constant (the reference; default: try sub-boxes first, "
                        "docs/expect.md section 11)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def parse_seconds(text: str | None) -> float | None:
    """``--time-limit``: a finite number of seconds ``>= 0`` (a duration, not geometry: a
    float is fine), or ``None``."""
    if text is None:
        return None
    try:
        if not text.isascii():  # float() reads "\uff12" as 2
            raise ValueError(text)
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and v >= 0):
        raise InputError(f"--time-limit must be a number of seconds >= 0 (digits 0-9), got "
                         f"{text!r}",
                         field="time-limit")
    return v


def _check_checkpoint(path: str | None) -> None:
    if path is not None:
        check_output_path(path, "--checkpoint")


def parse_tol(text: str, what: str = "tol") -> Any:
    """An exact positive rational from ``"1e-6"``, ``"0.001"`` or ``"1/1000"``."""
    try:
        if not text.isascii():  # Fraction() reads "\u0662" as 2
            raise ValueError(text)
        q = Fraction(text.strip())
    except (ValueError, ZeroDivisionError):
        raise InputError(f"--{what}: not an exact number (digits 0-9: '1e-6', '1/1000'): "
                         f"{text!r}", field=what) from None
    if q <= 0:
        raise InputError(f"--{what} must be positive, got {text!r}", field=what)
    return Q(q.numerator, q.denominator)


def _rat(q: Any) -> str:
    return rational_to_str(Q(q))


def run(args: argparse.Namespace) -> int:
    from ..expectation.crosscheck import monte_carlo
    from ..expectation.enclosures import decimal_down, decimal_up
    from ..expectation.runs import expected_ratio
    from ..streets.street import decide_street

    tol = parse_tol(args.tol)
    unit = parse_tol(args.unit, "unit")
    if args.plot is not None and Path(args.plot).suffix.lower() not in (".png", ".svg"):
        raise InputError(f"--plot: the file must end in .png or .svg, got {args.plot!r}",
                         field="plot")
    if args.plot is not None:
        check_output_path(args.plot, "--plot")
    if args.max_pieces < 1:
        raise InputError("--max-pieces must be at least 1", field="max-pieces")
    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}", field="jobs")
    seconds = parse_seconds(args.time_limit)
    _check_checkpoint(args.checkpoint)
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    street = inp.street()
    if not decide_street(street).street:
        msg = "the polygon is not a street for its s, t: the expected ratio is about streets"
        if args.json:
            emit_json({**input_header(inp), "street": False, "error": msg})
        print(f"exactstreet: {msg}", file=sys.stderr)
        return EXIT_NOT_STREET
    if args.checkpoint is not None:
        check_output_path(args.checkpoint, "--checkpoint", create=True)  # written all along
    try:
        e = expected_ratio(street, reading=args.reading, unit=unit, tol=tol,
                           max_pieces=args.max_pieces, checkpoint=args.checkpoint,
                           deadline_seconds=seconds, jobs=args.jobs, arrival=args.arrival,
                           renewal=args.renewal, range_split=args.range_split)
    except KeyboardInterrupt as exc:
        how = ("" if args.checkpoint is None else
               f"; resume with the same command (it reads --checkpoint {args.checkpoint})")
        print(f"exactstreet: {str(exc) or 'interrupted'}{how}"
              + ("" if args.checkpoint else " (nothing kept: give --checkpoint F.json)"),
              file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:
        # only the checkpoint is written during the run
        raise InputError(f"--checkpoint: cannot write {args.checkpoint!r}: "
                         f"{exc.strerror or exc}", field="checkpoint") from None
    stopped = "time limit" if e.stats.get("time_limit") else None
    v = e.verdict()
    mc = None
    if args.mc:
        mc = monte_carlo(street, samples=args.mc, seed=args.seed, reading=args.reading,
                         unit=unit, arrival=args.arrival)
    if args.plot is not None:
        write_plot(e, args.plot)
    kinds: dict[str, int] = {}
    for p in e.pieces:
        kinds[p.kind] = kinds.get(p.kind, 0) + 1
    lo_txt = decimal_down(e.lo, 12)
    hi_txt = "inf" if e.hi is None else decimal_up(e.hi, 12)
    code = {"holds": EXIT_OK, "refuted": EXIT_NOT_STREET}.get(v.status, EXIT_UNDECIDED)
    if code == EXIT_UNDECIDED:
        report_undecided(f"{v.claim}: {v.detail}")
    if args.json:
        out: dict[str, Any] = {
            **input_header(inp),
            "street": True,
            "reading": args.reading,
            "arrival": args.arrival,
            "unit": _rat(unit),
            "tol": _rat(tol),
            "enclosure": [lo_txt, hi_txt],
            "enclosure_exact": [_rat(e.lo), None if e.hi is None else _rat(e.hi)],
            "width": None if e.hi is None else decimal_up(e.hi - e.lo, 15),
            "exact": None if e.exact is None else v.figures.get("exact"),
            "verdict": {"claim": v.claim, "status": v.status, "detail": v.detail,
                        "figures": dict(v.figures)},
            "bounded_part_hi": decimal_up(e.bounded_hi(), 12),
            "unbounded_mass": decimal_up(e.unbounded_mass(), 15),
            "bound": v.figures["bound"],
            "pieces": len(e.pieces),
            "piece_kinds": kinds,
            "funnels": e.funnels,
            "split_mass": decimal_up(e.split_mass(), 12),
            "forked_mass": decimal_up(e.forked_mass(), 12),
            "transition_mass": decimal_up(e.transition_mass(), 12),
            "walks": e.walks,
            "stats": {k: int(x) for k, x in e.stats.items()},
            "undecided": e.undecided or None,
            "stopped": stopped,
            "checkpoint": args.checkpoint,
            "resumed_pieces": int(e.stats.get("resumed_pieces", 0)),
            "jobs": args.jobs,
            "monte_carlo": None if mc is None else {
                "samples": mc.samples, "failed": mc.failed,
                "mean": decimal_up(mc.mean, 12), "interval": [decimal_down(mc.lo, 12),
                                                              decimal_up(mc.hi, 12)],
                "confidence": "99.9% (CLT, z = 3.29)",
                "overlaps_enclosure": mc.overlaps(e.lo, e.hi)},
            "plot": args.plot,
        }
        emit_json(out)
        return code
    where = inp.name or inp.source
    print(f"{where}: E[path / shortest] of the randomized strategy ({args.reading} reading)")
    if e.exact is not None:
        print(f"  exact: {v.figures['exact']} (no funnel: the walk never consults eps or X)")
    print(f"  enclosure: [{lo_txt}, {hi_txt}]"
          + ("" if e.hi is None else f"  width {decimal_up(e.hi - e.lo, 3 + _digits(tol))}")
          + f"  (tol {args.tol})")
    print(f"  pieces: {len(e.pieces)} ({', '.join(f'{n} {k}' for k, n in sorted(kinds.items()))})"
          f", funnels {e.funnels}, walks {e.walks}")
    print(f"  eps-space that needed splitting: probability <= {decimal_up(e.split_mass(), 6)}"
          f"; one-sided transition boxes: <= {decimal_up(e.transition_mass(), 9)}"
          f"; bounded by forks: <= {decimal_up(e.forked_mass(), 9)}")
    if e.undecided:
        print(f"  not within tol: {e.undecided}")
    if args.checkpoint is not None:
        print(f"  checkpoint: {args.checkpoint} ({e.stats.get('resumed_pieces', 0)} pieces "
              f"resumed, {e.stats.get('earlier_walks', 0)} earlier walks)"
              + ("; run again to continue" if stopped else ""))
    if e.hi is None:
        print(f"  proved: E <= {decimal_up(e.bounded_hi(), 12)} + "
              f"{decimal_up(e.unbounded_mass(), 12)} * (sup of the ratio on the unbounded boxes)")
    if mc is not None:
        print(f"  Monte Carlo ({mc.samples} walks): mean {decimal_up(mc.mean, 6)}, 99.9% "
              f"interval [{decimal_down(mc.lo, 6)}, {decimal_up(mc.hi, 6)}] "
              f"{'overlaps' if mc.overlaps(e.lo, e.hi) else 'DOES NOT overlap'} the enclosure")
    print(f"  {v.claim}: {v.status.upper()} ({v.detail})")
    if args.plot is not None:
        print(f"  plot: {args.plot}")
    return code


def _digits(q: Any) -> int:
    n = 0
    q = Q(q)
    while q < 1 and n < 30:
        q *= 10
        n += 1
    return n


def write_plot(e: Any, path: str) -> None:
    """Draw the path ratio against ``eps`` for ``X = 0`` and ``X = 1`` (floats: drawing only)
    into ``path`` (``.png`` or ``.svg``, by matplotlib, written atomically)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("--plot needs matplotlib (pip install 'exactstreet[report]')",
                         field="plot") from None
    from ..expectation.boxes import curve_points
    from ..expectation.enclosures import decimal_down, decimal_up

    pts = curve_points(e)
    fig, ax = plt.subplots(figsize=(7, 4))
    for coin, colour, label in ((1, "#d62728", "X = 1 (first toward g_r)"),
                                (0, "#1f77b4", "X = 0 (first toward g_l)")):
        xs = [a for a, _ in pts[coin]]
        ys = [b for _, b in pts[coin]]
        if xs:
            ax.plot(xs, ys, ".-", ms=2, lw=1, color=colour, label=label)
    lo = float(e.lo)
    hi = float(e.hi) if e.hi is not None else None
    if hi is not None:
        ax.axhspan(lo, hi, color="#2ca02c", alpha=0.3,
                   label=f"E[ratio] in [{decimal_down(e.lo, 6)}, {decimal_up(e.hi, 6)}]")
        ax.axhline((lo + hi) / 2, color="#2ca02c", lw=0.8)
    ax.set_xlabel("eps (step factor 2^eps)")
    ax.set_ylabel("path length / shortest path")
    ax.set_xlim(0, 1)
    ax.set_title(f"{e.street.polygon.n}-gon, {e.reading} reading: ratio against eps")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fmt = Path(path).suffix.lower().lstrip(".")
    check_output_path(path, "--plot", create=True)
    if fmt == "svg":
        buf = io.StringIO()
        fig.savefig(buf, format="svg")
        plt.close(fig)
        write_atomic(path, buf.getvalue())
        return
    bbuf = io.BytesIO()
    fig.savefig(bbuf, format="png", dpi=120)
    plt.close(fig)
    write_atomic(path, bbuf.getvalue())


