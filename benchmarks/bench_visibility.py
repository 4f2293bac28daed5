#!/usr/bin/env python3
"""Time visibility from a point: the rotational sweep against the brute-force reference and,
when it builds here, CGAL's Simple_polygon_visibility_2 / Triangular_expansion_visibility_2.

Families (integer coordinates, built here, deterministic): ``star`` (queried at its kernel
centre, which sees all n vertices: output size n), ``comb`` (queried in the base: sees into
every tooth), ``zigzag`` (an x-monotone corridor, a street: output size O(1)).  For each
n = 10, 100, 1000, 10000 it prints the median time of ``visibility_polygon`` over a few runs,
the reference's time where it is tolerable (the reference is O(n^3): it is skipped once the
predicted time exceeds ``--ref-budget`` seconds), the ratio, and a least-squares exponent of
time against n.  Timings and the fit are floats: measurements, not geometry.

CGAL (optional): with ``--cgal`` the script tries ``/work/shared/peers/cgal_visibility`` (or
``$EXACTSTREET_SHARED/peers/cgal_visibility``), builds it into a temporary directory with g++
(needs Debian's ``libcgal-dev``), runs it on the same polygons and queries and prints its
per-query times and our ratio to them.  When it cannot build, it says so and goes on.

Usage: python benchmarks/bench_visibility.py [--sizes 10,100,1000,10000] [--repeat 3] [--cgal]

``--compare`` times the new path (triangular expansion over the polygon's triangulation, then
the sweep of the edges it reaches: ``docs/scale.md``) against the old one (the sweep over every
edge) per query, interleaved, with CGAL in the same run; ``--see`` times ``exactstreet see``.
"""

from __future__ import annotations

import argparse
import math
import os
import random
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the reference lives with the tests

from exactstreet.geometry import visibility as _vis  # noqa: E402
from exactstreet.geometry.kernel import Orientation, orientation  # noqa: E402
from exactstreet.geometry.polygon import Polygon  # noqa: E402
from exactstreet.geometry.visibility import visibility_polygon  # noqa: E402
from exactstreet.numbers.rational import Q  # noqa: E402
from exactstreet.streets.builders import square_star  # noqa: E402

# -- polygons ---------------------------------------------------------------------------------


def star(n: int, rng: random.Random, side: int = 10_000) -> tuple[list, tuple]:
    """n vertices in distinct directions from the origin: points of a square's perimeter
    (integers), each scaled by an integer radius factor 45..100 (the direction is kept
    exactly).  The origin sees every vertex.  Above ``8 * side`` vertices the square grows (the
    polygons of smaller sizes are unchanged)."""
    return square_star(n, rng, side), (0, 0)


