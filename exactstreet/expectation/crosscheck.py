"""Cross-checks of the certified expectation: Monte Carlo and the line search's ratio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import flint

from ..claims.walks import WalkParams, walk_for
from ..errors import InputError, UndecidedError
from ..numbers.rational import Q
from ..paper import STAGE_RATIO
from ..streets.street import Street
from .enclosures import PREC, to_arb

__all__ = [
    "MonteCarlo",
    "line_search_ratio",
    "monte_carlo",
]

# -- cross-checks ------------------------------------------------------------------------------


@dataclass(frozen=True)
class MonteCarlo:
    """A Monte Carlo estimate of ``E[R]`` (a cross-check, never the answer): the sample mean and
    a two-sided CLT interval at confidence ``1 - alpha`` (``z`` standard deviations), all exact
    rationals but the interval's half width, rounded up to a rational."""

    samples: int
    mean: Any
    lo: Any
    hi: Any
    z: Any
    failed: int

    def overlaps(self, lo: Any, hi: Any | None) -> bool:
        return self.lo <= (hi if hi is not None else self.hi) and lo <= self.hi


def monte_carlo(street: Street, /, *, samples: int = 64, seed: int = 0, reading: str = "oracle",
                unit: Any = 1, z: Any = None, max_moves: int = 200,
                arrival: str = "rules") -> MonteCarlo:
    """Walk ``samples`` independent draws of the policy's own seeded law (``FunnelStrategy``
    with seeds ``seed, seed+1, ...``: factor ``2^eps`` and coin per funnel) with the ordinary
    simulator and return the mean with a CLT interval (``z = 3.29``: 99.9 %).  Each ratio is
    exact; the mean uses 2^-60-enclosures of them (that error is added to the interval)."""
    from ..numbers.algebraic.real import enclosure

    if samples < 2:
        raise InputError("samples must be at least 2", field="samples")
    vals: list[Any] = []
    failed = 0
    for k in range(samples):
        w = walk_for(street, WalkParams(strategy="randomized", reading=reading, unit=unit,
                                        seed=seed + k, max_moves=max_moves,
                                        arrival=arrival))  # type: ignore[arg-type]
        if not w.reached:
            failed += 1
            continue
        lo, hi = enclosure(w.ratio, 60)
        vals.append((lo + hi) / 2)
    if len(vals) < 2:
        raise UndecidedError(f"only {len(vals)} of {samples} Monte Carlo walks reached t")
    n = len(vals)
    mean = sum(vals, Q(0)) / n
    var = sum(((v - mean) ** 2 for v in vals), Q(0)) / (n - 1)
    z = Q(329, 100) if z is None else Q(z)
    half = _sqrt_up(var / n) * z + Q(1, 1 << 59)
    return MonteCarlo(n, mean, mean - half, mean + half, z, failed)


def _sqrt_up(q: Any) -> Any:
    """A rational ``>= sqrt(q)`` within ``2^-40`` relative."""
    q = Q(q)
    if q <= 0:
        return Q(0)
    scale = 1 << 80
    return Q(math.isqrt(int(q * scale * scale)) + 1, scale)


def line_search_ratio(r: Any = STAGE_RATIO, /) -> Any:
    """Kao, Reif and Tate's randomized ratio for search on a line, ``1 + (1 + r)/ln r``, as an
    arb ball (``r = 2``: the paper's ``5.33``)."""
    with flint.ctx.workprec(PREC):
        rr = to_arb(r)
        return 1 + (1 + rr) / rr.log()
