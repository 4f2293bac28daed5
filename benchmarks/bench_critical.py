#!/usr/bin/env python3
"""Time the critical lines (inflection rays and bitangent complements) on large streets: the
ray-tree path (``critical_lines(P, tree=True)``: shots through the polygon's ray tree, memoised
per vertex and direction) against the O(n) scan path it replaces (``tree=False``), timed in the
same run, and checked line by line to be the same.

Streets: ``zigzag_street(k)`` and ``comb_street(k)`` at about 100, 300 and 1000 vertices.  The
scan path at 1000 vertices takes minutes: it is timed only up to ``--scan-max`` vertices and
predicted beyond from the fitted exponent of its measured sizes (marked ``predicted``; a low
estimate: the scan is Θ(r^2 n) while its fixed numpy overhead per shot flattens the fit at
small sizes; ``--scan-max 1000`` measures it, about 5 minutes on the zig-zag).

Prints per street: vertices, lines, median seconds of each path, the ratio, and the growth
exponent of each path fitted (least squares on logs) over the measured sizes.  Timings are
floats: measurements, not geometry.

Usage: python benchmarks/bench_critical.py [--sizes 100,300,1000] [--repeats 3]
[--scan-max 300] [--families zigzag,comb]
"""

from __future__ import annotations

import argparse
import math

from timing import median_time

from exactstreet.geometry.critical import critical_lines
from exactstreet.streets.builders import comb_street, zigzag_street

FAMILIES = {"zigzag": (zigzag_street, lambda n: (n - 2) // 4),
            "comb": (comb_street, lambda n: (n - 4) // 8)}


def exponent(ns: list[int], ts: list[float]) -> float:
    if len(ns) < 2:
        return math.nan
    xs, ys = [math.log(n) for n in ns], [math.log(t) for t in ts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return (sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True))
            / sum((x - mx) ** 2 for x in xs))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="100,300,1000")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scan-max", type=int, default=300)
    ap.add_argument("--families", default="zigzag,comb")
    a = ap.parse_args()
    for fam in a.families.split(","):
        build, k_of = FAMILIES[fam]
        rows = []
        for size in (int(s) for s in a.sizes.split(",")):
            P = build(k_of(size)).street().polygon
            reps = a.repeats if P.n <= 300 else 1
            t_tree, tree = median_time(lambda P=P: critical_lines(P, tree=True), reps)
            t_scan = None
            if P.n <= a.scan_max:
                t_scan, scan = median_time(lambda P=P: critical_lines(P, tree=False), reps)
                assert scan == tree, f"{fam} n={P.n}: the tree path differs from the scan path"
            rows.append((P.n, len(tree), t_tree, t_scan))
        meas = [(n, ts) for n, _, _, ts in rows if ts is not None]
        e_scan = exponent([n for n, _ in meas], [t for _, t in meas])
        e_tree = exponent([r[0] for r in rows], [r[2] for r in rows])
        for n, lines, tt, ts in rows:
            if ts is None and len(meas) >= 2:
                n0, t0 = meas[-1]
                ts, tag = t0 * (n / n0) ** e_scan, " (predicted)"
            else:
                tag = ""
            ratio = f"x{ts / tt:.1f}" if ts is not None else "-"
            scan = f"{ts:8.2f}{tag}" if ts is not None else "       -"
            print(f"{fam:7s} n={n:5d} lines={lines:7d} tree {tt:8.2f} s  scan {scan} s  "
                  f"{ratio}")
        print(f"{fam:7s} exponent: tree {e_tree:.2f}, scan {e_scan:.2f} (measured sizes)")


if __name__ == "__main__":
    main()
