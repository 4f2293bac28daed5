"""The side rule with the transition root known only as a root of the pivot (one radical of the
parameter; docs/expect.md).
"""

from __future__ import annotations

from typing import Any

import flint

from ...errors import UndecidedError
from ..rational import Q
from .pieces import Side, mean_value_ball
from .real import (
    ADD,
    LEAF,
    MUL,
    NEG,
    PARAM,
    PIECE_PRECISIONS,
    ROOT,
    SUB,
    Real,
    eval_ball,
    parameters,
    postorder,
    sign,
    to_arb,
)
from .sides import exact_sign_at, monotone_sign, range_over, rational_form, side_sign_denominator

# -- the side rule with m* known only as a root of the pivot (one radical of the parameter) ---
#
# docs/expect.md section 5.  Elements of K[p][y]/(y^2 - C) (K: the constants; y = sqrt(C),
# the one radical that depends on p, C a polynomial) are pairs (A, B), A + B y, of polynomials
# (coefficient lists of constants).  A pivot g = N/D with N = A + B y vanishes at m*, so m* is a
# root of P_g = A^2 - B^2 C; if P_g' excludes 0 on [alpha, beta], m* is its only root there.
# An element E = A_E + B_E y that changes sign on the side's interval J vanishes at m* exactly
# when m* is a root of G = gcd(P_g, A_E^2 - B_E^2 C) (Euclid over K, each leading coefficient
# decided zero or not exactly), i.e. G changes sign (or vanishes) on [alpha, beta], and the
# conjugate A_E - B_E y does not vanish there (its ball over [alpha, beta] excludes 0).

_RY_MAX_DEGREE = 128
#: The cap of the rational rule's forms (:func:`rational_numerator`), which is tried on every
#: undecided sign of an ordinary box: with the cap at 128 a run of ``funnel`` made 39 pieces in
#: its first 15 minutes (240 in 14 minutes with 48), its time in the forms' exact end signs;
#: the side rules, tried only at transitions, keep the larger cap.
_RY_RATIONAL_DEGREE = 48


def _p_trim(a: list[Any]) -> list[Any]:
    a = list(a)
    while a and sign(a[-1]) == 0:
        a.pop()
    return a


def _p_add(u: list[Any], v: list[Any], sg: int = 1) -> list[Any]:
    n = max(len(u), len(v))
    return [(u[i] if i < len(u) else 0) + sg * (v[i] if i < len(v) else 0) for i in range(n)]


def _p_mul(u: list[Any], v: list[Any]) -> list[Any]:
    if not u or not v:
        return []
    out: list[Any] = [0] * (len(u) + len(v) - 1)
    for i, a in enumerate(u):
        for j, b in enumerate(v):
            out[i + j] = out[i + j] + a * b
    return out


def _p_divmod(a: list[Any], b: list[Any]) -> tuple[list[Any], list[Any]]:
    """``(a div b, a mod b)`` (``b`` trimmed, non-zero leading coefficient); every leading
    coefficient of a remainder is decided exactly by the trim."""
    a = _p_trim(a)
    q: list[Any] = [Q(0)] * max(len(a) - len(b) + 1, 0)
    while len(a) >= len(b):
        k = len(a) - len(b)
        q[k] = a[-1] / b[-1]
        a = _p_trim([a[i] - (q[k] * b[i - k] if i >= k else 0) for i in range(len(a) - 1)])
    return q, a


def _p_rem(a: list[Any], b: list[Any]) -> list[Any]:
    """``a mod b`` (``b`` trimmed, non-zero leading coefficient)."""
    return _p_divmod(a, b)[1]


def _p_gcd(a: list[Any], b: list[Any]) -> list[Any]:
    a, b = _p_trim(a), _p_trim(b)
    for _ in range(2 * _RY_MAX_DEGREE + 4):
        if not b:
            return a
        a, b = b, _p_rem(a, b)
        if b:
            lc = b[-1]
            b = [c / lc for c in b]  # monic: keeps the expressions from growing as fast
    raise UndecidedError("gcd did not terminate")


def _p_sign_at(a: list[Any], q: Any) -> int:
    v: Any = Q(0)
    for c in reversed(a):
        v = v * q + c
    return sign(v)


