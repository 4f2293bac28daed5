"""Symbolic derivation (sympy) of the expected ratio of the paper's *randomized* walk on a line.

Based on: Tabatabaei and Ghodsi, section 3.2 (the randomized strategy: step length ``2^eps``,
``eps ~ U[0, 1)``, a fair coin ``X`` for the first direction, then the deterministic stages
``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}`` of section 3.1, alternating, *each stage a walked
length*, not a distance from the start) and the proof of its second theorem, which identifies
the walk at opening angle pi with Kao, Reif and Tate's randomized line search (*Searching in
an unknown environment*, 1996), ratio ``1 + (1 + r)/ln r``.  The deterministic facts (turn
points, walked distance) come from ``proofs/derivations/line_search.py``.

What is derived (``tests/test_expect_line.py`` checks every item), with step unit ``u`` and,
more generally than the paper, stages ``a_1 = 1``, ``a_i = (1 + r) r^(i-2)`` (``r = 2``: the
paper's schedule):

* **Turn points.** Stage ``i`` ends at signed position ``(-1)^(i+1) d_i``, ``d_i = r^(i-1) m u``
  (``m = r^eps``), the sign ``+`` on the side of the first stage; after ``i`` stages the robot
  has walked ``S_i = (2 (r^i - 1)/(r - 1) - r^(i-1)) m u``.
* **Path.** A target at distance ``D`` on one side is reached in the first stage ``k`` of that
  side's parity with ``d_k >= D``; the path is ``S_{k-1} + d_{k-1} + D = D + 2 (d_k - d_1)/(r-1)``
  (``k = 1``: ``D``).  The paper's world stops at the target, so the walk ends there.
* **Expectation.** With ``D = u r^y``: for ``y >= 0`` (``D >= u``)

      E[path / D] = 1 + (1 + r)/ln r - 2 u / (D ln r),

  derived by integrating over ``eps`` piecewise with *symbolic* ``M`` (``y = 2M + g``,
  ``M >= 0`` an integer, ``g`` in ``[0, 1)`` and in ``[1, 2)`` separately): it holds for every
  ``D >= u``, not only in the limit.  For ``0 < D < u``: ``E = 1 + (r - 1) u/(D ln r)``.
* **Limit and supremum.** On ``D >= u`` the expectation is strictly increasing in ``D`` with
  limit ``1 + (1 + r)/ln r`` as ``D/u -> oo`` (``r = 2``: ``1 + 3/ln 2 = 5.3280...``), so its
  supremum over ``D >= u`` is that value and is *not attained*; the gap to it is exactly
  ``2u/(D ln r)``.  Over ``D > 0`` the supremum is infinite (``D -> 0``: the first stage is at
  least ``u`` long and goes the wrong way with probability 1/2).

Run ``python3 -m proofs.derivations.line_search_random`` to print the facts.
"""

from __future__ import annotations

import sympy as sp

from proofs.derivations.line_search import turn_points

eps = sp.symbols("epsilon", nonnegative=True)
g = sp.symbols("g", nonnegative=True)
y = sp.symbols("y", real=True)
M = sp.symbols("M", integer=True, nonnegative=True)
n = sp.symbols("n", integer=True, nonnegative=True)
i = sp.symbols("i", integer=True, positive=True)
j = sp.symbols("j", integer=True, positive=True)
r = sp.symbols("r", positive=True)
D, u = sp.symbols("D u", positive=True)


