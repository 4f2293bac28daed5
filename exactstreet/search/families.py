"""Parametric candidate families for the search: each is a pure builder from a few exact
parameters ("genes"), a random draw of those parameters, and a mutation of one of them, so the
guided search can move inside the family instead of only nudging vertices.

Based on: :mod:`exactstreet.streets.families` (the rising staircase, the street where restart-on-
arrival starts a new funnel at every nose) and the stacked T-junctions of the funnel-count
benchmark (``tests/line_streets.py`` builds its ``t_tower`` from :func:`t_tower_vertices`).

A family is registered by name in :data:`FAMILIES` (:func:`register_family`); the candidate
stream (:mod:`.candidates`) looks builders up by that name, so a new builder is plugged in
with one call.  Builders return ``None`` for genes that give no street (the caller re-draws).
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..numbers.rational import Q

__all__ = ["FAMILIES", "Family", "register_family", "t_tower_vertices"]

Genes = tuple[tuple[str, Any], ...]
Built = tuple[list[Any], int, int]


@dataclass(frozen=True)
class Family:
    """``draw(rng) -> genes``, ``build(genes) -> (vertices, s, t) | None``, ``mutate(genes,
    rng) -> genes`` (one gene moved by a small exact step)."""

    name: str
    draw: Callable[[random.Random], Genes]
    build: Callable[[Genes], Built | None]
    mutate: Callable[[Genes, random.Random], Genes]


FAMILIES: dict[str, Family] = {}

#: family name -> relative weight in the candidate stream of the corrected ratio claims
#: (``det-ratio-9-additive``, ``det-ratio-9-min-scale``); the two non-parametric names are
#: :mod:`.candidates`' own builders
CORRECTED_WEIGHTS: dict[str, int] = {"spike-funnel": 2, "zigzag": 1}


def register_family(family: Family, /, *, weight: int = 0) -> Family:
    """Make ``family`` buildable by name (a later one of the same name replaces it) and, with
    ``weight > 0``, drawn for the corrected claims with that relative weight.  Changing the
    weights changes those claims' candidate streams (a seed names other candidates)."""
    FAMILIES[family.name] = family
    if weight > 0:
        CORRECTED_WEIGHTS[family.name] = weight
    return family


def _set(genes: Genes, name: str, value: Any) -> Genes:
    return tuple((k, value if k == name else v) for k, v in genes)


# -- stacked T-junctions -------------------------------------------------------------------


def t_tower_vertices(k: int, *, stem: Any = 8, arm: Any = 8) -> Built:
    """``k`` T-junctions stacked up and to the left: a stem of width 2 and length ``stem``
    rises into a bar of height 2 with arms of length ``arm`` to both sides; the left arm's end
    carries the next stem; ``t`` is the left end of the last bar, ``s = (0, 0)`` the middle of
    the first stem's foot (index 0).  Every junction is a funnel the robot meets (both arms'
    ends are gaps, one hiding ``t``).  Returns ``(vertices, s, t)``, counter-clockwise."""
    if k < 1:
        raise ValueError("k >= 1")
    xl = [-1 - arm * j for j in range(k)]
    y = [(stem + 2) * j for j in range(k)]
    up: list[tuple[Any, Any]] = [(-1, 0), (0, 0)]
    for j in range(k):
        xr = xl[j] + 2
        if j == 0:
            up.append((xr, y[j]))
        up += [(xr, y[j] + stem), (xr + arm, y[j] + stem), (xr + arm, y[j] + stem + 2)]
        if j < k - 1:
            up.append((xl[j + 1] + 2, y[j] + stem + 2))  # the next stem's right side
    end = xl[-1] - arm
    top = y[-1] + stem
    up += [(end, top + 2), (end, top + 1), (end, top)]
    t_index = len(up) - 2
    down: list[tuple[Any, Any]] = []
    for j in range(k - 1, 0, -1):
        down += [(xl[j], y[j] + stem), (xl[j], y[j - 1] + stem)]
    down.append((xl[0], y[0] + stem))
    V = up[1:] + down + [up[0]]  # s = (0, 0) first
    return [(Q(a), Q(b)) for a, b in V], 0, t_index - 1


def _tower_draw(rng: random.Random) -> Genes:
    # arms of at least 4: a unit far above the arm's length makes the walk arrive at every
    # corner in turn, long and slow walks whose ratio stays near 1
    return (("k", rng.randint(1, 3)), ("stem", Q(rng.randint(2, 10))),
            ("arm", Q(rng.randint(4, 10))))


def _tower_build(genes: Genes) -> Built | None:
    g = dict(genes)
    if g["k"] < 1 or g["stem"] <= 0 or g["arm"] <= 1:
        return None
    return t_tower_vertices(g["k"], stem=g["stem"], arm=g["arm"])


