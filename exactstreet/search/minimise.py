"""Minimising a counterexample, and its canonical form for de-duplication.

Based on: the shrinking idea of Hypothesis (a found failure is made as small as possible while
it still fails), applied to exact geometry: every step re-decides the claim exactly on the
smaller instance and is kept only when the claim is still ``refuted``; nothing is rounded
without that check.

Order of the passes (each greedy, first improvement kept):

1. **fewer vertices** — drop any vertex other than ``s`` and ``t``;
2. **integer coordinates** — translate ``s`` to the origin, scale street and unit together by
   the common denominator (a similarity: the walk, measured in units, is the same walk), divide
   by the gcd;
3. **smaller coordinates** — scale everything by 1/2 (rounded to integers, unit scaled exactly),
   then move single coordinates toward 0;
4. **largest street for the unit** — the smallest unit ``u * k/16`` (``k = 15 .. 1``) that
   still refutes (the line-search fact says the ratio grows with the unit, so this is the
   counterexample closest to the claim's boundary among those tried).

Time: at most ``budget`` claim decisions (each a street decision and a walk).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import replace
from math import gcd
from typing import Any

from ..claims.walks import WalkParams
from ..numbers.rational import Q
from ..streets.builders import StreetInstance
from .candidates import params_to_json

__all__ = ["canonical_key", "minimise"]

Refutes = Callable[[StreetInstance, WalkParams], bool]


class _Budget:
    def __init__(self, n: int) -> None:
        self.left = n

    def take(self) -> bool:
        self.left -= 1
        return self.left >= 0


def _drop_vertex(inst: StreetInstance, k: int) -> StreetInstance:
    V = inst.vertices[:k] + inst.vertices[k + 1:]
    s = inst.s - (inst.s > k)
    t = inst.t - (inst.t > k)
    return replace(inst, vertices=V, s=s, t=t)


def _similar(inst: StreetInstance, p: WalkParams, factor: Any) -> tuple[StreetInstance,
                                                                          WalkParams]:
    """Street and unit scaled by the same exact ``factor`` (translation fixes ``s``)."""
    sx, sy = inst.vertices[inst.s]
    V = tuple(((x - sx) * factor, (y - sy) * factor) for x, y in inst.vertices)
    return replace(inst, vertices=V), replace(p, unit=Q(p.unit) * factor)


def _integral(inst: StreetInstance, p: WalkParams) -> tuple[StreetInstance, WalkParams]:
    den = 1
    for x, y in inst.vertices:
        for c in (Q(x), Q(y)):
            d = int(c.denominator)
            den = den * d // gcd(den, d)
    inst, p = _similar(inst, p, Q(den))
    g = 0
    for x, y in inst.vertices:
        g = gcd(g, gcd(int(x), int(y)))
    return _similar(inst, p, Q(1, g)) if g > 1 else (inst, p)


def minimise(inst: StreetInstance, params: WalkParams, refutes: Refutes, /, *,
             budget: int = 80) -> tuple[StreetInstance, WalkParams, int]:
    """A smaller instance on which ``refutes`` still holds; returns it, its params and the
    number of decisions spent.  ``refutes(inst, params)`` must be true on the input."""
    b = _Budget(budget)
    # 1. fewer vertices
    changed = True
    while changed and inst.n > 3:
        changed = False
        for k in range(inst.n):
            if k in (inst.s, inst.t) or not b.take():
                continue
            cand = _drop_vertex(inst, k)
            if refutes(cand, params):
                inst, changed = cand, True
                break
    # 2. integral coordinates: a similarity, so it cannot change the verdict; checked anyway
    cand_i, cand_p = _integral(inst, params)
    if b.take() and refutes(cand_i, cand_p):
        inst, params = cand_i, cand_p
    params = _smallest_unit(inst, params, refutes, b)
    # 3. smaller coordinates: halve everything (rounded), then single coordinates toward 0
    while b.left > 0:
        V = tuple((Q(round(x / 2)), Q(round(y / 2))) for x, y in inst.vertices)
        cand = replace(inst, vertices=V)
        cp = replace(params, unit=Q(params.unit) / 2)
        if len(set(V)) == len(V) and b.take() and refutes(cand, cp):
            inst, params = cand, cp
        else:
            break
    for frac in (Q(1, 2), Q(1, 4)):  # single coordinates toward 0, by halves then quarters
        improved = True
        while improved and b.left > 0:
            improved = False
            for k in range(inst.n):
                for j in (0, 1):
                    c = inst.vertices[k][j]
                    step = Q(int(abs(c) * frac)) * (1 if c > 0 else -1)
                    if step == 0 or b.left <= 0:
                        continue
                    V = list(inst.vertices)
                    pt = list(V[k])
                    pt[j] = c - step
                    V[k] = (pt[0], pt[1])
                    cand = replace(inst, vertices=tuple(V))
                    if b.take() and refutes(cand, params):
                        inst, improved = cand, True
    # 4. the largest street relative to the unit, then integral coordinates once more
    params = _smallest_unit(inst, params, refutes, b)
    cand_i, cand_p = _integral(inst, params)
    if (cand_i, cand_p) != (inst, params) and b.take() and refutes(cand_i, cand_p):
        inst, params = cand_i, cand_p
    return inst, params, budget - max(b.left, 0)


def _smallest_unit(inst: StreetInstance, params: WalkParams, refutes: Refutes,
                   b: _Budget) -> WalkParams:
    """Halve the unit while the claim stays refuted, bisect four times between the last unit
    that refutes and the first that does not, then round up to an integer when that still
    refutes (a simpler number).  No monotonicity is assumed: every unit kept was checked."""
    ok = Q(params.unit)
    bad = None
    while b.take():
        if refutes(inst, replace(params, unit=ok / 2)):
            ok = ok / 2
        else:
            bad = ok / 2
            break
    for _ in range(4):
        if bad is None or not b.take():
            break
        mid = (ok + bad) / 2
        if refutes(inst, replace(params, unit=mid)):
            ok = mid
        else:
            bad = mid
    if ok > 1 and ok.denominator != 1 and b.take():
        up = Q(-(-ok.numerator // ok.denominator))
        if refutes(inst, replace(params, unit=up)):
            ok = up
    return replace(params, unit=ok)


def canonical_key(claim: str, inst: StreetInstance, params: WalkParams, /) -> str:
    """A hash of the instance up to translation, scale (together with the unit), orientation
    of the input and rotation of the vertex list: ``s`` at the origin and first, vertices
    counter-clockwise, coordinates in units of ``u``."""
    V = list(inst.vertices)
    n = len(V)
    s, t = inst.s, inst.t
    area2 = sum(V[k][0] * V[(k + 1) % n][1] - V[(k + 1) % n][0] * V[k][1] for k in range(n))
    if area2 < 0:  # clockwise: walk the other way, keeping s
        V = [V[(s - k) % n] for k in range(n)]
        t = (s - t) % n
    else:
        V = [V[(s + k) % n] for k in range(n)]
        t = (t - s) % n
    sx, sy = V[0]
    u = Q(params.unit)
    coords = [[str((Q(x) - sx) / u), str((Q(y) - sy) / u)] for x, y in V]
    p = params_to_json(replace(params, unit=1))
    text = json.dumps({"claim": claim, "v": coords, "t": t, "p": p}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()
