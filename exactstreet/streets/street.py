"""Streets: a simple polygon with two vertices ``s`` and ``t``, and the street decision.

Based on: docs/design.md section 2.2; R. Klein, "Walking an unknown street with bounded detour",
CGTA 1(6), 1992 (definition: the chains ``L`` and ``R`` from ``s`` to ``t`` are mutually weakly
visible); G. Das, P. J. Heffernan, G. Narasimhan, "LR-visibility in polygons", CGTA 7, 1997
(characterisation by components, used by :func:`decide_street`).

``R`` is the counter-clockwise chain from ``s`` to ``t`` (the right wall when walking from ``s``
to ``t``), ``L`` the clockwise chain.  Both chains contain ``s`` and ``t``.

The component method.  For a reflex vertex ``r`` let the *backward ray* extend the edge
``(succ r, r)`` beyond ``r`` and let ``B(r)`` be its first boundary point (a grazing touch
counts); the *backward component* is the boundary chain ``P[r, B(r)]`` counter-clockwise from
``r``.  Symmetrically the *forward ray* extends ``(pred r, r)``, ``F(r)`` is its first boundary
point and the *forward component* is ``P[F(r), r]``.

Lemma (soundness, proved in ``docs/semantics.md``): every point of the open edge of ``r``
inside a component sees only points of that component and boundary points on the ray itself, up
to where the ray leaves the polygon (past grazed vertices: the edge lies on the ray's line and
sees along it).  So a component *refutes* ``(s, t)`` when it and those ray points avoid ``s``,
``t`` and the other chain; then the polygon is not a street.  Ending a component at the first
touch without looking past it was our first reading of the characterisation, and it is wrong on
grazing rays: FINDING F1 of ``docs/semantics.md`` (found by the independent method), kept as a
regression in ``tests/test_street.py``.  The converse (no component refutes ⇒ street) is the
theorem of Das, Heffernan and Narasimhan for general position; it is checked against the
independent method of :mod:`exactstreet.streets.street_by_visibility`, degenerate inputs included,
rather than trusted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from ..errors import InputError
from ..geometry.kernel import Point
from ..geometry.polygon import Hit, Polygon
from ..geometry.simplicity import format_point
from ..numbers.rational import Q

__all__ = [
    "Component",
    "Trail",
    "Street",
    "StreetDecision",
    "Witness",
    "components",
    "decide_street",
    "street_pairs",
]

Chain = Literal["L", "R"]

#: From this many vertices on, ray shooting uses the float-filtered scan of
#: :mod:`exactstreet.geometry.filters` (exact answers, certified filter) instead of the plain exact
#: scan.
FAST_RAYS_THRESHOLD = 64


def _first_hit(polygon: Polygon, o: Point, d: Point) -> Hit:
    if polygon.n >= FAST_RAYS_THRESHOLD:
        from ..geometry.rayshoot import ray_first_hit_tree

        return ray_first_hit_tree(polygon, o, d)
    return polygon.ray_first_hit(o, d)


def _position(h: Hit) -> int:
    # boundary positions as integers: vertex k is 2k, the inside of edge k is 2k + 1
    return 2 * h.vertex if h.vertex is not None else 2 * h.edge + 1  # type: ignore[operator]


def _direction_key(d: Point) -> tuple[int, int]:
    """The primitive integer vector of direction ``d``: rays along one line in one sense share
    it, whatever the length of their direction vectors."""
    a, b = Q(d[0]), Q(d[1])
    den = math.lcm(int(a.denominator), int(b.denominator))
    x, y = int(a.numerator) * (den // int(a.denominator)), int(b.numerator) * (
        den // int(b.denominator))
    g = math.gcd(x, y)
    return x // g, y // g


class _Trails:
    """The boundary points met by the rays of one polygon's components, shared between rays.

    A *node* is one boundary point met by a ray: its position, the :class:`Hit` of the shot
    that found it, and the node of the next point the ray meets (``-1`` when the ray leaves the
    polygon there).  A ray that grazes vertex ``v`` in direction ``d`` goes on exactly as the
    ray shot from ``v`` in direction ``d`` does, so that continuation is computed once per
    ``(v, d)`` and every later ray that grazes ``v`` in the same sense joins it: on a comb whose
    teeth all graze one line the continuations form one list, walked once, instead of once per
    tooth.  A collinear run (an edge lying on the ray) is walked without a shot: the open edge
    holds no other boundary point of a simple polygon, so its far end is the next point met.
    Nodes are numbered so that a node's successor has a smaller number.
    """

    def __init__(self, polygon: Polygon) -> None:
        self.polygon = polygon
        self.pos: list[int] = []
        self.nxt: list[int] = []
        self.hit: list[Hit] = []
        #: The last node of each node's chain (its exit), set when the node is made: a node's
        #: successor exists before it, so this is O(1) per node instead of a walk per query
        #: (the comb's chains are Theta(n) long: the walks were Theta(n^2), 21 of 55 s at 20,000)
        self.last: list[int] = []
        self._graze: dict[tuple[int, tuple[int, int]], int] = {}
        self._tables: dict[tuple[int, int], list[bool]] = {}
        #: Shots taken and collinear steps walked (for benchmarks).
        self.shots = 0
        self.runs = 0

    def _node(self, h: Hit, nxt: int) -> int:
        k = len(self.pos)
        self.pos.append(_position(h))
        self.nxt.append(nxt)
        self.hit.append(h)
        self.last.append(self.last[nxt] if nxt >= 0 else k)
        return k

    def _next(self, k: int, d: Point) -> Hit:
        """The first boundary point after vertex ``k`` along direction ``d``."""
        P = self.polygon
        V, n = P.vertices, P.n
        v = V[k]
        for u in ((k + 1) % n, k - 1 if k else n - 1):
            w = V[u]
            ex, ey = w[0] - v[0], w[1] - v[1]
            if ex * d[1] - ey * d[0] == 0 and ex * d[0] + ey * d[1] > 0:
                self.runs += 1  # a collinear run: its far end comes next
                return Hit(Q(ex * d[0] + ey * d[1]) / (d[0] * d[0] + d[1] * d[1]), w,
                           vertex=u)
        self.shots += 1
        return _first_hit(P, v, d)

    def follow(self, d: Point, first: Hit) -> int:
        """The node of ``first`` (the first hit of a ray in direction ``d``), its continuation
        built or joined."""
        P = self.polygon
        key = _direction_key(d)
        pending: list[Hit] = []
        h = first
        link = -1
        while h.vertex is not None and P.cone_contains(h.vertex, d):  # a graze: go on
            known = self._graze.get((h.vertex, key))
            if known is not None:
                link = known
                break
            pending.append(h)
            h = self._next(h.vertex, d)
        else:
            link = self._node(h, -1)
        for g in reversed(pending):
            link = self._node(g, link)
            self._graze[(g.vertex, key)] = link  # type: ignore[index]
        return link

    def positions(self, node: int) -> tuple[int, ...]:
        out = []
        while node >= 0:
            out.append(self.pos[node])
            node = self.nxt[node]
        return tuple(out)

    def exit_node(self, node: int) -> int:
        return self.last[node]

    def all_in_open_arc(self, node: int, a: int, b: int, m: int) -> bool:
        """Whether every position from ``node`` on lies strictly between ``a`` and ``b``
        counter-clockwise on the cycle of ``m`` positions.  The answer for every node is one
        pass (successors come first), kept for a few arcs: a single street asks for two."""
        table = self._tables.get((a, b))
        if table is None and len(self._tables) < 4:
            span = (b - a) % m
            table = []
            for p, q in zip(self.pos, self.nxt, strict=True):
                table.append(0 < (p - a) % m < span and (q < 0 or table[q]))
            self._tables[(a, b)] = table
        if table is not None:
            return table[node]
        span = (b - a) % m
        while node >= 0:  # many arcs (street_pairs): walk instead of tabulating
            if not 0 < (self.pos[node] - a) % m < span:
                return False
            node = self.nxt[node]
        return True


class Trail(Sequence[int]):
    """The positions a component's ray meets up to its exit, in order along the ray, as a view
    into the polygon's shared :class:`_Trails` (equal to the tuple of those positions)."""

    __slots__ = ("_node", "_store")

    def __init__(self, store: _Trails, node: int) -> None:
        self._store, self._node = store, node

    def __iter__(self):  # type: ignore[no-untyped-def]
        node, pos, nxt = self._node, self._store.pos, self._store.nxt
        while node >= 0:
            yield pos[node]
            node = nxt[node]

    def __len__(self) -> int:
        return len(self._store.positions(self._node))

    def __getitem__(self, i):  # type: ignore[no-untyped-def]
        return self._store.positions(self._node)[i]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Trail | tuple):
            return tuple(self) == tuple(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return repr(tuple(self))

    def all_in_open_arc(self, a: int, b: int, m: int) -> bool:
        return self._store.all_in_open_arc(self._node, a, b, m)


@dataclass(frozen=True)
class Street:
    """A polygon with distinct vertices ``s`` and ``t`` (internal, counter-clockwise indices)."""

    polygon: Polygon
    s: int
    t: int

    @classmethod
    def from_input(cls, polygon: Polygon, s: object, t: object) -> Street:
        """Check ``s`` and ``t`` as given in the input (input indices) and build the street.

        Raises :class:`~exactstreet.errors.InputError` naming the field: not an integer, out of
        range, or ``s == t``.
        """
        n = polygon.n
        idx = []
        for name, value in (("s", s), ("t", t)):
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"{name}: expected a vertex index (an integer), got "
                                 f"{type(value).__name__}", field=name)
            if not 0 <= value < n:
                raise InputError(f"{name}: vertex index {value} is out of range 0..{n - 1}",
                                 field=name)
            idx.append(value)
        if idx[0] == idx[1]:
            raise InputError(f"s and t must be distinct vertices, both are {idx[0]}", field="t")
        return cls(polygon, polygon.internal_index(idx[0]), polygon.internal_index(idx[1]))

    @property
    def n(self) -> int:
        return self.polygon.n

    def right_chain(self) -> list[int]:
        """Vertices of ``R``: ``s``, ``s+1``, ..., ``t`` (counter-clockwise)."""
        n, k, out = self.n, self.s, [self.s]
        while k != self.t:
            k = (k + 1) % n
            out.append(k)
        return out

    def left_chain(self) -> list[int]:
        """Vertices of ``L``: ``s``, ``s-1``, ..., ``t`` (clockwise)."""
        n, k, out = self.n, self.s, [self.s]
        while k != self.t:
            k = (k - 1) % n
            out.append(k)
        return out

    def edge_chain(self, k: int, /) -> Chain:
        """The chain holding edge ``k`` (which joins vertices ``k`` and ``k+1``)."""
        return "R" if (k - self.s) % self.n < (self.t - self.s) % self.n else "L"


