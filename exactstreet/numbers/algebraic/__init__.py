"""Exact real algebraic numbers: robot positions, path lengths and ``2**eps`` as lazy expressions.

Based on: docs/design.md sections 2.7, 2.9-2.11 and 4.  A stop after a metric step of the robot is
``p + d*(v - p)/|v - p|``; later steps start from such points, so coordinates live in an iterated
square-root field, path lengths are sums of square roots and the randomized strategy brings
``2**eps`` (the real ``b``-th root of ``2**a`` for ``eps = a/b``).  A :class:`Real` is a directed
acyclic graph over exact rationals with the operations ``+ - * /``, integer powers and real
``k``-th roots.  Nothing is ever decided from a float or a tolerance:

* a sign is decided by python-flint ``arb`` balls at rising precision (64, 128, 256, ... bits);
  the first ball that excludes 0 decides;
* a rational combination of square roots of rationals (path lengths through rational
  vertices) is tested for zero exactly by Besicovitch's linear independence theorem;
* a zero by construction (a point built on a line, tested against that line) is proved by
  expanding the expression as a quotient of polynomials in its radicals, reduced by
  ``r**k = radicand``: a zero numerator is an identity of the ring (the "formal" route, tried
  where the separation bound below would be expensive);
* while the balls keep containing 0, the BFMSS separation bound (Burnikel, Fleischer, Mehlhorn,
  Schirra; the k-th root rule that keeps the degree at ``D``, see ``docs/algebraic.md``) gives a
  number ``B`` of bits such that a non-zero value has ``|E| >= 2**-B``: a ball inside
  ``(-2**-B, 2**-B)`` proves ``E == 0``.  This makes the decision total up to the precision
  budget :data:`MAX_PRECISION`;
* beyond that budget, small expressions go to sympy's ``minimal_polynomial`` (its result is
  cross-checked against the ball, and a Cauchy root bound of the polynomial then decides the sign
  exactly);
* otherwise :class:`~exactstreet.errors.UndecidedError` is raised, naming the expression.

Rationals (``int``, ``Fraction``, ``Q``) mix in freely and fold: rational op rational stays a
plain ``Q`` and :func:`sqrt` of a rational square is a rational, so purely rational computations
never build an expression.  Results of this module are therefore ``Q | Real``.

Invariants that make every ball computable: a root node's radicand and a divisor were decided
exactly (positive, respectively non-zero) when the node was built, so rising precision always
shrinks the balls to the value.  A node decided equal to zero is collapsed in place into the
rational leaf 0 (value preserving), so later expressions that contain it get smaller bounds.

:class:`Real` is not hashable: ``==`` is exact equality of values (``sqrt(8) == 2*sqrt(2)``), and
no cheap hash respects it.  Arithmetic sets python-flint's global precision for the duration of
an evaluation; this module is not thread-safe.
"""

from __future__ import annotations

from .constructions import (
    crossing_parameter,
    distance,
    exact_sum,
    length_sum,
    point_toward,
)

# last: the sign decision installs itself in the core (.real.SIGN_DECISION) on import; importing
# any module of this package runs this file first, so no sign is asked before it is in place
from .decision import decide_routes  # noqa: E402, F401
from .norm import norm_zero_bound
from .piece_sign import clear_zero_cache
from .pieces import (
    PieceContext,
    Side,
    SideUndecided,
    sign_if_constant,
    substitute,
    taylor,
    to_dag,
    zero_count_bound,
)
from .real import (
    MAX_PRECISION,
    PIECE_PRECISIONS,
    START_PRECISION,
    ZERO_TEST_MAX_POINTS,
    ForkNeeded,
    ParamInfo,
    Real,
    SignDecision,
    SplitNeeded,
    decide_sign,
    depends_on_parameters,
    enclosure,
    is_real,
    param,
    param_info,
    parameters,
    pow2,
    root,
    separation_bits,
    sign,
    sqrt,
    to_decimal,
)
from .routes import (
    FORMAL_MAX_POLY_TERMS,
    FORMAL_MAX_WORK,
    FORMAL_MIN_BITS,
    LINEAR_MAX_TERMS,
    LINEAR_MAX_TESTS,
    SYMPY_MAX_DEGREE,
    SYMPY_MAX_NODES,
)
from .sides import exact_root

__all__ = [
    "FORMAL_MAX_POLY_TERMS",
    "FORMAL_MAX_WORK",
    "FORMAL_MIN_BITS",
    "ForkNeeded",
    "LINEAR_MAX_TERMS",
    "LINEAR_MAX_TESTS",
    "MAX_PRECISION",
    "PIECE_PRECISIONS",
    "ParamInfo",
    "PieceContext",
    "Real",
    "START_PRECISION",
    "SYMPY_MAX_DEGREE",
    "SYMPY_MAX_NODES",
    "Side",
    "SideUndecided",
    "SignDecision",
    "SplitNeeded",
    "ZERO_TEST_MAX_POINTS",
    "clear_zero_cache",
    "crossing_parameter",
    "decide_sign",
    "depends_on_parameters",
    "distance",
    "enclosure",
    "exact_root",
    "exact_sum",
    "is_real",
    "length_sum",
    "norm_zero_bound",
    "param",
    "param_info",
    "parameters",
    "point_toward",
    "pow2",
    "root",
    "separation_bits",
    "sign",
    "sign_if_constant",
    "sqrt",
    "substitute",
    "taylor",
    "to_dag",
    "to_decimal",
    "zero_count_bound",
]
