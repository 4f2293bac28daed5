"""``exactstreet search --claim ID``: search for counterexamples to a claim of
``docs/claims.md``, writing each one at once as an instance and a certificate.

Based on: :mod:`exactstreet.search` (candidate stream, guided search, minimiser, checkpoint,
executors).  Output and exit codes are listed in ``docs/search.md`` (the table of
``docs/cli.md``, the first that applies):

* 2 — bad input or usage: an unknown claim id, a bad option, an ``--out`` whose parent
  directory is missing, an unreadable checkpoint (nothing searched);
* 130 / 143 — interrupted by SIGINT / SIGTERM; resume with ``--resume``;
* 4 — the run did not complete: a batch failed (a worker died twice) or a write failed (a full
  disk); everything written is kept and ``--resume`` continues;
* 1 — the run completed and counterexamples were written (the claim is refuted on them);
* 3 — the run completed, no counterexample, and some candidates were undecided: one line
  ``exactstreet: undecided: ...`` per reason on standard error;
* 0 — the run completed (budget, or time limit), no counterexample, every candidate decided.
"""

from __future__ import annotations

import argparse
import re
import sys
from typing import Any

from ..files import check_output_dir
from ..search import (
    DEFAULT_CANDIDATE_BUDGET,
    EXECUTORS,
    SearchConfig,
    SearchSummary,
    make_executor,
    run_search,
)
from ..search.objectives import SEARCH_CLAIMS, check_search_claim
from .common import EXIT_NOT_STREET, EXIT_OK, EXIT_UNDECIDED, emit_json, integer, report_undecided

__all__ = ["EXIT_INCOMPLETE", "candidate_budget", "format_summary", "register", "run", "seconds",
           "undecided_lines"]

#: The run did not complete (failed batches, a write error); results so far are kept.
EXIT_INCOMPLETE = 4

#: a decimal number in ASCII digits (``float`` alone also reads ``"\u0662"`` as 2, "inf", "nan")
_DECIMAL = re.compile(r"\+?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?")


def seconds(text: str) -> float:
    """An ``argparse`` type for ``--time``: a positive finite number of seconds, in ASCII digits.

    A wall-clock limit, the one float option: it decides when to stop submitting, never a
    verdict."""
    t = text.strip()
    value = float(t) if t.isascii() and _DECIMAL.fullmatch(t) else 0.0
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(
            f"expected a positive finite number of seconds in digits 0-9, got {text!r}")
    return value


def candidate_budget(text: str) -> float | None:
    """An ``argparse`` type for ``--candidate-budget``: seconds as for ``--time``, or ``none``
    (no per-candidate limit: every result is then a function of the seed alone)."""
    if text.strip().lower() == "none":
        return None
    return seconds(text)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "search", help="search for counterexamples to a claim",
        description="Search for streets that refute a claim (random generation, plus guided "
                    "search for det-ratio-9 and its corrected forms), minimise and de-duplicate "
                    "each counterexample and write it at once to OUT/counterexamples/ as an "
                    "instance and a certificate. Ctrl-C or kill loses nothing already found; "
                    f"--resume continues. Claims: {', '.join(SEARCH_CLAIMS)}.")
    p.add_argument("--claim", required=True, metavar="ID", help="claim id (docs/claims.md)")
    p.add_argument("--budget", type=integer, default=None, metavar="N",
                   help="evaluate candidates 0..N-1 (same results for any executor)")
    p.add_argument("--time", type=seconds, default=None, metavar="S",
                   help="stop submitting after S seconds (default 60 when no --budget)")
    p.add_argument("--seed", type=integer, default=0, metavar="S", help="candidate stream seed")
    p.add_argument("--workers", type=integer, default=1, metavar="K", help="parallel workers")
    p.add_argument("--executor", choices=EXECUTORS, default="local",
                   help="local process pool (default), dask.distributed or ray")
    p.add_argument("--scheduler", default=None, metavar="ADDR",
                   help="dask scheduler or ray cluster address (default: start a local one)")
    p.add_argument("--out", default="search-out", metavar="DIR",
                   help="checkpoint and counterexample directory (default: search-out)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out")
    p.add_argument("--batch", type=integer, default=1, metavar="B", help="candidates per task")
    p.add_argument("--climb", type=integer, default=24, metavar="N",
                   help="guided search: up to N hill-climbing moves from each drawn candidate "
                        "on the claim's margin (claims with one; 0: random draws only)")
    p.add_argument("--candidate-budget", type=candidate_budget,
                   default=DEFAULT_CANDIDATE_BUDGET, metavar="S",
                   help="CPU seconds one candidate may take; past it the candidate is "
                        "abandoned and recorded 'undecided: budget' (default "
                        f"{DEFAULT_CANDIDATE_BUDGET:g}; 'none': no limit)")
    p.add_argument("--retry-budgeted", action="store_true",
                   help="with --resume: evaluate again the candidates recorded 'undecided: "
                        "budget' under a smaller budget than this run's --candidate-budget")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