@dataclass(frozen=True)
class Component:
    """A backward or forward component of a reflex vertex (see the module docstring)."""

    kind: Literal["backward", "forward"]
    reflex: int
    #: The first boundary point of the ray (``B(r)`` or ``F(r)``).
    hit: Hit
    #: The component's vertices form the cyclic interval ``first, first+1, ..., last``.
    first: int
    last: int
    #: Where the ray leaves the closed polygon (``hit`` itself unless the ray grazes).
    exit: Hit | None = None
    #: Boundary positions (vertex ``k`` is ``2k``, inside of edge ``k`` is ``2k+1``) of every
    #: point the ray meets up to ``exit``: the edge of ``r`` sees them along the ray.  A
    #: :class:`Trail` (a shared view, equal to the tuple) when built by :func:`components`.
    seen: Sequence[int] = ()

    def contains_vertex(self, k: int, n: int, /) -> bool:
        return (k - self.first) % n <= (self.last - self.first) % n

    def refutes(self, s: int, t: int, n: int, /) -> bool:
        """Whether this component proves that ``(P, s, t)`` is not a street: the component and
        the ray points avoid ``s`` and ``t`` and lie in one open arc between them."""
        if self.contains_vertex(s, n) or self.contains_vertex(t, n):
            return False
        span = (2 * self.first, 2 * self.last)
        m = 2 * n

        def in_open_arc(x: int, a: int, b: int) -> bool:  # x strictly between a and b, ccw
            return 0 < (x - a) % m < (b - a) % m

        # the component lies in the arc between s and t that holds its first vertex
        a, b = (2 * s, 2 * t) if in_open_arc(span[0], 2 * s, 2 * t) else (2 * t, 2 * s)
        if isinstance(self.seen, Trail):
            return self.seen.all_in_open_arc(a, b, m)
        return all(in_open_arc(x, a, b) for x in self.seen)

    def inner_edge(self, n: int, /) -> int:
        """The edge of ``reflex`` that lies in the component."""
        return self.reflex if self.kind == "backward" else (self.reflex - 1) % n


