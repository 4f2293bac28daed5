#!/usr/bin/env python3
"""The share of exact zero tests in walks, with the sign decisions by structure (docs/scale.md
section 10) and without them (the reference: ``decision.BY_STRUCTURE``, ``real.KEEP_KEYS``
and ``tower.PRUNED`` all off), interleaved in one run.

Walks: the stored randomized draw ``tests/data/regressions/randomized-draw-formal-zeros.json``
(a random 24-vertex zig-zag, eps = 0, first = left: the slowest example of
``tests/claims/test_rand_ratio.py::test_single_draws``); ``--draws N`` randomized draws on N
zig-zag funnels drawn from the suite's strategy ``exactstreet.testing.zigzag_funnels``
(hypothesis with a fixed ``--seed``, ``--teeth`` teeth), each with eps in {0, 1/2} and first in
{left, right}; ``--zigzags 98,398``: deterministic walks of ``benchmarks/bench_walk.py``'s
zig-zags (oracle reading) of those sizes.

For each walk and way: CPU seconds of the process (``time.process_time``), the seconds of the
sign decisions the first 64-bit ball did not settle (``decision.DECISION_COST``, timed by the
CPU clock here), their share of the walk, the decisions and how many were answered by
structure; the two ways must give the same walk (outcome, length, path).  The draws' table
lists the ``--show`` walks with the largest share and a summary (largest, median share; the
sums).  Timings are floats: measurements, not geometry.

Usage: python benchmarks/bench_zeros.py [--draws 12] [--teeth 1,4] [--seed 18]
       [--zigzags 98,398] [--repeat 1] [--show 8] [--no-stored]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from exactstreet.claims import WalkParams, walk_for  # noqa: E402
from exactstreet.numbers import algebraic  # noqa: E402
from exactstreet.numbers.algebraic import decision, real, tower  # noqa: E402
from exactstreet.numbers.algebraic.decision import DECISION_COST  # noqa: E402
from exactstreet.numbers.rational import Q  # noqa: E402
from exactstreet.policies import FunnelStrategy  # noqa: E402
from exactstreet.robot.simulate import simulate  # noqa: E402
from exactstreet.streets.builders import zigzag_street  # noqa: E402
from exactstreet.testing import instance_from_json, zigzag_funnels  # noqa: E402

DRAW = ROOT / "tests" / "data" / "regressions" / "randomized-draw-formal-zeros.json"


def _set(on: bool) -> None:
    decision.BY_STRUCTURE = real.KEEP_KEYS = tower.PRUNED = on


def timed(walk, on: bool):
    """One walk with the switches ``on`` (or the reference): CPU s, zero-test s (CPU clock),
    decisions, answered by structure, the walk's fingerprint."""
    _set(on)
    decision.perf_counter = time.process_time
    algebraic.clear_zero_cache()
    DECISION_COST.reset()
    try:
        c0 = time.process_time()
        w = walk()
        cpu = time.process_time() - c0
    finally:
        decision.perf_counter = time.perf_counter
        _set(True)
        algebraic.clear_zero_cache()
    by = DECISION_COST.by_route
    return (cpu, DECISION_COST.seconds, DECISION_COST.calls, by.get("structure", [0])[0],
            (w.outcome, str(w.length), tuple(str(p) for p in w.path)))


def both(walk, repeat: int):
    """The walk both ways, interleaved ``repeat`` times: medians per way."""
    runs = {True: [], False: []}
    for _ in range(repeat):
        for on in (False, True):
            runs[on].append(timed(walk, on))
    prints = {r[4] for rs in runs.values() for r in rs}
    assert len(prints) == 1, "the two ways gave different walks"
    out = {}
    for on, rs in runs.items():
        cpu = statistics.median(r[0] for r in rs)
        zero = statistics.median(r[1] for r in rs)
        out[on] = (cpu, zero, rs[0][2], rs[0][3])
    return out, next(iter(prints))[0]


def _row(name: str, got, outcome: str) -> float:
    (rc, rz, rn, _), (nc, nz, nn, ns) = got[False], got[True]
    print(f"{name:44s} {rc:7.3f} {100 * rz / rc:6.1f}% {rn:5d} | {nc:7.3f} {100 * nz / nc:6.1f}%"
          f" {nn:5d} {ns:5d}  {outcome[:30]}", flush=True)
    return nz / nc


def _header(what: str) -> None:
    print(f"\n{what:44s} {'ref cpu':>7s} {'zero':>7s} {'dec':>5s} | {'new cpu':>7s} "
          f"{'zero':>7s} {'dec':>5s} {'struc':>5s}  outcome")


def _draw_streets(count: int, lo: int, hi: int, seed: int):
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed

    got = []

    @hseed(seed)
    @settings(max_examples=count, database=None, phases=[Phase.generate], deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(zigzag_funnels(lo, hi))
    def collect(inst):
        got.append(inst)

    collect()
    return got[:count]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--draws", type=int, default=12)
    ap.add_argument("--teeth", default="1,4")
    ap.add_argument("--seed", type=int, default=18)
    ap.add_argument("--zigzags", default="")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--show", type=int, default=8)
    ap.add_argument("--no-stored", action="store_true")
    args = ap.parse_args()

    _header("walk (reference | by structure)")
    if not args.no_stored:
        street = instance_from_json(json.loads(DRAW.read_text())).street()
        got, outcome = both(lambda: walk_for(street, WalkParams(
            strategy="randomized", eps=Q(0), first="left")), args.repeat)
        _row("stored draw (24-vertex zig-zag, eps 0, left)", got, outcome)

    for n in [int(x) for x in args.zigzags.split(",") if x]:
        street = zigzag_street(max(1, (n - 2) // 4)).street()
        got, outcome = both(lambda street=street: simulate(
            street, FunnelStrategy("oracle"), oracle=True, max_moves=5000), args.repeat)
        _row(f"deterministic zig-zag n = {street.polygon.n}", got, outcome)

    if args.draws:
        lo, hi = (int(x) for x in args.teeth.split(","))
        rows = []
        for i, inst in enumerate(_draw_streets(args.draws, lo, hi, args.seed)):
            for eps in (Q(0), Q(1, 2)):
                for first in ("left", "right"):
                    street = inst.street()
                    got, outcome = both(lambda street=street, eps=eps, first=first: walk_for(
                        street, WalkParams(strategy="randomized", eps=eps, first=first)),
                        args.repeat)
                    rows.append((f"draw {i} (n = {inst.n}), eps {eps}, {first}", got, outcome))
        rows.sort(key=lambda r: -r[1][True][1] / max(r[1][True][0], 1e-9))
        _header(f"randomized draws: {len(rows)} walks, the {args.show} largest shares")
        for r in rows[: args.show]:
            _row(*r)
        shares = {on: [r[1][on][1] / max(r[1][on][0], 1e-9) for r in rows] for on in (0, 1)}
        sums = {on: (sum(r[1][on][0] for r in rows), sum(r[1][on][1] for r in rows))
                for on in (0, 1)}
        for on, label in ((0, "reference"), (1, "by structure")):
            print(f"{label:13s}: share largest {100 * max(shares[on]):.1f} %, median "
                  f"{100 * statistics.median(shares[on]):.1f} %; all walks {sums[on][0]:.2f} s "
                  f"CPU, {sums[on][1]:.2f} s in zero tests ({100 * sums[on][1] / sums[on][0]:.1f}"
                  " %)")


if __name__ == "__main__":
    sys.exit(main())
