"""Street builders: pure functions that build valid streets and polygons from integers.

Shared by the search (:mod:`exactstreet.search.candidates`), the benchmarks and the hypothesis
strategies of :mod:`exactstreet.testing` (the test extra), which draw these builders'
arguments.  Nothing here imports hypothesis: the search runs without the test extra.

Every coordinate is an exact integer or rational: no float, no trigonometry.  Each builder's
docstring says why its output is simple (and a street, where it claims one); the families built
from them are described in :mod:`exactstreet.testing`.

* :class:`StreetInstance`, :func:`instance_to_json`, :func:`instance_from_json`: a polygon with
  ``s``, ``t`` as a user gives it, and its file form.
* :func:`thicken_monotone`, :func:`star_polygon`, :func:`monotone_polygon` and the lattice
  corridors and rooms behind the strategies (``lattice_walk``, ``thicken_lattice``,
  ``room_polygon``): the geometry of the families.
* ``transform``, ``reorder``: the *presentation* step (an invertible integer linear map, a
  rational scale and translation, a cyclic shift, a reversal), which preserves simplicity,
  visibility and so street-ness; ``insert_flat`` adds straight-angle vertices.
* Deterministic builders for benchmarks: :func:`zigzag_street` (``4k + 2`` vertices),
  :func:`spiral_street` (``2k + 4``), :func:`comb_street` (``8k + 4``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..geometry.kernel import Point, cross
from ..geometry.polygon import Polygon
from ..numbers.rational import Q, parse_rational, rational_to_str
from .street import Street

__all__ = [
    "StreetInstance",
    "comb_street",
    "instance_from_json",
    "instance_to_json",
    "monotone_polygon",
    "spiral_street",
    "square_star",
    "star_polygon",
    "thicken_monotone",
    "zigzag_street",
]


# -- the instance type ---------------------------------------------------------------------


@dataclass(frozen=True)
class StreetInstance:
    """A polygon with two vertices, as a user would give it: input order (either orientation),
    input indices, every coordinate a rational of type :data:`~exactstreet.numbers.rational.Q`.

    ``family`` names the construction (``"corridor"``, ``"room"``, ``"non-street:l-pocket"``,
    ...); it is a label for reports, not part of the geometry.
    """

    vertices: tuple[tuple[Any, Any], ...]
    s: int
    t: int
    family: str

    @property
    def n(self) -> int:
        return len(self.vertices)

    def polygon(self) -> Polygon:
        """The validated polygon (raises if the construction were wrong)."""
        return Polygon.from_points(self.vertices)

    def street(self) -> Street:
        """The :class:`~exactstreet.streets.street.Street` ``(P, s, t)`` (validated)."""
        return Street.from_input(self.polygon(), self.s, self.t)


def _json_number(q: Any) -> int | str:
    q = Q(q)
    return int(q.numerator) if q.denominator == 1 else rational_to_str(q)


def instance_to_json(inst: StreetInstance, /) -> dict[str, Any]:
    """The exactstreet file format: ``{"vertices": [[x, y], ...], "s": i, "t": j}``.

    Integral coordinates are JSON integers, others ``"p/q"`` strings, so nothing is rounded.

    >>> instance_to_json(StreetInstance(((0, 0), (Q(1, 2), 0), (0, 1)), 0, 2, "demo"))
    {'vertices': [[0, 0], ['1/2', 0], [0, 1]], 's': 0, 't': 2}
    """
    return {
        "vertices": [[_json_number(x), _json_number(y)] for x, y in inst.vertices],
        "s": inst.s,
        "t": inst.t,
    }


def instance_from_json(data: dict[str, Any], /, family: str = "json") -> StreetInstance:
    """Inverse of :func:`instance_to_json` (numbers read exactly by ``parse_rational``)."""
    verts = tuple(
        (parse_rational(x, f"vertices[{k}][0]"), parse_rational(y, f"vertices[{k}][1]"))
        for k, (x, y) in enumerate(data["vertices"])
    )
    return StreetInstance(verts, int(data["s"]), int(data["t"]), family)


# -- pure builders (shared by the strategies and the deterministic functions) ------------------

_DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # counter-clockwise order: a left turn is +1


def lattice_walk(first_len: int, turns: Sequence[tuple[bool, int]]) -> list[Point]:
    """The turning points of a self-avoiding lattice walk, starting at the origin going ``+x``.

    Invariant: the current end is the *unique* extreme point of the walk in the current
    direction.  A perpendicular segment from it therefore meets the walk only at its start, and
    making it longer than the walk's extent in the new direction restores the invariant.  So any
    sequence of ``(left, extra)`` turns gives a self-avoiding walk (``extra >= 0`` lengthens the
    segment beyond its minimum); non-adjacent unit steps are at L-infinity distance >= 1.
    """
    pts: list[Point] = [(0, 0), (first_len, 0)]
    d = 0
    for left, extra in turns:
        d = (d + (1 if left else 3)) % 4
        dx, dy = _DIRS[d]
        cx, cy = pts[-1]
        extent = max((px - cx) * dx + (py - cy) * dy for px, py in pts)
        length = max(extent, 0) + 1 + extra
        pts.append((cx + length * dx, cy + length * dy))
    return pts


def thicken_lattice(path: Sequence[Point], scale: int = 4, w: int = 1
                     ) -> tuple[list[Point], int]:
    """Counter-clockwise walls of the walk ``path`` scaled by ``scale``, half-width ``w``.

    Returns the vertices ``[R_0, ..., R_m, L_m, ..., L_0]`` (right wall forward, left wall back)
    and ``m``.  Needs ``2w < scale`` (arms stay apart) and perpendicular consecutive segments.
    Wall corner ``i`` is ``P_i +- w (n_{i-1} + n_i)`` with ``n`` the unit left normals.
    """
    P = [(scale * x, scale * y) for x, y in path]
    m = len(P) - 1
    normals = []
    for i in range(m):
        dx, dy = P[i + 1][0] - P[i][0], P[i + 1][1] - P[i][1]
        ux, uy = (dx > 0) - (dx < 0), (dy > 0) - (dy < 0)
        normals.append((-uy, ux))
    left: list[Point] = []
    right: list[Point] = []
    for i in range(m + 1):
        if i == 0:
            ox, oy = normals[0]
        elif i == m:
            ox, oy = normals[m - 1]
        else:
            ox, oy = normals[i - 1][0] + normals[i][0], normals[i - 1][1] + normals[i][1]
        left.append((P[i][0] + w * ox, P[i][1] + w * oy))
        right.append((P[i][0] - w * ox, P[i][1] - w * oy))
    return right + left[::-1], m


def corner_indices(m: int, s_left: bool, t_left: bool) -> tuple[int, int]:
    """Indices of a start corner and an end corner in ``[R_0..R_m, L_m..L_0]``."""
    s = 2 * m + 1 if s_left else 0
    t = m + 1 if t_left else m
    return s, t


def thicken_monotone(steps: Sequence[Point], a: int, b: int) -> tuple[list[Point], int]:
    """Walls of the monotone path with integer ``steps`` (each in the closed first quadrant,
    non-zero) thickened by the segment from ``(-a, b)`` to ``(a, -b)`` (``a, b > 0``).

    Returns ``[D_0, ..., D_m, U_m, ..., U_0]`` (lower wall forward, upper wall back) and ``m``.
    Simple: a boundary point is ``q + lam (-a, b)`` with ``q`` on the path, and two path points
    never differ by an anti-diagonal vector.  Street: each cross-section ``q + [-1, 1] (-a, b)``
    lies inside.
    """
    P = [(0, 0)]
    for dx, dy in steps:
        P.append((P[-1][0] + dx, P[-1][1] + dy))
    lower = [(x + a, y - b) for x, y in P]
    upper = [(x - a, y + b) for x, y in P]
    return lower + upper[::-1], len(P) - 1


@dataclass(frozen=True)
class Pocket:
    """A histogram pocket under the wall ``y = 0``: mouth ``[a, b]``, floor points below."""

    a: int
    b: int
    floor: tuple[Point, ...]  # x non-decreasing in [a, b], strictly inside except the ends; y < 0

    def vertices(self) -> list[Point]:
        return [(self.a, 0), *self.floor, (self.b, 0)]


def mirror_pockets(bottom: Sequence[Pocket], width: int) -> list[Pocket]:
    """Top-wall pockets (in the rotated frame of :func:`room_polygon`) that lie exactly above the
    bottom ones, reflected."""
    return [Pocket(width - p.b, width - p.a, tuple((width - x, y) for x, y in reversed(p.floor)))
            for p in reversed(bottom)]


def room_polygon(width: int, height: int, bottom: Sequence[Pocket], top: Sequence[Pocket],
          left: tuple[int, int, int] | None, right: tuple[int, int, int] | None,
          pick: int) -> tuple[list[Point], int, int]:
    """A ``width x height`` room with pockets, counter-clockwise, and ``s``, ``t`` indices.

    ``bottom`` pockets hang below ``y = 0``; ``top`` pockets are given in the same frame and
    rotated by 180 degrees onto the top wall.  A side pocket ``(c, e, depth)`` is the rectangle
    ``[-depth, 0] x [c, e]`` on the left wall (mirrored on the right), ``0 < c < e < height``.

    ``(s, t)`` is candidate ``pick`` (cyclically) of: ``s`` on the left side and ``t`` on the
    right side, each a mouth vertex of that side's pocket if there is one, else a corner; then
    the two diagonal corner pairs.  Why these are streets: each chain holds a whole long wall
    and every bottom/top pocket point sees straight across to the other one; a side pocket sees
    its own mouth vertex ``s`` (or ``t``), or, for the diagonal pairs, straight across to the
    other side, which then lies in the other chain; the rest of a side sees ``s`` or ``t`` along
    the side line.
    """
    V: list[Point] = [(0, 0)]
    for p in bottom:
        V.extend(p.vertices())
    V.append((width, 0))
    rights = [len(V) - 1]
    if right is not None:
        c, e, dep = right
        rights = [len(V), len(V) + 3]
        V.extend([(width, c), (width + dep, c), (width + dep, e), (width, e)])
    V.append((width, height))
    corner_wh = len(V) - 1
    if right is None:
        rights.append(corner_wh)
    for p in top:
        V.extend((width - x, height - y) for x, y in p.vertices())
    V.append((0, height))
    corner_0h = len(V) - 1
    lefts = [0, corner_0h]
    if left is not None:
        c, e, dep = left
        lefts = [len(V) + 3, len(V)]
        V.extend([(0, e), (-dep, e), (-dep, c), (0, c)])
    cands = [(a, b) for a in lefts for b in rights]
    cands += [d for d in ((0, corner_wh), (corner_0h, rights[0])) if d not in cands]
    s, t = cands[pick % len(cands)]
    return V, s, t


def convex_hull(pts: Sequence[Point]) -> list[Point]:
    """Strictly convex hull, counter-clockwise (Andrew's monotone chain, exact)."""
    P = sorted(set(pts))
    if len(P) < 3:
        return list(P)
    lower: list[Point] = []
    for p in P:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(P):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _half(d: Point) -> int:
    return 0 if d[1] > 0 or (d[1] == 0 and d[0] > 0) else 1


def _angle_key(d: Point) -> tuple[int, Any]:
    # exact angular order: half-plane first, then a cross-product comparison via a slope-free key
    return (_half(d), _Cmp(d))


class _Cmp:
    __slots__ = ("d",)

    def __init__(self, d: Point) -> None:
        self.d = d

    def __lt__(self, other: _Cmp) -> bool:
        return cross((0, 0), self.d, other.d) > 0

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Cmp) and cross((0, 0), self.d, other.d) == 0