def components(polygon: Polygon) -> list[Component]:
    """Both components of every reflex vertex, in vertex order.

    Time: O(n) ray shots through the polygon's ray tree (:mod:`exactstreet.geometry.rayshoot`, above
    :data:`FAST_RAYS_THRESHOLD` vertices), plus one shot or one O(1) collinear step per
    *distinct* grazed vertex and direction (:class:`_Trails`): O(n log n) on the suite's
    families whatever their degeneracy (see ``docs/scale.md`` for the bound).
    Degenerate cases: a ray through a vertex stops there (the first boundary point counts, as
    the soundness lemma needs); collinear consecutive vertices are not reflex.  The reference
    (one O(n) scan per ray and per graze) is ``tests/reference/components_reference.py``.
    """
    out: list[Component] = []
    n = polygon.n
    V = polygon.vertices
    trails = _Trails(polygon)
    for r in polygon.reflex_vertices():
        p, v, q = V[r - 1], V[r], V[(r + 1) % n]
        # backward: extend (succ r -> r) beyond r
        d = (v[0] - q[0], v[1] - q[1])
        h = _first_hit(polygon, v, d)
        last = h.vertex if h.vertex is not None else h.edge
        node = trails.follow(d, h)
        out.append(Component("backward", r, h, r, last,  # type: ignore[arg-type]
                             _exit(trails, node, v, d, h), Trail(trails, node)))
        # forward: extend (pred r -> r) beyond r
        d = (v[0] - p[0], v[1] - p[1])
        h = _first_hit(polygon, v, d)
        first = h.vertex if h.vertex is not None else (h.edge + 1) % n  # type: ignore[operator]
        node = trails.follow(d, h)
        out.append(Component("forward", r, h, first, r, _exit(trails, node, v, d, h),
                             Trail(trails, node)))
    return out


