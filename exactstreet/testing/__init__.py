"""Hypothesis strategies for streets, non-streets and simple polygons, valid by construction.

Based on: the strategies modules of Hypothesis and of lycantropos/hypothesis_geometry (a public
module with ``__all__``, arguments validated before a strategy is built, polygons valid *by
construction* so that shrinking never leaves the valid set); docs/design.md section 2.2 (streets);
STYLE.md item 7 (aim at degeneracies on purpose).

Every coordinate is an exact integer or rational: no float, no trigonometry.  Each strategy yields
a :class:`StreetInstance` (vertices in input order, ``s`` and ``t`` as input indices).  The
families and why each is what it claims to be:

``corridors``
    A self-avoiding walk on the integer lattice, thickened to a corridor of half-width 1/4
    (scaled by 4: integer walls).  Every wall point sees the opposite wall, across the corridor
    or inside the square around a walk vertex, so with ``s`` at a start corner and ``t`` at an end
    corner the chains are mutually weakly visible: a street.
``zigzag_funnels``
    A path monotone in ``x`` and ``y`` with alternately flat and steep integer steps, thickened
    by the Minkowski sum with an anti-diagonal segment.  Monotonicity makes the boundary
    injective (simple); the anti-diagonal cross-sections make it a street; the alternating turns
    put reflex vertices alternately on the two walls (funnels).
``spirals``
    A lattice walk that always turns the same way, thickened like a corridor; ``s`` at the outer
    end and ``t`` at the centre, or the reverse.
``rooms_with_pockets``
    A rectangle with *histogram* pockets on the bottom and top walls (every pocket point sees
    straight across to the opposite wall) and at most one rectangular pocket on each side wall;
    ``s`` on the left side (a corner or a mouth vertex of the left pocket), ``t`` on the right side.
``random_streets``
    Star-shaped polygons (integer directions scaled by rational radii, the four axis directions
    always present so every angular gap is at most pi/2) and x-monotone polygons (upper chain
    above ``y = 0``, lower below), with ``(s, t)`` drawn from
    :func:`exactstreet.streets.street.street_pairs`; when there is none, the convex hull of the
    vertices (every pair of a convex polygon is a street).
``non_streets``
    A room with an L-shaped pocket whose far end cannot see out of its shaft; a corridor with a
    turn and ``s``, ``t`` on the same end cap; a random polygon with a pair that is no street.
``degenerate_streets``
    Rooms on a coarse grid with mirrored pockets (rays from mouth vertices pass exactly through
    vertices on the far wall and along the wall line through the other mouth vertex), ``s``/``t``
    at reflex mouth vertices; regular staircases (reflex vertices on one line); any street with
    straight-angle vertices inserted on its edges.

Every instance goes through one *presentation* step: an invertible integer linear map (identity
first), a rational scale and translation, a cyclic shift of the vertex list and an optional
reversal.  These preserve simplicity, visibility (affine maps map segments to segments) and hence
street-ness and every degeneracy, while exercising clockwise input and ``"p/q"`` coordinates.

The builders themselves (the geometry, the presentation step, the deterministic
:func:`zigzag_street`, :func:`spiral_street`, :func:`comb_street` and :class:`StreetInstance`)
are in :mod:`exactstreet.streets.builders`, which needs no hypothesis; they are re-exported here.
This module is for tests only: hypothesis is in the ``test`` extra, and no production module imports
this one (``tests/test_layers.py``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from ..geometry.kernel import Point
from ..geometry.polygon import Polygon
from ..numbers.rational import Q
from ..streets.builders import (
    MATRICES,
    Pocket,
    StreetInstance,
    comb_street,
    convex_hull,
    corner_indices,
    insert_flat,
    instance_from_json,
    instance_to_json,
    lattice_walk,
    mirror_pockets,
    monotone_polygon,
    reorder,
    room_polygon,
    spiral_street,
    star_polygon,
    thicken_lattice,
    thicken_monotone,
    transform,
    zigzag_street,
)
from ..streets.street import street_pairs

__all__ = [
    "StreetInstance",
    "comb_street",
    "corridors",
    "degenerate_streets",
    "instance_from_json",
    "instance_to_json",
    "monotone_polygon",
    "non_streets",
    "random_streets",
    "rooms_with_pockets",
    "simple_polygons",
    "spiral_street",
    "spirals",
    "star_polygon",
    "streets",
    "thicken_monotone",
    "with_flat_vertices",
    "zigzag_funnels",
    "zigzag_street",
]


# -- argument validation -----------------------------------------------------------------


def _check_int(name: str, value: object, lo: int, hi: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidArgument(f"{name}={value!r} must be an integer")
    if value < lo or (hi is not None and value > hi):
        bound = f"between {lo} and {hi}" if hi is not None else f"at least {lo}"
        raise InvalidArgument(f"{name}={value!r} must be {bound}")
    return value


def _check_range(lo_name: str, lo: object, hi_name: str, hi: object, least: int) -> None:
    _check_int(lo_name, lo, least)
    _check_int(hi_name, hi, least)
    if lo > hi:  # type: ignore[operator]
        raise InvalidArgument(f"{lo_name}={lo!r} must not exceed {hi_name}={hi!r}")


@st.composite
def _present(draw: Any, V: Sequence[Point], s: int, t: int, family: str) -> StreetInstance:
    """Draw the presentation.  Shrinks toward: identity map, denominator 1, no translation, no
    shift, no reversal."""
    m = draw(st.sampled_from(MATRICES))
    den = draw(st.integers(1, 7))
    off = (draw(st.integers(-20, 20)), draw(st.integers(-20, 20)))
    shift = draw(st.integers(0, len(V) - 1))
    reverse = draw(st.booleans())
    W, s2, t2 = reorder(transform(V, m, den, off), s, t, shift, reverse)
    return StreetInstance(tuple(W), s2, t2, family)


# -- strategies: corridors, spirals, zigzags -------------------------------------------------


@st.composite
def _corridor(draw: Any, min_turns: int, max_turns: int, max_extra: int) -> StreetInstance:
    k = draw(st.integers(min_turns, max_turns))
    first = 1 + draw(st.integers(0, max_extra))
    turns = [(draw(st.booleans()), draw(st.integers(0, max_extra))) for _ in range(k)]
    V, m = thicken_lattice(lattice_walk(first, turns))
    s, t = corner_indices(m, draw(st.booleans()), draw(st.booleans()))
    return draw(_present(V, s, t, "corridor"))


def corridors(min_turns: int = 0, max_turns: int = 8, *, max_extra: int = 3
              ) -> st.SearchStrategy[StreetInstance]:
    """Corridors along self-avoiding lattice walks with ``min_turns..max_turns`` turns.

    ``2 * (turns + 2)`` vertices.  Each turn is left or right freely; a segment is as long as it
    must be to leave the walk's bounding extent (so U-turns make the walk wind outward) plus
    ``0..max_extra``.  ``s`` and ``t`` are corners of the two end caps.  The presentation step
    then applies an integer linear map (general edge directions) and rational scaling.

    Shrinks toward: fewer turns, shorter segments, right turns, ``s`` and ``t`` on the right
    wall, then the identity presentation.  The minimal example is a 4-vertex rectangle.

    Raises ``InvalidArgument`` unless ``0 <= min_turns <= max_turns`` and ``max_extra >= 0``.
    """
    _check_range("min_turns", min_turns, "max_turns", max_turns, 0)
    _check_int("max_extra", max_extra, 0)
    return _corridor(min_turns, max_turns, max_extra)


@st.composite
def _spiral(draw: Any, min_turns: int, max_turns: int, max_extra: int) -> StreetInstance:
    k = draw(st.integers(min_turns, max_turns))
    left = draw(st.booleans())
    extras = [draw(st.integers(0, max_extra)) for _ in range(k)]
    V, m = thicken_lattice(lattice_walk(1, [(not left, e) for e in extras]))
    outside_in = draw(st.booleans())
    a, b = corner_indices(m, draw(st.booleans()), draw(st.booleans()))
    s, t = (b, a) if outside_in else (a, b)
    return draw(_present(V, s, t, "spiral"))


def spirals(min_turns: int = 2, max_turns: int = 10, *, max_extra: int = 1
            ) -> st.SearchStrategy[StreetInstance]:
    """Square spiral corridors (every turn the same way), ``2 * (turns + 2)`` vertices.

    The walk starts at the centre; ``s`` is at the centre and ``t`` at the outer end, or the
    reverse.  Both are streets (a corridor).  Arm spacing is one lattice unit plus
    ``0..max_extra``.

    Shrinks toward: fewer turns, tight arms, counter-clockwise spiral, ``s`` at the centre, then the
    identity presentation.

    Raises ``InvalidArgument`` unless ``0 <= min_turns <= max_turns`` and ``max_extra >= 0``.
    """
    _check_range("min_turns", min_turns, "max_turns", max_turns, 0)
    _check_int("max_extra", max_extra, 0)
    return _spiral(min_turns, max_turns, max_extra)


@st.composite
def _zigzag(draw: Any, min_teeth: int, max_teeth: int, max_step: int) -> StreetInstance:
    k = draw(st.integers(min_teeth, max_teeth))
    steps: list[Point] = []
    for i in range(2 * k + 1):
        lo = draw(st.integers(0, max_step - 1))   # the short component
        hi = lo + 1 + draw(st.integers(0, max_step))  # the long one, strictly longer
        steps.append((hi, lo) if i % 2 == 0 else (lo, hi))
    a, b = 1 + draw(st.integers(0, 2)), 1 + draw(st.integers(0, 2))
    V, m = thicken_monotone(steps, a, b)
    # corners: D_0 = 0, U_0 = 2m+1, D_m = m, U_m = m+1
    s = draw(st.sampled_from((0, 2 * m + 1)))
    t = draw(st.sampled_from((m + 1, m)))
    return draw(_present(V, s, t, "zigzag"))


def zigzag_funnels(min_teeth: int = 1, max_teeth: int = 6, *, max_step: int = 4
                   ) -> st.SearchStrategy[StreetInstance]:
    """Zig-zag corridors whose turns alternate left and right: funnels, with the target hidden
    alternately behind the left and the right wall.  ``4 * teeth + 4`` vertices.

    Steps alternate flat ``(h, v)`` and steep ``(v, h)`` with ``h > v >= 0`` (integer, general
    directions), so consecutive cross products alternate in sign.

    Shrinks toward: fewer teeth, axis-parallel unit steps, the thinnest corridor, ``s`` and ``t``
    at the first listed corners, then the identity presentation.

    Raises ``InvalidArgument`` unless ``0 <= min_teeth <= max_teeth`` and ``max_step >= 1``.
    """
    _check_range("min_teeth", min_teeth, "max_teeth", max_teeth, 0)
    _check_int("max_step", max_step, 1)
    return _zigzag(min_teeth, max_teeth, max_step)


# -- strategies: rooms -----------------------------------------------------------------------


def _draw_pockets(draw: Any, count: int, max_floor: int, grid: int, max_depth: int
                  ) -> tuple[list[Pocket], int]:
    """Histogram pockets from ``x = 0`` rightward; returns them and the x after the last gap."""
    x = 0
    out = []
    for _ in range(count):
        x += grid * (1 + draw(st.integers(0, 2)))
        k = draw(st.integers(1, max_floor))
        width = grid * (1 + draw(st.integers(0, k + 1)))
        a, b = x, x + width
        # floor x-coordinates: non-decreasing in [a, b], at most the two ends repeated
        inner = sorted({a + draw(st.integers(0, width)) for _ in range(k)})
        floor = tuple((fx, -grid * (1 + draw(st.integers(0, max_depth - 1)))) for fx in inner)
        out.append(Pocket(a, b, floor))
        x = b
    return out, x + grid


def _draw_side(draw: Any, present: bool, grid: int) -> tuple[tuple[int, int, int] | None, int]:
    if not present:
        return None, grid
    c = grid * (1 + draw(st.integers(0, 2)))
    e = c + grid * (1 + draw(st.integers(0, 2)))
    return (c, e, grid * (1 + draw(st.integers(0, 2)))), e + grid


@st.composite
def _room_strategy(draw: Any, max_pockets: int, max_floor: int, grid: int, mirrored: bool,
                   family: str) -> StreetInstance:
    # a mirrored room has a bottom notch: its mouth is the degeneracy it exists for
    nb = draw(st.integers(1 if mirrored else 0, max(max_pockets, 1 if mirrored else 0)))
    bottom, wb = _draw_pockets(draw, nb, max_floor, grid, 3)
    if mirrored:
        top, wt = [], 0
    else:
        top, wt = _draw_pockets(draw, draw(st.integers(0, max_pockets)), max_floor, grid, 3)
    left, hl = _draw_side(draw, draw(st.booleans()), grid)
    right, hr = _draw_side(draw, draw(st.booleans()), grid)
    width = max(wb, wt, grid) + grid * draw(st.integers(0, 2))
    height = max(hl, hr) + grid * draw(st.integers(0, 2))
    if mirrored:  # the top pockets are the bottom ones reflected in y = height / 2
        top = mirror_pockets(bottom, width)
    V, s, t = room_polygon(width, height, bottom, top, left, right, draw(st.integers(0, 5)))
    return draw(_present(V, s, t, family))


def rooms_with_pockets(max_pockets: int = 2, *, max_floor: int = 2
                       ) -> st.SearchStrategy[StreetInstance]:
    """Rectangular rooms with histogram notches on the bottom and top walls (up to
    ``max_pockets`` each, ``max_floor`` floor vertices each) and optional rectangular notches on
    the side walls.  At most ``4 + 2 * max_pockets * (max_floor + 2) + 8`` vertices.

    Every notch point sees straight across to the opposite wall, so these are streets; the mouths
    lie exactly on the wall line.

    Shrinks toward: no notches (a rectangle), narrow shallow notches, no side notches, ``s`` and
    ``t`` at the bottom corners, then the identity presentation.

    Raises ``InvalidArgument`` unless ``max_pockets >= 0`` and ``max_floor >= 1``.
    """
    _check_int("max_pockets", max_pockets, 0)
    _check_int("max_floor", max_floor, 1)
    return _room_strategy(max_pockets, max_floor, 1, False, "room")


# -- strategies: random polygons and their street pairs --------------------------------------


@st.composite
def _star_vertices(draw: Any, max_vertices: int) -> list[Point]:
    k = draw(st.integers(0, max_vertices - 4))
    dirs = [(draw(st.integers(-6, 6)), draw(st.integers(-6, 6))) for _ in range(k)]
    radii = [Q(draw(st.integers(1, 12)), draw(st.integers(1, 3))) for _ in range(len(dirs) + 4)]
    return star_polygon(dirs, radii)


@st.composite
def _monotone_vertices(draw: Any, max_vertices: int) -> list[Point]:
    k = draw(st.integers(1, max_vertices - 2))
    gaps = [1 + draw(st.integers(0, 3)) for _ in range(k)]
    heights = [(draw(st.booleans()), 1 + draw(st.integers(0, 8))) for _ in range(k)]
    return monotone_polygon(gaps, heights)


def _random_polygon(max_vertices: int) -> st.SearchStrategy[tuple[str, list[Point]]]:
    mono = _monotone_vertices(max_vertices).map(lambda V: ("monotone", V))
    if max_vertices < 4:
        return mono
    return st.one_of(mono, _star_vertices(max_vertices).map(lambda V: ("star", V)))


@st.composite
def _random_street(draw: Any, max_vertices: int) -> StreetInstance:
    kind, V = draw(_random_polygon(max_vertices))
    P = Polygon.from_points(V)
    pairs = [(P.input_index(a), P.input_index(b)) for a, b in street_pairs(P)]
    if pairs:
        s, t = pairs[draw(st.integers(0, len(pairs) - 1))]
        return draw(_present(V, s, t, f"random-{kind}"))
    H = convex_hull(V)
    s = draw(st.integers(0, len(H) - 1))
    t = (s + 1 + draw(st.integers(0, len(H) - 2))) % len(H)
    return draw(_present(H, s, t, f"random-{kind}-hull"))


def random_streets(max_vertices: int = 20) -> st.SearchStrategy[StreetInstance]:
    """Random star-shaped and x-monotone polygons (at most ``max_vertices``) with ``(s, t)``
    drawn among the pairs that make a street (:func:`exactstreet.streets.street.street_pairs`), or,
    when no pair does, the convex hull of the vertices with any pair.

    Note that these are streets by the decision procedure, not by an independent construction:
    use the other families to test the decision itself.

    Shrinks toward: monotone before star, fewer vertices, small coordinates, the first street
    pair, then the identity presentation.

    Raises ``InvalidArgument`` unless ``max_vertices >= 3``.
    """
    _check_int("max_vertices", max_vertices, 3)
    return _random_street(max_vertices)


def simple_polygons(max_vertices: int = 30) -> st.SearchStrategy[tuple[tuple[Any, Any], ...]]:
    """Vertex tuples (input order, either orientation) of simple polygons with at most
    ``max_vertices`` vertices: x-monotone, star-shaped, corridors, spirals and rooms.

    Shrinks toward: x-monotone triangles, then the other families in that order.

    Raises ``InvalidArgument`` unless ``max_vertices >= 3``.
    """
    _check_int("max_vertices", max_vertices, 3)
    rand = _random_polygon(max_vertices).flatmap(lambda kv: _present(kv[1], 0, 1, kv[0]))
    parts: list[st.SearchStrategy[StreetInstance]] = [rand]
    turns = max_vertices // 2 - 2
    if turns >= 0:
        parts.append(corridors(0, min(turns, 12)))
        parts.append(spirals(0, min(turns, 12)))
    pockets = (max_vertices - 12) // 8
    if pockets >= 0:
        parts.append(rooms_with_pockets(min(pockets, 3), max_floor=2))
    return st.one_of(parts).map(lambda inst: inst.vertices)


# -- strategies: non-streets ------------------------------------------------------------------


@st.composite
def _l_pocket_room(draw: Any, max_pockets: int) -> StreetInstance:
    """A room whose bottom wall holds one L-shaped pocket: a shaft ``[a, a + c]`` down to depth
    ``D``, then an arm of height ``h`` running ``e`` beyond the shaft under the floor.

    Why its far end sees nothing outside: a segment from the far end to the room must pass
    below the reflex corner ``(a + c, h - D)``, hence rise at most ``h / e`` per unit, and then
    climb ``D - h`` inside the shaft of width ``c``; ``(D - h) e > c h`` forbids it.
    """
    c = 1 + draw(st.integers(0, 2))
    h = 1 + draw(st.integers(0, 2))
    e = 1 + draw(st.integers(0, 3))
    shaft = c * h + 1 + draw(st.integers(0, 2))  # D - h, with (D - h) * e > c * h
    depth = shaft + h
    before, x = _draw_pockets(draw, draw(st.integers(0, max_pockets)), 1, 1, 3)
    a = x
    bend_right = draw(st.booleans())
    if bend_right:
        pts = [(a, 0), (a, -depth), (a + c + e, -depth), (a + c + e, h - depth),
               (a + c, h - depth), (a + c, 0)]
        end = a + c + e
    else:  # the arm runs left under the floor: move the shaft right to make room
        a += e
        pts = [(a, 0), (a, h - depth), (a - e, h - depth), (a - e, -depth), (a + c, -depth),
               (a + c, 0)]
        end = a + c
    after, x2 = _draw_pockets(draw, draw(st.integers(0, max_pockets)), 1, 1, 3)
    after = [Pocket(p.a + end, p.b + end, tuple((fx + end, fy) for fx, fy in p.floor))
             for p in after]
    width = end + x2 + draw(st.integers(0, 2))
    top, wt = _draw_pockets(draw, draw(st.integers(0, max_pockets)), 2, 1, 3)
    width = max(width, wt)
    height = 1 + draw(st.integers(0, 4))
    bottom = [*before, Pocket(a, a + c, ()), *after]
    V, s, t = room_polygon(width, height, bottom, top, None, None, draw(st.integers(0, 3)))
    # splice the L shape in place of the placeholder pocket (its two mouth vertices)
    k = V.index((a, 0))
    V[k:k + 2] = pts
    shift = len(pts) - 2
    s, t = (i + shift if i > k else i for i in (s, t))
    return draw(_present(V, s, t, "non-street:l-pocket"))


@st.composite
def _same_cap_corridor(draw: Any, max_turns: int) -> StreetInstance:
    """A corridor with at least one turn and ``s``, ``t`` at the two corners of one end cap: one
    chain is the cap alone, and the far cap cannot see it round the first turn."""
    k = draw(st.integers(1, max_turns))
    turns = [(draw(st.booleans()), draw(st.integers(0, 2))) for _ in range(k)]
    V, m = thicken_lattice(lattice_walk(1 + draw(st.integers(0, 2)), turns))
    if draw(st.booleans()):
        s, t = 0, 2 * m + 1     # start cap
    else:
        s, t = m, m + 1         # end cap
    if draw(st.booleans()):
        s, t = t, s
    return draw(_present(V, s, t, "non-street:same-cap"))


@st.composite
def _random_non_street(draw: Any, max_vertices: int) -> StreetInstance:
    kind, V = draw(_random_polygon(max_vertices))
    P = Polygon.from_points(V)
    good = {(P.input_index(a), P.input_index(b)) for a, b in street_pairs(P)}
    n = len(V)
    bad = [(s, t) for s in range(n) for t in range(n) if s != t and (s, t) not in good]
    if not bad:
        return draw(_l_pocket_room(0))
    s, t = bad[draw(st.integers(0, len(bad) - 1))]
    return draw(_present(V, s, t, f"non-street:random-{kind}"))


def non_streets(*, max_pockets: int = 1, max_turns: int = 4, max_vertices: int = 16
                ) -> st.SearchStrategy[StreetInstance]:
    """Simple polygons with ``s``, ``t`` that are *not* streets.

    Families: a room with an L-shaped pocket hidden from the opposite wall (with up to
    ``max_pockets`` visible notches around it); a corridor with ``1..max_turns`` turns and ``s``,
    ``t`` on the same cap; a random polygon (``<= max_vertices``) with a pair the street decision
    rejects (falls back to the L-pocket room when every pair is a street).

    Shrinks toward: fewer vertices within each family (the L-pocket room with its smallest
    pocket and no other notch; a corridor with one turn; a random triangle-like polygon), and
    toward the families in that order when the property allows; in practice the minimal example
    is often the 6-vertex same-cap corridor, which is smaller than any L-pocket room.

    Raises ``InvalidArgument`` unless ``max_pockets >= 0``, ``max_turns >= 1`` and
    ``max_vertices >= 3``.
    """
    _check_int("max_pockets", max_pockets, 0)
    _check_int("max_turns", max_turns, 1)
    _check_int("max_vertices", max_vertices, 3)
    return st.one_of(_l_pocket_room(max_pockets), _same_cap_corridor(max_turns),
                     _random_non_street(max_vertices))


# -- strategies: degenerate streets -----------------------------------------------------------


@st.composite
def _with_flat(draw: Any, base: st.SearchStrategy[StreetInstance], max_inserted: int
               ) -> StreetInstance:
    inst = draw(base)
    count = draw(st.integers(1, max_inserted))
    edges = []
    for _ in range(count):
        den = draw(st.sampled_from((2, 3, 4, 5)))
        edges.append((draw(st.integers(0, inst.n - 1)), draw(st.integers(1, den - 1)), den))
    return insert_flat(inst, edges)


def with_flat_vertices(base: st.SearchStrategy[StreetInstance], *, max_inserted: int = 4
                       ) -> st.SearchStrategy[StreetInstance]:
    """Instances of ``base`` with ``1..max_inserted`` straight-angle vertices inserted on edges
    at the rational fractions 1/2, 1/3, ..., 4/5 (repeats on one edge merge).  The polygon as a
    point set, ``s`` and ``t`` are unchanged, so street-ness and simplicity are too.

    Shrinks toward: the shrunk ``base`` instance, one midpoint on edge 0.

    Raises ``InvalidArgument`` unless ``base`` is a strategy and ``max_inserted >= 1``.
    """
    if not isinstance(base, st.SearchStrategy):
        raise InvalidArgument(f"base={base!r} must be a strategy of StreetInstance")
    _check_int("max_inserted", max_inserted, 1)
    return _with_flat(base, max_inserted)


@st.composite
def _regular_staircase(draw: Any) -> StreetInstance:
    """Equal steps, at least two teeth: the reflex vertices of one wall lie on one line with the
    far corner of that wall."""
    k = 2 + draw(st.integers(0, 3))
    h, v = 1 + draw(st.integers(0, 3)), 1 + draw(st.integers(0, 3))
    steps = [(h, 0) if i % 2 == 0 else (0, v) for i in range(2 * k + 1)]
    a = 1 + draw(st.integers(0, 1))
    V, m = thicken_monotone(steps, a, a)
    return draw(_present(V, draw(st.sampled_from((0, 2 * m + 1))),
                         draw(st.sampled_from((m + 1, m))), "degenerate-staircase"))


@st.composite
def _reflex_endpoint_room(draw: Any, max_pockets: int) -> StreetInstance:
    """Mirrored room on a coarse grid with both side pockets, ``s`` and ``t`` at reflex mouth
    vertices."""
    grid = draw(st.sampled_from((2, 3)))
    nb = draw(st.integers(0, max_pockets))
    bottom, wb = _draw_pockets(draw, nb, 1, grid, 2)
    left, hl = _draw_side(draw, True, grid)
    right, hr = _draw_side(draw, True, grid)
    width, height = max(wb, 2 * grid), max(hl, hr)
    V, s, t = room_polygon(width, height, bottom, mirror_pockets(bottom, width), left, right,
                    draw(st.integers(0, 3)))
    return draw(_present(V, s, t, "degenerate-room"))


def degenerate_streets(*, max_pockets: int = 2) -> st.SearchStrategy[StreetInstance]:
    """Streets rich in degeneracies, each by construction:

    * rooms on a coarse grid whose top notches mirror the bottom ones, so the extension of a
      notch wall beyond its mouth vertex hits a vertex of the opposite notch exactly, and the
      extension of the wall line runs along the mouth to the other mouth vertex (reflex vertices
      on one line with others); ``s``, ``t`` at reflex mouth vertices of side notches;
    * regular staircases (all reflex vertices of a wall collinear);
    * any street of the other families with 1 to 4 straight-angle vertices inserted on edges at
      rational fractions (the point set is unchanged, so it stays a street).

    Shrinks toward: fewer notches and teeth, the identity presentation, and the branches in the
    order listed (reflex-endpoint rooms, mirrored rooms, staircases, flat vertices in small
    corridors); in practice a 12-vertex two-tooth staircase or a mirrored room with one notch.

    Raises ``InvalidArgument`` unless ``max_pockets >= 0``.
    """
    _check_int("max_pockets", max_pockets, 0)
    mirrored = st.integers(2, 3).flatmap(
        lambda g: _room_strategy(max_pockets, 1, g, True, "degenerate-room"))
    return st.one_of(
        _reflex_endpoint_room(max_pockets),
        mirrored,
        _regular_staircase(),
        with_flat_vertices(st.one_of(corridors(0, 4), rooms_with_pockets(1),
                                     zigzag_funnels(1, 3), spirals(2, 5))),
    )


def streets(*, max_vertices: int = 20) -> st.SearchStrategy[StreetInstance]:
    """Any street family: corridors, rooms, zig-zags, spirals, degenerate ones, random ones
    (``max_vertices`` bounds the random ones only).

    Shrinks toward: a straight corridor (a rectangle), then the families in the order listed
    (a property that a rectangle fails usually ends in a small corridor, zig-zag or staircase of
    at most 12 vertices).

    Raises ``InvalidArgument`` unless ``max_vertices >= 3``.
    """
    _check_int("max_vertices", max_vertices, 3)
    return st.one_of(corridors(), rooms_with_pockets(), zigzag_funnels(), spirals(),
                     degenerate_streets(), random_streets(max_vertices))


# -- the staircase family (exactstreet.streets.families; the arrival rule)
# ----------------------------


@st.composite
def _staircase(draw: Any, max_steps: int, side: str | None) -> StreetInstance:
    from ..streets.families import staircase

    steps = draw(st.integers(1, max_steps))
    shrink = draw(st.sampled_from([2, 10, 100]))
    rise = Q(1, draw(st.sampled_from([2, 3, 4])))
    top = sum((rise / Q(shrink) ** i for i in range(steps)), Q(0))
    mouth = (Q(draw(st.integers(-4, 2)), 2), top + Q(draw(st.integers(1, 6)), 4))
    b = staircase(steps, tread=draw(st.sampled_from([2, 3, 4])), rise=rise, shrink=shrink,
                  mouth=mouth, pocket=draw(st.integers(1, 4)), height=mouth[1] + 4,
                  side=side if side is not None else draw(st.sampled_from(["right", "left"])))
    return StreetInstance(b.vertices, b.s, b.t, b.family)


def staircases(max_steps: int = 5, *, side: str | None = None
               ) -> st.SearchStrategy[StreetInstance]:
    """Rising staircases with shrinking rises on the ``g_r`` side (``side="right"``), their
    mirrors on the ``g_l`` side (``"left"``), or either (``None``): the pure builder
    :func:`exactstreet.streets.families.staircase` with drawn steps, tread, rises, mouth and pocket.
    Each next nose shows only as a split at the reached nose, which is where the arrival rule
    (docs/policies.md) matters.  Shrinks toward one step."""
    return _staircase(max_steps, side)
