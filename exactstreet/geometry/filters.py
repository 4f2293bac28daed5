"""Float-filtered, numpy-vectorised versions of the polygon-wide hot queries.

Based on: docs/design.md section 4 (a float filter only with a proven error bound, exact fallback
otherwise) and the filtered-predicate pattern of Shewchuk (1997) and CGAL's ``Filtered_kernel``:
a fast floating-point evaluation whose sign is trusted only when its magnitude exceeds a
*proven* bound on its error; every other case is decided by the exact kernel
(:mod:`exactstreet.geometry.kernel`).  The proof of the bounds is in ``docs/filters.md``; a summary:

* Conversion.  A rational ``x`` is converted with :func:`~exactstreet.geometry.floats.to_float`:
  Python's ``int / int``
  true division, which CPython rounds correctly (round to nearest).  ``float(mpq)`` is not used:
  gmpy2 up to 2.1 implements it with GMP's ``mpq_get_d``, which truncates.  Rounding to nearest
  is monotone, which makes the float bounding-box tests below *exact* (``x <= y`` implies
  ``fl(x) <= fl(y)``), and has relative error at most ``u = 2**-53`` in the normal range.
* Range (R).  Every converted coordinate is 0 or has magnitude in ``[2**-250, 2**250]``; input
  with numerator and denominator below ``2**MAX_BITS = 2**128`` always satisfies it.  Then no
  intermediate value below overflows, and none is subnormal: nonzero differences of such floats
  are multiples of ``2**-302``, so their products are at least ``2**-604``.  Input outside (R)
  goes to the exact reference method.
* Orientation ``(bx-ax)(cy-ay) - (by-ay)(cx-ax)`` evaluated in this order in doubles differs
  from the exact value by at most ``49 u M**2`` (``M``: the largest coordinate magnitude of the
  three points); the filter compares with ``64 u M~**2`` computed from the floats.
* Ray side ``dx (vy-oy) - dy (vx-ox)`` and projection ``dx (vx-ox) + dy (vy-oy)`` differ from the
  exact values by at most ``21 u D M`` (``D``: largest direction component, ``M``: largest
  coordinate of ``v`` and ``o``); the filter uses ``32 u D~ M~``, and doubles it (``64 u``) where
  an interval end must itself survive one more rounding.

Every function here returns exactly what its reference in :mod:`exactstreet.geometry.polygon`
returns (the same exact :class:`~exactstreet.geometry.polygon.Hit`), except that
:func:`find_simplicity_violation_fast` may report a different violating pair when there are
several.  :data:`STATS` counts how often the filters could not certify and fell back.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..numbers.rational import Q
from .floats import (
    ORIENT_FACTOR,
    RAY_FACTOR,
    RAY_FACTOR_WIDE,
    STATS,
    certified_sign,
    dyadic_grid,
    dyadic_span,
    float_above,
    float_array,
    in_range,
    to_float,
)
from .kernel import Point, cross, exact_div, on_segment, ray_segment_hit
from .polygon import Hit, Location, Polygon
from .simplicity import (
    format_point,
)

__all__ = [
    "locate_fast",
    "ray_exits_fast",
    "ray_first_exit_fast",
    "ray_first_hit_ball",
    "ray_first_hit_fast",
]

#: The filtered fast paths for moves and Real query points (:func:`segments_maybe_meeting`,
#: :func:`point_sides`, :func:`locate_ball`, :func:`ray_first_hit_ball`, the world's segments
#: through a stop).  Set to ``False`` only to measure or test the
#: exact path they replace (``benchmarks/bench_events.py --baseline``, tests/test_perf_*.py):
#: the results are the same either way.
FAST_PATHS = True


# -- per-polygon float cache ----------------------------------------------------------------


@dataclass(frozen=True)
class PolygonArrays:
    xs: np.ndarray
    ys: np.ndarray
    #: max(|x|, |y|) per vertex.
    mv: np.ndarray
    #: max over all vertices of ``mv``.
    m_all: float
    #: per edge k (vertices k, k+1): float bounding box and max coordinate magnitude.
    xlo: np.ndarray
    xhi: np.ndarray
    ylo: np.ndarray
    yhi: np.ndarray
    me: np.ndarray
    #: exact vertex -> internal index.
    index: dict
    #: the common grid exponent of Lemma 3 (docs/filters.md), or None.
    grid: int | None


_CACHE: weakref.WeakKeyDictionary[Polygon, PolygonArrays | None] = weakref.WeakKeyDictionary()


def polygon_arrays(polygon: Polygon) -> PolygonArrays | None:
    """The polygon's float arrays (cached by identity), or ``None`` outside range (R)."""
    try:
        return _CACHE[polygon]
    except KeyError:
        pass
    verts = polygon.vertices
    xs = float_array([v[0] for v in verts])
    ys = float_array([v[1] for v in verts])
    arr: PolygonArrays | None = None
    if xs is not None and ys is not None:
        mv = np.maximum(np.abs(xs), np.abs(ys))
        bx, by = np.roll(xs, -1), np.roll(ys, -1)
        arr = PolygonArrays(xs, ys, mv, float(mv.max()),
                            np.minimum(xs, bx), np.maximum(xs, bx),
                            np.minimum(ys, by), np.maximum(ys, by),
                            np.maximum(mv, np.roll(mv, -1)),
                            {v: k for k, v in enumerate(verts)},
                            dyadic_grid([c for v in verts for c in v], 24))
    _CACHE[polygon] = arr
    return arr