def _primitive(d: Point) -> Point:
    from math import gcd

    g = gcd(int(d[0]), int(d[1]))
    return (d[0] // g, d[1] // g)


def star_polygon(dirs: Sequence[Point], radii: Sequence[Any]) -> list[Point]:
    """Star-shaped polygon: primitive integer directions (the axes added) scaled by radii.

    Directions are deduplicated and sorted by exact angle; with the four axis directions present
    every angular gap is at most pi/2, so the polygon is simple and star-shaped from the origin.
    """
    unique = sorted({_primitive(d) for d in dirs if d != (0, 0)} | set(_DIRS), key=_angle_key)
    radii = [*radii, *[Q(1)] * len(unique)][:len(unique)]
    return [(Q(r) * dx, Q(r) * dy) for (dx, dy), r in zip(unique, radii, strict=True)]


def square_star(n: int, rng: Any, side: int = 10_000) -> list[tuple[int, int]]:
    """``n`` integer vertices in distinct directions from the origin, which sees them all: points
    of the perimeter of the square of half-side ``side``, drawn with ``rng`` (a
    ``random.Random``), each scaled by a radius factor 45..100 (the direction kept exactly), so
    neighbouring vertices make long oblique spikes.  Above ``8 * side`` vertices the square
    grows (smaller sizes are unchanged).  The star family of the benchmarks and of the ray
    tree's tests."""
    side = max(side, -(-n // 8))
    pos = sorted(rng.sample(range(8 * side), n))
    pts = []
    for p in pos:
        # walk the square's perimeter counter-clockwise from (side, -side)
        s, k = divmod(p, 2 * side)
        t = k - side
        x, y = [(side, t), (-t, side), (-side, -t), (t, -side)][s]
        r = rng.randint(45, 100)
        pts.append((r * x, r * y))
    return pts


def monotone_polygon(xs_gaps: Sequence[int], heights: Sequence[tuple[bool, int]]) -> list[Point]:
    """x-monotone polygon: endpoints on ``y = 0``, upper chain above it, lower chain below."""
    x = 0
    upper: list[Point] = []
    lower: list[Point] = []
    for gap, (up, h) in zip(xs_gaps, heights, strict=True):
        x += gap
        (upper if up else lower).append((x, h if up else -h))
    end = (x + 1, 0)
    return [(0, 0), *lower, end, *upper[::-1]]


# -- presentation: affine map, scale, shift, reversal ------------------------------------------

MATRICES: tuple[tuple[int, int, int, int], ...] = (
    (1, 0, 0, 1),   # identity first: shrinks toward it
    (0, -1, 1, 0),  # rotations by 90, 180, 270 degrees
    (-1, 0, 0, -1),
    (0, 1, -1, 0),
    (-1, 0, 0, 1),  # a reflection (clockwise input)
    (1, 1, 0, 1),   # shears and general maps: general edge directions
    (1, 0, 2, 1),
    (2, 1, 1, 1),
    (3, 1, -1, 2),
    (1, -2, 2, 1),
)


def transform(V: Sequence[Point], m: tuple[int, int, int, int], den: int,
               off: tuple[int, int]) -> list[tuple[Any, Any]]:
    a, b, c, d = m
    return [(Q(a * x + b * y + off[0]) / den, Q(c * x + d * y + off[1]) / den) for x, y in V]


def reorder(V: Sequence[Any], s: int, t: int, shift: int, reverse: bool
             ) -> tuple[list[Any], int, int]:
    n = len(V)
    W = list(V)
    if reverse:  # keep vertex 0 first, walk the other way
        W = [W[0], *W[:0:-1]]
        s, t = (-s) % n, (-t) % n
    shift %= n
    return W[shift:] + W[:shift], (s - shift) % n, (t - shift) % n


def _instance(V: Sequence[Point], s: int, t: int, family: str) -> StreetInstance:
    return StreetInstance(tuple((Q(x), Q(y)) for x, y in V), s, t, family)


# -- straight-angle vertices ----------------------------------------------------------


def insert_flat(inst: StreetInstance, edges: Sequence[tuple[int, int, int]]) -> StreetInstance:
    """Insert straight-angle vertices: ``(edge, num, den)`` puts ``a + num/den (b - a)`` on input
    edge ``edge`` (``0 < num < den``).  The point set, ``s`` and ``t`` are unchanged."""
    V = list(inst.vertices)
    n = len(V)
    extra: dict[int, list[Any]] = {}
    for e, num, den in edges:
        extra.setdefault(e % n, []).append(Q(num, den))
    out: list[tuple[Any, Any]] = []
    index = []
    for k, v in enumerate(V):
        index.append(len(out))
        out.append(v)
        w = V[(k + 1) % n]
        for lam in sorted(set(extra.get(k, ()))):
            out.append((v[0] + lam * (w[0] - v[0]), v[1] + lam * (w[1] - v[1])))
    return StreetInstance(tuple(out), index[inst.s], index[inst.t],
                          f"degenerate-flat:{inst.family}")


# -- deterministic builders for benchmarks ----------------------------------------------------


def _checked(name: str, value: object, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise ValueError(f"{name}={value!r} must be an integer >= {lo}")
    return value


def zigzag_street(n_teeth: int) -> StreetInstance:
    """A zig-zag corridor with ``n_teeth`` teeth: ``4 * n_teeth + 2`` integer vertices.

    Flat steps ``(3, 1)`` alternate with steep steps ``(1, 3)`` (``2 * n_teeth`` of them), the
    corridor is the Minkowski sum with the segment ``(-1, 1)``-``(1, -1)``; ``s`` at the lower
    start corner, ``t`` at the upper end corner.  Valid and a street for every ``n_teeth >= 1``
    (see :func:`zigzag_funnels`).  Time O(n).

    >>> inst = zigzag_street(2)
    >>> inst.n, inst.s, inst.t, instance_to_json(inst)["vertices"][:3]
    (10, 0, 5, [[1, -1], [4, 0], [5, 3]])
    """
    _checked("n_teeth", n_teeth, 1)
    steps = [(3, 1) if i % 2 == 0 else (1, 3) for i in range(2 * n_teeth)]
    V, m = thicken_monotone(steps, 1, 1)
    return _instance(V, 0, m + 1, "zigzag")


def spiral_street(turns: int, *, from_center: bool = False) -> StreetInstance:
    """A square spiral corridor with ``turns`` left turns: ``2 * turns + 4`` integer vertices,
    coordinates ``O(turns)``.  ``s`` at the outer end and ``t`` at the centre (the reverse with
    ``from_center=True``).  Valid and a street for every ``turns >= 0``.  Time O(n).

    >>> spiral_street(3).n
    10
    """
    _checked("turns", turns, 0)
    V, m = thicken_lattice(_spiral_walk(turns))
    centre, outer = 0, m  # right-wall corners of the start (centre) and end caps
    s, t = (centre, outer) if from_center else (outer, centre)
    return _instance(V, s, t, "spiral")


def _spiral_walk(turns: int) -> list[Point]:
    # closed form of lattice_walk(1, [(True, 0)] * turns): lengths 1, 1, 2, 2, 3, 3, ...
    pts: list[Point] = [(0, 0), (1, 0)]
    for i in range(1, turns + 1):
        dx, dy = _DIRS[i % 4]
        length = (i + 2) // 2
        x, y = pts[-1]
        pts.append((x + length * dx, y + length * dy))
    return pts


def comb_street(n_teeth: int, *, depth: int = 3) -> StreetInstance:
    """A room with ``n_teeth`` rectangular notches (width 1, ``depth`` deep) on each long wall,
    the top ones mirroring the bottom ones: ``8 * n_teeth + 4`` integer vertices.
    ``s = (0, 0)`` and ``t`` the top-right corner.  A street for every ``n_teeth >= 0`` (see
    :func:`rooms_with_pockets`).  Time O(n).

    >>> instance_to_json(comb_street(1))["vertices"]  # doctest: +NORMALIZE_WHITESPACE
    [[0, 0], [1, 0], [1, -3], [2, -3], [2, 0], [3, 0], [3, 2], [2, 2], [2, 5], [1, 5], [1, 2],
     [0, 2]]
    """
    _checked("n_teeth", n_teeth, 0)
    _checked("depth", depth, 1)
    bottom = [Pocket(2 * i + 1, 2 * i + 2, ((2 * i + 1, -depth), (2 * i + 2, -depth)))
              for i in range(n_teeth)]
    width = 2 * n_teeth + 1
    V, s, t = room_polygon(width, 2, bottom, mirror_pockets(bottom, width), None, None, 1)
    return _instance(V, s, t, "comb")