def stages(r_: sp.Expr = r) -> dict[str, sp.Expr]:
    """Turn points and walked distance for stages ``a_1 = 1``, ``a_i = (1 + r) r^(i-2)`` (unit
    ``m u``), derived by summation and checked against the paper's recurrence at ``r = 2``
    (``line_search.turn_points``) and by direct accumulation for ``i <= 12``."""
    a_j = (1 + r_) * r_ ** (j - 2)
    S = sp.simplify(1 + sp.summation(a_j, (j, 2, i)))
    p = sp.simplify(1 + sp.summation((-1) ** (j + 1) * a_j, (j, 2, i)))
    d = r_ ** (i - 1)
    S_closed = 2 * (r_ ** i - 1) / (r_ - 1) - r_ ** (i - 1)
    for ii in range(1, 13):
        walked = sum((1 if jj == 1 else (1 + r_) * r_ ** (jj - 2)) for jj in range(1, ii + 1))
        pos = sum((-1) ** (jj + 1) * (1 if jj == 1 else (1 + r_) * r_ ** (jj - 2))
                  for jj in range(1, ii + 1))
        assert sp.simplify(S.subs(i, ii) - walked) == 0, ii
        assert sp.simplify(p.subs(i, ii) - (-1) ** (ii + 1) * d.subs(i, ii)) == 0, ii
        assert sp.simplify(pos - (-1) ** (ii + 1) * d.subs(i, ii)) == 0, ii
        assert sp.simplify(S_closed.subs(i, ii) - walked) == 0, ii
    if r_ == 2:
        tp = turn_points()
        k = sp.Symbol("k", integer=True, positive=True)
        assert sp.simplify(tp["S_k"].subs(k, i) - S) == 0
        assert sp.simplify(tp["abs_p_k"].subs(k, i) - d) == 0
    return {"a_i": a_j.subs(j, i), "S_i": sp.simplify(S_closed), "d_i": d}


def path_over_D(k: sp.Expr, r_: sp.Expr = r) -> sp.Expr:
    """``path / D`` when the target is reached in stage ``k`` (``m = r^eps``, ``u/D = r^-y``):
    ``(S_{k-1} + d_{k-1}) m u + D`` over ``D``, simplified to ``1 + 2 (r^(k-1) - 1) m u/((r-1) D)``
    (checked)."""
    st = stages(r_)
    walked = (st["S_i"] + st["d_i"]).subs(i, k - 1)
    unit = r_ ** eps * r_ ** (-y)  # m u / D
    ratio = 1 + walked * unit
    closed = 1 + 2 * (r_ ** (k - 1) - 1) / (r_ - 1) * unit
    assert sp.simplify(ratio - closed) == 0
    return closed


