#!/usr/bin/env python3
"""Time critical events along long walks, and the cost of readings at algebraic points.

Walks: in ``zigzag_street(k)`` and ``comb_street(k)`` (about 100 and 1000 vertices), the robot
starts at ``s`` and repeatedly moves toward the visible reflex vertex farthest along the
boundary from ``s`` (toward ``t`` once seen), alternately a metric step of length ``--step``
(the stop is an algebraic point) and a full move to the vertex.  At most ``--moves`` moves per
street (bounded: at 1000 vertices a move costs seconds).  Reports events per second and the
number of readings per move.

Readings: the time of one ``sense_gaps`` at a rational point against the same at a Real point
of a metric step (the baseline of the ratio is measured in the same run, STYLE item 11).

Sign decisions: every decision of :mod:`exactstreet.numbers.algebraic` is counted by route
(``cached``, ``ball`` by precision, ``linear``, ``bound``, ``sympy``) by wrapping its decision
function for the run; algebraic exposes no counters of its own.

Timings are floats: measurements, not geometry.  ``--baseline`` walks again with
``filters.FAST_PATHS`` off (the exact path the filters replace; the grouping of crossing
parameters is the new sort in both) and checks the same stops and events.

Measured (2 noisy cores shared with other helpers, tests running beside; one walk each):
zigzag n=98, 4 moves, 7 events: 3.4 s = 2.08 events/s, baseline 18.5 s = 0.38/s (x5.5);
comb n=100, 2 moves, 26 stops, 72 events: 5.0 s = 14.3/s, baseline 9.4 s = 7.7/s (x1.9).
comb n=996 (154,012 critical lines, 29-76 s to build): the first move (126 events) took
14 s with the fast paths against 114 s before (under cProfile); later moves from Real
points were dominated, before the grouping fix, by O(k^2) exact equality tests.

Usage: python benchmarks/bench_events.py [--moves 3] [--baseline] [--step 2] [--sizes 100,1000]
[--families zigzag,comb]
"""

from __future__ import annotations

import argparse
import collections
import statistics
import time

from exactstreet.geometry import filters
from exactstreet.geometry.critical import critical_lines
from exactstreet.geometry.visibility import is_visible
from exactstreet.numbers.algebraic import point_toward
from exactstreet.numbers.algebraic import real as algebraic_real
from exactstreet.numbers.rational import Q
from exactstreet.robot.gaps import sense_gaps
from exactstreet.robot.world import World
from exactstreet.streets.builders import comb_street, zigzag_street

ROUTES: collections.Counter[str] = collections.Counter()


def _count_routes() -> None:
    inner = algebraic_real.SIGN_DECISION[0]

    def counted(x, routes=algebraic_real.ROUTES):  # type: ignore[no-untyped-def]
        d = inner(x, routes)
        ROUTES[d.route if d.route != "ball" else f"ball@{d.precision}"] += 1
        return d

    algebraic_real.SIGN_DECISION[0] = counted


def _next_vertex(P, p, s, t):  # type: ignore[no-untyped-def]
    V = P.vertices
    if is_visible(P, p, V[t]):
        return t
    best = None
    for k in P.reflex_vertices():
        if V[k] != p and is_visible(P, p, V[k]):
            along = (k - s) % P.n
            if best is None or along > best[0]:
                best = (along, k)
    return None if best is None else best[1]


def walk(inst, moves: int, step: Q, lines) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """The walk of the module docstring, through the world (the one event classifier): each
    move is a :meth:`World.walk_toward`, stopping at every event point and going on."""
    S = inst.street()
    P = S.polygon
    world = World(S, record_truth=False, lines=list(lines))
    events = stops = 0
    t0 = time.perf_counter()
    i = 0
    for i in range(moves):
        k = _next_vertex(P, world.position, S.s, S.t)
        if k is None:
            break
        recs = world.walk_toward(k, None if i % 2 else step)
        events += sum(len(r.events) for r in recs)
        stops += len(recs)
        if world.at_target():
            break
    dt = time.perf_counter() - t0
    return {"moves": i + 1, "events": events, "stops": stops, "seconds": dt,
            "events_per_s": events / dt if dt else 0.0}


def reading_cost(inst, repeat: int = 3) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    S = inst.street()
    P = S.polygon
    V = P.vertices
    s = V[S.s]
    k = _next_vertex(P, s, S.s, S.t)
    rational = ((s[0] + V[k][0]) / 2, (s[1] + V[k][1]) / 2)
    real = point_toward(s, V[k], 1)
    out = []
    for p in (rational, real):
        ts = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            sense_gaps(P, p)
            ts.append(time.perf_counter() - t0)
        out.append(statistics.median(ts))
    return out[0], out[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--moves", type=int, default=3)
    ap.add_argument("--step", default="2")
    ap.add_argument("--sizes", default="100,1000")
    ap.add_argument("--families", default="zigzag,comb",
                    help="which street families to walk (zigzag, comb)")
    ap.add_argument("--baseline", action="store_true",
                    help="also walk with the filtered fast paths off (filters.FAST_PATHS) and "
                         "print the speed-up; the walks must agree")
    args = ap.parse_args()
    families = set(args.families.split(","))
    step = Q(args.step)
    _count_routes()
    for size in (int(x) for x in args.sizes.split(",")):
        for family, make, per in (("zigzag", zigzag_street, 4), ("comb", comb_street, 8)):
            if family not in families:
                continue
            inst = make(max(1, (size - 2) // per))
            n = inst.n
            tr, ta = reading_cost(inst)
            t0 = time.perf_counter()
            lines = critical_lines(inst.polygon())
            tl = time.perf_counter() - t0
            ROUTES.clear()
            filters.STATS.reset()
            w = walk(inst, args.moves, step, lines)
            decided = sum(ROUTES.values())
            routes = ROUTES.most_common()
            print(f"{inst.family:7s} n={n:5d}  critical lines: {len(lines)} in {tl:.1f} s  "
                  f"reading: rational {tr * 1e3:8.1f} ms, Real "
                  f"{ta * 1e3:8.1f} ms (x{ta / tr:5.1f})  walk: {w['moves']} moves, "
                  f"{w['stops']} stops, {w['events']} events in {w['seconds']:.1f} s = "
                  f"{w['events_per_s']:.2f}/s")
            print(f"        exact sign decisions (algebraic) during the walk: {decided} "
                  + ", ".join(f"{k} {v}" for k, v in routes)
                  + f"; float-filter fallbacks to exact: {filters.STATS.exact_sides} sides")
            if args.baseline:
                filters.FAST_PATHS = False
                try:
                    b = walk(inst, args.moves, step, lines)
                finally:
                    filters.FAST_PATHS = True
                assert b["events"] == w["events"] and b["stops"] == w["stops"], (b, w)
                print(f"        baseline (FAST_PATHS off): {b['seconds']:.1f} s, "
                      f"{b['events_per_s']:.2f} events/s; speed-up x"
                      f"{b['seconds'] / w['seconds']:.1f}")


if __name__ == "__main__":
    main()