class _Progress:
    """A one-line progress bar on standard error, drawn only when it is a terminal."""

    def __init__(self, budget: int | None, time_limit: float | None) -> None:
        self.budget, self.time_limit = budget, time_limit
        self.on = sys.stderr.isatty()

    def __call__(self, s: SearchSummary, in_flight: int, elapsed: float) -> None:
        if not self.on:
            return
        if self.budget:
            frac = min(1.0, s.evaluated / self.budget)
        elif self.time_limit:
            frac = min(1.0, elapsed / self.time_limit)
        else:
            frac = 0.0
        width = 24
        bar = "#" * int(frac * width) + "." * (width - int(frac * width))
        total = f"/{self.budget}" if self.budget else ""
        print(f"\r[{bar}] {s.evaluated}{total} candidates, {s.refuted} refuted, "
              f"{s.written} written, {in_flight} running, {elapsed:.0f}s ",
              end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.on:
            print(file=sys.stderr)


def format_summary(s: SearchSummary, out: str) -> list[str]:
    """The closing table (one row: the claim searched)."""
    head = ("claim", "candidates", "holds", "refuted", "undecided", "failed", "written", "time")
    row = (s.claim, str(s.evaluated), str(s.holds), str(s.refuted), str(s.undecided),
           str(s.failed), str(s.written), f"{s.seconds:.1f}s")
    widths = [max(len(a), len(b)) for a, b in zip(head, row, strict=True)]
    lines = ["  ".join(a.ljust(w) for a, w in zip(head, widths, strict=True)),
             "  ".join(b.ljust(w) for b, w in zip(row, widths, strict=True))]
    searched = ", ".join(f"{k} {v}" for k, v in sorted(s.origins.items()))
    if s.evaluated:
        lines.append(f"searched candidates {s.span} ({searched})")
    if s.written:
        lines.append(f"{s.written} distinct counterexample{'s' * (s.written != 1)} in "
                     f"{out}/counterexamples/ (instance .json + certificate .cert.json)")
    elif s.ending in ("complete", "time"):
        lines.append(f"no counterexample found to {s.claim}")
    if s.best_margin is not None:
        tier, text, index = s.best_margin
        what = "" if tier == 1 else " (the claim's condition not met yet: funnel depth / u - 1)"
        lines.append(f"largest margin {text}{what} at candidate {index} (refuted above 0; "
                     f"docs/search.md, Objectives)")
    if s.budgeted:
        lines.append(f"{s.budgeted} candidate{'s' * (s.budgeted != 1)} undecided: budget "
                     f"(abandoned past --candidate-budget; --resume --retry-budgeted with a "
                     f"larger --candidate-budget evaluates them again)")
    lines.extend(s.notes)
    return lines


def undecided_lines(s: SearchSummary, *, shown: int = 5) -> list[str]:
    """One reason per kind of undecided candidate, in full, with the candidates it concerns
    (the first ``shown`` of them): what goes after ``exactstreet: undecided:``."""
    out = []
    for why, indices in sorted(s.undecided_reasons.items(), key=lambda kv: kv[1][0]):
        first = ", ".join(map(str, indices[:shown]))
        more = f" and {len(indices) - shown} more" if len(indices) > shown else ""
        out.append(f"candidate{'s' * (len(indices) != 1)} {first}{more}: {why}")
    return out


def run(args: argparse.Namespace) -> int:
    check_search_claim(args.claim)
    if args.workers < 1:
        from ..errors import InputError

        raise InputError(f"--workers must be at least 1, got {args.workers}", field="--workers")
    time_limit = args.time
    if args.budget is None and time_limit is None:
        time_limit = 60.0
    if args.climb < 0:
        from ..errors import InputError

        raise InputError(f"--climb must be at least 0, got {args.climb}", field="--climb")
    if args.retry_budgeted and not args.resume:
        from ..errors import InputError

        raise InputError("--retry-budgeted goes with --resume (it evaluates again the "
                         "candidates a run recorded 'undecided: budget')",
                         field="--retry-budgeted")
    # before any work (an executor may start a cluster): the run directory's parent must exist
    check_output_dir(args.out, "--out")
    cfg = SearchConfig(args.claim, seed=args.seed, budget=args.budget, time_limit=time_limit,
                       batch=args.batch, climb_steps=args.climb,
                       candidate_budget=args.candidate_budget)
    executor = make_executor(args.executor, args.workers, args.scheduler)
    bar = _Progress(args.budget, time_limit)
    try:
        s = run_search(cfg, executor, args.out, resume=args.resume,
                       retry_budgeted=args.retry_budgeted, progress=bar)
    finally:
        bar.close()
    if args.json:
        emit_json({"claim": s.claim, "evaluated": s.evaluated, "holds": s.holds,
                   "refuted": s.refuted, "undecided": s.undecided, "budgeted": s.budgeted,
                   "failed": s.failed,
                   "written": s.written, "seconds": f"{s.seconds:.3f}", "ending": s.ending,
                   "files": s.files, "notes": s.notes, "error": s.error, "out": args.out,
                   "undecided_reasons": s.undecided_reasons,
                   "best_margin": None if s.best_margin is None else
                   {"tier": s.best_margin[0], "margin": s.best_margin[1],
                    "candidate": s.best_margin[2]}})
    else:
        for line in format_summary(s, args.out):
            print(line)
    if s.ending == "interrupted":
        name = "SIGTERM" if s.signal == 15 else "SIGINT"
        print(f"exactstreet: {name}: interrupted; resume with --resume --out {args.out}",
              file=sys.stderr)
        return 143 if s.signal == 15 else 130
    if s.error is not None:
        print(f"exactstreet: error: {s.error}; results already written are kept in "
              f"{args.out}; free space and continue with --resume", file=sys.stderr)
        return EXIT_INCOMPLETE
    if s.ending == "incomplete":
        print(f"exactstreet: error: {s.failed} candidates failed (a worker died twice); the "
              f"run is incomplete; --resume --out {args.out} tries them again", file=sys.stderr)
        return EXIT_INCOMPLETE
    if s.written:
        # a counterexample stands whatever the undecided rest does (docs/cli.md: 1 before 3)
        return EXIT_NOT_STREET
    if s.undecided:
        for line in undecided_lines(s):
            report_undecided(line)
        return EXIT_UNDECIDED
    return EXIT_OK



