"""Street families for the line-search cross-check and the funnel benchmark of
``exactstreet expect`` (docs/expect-line.md).  A helper module of the tests (no layer entry).

* :func:`slot_funnel` — a funnel whose opening angle tends to pi as the scale grows: a thin
  slot ``[-a, b] x [-h, 0]`` under a room; ``s = (0, -h)`` on the slot floor sees exactly two
  gaps, the slot's top corners ``A = (-a, 0)`` and ``B = (b, 0)`` (the only reflex vertices), at
  opening angle ``pi - atan(h/a) - atan(h/b)``.  ``t = (-a - c, -c)`` lies on the room floor
  that falls at 45 degrees from ``A``; it is seen first at ``A``.  Inside the slot there is no
  critical line (the inflection rays and the bitangent of ``A``, ``B`` leave the slot at
  once), so the walk is the paper's alternation between ``A`` and ``B`` until it stands at
  ``A``, then ``A -> t``.  The left floor slopes (rather than continuing the slot's top line)
  so that no critical line through ``B`` runs along the slot's mouth to ``A``.
* :func:`line_upper_bound` — the proved upper bound of ``E[R]`` on that family in terms of the
  line-search closed form (docs/expect-line.md, section 2).
* :func:`funnel_chain` — a thick zig-zag corridor of ``k`` turns; measured in session 5, its
  expectation meets *no* funnel (one exact piece for every ``k``).
* :func:`t_tower` — ``k`` stacked T-junctions, each a funnel the walk meets
  (``tests/test_t_tower.py``): the family of the benchmark of the piece count.

All vertices are exact rationals.  ``b`` defaults to ``9 a + 8``: the robot never walks that
far before reaching ``A`` (path ``<= 9 D + 4u`` with ``u = 1``; docs/expect-line.md), so it
never reaches ``B``.
"""

from __future__ import annotations

import json
from typing import Any

import flint

from exactstreet.numbers.algebraic import sqrt
from exactstreet.numbers.rational import Q
from exactstreet.streets.formats import parse_json
from exactstreet.streets.street import Street
from exactstreet.testing import thicken_monotone

H_DEFAULT = Q(1, 100)
C_DEFAULT = Q(1, 50)


def slot_vertices(a: Any, b: Any = None, h: Any = H_DEFAULT, c: Any = C_DEFAULT
                  ) -> list[tuple[Any, Any]]:
    """Vertices of :func:`slot_funnel` (counter-clockwise, ``s`` index 0, ``t`` index 6)."""
    a, h, c = Q(a), Q(h), Q(c)
    b = 9 * a + 8 if b is None else Q(b)
    if not (a > 0 and b > 0 and 0 < h < 1 and c > h):
        raise ValueError("need a, b > 0, 0 < h < 1 and c > h (t below the slot floor)")
    return [(Q(0), -h), (b, -h), (b, Q(0)), (b + 1, Q(0)), (b + 1, Q(1)), (-a - c, Q(1)),
            (-a - c, -c), (-a, Q(0)), (-a, -h)]


def slot_funnel(a: Any, b: Any = None, h: Any = H_DEFAULT, c: Any = C_DEFAULT) -> Street:
    """The slot street at scale ``a`` (module docstring)."""
    V = slot_vertices(a, b, h, c)
    doc = {"vertices": [[str(x), str(y)] for x, y in V], "s": 0, "t": 6}
    return parse_json(json.dumps(doc)).street()


def slot_distances(a: Any, h: Any = H_DEFAULT, c: Any = C_DEFAULT) -> tuple[Any, Any]:
    """``(|sA|, |At|)`` as exact algebraic numbers: the line-search target distance and the
    tail after the funnel (the shortest path is ``s -> A -> t``)."""
    a, h, c = Q(a), Q(h), Q(c)
    return sqrt(a * a + h * h), sqrt(2 * c * c)