def comb(n: int) -> tuple[list, tuple]:
    k = max(1, (n - 4) // 4)
    w, g, h, b = 10, 10, 200, 100
    width = k * (w + g) + g
    pts = [(0, 0), (width, 0), (width, b)]
    for i in range(k - 1, -1, -1):
        xl = g + i * (w + g)
        pts += [(xl + w, b), (xl + w, b + h), (xl, b + h), (xl, b)]
    pts.append((0, b))
    return pts, (Q(width, 3), Q(b, 2))


def zigzag(n: int) -> tuple[list, tuple]:
    m = max(1, n // 2 - 1)
    s, w = 100, 10
    centre = [(i * s, (i % 2) * s) for i in range(m + 1)]
    pts = [(x, y - w) for x, y in centre] + [(x, y + w) for x, y in reversed(centre)]
    return pts, (Q(s, 3), Q(s, 3))


def build(pts) -> Polygon:
    """Validate when the simplicity test is available and quick; the generators are simple by
    construction, so a large polygon may be built unchecked (internal constructor)."""
    try:
        return Polygon.from_points(pts)
    except ImportError:
        qs = tuple((Q(x), Q(y)) for x, y in pts)
        n = len(qs)
        reflex = tuple(orientation(qs[k - 1], qs[k], qs[(k + 1) % n]) == Orientation.CLOCKWISE
                       for k in range(n))
        return Polygon(qs, Orientation.COUNTERCLOCKWISE, reflex)


# -- timing -----------------------------------------------------------------------------------


def median_time(fn, repeat: int) -> float:
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def exponent(ns, ts) -> float:
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    den = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / den if den else 0.0


# -- CGAL -------------------------------------------------------------------------------------


def cgal_binary() -> Path | None:
    # the checkout's sibling, or (a git worktree under <root>/wt/<branch>) two levels up
    default = next((p / "shared" for p in (ROOT.parent, ROOT.parent.parent)
                    if (p / "shared" / "peers").is_dir()), ROOT.parent / "shared")
    shared = Path(os.environ.get("EXACTSTREET_SHARED", default))
    src = shared / "peers" / "cgal_visibility" / "cgal_vis.cpp"
    if not src.is_file():
        print(f"CGAL: source not found at {src}; skipping CGAL")
        return None
    if not Path("/usr/include/CGAL").is_dir():
        print("CGAL: headers missing (apt-get install -y libcgal-dev); skipping CGAL")
        return None
    cxx = shutil.which("g++")
    if cxx is None:
        print("CGAL: no g++; skipping CGAL")
        return None
    out = Path(tempfile.gettempdir()) / "exactstreet_cgal_build" / "cgal_vis"
    if out.is_file() and out.stat().st_mtime >= src.stat().st_mtime:
        return out
    out.parent.mkdir(parents=True, exist_ok=True)
    print("CGAL: compiling cgal_vis (30-60 s) ...", flush=True)
    cmd = [cxx, "-O2", "-std=c++17", "-DNDEBUG", "-DCGAL_NDEBUG", "-frounding-math", "-o",
           str(out), str(src), "-lgmp", "-lmpfr"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        print("CGAL: build failed; skipping CGAL\n" + res.stderr[-800:])
        return None
    return out


def cgal_times(binary: Path, pts, q, workdir: Path, name: str, copies: int = 1):
    """Per-query milliseconds of SPV and TEV (TEV's triangulation at attach not included);
    with ``copies`` > 1 the query is asked that many times and the harness reports the mean
    (the median over them: one sample of a sub-millisecond query on a loaded machine is mostly
    noise)."""
    poly = workdir / f"{name}.poly"
    queries = workdir / f"{name}.queries"
    poly.write_text("".join(f"{x} {y}\n" for x, y in pts))
    queries.write_text(f"{q[0]} {q[1]}\n".replace("mpq(", "").replace(")", "") * copies)
    res = subprocess.run([str(binary), str(poly), str(queries)], capture_output=True, text=True,
                         timeout=600)
    spv = [float(x) for x in re.findall(r" spv_ms=([0-9.eE+-]+)", res.stdout)]
    tev = [float(x) for x in re.findall(r" tev_ms=([0-9.eE+-]+)", res.stdout)]
    if not spv or not tev:
        return None
    return statistics.median(spv), statistics.median(tev)  # per query, median of the copies


def _rat(x) -> str:
    num, den = int(x.numerator), int(x.denominator)
    return str(num) if den == 1 else f"{num}/{den}"


# -- main -------------------------------------------------------------------------------------


def _sweep_only(P, qq):
    """Today's path: the rotational sweep over every edge (the reference of the new one)."""
    old = _vis.FAST_EXPANSION
    _vis.FAST_EXPANSION = False
    try:
        return visibility_polygon(P, qq, needles=True)
    finally:
        _vis.FAST_EXPANSION = old


def compare(args) -> int:
    """Old (full sweep) against new (expansion over the triangulation, then the sweep of the
    edges it reaches) per query on the same polygons and queries, interleaved, medians; the
    triangulation is built once per polygon and timed apart; CGAL's SPV and TEV in the same
    run.  Outputs are compared (region, windows, needles) on every timed query."""
    from exactstreet.geometry.triangulation import triangulation

    sizes = [int(s) for s in args.sizes.split(",")]
    binary = cgal_binary() if args.cgal else None
    workdir = Path(tempfile.mkdtemp(prefix="exactstreet_bench_"))
    rng = random.Random(1)
    print(f"{'family':>7} {'n':>6} {'out':>6} {'tri s':>7} {'new ms':>9} {'old ms':>9} "
          f"{'old/new':>8} {'spv ms':>8} {'tev ms':>8} {'new/spv':>8} {'new/tev':>8}")
    for fam in args.families.split(","):
        ns, tn, to = [], [], []
        for n in sizes:
            pts, q = {"star": lambda n: star(n, rng), "comb": comb, "zigzag": zigzag}[fam](n)
            P = build(pts)
            qq = (Q(q[0]), Q(q[1]))
            if args.integer_query:  # CGAL's exact constructions are far slower at p/3 points
                qq = (Q(math.floor(qq[0])), Q(math.floor(qq[1])))
            t0 = time.perf_counter()
            triangulation(P)
            t_tri = time.perf_counter() - t0
            new_t, old_t = [], []
            for _ in range(args.repeat):  # interleaved
                t0 = time.perf_counter()
                a = visibility_polygon(P, qq, needles=True)
                new_t.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                b = _sweep_only(P, qq)
                old_t.append(time.perf_counter() - t0)
                if (a.boundary, a.windows, a.needles) != (b.boundary, b.windows, b.needles):
                    print(f"MISMATCH {fam} n = {P.n}")
                    return 1
            while statistics.median(new_t) < 0.02 and len(new_t) < 40:
                # a query of a few ms: one descheduling on a loaded machine is a 10x outlier
                t0 = time.perf_counter()
                visibility_polygon(P, qq, needles=True)
                new_t.append(time.perf_counter() - t0)
            t_new, t_old = statistics.median(new_t), statistics.median(old_t)
            ns.append(P.n)
            tn.append(t_new)
            to.append(t_old)
            row = (f"{fam:>7} {P.n:>6} {len(a.boundary):>6} {t_tri:>7.2f} {t_new * 1e3:>9.2f} "
                   f"{t_old * 1e3:>9.1f} {t_old / t_new:>8.1f}")
            ct = cgal_times(binary, pts, (_rat(qq[0]), _rat(qq[1])), workdir,
                            f"{fam}_{n}", copies=args.cgal_copies) if binary else None
            if ct:
                row += (f" {ct[0]:>8.3f} {ct[1]:>8.3f} {t_new * 1e3 / ct[0]:>8.1f}"
                        f" {t_new * 1e3 / ct[1]:>8.1f}")
            print(row, flush=True)
        if len(ns) > 1:
            print(f"  {fam}: fitted exponent new {exponent(ns, tn):.2f}, old "
                  f"{exponent(ns, to):.2f} (n = {ns[0]}..{ns[-1]})")
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


def see_times(args) -> int:
    """Wall time of ``exactstreet see`` at the benchmark point (a subprocess: start-up,
    parsing, the street's checks, sensor, ground truth and region included)."""
    from exactstreet.streets.formats import dump_json

    rng = random.Random(1)
    workdir = Path(tempfile.mkdtemp(prefix="exactstreet_see_"))
    exe = shutil.which("exactstreet") or "exactstreet"
    for fam in args.families.split(","):
        for n in [int(s) for s in args.sizes.split(",")]:
            pts, q = {"star": lambda n: star(n, rng), "comb": comb, "zigzag": zigzag}[fam](n)
            path = workdir / f"{fam}_{n}.json"
            path.write_text(dump_json(pts))
            at = f"{_rat(Q(q[0]))},{_rat(Q(q[1]))}"
            ts, cpu = [], []
            for _ in range(args.repeat):
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                res = subprocess.run([exe, "see", str(path), f"--at={at}"], capture_output=True,
                                     text=True, timeout=1200)
                ts.append(time.perf_counter() - t0)
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
                if res.returncode:
                    print(f"see failed on {fam} {n}: {res.stderr.strip()[:200]}")
                    return 1
            print(f"see {fam:>7} n = {len(pts):>6}: wall {statistics.median(ts):.2f} s, cpu "
                  f"{statistics.median(cpu):.2f} s (medians of {len(ts)}; cpu = user + system "
                  "of the process, what the load does not inflate)", flush=True)
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10,100,1000,10000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--ref-budget", type=float, default=60.0,
                    help="skip the reference when its predicted time exceeds this (s)")
    ap.add_argument("--cgal", action="store_true", help="also time CGAL if it builds here")
    ap.add_argument("--families", default="star,comb,zigzag")
    ap.add_argument("--compare", action="store_true",
                    help="new (expansion) against old (full sweep) and CGAL, per query")
    ap.add_argument("--see", action="store_true", help="time `exactstreet see` at each size")
    ap.add_argument("--integer-query", action="store_true",
                    help="with --compare: query at the integer point below the family's point")
    ap.add_argument("--cgal-copies", type=int, default=20,
                    help="with --compare: ask CGAL the query this many times (median)")
    args = ap.parse_args(argv)
    if args.compare:
        return compare(args)
    if args.see:
        return see_times(args)
    sizes = [int(s) for s in args.sizes.split(",")]
    from reference.visibility_reference import critical_rays_reference

    binary = cgal_binary() if args.cgal else None
    workdir = Path(tempfile.mkdtemp(prefix="exactstreet_bench_"))
    rng = random.Random(1)
    for fam in args.families.split(","):
        print(f"\n== {fam}")
        print(f"{'n':>6} {'out':>6} {'fast ms':>10} {'ref ms':>10} {'ref/fast':>9}"
              + (f" {'cgal spv':>9} {'cgal tev':>9} {'fast/spv':>9} {'fast/tev':>9}"
                 if binary else ""))
        ns, ts = [], []
        ref_last = None
        for n in sizes:
            pts, q = {"star": lambda n: star(n, rng), "comb": comb, "zigzag": zigzag}[fam](n)
            P = build(pts)
            qq = (Q(q[0]), Q(q[1]))
            V = visibility_polygon(P, qq)
            t_fast = median_time(lambda P=P, qq=qq: visibility_polygon(P, qq, needles=True),
                                 args.repeat)
            ns.append(P.n)
            ts.append(t_fast)
            row = f"{P.n:>6} {len(V.boundary):>6} {t_fast * 1e3:>10.2f}"
            predicted = None if ref_last is None else ref_last[1] * (P.n / ref_last[0]) ** 3
            if predicted is None or predicted <= args.ref_budget:
                t0 = time.perf_counter()
                rays = critical_rays_reference(P.vertices, qq)
                t_ref = time.perf_counter() - t0
                ref_last = (P.n, t_ref)
                ok = rays == [(r.direction, r.vertices, r.before, r.after, r.exit)
                              for r in V.rays]
                row += f" {t_ref * 1e3:>10.1f} {t_ref / t_fast:>9.1f}" + ("" if ok else " MISMATCH")
            else:
                row += f" {'(skip)':>10} {'':>9}"
            if binary:
                ct = cgal_times(binary, pts, (_rat(qq[0]), _rat(qq[1])), workdir, f"{fam}_{n}")
                if ct:
                    row += (f" {ct[0]:>9.3f} {ct[1]:>9.3f} {t_fast * 1e3 / ct[0]:>9.0f}"
                            f" {t_fast * 1e3 / ct[1]:>9.0f}")
                else:
                    row += " (cgal failed)"
            print(row, flush=True)
        if len(ns) > 1:
            print(f"fitted exponent of the sweep (time ~ n^k): k = {exponent(ns, ts):.2f}")
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