def _ry_form(x: Real, p: Real, cap: int | None = None
             ) -> tuple[Any, Any, list[Any], Real] | None:
    """``(N, D, C, y)``: ``x = N/D`` with ``N, D`` elements ``(A, B)`` of ``K[p][y]/(y^2 - C)``,
    ``y`` the only radical of ``x`` that depends on ``p`` (a square root of a polynomial
    ``C``); ``None`` when ``x`` is not of that form or the degrees exceed
    :data:`_RY_MAX_DEGREE`."""
    bit = 1 << p._q.ident
    memo: dict[int, tuple[Any, Any]] = {}
    ycell: list[Any] = []

    def emul(e: Any, f: Any) -> Any:
        (a1, b1), (a2, b2) = e, f
        c = ycell[0][1] if ycell else []
        return (_p_add(_p_mul(a1, a2), _p_mul(_p_mul(b1, b2), c)),
                _p_add(_p_mul(a1, b2), _p_mul(a2, b1)))

    one = ([Q(1)], [])
    for n in postorder(x):
        op = n._op
        if not n._dep & bit:
            memo[id(n)] = (([n._q if op == LEAF else n], []), one)
            continue
        if op == PARAM:
            memo[id(n)] = (([Q(0), Q(1)], []), one)
            continue
        if op == ROOT:
            (na, nb), (da, db) = memo[id(n._args[0])]
            if n._k != 2 or nb or db or len(da) != 1:
                return None
            c = [a / da[0] for a in na]
            if ycell:
                if len(c) != len(ycell[0][1]) or any(
                        sign(u - v) != 0 for u, v in zip(c, ycell[0][1], strict=True)):
                    return None
            else:
                ycell.append((n, c))
            memo[id(n)] = (([], [Q(1)]), one)
            continue
        en, ed = memo[id(n._args[0])]
        if op == NEG:
            memo[id(n)] = (([-c for c in en[0]], [-c for c in en[1]]), ed)
            continue
        fn, fd = memo[id(n._args[1])]
        if op in (ADD, SUB):
            sg = 1 if op == ADD else -1
            u, v = emul(en, fd), emul(fn, ed)
            memo[id(n)] = ((_p_add(u[0], v[0], sg), _p_add(u[1], v[1], sg)), emul(ed, fd))
        elif op == MUL:
            memo[id(n)] = (emul(en, fn), emul(ed, fd))
        else:
            memo[id(n)] = (emul(en, fd), emul(ed, fn))
        (a, b), (c, d) = memo[id(n)]
        if max(len(a), len(b), len(c), len(d)) > (cap or _RY_MAX_DEGREE) + 1:
            return None
    if not ycell:
        return None
    num, den = memo[id(x)]
    return num, den, ycell[0][1], ycell[0][0]


def _ry_real(e: Any, p: Real, y: Real) -> Any:
    a, b = e
    out: Any = Q(0)
    for c in reversed(a):
        out = out * p + c
    bb: Any = Q(0)
    for c in reversed(b):
        bb = bb * p + c
    return out + bb * y


def side_sign_radical(x: Real, side: Side, pivot: Real, cap: int | None = None
                      ) -> int | None:
    """The sign of ``x`` on the open side when ``m*`` is known only as the pivot's root
    (section comment above); ``None`` when not proved."""
    p = side.param
    try:
        g = _ry_form(pivot, p, cap)
        f = _ry_form(x, p, cap)
        if g is None or f is None or len(g[2]) != len(f[2]) or any(
                sign(u - v) != 0 for u, v in zip(g[2], f[2], strict=True)):
            return None
        (ga, gb), _, c, _ = g
        pg = _p_trim(_p_add(_p_mul(ga, ga), _p_mul(_p_mul(gb, gb), c), -1))
        if len(pg) < 2:
            return None
        dpg = [i * pg[i] for i in range(1, len(pg))]
        dball = range_over(_ry_real((dpg, []), p, Q(0)), p, side.alpha, side.beta)
        if dball is None or not (dball[0] > 0 or dball[0] < 0):
            return None  # m* is not proved the only root of P_g in [alpha, beta]
        lo, hi = (p._q.lo, side.beta) if side.s < 0 else (side.alpha, p._q.hi)
        jball = _poly_range(dpg, lo, hi)
        # P_g' != 0 on J: m* is the only root of P_g on all of J (the deflated rule's premise)
        simple_on_j = jball is not None and (jball > 0 or jball < 0)
        got = _side_sign_elem(f[0], side, pg, c, f[3], simple_on_j)
        if got is None or got == 0:
            return None
        return got * side_sign_denominator(_ry_real(f[1], p, f[3]), side)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None