def _exit(trails: _Trails, node: int, o: Point, d: Point, first: Hit) -> Hit:
    """The exit of the ray from ``o``, its parameter measured from ``o`` (the shared node
    holds the hit as found from the last grazed vertex)."""
    e = trails.exit_node(node)
    if e == node:
        return first
    h = trails.hit[e]
    x, y = h.point
    param = Q((x - o[0]) * d[0] + (y - o[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1])
    return Hit(param, h.point, vertex=h.vertex, edge=h.edge)


@dataclass(frozen=True)
class Witness:
    """A part of one chain that sees no point of the other chain."""

    #: The chain the witness lies on (it sees no point of the other chain).
    chain: Chain
    #: An exact point of that chain seeing no point of the other chain.
    point: Point
    #: An open sub-segment of that chain all of whose points see no point of the other chain.
    segment: tuple[Point, Point]
    #: The component that proves it (``None`` for witnesses of other methods).
    component: Component | None = None

    def describe(self, polygon: Polygon) -> str:
        other = "R" if self.chain == "L" else "L"
        a, b = self.segment
        text = (f"the point {format_point(self.point)} of chain {self.chain} (and the whole open "
                f"segment {format_point(a)}-{format_point(b)}) sees no point of chain {other}")
        if self.component is not None:
            c = self.component
            text += (f"; it lies in the {c.kind} component of reflex vertex "
                     f"{polygon.input_index(c.reflex)}, which contains neither s nor t, and its"
                     " ray meets no point of the other chain")
        return text


@dataclass(frozen=True)
class StreetDecision:
    """The answer of a street decision: ``street``, a one-line ``reason``, a ``witness``."""

    street: bool
    reason: str
    witness: Witness | None
    method: str


def _witness(street: Street, c: Component) -> Witness:
    V, n = street.polygon.vertices, street.n
    e = c.inner_edge(n)
    a, b = V[e], V[(e + 1) % n]
    mid = ((a[0] + b[0]) / Q(2), (a[1] + b[1]) / Q(2))
    return Witness(street.edge_chain(e), mid, (a, b), c)


def decide_street(street: Street, *, comps: Sequence[Component] | None = None) -> StreetDecision:
    """Decide whether ``(P, s, t)`` is a street, by the component characterisation.

    Based on: Das, Heffernan, Narasimhan 1997 (every non-redundant component contains ``s`` or
    ``t``; checking every component is equivalent, since each contains a non-redundant one),
    with the grazing correction of FINDING F1 (a component refutes only when its ray, followed
    to where it leaves the polygon, meets no point of the other chain either).
    Time: O(n) ray shots.  A witness is given when it is not a street: the midpoint of the
    reflex vertex's edge inside a refuting component.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> decide_street(Street(P, 0, 2)).street
    True
    """
    n = street.n
    for c in comps if comps is not None else components(street.polygon):
        if c.refutes(street.s, street.t, n):
            w = _witness(street, c)
            return StreetDecision(False, "not a street: " + w.describe(street.polygon), w,
                                  "components")
    return StreetDecision(True, "street: every component contains s or t", None, "components")


def street_pairs(polygon: Polygon) -> list[tuple[int, int]]:
    """Every ordered pair ``(s, t)`` of internal vertex indices, ``s != t``, for which the
    polygon is a street.  Time: O(n) ray shots plus O(n^2 k) refutation tests for ``k``
    components.

    The relation is symmetric (swapping ``s`` and ``t`` swaps the chains), so both orders of
    each pair are listed.
    """
    n = polygon.n
    comps = components(polygon)
    pairs: list[tuple[int, int]] = []
    for s in range(n):
        # only components that avoid s can refute a pair with s
        live = [c for c in comps if not c.contains_vertex(s, n)]
        for t in range(n):
            if t != s and not any(c.refutes(s, t, n) for c in live):
                pairs.append((s, t))
    return pairs