def _tower_mutate(genes: Genes, rng: random.Random) -> Genes:
    g = dict(genes)
    name = rng.choice(("k", "stem", "arm"))
    if name == "k":
        return _set(genes, "k", max(1, min(6, g["k"] + rng.choice((-1, 1)))))
    return _set(genes, name, g[name] * rng.choice((Q(1, 2), Q(2, 3), Q(3, 2), Q(2))))


register_family(Family("t-tower", _tower_draw, _tower_build, _tower_mutate), weight=2)


# -- rising staircases (exactstreet.streets.families)
# ------------------------------------------------


def _stair_draw(rng: random.Random) -> Genes:
    rise = Q(rng.choice((1, 2)), 2)
    shrink = Q(rng.choice((2, 4, 10)))
    top = rise * shrink / (shrink - 1)  # above every nose however many steps
    tread = Q(rng.randint(2, 6))
    ay = top + Q(rng.randint(1, 4), rng.choice((2, 4)))
    ax = Q(rng.randint(-8 * 2, 2 * int(tread) - 1), 2)  # left of the first nose
    # ``low``: the mouth just above the top nose (``mouth_y`` is then ignored): walking
    # toward it the robot stays below the noses, so a funnel can reach the next nose in its
    # third stage (proofs/claims/det-ratio-9.md, "The restart variant")
    return (("steps", rng.randint(2, 8)), ("tread", tread), ("rise", rise), ("shrink", shrink),
            ("mouth_x", ax), ("mouth_y", ay), ("low", rng.random() < 0.5),
            ("pocket", Q(rng.randint(1, 3))), ("height", ay + Q(rng.randint(1, 4))),
            ("side", rng.choice(("right", "left"))))


def _stair_build(genes: Genes) -> Built | None:
    from ..streets.families import staircase

    g = dict(genes)
    ay = g["mouth_y"]
    if g.get("low") and g["shrink"] > 1 and g["steps"] >= 1:
        r = g["rise"] / g["shrink"] ** (g["steps"] - 1)  # the last rise
        ay = sum((g["rise"] / g["shrink"] ** i for i in range(g["steps"])), Q(0)) + r / 100
    try:
        b = staircase(g["steps"], tread=g["tread"], rise=g["rise"], shrink=g["shrink"],
                      mouth=(g["mouth_x"], ay), pocket=g["pocket"],
                      height=max(g["height"], ay + 1), side=g["side"])
    except ValueError:  # genes outside the family's range: no street
        return None
    return list(b.vertices), b.s, b.t


def _stair_mutate(genes: Genes, rng: random.Random) -> Genes:
    g = dict(genes)
    name = rng.choice(("steps", "tread", "mouth_x", "mouth_y", "low", "pocket", "height",
                       "shrink"))
    if name == "low":
        return _set(genes, name, not g.get("low", False))
    if name == "steps":
        return _set(genes, name, max(1, min(8, g[name] + rng.choice((-1, 1)))))
    if name == "mouth_x":
        return _set(genes, name, g[name] + rng.choice((Q(-1), Q(-1, 2), Q(1, 2), Q(1))))
    if name == "shrink":
        return _set(genes, name, max(Q(3, 2), g[name] * rng.choice((Q(1, 2), Q(2)))))
    step = rng.choice((Q(1, 2), Q(2, 3), Q(3, 2), Q(2)))
    return _set(genes, name, g[name] * step)


register_family(Family("staircase", _stair_draw, _stair_build, _stair_mutate), weight=3)


def _restart_stair_draw(rng: random.Random) -> Genes:
    """The staircase near the restart variant's counterexample (proofs/claims/det-ratio-9.md,
    "The restart variant"): the mouth low (just above the top nose) and 3 to 8 units left of
    ``s``, treads of 2 to 4, steep shrinking (8 to 20): at unit 1 a funnel walks 1u toward the
    next nose, 3u toward the mouth without an event, and reaches the nose in its third stage.
    The genes are the staircase's, so the climb moves them the same way."""
    rise, shrink = Q(1, 2), Q(rng.choice((8, 10, 20)))
    ay = rise * shrink / (shrink - 1) + 1  # ignored while ``low``; used if the climb flips it
    return (("steps", rng.randint(3, 8)), ("tread", Q(rng.randint(4, 8), 2)), ("rise", rise),
            ("shrink", shrink), ("mouth_x", Q(rng.randint(-16, -6), 2)), ("mouth_y", ay),
            ("low", True), ("pocket", Q(rng.randint(1, 3))), ("height", ay + 1),
            ("side", rng.choice(("right", "left"))))


register_family(Family("restart-staircase", _restart_stair_draw, _stair_build, _stair_mutate),
                weight=2)