def _side_sign_elem(e: Any, side: Side, pg: list[Any], c: list[Any], y: Real,
                    simple_on_j: bool = False) -> int | None:
    p = side.param
    info = p._q
    lo, hi = (info.lo, side.beta) if side.s < 0 else (side.alpha, info.hi)
    end, far = (lo, hi) if side.s < 0 else (hi, lo)
    ex = _ry_real(e, p, y)
    if type(ex) is not Real or not ex._dep:
        return sign(ex)
    got = range_over(ex, p, lo, hi)
    if got is None:
        return None
    v, d = got
    if v > 0 or v < 0:
        return 1 if v > 0 else -1
    if simple_on_j:
        got_sign = _side_sign_deflated(e, ex, side, pg, c, end)
        if got_sign is not None:
            return got_sign
    if not (d > 0 or d < 0):
        return None
    s_e, s_f = exact_sign_at(ex, p, end), exact_sign_at(ex, p, far)
    if s_e is None or s_f is None:
        return None
    if s_e == 0:
        return (1 if d > 0 else -1) * (1 if side.s < 0 else -1)
    if s_e == s_f or s_f == 0:
        return s_e
    # one root in J: is it m*?
    a, b = e
    pe = _p_add(_p_mul(a, a), _p_mul(_p_mul(b, b), c), -1)
    gg = _p_gcd(pg, pe)
    if len(gg) < 2:
        return None
    sa, sb = _p_sign_at(gg, side.alpha), _p_sign_at(gg, side.beta)
    if not (sa == 0 or sb == 0 or sa != sb):
        return None  # m* is not a root of E: a second transition, not handled
    if _p_trim(b):
        conj = _ry_real((a, [-k for k in b]), p, y)
        cb = range_over(conj, p, side.alpha, side.beta)
        if cb is None or not (cb[0] > 0 or cb[0] < 0):
            return None
    return side.s * (1 if d > 0 else -1)


def _p_divexact(a: list[Any], b: list[Any]) -> list[Any] | None:
    """``a / b`` when ``b`` divides ``a`` exactly (every remainder coefficient decided 0),
    else ``None`` (``b`` trimmed, of degree >= 1)."""
    if len(_p_trim(a)) < len(b):
        return None
    q, r = _p_divmod(a, b)
    return None if r else q


def _poly_range(coeffs: list[Any], lo: Any, hi: Any, prec: int = 256) -> Any:
    """A ball enclosing the polynomial ``sum coeffs[i] m^i`` (constant coefficients) over
    ``m in [lo, hi]``: the *Taylor form* at the centre ``c``, ``P(c + t) = sum b_k t^k`` (the
    Taylor shift, an identity of polynomials, computed in balls), so for ``|t| <= r``
    ``P in b_0 + [-1, 1] sum_{k >= 1} |b_k| r^k``.  Tight on the narrow intervals of a
    transition, where the centred form ``P(c) + P'([lo, hi]) [-r, r]`` is not: Horner on an
    interval overestimates ``P'`` by the size of the terms, not of their sum (on ``funnel`` a
    cofactor of degree 84 with coefficients ~1e80: ``-1.5e156 +/- 3e148`` against
    ``+/- 3.1e156``).  ``None`` when a coefficient's ball is not finite."""
    if not coeffs:
        return flint.arb(0)
    with flint.ctx.workprec(prec):
        cs = [to_arb(k) if type(k) is not Real else eval_ball(k, prec) for k in coeffs]
        if not all(k.is_finite() for k in cs):
            return None
        c = to_arb((lo + hi) / 2)
        r = to_arb((hi - lo) / 2).abs_upper()
        shifted = flint.arb_poly(cs)(flint.arb_poly([c, 1])).coeffs()
        if not shifted:
            return flint.arb(0)
        tail = flint.arb(0)
        for k in range(len(shifted) - 1, 0, -1):  # Horner in r on the absolute values
            tail = (tail + abs(shifted[k])) * r
        return shifted[0] + flint.arb(0, tail.abs_upper())