def point_floats(p: Point) -> tuple[float, float] | None:
    try:
        fx, fy = to_float(Q(p[0])), to_float(Q(p[1]))
    except (OverflowError, TypeError):  # TypeError: an algebraic coordinate (the exact path)
        return None
    if in_range(fx) and in_range(fy) and (fx != 0.0 or p[0] == 0) and (
            fy != 0.0 or p[1] == 0):  # a non-zero coordinate rounded to 0.0 has underflowed
        return fx, fy
    return None


# -- point location ---------------------------------------------------------------------------


def _boundary_feature_fast(polygon: Polygon, arr: PolygonArrays, o: Point,
                           of: tuple[float, float]) -> tuple[str, int] | None:
    """Same answer as :meth:`Polygon.boundary_feature`."""
    k = arr.index.get((o[0], o[1]))
    if k is not None:
        return ("vertex", k)
    ox, oy = of
    # exact containment in an edge's box implies float containment (monotone rounding)
    near = np.flatnonzero((arr.xlo <= ox) & (ox <= arr.xhi) & (arr.ylo <= oy) & (oy <= arr.yhi))
    if not len(near):
        return None
    n = polygon.n
    nx = (near + 1) % n
    m = np.maximum(arr.me[near], max(abs(ox), abs(oy)))
    sign = certified_sign((arr.xs[nx] - arr.xs[near]) * (oy - arr.ys[near])
                          - (arr.ys[nx] - arr.ys[near]) * (ox - arr.xs[near]),
                          (m * m) * ORIENT_FACTOR)
    for e in near[sign == 0].tolist():
        STATS.exact_sides += 1
        if on_segment(o, *polygon.edge(e)):
            return ("edge", e)
    return None


def _vertex_y_cmp(polygon: Polygon, arr: PolygonArrays, py: Any, pyf: float) -> np.ndarray:
    """Exact sign of ``vy - py`` for every vertex: from the floats when they differ
    (monotone rounding), exactly when they are equal."""
    cmp = (arr.ys > pyf).astype(np.int8) - (arr.ys < pyf).astype(np.int8)
    for k in np.flatnonzero(cmp == 0).tolist():
        vy = polygon.vertices[k][1]
        cmp[k] = (vy > py) - (vy < py)
    return cmp


def _winding_fast(polygon: Polygon, arr: PolygonArrays, p: Point, pf: tuple[float, float]) -> int:
    """Winding number of ``p`` (not on the boundary) by the half-open rule of
    :meth:`Polygon.locate`."""
    n = polygon.n
    cmp = _vertex_y_cmp(polygon, arr, p[1], pf[1])
    cnext = np.roll(cmp, -1)
    up = (cmp <= 0) & (cnext > 0)  # a.y <= p.y < b.y
    down = (cnext <= 0) & (cmp > 0)  # b.y <= p.y < a.y
    cand = np.flatnonzero(up | down)
    if not len(cand):
        return 0
    px, py = pf
    nx = (cand + 1) % n
    m = np.maximum(arr.me[cand], max(abs(px), abs(py)))
    sign = certified_sign((arr.xs[nx] - arr.xs[cand]) * (py - arr.ys[cand])
                          - (arr.ys[nx] - arr.ys[cand]) * (px - arr.xs[cand]),
                          (m * m) * ORIENT_FACTOR)
    for pos in np.flatnonzero(sign == 0).tolist():
        STATS.exact_sides += 1
        a, b = polygon.edge(int(cand[pos]))
        c = cross(a, b, p)
        sign[pos] = (c > 0) - (c < 0)
    is_up = up[cand]
    return int(np.count_nonzero(is_up & (sign > 0)) - np.count_nonzero(~is_up & (sign < 0)))


def locate_fast(polygon: Polygon, p: Point, /) -> Location:
    """Same answer as :meth:`Polygon.locate` (closed point location), filtered and vectorised.

    Time: O(n) numpy work plus exact work on the edges the filter cannot certify.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> locate_fast(P, (2, 2)).name, locate_fast(P, (4, 1)).name, locate_fast(P, (5, 1)).name
    ('INTERIOR', 'BOUNDARY', 'EXTERIOR')
    """
    arr = polygon_arrays(polygon)
    pf = point_floats(p)
    if arr is None or pf is None:
        STATS.reference_fallbacks += 1
        return polygon.locate(p)
    if _boundary_feature_fast(polygon, arr, p, pf) is not None:
        return Location.BOUNDARY
    return Location.INTERIOR if _winding_fast(polygon, arr, p, pf) else Location.EXTERIOR


# -- ray shooting ------------------------------------------------------------------------------


def _on_grid(g: int, o: Point, d: Point) -> bool:
    """The hypotheses of Lemma 3 for a ray: ``o`` on the polygon's grid ``2**g`` and below
    ``2**(g + 24)``; ``d`` on some grid ``2**h`` and below ``2**(h + 25)``."""
    so = dyadic_span((o[0], o[1]))
    if so is None or (so[1] >= 0 and (so[0] < g or so[1] > g + 24)):
        return False
    return dyadic_grid((d[0], d[1]), 25) is not None


