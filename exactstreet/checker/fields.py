"""Reading a certificate's fields: the claim ids, typed fields with their JSON path, points,
indices, and stated figures compared with recomputed ones (standard library only).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from .numbers import Fail, enclosure, is_q, parse_rational, sign

__all__ = [
    "KNOWN_CLAIMS",
]

#: Claim ids of docs/claims.md (and the per-draw randomized claim).
KNOWN_CLAIMS = ("street-check", "target-behind", "update-rules", "identify-scan",
                "identify-adjacent", "terminates", "det-ratio-9", "rand-ratio-5.33",
                "rand-ratio-5.33-draw", "lemma-angle", "memoryless", "det-ratio-9-additive")
#: The claim re-derived from a certified expectation (its entry's ``expectation``).
EXPECTATION_CLAIM = "rand-ratio-5.33"
#: Claims whose verdict this checker re-derives from a walk.
WALK_CLAIMS = ("det-ratio-9", "rand-ratio-5.33-draw", "terminates", "target-behind",
               "update-rules", "identify-scan", "identify-adjacent",
               # the corrected deterministic bound (proofs/claims/det-ratio-9.md, Theorem D):
               # path <= 9 SP + 2uF, F the funnels of the walk's stage records
               "det-ratio-9-additive")

# -- the certificate -------------------------------------------------------------------------


def get_field(d: Any, key: str, where: str, kind: Any = None) -> Any:
    if not isinstance(d, dict) or key not in d:
        raise Fail(where, f"missing field {key!r}")
    v = d[key]
    if kind is not None and (not isinstance(v, kind) or isinstance(v, bool) and kind is not bool):
        raise Fail(f"{where}.{key}", f"expected {getattr(kind, '__name__', kind)}")
    return v


def point_field(raw: Any, where: str) -> tuple[Fraction, Fraction]:
    if not isinstance(raw, list) or len(raw) != 2:
        raise Fail(where, "expected a point [x, y]")
    return (parse_rational(raw[0], f"{where}[0]"), parse_rational(raw[1], f"{where}[1]"))


def index_field(raw: Any, n: int, where: str) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or not 0 <= raw < n:
        raise Fail(where, f"expected a vertex index in 0..{n - 1}")
    return raw


def check_within(x: Any, enc: Any, where: str, what: str) -> None:
    """``x`` lies strictly inside the stated enclosure ``[lo, hi]``."""
    if not isinstance(enc, list) or len(enc) != 2:
        raise Fail(where, "expected an enclosure [lo, hi]")
    lo, hi = parse_rational(enc[0], f"{where}[0]"), parse_rational(enc[1], f"{where}[1]")
    if not lo <= hi:
        raise Fail(where, "the enclosure is empty")
    if is_q(x):
        ok = lo <= x <= hi
    else:
        ok = sign(x - lo, what) > 0 and sign(hi - x, what) > 0
    if not ok:
        raise Fail(where, f"the recomputed {what} is not in the stated enclosure")


#: How far a stated decimal (a figure, an ``approx`` coordinate; written to 15 digits) may be
#: from the recomputed value.
DECIMAL_TOLERANCE = Fraction(1, 10**12)


def decimal_close(x: Any, text: Any, where: str, what: str) -> None:
    """The stated decimal is within :data:`DECIMAL_TOLERANCE` of the recomputed value: an
    enclosure of width below a quarter of it must lie in ``[d - tol, d + tol]`` (a figure
    rounded to 15 digits is off by far less, so no zero test is ever needed)."""
    d = parse_rational(text, where)
    tol = DECIMAL_TOLERANCE
    lo, hi = enclosure(x, 44)  # 2^-44 < 10^-12 / 4
    if not (d - tol <= lo and hi <= d + tol):
        raise Fail(where, f"the stated {what} {text} disagrees with the recomputed value")
