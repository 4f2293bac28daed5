"""The corrected deterministic theorem ``path <= 9 SP + 2u F`` (proofs/claims/det-ratio-9.md):
the zig-zag inequality it rests on (sympy) and an exact audit of its proof on concrete walks.

Based on: Tabatabaei and Ghodsi, sections 2.3 and 3.1 (rules 1-3, the stages ``1, 3, 6, 12,
...`` alternating between ``g_r`` and ``g_l`` "until a critical point of the funnel is
achieved") and Baeza-Yates, Culberson and Rawlins (the doubling line search).

**The zig-zag inequality** (:func:`zigzag_inequality`).  In a funnel, let ``T`` be the length
walked so far, ``N`` the length walked toward the side hiding ``t`` minus the length walked
toward the other side, and ``M = max(0, max N)`` over the funnel so far.  Then at *every*
moment, whichever side is the first,

    T - N <= 8 M + 2u,      and  T - N <= 8 M - 2u  from the third stage on.

(Cases, in units of ``u``, turn points ``d_i = 2^(i-1)``, walked ``S_i = 3 2^(i-1) - 2``:
stage ``m`` toward ``t``'s side: ``T - N = S_{m-1} + d_{m-1} = 2^m - 2`` and ``M >= d_{m-2}``;
stage ``m`` away from it, ``l`` walked: ``T - N = 2^(m-1) - 2 + 2 l <= 2^(m+1) - 2`` and
``M = d_{m-1}``; the first two stages: ``T - N <= 2``.)

**The audit** (:func:`audit`).  ``D(p)`` is the geodesic distance from ``p`` to ``t``, computed
exactly at every stop as ``|p v| + SP(v, t)`` with ``v`` the vertex of the gap whose pocket
holds ``t`` (the first vertex of the shortest path).  Along one walk it checks the proof's
lemmas and hypotheses move by move and funnel by funnel:

* ``R1`` (proved): a move toward the vertex of the gap hiding ``t`` lowers ``D`` by exactly its
  length; ``R2`` (proved): no move changes ``D`` by more than its length;
* ``A1`` (hypothesis: the paper's Theorem 1 for the tracked pair): every move outside a funnel
  goes toward the gap hiding ``t``;
* ``A2`` (follows from ``A1``): within a funnel, the moves toward ``t``'s gap are those of one
  stage parity;
* ``Z`` (the zig-zag inequality) at the funnel's end;
* ``A3`` (hypothesis, *recovery*): the next funnel starts no farther from ``t`` than the
  funnel's best point (the point where ``N`` reached ``M``);
* the sketch's per-funnel form ``T_f <= 9 x_f + 2u`` with ``x_f = D(start) - D(end)`` (false in
  general: reported, not required);
* the conclusion ``path <= 9 SP + 2u F``, and its sharper form ``path <= 9 SP + sum_f beta_f``,
  ``beta_f = T_f - N_f - 8 M_f <= 2u`` (``<= -2u`` once a funnel reaches its third stage).

Run ``python3 -m proofs.derivations.det_additive`` to print the inequality's cases.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

m_sym = sp.symbols("m", integer=True, positive=True)
ell = sp.symbols("ell", nonnegative=True)
M_sym = sp.symbols("M", nonnegative=True)


def zigzag_inequality() -> dict[str, sp.Expr]:
    """The slack ``8M + 2 - (T - N)`` (units of ``u``) in each case of the module docstring, as
    expressions in the stage ``m``, the length ``l`` walked in it and ``M`` (``M_sym``) where
    ``M`` is only bounded below; ``*_worst`` at the largest ``l``.  Every slack is ``>= 0``."""
    d = lambda i: 2 ** (i - 1)            # noqa: E731 - turn point after stage i
    S = lambda i: 3 * 2 ** (i - 1) - 2    # noqa: E731 - walked after stage i (i >= 1)
    a = lambda i: 3 * 2 ** (i - 2)        # noqa: E731 - length of stage i (i >= 2)
    # toward t's side in stage m >= 2: the robot starts it at the other side's turn point
    # d_{m-1}, so T - N = S_{m-1} + d_{m-1} all through the stage
    toward = S(m_sym - 1) + d(m_sym - 1)
    # away from t's side in stage m >= 2, l walked: N = d_{m-1} - l and M = d_{m-1}
    away = S(m_sym - 1) + ell - (d(m_sym - 1) - ell)
    return {
        "toward_stage_1": 8 * M_sym + 2 - 0,                              # T = N
        "toward_stage_2": sp.simplify(8 * M_sym + 2 - toward.subs(m_sym, 2)),   # M >= 0
        "toward_stage_m_ge_3": sp.simplify(8 * d(m_sym - 2) + 2 - toward),      # M >= d_{m-2}
        "away_stage_1": 2 - 2 * ell,                                       # l <= a_1 = 1
        "away_stage_1_worst": sp.Integer(0),
        "away_stage_m_ge_2": sp.simplify(8 * d(m_sym - 1) + 2 - away),
        "away_stage_m_ge_2_worst": sp.simplify((8 * d(m_sym - 1) + 2 - away).subs(ell,
                                                                                  a(m_sym))),
    }


# -- the audit ---------------------------------------------------------------------------------


@dataclass
class FunnelAudit:
    """One funnel of a walk: its length ``T``, ``N``, ``M``, ``D`` at start/best/end and where
    the next funnel started."""

    index: int
    T: Any = 0
    N: Any = 0
    M: Any = 0
    D_start: Any = None
    D_best: Any = None
    D_end: Any = None
    parities: set[int] = field(default_factory=set)
    D_next_start: Any = None


@dataclass
class Audit:
    """Which lemma or hypothesis holds on one walk (``None``: not applicable)."""

    reached: bool
    path: Any
    shortest: Any
    funnels: list[FunnelAudit]
    R1: bool = True
    R2: bool = True
    A1: bool = True
    A2: bool = True
    Z: bool = True
    A3: bool = True
    sketch_per_funnel: bool = True
    conclusion: bool = True
    #: ``path <= 9 SP + sum_f beta_f`` with ``beta_f = T_f - N_f - 8 M_f`` (the sharper form)
    refined: bool = True
    notes: list[str] = field(default_factory=list)
    #: why the audit could not finish (an exact sign beyond the algebraic budget), else None
    undecided: str | None = None


def _D(street: Any, p: Any, sp_to_t: dict[int, Any]) -> tuple[Any, int | None]:
    from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length
    from exactstreet.numbers.algebraic import distance
    from exactstreet.robot.groundtruth import ground_truth

    P = street.polygon
    G = ground_truth(street, p)
    if G.target_visible:
        return distance(p, P.vertices[street.t]), None
    v = G.pockets[G.target_gap].gap.vertex
    if v not in sp_to_t:
        sp_to_t[v] = shortest_path_length(P, shortest_path(P, v, street.t))
    return distance(p, P.vertices[v]) + sp_to_t[v], v


def audit(street: Any, params: Any = None, /) -> Audit:
    """:func:`_audit`, with an exact predicate beyond the algebraic budget reported in
    ``Audit.undecided`` (never guessed)."""
    from exactstreet.errors import UndecidedError

    try:
        return _audit(street, params)
    except UndecidedError as exc:
        return Audit(False, None, None, [], undecided=str(exc)[:200])


def _audit(street: Any, params: Any = None, /) -> Audit:
    """The exact audit of the module docstring on the walk ``params`` describes (default: the
    deterministic strategy with the paper's parameters, oracle reading, arrival by the rules;
    a randomized walk must fix its draw, ``eps`` and ``first``, and is audited with the unit
    ``2^eps u``)."""
    from exactstreet.claims import WalkParams, recorded_walk
    from exactstreet.numbers.algebraic import pow2, sign
    from exactstreet.robot.sensor import MoveToTarget

    p = params or WalkParams()
    walk, rec = recorded_walk(street, p)
    # a randomized walk with a fixed draw: every funnel's stages are scaled by m = 2^eps, so
    # the zig-zag inequality holds with m u in place of u (the same walk, another unit)
    u = p.unit * (pow2(p.eps) if p.strategy == "randomized" and p.eps else 1)
    out = Audit(walk.reached, walk.length, walk.shortest_length, [])
    if not walk.reached:
        out.notes.append(f"walk did not reach t: {walk.outcome}")
        return out
    cache: dict[int, Any] = {}
    P = street.polygon
    pos = P.vertices[street.s]
    D_here, v_here = _D(street, pos, cache)
    current: FunnelAudit | None = None
    for i, st in enumerate(walk.steps):
        r = st.record
        cmd, state = rec.records[i]
        D_next, v_next = _D(street, r.stop, cache)
        dD = D_next - D_here
        if sign(r.length - abs(dD)) < 0:
            out.R2 = False
            out.notes.append(f"move {i}: |dD| > length")
        toward_t = isinstance(cmd, MoveToTarget) or (v_here is not None and r.toward == v_here)
        if toward_t and sign(dD + r.length) != 0:
            out.R1 = False
            out.notes.append(f"move {i}: toward t's gap but dD != -length")
        f = state.funnel
        if f is None:
            current = None
            # outside a funnel the proof needs rate 1 (toward t's gap, or toward the nearer of
            # two collinear gaps when t hides behind the farther one)
            if sign(dD + r.length) != 0:
                out.A1 = False
                out.notes.append(f"move {i}: outside a funnel, D does not fall at rate 1")
        else:
            if current is None or current.index != state.funnels:
                current = FunnelAudit(state.funnels, D_start=D_here, D_best=D_here)
                out.funnels.append(current)
            current.T = current.T + r.length
            if toward_t:
                current.N = current.N + r.length
                current.parities.add(f.stage % 2)
            else:
                current.N = current.N - r.length
            if sign(current.N - current.M) > 0:
                current.M = current.N
                current.D_best = D_next
            current.D_end = D_next
        D_here, v_here = D_next, v_next
    for fa, nxt in zip(out.funnels, out.funnels[1:], strict=False):
        fa.D_next_start = nxt.D_start
    for fa in out.funnels:
        if len(fa.parities) > 1:
            out.A2 = False
            out.notes.append(f"funnel {fa.index}: t's side changed within the funnel")
        if sign(8 * fa.M + 2 * u - (fa.T - fa.N)) < 0:
            out.Z = False
            out.notes.append(f"funnel {fa.index}: zig-zag inequality fails")
        if fa.D_next_start is not None and sign(fa.D_best - fa.D_next_start) < 0:
            out.A3 = False
            out.notes.append(f"funnel {fa.index}: the next funnel starts behind its best point")
        if sign(9 * (fa.D_start - fa.D_end) + 2 * u - fa.T) < 0:
            out.sketch_per_funnel = False
    F = rec.policy.state().funnels
    out.conclusion = sign(9 * walk.shortest_length + 2 * u * F - walk.length) >= 0
    beta = sum((fa.T - fa.N - 8 * fa.M for fa in out.funnels), 0)
    out.refined = sign(9 * walk.shortest_length + beta - walk.length) >= 0
    return out


def main() -> None:
    for key, value in zigzag_inequality().items():
        print(f"  slack {key}: {value}")


if __name__ == "__main__":
    main()
