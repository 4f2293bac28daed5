"""The independent certificate checker: re-derives a certificate's verdicts from the instance.

Based on: docs/certificates.md (certificates that anyone can re-check; this
module imports **only the Python standard library** — nothing of exactstreet, no numpy, gmpy2
or flint — so that a bug in the pipeline cannot hide in the checker; ``tests/test_layers.py``
enforces it).  The certificate format is ``docs/certificates.md`` and
``exactstreet/certificates/schemas/certificate-1.schema.json``.

What it proves, with its own code and its own certified arithmetic:

* the polygon (input vertices, exact rationals) is simple: an O(n^2) exact test;
* every path vertex is *re-constructed* from its construction (a polygon vertex; a metric step
  of a stated length toward a vertex; the crossing of the motion toward a vertex with a stated
  rational line), so a point on a line is on it by construction, never by a zero test;
* every path segment lies in the closed polygon (own exact segment-in-polygon test);
* the path starts at ``s`` and, when the walk reached ``t``, ends at ``t``;
* the shortest path: its vertices are polygon vertices, its segments are inside, and it is
  *locally taut* at every bend, which in a simple polygon (a CAT(0) length space: Bridson and
  Haefliger, *Metric spaces of non-positive curvature*, II.1.4 and II.5) makes it the unique
  shortest path — no Dijkstra, so no ties to break by a zero test;
* lengths and the ratio are recomputed, checked against the stated enclosures and figures, and
  compared with the claim's bound (9; ``1 + 3/ln 2`` with its own ``ln 2`` series and tail bound);
* ``rand-ratio-5.33`` (an expectation over the randomized strategy's draws): the boxes tile the
  probability space, each box's probability by its own logarithms, each box's walk rebuilt
  over the whole box with the step factors as interval leaves (every construction fact decided
  for every draw of the box, halving the box where a sign stays undecided), and its own
  enclosure of ``E[R]`` summed from the boxes, refined until it decides the bound
  (docs/certificates.md, "The certified expectation").

Numbers: :class:`fractions.Fraction` for rationals; for square and ``k``-th roots a rigorous
interval arithmetic on Fractions with outward rounding to a ``2^-p`` grid (``math.isqrt`` and an
integer ``k``-th root), at rising precision ``p``; a sign is decided when the interval excludes
0.  A sign that stays undecided up to :data:`MAX_PRECISION` bits (a true zero not known by
construction) fails the check with the step named ("could not decide ..."), never guessed.

Time: O(n^2) for the polygon, O(m n) interval signs for ``m`` path segments, O(k n) for a
shortest path of ``k`` vertices; each sign costs O(size of the expression) at each precision.
"""

from __future__ import annotations

from .certificate import FORMAT, VERSION, CheckResult, check, check_file, loads, param_report
from .expectation import box_probability, ln_enclosure
from .fields import KNOWN_CLAIMS
from .geometry import Poly, Pt, check_simple, dist, segment_inside
from .numbers import (
    MAX_PRECISION,
    CheckUndecided,
    Fail,
    Num,
    add,
    compare_randomized_bound,
    div,
    enclosure,
    ln2_enclosure,
    mul,
    parse_rational,
    root,
    sign,
    sqrt,
    sub,
    var,
)
from .walk import (
    DETERMINISTIC_BOUND,
    MAX_STAGE,
    PARAM_FIELDS,
    RANDOMIZED_BOUND_TEXT,
    Params,
    check_params,
    exact_sum,
    funnel_draws,
    seeded_draws,
    stage_length,
    two_to,
)

__all__ = [
    "Fail",
    "CheckResult",
    "CheckUndecided",
    "DETERMINISTIC_BOUND",
    "FORMAT",
    "KNOWN_CLAIMS",
    "MAX_PRECISION",
    "MAX_STAGE",
    "Num",
    "PARAM_FIELDS",
    "Params",
    "Poly",
    "Pt",
    "RANDOMIZED_BOUND_TEXT",
    "VERSION",
    "add",
    "box_probability",
    "check",
    "check_file",
    "check_params",
    "check_simple",
    "compare_randomized_bound",
    "dist",
    "div",
    "enclosure",
    "exact_sum",
    "funnel_draws",
    "ln2_enclosure",
    "ln_enclosure",
    "loads",
    "mul",
    "param_report",
    "parse_rational",
    "root",
    "seeded_draws",
    "segment_inside",
    "sign",
    "sqrt",
    "stage_length",
    "sub",
    "two_to",
    "var",
]
