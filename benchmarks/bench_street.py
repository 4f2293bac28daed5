"""Benchmark: the street check (read + validate + decide) on generated zig-zag streets.

Run: ``python benchmarks/bench_street.py [--sizes 10 100 1000 10000] [--quick]``,
or ``python benchmarks/bench_street.py --trees --sizes 100 1000 10000 100000`` for the ray
tree's two structures (the oriented boxes, the default, against the axis-box baseline of
``rayshoot.ORIENTED_TREE = False``, ``docs/scale.md`` §1b) on the same polygons, interleaved,
with medians, same-run ratios and fitted exponents (``--trees --entry``: the oriented tree with
and without its entry key, ``rayshoot.ENTRY_KEY``, §1d); or
``python benchmarks/bench_street.py --compare --sizes 100 1000 10000 [--cgal]`` for the
old path (one O(n) scan per ray and per graze, ``tests/reference/components_reference.py``)
against the new one (ray tree and shared trails, ``docs/scale.md``) on the comb, zig-zag and
star families, with ratios, fitted exponents and CGAL's ``is_simple`` in the same run.

The streets are zig-zag corridors built here with integer coordinates: the lower wall runs
through ``(4k, 4 (k mod 2))``, the upper wall is the lower one shifted up by 3, so every
vertex of either wall but the ends is a tooth (reflex on one wall, convex on the other); ``s``
and ``t`` are the two left/right end corners.  Each size is timed as: parsing the exactstreet
JSON text and validating the polygon (:func:`exactstreet.streets.formats.parse_json`), then
:func:`exactstreet.streets.street.decide_street`.  Reported: median over repeats, the fitted
scaling exponent (least-squares slope of log time against log n, display only), and, in the
same run, the slow independent method
(:func:`exactstreet.streets.street_by_visibility.decide_street_by_visibility`) on the sizes
where it is tolerable, as a ratio to the fast one.  Goal: n = 10 000 in under 5 s.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from timing import median_time  # benchmarks/timing.py (the script directory is on sys.path)

from exactstreet.geometry import polygon as _polygon  # noqa: E402
from exactstreet.streets import street as _street  # noqa: E402
from exactstreet.streets.formats import dump_json, parse_json  # noqa: E402
from exactstreet.streets.street import decide_street  # noqa: E402


def zigzag_street(n: int) -> tuple[list[tuple[int, int]], int, int]:
    """A zig-zag corridor with ``n`` vertices (``n`` even, at least 4) and its ``s``, ``t``."""
    m = max(2, n // 2)
    lower = [(4 * k, 4 * (k % 2)) for k in range(m)]
    upper = [(x, y + 3) for x, y in reversed(lower)]
    return lower + upper, 0, m  # s: lower-left corner, t: upper-right corner


# -- the ray tree and shared trails against today's method, and CGAL's is_simple -------------


def comb_street(n: int) -> tuple[list[tuple[int, int]], int, int]:
    """The comb of ``bench_visibility.py`` (teeth rising from the line y = 100, the base one
    long edge): every tooth corner's forward ray runs along y = 100 through every later corner
    (the grazing case of issue 18).  ``s``, ``t``: the two base corners."""
    from bench_visibility import comb

    pts, _ = comb(n)
    return pts, 0, 1


def star_street(n: int) -> tuple[list[tuple[int, int]], int, int]:
    import random

    from bench_visibility import star

    pts, _ = star(n, random.Random(1))
    return pts, 0, n // 2


FAMILIES = {"zigzag": zigzag_street, "comb": comb_street, "star": star_street}


def _fit(rows: list[tuple[int, float]]) -> float:
    xs = [math.log(n) for n, _ in rows]
    ys = [math.log(t) for _, t in rows]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    den = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / den if den else 0.0


def _cgal_is_simple_ms(pts) -> float | None:
    """CGAL's ``Polygon_2::is_simple`` time on the same polygon (the peer harness of
    ``bench_visibility.py``, built outside the repository), or ``None``."""
    import re
    import subprocess
    import tempfile

    from bench_visibility import cgal_binary

    binary = cgal_binary()
    if binary is None:
        return None
    with tempfile.NamedTemporaryFile("w", suffix=".poly", delete=False) as fh:
        fh.write("".join(f"{x} {y}\n" for x, y in pts))
    res = subprocess.run([str(binary), fh.name], capture_output=True, text=True, timeout=600)
    Path(fh.name).unlink()
    m = re.search(r"is_simple_ms=([0-9.eE+-]+)", res.stdout)
    return float(m.group(1)) if m else None


def compare(args: argparse.Namespace) -> int:
    """Old path (tests/reference/components_reference.py: O(n) scan per ray and per graze)
    against the new one (ray tree + shared trails), same polygons, interleaved repeats, medians."""
    import time

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from reference.components_reference import components_reference

    from exactstreet.geometry.polygon import Polygon
    from exactstreet.streets.street import Street
    from exactstreet.streets.street import components as components_new

    print("decide = components + refutation tests; each run on a freshly built Polygon (so the "
          "new path pays for building its tree); old = tests/reference/components_reference.py")
    print(f"{'family':>7} {'n':>6} {'new s':>9} {'old s':>9} {'old/new':>8} {'cgal ms':>8} "
          f"{'new/cgal':>9}")
    for fam in args.families.split(","):
        rows_new: list[tuple[int, float]] = []
        rows_old: list[tuple[int, float]] = []
        old_last: tuple[int, float] | None = None
        for n in args.sizes:
            pts, s, t = FAMILIES[fam](n)
            polys = [Polygon.from_points(pts) for _ in range(args.repeat)]
            predicted = None if old_last is None else old_last[1] * (len(pts) / old_last[0]) ** 2
            run_old = predicted is None or predicted <= args.old_budget
            tn, to = [], []
            verdicts = set()
            for P in polys:  # interleaved: new then old on the same polygon
                t0 = time.perf_counter()
                a = decide_street(Street(P, s, t))
                tn.append(time.perf_counter() - t0)
                verdicts.add(a.street)
                if run_old:
                    t0 = time.perf_counter()
                    b = decide_street(Street(P, s, t), comps=components_reference(P))
                    to.append(time.perf_counter() - t0)
                    verdicts.add(b.street)
            if len(verdicts) != 1:
                print(f"DISAGREEMENT: {fam} n = {len(pts)}")
                return 1
            if args.check_components and run_old:
                P = polys[0]
                if components_new(P) != components_reference(P):
                    print(f"DISAGREEMENT in the components: {fam} n = {len(pts)}")
                    return 1
            t_new = statistics.median(tn)
            rows_new.append((len(pts), t_new))
            row = f"{fam:>7} {len(pts):>6} {t_new:>9.3f}"
            if run_old:
                t_old = statistics.median(to)
                rows_old.append((len(pts), t_old))
                old_last = (len(pts), t_old)
                row += f" {t_old:>9.3f} {t_old / t_new:>8.1f}"
            else:
                row += f" {'(skip)':>9} {'':>8}"
            c = _cgal_is_simple_ms(pts) if args.cgal else None
            row += f" {c:>8.3f} {t_new * 1e3 / c:>9.0f}" if c else f" {'-':>8} {'':>9}"
            print(row, flush=True)
        if len(rows_new) > 1:
            line = f"  {fam}: fitted exponent new {_fit(rows_new):.2f}"
            if len(rows_old) > 1:
                line += f", old {_fit(rows_old):.2f} (over n = {rows_old[0][0]}..{rows_old[-1][0]})"
            print(line)
    return 0


def trees(args: argparse.Namespace) -> int:
    """The street decision through the oriented-box tree against the axis-box baseline
    (``rayshoot.ORIENTED_TREE``), same polygons, each run on a freshly built Polygon (the tree
    is built inside the timing), interleaved, medians; wall and CPU time; the verdicts must
    agree.  Also: the shots the tree answered and those it handed to the O(n) scan."""
    import os
    import time

    from exactstreet.geometry import rayshoot
    from exactstreet.geometry.polygon import Polygon
    from exactstreet.streets.street import Street

    # (rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY) of the new and the old path
    modes = {True: (True, True), False: (True, False) if args.entry else (False, False)}
    print(f"load average at start: {os.getloadavg()}")
    old_name = ("oriented boxes with the corner key (ENTRY_KEY = False)" if args.entry
                else "axis boxes")
    print("decide_street on a fresh Polygon per run; new = oriented boxes with the entry key, "
          f"old = {old_name}; shots: answered by the tree / handed to the scan")
    print(f"{'family':>7} {'n':>7} {'rep':>3} {'new s':>8} {'old s':>8} {'old/new':>7} "
          f"{'new cpu':>8} {'old cpu':>8} {'cpu o/n':>7}  {'new shots':>13} {'old shots':>13}")
    for fam in args.families.split(","):
        rows: dict[bool, list[tuple[int, float]]] = {True: [], False: []}
        for n in args.sizes:
            pts, s, t = FAMILIES[fam](n)
            rep = args.repeat if n <= args.repeat_up_to else 1
            wall: dict[bool, list[float]] = {True: [], False: []}
            cpu: dict[bool, list[float]] = {True: [], False: []}
            shots: dict[bool, tuple[int, int]] = {}
            verdicts = set()
            for _ in range(rep):
                for flag in (True, False):  # interleaved: new then old
                    rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY = modes[flag]
                    P = Polygon.from_points(pts)
                    rayshoot.TREE_STATS.reset()
                    c0, w0 = time.process_time(), time.perf_counter()
                    d = decide_street(Street(P, s, t))
                    wall[flag].append(time.perf_counter() - w0)
                    cpu[flag].append(time.process_time() - c0)
                    verdicts.add((d.street, d.reason))
                    shots[flag] = (rayshoot.TREE_STATS.answered, rayshoot.TREE_STATS.gave_up)
            rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY = True, True
            if len(verdicts) != 1:
                print(f"DISAGREEMENT: {fam} n = {len(pts)}: {verdicts}")
                return 1
            mw = {f: statistics.median(wall[f]) for f in wall}
            mc = {f: statistics.median(cpu[f]) for f in cpu}
            for f in rows:
                rows[f].append((len(pts), mc[f]))
            sh = {f: f"{shots[f][0]}/{shots[f][1]}" for f in shots}
            print(f"{fam:>7} {len(pts):>7} {rep:>3} {mw[True]:>8.3f} {mw[False]:>8.3f} "
                  f"{mw[False] / mw[True]:>7.2f} {mc[True]:>8.3f} {mc[False]:>8.3f} "
                  f"{mc[False] / mc[True]:>7.2f}  {sh[True]:>13} {sh[False]:>13}", flush=True)
        if len(rows[True]) > 1:
            line = (f"  {fam}: fitted exponent (CPU) new {_fit(rows[True]):.2f}, "
                    f"old {_fit(rows[False]):.2f}")
            if len(rows[True]) > 2:
                line += (f"; last step new {_fit(rows[True][-2:]):.2f}, "
                         f"old {_fit(rows[False][-2:]):.2f}")
            print(line, flush=True)
    print(f"load average at end: {os.getloadavg()}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    ap.add_argument("--reference-sizes", type=int, nargs="+", default=[10, 20])
    ap.add_argument("--quick", action="store_true", help="one repeat per size")
    ap.add_argument("--compare", action="store_true",
                    help="old path against new on --families (see compare())")
    ap.add_argument("--trees", action="store_true",
                    help="oriented-box ray tree against the axis-box baseline (see trees())")
    ap.add_argument("--entry", action="store_true",
                    help="with --trees: the old path is the oriented tree without the entry key "
                         "(rayshoot.ENTRY_KEY = False, docs/scale.md §1d), not the axis boxes")
    ap.add_argument("--repeat-up-to", type=int, default=10**9,
                    help="with --trees: sizes above this run once")
    ap.add_argument("--families", default="comb,zigzag,star")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--old-budget", type=float, default=120.0,
                    help="skip the old path when its predicted time (n^2) exceeds this (s)")
    ap.add_argument("--cgal", action="store_true", help="also time CGAL's is_simple")
    ap.add_argument("--check-components", action="store_true",
                    help="also compare the components field by field")
    args = ap.parse_args(argv)
    if args.compare:
        return compare(args)
    if args.trees:
        return trees(args)

    try:
        import exactstreet.geometry.filters  # noqa: F401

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
        from exactstreet.streets.street_by_visibility import decide_street_by_visibility
    except ImportError:
        print("reference method: exactstreet.streets.street_by_visibility missing, no ratio")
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