def _cone_contains_vec(arr: PolygonArrays, ks: np.ndarray, dxf: float, dyf: float) -> np.ndarray:
    """:meth:`Polygon.cone_contains` for the vertices ``ks``, valid only on a grid (Lemma 3:
    every cross and dot product below is then computed exactly)."""
    n = len(arr.xs)
    wx, wy = arr.xs[ks], arr.ys[ks]
    ux, uy = arr.xs[(ks + 1) % n] - wx, arr.ys[(ks + 1) % n] - wy
    vx, vy = arr.xs[ks - 1] - wx, arr.ys[ks - 1] - wy
    c_uv = ux * vy - uy * vx
    c_ud = ux * dyf - uy * dxf
    c_dv = dxf * vy - dyf * vx
    c_vd = vx * dyf - vy * dxf
    c_du = dxf * uy - dyf * ux
    same = (ux * vx + uy * vy) > 0
    d_ud = (ux * dxf + uy * dyf) > 0
    return np.where(c_uv > 0, (c_ud >= 0) & (c_dv >= 0),
                    np.where(c_uv < 0, ~((c_vd > 0) & (c_du > 0)),
                             np.where(same, (c_ud == 0) & d_ud, c_ud >= 0)))


def _first_hit(polygon: Polygon, arr: PolygonArrays, o: Point, d: Point,
               of: tuple[float, float], df: tuple[float, float], *, exit_only: bool) -> Hit | None:
    """The first hit of ``ray_hits`` (``exit_only``: the first one that ``ray_exit`` accepts),
    or ``None`` when there is none."""
    n = polygon.n
    verts = polygon.vertices
    xs, ys = arr.xs, arr.ys
    ox, oy = of
    dxf, dyf = df
    mo = max(abs(ox), abs(oy))
    dm = max(abs(dxf), abs(dyf))
    # on a common grid (Lemma 3) the float side is the exact side; else |error| < 32 u D M
    exact = arr.grid is not None and _on_grid(arr.grid, o, d)
    side = dxf * (ys - oy) - dyf * (xs - ox)
    glob = 0.0 if exact else RAY_FACTOR * (dm * max(arr.m_all, mo))
    sgn = (side > glob).view(np.int8) - (side < -glob).view(np.int8)
    if exact:
        zero = np.flatnonzero(sgn == 0)
    else:
        unsure = np.flatnonzero(sgn == 0)
        zs: list[int] = []
        if len(unsure):
            # refine with the vertex's own magnitude before going exact
            loc = side[unsure]
            b = RAY_FACTOR * (dm * np.maximum(arr.mv[unsure], mo))
            sgn[unsure] = (loc > b).view(np.int8) - (loc < -b).view(np.int8)
            unsure = unsure[np.abs(loc) <= b]
            o0, o1, d0, d1 = o[0], o[1], d[0], d[1]
            STATS.exact_sides += len(unsure)
            for k in unsure.tolist():
                v = verts[k]
                c = d0 * (v[1] - o1) - d1 * (v[0] - o0)
                if c:
                    sgn[k] = 1 if c > 0 else -1
                else:
                    zs.append(k)
        zero = np.array(zs, dtype=np.intp)

    dd = d[0] * d[0] + d[1] * d[1]
    best: Hit | None = None
    best_t: Any = None  # exact projection best.param * dd

    def vertex_hit(k: int) -> None:
        nonlocal best, best_t
        v = verts[k]
        t = (v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1]
        best, best_t = Hit(Q(t) / dd, v, vertex=k), t

    if len(zero) and exact:
        # exact float projections: keep t > 0, drop grazing vertices, take the nearest
        t = dxf * (xs[zero] - ox) + dyf * (ys[zero] - oy)
        ks, t = zero[t > 0], t[t > 0]
        if exit_only and len(ks):
            stop = ~_cone_contains_vec(arr, ks, dxf, dyf)
            ks, t = ks[stop], t[stop]
        if len(ks):
            vertex_hit(int(ks[np.argmin(t)]))
    elif len(zero):
        vhits = []
        for k in zero.tolist():
            v = verts[k]
            t = (v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1]
            if t > 0:
                vhits.append((t, k))
        vhits.sort()
        for _t, k in vhits:
            if not exit_only or not polygon.cone_contains(k, d):
                vertex_hit(k)
                break

    # edges whose ends are strictly on opposite sides
    cross_next = sgn[:-1] * sgn[1:]
    cand = np.flatnonzero(cross_next < 0)
    if sgn[-1] * sgn[0] < 0:
        cand = np.append(cand, n - 1)
    if not len(cand):
        return best
    nx = cand + 1
    nx[-1] %= n
    mwide = RAY_FACTOR_WIDE * dm
    ta = dxf * (xs[cand] - ox) + dyf * (ys[cand] - oy)
    tb = dxf * (xs[nx] - ox) + dyf * (ys[nx] - oy)
    ba = mwide * np.maximum(arr.mv[cand], mo)
    bb = mwide * np.maximum(arr.mv[nx], mo)
    # the crossing is a convex combination of the ends, so its projection lies between theirs;
    # lo/hi enclose the exact projections even after their own rounding (Lemma 2)
    lo = np.minimum(ta - ba, tb - bb)
    hi = np.maximum(ta + ba, tb + bb)
    keep = hi > 0.0  # hi <= 0: the crossing is not beyond the origin, no hit
    if best_t is not None:
        keep &= lo <= to_float(Q(best_t))  # lo > fl(t*) implies lo > t* (monotone rounding)
    cand, lo, ta, tb = cand[keep], lo[keep], ta[keep], tb[keep]
    if not len(cand):
        return best

    def edge_hit(e: int) -> None:
        nonlocal best, best_t
        STATS.exact_hits += 1
        a, b = polygon.edge(e)
        lam = ray_segment_hit(o, d, a, b)
        if lam is not None:
            t = lam * dd
            if best_t is None or t < best_t:
                best = Hit(lam, (o[0] + lam * d[0], o[1] + lam * d[1]), edge=e)
                best_t = t

    if best_t is None:
        # seed with the crossing that the floats place first beyond the origin (a heuristic
        # choice only: the pruning below is what is proven)
        sa, sb = np.abs(side[cand]), np.abs(side[(cand + 1) % n])
        with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 where a side went exact
            est = (sb * ta + sa * tb) / (sa + sb)
        ahead = np.flatnonzero(est > 0)
        if len(ahead):
            first = int(ahead[np.argmin(est[ahead])])
            edge_hit(int(cand[first]))
            if best_t is not None:
                keep = lo <= float_above(best_t)
                keep[first] = False
                cand, lo = cand[keep], lo[keep]
    order = np.argsort(lo, kind="stable")
    # the pruning bound must not be below the exact best: a correctly rounded float can be one
    # ulp under it, so step one ulp up (then every skipped candidate is provably farther)
    limit = float_above(best_t) if best_t is not None else None
    for e, low in zip(cand[order].tolist(), lo[order].tolist(), strict=True):
        if limit is not None and low > limit:
            break
        before = best_t
        edge_hit(e)
        if best_t is not before:
            limit = float_above(best_t)
    return best


