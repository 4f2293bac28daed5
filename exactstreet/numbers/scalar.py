"""The number type of positions, lengths and ratios: an exact rational or a real algebraic number.

Based on: docs/design.md sections 2.1 (exact rationals, the kernel's ``Q``) and 2.9-2.11 (real
algebraic numbers, :class:`~exactstreet.numbers.algebraic.Real`: a stop after a metric step, a path
length, ``2^eps``).  A :data:`Scalar` is one or the other; rational operations fold (rational op
rational stays a rational), so a computation builds a ``Real`` only where a square root or a
``k``-th root enters.  One predicate tells them apart, :func:`is_real` (``type(x) is Real``);
:func:`~exactstreet.numbers.rational.is_rational` is its counterpart for accepted rational input.

These are annotations: a ``Scalar`` is never converted or checked at run time by being
declared one.  ``Q`` is gmpy2's ``mpq`` when gmpy2 is installed, which has no type stubs, so a
type checker sees the rationals as ``int | Fraction`` (and ``Q(...)`` values as ``Any``).

>>> from exactstreet.numbers.algebraic import sqrt
>>> isinstance(Q(1, 3), Scalar), isinstance(sqrt(2), Scalar), is_real(sqrt(4)), is_real(sqrt(2))
(True, True, False, True)
"""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING, TypeAlias

from .algebraic import Real, is_real
from .rational import Q

__all__ = ["Rational", "Real", "Scalar", "ScalarPoint", "is_real"]

if TYPE_CHECKING:
    #: An exact rational: ``int``, ``Fraction`` or the kernel's ``Q``.
    Rational: TypeAlias = int | Fraction
else:
    Rational = int | Fraction | Q

#: A rational or a real algebraic number (:class:`~exactstreet.numbers.algebraic.Real`).
Scalar: TypeAlias = Rational | Real
#: A point of the plane with :data:`Scalar` coordinates (a robot's position, a stop).
ScalarPoint: TypeAlias = tuple[Scalar, Scalar]
