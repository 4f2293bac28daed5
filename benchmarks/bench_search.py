"""Search throughput: counterexamples per minute.

Two measurements (``docs/search.md`` holds the figures):

* ``--workers`` (default): ``det-ratio-9`` with 1 and 2 local workers on the same seed, time
  and per-candidate budget, ``--repeats`` times in the same run, the order alternating (1, 2,
  then 2, 1, ...) so that a shared machine's changing load hits both alike.  Per run:
  candidates per second, the CPU seconds the workers got (read from ``/proc/<pid>/stat`` of each
  worker before the pool is shut down) and the search process's own, and the load average.
  Then medians over the repeats: the speed-up of 2 workers over 1 (candidates per second), the
  CPUs the workers actually got (worker CPU seconds / wall seconds), the work per worker CPU
  second, and the speed-up per available CPU: candidates over the slowest worker's CPU
  seconds, 2 workers against 1, what 2 workers give over 1 when each has a core of its own
  (each worker's wall time is then its CPU time, the run's the slowest worker's, so an unequal
  split counts against it; on an idle machine it is the measured speed-up);
* ``--guided``: guided search (hill-climbing ``--climb`` moves from each draw on the claim's
  margin) against random draws (``--climb 0``), same claim, seed, time and 1 worker, for each
  of ``det-ratio-9``, ``det-ratio-9-additive`` and ``det-ratio-9-min-scale``: candidates drawn,
  refuted candidates and distinct (minimised, de-duplicated) counterexamples per minute, and
  the largest margin reached.  The time is cut into ``--slices`` slices that alternate
  between the two modes (each run resumed), so a shared machine's changing load hits both
  alike.  The walks are today's strategy, whose arrival behaviour is restart-on-arrival.

Run: ``python3 benchmarks/bench_search.py --time 30 --repeats 3`` or ``... --guided --time 120``.
"""

import argparse
import os
import statistics
import tempfile

from exactstreet.search import DEFAULT_CANDIDATE_BUDGET, LocalExecutor, SearchConfig, run_search

CLAIMS = ("det-ratio-9", "det-ratio-9-additive", "det-ratio-9-min-scale")


_TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def _proc_cpu(pid: int) -> float:
    """CPU seconds (user + system) process ``pid`` has used so far (Linux ``/proc``; 0 else)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / _TICK  # utime, stime (fields 14, 15)


def _load() -> str:
    try:
        with open("/proc/loadavg", encoding="ascii") as fh:
            return " ".join(fh.read().split()[:3])
    except OSError:
        return "?"


class MeteredExecutor(LocalExecutor):
    """The local pool, noting each worker's CPU seconds just before the pool is shut down."""

    def __init__(self, workers: int) -> None:
        super().__init__(workers)
        self.cpu: dict[int, float] = {}

    def close(self, *, abandon: bool = False) -> None:
        pool = self._pool
        if pool is not None:
            for pid in list(getattr(pool, "_processes", {})):
                self.cpu[pid] = _proc_cpu(pid)
        super().close(abandon=abandon)


def throughput(claim: str, workers: int, seconds: float, seed: int,
               candidate_budget: float | None, count: int | None = None) -> dict[str, float]:
    """One run of ``seconds`` (or of the candidates ``0..count-1``): candidates, wall seconds,
    the workers' and this process's CPU seconds, the candidates abandoned for their budget."""
    ex = MeteredExecutor(workers)
    t0 = os.times()
    with tempfile.TemporaryDirectory() as out:
        s = run_search(SearchConfig(claim, seed=seed, time_limit=None if count else seconds,
                                    budget=count, candidate_budget=candidate_budget), ex, out)
    t1 = os.times()
    return {"candidates": s.evaluated, "wall": s.seconds, "budgeted": s.budgeted,
            "worker_cpu": sum(ex.cpu.values()), "per_worker": sorted(ex.cpu.values()),
            "main_cpu": (t1.user - t0.user) + (t1.system - t0.system)}


