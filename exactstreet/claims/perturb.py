"""Does a refutation survive when the instance is moved off its special position?

A counterexample built on a lattice often sits on a degeneracy (``s`` on a bitangent line, two
events at one point).  Here the start ``s`` (a vertex) and its two neighbours are moved, one at
a time, by exact rational offsets ``delta * d`` for ``delta`` in ``(10^-3, 10^-6)`` and ``d`` in
the eight directions ``(+-1, 0), (0, +-1), (+-1, +-1)``; a perturbed polygon that is not simple,
or not a street for ``(s, t)``, is skipped (and counted).  The claim is decided again with the
same walk parameters; the row says whether it is still refuted and what the scope of the new
verdict is (:func:`exactstreet.claims.scope_of`: a refutation on a perturbed instance in
general position walked by the paper's rules is a refutation of the paper).

Based on: issue 17 ("for every refutation, check it again from perturbed starts and perturbed
vertices"); docs/semantics.md, "General position and the scope of a verdict".
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..numbers.rational import Q

__all__ = ["DIRECTIONS", "MAGNITUDES", "Outcome", "jitter", "perturbations", "survival"]

#: The eight directions of a perturbation (not normalised: exact).
DIRECTIONS: tuple[tuple[int, int], ...] = ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1),
                                           (0, -1), (1, -1))
#: The sizes of a perturbation.
MAGNITUDES: tuple[Any, ...] = (Q(1, 10**3), Q(1, 10**6))


@dataclass(frozen=True)
class Outcome:
    """One perturbed instance: which vertex moved (input index; ``s`` or a neighbour), by how
    much and where, and the claim's verdict there with its scope (``status`` is ``"skipped"``
    when the perturbed polygon is not simple or not a street)."""

    vertex: int
    role: str
    magnitude: Any
    direction: tuple[int, int]
    status: str
    scope: str
    detail: str
    #: The perturbed instance's and walk's departures from general position
    #: (:func:`exactstreet.claims.degeneracies`); empty: general.
    degeneracies: tuple[str, ...] = ()


def perturbations(vertices: Sequence[tuple[Any, Any]], s: int, /, *,
                  magnitudes: Sequence[Any] = MAGNITUDES,
                  directions: Sequence[tuple[int, int]] = DIRECTIONS
                  ) -> Iterator[tuple[int, str, Any, tuple[int, int], list[tuple[Any, Any]]]]:
    """``(vertex, role, magnitude, direction, new vertices)`` for ``s`` and its neighbours
    (input indices, input order kept).  O(1) per perturbation."""
    n = len(vertices)
    for k, role in ((s, "s"), ((s - 1) % n, "s-1"), ((s + 1) % n, "s+1")):
        for m in magnitudes:
            for d in directions:
                W = [(Q(x), Q(y)) for x, y in vertices]
                W[k] = (W[k][0] + Q(m) * d[0], W[k][1] + Q(m) * d[1])
                yield k, role, Q(m), d, W


def jitter(vertices: Sequence[tuple[Any, Any]], magnitude: Any, pattern: tuple[int, int], /
           ) -> list[tuple[Any, Any]]:
    """Every vertex moved at once: vertex ``i`` by ``magnitude * DIRECTIONS[(a*i + b) % 8]``
    for ``pattern = (a, b)`` (exact).  For a street whose refutation lives in every part of it
    (a family such as :func:`exactstreet.families.funnel_train`), where moving ``s`` and its
    neighbours alone leaves the rest in its special position.  O(n).

    >>> [tuple(map(str, p)) for p in jitter([(0, 0), (1, 0)], Q(1, 10), (1, 0))]
    [('1/10', '0'), ('11/10', '1/10')]
    """
    a, b = pattern
    out = []
    for i, (x, y) in enumerate(vertices):
        dx, dy = DIRECTIONS[(a * i + b) % len(DIRECTIONS)]
        out.append((Q(x) + Q(magnitude) * dx, Q(y) + Q(magnitude) * dy))
    return out


def survival(vertices: Sequence[tuple[Any, Any]], s: int, t: int,
             decide: Callable[[Any], Any], /, **kw: Any) -> list[Outcome]:
    """Decide again on every perturbation of :func:`perturbations`.  ``decide(street)``
    returns a :class:`~exactstreet.claims.Decision` (or a verdict).  Time: one decision per
    perturbation (48 by default)."""
    from ..geometry.polygon import Polygon
    from ..streets.street import Street, decide_street
    from .scope import degeneracies, scope_of

    out: list[Outcome] = []
    for k, role, m, d, W in perturbations(vertices, s, **kw):
        try:
            street = Street.from_input(Polygon.from_points(W), s, t)
        except InputError as exc:
            out.append(Outcome(k, role, m, d, "skipped", "", f"not a simple polygon: {exc}"))
            continue
        if not decide_street(street).street:
            out.append(Outcome(k, role, m, d, "skipped", "", "not a street for (s, t)"))
            continue
        dec = decide(street)
        v = getattr(dec, "verdict", dec)
        kind, why = scope_of(dec, street=street)
        degen = tuple(degeneracies(street, getattr(dec, "walk", None)))
        out.append(Outcome(k, role, m, d, v.status, kind, f"{v.detail}; scope: {why}", degen))
    return out
