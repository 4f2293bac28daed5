"""Numbers: exact rationals, real roots of polynomials, algebraic reals and their text."""
