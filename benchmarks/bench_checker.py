"""Benchmark: certificate check time against pipeline time, on the bundled streets.

Run: ``python benchmarks/bench_checker.py [--repeats 3] [--claim det-ratio-9] [--quick]``.

For each bundled street: the pipeline (:func:`exactstreet.claims.decide`: the exact walk, the
shortest path, the verdict), building the certificate
(:func:`exactstreet.certificates.certificate.certificate_for` + JSON text), and the independent
check (:func:`exactstreet.checker.check` on the parsed JSON, which rebuilds every point with its own
interval arithmetic).  Reported per street: medians of the three, the check/pipeline ratio (the
baseline is the pipeline, measured in the same run), the certificate's size and its number of
path vertices; then the median ratio and the worst check time.  The goal is a check well under
a second per bundled example.  No assertion: this prints figures only.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from timing import median_time  # benchmarks/timing.py (the script directory is on sys.path)

from exactstreet import checker, claims, registry
from exactstreet.certificates import certificate as certificates  # noqa: E402
from exactstreet.streets import examples, formats


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--claim", default="det-ratio-9")
    ap.add_argument("--quick", action="store_true", help="one repeat")
    args = ap.parse_args(argv)
    repeats = 1 if args.quick else args.repeats

    print(f"claim {args.claim}; medians of {repeats} run(s); ratio = check / pipeline")
    print(f"{'street':22s} {'pipeline s':>10s} {'build s':>8s} {'check s':>8s} {'ratio':>6s} "
          f"{'bytes':>7s} {'path':>5s}  verdict")
    ratios, checks = [], []
    for name in examples.STREETS:
        street = formats.parse_json(examples.load(name)).street()
        t_pipe, decision = median_time(lambda s=street: registry.decide(s, args.claim), repeats)
        entries = [(args.claim, claims.WalkParams(), decision)]
        t_build, text = median_time(
            lambda s=street, e=entries: certificates.dumps(certificates.certificate_for(s, e)),
            repeats)
        # each check parses afresh: the checker caches intervals on its own expression nodes
        t_check, result = median_time(lambda t=text: checker.check(json.loads(t)), repeats)
        if not result.valid:
            print(f"{name:22s} INVALID: {result.failing_step}")
            continue
        n_path = len(json.loads(text)["claims"][0].get("walk", {}).get("path", []))
        ratio = t_check / t_pipe if t_pipe else float("inf")
        ratios.append(ratio)
        checks.append((t_check, name))
        print(f"{name:22s} {t_pipe:10.3f} {t_build:8.3f} {t_check:8.3f} {ratio:6.2f} "
              f"{len(text):7d} {n_path:5d}  {result.verdicts[0][1]}")
    if ratios:
        worst = max(checks)
        print(f"median check/pipeline ratio {statistics.median(ratios):.2f}; "
              f"worst check {worst[0]:.3f} s ({worst[1]})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