def line_expected(x: Any, prec: int = 128) -> Any:
    """The line-search expected ratio at ``D/u = x`` (proofs/derivations/line_search_random.py):
    ``1 + 3/ln 2 - 2/(x ln 2)`` for ``x >= 1``, ``1 + 1/(x ln 2)`` below; an arb ball (``x``
    an arb ball or rational)."""
    with flint.ctx.workprec(prec):
        x = x if isinstance(x, flint.arb) else flint.arb(flint.fmpq(int(Q(x).numerator),
                                                                   int(Q(x).denominator)))
        ln2 = flint.arb(2).log()
        if (x >= 1) is True:
            return 1 + 3 / ln2 - 2 / (x * ln2)
        if (x < 1) is True:
            return 1 + 1 / (x * ln2)
        raise ValueError("x straddles 1")


def _ball(x: Any, prec: int = 128) -> Any:
    from exactstreet.numbers.algebraic import enclosure

    lo, hi = enclosure(x, prec - 8)
    with flint.ctx.workprec(prec):
        return _pair(lo, hi)


def _pair(lo: Any, hi: Any) -> Any:
    f = flint.arb(flint.fmpq(int(lo.numerator), int(lo.denominator)))
    g = flint.arb(flint.fmpq(int(hi.numerator), int(hi.denominator)))
    return f.union(g)


def line_upper_bound(a: Any, h: Any = H_DEFAULT, c: Any = C_DEFAULT, unit: Any = 1) -> Any:
    """``U = (D E_line(D/u) + T)/(D + T)``, ``D = |sA|``, ``T = |At|``: an arb ball containing
    the proved upper bound of ``E[R]`` on :func:`slot_funnel` (docs/expect-line.md, section 2:
    pointwise the street path is at most the line-search path to distance ``D`` plus ``T``)."""
    D, T = slot_distances(a, h, c)
    with flint.ctx.workprec(128):
        d, tt = _ball(D), _ball(T)
        u = flint.arb(flint.fmpq(int(Q(unit).numerator), int(Q(unit).denominator)))
        return (d * line_expected(d / u) + tt) / (d + tt)


def line_limit_ratio(a: Any, h: Any = H_DEFAULT, c: Any = C_DEFAULT, unit: Any = 1) -> Any:
    """The ratio the street walk converges to pointwise as ``h -> 0`` at fixed ``a``: the same
    formula as :func:`line_upper_bound` (an arb ball)."""
    return line_upper_bound(a, h, c, unit)


def funnel_chain(k: int, *, run: int = 6, rise: int = 1, width: int = 1) -> Street:
    """``k`` funnels in sequence: a thick zig-zag corridor of ``2k + 1`` alternating flat
    ``(run, rise)`` and steep ``(rise, run)`` steps (:func:`exactstreet.testing.thicken_monotone`),
    ``s`` and ``t`` at its two ends.  Each turn hides ``t`` alternately behind the left and the
    right wall; the benchmark reports how many funnel levels the expectation actually meets."""
    if k < 1:
        raise ValueError("k >= 1")
    steps = [(run, rise) if i % 2 == 0 else (rise, run) for i in range(2 * k + 1)]
    V, m = thicken_monotone(steps, width, width)
    doc = {"vertices": [[str(x), str(y)] for x, y in V], "s": 0, "t": m + 1}
    return parse_json(json.dumps(doc)).street()


def t_tower(k: int, *, stem: int = 8, arm: int = 8) -> Street:
    """``k`` T-junctions stacked up and to the left: a stem of width 2 and length ``stem`` rises
    into a bar of height 2 with arms of length ``arm`` to both sides; the left arm's end carries
    the next stem, and ``t`` is the left end of the last bar, ``s`` the middle of the first
    stem's foot.  Unlike :func:`funnel_chain`, every junction is a funnel the robot meets (both
    arms' ends are gaps, one hiding ``t``): the expectation's funnel depth is ``k`` on most of
    the draw.  ``t_tower(2, arm=8)`` is the double T of docs/expect.md section 8 but for its
    first bar, whose arms there are 9 long."""
    from exactstreet.search.families import t_tower_vertices  # the search draws it too

    V, s_index, t_index = t_tower_vertices(k, stem=stem, arm=arm)
    doc = {"vertices": [[str(x), str(yy)] for x, yy in V], "s": s_index, "t": t_index}
    return parse_json(json.dumps(doc)).street()
