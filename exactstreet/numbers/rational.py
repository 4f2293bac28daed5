"""Exact rational numbers: the one number type of the kernel, and parsing it from input.

Based on: docs/design.md section 2.1 and section 4.  The rational type ``Q`` is gmpy2's ``mpq``
(measured 1.44 us per orientation test against 2.24 us for python-flint's ``fmpq`` and 11.8 us
for ``fractions.Fraction`` on 300 random rational points; see ``benchmarks/bench_rational.py``).
``fractions.Fraction`` is the fallback when gmpy2 is missing.

A Python ``float`` is refused: ``0.1`` the float is not 1/10.  Write ``"0.1"`` (exactly 1/10) or
convert on purpose with :func:`from_float_exact` (the binary value the float really holds).
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any

from ..errors import InputError

try:  # pragma: no branch - which branch runs depends on the machine
    from gmpy2 import mpq as _mpq

    Q: Any = _mpq
    BACKEND = "gmpy2"
except ImportError:  # pragma: no cover - exercised only without gmpy2
    Q = Fraction
    BACKEND = "fractions"

__all__ = [
    "BACKEND",
    "MAX_BITS",
    "Q",
    "from_float_exact",
    "is_rational",
    "parse_rational",
    "rational_to_str",
    "rational_to_decimal",
]

#: Largest bit length accepted for a numerator or a denominator read from input.  2**128 is about
#: 3.4e38: far beyond any street a person draws, small enough that the float filters of
#: :mod:`exactstreet.geometry.filters` never overflow or underflow (see their proof).
MAX_BITS = 128

# ASCII digits only: ``int`` and ``Fraction`` also read Arabic-Indic or fullwidth digits
# ("\u0662", "\uff12"), which a reader of the file would not take for a number
_INT = re.compile(r"[+-]?\d+\Z", re.ASCII)
_FRACTION = re.compile(r"(?P<num>[+-]?\d+)\s*/\s*(?P<den>[+-]?\d+)\Z", re.ASCII)
_DECIMAL = re.compile(
    r"(?P<sign>[+-]?)(?P<int>\d*)(?:\.(?P<frac>\d*))?(?:[eE](?P<exp>[+-]?\d+))?\Z", re.ASCII
)


def is_rational(value: object) -> bool:
    """Whether ``value`` is already an exact rational of a type the kernel accepts."""
    return isinstance(value, (int, Fraction)) and not isinstance(value, bool) or type(value) is Q


def _bounded(q: Any, field: str, text: object) -> Any:
    num, den = int(q.numerator), int(q.denominator)
    if num.bit_length() > MAX_BITS or den.bit_length() > MAX_BITS:
        raise InputError(
            f"{field}: {str(text)[:40]!s} is too large: numerator and denominator must each fit "
            f"in {MAX_BITS} bits",
            field=field,
        )
    return q


def parse_rational(value: object, field: str = "value") -> Any:
    """Parse one exact rational from input.

    Accepted: an ``int``; a ``Fraction`` or ``mpq``; a string holding an integer (``"-3"``), a
    fraction (``"7/3"``) or an exact decimal (``"-2.375"``, ``"1e-3"``).  Refused, with an
    :class:`~exactstreet.errors.InputError` naming ``field``: floats, booleans, NaN, infinities,
    zero denominators, other strings and types, and numbers beyond :data:`MAX_BITS`.

    >>> parse_rational("0.1") == Q(1, 10)
    True
    >>> parse_rational("-6/4")
    mpq(-3,2)
    """
    if isinstance(value, bool):
        raise InputError(f"{field}: expected a number, got a boolean", field=field)
    if isinstance(value, float):
        raise InputError(
            f"{field}: the float {value!r} is refused (not exact); write it as a string, "
            f'e.g. "{value!r}" or "p/q"',
            field=field,
        )
    if isinstance(value, int):
        return _bounded(Q(value), field, value)
    if isinstance(value, Fraction) or type(value) is Q:
        return _bounded(Q(value.numerator, value.denominator), field, value)
    if not isinstance(value, str):
        raise InputError(
            f"{field}: expected an integer or an exact string, got {type(value).__name__}",
            field=field,
        )
    text = value.strip()
    if not text.isascii():
        raise InputError(f"{field}: {text[:40]!r} is not an exact number: only ASCII digits "
                         "0-9 are read as digits", field=field)
    if len(text) > 200:
        raise InputError(f"{field}: number string is too long ({len(text)} characters)",
                         field=field)
    if _INT.match(text):
        return _bounded(Q(int(text)), field, text)
    m = _FRACTION.match(text)
    if m:
        den = int(m["den"])
        if den == 0:
            raise InputError(f"{field}: zero denominator in {text!r}", field=field)
        return _bounded(Q(int(m["num"]), den), field, text)
    m = _DECIMAL.match(text)
    if m and (m["int"] or m["frac"]):
        digits = (m["int"] or "") + (m["frac"] or "")
        exp = int(m["exp"] or 0) - len(m["frac"] or "")
        if abs(exp) > 4 * MAX_BITS:
            raise InputError(f"{field}: exponent of {text!r} is out of range", field=field)
        mag = int(digits)
        q = Q(mag * 10**exp) if exp >= 0 else Q(mag, 10**-exp)
        return _bounded(-q if m["sign"] == "-" else q, field, text)
    raise InputError(f"{field}: {text[:40]!r} is not an exact number "
                     '(use an integer, "p/q" or a decimal such as "-2.375")', field=field)


def from_float_exact(x: float) -> Any:
    """The exact binary value of a float, on purpose (``from_float_exact(0.1) != Q(1, 10)``)."""
    if x != x or x in (float("inf"), float("-inf")):
        raise InputError(f"{x!r} is not a finite number")
    num, den = x.as_integer_ratio()
    return Q(num, den)


def rational_to_str(q: Any) -> str:
    """Canonical exact text of a rational: ``"3"``, ``"-7/2"``."""
    num, den = int(q.numerator), int(q.denominator)
    return str(num) if den == 1 else f"{num}/{den}"


def rational_to_decimal(q: Any, digits: int = 12) -> str:
    """A decimal rendering for reading, correctly rounded to ``digits`` places (display only)."""
    num, den = int(q.numerator), int(q.denominator)
    scaled = num * 10**digits
    # round half away from zero, on integers: no float is involved
    quo, rem = divmod(abs(scaled), den)
    if 2 * rem >= den:
        quo += 1
    sign = "-" if num < 0 and quo else ""
    whole, frac = divmod(quo, 10**digits)
    text = f"{sign}{whole}.{frac:0{digits}d}".rstrip("0").rstrip(".")
    return text if text not in ("", "-") else "0"
