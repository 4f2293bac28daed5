"""Cost of one exact sign decision of exactstreet.numbers.algebraic, by route, against a rational
baseline.

Run: ``python benchmarks/bench_algebraic.py``.  Each case builds a *fresh* expression per
repetition (a decided sign is cached on its node), so build cost is included; the figures are
medians in microseconds and ratios to the rational-only baseline of the same run (STYLE.md 11).
"""

from __future__ import annotations

import statistics
import time

from exactstreet.numbers.algebraic import decide_sign, point_toward, pow2, sqrt
from exactstreet.numbers.rational import Q


def median_us(make, routes=None, repeat=200):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        x = make()
        d = decide_sign(x) if routes is None else decide_sign(x, routes=routes)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e6, d


def main() -> None:
    a, b, c = Q(7, 3), Q(11, 5), Q(-2, 9)
    cases = [
        ("rational only (a*b - c < 0?)", lambda: a * b - c, None, 2000),
        ("ball: sqrt2 + sqrt3 - sqrt10", lambda: sqrt(2) + sqrt(3) - sqrt(10), None, 500),
        ("ball: near zero, 1e-30 gap",
         lambda: sqrt(2) + sqrt(3) - sqrt(Q(9898979485566356196394568149412, 10**30)), None, 300),
        ("linear: sqrt8 - 2 sqrt2 == 0", lambda: sqrt(8) - 2 * sqrt(2), None, 500),
        ("bound: sqrt2+sqrt3-sqrt(5+2sqrt6) == 0",
         lambda: sqrt(2) + sqrt(3) - sqrt(5 + 2 * sqrt(6)), None, 300),
        ("bound: pow2(1/3)pow2(2/3) - 2 == 0",
         lambda: pow2(Q(1, 3)) * pow2(Q(2, 3)) - 2, None, 300),
        ("bound: |p - point_toward(p, v, 1)| == 1",
         lambda: _step_zero(), None, 100),
        ("sympy: sqrt2+sqrt3-sqrt(5+2sqrt6) == 0",
         lambda: sqrt(2) + sqrt(3) - sqrt(5 + 2 * sqrt(6)), ("sympy",), 20),
    ]
    base = None
    print(f"{'case':44s} {'route':>8s} {'bits':>6s} {'median us':>11s} {'ratio':>9s}")
    for name, make, routes, repeat in cases:
        us, d = median_us(make, routes, repeat)
        base = base or us
        print(f"{name:44s} {d.route:>8s} {d.precision:6d} {us:11.1f} {us / base:9.0f}")


def _step_zero():
    from exactstreet.numbers.algebraic import distance

    p = (Q(1, 3), Q(2, 7))
    q = point_toward(p, (Q(5), Q(1)), Q(1))
    r = point_toward(q, (Q(-2), Q(4)), Q(3, 2))
    return distance(q, r) - Q(3, 2)


if __name__ == "__main__":
    main()
