"""Symbolic derivations (sympy) for the funnel train: the strategy is not competitive with an
additive constant (proofs/claims/competitive.md).

Based on: Tabatabaei and Ghodsi, section 3.1 (stages ``a_1 = 1``, ``a_2 = 3``, ...; the robot
"continues moving towards g_r or g_l alternatively until a critical point") and section 2.3
(rule 1 at a reached vertex: the stage goes on toward the split-off gap); the street is
:func:`exactstreet.streets.families.funnel_train` (``W = 3``, ``arm = 1/2``, unit ``u = 1``).

Level ``j`` of the train, in coordinates relative to ``(x_j, Y_j)`` (all in units of ``u``):
``b = (w, -kappa)`` the previous connector's bottom-right corner, ``p = (w, 0)`` its top-right
corner (the stem's floor), ``F = (W, sigma)`` the stem's far top corner (``g_r``),
``c = (0, sigma)`` the stem's near top corner (``g_l``), ``b' = (-(A - w), sigma + H)`` the next
connector's bottom-right corner; ``sigma = kappa = w = eps``, ``A = 4 eps``, ``H = eps^2/10``.
One level of the walk (the exact walks of ``tests/claims/test_competitive.py`` show it, and
the locality lemma carries it to every level):

    c_prev -> b -> p -> q -> c,   q = p + (u - kappa) (F - p)/|F - p|

(``b -> p`` and ``p -> q`` are one first stage of length ``u``, resumed at ``p`` by rule 1;
``q -> c`` the second stage, cut at ``c`` by the funnel's end), so the level adds

    ell(eps) = |c_prev b| + u + |q c|      to the path,   sigma_SP(eps) = |b c| + |c b'|

to the shortest path (its vertices alternate between the ``b`` and ``c`` corners).

What is derived (each item a function below; the test checks every one):

* ``ell`` and ``sigma_SP`` in closed form; ``sigma_SP = eps (sqrt 5 + sqrt(9 + eps^2/100))``.
* **Lower bound** ``ell >= 2u - kappa - sqrt(w^2 + sigma^2) = 2u - (1 + sqrt 2) eps`` (triangle
  inequality: ``|q c| >= |q p| - |p c|``), and ``sigma_SP <= 21 eps / 4`` for ``eps <= 1/20``.
* **Growth for every c**: with ``eps_c = 1/(3 + 6c)``, ``ell - c sigma_SP >= 1`` per level.
* **Tightness**: ``ell - 9 sigma_SP -> 2u`` as ``eps -> 0`` (the per-funnel ``2u`` of
  ``det-ratio-9-additive`` cannot be lowered, in streets as on the line).
* **Locality**: a sight line through a connector has ``|dx/dy| <= w/kappa = 1`` inside it, so
  between that connector's top and the next connector's bottom (height ``sigma + H``) it
  moves sideways by at most ``sigma + H``, less than the ``A - w`` that separates the two
  connectors: ``eps + eps^2/10 < 3 eps`` for ``0 < eps < 20``.

Run ``python3 -m proofs.derivations.competitive`` to print them.
"""

from __future__ import annotations

import sympy as sp

eps = sp.symbols("epsilon", positive=True)
c_sym = sp.symbols("c", positive=True)
U = sp.Integer(1)
W = sp.Integer(3)


def geometry(e: sp.Expr = eps) -> dict[str, sp.Expr]:
    """The level's parameters and corners (module docstring) as sympy expressions in ``e``."""
    sigma, kappa, w, A, H = e, e, e, 4 * e, e ** 2 / 10
    pts = {"b": sp.Matrix([w, -kappa]), "p": sp.Matrix([w, 0]), "F": sp.Matrix([W, sigma]),
           "c": sp.Matrix([0, sigma]), "b_next": sp.Matrix([-(A - w), sigma + H])}
    # c_prev relative to this level: the previous level is translated by (A, -(sigma+H+kappa))
    pts["c_prev"] = sp.Matrix([A, sigma - (sigma + H + kappa)])
    d = pts["F"] - pts["p"]
    pts["q"] = pts["p"] + (U - kappa) * d / sp.sqrt(d.dot(d))
    return {"sigma": sigma, "kappa": kappa, "w": w, "A": A, "H": H, **pts}


