#!/usr/bin/env python3
"""Time the formal route's zero test of deep towers three ways on the same inputs in one run,
interleaved: the quotient of polynomials in the radicals (``routes._formal_fraction``) with
the pure-Python dict ring it had (``tests/reference/formal_ring_reference.py``) and with
python-flint's ``fmpz_mpoly`` ring that replaced it (the same polynomials), and the tower
(``tower.tower_zero``: values reduced in the ring of the radicals with rational coefficients,
the formal route's first step; timed per expansion from an empty tower, and shared by all of
them in the draw's order, as a walk uses it); with ``--draw``, the whole randomized draw those
inputs come from, with each, and the share of the draw spent in exact zero tests.

Inputs: (1) constructed zeros: the orientation of a point built on the line ``p -> v`` from a
position after 1-4 metric steps, and a crossing parameter built from two pairs of one line's
points (``tests/test_algebraic.py``); (2) every distinct expansion the slowest draw of
``tests/claims/test_rand_ratio.py::test_single_draws`` asks for
(``tests/data/regressions/randomized-draw-formal-zeros.json``, eps = 0, first = left),
collected by one walk first.  For each input the three run ``--repeat`` times, in turn;
the medians, the ratios to the dict ring, whether the two rings' results are equal (the same
polynomials, or both over the budget) and whether the tower proves what the ring proves are
printed, and for the walk's inputs the sums of the medians and the median, smallest and
largest ratio.  ``--draw`` walks the draw ``--draw-repeat`` times each way (interleaved: the
dict ring alone, the flint ring alone, i.e. ``routes.FORMAL_TOWER = False``, and the default,
tower first) and prints the median wall and CPU time, their ratios, and the time of the sign
decisions the first 64-bit ball did not settle (``decision.DECISION_COST``: the exact zero
tests), by wall clock and by CPU clock, as a share of the walk.  Timings are floats:
measurements, not geometry.

Usage: python benchmarks/bench_formal.py [--repeat 3] [--walk-inputs 70] [--draw]
[--draw-repeat 1]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from reference.formal_ring_reference import formal_fraction_reference  # noqa: E402

from exactstreet.claims import WalkParams, walk_for  # noqa: E402
from exactstreet.numbers import algebraic  # noqa: E402
from exactstreet.numbers.algebraic import (  # noqa: E402
    crossing_parameter,
    decision,
    point_toward,
    routes,
)
from exactstreet.numbers.algebraic.decision import DECISION_COST  # noqa: E402
from exactstreet.numbers.algebraic.real import Real, postorder  # noqa: E402
from exactstreet.numbers.algebraic.tower import clear_tower, tower_zero  # noqa: E402
from exactstreet.numbers.rational import Q  # noqa: E402
from exactstreet.testing import instance_from_json  # noqa: E402

DRAW = ROOT / "tests" / "data" / "regressions" / "randomized-draw-formal-zeros.json"
FLINT = routes._formal_fraction


def _chained(steps):
    p = (Q(0), Q(0))
    for i, v in enumerate([(7, 3), (1, 9), (-4, 5), (11, 2)][:steps]):
        p = point_toward(p, v, Q(2 + i, 1 + i % 2))
    return p


def constructed():
    v = (Q(11), Q(-2))
    out = []
    for steps in (1, 2, 3, 4):
        p = _chained(steps)
        c = point_toward(p, v, Q(7, 3))
        det = (v[0] - p[0]) * (c[1] - p[1]) - (v[1] - p[1]) * (c[0] - p[0])
        out.append((f"orientation, {steps} steps", det))
    for steps in (3, 4):
        p = _chained(steps)
        a, b = (Q(5), Q(-1)), (Q(-2), Q(8))
        b2 = (2 * b[0] - a[0], 2 * b[1] - a[1])
        out.append((f"crossing two ways, {steps} steps",
                    crossing_parameter(p, v, a, b) - crossing_parameter(p, v, b2, a)))
    return out


def _street():
    return instance_from_json(json.loads(DRAW.read_text())).street()


def _draw():
    return walk_for(_street(), WalkParams(strategy="randomized", eps=Q(0), first="left"))


def _clone(x):
    """A copy of ``x``'s DAG as it is now (the decision collapses a zero in place)."""
    new = {}
    for n in postorder(x):
        c = object.__new__(Real)
        c._op, c._k, c._q, c._args = n._op, n._k, n._q, tuple(new[id(a)] for a in n._args)
        c._sign, c._ball, c._prec, c._bits, c._dep = n._sign, n._ball, n._prec, None, n._dep
        c._sgen = -1  # no structure key kept (docs/scale.md section 10)
        new[id(n)] = c
    return new[id(x)]


def walk_inputs(limit):
    """The distinct expansions the draw asks for, in order (the first ``limit``), copied."""
    got = []

    def record(x, params=False, stats=None):
        if len(got) < limit:
            got.append(_clone(x))
        return FLINT(x, params, stats)

    algebraic.clear_zero_cache()
    routes._formal_fraction = record
    routes.FORMAL_TOWER = False  # the ring sees every expansion the formal route asks for
    try:
        _draw()
    finally:
        routes._formal_fraction = FLINT
        routes.FORMAL_TOWER = True
        algebraic.clear_zero_cache()
    return got


def _as_dict(p):
    return {tuple(t for t, e in enumerate(exps) for _ in range(e)): int(c)
            for exps, c in p.to_dict().items()}


def _equal(ref, new):
    if ref is None or new is None:
        return ref is None and new is None
    return _as_dict(new[0]) == ref[0] and _as_dict(new[1]) == ref[1]


