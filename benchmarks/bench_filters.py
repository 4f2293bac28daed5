"""Benchmark: the filtered, vectorised queries of :mod:`exactstreet.geometry.filters` against their
exact references in :mod:`exactstreet.geometry.polygon`, with the baseline in the same run (STYLE.md
item 11).

Run ``python benchmarks/bench_filters.py [--quick] [--repeats R]``.  For each shape and size it
prints the median time of the fast and of the reference method (the reference only up to the
size where it is tolerable), their ratio, the filter's fallback counters, and at the end the
fitted scaling exponent of each fast method (least-squares slope of log time on log n).

Shapes (integer coordinates, so every vertex is exact):

* ``zigzag``   a corridor whose two walls zig-zag in step;
* ``comb``     a base with n/4 rectangular teeth;
* ``spiral``   a square spiral corridor: long edges, so many bounding boxes overlap (~n^2/8
  candidate pairs along either axis: the bad case of sort-and-sweep);
* ``spiral1``  the same spiral with every arm cut into unit edges (many collinear vertices);
* ``corridor`` a long straight corridor whose floor is ONE slightly slanted edge overlapping the
  bounding box of every one of the n/4 teeth that hang from the ceiling almost to the floor;
* ``star``     a random star-shaped polygon (rational points on integer directions).

Rays: the street decision's workload, the two edge extensions beyond every reflex vertex.
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import time
from functools import cmp_to_key

from exactstreet.geometry import filters, simplicity_filtered
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.simplicity import find_simplicity_violation
from exactstreet.numbers.rational import Q


def zigzag(n: int) -> list[tuple[int, int]]:
    m = max(n // 2, 2)
    low = [(2 * i, (i % 2) * 2) for i in range(m)]
    high = [(2 * i, (i % 2) * 2 + 3) for i in reversed(range(m))]
    return low + high


def comb(n: int) -> list[tuple[int, int]]:
    teeth = max((n - 2) // 4, 1)
    pts = [(0, 0), (4 * teeth, 0)]
    for i in reversed(range(teeth)):
        x = 4 * i
        pts += [(x + 3, 1), (x + 3, 10), (x + 1, 10), (x + 1, 1)]
    return pts


def corridor(n: int) -> list[tuple[int, int]]:
    """Floor: one edge from (0, 0) to (L, 2); teeth hang from y = 100 to just above it."""
    teeth = max((n - 2) // 4, 1)
    length = 4 * teeth + 4
    pts = [(0, 0), (length, 2), (length, 100)]
    for i in reversed(range(teeth)):
        x = 4 * i + 2
        # floor height at x is 2x/L < 2; the tip stops 1/L^2 above the floor line under the tooth
        tip = Q(2 * (x + 2), length) + Q(1, length * length)
        pts += [(x + 2, 100), (x + 2, tip), (x + 1, tip), (x + 1, 100)]
    pts.append((0, 100))
    return pts


def _spiral_centre(arms: int) -> list[tuple[int, int]]:
    x = y = 0
    pts = [(0, 0)]
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    for k in range(arms):
        dx, dy = dirs[k % 4]
        length = 4 * (k // 2 + 1)
        x, y = x + dx * length, y + dy * length
        pts.append((x, y))
    return pts


def _offset(centre: list[tuple[int, int]], side: int) -> list[tuple[int, int]]:
    """The polyline offset by 1 to the left (side=1) or right (side=-1): axis-parallel arms with
    right-angle turns, so the mitre point is the corner plus the sum of the two unit normals."""
    out = []
    for k, (x, y) in enumerate(centre):
        nx = ny = 0
        for a, b in ((k - 1, k), (k, k + 1)):
            if 0 <= a and b < len(centre):
                ux, uy = centre[b][0] - centre[a][0], centre[b][1] - centre[a][1]
                s = abs(ux) + abs(uy)
                nx, ny = nx - side * uy // s, ny + side * ux // s
        out.append((x + nx, y + ny))
    return out


def spiral(n: int) -> list[tuple[int, int]]:
    arms = max(n // 2 - 1, 2)
    centre = _spiral_centre(arms)
    return _offset(centre, 1) + list(reversed(_offset(centre, -1)))


def spiral1(n: int) -> list[tuple[int, int]]:
    """The square spiral with unit edges: about n vertices, most of them flat."""
    arms = 2
    while True:
        centre = _spiral_centre(arms + 1)
        walls = _offset(centre, 1) + list(reversed(_offset(centre, -1)))
        if _subdivided_size(walls) > n:
            break
        arms += 1
    return _subdivide(_offset(_spiral_centre(arms), 1)
                      + list(reversed(_offset(_spiral_centre(arms), -1))))


def _subdivided_size(pts: list[tuple[int, int]]) -> int:
    return sum(abs(pts[k][0] - pts[k - 1][0]) + abs(pts[k][1] - pts[k - 1][1])
               for k in range(len(pts)))


def _subdivide(pts: list[tuple[int, int]]) -> list[tuple[int, int]]:
    out = []
    for k in range(len(pts)):
        (x0, y0), (x1, y1) = pts[k], pts[(k + 1) % len(pts)]
        steps = abs(x1 - x0) + abs(y1 - y0)
        for s in range(steps):
            out.append((x0 + (x1 - x0) * s // steps, y0 + (y1 - y0) * s // steps))
    return out


def _angle_cmp(u, v) -> int:
    hu = 0 if (u[1] > 0 or (u[1] == 0 and u[0] > 0)) else 1
    hv = 0 if (v[1] > 0 or (v[1] == 0 and v[0] > 0)) else 1
    if hu != hv:
        return hu - hv
    c = u[0] * v[1] - u[1] * v[0]
    return -1 if c > 0 else (1 if c < 0 else 0)


def star(n: int, seed: int = 7) -> list[tuple]:
    rng = random.Random(seed)
    dirs = {(1, 0), (0, 1), (-1, 0), (0, -1)}
    while len(dirs) < n:
        a, b = rng.randint(-10**6, 10**6), rng.randint(-10**6, 10**6)
        g = math.gcd(a, b)
        if g:
            dirs.add((a // g, b // g))
    ordered = sorted(dirs, key=cmp_to_key(_angle_cmp))
    out = []
    for a, b in ordered:
        r = Q(rng.randint(10**5, 10**6), max(abs(a), abs(b)))
        out.append((a * r, b * r))
    return out


SHAPES = {"zigzag": zigzag, "comb": comb, "spiral": spiral, "spiral1": spiral1,
          "corridor": corridor, "star": star}


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _street_rays(P: Polygon):
    origins, dirs = [], []
    for k in P.reflex_vertices():
        v, a, b = P.vertices[k], P.vertices[k - 1], P.vertices[(k + 1) % P.n]
        origins += [v, v]
        dirs += [(v[0] - a[0], v[1] - a[1]), (v[0] - b[0], v[1] - b[1])]
    return origins, dirs


def _slope(points: list[tuple[int, float]]) -> float:
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    return (sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True))
            / sum((x - mx) ** 2 for x in xs))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="sizes up to 1000 only")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--shapes", default=",".join(SHAPES))
    args = ap.parse_args()
    sizes = [10, 100, 1000] if args.quick else [10, 100, 1000, 10000]
    ref_simple_max, ref_ray_max = 1000, 1000
    fits: dict[str, list[tuple[int, float]]] = {}
    print(f"{'shape':9} {'n':>6} {'query':8} {'fast s':>9} {'ref s':>9} {'ref/fast':>9}  counters")
    for name in args.shapes.split(","):
        for size in sizes:
            pts = [(Q(x), Q(y)) for x, y in SHAPES[name](size)]
            n = len(pts)
            filters.STATS.reset()
            verdict = simplicity_filtered.find_simplicity_violation_fast(pts)
            assert verdict is None, (name, n, verdict)
            counters = (f"bbox_pairs={filters.STATS.bbox_pairs} "
                        f"exact_pairs={filters.STATS.exact_pairs} "
                        f"exact_turns={filters.STATS.exact_turns}")
            fast = _median_time(
                lambda pts=pts: simplicity_filtered.find_simplicity_violation_fast(pts),
                args.repeats)
            ref = (_median_time(lambda pts=pts: find_simplicity_violation(pts), 1)
                   if n <= ref_simple_max else None)
            fits.setdefault(f"{name}/simple", []).append((n, fast))
            _row(name, n, "simple", fast, ref, counters)

            P = Polygon.from_points(pts)
            origins, dirs = _street_rays(P)
            if not origins:
                continue
            filters.ray_exits_fast(P, origins[:1], dirs[:1])  # build the float cache
            filters.STATS.reset()
            hits = filters.ray_exits_fast(P, origins, dirs)
            counters = (f"rays={filters.STATS.rays} exact_sides={filters.STATS.exact_sides} "
                        f"exact_hits={filters.STATS.exact_hits}")
            fast = _median_time(lambda P=P, o=origins, d=dirs: filters.ray_exits_fast(P, o, d),
                                args.repeats)
            ref = None
            if n <= ref_ray_max:
                t0 = time.perf_counter()
                ref_hits = [P.ray_exit(o, d) for o, d in zip(origins, dirs, strict=True)]
                ref = time.perf_counter() - t0
                assert ref_hits == hits, (name, n)
            fits.setdefault(f"{name}/rays", []).append((n, fast))
            _row(name, n, f"{len(origins)}rays", fast, ref, counters)
    print("\nfitted exponent of the fast method (log-log slope over n >= 100):")
    for key, pts_ in fits.items():
        big = [(n, t) for n, t in pts_ if n >= 100]
        if len(big) >= 2:
            print(f"  {key:18} {_slope(big):5.2f}")


def _row(name, n, query, fast, ref, counters) -> None:
    ref_s = f"{ref:9.4f}" if ref is not None else f"{'-':>9}"
    ratio = f"{ref / fast:9.1f}" if ref is not None else f"{'-':>9}"
    print(f"{name:9} {n:6d} {query:8} {fast:9.4f} {ref_s} {ratio}  {counters}", flush=True)


if __name__ == "__main__":
    main()