def _dist(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    v = a - b
    return sp.sqrt(sp.expand(v.dot(v)))


def per_level(e: sp.Expr = eps) -> dict[str, sp.Expr]:
    """``ell`` (path added per level) and ``sigma_SP`` (shortest path added per level)."""
    g = geometry(e)
    ell = _dist(g["c_prev"], g["b"]) + U + _dist(g["q"], g["c"])
    sigma_sp = _dist(g["b"], g["c"]) + _dist(g["c"], g["b_next"])
    return {"ell": ell, "sigma_SP": sigma_sp,
            "sigma_SP_closed": e * (sp.sqrt(5) + sp.sqrt(9 + e ** 2 / 100))}


def lower_bounds() -> dict[str, object]:
    """The triangle-inequality lower bound of ``ell``, the upper bound of ``sigma_SP`` and the
    choice ``eps_c = 1/(3 + 6c)`` with ``ell - c sigma_SP >= 1`` (decided by sympy for every
    ``c >= 1``, from the two bounds)."""
    g = geometry()
    ell_lo = 2 * U - g["kappa"] - _dist(g["p"], g["c"])       # |q c| >= |q p| - |p c|
    ell_lo = sp.simplify(ell_lo)
    sp_hi = sp.Rational(21, 4) * eps
    # sigma_SP <= 21 eps/4 <=> sqrt(9 + eps^2/100) <= 21/4 - sqrt 5 (both sides positive)
    lhs_sq = 9 + eps ** 2 / 100
    rhs = sp.Rational(21, 4) - sp.sqrt(5)
    sp_bound_at = sp.Rational(1, 20)   # lhs_sq is increasing in eps; check at the largest eps
    sp_bound_holds = bool(sp.simplify(rhs ** 2 - lhs_sq.subs(eps, sp_bound_at)) > 0)
    # gain per level with eps = 1/(3 + 6c): ell - c sigma_SP >= 2 - (1 + sqrt 2 + 21c/4) eps
    e_c = 1 / (3 + 6 * c_sym)
    gain_lo = 2 - (1 + sp.sqrt(2) + sp.Rational(21, 4) * c_sym) * e_c
    # gain_lo - 1 = (3 + 6c - 1 - sqrt 2 - 21c/4)/(3 + 6c) = (2 - sqrt 2 + 3c/4)/(3 + 6c) > 0
    numer = sp.simplify((gain_lo - 1) * (3 + 6 * c_sym))
    return {"ell_lower": ell_lo, "ell_lower_expected": 2 - (1 + sp.sqrt(2)) * eps,
            "sigma_SP_upper": sp_hi, "sigma_SP_upper_holds_eps_le_1_20": sp_bound_holds,
            "eps_c": e_c, "gain_lower": sp.simplify(gain_lo), "gain_minus_1_numerator": numer,
            "gain_minus_1_numerator_expected": 2 - sp.sqrt(2) + sp.Rational(3, 4) * c_sym}


def tightness() -> dict[str, sp.Expr]:
    """``lim_{eps -> 0} (ell - 9 sigma_SP) = 2u``: the per-funnel additive ``2u`` is tight."""
    pl = per_level()
    return {"limit_ell_minus_9_sigma": sp.limit(pl["ell"] - 9 * pl["sigma_SP"], eps, 0,
                                                dir="+"),
            "limit_ell": sp.limit(pl["ell"], eps, 0, dir="+")}


def locality() -> dict[str, object]:
    """Sideways drift of a sight line between two connectors vs their separation."""
    g = geometry()
    drift = (g["sigma"] + g["H"]) * g["w"] / g["kappa"]
    separation = g["A"] - g["w"]
    margin = sp.factor(separation - drift)          # = eps (20 - eps)/10
    return {"drift": sp.simplify(drift), "separation": separation, "margin": margin,
            "margin_positive_below": sp.solve(sp.Eq(margin, 0), eps)}


def main() -> None:
    for name, facts in (("per level", per_level()), ("lower bounds", lower_bounds()),
                        ("tightness", tightness()), ("locality", locality())):
        print(f"== {name}")
        for key, value in facts.items():
            print(f"  {key}: {value}")
    for e in (sp.Rational(1, 20), sp.Rational(1, 100), sp.Rational(1, 1000)):
        pl = per_level(e)
        print(f"  eps = {e}: ell = {sp.N(pl['ell'], 15)}, sigma_SP = {sp.N(pl['sigma_SP'], 15)}")


if __name__ == "__main__":
    main()