def _prepare(polygon: Polygon, o: Point, d: Point):
    if d[0] == 0 and d[1] == 0:
        raise ValueError("ray direction is the zero vector")
    STATS.rays += 1
    arr = polygon_arrays(polygon)
    of, df = point_floats(o), point_floats(d)
    if arr is None or of is None or df is None:
        return None
    return arr, of, df


def ray_first_hit_fast(polygon: Polygon, o: Point, d: Point, /) -> Hit:
    """Same result as :meth:`Polygon.ray_first_hit`: the first boundary point met by the open
    ray ``o + lam*d, lam > 0`` (a touch counts), as the same exact :class:`Hit`.

    Method: float sides of all vertices w.r.t. the ray line with a proven bound (exact where
    uncertain), then the crossing edges ordered by a certified lower bound on their hit
    parameter; only those that could beat the best exact hit so far are evaluated exactly.
    Time: O(n) numpy work plus exact work on the uncertain vertices and on the candidates.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> ray_first_hit_fast(P, (1, 1), (1, 0))
    Hit(param=mpq(3,1), point=(mpq(4,1), mpq(1,1)), vertex=None, edge=1)
    """
    prep = _prepare(polygon, o, d)
    if prep is None:
        if FAST_PATHS and (_has_real(o) or _has_real(d)):
            return ray_first_hit_ball(polygon, o, d)
        STATS.reference_fallbacks += 1
        return polygon.ray_first_hit(o, d)
    arr, of, df = prep
    hit = _first_hit(polygon, arr, o, d, of, df, exit_only=False)
    if hit is None:
        raise ValueError(f"the ray from {format_point(o)} meets no boundary: is the origin "
                         "inside the polygon?")
    return hit


def _has_real(p: Point) -> bool:
    from ..numbers.algebraic.real import is_real

    return is_real(p[0]) or is_real(p[1])


