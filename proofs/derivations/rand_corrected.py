"""Symbolic lemmas (sympy) of the corrected randomized statements, Theorems R1 and R2 of
proofs/claims/rand-ratio-5.33.md.

Based on: Tabatabaei and Ghodsi, section 3.2 (per funnel ``eps ~ U[0, 1)``, step factor
``m = 2^eps``, a fair coin for the first side) and the line-search closed form of
``proofs/derivations/line_search_random.py`` (Kao, Reif and Tate's walk with ``r = 2``).

* ``E[m] = 1/ln 2`` — the per-funnel expected additive term of Theorem R1 is ``2u/ln 2``.
* The expected excess of the line walk over the distance, ``E[P_line(X)] - X``, is at most
  ``(3/ln 2) X`` for every ``X >= u/3`` and exceeds it by at most ``u/ln 2`` below — the
  per-funnel inequality Theorem R2 sums: ``(3/ln 2) X - (E[P] - X) = 2u/ln 2`` for ``X >= u``
  and ``(3X - u)/ln 2`` for ``X < u``.
"""

from __future__ import annotations

import sympy as sp

from proofs.derivations.line_search_random import D, eps, expectation, u


def expected_factor() -> sp.Expr:
    """``E[2^eps]`` for ``eps ~ U[0, 1)``."""
    return sp.simplify(sp.integrate(2 ** eps, (eps, 0, 1)))


#: ``E[path/D]`` of the line walk at ``r = 2`` on ``D >= u`` and ``D < u``: the closed forms
#: :func:`proofs.derivations.line_search_random.expectation` derives (``tests/test_expect_line.py``
#: checks the derivation; :func:`closed_forms_agree` re-derives them, about 15 s).
LINE_CLOSED = {"closed_D_ge_u": 1 + 3 / sp.log(2) - 2 * u / (D * sp.log(2)),
               "closed_D_lt_u": 1 + u / (D * sp.log(2))}


def closed_forms_agree() -> bool:
    e = expectation(2)
    return all(sp.simplify(e[k] - v) == 0 for k, v in LINE_CLOSED.items())


def excess_slack() -> dict[str, sp.Expr]:
    """``(3/ln 2) X - (E[P_line(X)] - X)`` on both ranges (``X`` is ``D`` of the line module)."""
    e = LINE_CLOSED
    slack_large = sp.simplify(3 * D / sp.log(2) - (D * e["closed_D_ge_u"] - D))
    slack_small = sp.simplify(3 * D / sp.log(2) - (D * e["closed_D_lt_u"] - D))
    return {"E_factor": expected_factor(), "slack_X_ge_u": slack_large,
            "slack_X_lt_u": slack_small,
            "slack_X_lt_u_zero_at": sp.solve(sp.Eq(slack_small, 0), D)}


if __name__ == "__main__":
    for key, value in excess_slack().items():
        print(f"  {key}: {value}")