def _side_sign_deflated(e: Any, ex: Real, side: Side, pg: list[Any], c: list[Any],
                        end: Any) -> int | None:
    """The *deflated norm rule*: the sign of ``E = A + B y`` on the open side when ``E``'s only
    possible zero on ``J`` is ``m*``.

    Proof.  On ``J`` (where ``y^2 = C``) every zero of ``E`` is a zero of its norm
    ``P_E = A^2 - B^2 C = E (A - B y)``.  Write ``P_E = P_g^k H`` (exact division, every
    remainder coefficient decided 0).  The caller proved ``P_g' != 0`` on ``J``, so ``P_g``'s
    only zero on ``J`` is ``m*`` (``g(m*) = 0`` makes ``P_g(m*) = 0``); if ``H``'s ball over
    ``J`` excludes 0, ``E`` has no zero on ``J`` but possibly ``m*``.  ``E`` is continuous on
    the connected side (which excludes ``m*``), so its sign there is its exact sign at the
    side's rational outer end ``e`` (not 0: ``e`` is neither ``m*`` nor a zero of ``H``).  No
    monotonicity of ``E`` is needed — the rule decides the high-degree forms whose derivative
    ball does not exclude 0."""
    p = side.param
    a, b = e
    h = _p_trim(_p_add(_p_mul(a, a), _p_mul(_p_mul(b, b), c), -1))
    if not h:
        return None
    for _ in range(len(h)):
        if len(h) < len(pg):
            break
        q = _p_divexact(h, pg)
        if q is None:
            break
        h = _p_trim(q)
    lo, hi = (p._q.lo, side.beta) if side.s < 0 else (side.alpha, p._q.hi)
    for prec in (256, 1024, 4096):
        # H's coefficients are large and cancel (degree 224, ~1e400 on funnel): the ball of
        # the Taylor form narrows with the precision until it is the range's own width
        hb = _poly_range(h, lo, hi, prec)
        if hb is None:
            return None
        if hb > 0 or hb < 0:
            s_e = exact_sign_at(ex, p, end)
            return s_e or None
    return None


def rational_numerator(x: Real) -> tuple[Real, Any] | None:
    """``(N, D)`` as expressions: ``x = N/D`` (:func:`rational_form`, or :func:`_ry_form` when one
    radical depends on the parameter) for ``x`` of one parameter with a non-constant
    denominator (poles near the box), else ``None``."""
    params = parameters(x)
    if len(params) != 1:
        return None
    (p,) = params
    form = rational_form(x, p, 12)
    if form is None:
        # one radical y of p: x = (A + B y)/(D_A + D_B y) in K[p][y]/(y^2 - C) (_ry_form);
        # the denominator is again a product of divisors' numerators, the numerator has no
        # pole (a polynomial in p and y, y^2 = C > 0 on the box)
        try:
            ry = _ry_form(x, p, _RY_RATIONAL_DEGREE)
        except (UndecidedError, ZeroDivisionError, ValueError):
            return None
        if ry is None:
            return None
        (da, db) = ry[1]
        if len(_p_trim(da)) < 2 and not _p_trim(db):
            return None
        return _ry_real(ry[0], p, ry[3]), _ry_real(ry[1], p, ry[3])
    if len(form[1]) < 2:
        return None
    num: Any = Q(0)
    for a in reversed(form[0]):
        num = num * p + a
    den: Any = Q(0)
    for a in reversed(form[1]):
        den = den * p + a
    return num, den


def rational_sign(x: Real) -> tuple[int | None] | None:
    """The *rational rule*: for ``x = N/D`` (one parameter, denominators cleared), ``D`` is a
    product of numerators of divisors of ``x``, each decided non-zero on the box (but possibly
    at an end point) when its node was built, so ``D != 0`` on the open box and its sign is its
    exact sign at the midpoint; ``N`` has no pole and is decided by its ball, mean value form
    or the monotone rule.  ``(sign,)``, ``(None,)`` (``N`` strictly monotone with one simple root
    inside: a transition) or ``None``.  It undoes the dependency problem of balls on a sum of
    quotients with a common small divisor (a sweep's slope comparisons near a pole)."""
    got = rational_numerator(x)
    if got is None:
        return None
    num, den = got
    (p,) = parameters(x)
    try:
        sd = exact_sign_at(den, p, (p._q.lo + p._q.hi) / 2) if type(den) is Real else sign(den)
    except (UndecidedError, ZeroDivisionError, ValueError):
        return None
    if not sd:
        return None
    if type(num) is not Real or not num._dep:
        sn = sign(num)
        return (sn * sd,) if sn else None
    ball = eval_ball(num, PIECE_PRECISIONS[0])
    if not (ball > 0 or ball < 0):
        ball = mean_value_ball(num, PIECE_PRECISIONS[0])
    if ball > 0 or ball < 0:
        return ((1 if ball > 0 else -1) * sd,)
    mono = monotone_sign(num)
    if mono is None:
        return None
    return mono if mono[0] is None else (mono[0] * sd,)
