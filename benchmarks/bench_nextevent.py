#!/usr/bin/env python3
"""Time whole deterministic walks with the event candidates ordered by crossing classes
(``exactstreet.robot.nextevent.group_candidates`` and ``restoring_first``) against the old pairwise
sort and pending-line scan (``nextevent.USE_REFERENCE = True``), in the same run, interleaved,
and measure the share of the walk spent in exact zero tests (issue 18 item 4: at most 10 %).

For each family (zig-zag ``4k + 2``, comb ``8k + 4``, spiral ``2k + 4`` vertices) and size it
prints the median wall time of the new and the old path, their ratio, the walk's outcome and
moves, and, from one more instrumented run of the new path, the time in sign decisions that
ended in zero (by every route but a cached one: the exact zero tests), as a share of the walk.
The old path is skipped once its predicted time (the last measured one times the growth of n
squared) exceeds ``--budget`` seconds, and always with ``--budget 0`` (the old path takes
more than 20 minutes on the zig-zag of 50 vertices).  Timings are floats: measurements, not
geometry.

Usage: python benchmarks/bench_nextevent.py [--sizes 10,18,26,34,50,98] [--families
zigzag,comb,spiral] [--repeat 3] [--budget 120] [--max-moves 400]
"""

from __future__ import annotations

import argparse
import statistics
import time

from exactstreet.numbers import algebraic
from exactstreet.numbers.algebraic import real
from exactstreet.policies import FunnelStrategy
from exactstreet.robot import nextevent
from exactstreet.robot.simulate import simulate
from exactstreet.streets.builders import comb_street, spiral_street, zigzag_street

FAMILIES = {
    "zigzag": lambda n: zigzag_street(max(1, (n - 2) // 4)),
    "comb": lambda n: comb_street(max(1, (n - 4) // 8)),
    "spiral": lambda n: spiral_street(max(1, (n - 4) // 2)),
}


def _walk(street, max_moves: int):
    return simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=max_moves)


def _timed(street, reference: bool, max_moves: int) -> tuple[float, object]:
    nextevent.USE_REFERENCE = reference
    algebraic.clear_zero_cache()  # the formal route's cache: each run pays for its own proofs
    try:
        t0 = time.perf_counter()
        w = _walk(street, max_moves)
        return time.perf_counter() - t0, w
    finally:
        nextevent.USE_REFERENCE = False


def _zero_share(street, max_moves: int) -> tuple[float, float, int]:
    """(walk time, time in sign decisions that ended in zero, their count), new path."""
    orig = real.SIGN_DECISION[0]  # the sign decision the Real core asks (numbers/algebraic)
    spent = [0.0, 0]
    depth = [0]

    def decide(x, routes=real.ROUTES):
        if depth[0]:
            return orig(x, routes)
        depth[0] += 1
        t0 = time.perf_counter()
        try:
            d = orig(x, routes)
        finally:
            depth[0] -= 1
        if d.sign == 0 and d.route != "cached":
            spent[0] += time.perf_counter() - t0
            spent[1] += 1
        return d

    real.SIGN_DECISION[0] = decide
    try:
        t, _ = _timed(street, False, max_moves)
    finally:
        real.SIGN_DECISION[0] = orig
    return t, spent[0], spent[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="10,18,26,34,50,98")
    ap.add_argument("--families", default="zigzag,comb,spiral")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--budget", type=float, default=120.0)
    ap.add_argument("--max-moves", type=int, default=400)
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    print(f"{'family':7} {'n':>5} {'moves':>5} {'new s':>8} {'old s':>8} {'old/new':>8} "
          f"{'zero s':>7} {'zero %':>6} {'zeros':>5}  outcome")
    for fam in args.families.split(","):
        prev: tuple[int, float] | None = None
        for n in sizes:
            inst = FAMILIES[fam](n)
            street = inst.street()
            predicted = None if prev is None else prev[1] * (inst.n / prev[0]) ** 2
            run_old = args.budget > 0 and (predicted is None or predicted <= args.budget)
            new_t, old_t = [], []
            w = None
            for _ in range(args.repeat):  # interleaved: the load hits both alike
                t, w = _timed(street, False, args.max_moves)
                new_t.append(t)
                if run_old:
                    t, w_old = _timed(street, True, args.max_moves)
                    old_t.append(t)
                    if len(w_old.steps) != len(w.steps) or w_old.outcome[:60] != w.outcome[:60]:
                        raise SystemExit(f"{fam} n={inst.n}: the paths walked differently")
            tz, zero, count = _zero_share(street, args.max_moves)
            new_m = statistics.median(new_t)
            old = f"{statistics.median(old_t):8.2f}" if old_t else f"{'skip':>8}"
            ratio = f"{statistics.median(old_t) / new_m:8.1f}" if old_t else f"{'-':>8}"
            print(f"{fam:7} {inst.n:>5} {len(w.steps):>5} {new_m:8.2f} {old} {ratio} "
                  f"{zero:7.2f} {100 * zero / tz:6.1f} {count:>5}  {w.outcome[:60]}",
                  flush=True)
            if old_t:
                prev = (inst.n, statistics.median(old_t))


if __name__ == "__main__":
    main()