def ray_first_hit_ball(polygon: Polygon, o: Point, d: Point, /) -> Hit:
    """:meth:`Polygon.ray_first_hit` for an origin or a direction with
    :class:`~exactstreet.numbers.algebraic.Real` coordinates (a window's cut seen from a point
    after a metric step): the same exact :class:`Hit`, found through balls (Lemma 5 below)
    instead of one exact side per vertex.

    **Lemma 5.**  Let ``|o_i - fo_i| <= r_o`` and ``|d_i - fd_i| <= r_d`` (max norm; the balls
    of :func:`point_ball`), ``D = max |fd_i|``, ``M = max(mv_k, max |fo_i|)`` for vertex ``k``.
    Then the exact side ``S = d_x (v_y - o_y) - d_y (v_x - o_x)`` and the double evaluation
    ``F`` of the same expression on ``fd``, ``fo`` and the double of ``v`` satisfy
    ``|S - F| <= 32 u D M + 8 (r_d (M + r_o) + D r_o)``: replacing ``d`` by ``fd`` changes
    ``S`` by at most ``r_d (|v_x - o_x| + |v_y - o_y|) <= 4.01 r_d (M + r_o)``, replacing ``o``
    by ``fo`` by at most ``2 D r_o``, and the rest is the bound of the rational case (the
    centres are doubles, so only ``v`` is converted); the factor 8 instead of 4.01 and 2
    absorbs the rounding of the bound itself.  The projection ``d . (v - o)`` obeys the same
    bound; the crossing intervals use ``64 u`` and twice the ball term.  So a vertex whose
    ``|F|`` exceeds the bound has the sign of ``F``; the others get an exact side.  Edge
    crossings are evaluated exactly by increasing certified lower bound of their parameter
    and pruned against a float above the best exact hit so far (an enclosure of it).

    Falls back to the reference when a ball is unavailable (a parameter-dependent value, input
    outside range (R)).  Time: O(n) numpy work plus exact work on the uncertain vertices and on
    the crossings that could come first.
    """
    from ..numbers.algebraic.real import enclosure
    from ..numbers.algebraic.real import sign as rsign

    arr = polygon_arrays(polygon)
    ob = point_ball(o) if arr is not None else None
    db = point_ball(d) if ob is not None else None
    if db is None or max(abs(db[0]), abs(db[1])) <= db[2]:
        STATS.reference_fallbacks += 1
        return polygon.ray_first_hit(o, d)
    assert arr is not None and ob is not None
    n = polygon.n
    verts = polygon.vertices
    xs, ys = arr.xs, arr.ys
    ox, oy, ro = ob
    dxf, dyf, rd = db
    mo = max(abs(ox), abs(oy))
    dm = max(abs(dxf), abs(dyf))
    mk = np.maximum(arr.mv, mo)
    extra = 8.0 * (rd * (mk + ro) + dm * ro)
    side = dxf * (ys - oy) - dyf * (xs - ox)
    sgn = certified_sign(side, RAY_FACTOR * (dm * mk) + extra)
    o0, o1, d0, d1 = o[0], o[1], d[0], d[1]
    zero: list[int] = []
    unsure = np.flatnonzero(sgn == 0).tolist()
    STATS.exact_sides += len(unsure)
    for k in unsure:
        v = verts[k]
        s = rsign(d0 * (v[1] - o1) - d1 * (v[0] - o0))
        sgn[k] = s
        if s == 0:
            zero.append(k)
    dd = d0 * d0 + d1 * d1
    best: Hit | None = None
    best_t: Any = None
    limit = float("inf")

    def above(t: Any) -> float:
        return float_above(enclosure(t, 40)[1])

    for k in zero:
        v = verts[k]
        t = (v[0] - o0) * d0 + (v[1] - o1) * d1
        if rsign(t) > 0 and (best_t is None or rsign(t - best_t) < 0):
            best, best_t = Hit(exact_div(t, dd), v, vertex=k), t
    if best_t is not None:
        limit = above(best_t)
    cand = np.flatnonzero(sgn * np.roll(sgn, -1) < 0)
    if not len(cand):
        return _no_hit(o) if best is None else best
    nx = (cand + 1) % n
    ta = dxf * (xs[cand] - ox) + dyf * (ys[cand] - oy)
    tb = dxf * (xs[nx] - ox) + dyf * (ys[nx] - oy)
    ba = RAY_FACTOR_WIDE * (dm * mk[cand]) + 2.0 * extra[cand]
    bb = RAY_FACTOR_WIDE * (dm * mk[nx]) + 2.0 * extra[nx]
    lo = np.minimum(ta - ba, tb - bb)
    hi = np.maximum(ta + ba, tb + bb)
    keep = hi > 0.0  # hi <= 0: the crossing is not beyond the origin
    cand, lo = cand[keep], lo[keep]
    order = np.argsort(lo, kind="stable")
    for e, low in zip(cand[order].tolist(), lo[order].tolist(), strict=True):
        if low > limit:
            break  # every later crossing is provably farther than the best exact hit
        STATS.exact_hits += 1
        a, b = polygon.edge(e)
        lam = ray_segment_hit(o, d, a, b)
        if lam is None:
            continue
        t = lam * dd
        if best_t is None or rsign(t - best_t) < 0:
            best, best_t = Hit(lam, (o0 + lam * d0, o1 + lam * d1), edge=e), t
            limit = above(t)
    return _no_hit(o) if best is None else best


def _no_hit(o: Point) -> Hit:
    raise ValueError(f"the ray from {format_point(o)} meets no boundary: is the origin "
                     "inside the polygon?")


def ray_first_exit_fast(polygon: Polygon, o: Point, d: Point, /) -> Hit:
    """Same result as :meth:`Polygon.ray_exit`: the first point where the ray from ``o`` leaves
    the closed polygon (grazing contacts do not stop it), as the same exact :class:`Hit`, and
    the same ``ValueError`` when ``o`` is outside or the ray starts out of the polygon.

    Time: O(n) numpy work plus exact work where the filters cannot certify.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    >>> ray_first_exit_fast(P, (2, 2), (-1, 0)).point  # from the reflex vertex, grazing none
    (mpq(0,1), mpq(2,1))
    """
    prep = _prepare(polygon, o, d)
    if prep is None:
        STATS.reference_fallbacks += 1
        return polygon.ray_exit(o, d)
    arr, of, df = prep
    feat = _boundary_feature_fast(polygon, arr, o, of)
    if feat is not None:
        if not polygon.starts_inside(feat, d):
            raise ValueError(f"the ray from {format_point(o)} starts out of the polygon")
    elif not _winding_fast(polygon, arr, o, of):
        raise ValueError(f"ray origin {format_point(o)} is outside the polygon")
    hit = _first_hit(polygon, arr, o, d, of, df, exit_only=True)
    if hit is None:  # pragma: no cover - a ray from inside a bounded polygon must leave it
        raise AssertionError("a ray from inside a bounded polygon must leave it")
    return hit