def _E_large(r_: sp.Expr) -> dict[str, sp.Expr]:
    """``E[path/D]`` for ``y = 2M + g >= 0``, both ranges of ``g``, symbolic ``M``.

    Stage index reached (the first ``k`` of the target side's parity with ``d_k >= D``, i.e.
    ``k - 1 + eps >= y``):
    target side first (``k = 2n + 1``): ``g < 1``: ``n = M`` for ``eps >= g``, ``M + 1`` below;
    ``g >= 1``: ``n = M + 1``.  Other side first (``k = 2n + 2``): ``g < 1``: ``n = M``;
    ``g >= 1``: ``n = M`` for ``eps >= g - 1``, ``M + 1`` below.  (Each case: the chosen ``n``
    satisfies the inequality and ``n - 1`` does not, for every ``eps`` in ``[0, 1)``.)"""
    yy = 2 * M + g

    def R(k: sp.Expr) -> sp.Expr:
        return path_over_D(k, r_).subs(y, yy)

    def I(k: sp.Expr, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:  # noqa: E743 - integral
        # conds='none': the generic branch (log r != 0), valid as r > 1
        return sp.integrate(sp.expand_power_base(sp.expand(R(k))), (eps, lo, hi),
                            conds="none")

    first_lo = I(2 * M + 1, g, 1) + I(2 * M + 3, 0, g)
    other_lo = I(2 * M + 2, 0, 1)
    first_hi = I(2 * M + 3, 0, 1)
    other_hi = I(2 * M + 2, g - 1, 1) + I(2 * M + 4, 0, g - 1)
    return {"g<1": sp.simplify((first_lo + other_lo) / 2),
            "g>=1": sp.simplify((first_hi + other_hi) / 2)}


def expectation(r_: sp.Expr = r) -> dict[str, object]:
    """The expected ratio as a function of ``D/u``, its limit and supremum (module docstring).

    Returns the closed forms, the differences between the piecewise integrals and the closed
    form (each must simplify to 0), the derivative on ``D >= u`` (positive), the limit, and the
    small-``D`` branch with its limit at ``0``."""
    closed = 1 + (1 + r_) / sp.log(r_) - 2 * u / (D * sp.log(r_))
    pieces = _E_large(r_)
    # D / u = r^(2M + g)
    at = {D: u * r_ ** (2 * M + g)}
    diffs = {key: sp.simplify(sp.expand(sp.powsimp(sp.expand(val - closed.subs(at)),
                                                   force=True)))
             for key, val in pieces.items()}
    # D < u (y < 0): target side first is reached in stage 1 (ratio 1); else stage 2
    small = sp.simplify((1 + sp.integrate(path_over_D(sp.Integer(2), r_), (eps, 0, 1),
                                          conds="none")) / 2)
    small_closed = 1 + (r_ - 1) * u / (D * sp.log(r_))
    small_diff = sp.simplify(small.subs(y, sp.log(D / u, r_)) - small_closed)
    derivative = sp.simplify(sp.diff(closed, D))  # = 2u / (D^2 ln r) > 0 for r > 1
    limit = sp.limit(closed, D, sp.oo)
    krt = 1 + (1 + r_) / sp.log(r_)
    return {
        "closed_D_ge_u": closed,
        "piece_minus_closed": diffs,
        "closed_D_lt_u": small_closed,
        "small_minus_closed": small_diff,
        "continuous_at_u": sp.simplify(closed.subs(D, u) - small_closed.subs(D, u)),
        "d_dD": derivative,
        "limit_D_to_oo": limit,
        "limit_minus_krt": sp.simplify(limit - krt),
        "gap_to_limit": sp.simplify(limit - closed),
        "limit_D_to_0": sp.limit(small_closed, D, 0, dir="+"),
    }


def expected_ratio_at(D_over_u: object, r_: object = 2) -> sp.Expr:
    """The exact expected ratio ``E[path / D]`` at ``D/u`` (a rational), from the closed forms
    above (``D >= u`` and ``D < u``)."""
    x = sp.nsimplify(D_over_u) if not isinstance(D_over_u, sp.Basic) else D_over_u
    rr = sp.Integer(r_) if isinstance(r_, int) else sp.nsimplify(r_)
    if x >= 1:
        return 1 + (1 + rr) / sp.log(rr) - 2 / (x * sp.log(rr))
    return 1 + (rr - 1) / (x * sp.log(rr))


def brute_force(D_over_u: object, r_: object = 2) -> sp.Expr:
    """``E[path / D]`` at a *given* ``D/u`` by direct piecewise integration over ``eps`` (no
    symbolic ``M``): for each coin, the breakpoints ``eps = y - (k - 1)`` in ``[0, 1)`` and the
    stage reached on each sub-interval.  An independent check of :func:`expectation`."""
    x = sp.nsimplify(D_over_u)
    rr = sp.Integer(r_) if isinstance(r_, int) else sp.nsimplify(r_)
    yy = sp.log(x, rr)
    total = sp.Integer(0)
    for parity in (1, 2):  # k odd: target side first; k even: other side first
        cuts = sorted({sp.Integer(0), sp.Integer(1)} | {
            c for k in range(parity, 80, 2) if 0 < (c := sp.nsimplify(yy - (k - 1))) < 1})
        for lo, hi in zip(cuts, cuts[1:], strict=False):
            mid = (lo + hi) / 2
            k = next(k for k in range(parity, 200, 2) if bool(k - 1 + mid - yy >= 0))
            ratio = path_over_D(sp.Integer(k), rr).subs(y, yy)
            total += sp.integrate(ratio, (eps, lo, hi))
    return sp.simplify(total / 2)


def main() -> None:
    print("== stages (general r)")
    for key, value in stages().items():
        print(f"  {key}: {value}")
    for label, rr in (("r = 2 (the paper)", sp.Integer(2)), ("general r", r)):
        print(f"== expectation, {label}")
        for key, value in expectation(rr).items():
            print(f"  {key}: {value}")


if __name__ == "__main__":
    main()
