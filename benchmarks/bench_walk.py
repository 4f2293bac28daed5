#!/usr/bin/env python3
"""Time whole exact walks of the paper's strategy, and the shortest path (funnel algorithm
against the visibility-graph + Dijkstra reference of ``tests/test_shortest_path.py``).

Streets (deterministic builders of :mod:`exactstreet.streets.builders`): ``spiral`` (``2k + 4``
vertices; the walk turns at every corner, one gap at a time, so its stops are vertices and
stay rational), ``comb`` (``8k + 4`` vertices; notches on both walls, rational stops, many
critical lines through each corner) and ``zigzag`` (``4k + 2`` vertices; funnels at every
turn, so the stops are towers of square roots: the hard case for the exact arithmetic).  For
each size n (default 10, 100, 1000) it prints, per family, the median time of a full walk
(deterministic strategy, oracle reading) and its CPU time, the moves, the walks and moves
per second, the
share of the time spent in exact zero tests (every sign decision the first 64-bit ball did
not settle: :data:`exactstreet.numbers.algebraic.decision.DECISION_COST`), and the growth
exponent fitted (least squares on log t against log n) over the full walks so far.  With
``--baseline`` each walk is also timed with the filtered fast paths off
(``filters.FAST_PATHS = False``: the exact scans they replace), interleaved with the fast runs,
and the ratio is printed; with ``--reference`` the walk is timed with the lazy critical lines
and the rational candidate paths off (``World.LAZY_LINES``, ``World.RATIONAL_CANDIDATES``,
``nextevent.RATIONAL_SORT``: the engine before them, docs/scale.md §9), interleaved, and its
CPU time and the CPU ratio are printed.  When the predicted time of a full walk exceeds ``--budget``
seconds, only the first ``--moves`` moves are timed (printed as ``partial``, with moves per
second; the walk's outcome is then ``max-moves``).  The shortest path: the median time of
``shortest_path`` + ``shortest_path_length``, and of the reference while its predicted time (it
is O(n^3)) stays within the budget; the ratio reference / fast.  Timings are floats:
measurements, not geometry.

Usage: python benchmarks/bench_walk.py [--sizes 10,100,1000] [--repeat 3] [--budget 30]
       [--families spiral,comb,zigzag] [--baseline] [--reference] [--no-shortest]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the shortest-path reference lives with the tests

from timing import fitted_exponent  # noqa: E402  (benchmarks/timing.py; the script directory is on sys.path)

from exactstreet.geometry import filters  # noqa: E402
from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length  # noqa: E402
from exactstreet.numbers.algebraic.decision import DECISION_COST  # noqa: E402
from exactstreet.policies import FunnelStrategy  # noqa: E402
from exactstreet.robot import nextevent  # noqa: E402
from exactstreet.robot.simulate import simulate  # noqa: E402
from exactstreet.robot.world import World  # noqa: E402
from exactstreet.streets.builders import comb_street, spiral_street, zigzag_street  # noqa: E402


def _spiral(n: int):  # 2k + 4 vertices
    return spiral_street(max(1, (n - 4) // 2))


def _zigzag(n: int):  # 4k + 2 vertices
    return zigzag_street(max(1, (n - 2) // 4))


def _comb(n: int):  # 8k + 4 vertices
    return comb_street(max(1, (n - 4) // 8))


FAMILIES = {"spiral": _spiral, "comb": _comb, "zigzag": _zigzag}


def _median(f, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _walk(street, max_moves: int):
    return simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=max_moves)


def _timed_walk(street, max_moves: int, fast: bool, lazy: bool = True
                ) -> tuple[float, float, object, float]:
    """One walk: wall time, seconds in zero tests, the walk, CPU seconds of the process (on a
    shared machine the wall time is the CPU time times the load).  ``lazy=False``: the lazy
    lines and the rational candidate paths off (the reference engine)."""
    old = filters.FAST_PATHS, World.LAZY_LINES, World.RATIONAL_CANDIDATES, nextevent.RATIONAL_SORT
    filters.FAST_PATHS = fast
    World.LAZY_LINES = World.RATIONAL_CANDIDATES = nextevent.RATIONAL_SORT = lazy
    DECISION_COST.reset()
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        w = _walk(street, max_moves)
        t, c = time.perf_counter() - t0, time.process_time() - c0
    finally:
        (filters.FAST_PATHS, World.LAZY_LINES, World.RATIONAL_CANDIDATES,
         nextevent.RATIONAL_SORT) = old
    return t, DECISION_COST.seconds, w, c


def bench_walks(sizes: list[int], repeat: int, budget: float, moves: int,
                families: list[str], baseline: bool, reference: bool = False) -> None:
    print("walks (deterministic strategy, oracle reading)")
    print(f"{'family':8} {'n':>5} {'moves':>6} {'median s':>10} {'cpu s':>8} {'walks/s':>9}"
          f" {'moves/s':>9} {'zero %':>7} {'exp':>5}"
          + (f" {'base s':>9} {'ratio':>6}" if baseline else "")
          + (f" {'ref cpu':>8} {'ratio':>6}" if reference else "") + "  outcome")
    for fam in families:
        build = FAMILIES[fam]
        prev_t = None  # the full-walk time measured (or predicted) at the previous size
        prev_n = None
        undecided_at = None
        full: list[tuple[int, float]] = []
        for n in sizes:
            inst = build(n)
            if undecided_at is not None:  # a larger street of the family only gets deeper
                print(f"{fam:8} {inst.n:>5} {'-':>6} {'skipped':>10} {'-':>9} {'-':>9}  "
                      f"(the walk at n = {undecided_at} ended undecided)")
                continue
            street = inst.street()
            # predicted full-walk time: the moves grow like n for these families and a move's
            # cost at least like n (one O(n log n) reading per crossed critical line)
            predicted = None if prev_t is None else prev_t * (inst.n / prev_n) ** 2
            partial = predicted is not None and predicted > budget
            limit = moves if partial else 5000
            runs, base_runs, ref_runs = [], [], []
            for _ in range(1 if partial else repeat):  # interleaved: fast, then baseline
                runs.append(_timed_walk(street, limit, True))
                if baseline:
                    base_runs.append(_timed_walk(street, limit, False)[0])
                if reference:
                    rr = _timed_walk(street, limit, True, lazy=False)
                    assert len(rr[2].steps) == len(runs[-1][2].steps)
                    assert rr[2].outcome == runs[-1][2].outcome
                    ref_runs.append(rr[3])
            t = statistics.median(r[0] for r in runs)
            cpu = statistics.median(r[3] for r in runs)
            zero = statistics.median(r[1] / r[0] for r in runs)
            w = runs[-1][2]
            k = max(len(w.steps), 1)
            prev_t, prev_n = (predicted if partial else t), inst.n
            if not partial:
                full.append((inst.n, t))
            ex = fitted_exponent(full)
            tag = f"partial (full walk predicted {predicted:.0f} s) " if partial else ""
            wps = "-" if partial else f"{1 / t:9.3f}"
            exs = "-" if ex is None or partial else f"{ex:.2f}"
            base = ""
            if baseline:
                b = statistics.median(base_runs)
                base = f" {b:>9.3f} {b / t:>6.2f}"
            if reference:
                rc = statistics.median(ref_runs)
                base += f" {rc:>8.3f} {rc / cpu:>6.2f}"
            print(f"{fam:8} {inst.n:>5} {len(w.steps):>6} {t:>10.3f} {cpu:>8.3f} {wps:>9}"
                  f" {k / t:>9.2f}"
                  f" {100 * zero:>6.1f}% {exs:>5}{base}  {tag}{w.outcome[:60]}", flush=True)
            if w.outcome.startswith("undecided"):
                undecided_at = inst.n


def bench_shortest(sizes: list[int], repeat: int, budget: float) -> None:
    from test_shortest_path import _reference_path

    print("\nshortest path: funnel algorithm vs visibility graph + Dijkstra (reference)")
    print(f"{'family':8} {'n':>5} {'fast s':>10} {'reference s':>12} {'ratio':>8}")
    for fam, build in FAMILIES.items():
        if fam == "comb":
            continue  # the comb's shortest path is a straight run: nothing to compare
        ref_time, ref_n = None, None
        for n in sizes:
            inst = build(n)
            street = inst.street()
            P, s, t = street.polygon, street.s, street.t
            fast, path = _median(
                lambda P=P, s=s, t=t: shortest_path_length(P, shortest_path(P, s, t)), repeat)
            predicted = None if ref_time is None else ref_time * (inst.n / ref_n) ** 3
            if predicted is not None and predicted > budget:
                print(f"{fam:8} {inst.n:>5} {fast:>10.4f} {'skipped':>12} {'-':>8}  "
                      f"(reference predicted {predicted:.0f} s)")
                continue
            ref, (chain, length) = _median(lambda P=P, s=s, t=t: _reference_path(P, s, t), 1)
            assert chain == shortest_path(P, s, t) and length == path  # same answer, exactly
            ref_time, ref_n = ref, inst.n
            print(f"{fam:8} {inst.n:>5} {fast:>10.4f} {ref:>12.4f} {ref / fast:>8.1f}",
                  flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="10,100,1000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--budget", type=float, default=30.0,
                    help="seconds a single measurement may be predicted to take")
    ap.add_argument("--moves", type=int, default=10,
                    help="moves timed when a full walk is over budget")
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--baseline", action="store_true",
                    help="also time each walk with the filtered fast paths off, interleaved")
    ap.add_argument("--reference", action="store_true",
                    help="also time each walk with the lazy lines and rational candidate paths "
                         "off (CPU), interleaved")
    ap.add_argument("--no-shortest", action="store_true", help="skip the shortest-path table")
    args = ap.parse_args()
    sizes = [int(x) for x in args.sizes.split(",")]
    families = [f for f in args.families.split(",") if f]
    unknown = [f for f in families if f not in FAMILIES]
    if unknown:
        ap.error(f"unknown families {unknown}; choose from {sorted(FAMILIES)}")
    bench_walks(sizes, args.repeat, args.budget, args.moves, families, args.baseline,
                args.reference)
    if not args.no_shortest:
        bench_shortest(sizes, args.repeat, args.budget)


if __name__ == "__main__":
    main()
