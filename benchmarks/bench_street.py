"""Benchmark: the street check (read + validate + decide) on generated zig-zag streets.

Run: ``python benchmarks/bench_street.py [--sizes 10 100 1000 10000] [--quick]``.

The streets are zig-zag corridors built here with integer coordinates: the lower wall runs
through ``(4k, 4 (k mod 2))``, the upper wall is the lower one shifted up by 3, so every
vertex of either wall but the ends is a tooth (reflex on one wall, convex on the other); ``s``
and ``t`` are the two left/right end corners.  Each size is timed as: parsing the exactstreet
JSON text and validating the polygon (:func:`exactstreet.formats.parse_json`), then
:func:`exactstreet.street.decide_street`.  Reported: median over repeats, the fitted
scaling exponent (least-squares slope of log time against log n, display only), and, in the
same run, the slow independent method
(:func:`exactstreet.street_reference.decide_street_by_visibility`) on the sizes where it is
tolerable, as a ratio to the fast one.  Goal: n = 10 000 in under 5 s.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from timing import median_time  # benchmarks/timing.py (the script directory is on sys.path)

from exactstreet import polygon as _polygon  # noqa: E402
from exactstreet import street as _street  # noqa: E402
from exactstreet.formats import dump_json, parse_json  # noqa: E402
from exactstreet.street import decide_street  # noqa: E402


def zigzag_street(n: int) -> tuple[list[tuple[int, int]], int, int]:
    """A zig-zag corridor with ``n`` vertices (``n`` even, at least 4) and its ``s``, ``t``."""
    m = max(2, n // 2)
    lower = [(4 * k, 4 * (k % 2)) for k in range(m)]
    upper = [(x, y + 3) for x, y in reversed(lower)]
    return lower + upper, 0, m  # s: lower-left corner, t: upper-right corner


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    ap.add_argument("--reference-sizes", type=int, nargs="+", default=[10, 20])
    ap.add_argument("--quick", action="store_true", help="one repeat per size")
    args = ap.parse_args(argv)

    try:
        import exactstreet.filters  # noqa: F401

        fast = "present"
    except ImportError:
        fast = "MISSING (exact O(n^2) paths only)"
    print(f"filters.py fast paths: {fast}; thresholds: simplicity n >= "
          f"{_polygon.FAST_SIMPLICITY_THRESHOLD}, rays n >= {_street.FAST_RAYS_THRESHOLD}")
    print(f"{'n':>6} {'repeats':>7} {'read+validate s':>16} {'decide s':>10} {'total s':>10}")
    rows = []
    fast_at: dict[int, float] = {}
    for n in args.sizes:
        verts, s, t = zigzag_street(n)
        text = dump_json(verts, s=s, t=t)
        repeats = 1 if args.quick else (20 if n <= 100 else 5 if n <= 1000 else 3)
        t_read, inp = median_time(lambda text=text: parse_json(text), repeats)
        street = inp.street()  # type: ignore[attr-defined]
        t_dec, dec = median_time(lambda street=street: decide_street(street), repeats)
        if not dec.street:  # type: ignore[attr-defined]
            print(f"generator bug: the n = {n} zig-zag is not a street: {dec.reason}")
            return 1
        total = t_read + t_dec
        rows.append((len(verts), total))
        fast_at[n] = total
        print(f"{len(verts):>6} {repeats:>7} {t_read:>16.4f} {t_dec:>10.4f} {total:>10.4f}")

    if len(rows) >= 2:
        xs = [math.log(n) for n, _ in rows]
        ys = [math.log(tt) for _, tt in rows]
        mx, my = statistics.fmean(xs), statistics.fmean(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / \
            sum((x - mx) ** 2 for x in xs)
        print(f"fitted scaling exponent (log-log slope over n = {rows[0][0]}..{rows[-1][0]}): "
              f"{slope:.2f}")
        if len(rows) >= 3:
            xs2, ys2 = xs[-2:], ys[-2:]
            print(f"  last-decade slope: {(ys2[1] - ys2[0]) / (xs2[1] - xs2[0]):.2f}")
    if 10000 in fast_at:
        verdict = "met" if fast_at[10000] < 5 else "NOT met"
        print(f"goal n = 10000 in < 5 s: {verdict} ({fast_at[10000]:.2f} s)")

    try:
        from exactstreet.street_reference import decide_street_by_visibility
    except ImportError:
        print("reference method: exactstreet.street_reference missing, no ratio")
        return 0
    print(f"{'n':>6} {'fast s':>10} {'reference s':>12} {'reference / fast':>17}")
    for n in args.reference_sizes:
        verts, s, t = zigzag_street(n)
        text = dump_json(verts, s=s, t=t)
        repeats = 1 if args.quick else 5
        inp = parse_json(text)
        street = inp.street()
        t_fast, _ = median_time(lambda text=text: decide_street(parse_json(text).street()), repeats)
        t_ref, ref = median_time(lambda street=street: decide_street_by_visibility(street), repeats)
        if not ref.street:  # type: ignore[attr-defined]
            print(f"DISAGREEMENT at n = {n}: the reference says not a street: {ref.reason}")
            return 1
        print(f"{n:>6} {t_fast:>10.4f} {t_ref:>12.4f} {t_ref / t_fast:>17.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
