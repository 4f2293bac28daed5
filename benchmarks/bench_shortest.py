"""Benchmark: the exact shortest path s -> t against extremitypathfinder (floats), same run.

Run: ``python benchmarks/bench_shortest.py [--sizes 10,100,1000] [--repeat 3]``.  The peer is
optional (``pip install extremitypathfinder``; not a dependency of exactstreet): without it the
exact times alone are printed.

exactstreet: :func:`exactstreet.geometry.shortest_path.shortest_path` (the funnel algorithm
over the triangulation) and its exact length (a sum of square roots).  The peer:
extremitypathfinder's ``PolygonEnvironment`` (``prepare``: its visibility graph of the extremal
vertices, then ``find_shortest_path``, A* in floats), on the same polygon in floats, with ``s``
and ``t`` nudged 1e-9 of the polygon's size toward the polygon's inside along the angle
bisector (the peer does not accept boundary points).  Printed per family and size: the
medians of both (the peer's prepare and query together, as a one-off query costs), their
ratio (peer / exact; above 1, exactstreet is faster), the relative difference of the lengths
(display only: the exact length is the answer) and the fitted growth exponents.  Families:
spiral, zig-zag, comb of ``exactstreet.streets.builders`` (those of ``bench_walk.py``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from timing import (  # benchmarks/timing.py (the script directory is on sys.path)
    fitted_exponent,
    median_time,
)

from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length  # noqa: E402
from exactstreet.numbers.algebraic import to_decimal  # noqa: E402
from exactstreet.streets.builders import comb_street, spiral_street, zigzag_street  # noqa: E402

FAMILIES = {
    "spiral": lambda n: spiral_street(max(1, (n - 4) // 2)),
    "zigzag": lambda n: zigzag_street(max(1, (n - 2) // 4)),
    "comb": lambda n: comb_street(max(1, (n - 4) // 8)),
}


def _inside(pts: list[tuple[float, float]], k: int, eps: float) -> tuple[float, float]:
    """Vertex ``k`` moved ``eps`` into the (counter-clockwise) polygon along its bisector."""
    n = len(pts)
    (ax, ay), (bx, by), (cx, cy) = pts[k - 1], pts[k], pts[(k + 1) % n]
    u = (ax - bx, ay - by)
    v = (cx - bx, cy - by)
    lu, lv = math.hypot(*u), math.hypot(*v)
    dx, dy = u[0] / lu + v[0] / lv, u[1] / lu + v[1] / lv
    if math.hypot(dx, dy) < 1e-12:  # a straight vertex: the inward normal
        dx, dy = -(v[1] / lv), v[0] / lv
    cross = u[0] * v[1] - u[1] * v[0]
    if cross > 0:  # reflex (the interior angle is above pi): the bisector points outside
        dx, dy = -dx, -dy
    d = math.hypot(dx, dy)
    return bx + eps * dx / d, by + eps * dy / d


def _peer(pts, s, t):
    from extremitypathfinder import PolygonEnvironment

    env = PolygonEnvironment()
    env.store(pts, [], validate=False)
    env.prepare()
    return env.find_shortest_path(s, t)[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="10,100,1000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--families", default=",".join(FAMILIES))
    args = ap.parse_args()
    try:
        import extremitypathfinder  # noqa: F401

        have_peer = True
    except ImportError:
        have_peer = False
        print("extremitypathfinder is not installed: exact times only")
    print(f"{'family':8} {'n':>6} {'exact s':>10} {'peer s':>10} {'peer/exact':>11} "
          f"{'rel. diff':>10}")
    for fam in args.families.split(","):
        ours: list[tuple[int, float]] = []
        theirs: list[tuple[int, float]] = []
        for n in (int(x) for x in args.sizes.split(",")):
            street = FAMILIES[fam](n).street()
            P, s, t = street.polygon, street.s, street.t
            te, length = median_time(
                lambda P=P, s=s, t=t: shortest_path_length(P, shortest_path(P, s, t)),
                args.repeat)
            ours.append((P.n, te))
            exact = float(to_decimal(length, 20))
            row = f"{fam:8} {P.n:>6} {te:>10.4f}"
            if have_peer:
                fl = [(float(x), float(y)) for x, y in P.vertices]
                size = max(max(abs(x), abs(y)) for x, y in fl)
                ps, pt = _inside(fl, s, 1e-9 * size), _inside(fl, t, 1e-9 * size)
                tp, got = median_time(lambda fl=fl, ps=ps, pt=pt: _peer(fl, ps, pt), args.repeat)
                theirs.append((P.n, tp))
                diff = abs(got - exact) / exact if got is not None else float("nan")
                row += f" {tp:>10.4f} {tp / te:>11.2f} {diff:>10.1e}"
            print(row, flush=True)
        eo, ep = fitted_exponent(ours), fitted_exponent(theirs)
        print(f"{fam:8} growth exponent: exact {eo if eo is None else round(eo, 2)}"
              + (f", peer {round(ep, 2) if ep is not None else None}" if have_peer else ""))


if __name__ == "__main__":
    main()
