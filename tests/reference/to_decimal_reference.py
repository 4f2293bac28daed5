"""The reference of :func:`exactstreet.numbers.algebraic.to_decimal`: sympy's value of the same
expression at 60 guard digits, rounded half away from zero in rationals.  Compared by
``tests/test_algebraic.py::test_alternatives_to_decimal``.
"""

import math
from fractions import Fraction

import sympy

from exactstreet.numbers.rational import Q, rational_to_decimal


def to_decimal_reference(e, digits):
    """Rounding of sympy's value at 60 guard digits.  (Not ``sympy.floor(e*10**d + 1/2)``: on
    sqrt(89) + 43/4 + sqrt(1865)/4 at 25 digits it answers ...387 for ...385600...)"""
    v = sympy.N(e, digits + 60 + max(0, int(sympy.N(abs(e), 5) + 1).bit_length()))
    f = Fraction(str(v)) if v != 0 else Fraction(0)
    n = math.floor(abs(f) * 10**digits + Fraction(1, 2))
    return rational_to_decimal(Q(n if f >= 0 else -n, 10**digits), digits)