def ray_exits_fast(polygon: Polygon, origins: Sequence[Point],
                   directions: Sequence[Point], /) -> list[Hit]:
    """:func:`ray_first_exit_fast` for each pair ``(origins[i], directions[i])``.

    >>> P = Polygon.from_points([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> [h.edge for h in ray_exits_fast(P, [(1, 1), (1, 1)], [(1, 0), (0, 1)])]
    [1, 2]
    """
    if len(origins) != len(directions):
        raise ValueError(f"{len(origins)} origins but {len(directions)} directions")
    return [ray_first_exit_fast(polygon, o, d) for o, d in zip(origins, directions, strict=True)]


# -- points known to a radius: motions and Real query points (Lemma 4) ------------------------


def point_ball(p: Point, /, bits: int = 96) -> tuple[float, float, float] | None:
    """Doubles ``(fx, fy)`` and a float ``r`` with ``|p_x - fx| <= r`` and ``|p_y - fy| <= r``
    for an exact point ``p`` (rational or :class:`~exactstreet.numbers.algebraic.Real` coordinates),
    or ``None`` when a centre falls outside range (R) or no enclosure is available (a Real
    depending on free parameters).

    A rational coordinate is converted correctly rounded and its error computed exactly; a
    Real one is enclosed by certified ball arithmetic to width ``2**-bits``
    (:func:`~exactstreet.numbers.algebraic.enclosure`).  ``r`` is rounded up: a proven radius.

    >>> point_ball((1, Q(1, 3)))[2] > 0
    True
    """
    from ..numbers.algebraic.real import (  # layer 0; imported here to keep import cheap
        enclosure,
        is_real,
    )

    out: list[float] = []
    err = Q(0)
    for c in p:
        try:
            if is_real(c) and not c.is_rational():
                lo, hi = enclosure(c, bits)
                mid = (lo + hi) / 2
                half = (hi - lo) / 2
            else:
                mid = Q(enclosure(c, 0)[0]) if is_real(c) else Q(c)
                half = Q(0)
            f = to_float(mid)
        except (OverflowError, ArithmeticError, ValueError):
            return None
        except Exception:  # noqa: BLE001 - parameters, undecided: no filter, the exact path
            return None
        if not in_range(f) or (f == 0.0 and mid != 0):
            return None
        e = abs(mid - Q(f)) + half  # Q(float) is exact
        if e > err:
            err = e
        out.append(f)
    r = float_above(err) if err else 0.0
    return out[0], out[1], r


@dataclass(frozen=True)
class SegmentArrays:
    """Doubles of the end points of many closed segments with rational end points, for
    :func:`segments_maybe_meeting` (``ok``: both ends converted within range (R))."""

    ax: np.ndarray
    ay: np.ndarray
    bx: np.ndarray
    by: np.ndarray
    m: np.ndarray
    ok: np.ndarray


def segment_arrays(segments: Sequence[tuple[Point, Point]], /) -> SegmentArrays:
    """The :class:`SegmentArrays` of ``segments`` (each ``(a, b)``, rational, ``a == b``
    allowed).  Time: O(len(segments)) conversions."""
    k = len(segments)
    vals = np.zeros((k, 4), dtype=np.float64)
    ok = np.ones(k, dtype=bool)
    for i, (a, b) in enumerate(segments):
        try:
            row = [to_float(Q(c)) for c in (a[0], a[1], b[0], b[1])]
        except (OverflowError, TypeError, ValueError):
            ok[i] = False
            continue
        if all(in_range(f) and (f != 0.0 or c == 0)
               for f, c in zip(row, (a[0], a[1], b[0], b[1]), strict=True)):
            vals[i] = row
        else:
            ok[i] = False
    ax, ay, bx, by = (vals[:, j].copy() for j in range(4))
    m = np.maximum.reduce([np.abs(ax), np.abs(ay), np.abs(bx), np.abs(by)])
    return SegmentArrays(ax, ay, bx, by, m, ok)


def _ball_orientation(px: Any, py: Any, qx: Any, qy: Any, sx: Any, sy: Any, m: Any,
                      r: float) -> np.ndarray:
    """Certified signs of ``orientation(p, q, s)`` where the exact points are within ``r``
    (max norm) of doubles given, or are rationals whose doubles are given (Lemma 4 of
    ``docs/filters.md``): ``m`` bounds the doubles' magnitudes; 0 where uncertain."""
    det = (qx - px) * (sy - py) - (qy - py) * (sx - px)
    bound = (m * m) * ORIENT_FACTOR + 32.0 * r * (m + r)
    return certified_sign(det, bound)


def _query_balls(arrs: SegmentArrays, a: Point, b: Point) -> Any:
    """``(Ax, Ay, Bx, By, m, r)`` for the two query points against the rows of ``arrs``: ball
    centres, the magnitude bound per row and the larger radius; ``None`` when the fast paths
    are off or a point has no ball (the caller then keeps every row)."""
    if not FAST_PATHS:
        return None
    ba, bb = point_ball(a), point_ball(b)
    if ba is None or bb is None:
        return None
    Ax, Ay, ra = ba
    Bx, By, rb = bb
    mm = max(abs(Ax), abs(Ay), abs(Bx), abs(By))
    return Ax, Ay, Bx, By, np.maximum(arrs.m, mm), max(ra, rb)


