"""The references of :func:`exactstreet.geometry.kernel.orientation`: the two predicates it
replaced (issue 19), kept verbatim.  Compared by ``tests/test_kernel.py::
test_alternatives_orientation*``.

* :func:`orientation_rational_reference` — the kernel's orientation before the filter moved in:
  the exact determinant of the rationals, no float anywhere.
* :func:`orientation_algebraic_reference` — ``numbers/algebraic/constructions.orientation``:
  each coordinate through ``as_number``, the sign of the determinant by ``algebraic.sign``.
"""

from exactstreet.numbers.algebraic import is_real, sign
from exactstreet.numbers.algebraic.real import as_number


def orientation_rational_reference(a, b, c):
    """-1, 0 or 1: the sign of ``(b - a) x (c - a)`` computed in exact rationals."""
    det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return 1 if det > 0 else (-1 if det < 0 else 0)


def orientation_algebraic_reference(a, b, c):
    """-1, 0 or 1 for points with rational or Real coordinates (the old algebraic predicate)."""
    ax, ay = as_number(a[0], "a[0]"), as_number(a[1], "a[1]")
    bx, by = as_number(b[0], "b[0]"), as_number(b[1], "b[1]")
    cx, cy = as_number(c[0], "c[0]"), as_number(c[1], "c[1]")
    return sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def orientation_reference(a, b, c):
    """The predicate a caller used before: the algebraic one on a Real point, else the kernel's."""
    if any(is_real(x) for p in (a, b, c) for x in p):
        return orientation_algebraic_reference(a, b, c)
    return orientation_rational_reference(a, b, c)
