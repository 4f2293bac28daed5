"""Benchmark: time to a certified enclosure of the randomized strategy's expected ratio.

Run: ``python benchmarks/bench_expect.py [--tol 1e-6] [--examples funnel l-turn ...]
[--initial 2 3 4]``.

For each bundled example (default: all of :data:`exactstreet.streets.examples.STREETS`) the script
runs :func:`exactstreet.expectation.expected_ratio` to ``--tol`` and prints the wall time, the
enclosure, its width, the number of pieces (by kind), walks, transitions bounded by one-sided
walks (and their probability), boxes not bounded above, and the deepest funnel level.
Baseline measured in the same run: one ordinary exact walk of the
randomized strategy with a fixed ``eps`` (:func:`exactstreet.claims.walk_for`), median of 3;
the ratio ``time / walk`` says how many walks' worth the certificate costs.  ``--initial``
repeats the funnel example with initial grids of ``2^k`` boxes per coin and funnel, showing how
the piece count grows with the grid and the number of funnel levels (pieces per level are
printed).  Never a timed assertion: numbers to read.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from exactstreet.claims import WalkParams, walk_for  # noqa: E402
from exactstreet.expectation import decimal_down, decimal_up, expected_ratio  # noqa: E402
from exactstreet.streets import examples  # noqa: E402
from exactstreet.streets.formats import parse_json  # noqa: E402


def _walk_time(street) -> float:
    times = []
    for _ in range(3):
        t = time.perf_counter()
        walk_for(street, WalkParams(strategy="randomized", eps=Fraction(1, 3)))
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _run(name: str, tol: Fraction, initial: int) -> None:
    street = parse_json(examples.load(name)).street()
    base = _walk_time(street)
    t = time.perf_counter()
    e = expected_ratio(street, tol=tol, initial=initial)
    dt = time.perf_counter() - t
    kinds: dict[str, int] = {}
    levels: dict[int, int] = {}
    for p in e.pieces:
        kinds[p.kind] = kinds.get(p.kind, 0) + 1
        levels[p.box.depth] = levels.get(p.box.depth, 0) + 1
    hi = "inf" if e.hi is None else decimal_up(e.hi, 9)
    width = "-" if e.hi is None else f"{float(e.hi - e.lo):.2e}"
    print(f"{name:22s} init 2^{initial}: {dt:8.2f} s ({dt / base:8.0f} walks of {base:.3f} s)"
          f"  [{decimal_down(e.lo, 9)}, {hi}] width {width}  pieces {len(e.pieces)} {kinds}"
          f"  per level {dict(sorted(levels.items()))}  walks {e.walks}"
          f"  transitions {e.stats.get('transitions', 0)}"
          f" (one-sided mass {decimal_up(e.transition_mass(), 9)})"
          f"  unbounded mass {decimal_up(e.unbounded_mass(), 12)}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", default="1e-6")
    ap.add_argument("--examples", nargs="*", default=list(examples.STREETS))
    ap.add_argument("--initial", nargs="*", type=int, default=[3])
    args = ap.parse_args()
    tol = Fraction(args.tol)
    for name in args.examples:
        for k in args.initial:
            _run(name, tol, k)


if __name__ == "__main__":
    main()
