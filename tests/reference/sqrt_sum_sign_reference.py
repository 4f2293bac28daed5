"""The reference of :func:`exactstreet.numbers.algebraic.sign` on ``sqrt(a) + sqrt(b) - sqrt(c)``
(rational ``a, b, c``): squaring twice, in rationals only.  Compared by
``tests/test_algebraic.py::test_alternatives_sqrt_sum_sign``.
"""


def sqrt_sum_sign_reference(a, b, c):
    """sign(sqrt(a) + sqrt(b) - sqrt(c)) for rationals, exactly: square once, then again."""
    t = c - a - b  # sign(2 sqrt(ab) - t)
    if t < 0:
        return 1
    return (4 * a * b > t * t) - (4 * a * b < t * t)
