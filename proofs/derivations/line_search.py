"""Symbolic derivations (sympy) of the line-search facts the paper leans on.

Based on: Baeza-Yates, Culberson, Rawlins, *Searching in the plane* (1993) — the doubling walk,
ratio 9 — and Kao, Reif, Tate, *Searching in an unknown environment* (1996) — the randomized
walk with ratio ``1 + (1 + r)/ln r``; the paper's Theorems 4 and 5 reduce a funnel of opening
angle pi to them.  Everything here is derived, not assumed: each function returns sympy
expressions and exact decisions that ``tests/claims/test_line_search.py`` checks against the
paper's statements.  Run ``python3 -m proofs.derivations.line_search`` to print them.

The walk: moves ``m_1 = 1``, ``m_2 = 3``, ``m_j = 2 m_{j-1}`` (units ``u = 1``), alternating
sides, the first to the ``+`` side.  A target at distance ``x`` on the side of turn point
``p_k`` with ``|p_k| < x <= |p_{k+2}|`` is reached on move ``k + 2``.
"""

from __future__ import annotations

import sympy as sp

k, j = sp.symbols("k j", integer=True, positive=True)
x = sp.symbols("x", positive=True)
r = sp.symbols("r", positive=True)


def moves(i: int) -> sp.Integer:
    """``m_i`` by the paper's recurrence (a_1 = 1, a_2 = 3, a_i = 2 a_{i-1})."""
    m = [sp.Integer(1), sp.Integer(3)]
    while len(m) < i:
        m.append(2 * m[-1])
    return m[i - 1]


def turn_points() -> dict[str, sp.Expr]:
    """Closed forms derived from the recurrence: ``m_j = 3 * 2^(j-2)`` (j >= 2), the distance
    walked after ``k`` moves ``S_k = 1 + sum_{j=2}^k m_j``, and the turn point ``p_k =
    sum_{j<=k} (-1)^(j+1) m_j``; checked against the recurrence for k <= 12."""
    m_j = 3 * 2 ** (j - 2)
    S = sp.simplify(1 + sp.summation(m_j, (j, 2, k)))
    p = sp.simplify(1 + sp.summation((-1) ** (j + 1) * m_j, (j, 2, k)))
    for kk in range(1, 13):
        walked = sum(moves(i) for i in range(1, kk + 1))
        pos = sum((-1) ** (i + 1) * moves(i) for i in range(1, kk + 1))
        assert S.subs(k, kk) == walked and p.subs(k, kk) == pos, kk
    return {"m_j": m_j, "S_k": S, "p_k": p, "abs_p_k": sp.simplify(sp.Abs(p))}


def doubling_ratio() -> dict[str, sp.Expr]:
    """The ratio of the doubling walk for a target at distance ``x`` in ``(|p_k|, |p_{k+2}|]``
    on the side of ``p_k``: ``(S_{k+1} + |p_{k+1}| + x) / x``, its supremum on that piece (the
    limit just past the turn point), the supremum over ``k`` (the limit ``k -> oo``, the
    sequence being increasing), the behaviour below distance 1 (the piece before the first turn
    on the second side: ``(2 + x)/x``), and ``sup (path - 9x)``."""
    tp = turn_points()
    S, absp = tp["S_k"], 2 ** (k - 1)
    assert sp.simplify(tp["abs_p_k"] - absp) == 0
    path = S.subs(k, k + 1) + absp.subs(k, k + 1) + x
    ratio = sp.simplify(path / x)
    piece_sup = sp.simplify(sp.limit(ratio, x, absp, dir="+"))
    # the ratio decreases in x on each piece, so the piece's supremum is the limit at its left end
    decreasing = sp.simplify(sp.diff(ratio, x) * x ** 2)  # = -(S_{k+1} + |p_{k+1}|) < 0
    increasing_in_k = sp.simplify(piece_sup.subs(k, k + 1) - piece_sup)
    sup_9 = sp.limit(piece_sup, k, sp.oo)
    first_k = piece_sup.subs(k, 1)
    # below the first turn on the second side the walk goes 1 out, 1 back, then x
    near = (2 + x) / x
    near_limit = sp.limit(near, x, 0, dir="+")
    additive = sp.simplify(path - 9 * x)  # on piece k, decreasing in x
    additive_sup_piece = sp.simplify(additive.subs(x, absp))
    near_additive_sup = sp.limit(near * x - 9 * x, x, 0, dir="+")
    return {"ratio_piece": ratio, "d_ratio_dx_times_x2": decreasing, "piece_sup": piece_sup,
            "piece_sup_increment": increasing_in_k, "sup_over_k": sup_9,
            "piece_sup_k1": first_k, "near_ratio": near, "near_limit_x_to_0": near_limit,
            "near_at_1": near.subs(x, 1), "additive_piece_sup": additive_sup_piece,
            "near_additive_sup": near_additive_sup}


def krt() -> dict[str, object]:
    """Kao-Reif-Tate ``f(r) = 1 + (1 + r)/ln r``: the value at ``r = 2`` (the paper's 5.33),
    the critical point from ``f'(r) = 0`` <=> ``g(r) = ln r - 1 - 1/r = 0`` (``g`` strictly
    increasing, so one root), its enclosure by an exact sign change of ``g`` at rational
    endpoints, and the minimum value, which the critical equation turns into ``1 + r*``."""
    f = 1 + (1 + r) / sp.log(r)
    df = sp.simplify(sp.diff(f, r))
    g = sp.log(r) - 1 - 1 / r
    # f'(r) = g(r) / ln(r)^2, so f' and g have the same sign for r > 1
    assert sp.simplify(df - g / sp.log(r) ** 2) == 0
    dg = sp.diff(g, r)  # 1/r + 1/r^2 > 0
    root = sp.nsolve(g, r, 3.5, prec=30)
    lo, hi = sp.Rational(35911, 10000), sp.Rational(35912, 10000)
    g_lo, g_hi = g.subs(r, lo), g.subs(r, hi)
    # sympy decides these signs with guaranteed-precision evaluation (is_negative/is_positive)
    bracket = (bool(g_lo.is_negative), bool(g_hi.is_positive))
    value_at_root = sp.simplify(f.subs(sp.log(r), 1 + 1 / r))  # = 1 + r on the critical curve
    # randomized walk below the unit: with probability 1/2 the first move (length 2^eps >= 1)
    # goes the wrong way, so E[ratio] >= (2 + x)/(2x) -> oo as x -> 0
    rand_near = sp.limit((2 + x) / (2 * x), x, 0, dir="+")
    return {"f": f, "f_at_2": f.subs(r, 2), "f_at_2_N": sp.N(f.subs(r, 2), 20), "g": g,
            "dg": dg, "root_N": root, "bracket": (lo, hi), "bracket_signs": bracket,
            "min_value_expr": value_at_root, "min_value_lo": value_at_root.subs(r, lo),
            "min_value_hi": value_at_root.subs(r, hi), "rand_near_limit": rand_near}


def main() -> None:
    for name, facts in (("turn points", turn_points()), ("doubling", doubling_ratio()),
                        ("Kao-Reif-Tate", krt())):
        print(f"== {name}")
        for key, value in facts.items():
            print(f"  {key}: {value}")


if __name__ == "__main__":
    main()
