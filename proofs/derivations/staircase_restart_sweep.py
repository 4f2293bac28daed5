"""Theorem D and Corollary D' on the rising staircase (exactstreet.streets.families.staircase) under
both arrival rules (proofs/claims/det-ratio-9.md, "The restart variant"): every figure exact
(signs by exactstreet.numbers.algebraic.sign), printed as decimals.

Rows: the issue's description (rises 1/2, 1/20, 1/200, ..., treads 3, the mouth ``g_l`` hiding
``t`` a few units left at height 1), the dossier's figure (mouth (1/2, 1)), and the *low mouth*
(just above the top nose, ``last rise / 100`` higher) a few units left, for several step
counts, shrink factors and units.  Columns: funnels ``F``, path, ``SP``, ratio, the bound
``9 SP + 2uF`` and the additive verdict, the refined form ``9 SP + sum beta_f``, hypothesis A3
(the audit of proofs.derivations.det_additive) and Corollary D' (``applies``: no funnel is
exempt; then ``ratio <= 9`` must hold).

Run: ``python3 -m proofs.derivations.staircase_restart_sweep`` (output committed as
``staircase_restart_sweep.txt``).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any


def rows() -> list[tuple[str, int, Any, Any, int]]:
    """(label, steps, mouth, shrink, ...) with the units to walk."""
    out = []
    for steps in (4, 6):
        for mx in (Fraction(1, 2), -1, -3):
            out.append(("issue/figure mouth y=1", steps, (mx, 1), 10))
        for shrink in (10, 4):
            for mx in (-4, -6):
                rise = Fraction(1, 2)
                top = sum(rise / Fraction(shrink) ** i for i in range(steps))
                last = rise / Fraction(shrink) ** (steps - 1)
                out.append(("low mouth", steps, (mx, top + last / 100), shrink))
    return out


def main() -> None:
    from exactstreet.claims import WalkParams, recorded_walk
    from exactstreet.numbers.algebraic import sign, to_decimal
    from exactstreet.search.objectives import funnel_scales
    from exactstreet.streets.families import staircase_street
    from proofs.derivations.det_additive import audit

    print("label | steps | mouth | shrink | unit | arrival | F | path | SP | ratio | 9SP+2uF | "
          "additive | refined | A3 | D' applies | D' verdict")
    for label, steps, mouth, shrink in rows():
        st = staircase_street(steps, mouth=mouth, shrink=shrink)
        for unit in (1, 2, 4):
            for arrival in ("rules", "restart"):
                p = WalkParams(unit=unit, arrival=arrival, max_moves=400)
                walk, rec = recorded_walk(st, p)
                if not walk.reached:
                    print(f"{label} | {steps} | {mouth} | {shrink} | {unit} | {arrival} | "
                          f"not reached: {walk.outcome}")
                    continue
                F = rec.policy.state().funnels
                bound = 9 * walk.shortest_length + 2 * unit * F
                a = audit(st, p)
                scales = funnel_scales(st, walk, rec, p)
                applies = all(f.exempt is None for f in scales)
                ok9 = sign(walk.length - 9 * walk.shortest_length) <= 0
                dv = ("holds" if ok9 else "REFUTED") if applies else "vacuous"
                m = f"({mouth[0]}, {to_decimal(Fraction(mouth[1]), 6)})"
                print(f"{label} | {steps} | {m} | {shrink} | {unit} | {arrival} | {F} | "
                      f"{to_decimal(walk.length, 6)} | {to_decimal(walk.shortest_length, 6)} | "
                      f"{to_decimal(walk.length / walk.shortest_length, 4)} | "
                      f"{to_decimal(bound, 6)} | "
                      f"{'holds' if sign(walk.length - bound) <= 0 else 'REFUTED'} | "
                      f"{'holds' if a.refined else 'REFUTED'} | {'yes' if a.A3 else 'FAILS'} | "
                      f"{'yes' if applies else 'no'} | {dv}", flush=True)


if __name__ == "__main__":
    main()
