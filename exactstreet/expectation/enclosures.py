"""The expectation's numbers: working precisions, arb balls and their exact ends, decimals rounded
outward, and exact constants in a journal file.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import flint

from ..errors import InputError
from ..numbers.algebraic.real import is_real
from ..numbers.rational import Q
from ..paper import randomized_bound

__all__ = [
    "compare_enclosure",
    "decimal_down",
    "decimal_up",
]

#: Working precision (bits) of the integration balls.
PREC = 128
#: Taylor terms per box (the remainder is the term of this order, bounded over the box).
ORDER = 10
#: Default width of the enclosure.
DEFAULT_TOL = Q(1, 10**6)
#: Boxes at most this wide are forked rather than split when a sign stays undecided.
FORK_WIDTH = Q(1, 1 << 30)
#: Denominator of the placeholder eps values the policy is given (funnel k gets (k+1)/2^80).
PLACEHOLDER = 1 << 80


# -- numbers -----------------------------------------------------------------------------------


def to_arb(q: Any) -> Any:
    q = Q(q)
    return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))


def q_text(q: Any) -> str:
    from ..numbers.rational import rational_to_str

    return rational_to_str(Q(q))


def _dyadic(x: Any) -> Any:
    m, e = x.man_exp()
    m, e = int(m), int(e)
    return Q(m * (1 << e)) if e >= 0 else Q(m, 1 << -e)


def ball_lower(b: Any) -> Any:
    """An exact rational ``<=`` every point of the finite ball ``b``."""
    with flint.ctx.workprec(PREC):
        return _dyadic(b.mid()) - _dyadic(b.rad())


def ball_upper(b: Any) -> Any:
    with flint.ctx.workprec(PREC):
        return _dyadic(b.mid()) + _dyadic(b.rad())


def decimal_down(q: Any, digits: int = 12) -> str:
    """``q`` rounded toward ``-inf`` to ``digits`` places (a certified lower end)."""
    n = math.floor(Q(q) * 10**digits)
    return _decimal(n, digits)


def decimal_up(q: Any, digits: int = 12) -> str:
    """``q`` rounded toward ``+inf`` to ``digits`` places (a certified upper end)."""
    n = math.ceil(Q(q) * 10**digits)
    return _decimal(n, digits)


def _decimal(n: int, digits: int) -> str:
    from ..numbers.rational import rational_to_decimal

    return rational_to_decimal(Q(n, 10**digits), digits)


def randomized_bound_ball() -> Any:
    with flint.ctx.workprec(PREC):
        return randomized_bound(flint.arb)


def compare_enclosure(lo: Any, hi: Any | None, /) -> Literal["holds", "refuted", "undecided"]:
    """``holds`` when ``hi < 1 + 3/ln 2``, ``refuted`` when ``lo > 1 + 3/ln 2`` (both proved
    with an arb ball of the transcendental constant, which no rational equals), else
    ``undecided``."""
    c = randomized_bound_ball()
    if hi is not None and (to_arb(hi) < c) is True:
        return "holds"
    if (to_arb(lo) > c) is True:
        return "refuted"
    return "undecided"


def json_field(obj: Any, key: str, where: str, types: Any = None) -> Any:
    """``obj[key]``, or an InputError naming the key (a corrupt or foreign journal)."""
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"{where}: missing key {key!r}", field=key)
    value = obj[key]
    if types is not None and (not isinstance(value, types)
                              or isinstance(value, bool) and types is int):
        raise InputError(f"{where}: {key!r} has the wrong type ({type(value).__name__})",
                         field=key)
    return value


def q_field(text: Any, key: str, where: str) -> Any:
    if not isinstance(text, str):
        raise InputError(f"{where}: {key!r} must be an exact rational string", field=key)
    try:
        return Q(text)
    except (ValueError, ZeroDivisionError):
        raise InputError(f"{where}: {key!r} is not an exact rational: {text[:40]!r}",
                         field=key) from None


# Exact constants (a cut's root ``mu``, the exact ratio of a piece without funnel) in a file:
# the expression DAG, children before parents, rebuilt with the public operations of
# :mod:`~exactstreet.numbers.algebraic`.  Arithmetic is exact, so the rebuilt number *is* the stored
# one; the operators keep the argument order when a rational leaf is wrapped as ``Real(q)``, so
# an expression built by those operators (``exact_root``, a walk's path length) comes back with
# the same structure; a radical's radicand and a divisor are decided again on rebuilding.
_REAL_OPS = ("q", "+", "-", "*", "/", "neg", "root")


def real_to_json(x: Any) -> dict[str, Any] | None:
    """``{"q": "p/q"}`` for a rational, ``{"nodes": [...]}`` for a constant :class:`Real`
    (:func:`~exactstreet.numbers.algebraic.to_dag`), ``None`` for an expression of a parameter
    (never stored)."""
    from ..numbers.algebraic.pieces import to_dag

    if not is_real(x):
        return {"q": q_text(x)}
    nodes = to_dag(x)
    return None if nodes is None else {"nodes": nodes}


def real_from_json(obj: Any, where: str) -> Any:
    """The exact constant of :func:`real_to_json` (InputError for a malformed one)."""
    from ..numbers.algebraic.real import Real, root

    if isinstance(obj, dict) and "q" in obj:
        return q_field(obj["q"], "q", where)
    nodes = json_field(obj, "nodes", where, list)
    vals: list[Any] = []
    try:
        for spec in nodes:
            if not isinstance(spec, list) or not spec or spec[0] not in _REAL_OPS:
                raise InputError(f"{where}: bad expression node {str(spec)[:40]}", field="nodes")
            op, args = spec[0], spec[1:]
            if op == "q":
                vals.append(Real(q_field(args[0] if args else None, "q", where)))
                continue
            idx = args[1:] if op == "root" else args
            if len(idx) != (1 if op in ("neg", "root") else 2) or not all(
                    isinstance(i, int) and 0 <= i < len(vals) for i in idx):
                raise InputError(f"{where}: bad expression node {str(spec)[:40]}", field="nodes")
            a = vals[idx[0]]
            if op == "neg":
                vals.append(-a)
            elif op == "root":
                vals.append(root(a, args[0]))
            else:
                b = vals[idx[1]]
                vals.append(a + b if op == "+" else a - b if op == "-" else a * b if op == "*"
                            else a / b)
    except (ValueError, ZeroDivisionError, TypeError, IndexError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{where}: the stored expression cannot be rebuilt ({exc})",
                         field="nodes") from None
    if not vals:
        raise InputError(f"{where}: empty expression", field="nodes")
    out = vals[-1]
    return out._q if type(out) is Real and out.is_rational() else out