def segments_maybe_meeting(arrs: SegmentArrays, a: Point, b: Point, /) -> np.ndarray:
    """Indices (increasing) of the segments of ``arrs`` that may meet the closed segment
    ``ab`` (exact end points, rational or Real; ``a != b``): every segment left out is proven
    disjoint from it.  A segment is left out when its end points are certified strictly on
    one side of the line ``ab``, or ``a`` and ``b`` strictly on one side of its line, or the
    bounding boxes are certified disjoint (Lemma 4); everything else is kept, so the caller
    decides it exactly as before.  All indices when ``a`` or ``b`` has no ball.

    Time: O(k) numpy work for k segments, plus two enclosures.
    """
    q = _query_balls(arrs, a, b)
    if q is None:
        return np.arange(len(arrs.ok))
    Ax, Ay, Bx, By, m, r = q
    s1 = _ball_orientation(Ax, Ay, Bx, By, arrs.ax, arrs.ay, m, r)
    s2 = _ball_orientation(Ax, Ay, Bx, By, arrs.bx, arrs.by, m, r)
    s3 = _ball_orientation(arrs.ax, arrs.ay, arrs.bx, arrs.by, Ax, Ay, m, r)
    s4 = _ball_orientation(arrs.ax, arrs.ay, arrs.bx, arrs.by, Bx, By, m, r)
    # boxes: rounding to nearest is monotone; the margin covers the conversion of the
    # segment's ends (2u of their magnitude), the ball radius and the roundings of the test
    e = 2.0**-50 * m + 2.0 * r
    sx_lo, sx_hi = np.minimum(arrs.ax, arrs.bx), np.maximum(arrs.ax, arrs.bx)
    sy_lo, sy_hi = np.minimum(arrs.ay, arrs.by), np.maximum(arrs.ay, arrs.by)
    apart = ((sx_hi < min(Ax, Bx) - e) | (sx_lo > max(Ax, Bx) + e)
             | (sy_hi < min(Ay, By) - e) | (sy_lo > max(Ay, By) + e))
    missed = arrs.ok & (((s1 * s2) > 0) | ((s3 * s4) > 0) | apart)
    return np.flatnonzero(~missed)


def _ball_margin(arr: PolygonArrays, ball: tuple[float, float, float]) -> np.ndarray:
    # per-vertex margin of Lemma 4's box tests: conversion of the vertex (2u of its
    # magnitude), the ball radius, and the roundings of the test itself
    px, py, r = ball
    return 2.0**-50 * np.maximum(arr.mv, max(abs(px), abs(py))) + 2.0 * r


def locate_ball(polygon: Polygon, p: Point, /) -> tuple[Location, tuple[str, int] | None] | None:
    """``(location, feature)`` of the exact point ``p`` (rational or
    :class:`~exactstreet.numbers.algebraic.Real` coordinates): the feature is
    :meth:`Polygon.boundary_feature`'s answer (the first vertex equal to ``p``, else the first
    edge containing it), the location :meth:`Polygon.locate`'s.  ``None`` when ``p`` has no
    ball or the polygon is outside range (R) (the caller runs the exact methods).

    Method (Lemma 4 of ``docs/filters.md``): a vertex can equal ``p`` only if its double lies
    within the margin of ``p``'s ball; ``p`` can lie on an edge only if the edge's box meets
    the ball and the orientation is not certified nonzero; the winding number's half-open
    comparisons and crossing signs are certified from the floats where the margin allows.
    Every uncertain case is decided by the same exact comparisons as the reference, in the
    same order.  Time: O(n) numpy work plus exact work on the uncertain vertices and edges.
    """
    if not FAST_PATHS:
        return None
    arr = polygon_arrays(polygon)
    ball = point_ball(p)
    if arr is None or ball is None:
        return None
    px, py, r = ball
    V, n = polygon.vertices, polygon.n
    e = _ball_margin(arr, ball)
    near_x = np.abs(arr.xs - px) <= e
    near_y = np.abs(arr.ys - py) <= e
    for k in np.flatnonzero(near_x & near_y).tolist():
        v = V[k]
        if v[0] == p[0] and v[1] == p[1]:
            return Location.BOUNDARY, ("vertex", k)
    ee = np.maximum(e, np.roll(e, -1))
    box = ((arr.xlo - ee <= px) & (px <= arr.xhi + ee)
           & (arr.ylo - ee <= py) & (py <= arr.yhi + ee))
    cand = np.flatnonzero(box)
    if len(cand):
        nx = (cand + 1) % n
        m = np.maximum(arr.me[cand], max(abs(px), abs(py)))
        s = _ball_orientation(arr.xs[cand], arr.ys[cand], arr.xs[nx], arr.ys[nx], px, py, m, r)
        for k in cand[s == 0].tolist():
            STATS.exact_sides += 1
            if on_segment(p, *polygon.edge(k)):
                return Location.BOUNDARY, ("edge", k)
    # winding number, half-open rule of Polygon.locate; p is on no edge
    cmp = (arr.ys > py + e).astype(np.int8) - (arr.ys < py - e).astype(np.int8)
    for k in np.flatnonzero(cmp == 0).tolist():
        vy = V[k][1]
        cmp[k] = 1 if vy > p[1] else (-1 if vy < p[1] else 0)
    cnext = np.roll(cmp, -1)
    up = (cmp <= 0) & (cnext > 0)
    down = (cnext <= 0) & (cmp > 0)
    cand = np.flatnonzero(up | down)
    winding = 0
    if len(cand):
        nx = (cand + 1) % n
        m = np.maximum(arr.me[cand], max(abs(px), abs(py)))
        s = _ball_orientation(arr.xs[cand], arr.ys[cand], arr.xs[nx], arr.ys[nx], px, py, m, r)
        for pos in np.flatnonzero(s == 0).tolist():
            STATS.exact_sides += 1
            c = cross(*polygon.edge(int(cand[pos])), p)
            s[pos] = 1 if c > 0 else (-1 if c < 0 else 0)
        is_up = up[cand]
        winding = int(np.count_nonzero(is_up & (s > 0)) - np.count_nonzero(~is_up & (s < 0)))
    return (Location.INTERIOR if winding else Location.EXTERIOR), None


