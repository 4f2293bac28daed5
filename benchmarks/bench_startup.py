"""Benchmark: start-up time of the command line against a bare interpreter.

Run: ``python benchmarks/bench_startup.py [--repeats 15]``.

Each command runs as a fresh process (``python -c`` calling :func:`exactstreet.cli.main`, the
same import path as the installed ``exactstreet`` script), interleaved with the baseline
``python -c pass`` so that a burst of load on this shared machine hits both.  Reported: the
median wall time of each and its ratio to the baseline's median.  The target of issue 16 is
``--version`` and ``check`` on a small street within 6x the baseline.  Also listed: which of
the heavy packages (hypothesis, dask, ray, sympy, matplotlib, numpy, flint) each command
imported, from ``sys.modules`` at exit.  No assertion: this prints figures only
(``tests/test_cli_startup.py`` checks the imports, never a time).

Note: an editable install (``pip install -e``) adds an import hook that loads
``importlib.metadata`` at every start-up (some milliseconds); a regular install has none.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

HEAVY = ("hypothesis", "dask", "ray", "sympy", "matplotlib", "numpy", "flint")

COMMANDS = {
    "--version": ["--version"],
    "check funnel": ["check", "funnel"],
    "check l-turn --json": ["check", "l-turn", "--json"],
}

_PROBE = ("import sys\n"
          "from exactstreet.cli import main\n"
          "heavy = {heavy!r}\n"
          "code = main({argv!r})\n"
          "loaded = sorted(h for h in heavy if h in sys.modules)\n"
          "print('LOADED', ','.join(loaded) or '-', file=sys.stderr)\n"
          "sys.exit(code)\n")


def _run(args: list[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, *args], capture_output=True, text=True, check=False)
    elapsed = time.perf_counter() - t0
    loaded = next((line.split(" ", 1)[1] for line in proc.stderr.splitlines()
                   if line.startswith("LOADED ")), "")
    return elapsed, loaded


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=15)
    opts = ap.parse_args(argv)
    base: list[float] = []
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    loaded: dict[str, str] = {}
    for _ in range(opts.repeats):
        base.append(_run(["-c", "pass"])[0])
        for name, cmd in COMMANDS.items():
            t, mods = _run(["-c", _PROBE.format(heavy=HEAVY, argv=cmd)])
            times[name].append(t)
            loaded[name] = mods
    b = statistics.median(base)
    print(f"python -c pass: median {b * 1000:.1f} ms over {opts.repeats} runs")
    for name, ts in times.items():
        m = statistics.median(ts)
        print(f"exactstreet {name}: median {m * 1000:.1f} ms = {m / b:.1f}x the baseline; "
              f"heavy modules loaded: {loaded[name] or '-'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