def workers_benchmark(a: argparse.Namespace) -> None:
    """1 against 2 workers, ``a.repeats`` times interleaved; medians (module docstring)."""
    budget = None if a.candidate_budget <= 0 else a.candidate_budget
    throughput(a.claim, 1, 2.0, a.seed + 1000, budget)  # warm-up: start the fork server
    what = f"--count {a.count}" if a.count else f"--time {a.time:g} s"
    print(f"claim {a.claim}, seeds {a.seed}..{a.seed + a.repeats - 1}, {what}, "
          f"--candidate-budget "
          f"{'none' if budget is None else f'{budget:g}'} s CPU, {a.repeats} repeats; "
          f"{os.cpu_count()} CPUs; load average before: {_load()}", flush=True)
    print(f"{'rep':>3} {'workers':>7} {'cands':>6} {'wall s':>7} {'cand/s':>7} "
          f"{'worker CPU s':>13} {'CPUs got':>8} {'cand/CPU-s':>10} {'main CPU s':>10} "
          f"{'budgeted':>8}  load", flush=True)
    runs: dict[int, list[dict[str, float]]] = {1: [], 2: []}
    for rep in range(a.repeats):
        for k in ((1, 2) if rep % 2 == 0 else (2, 1)):
            r = throughput(a.claim, k, a.time, a.seed + rep, budget, a.count)
            runs[k].append(r)
            per = "+".join(f"{c:.1f}" for c in r["per_worker"])
            print(f"{rep:>3} {k:>7} {r['candidates']:>6} {r['wall']:>7.1f} "
                  f"{r['candidates'] / r['wall']:>7.2f} {per:>13} "
                  f"{r['worker_cpu'] / r['wall']:>8.2f} "
                  f"{r['candidates'] / max(r['worker_cpu'], 1e-9):>10.2f} "
                  f"{r['main_cpu']:>10.1f} {r['budgeted']:>8}  {_load()}", flush=True)

    def med(k: int, f) -> float:
        return statistics.median(f(r) for r in runs[k])

    rate = {k: med(k, lambda r: r["candidates"] / r["wall"]) for k in (1, 2)}
    cpus = {k: med(k, lambda r: r["worker_cpu"] / r["wall"]) for k in (1, 2)}
    eff = {k: med(k, lambda r: r["candidates"] / max(r["worker_cpu"], 1e-9)) for k in (1, 2)}
    ups = [r2["candidates"] / r2["wall"] / (r1["candidates"] / r1["wall"])
           for r1, r2 in zip(runs[1], runs[2], strict=True)]
    # each worker on a core of its own: its wall time is its CPU time, the run's is the slowest
    # worker's (so an unequal split, one worker pinned by a long candidate, counts against it)
    def own_cores(r: dict[str, float]) -> float:
        return r["candidates"] / max(max(r["per_worker"], default=0.0), 1e-9)

    per_cpu = [own_cores(r2) / own_cores(r1) for r1, r2 in zip(runs[1], runs[2], strict=True)]
    print(f"median candidates/s: 1 worker {rate[1]:.2f}, 2 workers {rate[2]:.2f}")
    print(f"median CPUs the workers got: 1 worker {cpus[1]:.2f}, 2 workers {cpus[2]:.2f}")
    print(f"median candidates per worker CPU second: 1 worker {eff[1]:.2f}, "
          f"2 workers {eff[2]:.2f}")
    print(f"speed-up 2 vs 1 workers (median of {a.repeats} paired runs): "
          f"x{statistics.median(ups):.2f} (runs: {', '.join(f'{u:.2f}' for u in ups)})")
    print(f"speed-up per available CPU (each worker on a core of its own: candidates over the "
          f"slowest worker's CPU seconds): x{statistics.median(per_cpu):.2f} "
          f"(runs: {', '.join(f'{u:.2f}' for u in per_cpu)})")
    print(f"load average after: {_load()}", flush=True)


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
    ap.add_argument("--time", type=float, default=30.0)
    ap.add_argument("--repeats", type=int, default=5, help="paired runs (--workers mode)")
    ap.add_argument("--claim", default="det-ratio-9", help="the claim (--workers mode)")
    ap.add_argument("--count", type=int, default=None,
                    help="instead of --time: the same candidates 0..N-1 on both sides "
                         "(--workers mode; no mix of candidates differs)")
    ap.add_argument("--candidate-budget", type=float, default=DEFAULT_CANDIDATE_BUDGET,
                    help="CPU seconds per candidate (0: none)")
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
    workers_benchmark(a)


if __name__ == "__main__":
    main()