def time_all(x, repeat):
    tr, tn, tt = [], [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        ref = formal_fraction_reference(x)
        t1 = time.perf_counter()
        new = FLINT(x)
        t2 = time.perf_counter()
        clear_tower()  # a cold tower: the expansion alone, as the rings do it
        t2 = time.perf_counter()
        tow = tower_zero(x)
        t3 = time.perf_counter()
        tr.append(t1 - t0)
        tn.append(t2 - t1)
        tt.append(t3 - t2)
    ring_zero = ref is not None and not ref[0]
    return (statistics.median(tr), statistics.median(tn), statistics.median(tt),
            _equal(ref, new), tow == ring_zero or tow)


def draw_once(way):
    routes.FORMAL_TOWER = way == "tower"
    routes._formal_fraction = FLINT if way != "dict" else (
        lambda x, params=False, stats=None: formal_fraction_reference(x, params, stats))
    algebraic.clear_zero_cache()
    got = {}
    try:
        for clock in (time.perf_counter, time.process_time):
            # the decisions' cost by this clock; the walk is the same either way
            decision.perf_counter = clock
            algebraic.clear_zero_cache()
            DECISION_COST.reset()
            t0, c0 = time.perf_counter(), time.process_time()
            w = _draw()
            got[clock] = (time.perf_counter() - t0, time.process_time() - c0,
                          DECISION_COST.seconds)
    finally:
        decision.perf_counter = time.perf_counter
        routes._formal_fraction = FLINT
        routes.FORMAL_TOWER = True
        algebraic.clear_zero_cache()
    formal = DECISION_COST.by_route.get("formal", [0, 0.0])
    wall, _, zero_wall = got[time.perf_counter]
    _, cpu, zero_cpu = got[time.process_time]
    return wall, cpu, zero_wall / wall, zero_cpu / cpu, formal[0], w


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--walk-inputs", type=int, default=70)
    ap.add_argument("--draw", action="store_true")
    ap.add_argument("--draw-repeat", type=int, default=1)
    args = ap.parse_args()

    print(f"{'input':36s} {'dict ring s':>12s} {'flint s':>9s} {'tower s':>9s} "
          f"{'dict/flint':>10s} {'dict/tower':>10s} {'equal':>6s} {'tower':>6s}")

    def row(name, r, n, t, eq, tw):
        print(f"{name:36s} {r:12.4f} {n:9.4f} {t:9.4f} {r / n:10.1f} {r / t:10.1f} "
              f"{str(eq):>6s} {str(tw):>6s}")

    prev = None
    for name, x in constructed():
        r, n, t, eq, tw = time_all(x, args.repeat)
        row(name, r, n, t, eq, tw)
        if "orientation" in name:
            if prev:
                print(f"{'':36s} (dict ring x{r / prev[0]:.1f}, flint x{n / prev[1]:.1f}, "
                      f"tower x{t / prev[2]:.1f} per step)")
            prev = (r, n, t)

    xs = walk_inputs(args.walk_inputs)
    rows = [time_all(x, args.repeat) for x in xs]
    sums = [sum(r[i] for r in rows) for i in range(3)]
    row(f"draw: {len(xs)} distinct expansions", *sums, all(r[3] for r in rows),
        all(r[4] for r in rows))
    for i, what in ((1, "dict/flint"), (2, "dict/tower")):
        ratios = [r[0] / r[i] for r in rows]
        print(f"  {what} per expansion: median {statistics.median(ratios):.1f}, smallest "
              f"{min(ratios):.1f}, largest {max(ratios):.1f}")
    print(f"  slowest expansion: dict ring {max(r[0] for r in rows):.3f} s, flint "
          f"{max(r[1] for r in rows):.3f} s, tower {max(r[2] for r in rows):.4f} s")
    shared = []
    for _ in range(args.repeat):
        clear_tower()
        t0 = time.perf_counter()
        assert all(tower_zero(x) for x in xs) == all(r[4] for r in rows)
        shared.append(time.perf_counter() - t0)
    print(f"  the tower shared by the {len(xs)} expansions in the draw's order (from empty): "
          f"{statistics.median(shared):.4f} s, x{sums[0] / statistics.median(shared):.0f} "
          "against the dict ring")

    if args.draw:
        ways = ("dict", "flint", "tower")
        got = {w: [] for w in ways}
        for _ in range(args.draw_repeat):
            for way in ways:
                got[way].append(draw_once(way))
        print(f"\n{'whole draw':18s} {'wall s':>8s} {'cpu s':>8s} {'zero tests (wall)':>18s} "
              f"{'(cpu)':>6s} {'formal calls':>13s} {'reached':>8s}")
        med = {}
        for way, runs in got.items():
            m = [statistics.median(r[i] for r in runs) for i in range(4)]
            med[way] = m
            label = {"dict": "dict ring only", "flint": "flint ring only",
                     "tower": "tower, then ring"}[way]
            print(f"{label:18s} {m[0]:8.2f} {m[1]:8.2f} {100 * m[2]:17.1f}% {100 * m[3]:5.1f}% "
                  f"{runs[0][4]:13d} {str(runs[0][5].reached):>8s}")
        for way in ("flint", "tower"):
            print(f"ratio dict/{way}: wall {med['dict'][0] / med[way][0]:.2f}, "
                  f"cpu {med['dict'][1] / med[way][1]:.2f}")
        same = len({str(r[5].length) for runs in got.values() for r in runs}) == 1
        print(f"same walk (length) every way: {same}")


if __name__ == "__main__":
    main()
