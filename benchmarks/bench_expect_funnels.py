"""Benchmark: how the certified expected ratio's piece count and time grow with the number of
funnels (issue 8, item 5; docs/expect-line.md section 5).

Run: ``python benchmarks/bench_expect_funnels.py [--tol 1e-6] [--k 1 2 3] [--runs 3]
[--max-pieces 4000] [--time-limit S] [--family tower|chain] [--reference]``.

For ``k`` funnels in sequence the script runs :func:`exactstreet.expectation.expected_ratio`
to ``--tol`` ``--runs`` times and prints the median time, the pieces (by kind), the deepest
funnel level met, the enclosure, the probability evaluated (below 1 when ``--time-limit`` ran
out: the boxes left are reported unbounded), the pieces per unit of evaluated probability, and
the growth ratios of that figure and of time between successive ``k``.  The family is
``tests/line_streets.t_tower(k)`` (``k`` stacked T-junctions, each a funnel the walk meets);
``--family chain`` is ``funnel_chain(k)``, the thick zig-zag, which measuring showed meets *no*
funnel (one exact piece for every ``k``).  Baseline measured in the same run: one exact
deterministic walk (:func:`exactstreet.robot.simulate.simulate` through ``claims.walk_for``) on the
same street, median of 3, and the ratio ``time / walk``.  Numbers to read, never a timed
assertion.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from line_streets import funnel_chain, t_tower  # noqa: E402

from exactstreet.claims import WalkParams, walk_for  # noqa: E402
from exactstreet.expectation import decimal_down, decimal_up, expected_ratio  # noqa: E402


def _walk_time(street) -> float:
    times = []
    for _ in range(3):
        t = time.perf_counter()
        walk_for(street, WalkParams(strategy="deterministic"))
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", default="1e-6")
    ap.add_argument("--k", nargs="*", type=int, default=[1, 2, 3])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--max-pieces", type=int, default=4000)
    ap.add_argument("--time-limit", type=float, default=None,
                    help="seconds per run; boxes left are reported unbounded")
    ap.add_argument("--family", choices=["tower", "chain"], default="tower")
    ap.add_argument("--reference", action="store_true",
                    help="renewal=False: the old subdivision (docs/expect.md section 10)")
    ap.add_argument("--no-range-split", dest="range_split", action="store_false",
                    help="range_split=False: split at every sign the mean value form does not "
                         "show constant (the reference of docs/expect.md section 11)")
    args = ap.parse_args()
    tol = Fraction(args.tol)
    prev = None
    for k in args.k:
        street = t_tower(k) if args.family == "tower" else funnel_chain(k)
        base = _walk_time(street)
        times, cpus, e = [], [], None
        for _ in range(args.runs):
            t, c = time.perf_counter(), time.process_time()
            e = expected_ratio(street, tol=tol, max_pieces=args.max_pieces,
                               deadline_seconds=args.time_limit,
                               renewal=not args.reference, range_split=args.range_split)
            times.append(time.perf_counter() - t)
            cpus.append(time.process_time() - c)
        dt = statistics.median(times)
        kinds: dict[str, int] = {}
        for p in e.pieces:
            kinds[p.kind] = kinds.get(p.kind, 0) + 1
        hi = "inf" if e.hi is None else decimal_up(e.hi, 9)
        done = 1 - float(e.unbounded_mass())  # drawing only: a figure to read
        density = len(e.pieces) / done if done > 0 else float("inf")
        grow = "" if prev is None else (f"  growth: pieces per probability"
                                        f" x{density / prev[0]:.2f}, time x{dt / prev[1]:.2f}")
        width = "inf" if e.hi is None else f"{float(e.hi - e.lo):.3g}"
        print(f"k={k}: {dt:8.2f} s median of {args.runs} (CPU {statistics.median(cpus):.1f} s; "
              f"{dt / base:8.0f} walks of "
              f"{base:.4f} s)  pieces {len(e.pieces)} {kinds}  funnel levels {e.funnels}"
              f"  [{decimal_down(e.lo, 9)}, {hi}] width {width}  walks {e.walks}"
              f"  evaluated {done:.3f}  range-split signs {e.stats.get('range_split', 0)}"
              f" ({density:.0f} pieces per unit probability)"
              + f"  renewal: {e.stats.get('renewals', 0)} pieces, "
              f"{e.stats.get('sub_expectations', 0)} sub-expectations of "
              f"{e.stats.get('renewal_pieces', 0)} pieces, "
              f"{e.stats.get('renewal_declined', 0)} declined"
              + (f"  undecided: {e.undecided[:80]}" if e.undecided else "") + grow, flush=True)
        prev = (density, dt)


if __name__ == "__main__":
    main()