def point_sides(polygon: Polygon, o: Point, d: Point, /
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Certified signs of ``dx (vy - oy) - dy (vx - ox)`` for every vertex ``v`` (the side of
    ``v`` with respect to the line through ``o`` along ``d``), ``0`` where the filter cannot
    certify (the caller decides those exactly), with certified enclosures ``lo < t < hi`` of
    the projections ``t = dx (vx - ox) + dy (vy - oy)``; ``None`` without balls for ``o`` and
    ``d``.  ``o`` and ``d`` may have :class:`~exactstreet.numbers.algebraic.Real` coordinates.

    Bound (Lemma 4 of ``docs/filters.md``): Lemma 2's ``32 u D M`` for the balls' centres plus
    ``8 (r_d + r_o)(M + D + r_d + r_o)`` for their radii.  Time: O(n) numpy work.
    """
    if not FAST_PATHS:
        return None
    arr = polygon_arrays(polygon)
    bo, bd = point_ball(o), point_ball(d)
    if arr is None or bo is None or bd is None:
        return None
    ox, oy, ro = bo
    dx, dy, rd = bd
    big_d = max(abs(dx), abs(dy))
    if big_d == 0.0:
        return None
    m = np.maximum(arr.mv, max(abs(ox), abs(oy)))
    side = dx * (arr.ys - oy) - dy * (arr.xs - ox)
    rr = rd + ro
    bound = (big_d * m) * RAY_FACTOR + 8.0 * rr * (m + big_d + rr)
    proj = dx * (arr.xs - ox) + dy * (arr.ys - oy)
    # interval ends: twice the bound survives the rounding of proj -+ bound (Lemma 2)
    return certified_sign(side, bound), proj - 2.0 * bound, proj + 2.0 * bound


def real_interval(x: Any, /, bits: int = 64) -> tuple[float, float] | None:
    """Doubles ``lo <= x <= hi`` for an exact number ``x`` (rational or
    :class:`~exactstreet.numbers.algebraic.Real`), or ``None`` (no enclosure, or beyond the double
    range).  Certified: a ball enclosure rounded outward by one ulp each way."""
    from ..numbers.algebraic.real import enclosure, is_real

    if not FAST_PATHS:
        return None
    try:
        lo, hi = enclosure(x, bits) if is_real(x) else (Q(x), Q(x))
        return (float(np.nextafter(to_float(Q(lo)), -np.inf)),
                float(np.nextafter(to_float(Q(hi)), np.inf)))
    except Exception:  # noqa: BLE001 - parameters, undecided, overflow: the exact path
        return None


def vertex_pair_arrays(polygon: Polygon, ia: np.ndarray, ib: np.ndarray, /
                       ) -> SegmentArrays | None:
    """The :class:`SegmentArrays` of the segments ``V[ia[j]] V[ib[j]]`` (vertex index arrays),
    from the polygon's cached doubles: O(len(ia)) numpy work, no conversion.  ``None`` when
    the polygon is outside range (R)."""
    arr = polygon_arrays(polygon)
    if arr is None:
        return None
    return SegmentArrays(arr.xs[ia], arr.ys[ia], arr.xs[ib], arr.ys[ib],
                         np.maximum(arr.mv[ia], arr.mv[ib]), np.ones(len(ia), dtype=bool))


def subset_arrays(arrs: SegmentArrays, keep: np.ndarray, /) -> SegmentArrays:
    """The rows ``keep`` (a boolean mask or indices) of ``arrs``, in order."""
    return SegmentArrays(arrs.ax[keep], arrs.ay[keep], arrs.bx[keep], arrs.by[keep],
                         arrs.m[keep], arrs.ok[keep])


def lines_maybe_meeting(arrs: SegmentArrays, a: Point, b: Point, /) -> np.ndarray:
    """Indices (increasing) of the rows of ``arrs`` whose *line* (through the row's two end
    points, which must differ) may meet the closed segment ``ab`` (exact end points, rational
    or Real; ``a == b`` allowed: a point): every row left out is proven to have ``a`` and
    ``b`` strictly on one side of its line, so no part of the line (no ray on it either)
    meets ``ab``.  The test is the one of :func:`segments_maybe_meeting` that puts the query
    points against the row's line (Lemma 4: certified orientation signs; a sign not
    certified keeps the row).  All indices when ``a`` or ``b`` has no ball.

    Time: O(k) numpy work for k rows, plus two enclosures.
    """
    q = _query_balls(arrs, a, b)
    if q is None:
        return np.arange(len(arrs.ok))
    Ax, Ay, Bx, By, m, r = q
    s3 = _ball_orientation(arrs.ax, arrs.ay, arrs.bx, arrs.by, Ax, Ay, m, r)
    s4 = _ball_orientation(arrs.ax, arrs.ay, arrs.bx, arrs.by, Bx, By, m, r)
    return np.flatnonzero(~(arrs.ok & ((s3 * s4) > 0)))
