"""Counterexamples to det-ratio-9 found per minute with 1 and 2 local workers (speed-up).

Runs the search for ``--time`` seconds (default 60) per worker count on the same seed and
prints candidates and distinct counterexamples per minute and the ratio of 2 workers to 1 (the
baseline measured in the same run).  Run: ``python3 benchmarks/bench_search.py --time 60``.
"""

import argparse
import tempfile

from exactstreet.search import LocalExecutor, SearchConfig, run_search


def measure(workers: int, seconds: float, seed: int) -> tuple[float, float]:
    with tempfile.TemporaryDirectory() as out:
        s = run_search(SearchConfig("det-ratio-9", seed=seed, time_limit=seconds),
                       LocalExecutor(workers), out)
    minutes = s.seconds / 60
    return s.evaluated / minutes, s.written / minutes


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--time", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    rows = {k: measure(k, a.time, a.seed) for k in (1, 2)}
    print(f"{'workers':>8} {'candidates/min':>15} {'counterexamples/min':>20}")
    for k, (c, x) in rows.items():
        print(f"{k:>8} {c:>15.1f} {x:>20.1f}")
    base = rows[1]
    print(f"speed-up (2 vs 1 workers): candidates x{rows[2][0] / max(base[0], 1e-9):.2f}, "
          f"counterexamples x{rows[2][1] / max(base[1], 1e-9):.2f}")


if __name__ == "__main__":
    main()
