"""Search throughput: counterexamples per minute.

Two measurements (``docs/search.md`` holds the figures):

* ``--workers`` (default): ``det-ratio-9`` with 1 and 2 local workers on the same seed and
  time, and the speed-up of 2 workers over 1 (the baseline measured in the same run);
* ``--guided``: guided search (hill-climbing ``--climb`` moves from each draw on the claim's
  margin) against random draws (``--climb 0``), same claim, seed, time and 1 worker, for each
  of ``det-ratio-9``, ``det-ratio-9-additive`` and ``det-ratio-9-min-scale``: candidates drawn,
  refuted candidates and distinct (minimised, de-duplicated) counterexamples per minute, and
  the largest margin reached.  The time is cut into ``--slices`` slices that alternate
  between the two modes (each run resumed), so a shared machine's changing load hits both
  alike.  The walks are today's strategy, whose arrival behaviour is restart-on-arrival.

Run: ``python3 benchmarks/bench_search.py --time 60`` or ``... --guided --time 120``.
"""

import argparse
import tempfile

from exactstreet.search import LocalExecutor, SearchConfig, run_search

CLAIMS = ("det-ratio-9", "det-ratio-9-additive", "det-ratio-9-min-scale")


def measure(claim: str, workers: int, seconds: float, seed: int,
            climb: int = 24) -> tuple[float, float, float, int, int, int, str]:
    """Per minute: candidates, refuted candidates, distinct counterexamples; then the counts
    and the largest margin reached."""
    with tempfile.TemporaryDirectory() as out:
        s = run_search(SearchConfig(claim, seed=seed, time_limit=seconds, climb_steps=climb),
                       LocalExecutor(workers), out)
    minutes = s.seconds / 60
    best = "-" if s.best_margin is None else f"{s.best_margin[1]} (tier {s.best_margin[0]})"
    return (s.evaluated / minutes, s.refuted / minutes, s.written / minutes, s.evaluated,
            s.refuted, s.written, best)


def compare(claim: str, seconds: float, seed: int, climb: int, slices: int
            ) -> dict[str, tuple[float, int, int, int, str]]:
    """Guided and random on ``claim``, the time cut into ``slices`` alternating slices (each
    run resumed from its journal), so that both modes see the same changes of machine load.
    Per mode: wall seconds, candidates, refuted candidates, distinct counterexamples, the
    largest margin."""
    modes = {"guided": climb, "random": 0}
    got: dict[str, tuple[float, int, int, int, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        spent = dict.fromkeys(modes, 0.0)
        for k in range(slices):
            for mode, steps in (modes.items() if k % 2 == 0 else reversed(modes.items())):
                out = f"{tmp}/{mode}"
                s = run_search(SearchConfig(claim, seed=seed, time_limit=seconds / slices,
                                            climb_steps=steps),
                               LocalExecutor(1), out, resume=k > 0)
                spent[mode] += s.seconds
                best = ("-" if s.best_margin is None
                        else f"{s.best_margin[1]} (tier {s.best_margin[0]})")
                got[mode] = (spent[mode], s.evaluated, s.refuted, s.written, best)
    return got


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--time", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--guided", action="store_true",
                    help="guided against random draws, per claim (1 worker)")
    ap.add_argument("--climb", type=int, default=24)
    ap.add_argument("--claims", default=",".join(CLAIMS))
    ap.add_argument("--slices", type=int, default=2,
                    help="alternating time slices per mode (--guided)")
    a = ap.parse_args()
    if a.guided:
        print(f"{'claim':<24} {'mode':<8} {'seconds':>8} {'cand/min':>9} {'refuted/min':>12} "
              f"{'distinct/min':>13} {'cand, refuted, distinct':>24}  largest margin",
              flush=True)
        for claim in a.claims.split(","):
            for mode, (sec, nc, nr, nx, best) in compare(claim, a.time, a.seed, a.climb,
                                                         a.slices).items():
                m = sec / 60
                print(f"{claim:<24} {mode:<8} {sec:>8.1f} {nc / m:>9.1f} {nr / m:>12.2f} "
                      f"{nx / m:>13.2f} {f'{nc}, {nr}, {nx}':>24}  {best}", flush=True)
        return
    rows = {k: measure("det-ratio-9", k, a.time, a.seed) for k in (1, 2)}
    print(f"{'workers':>8} {'candidates/min':>15} {'counterexamples/min':>20}")
    for k, row in rows.items():
        print(f"{k:>8} {row[0]:>15.1f} {row[2]:>20.1f}")
    base = rows[1]
    print(f"speed-up (2 vs 1 workers): candidates x{rows[2][0] / max(base[0], 1e-9):.2f}, "
          f"counterexamples x{rows[2][2] / max(base[2], 1e-9):.2f}")


if __name__ == "__main__":
    main()
