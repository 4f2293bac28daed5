"""The component method of :mod:`exactstreet.streets.street` as it was before the shared ray
structure (``components_reference``): every ray shot is an O(n) scan, and a grazing ray is followed
to its exit by re-scanning every boundary point of its line with the plain
:meth:`~exactstreet.geometry.polygon.Polygon.ray_hits` and testing each vertex cone.  O(n) per ray,
O(n^2) on a comb whose teeth are grazed by every earlier tooth's ray.  Used only by
``tests/test_street.py::test_alternatives_components`` and ``benchmarks/bench_street.py``.
"""

from __future__ import annotations

from exactstreet.geometry.filters import ray_first_hit_fast
from exactstreet.geometry.kernel import Point
from exactstreet.geometry.polygon import Hit, Polygon
from exactstreet.streets.street import FAST_RAYS_THRESHOLD, Component


def _first_hit(polygon: Polygon, o: Point, d: Point) -> Hit:
    if polygon.n >= FAST_RAYS_THRESHOLD:
        return ray_first_hit_fast(polygon, o, d)
    return polygon.ray_first_hit(o, d)


def _position(h: Hit) -> int:
    return 2 * h.vertex if h.vertex is not None else 2 * h.edge + 1  # type: ignore[operator]


def _ray_seen(polygon: Polygon, o: Point, d: Point, first: Hit) -> tuple[Hit, tuple[int, ...]]:
    if first.vertex is None or not polygon.cone_contains(first.vertex, d):
        return first, (_position(first),)
    seen = []
    for h in polygon.ray_hits(o, d):
        seen.append(_position(h))
        if h.vertex is None or not polygon.cone_contains(h.vertex, d):
            return h, tuple(seen)
    raise AssertionError("a ray from inside a bounded polygon must leave it")


def components_reference(polygon: Polygon) -> list[Component]:
    """Both components of every reflex vertex, in vertex order (``seen`` as a plain tuple)."""
    out: list[Component] = []
    n = polygon.n
    V = polygon.vertices
    for r in polygon.reflex_vertices():
        p, v, q = V[r - 1], V[r], V[(r + 1) % n]
        d = (v[0] - q[0], v[1] - q[1])
        h = _first_hit(polygon, v, d)
        last = h.vertex if h.vertex is not None else h.edge
        ex, seen = _ray_seen(polygon, v, d, h)
        out.append(Component("backward", r, h, r, last, ex, seen))  # type: ignore[arg-type]
        d = (v[0] - p[0], v[1] - p[1])
        h = _first_hit(polygon, v, d)
        first = h.vertex if h.vertex is not None else (h.edge + 1) % n  # type: ignore[operator]
        ex, seen = _ray_seen(polygon, v, d, h)
        out.append(Component("forward", r, h, first, r, ex, seen))
    return out
