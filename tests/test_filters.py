"""The float-filtered queries of :mod:`exactstreet.geometry.filters` agree exactly with their
references in :mod:`exactstreet.geometry.polygon` (``test_alternatives_*``), their error bounds hold
(``test_bound_*``), and the filters do give up, and fall back exactly, where they must."""

from __future__ import annotations

import gc
from fractions import Fraction
from functools import cmp_to_key

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.errors import InvalidPolygonError
from exactstreet.geometry import filters, floats, rayshoot, simplicity_filtered
from exactstreet.geometry.kernel import SegmentsRelation, segments_relation
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.simplicity import adjacent_violation, find_simplicity_violation
from exactstreet.numbers.rational import Q

U = Fraction(1, 2**53)


# -- generators: valid by construction, then pushed towards degeneracies ------------------------


def _half(v) -> int:
    return 0 if (v[1] > 0 or (v[1] == 0 and v[0] > 0)) else 1


def _angle_cmp(u, v) -> int:
    if _half(u) != _half(v):
        return _half(u) - _half(v)
    c = u[0] * v[1] - u[1] * v[0]
    return -1 if c > 0 else (1 if c < 0 else 0)


def _primitive(v):
    from math import gcd

    g = gcd(v[0], v[1])
    return (v[0] // g, v[1] // g)


@st.composite
def star_polygons(draw, min_size=3, max_size=40, coord=6):
    """A star-shaped polygon around the origin: distinct integer directions sorted by exact
    angle (every angular gap below pi, so the polygon is simple and the origin interior), each
    scaled by a positive rational radius.  Shrinks towards few directions and radius 1."""
    vec = st.tuples(st.integers(-coord, coord), st.integers(-coord, coord))
    dirs = draw(st.lists(vec.filter(lambda v: v != (0, 0)).map(_primitive),
                         min_size=min_size, max_size=max_size, unique=True))
    dirs = sorted(dirs, key=cmp_to_key(_angle_cmp))
    for k in range(len(dirs)):
        u, v = dirs[k - 1], dirs[k]
        if u[0] * v[1] - u[1] * v[0] <= 0:  # a gap of pi or more: not star-shaped from 0
            dirs = sorted(set(dirs) | {(1, 0), (0, 1), (-1, 0), (0, -1)},
                          key=cmp_to_key(_angle_cmp))
            break
    radii = draw(st.lists(st.one_of(st.just(Fraction(1)),
                                    st.fractions(min_value=Fraction(1, 4), max_value=4,
                                                 max_denominator=12)),
                          min_size=len(dirs), max_size=len(dirs)))
    return [(Q(r) * a, Q(r) * b) for (a, b), r in zip(dirs, radii, strict=True)]


def _subdivide(pts, ks):
    """Insert the midpoint of each edge in ``ks``: collinear vertices (straight angles)."""
    out = []
    n = len(pts)
    for k in range(n):
        out.append(pts[k])
        if k in ks:
            a, b = pts[k], pts[(k + 1) % n]
            out.append(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
    return out


def _transform(pts, scale, shift):
    return [(x * scale + shift, y * scale + shift) for x, y in pts]


@st.composite
def degenerate_polygons(draw, max_size=30):
    """Valid polygons aimed at the filters' hard cases: collinear runs, huge and tiny scales,
    large offsets with small features."""
    pts = draw(star_polygons(max_size=max_size))
    ks = draw(st.sets(st.integers(0, len(pts) - 1), max_size=len(pts)))
    pts = _subdivide(pts, ks)
    scale = draw(st.sampled_from([Q(1), Q(1, 3), Q(2) ** 118, Q(1, 2**118), Q(7, 2**60)]))
    shift = draw(st.sampled_from([Q(0), Q(2) ** 100, Q(1, 3), -Q(2) ** 60]))
    return _transform(pts, scale, shift)


def _valid_input(pts) -> bool:
    if len(pts) < 3 or len(set(pts)) != len(pts):
        return False
    a, b = pts[0], pts[1]
    return any((b[0] - a[0]) * (p[1] - a[1]) != (b[1] - a[1]) * (p[0] - a[0]) for p in pts[2:])


def _really_violates(pts, report) -> bool:
    msg, (i, j) = report
    n = len(pts)
    if (j - i) % n == 1 or (i - j) % n == 1:  # a spike at the shared vertex
        k = j if (j - i) % n == 1 else i
        return adjacent_violation(pts, k) is not None
    rel = segments_relation(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
    return rel != SegmentsRelation.DISJOINT and msg.startswith(("edges", "vertex"))


def _agree_simplicity(pts) -> None:
    ref = find_simplicity_violation(pts)
    fast = simplicity_filtered.find_simplicity_violation_fast(pts)
    assert (ref is None) == (fast is None), (ref, fast)
    if fast is not None:
        assert _really_violates(pts, fast), fast


# -- (a)/(b) simplicity: valid and near-degenerate polygons -------------------------------------


@given(star_polygons())
def test_alternatives_simplicity_on_stars(pts):
    assert simplicity_filtered.find_simplicity_violation_fast(pts) is None
    assert find_simplicity_violation(pts) is None


@settings(max_examples=n_examples(60))
@given(degenerate_polygons())
def test_alternatives_simplicity_on_degenerate_polygons(pts):
    _agree_simplicity(pts)


# -- (c) simplicity: every kind of violation -----------------------------------------------------


@st.composite
def broken_polygons(draw):
    """A valid star polygon broken on purpose: crossing (two vertices swapped), touching (a
    vertex moved onto another edge, or to 2**-100 beside it), overlap (two vertices moved into
    another edge), spike (an inserted fold-back)."""
    pts = draw(star_polygons(min_size=5, max_size=25))
    n = len(pts)
    kind = draw(st.sampled_from(["swap", "touch", "near", "overlap", "spike"]))
    k = draw(st.integers(0, n - 1))
    j = draw(st.integers(0, n - 1))
    pts = list(pts)
    a, b = pts[j], pts[(j + 1) % n]
    if kind == "swap":
        pts[k], pts[j] = pts[j], pts[k]
    elif kind in ("touch", "near"):
        t = Q(draw(st.integers(1, 9)), 10)
        p = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        if kind == "near":
            eps = Q(draw(st.sampled_from([1, -1])), 2**100)
            p = (p[0] - eps * (b[1] - a[1]), p[1] + eps * (b[0] - a[0]))
        pts[k] = p
    elif kind == "overlap":
        pts[k] = (a[0] + (b[0] - a[0]) / 3, a[1] + (b[1] - a[1]) / 3)
        pts[(k + 1) % n] = (a[0] + 2 * (b[0] - a[0]) / 3, a[1] + 2 * (b[1] - a[1]) / 3)
    else:
        w, u = pts[k], pts[k - 1]
        pts.insert(k + 1, (w[0] + (u[0] - w[0]) / 2, w[1] + (u[1] - w[1]) / 2))
    scale = draw(st.sampled_from([Q(1), Q(2) ** 110, Q(1, 2**110)]))
    return _transform(pts, scale, Q(0))


@settings(max_examples=n_examples(75, full=150))
@given(broken_polygons())
@example([(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)])  # vertex 3 on edge 0
@example([(0, 0), (4, 0), (4, 4), (3, 0), (1, 0), (0, 4)])  # edges 0 and 3 overlap
@example([(0, 0), (4, 0), (2, 0), (2, 4)])  # spike at vertex 1
def test_alternatives_simplicity_on_broken_polygons(pts):
    pts = [(Q(x), Q(y)) for x, y in pts]
    if _valid_input(pts):
        _agree_simplicity(pts)


def test_every_violation_kind_is_reported():
    cases = {
        "cross": [(0, 0), (4, 4), (4, 0), (0, 4)],
        "touch": [(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)],
        "overlap": [(0, 0), (4, 0), (4, 4), (3, 0), (1, 0), (0, 4)],
        "spike": [(0, 0), (4, 0), (2, 0), (2, 4)],
    }
    # an overlap always comes with endpoint touches: either pair may be the one reported
    words = {"cross": ("cross",), "touch": ("touches",), "overlap": ("overlap", "touches"),
             "spike": ("spike",)}
    for name, raw in cases.items():
        pts = [(Q(x), Q(y)) for x, y in raw]
        fast = simplicity_filtered.find_simplicity_violation_fast(pts)
        assert fast is not None and any(w in fast[0] for w in words[name]), (name, fast)
        assert _really_violates(pts, fast)


def test_large_polygons_go_through_the_fast_path():
    comb = [(0, 0), (400, 0)]
    for i in reversed(range(100)):
        comb += [(4 * i + 3, 1), (4 * i + 3, 10), (4 * i + 1, 10), (4 * i + 1, 1)]
    P = Polygon.from_points(comb)
    assert P.n == 402
    bad = list(comb)
    bad[5] = (bad[5][0], 0)  # a tooth corner dropped onto the floor: touches edge 0
    with pytest.raises(InvalidPolygonError) as err:
        Polygon.from_points(bad)
    assert _really_violates([(Q(x), Q(y)) for x, y in bad], (str(err.value), err.value.edges))


# -- the filters do give up where they must, and the fallback is right --------------------------


def test_fallback_counted_near_degenerate_simplicity():
    """A slanted floor and tooth tips 2**-100 above it: the bounding boxes overlap and the
    float orientation cannot separate, so the pairs are decided exactly."""
    eps = Q(1, 2**100)

    def comb(lift):
        pts = [(Q(0), Q(0)), (Q(100), Q(1)), (Q(100), Q(10))]
        for i in reversed(range(20)):
            x = Q(4 * i + 2)
            pts += [(x + 2, Q(10)), (x + 1, (x + 1) / 100 + lift), (x, Q(10))]
        return pts + [(Q(0), Q(10))]

    filters.STATS.reset()
    assert simplicity_filtered.find_simplicity_violation_fast(comb(eps)) is None
    assert filters.STATS.exact_pairs >= 20
    assert find_simplicity_violation(comb(eps)) is None
    filters.STATS.reset()
    touching = comb(Q(0))  # every tip exactly on the floor
    report = simplicity_filtered.find_simplicity_violation_fast(touching)
    assert report is not None and "touches edge 0" in report[0]
    _agree_simplicity(touching)
    _agree_simplicity(comb(-eps))  # every tip 2**-100 below the floor: crossings


def _rays_for(P: Polygon):
    """Street rays (edge extensions beyond reflex vertices), rays along edges, rays through
    every other vertex from vertex 0, and from an interior point towards every vertex."""
    rays = []
    n = P.n
    for k in range(n):
        v, a, b = P.vertices[k], P.vertices[k - 1], P.vertices[(k + 1) % n]
        if P.is_reflex(k):
            rays += [(v, (v[0] - a[0], v[1] - a[1])), (v, (v[0] - b[0], v[1] - b[1]))]
        rays.append((v, (b[0] - v[0], b[1] - v[1])))
    v0 = P.vertices[0]
    for w in P.vertices[2:-1]:
        rays.append((v0, (w[0] - v0[0], w[1] - v0[1])))
    return rays


def _agree_ray(P, o, d) -> None:
    for fast, ref in ((filters.ray_first_hit_fast, P.ray_first_hit),
                      (filters.ray_first_exit_fast, P.ray_exit)):
        try:
            want = ref(o, d)
        except ValueError as exc:
            with pytest.raises(ValueError) as got:
                fast(P, o, d)
            assert str(got.value) == str(exc)
            continue
        assert fast(P, o, d) == want


@settings(max_examples=n_examples(40))
@given(star_polygons(max_size=24))
def test_alternatives_rays_on_stars(pts):
    P = Polygon.from_points(pts)
    for o, d in _rays_for(P):
        _agree_ray(P, o, d)
    for w in P.vertices:  # from the interior point 0 through each vertex (grazing or not)
        _agree_ray(P, (Q(0), Q(0)), w)
        _agree_ray(P, (Q(0), Q(0)), (w[0] + 1, w[1]))


@settings(max_examples=n_examples(40))
@given(degenerate_polygons(max_size=16), st.integers(-3, 3), st.integers(-3, 3))
def test_alternatives_rays_on_degenerate_polygons(pts, i, j):
    P = Polygon.from_points(pts)
    for o, d in _rays_for(P):
        _agree_ray(P, o, d)
    c = pts[0]  # a boundary origin and an outside one: both must raise alike
    _agree_ray(P, c, (Q(i), Q(j)) if (i, j) != (0, 0) else (Q(1), Q(0)))
    far = (c[0] * 1000 + 7, c[1] * 1000 + 7)
    _agree_ray(P, far, (Q(1), Q(1)))


def test_rays_along_collinear_runs_fall_back_exactly():
    """Non-dyadic coordinates: the vertices on the ray line are uncertain in floats."""
    teeth = 30
    pts = [(Q(0), Q(0)), (Q(4 * teeth), Q(0))]
    for i in reversed(range(teeth)):
        pts += [(Q(4 * i + 3), Q(1)), (Q(4 * i + 3), Q(10)), (Q(4 * i + 1), Q(10)),
                (Q(4 * i + 1), Q(1))]
    pts = [(x / 3, y / 3) for x, y in pts]
    P = Polygon.from_points(pts)
    filters.STATS.reset()
    for o, d in _rays_for(P):
        _agree_ray(P, o, d)
    assert filters.STATS.exact_sides > 0


def test_integer_grid_needs_no_exact_side():
    """Integer coordinates satisfy Lemma 3: the float sides are exact, zero included."""
    teeth = 30
    pts = [(0, 0), (4 * teeth, 0)]
    for i in reversed(range(teeth)):
        pts += [(4 * i + 3, 1), (4 * i + 3, 10), (4 * i + 1, 10), (4 * i + 1, 1)]
    P = Polygon.from_points(pts)
    filters.STATS.reset()
    for o, d in _rays_for(P):
        _agree_ray(P, o, d)
    assert filters.STATS.exact_sides == 0


def test_ray_grazing_and_through_vertices():
    # a reflex notch: rays from the interior grazing the reflex vertex (2, 2)
    P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    for o, d in [((1, 1), (1, 1)), ((0, 4), (1, -1)), ((3, 1), (-1, 1)), ((1, 3), (1, -1)),
                 ((Q(1, 3), Q(1, 3)), (Q(5, 3), Q(5, 3))), ((1, 1), (3, 1)), ((0, 0), (1, 0)),
                 ((2, 2), (1, 0)), ((2, 2), (0, 1)), ((2, 2), (-1, -1)), ((2, 2), (1, 1))]:
        _agree_ray(P, (Q(o[0]), Q(o[1])), (Q(d[0]), Q(d[1])))
    with pytest.raises(ValueError):
        filters.ray_first_hit_fast(P, (Q(1), Q(1)), (Q(0), Q(0)))


def test_extreme_coordinates():
    for scale in (Q(2) ** 127 / 5, Q(1, 2**127), Q(3, 2**126)):
        pts = [(x * scale, y * scale) for x, y in
               [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4), (0, 3), (0, 1)]]
        _agree_simplicity(pts)
        P = Polygon.from_points(pts)
        for o, d in _rays_for(P):
            _agree_ray(P, o, d)


def test_out_of_range_goes_to_the_reference():
    pts = [(Q(0), Q(0)), (Q(2) ** 300, Q(0)), (Q(0), Q(2) ** 300)]
    filters.STATS.reset()
    assert simplicity_filtered.find_simplicity_violation_fast(pts) is None
    P = Polygon.from_points(pts)
    assert filters.ray_first_exit_fast(P, (Q(1), Q(1)), (Q(1), Q(0))) == P.ray_exit((1, 1), (1, 0))
    assert filters.STATS.reference_fallbacks == 2


def test_batched_rays_and_cache_is_weak():
    # an L-shape no other test builds (other modules keep their own polygons alive, and those
    # may sit in the cache legitimately)
    P = Polygon.from_points([(0, 0), (28, 0), (28, 14), (14, 14), (14, 28), (0, 28)])
    rays = _rays_for(P)
    got = filters.ray_exits_fast(P, [o for o, _ in rays], [d for _, d in rays])
    assert got == [P.ray_exit(o, d) for o, d in rays]
    assert P in filters._CACHE
    del P, got
    gc.collect()
    assert len([k for k in filters._CACHE.keys() if k.n == 6 and k.vertices[2] == (28, 14)]) == 0


def test_locate_fast_agrees():
    P = Polygon.from_points([(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)])
    for x in range(-1, 6):
        for y in range(-1, 6):
            for p in ((Q(x), Q(y)), (Q(x, 2), Q(y, 2)), (Q(x, 3), Q(y, 3))):
                assert filters.locate_fast(P, p) == P.locate(p)


# -- the error bounds themselves (Lemmas 1 and 2 of docs/filters.md) ----------------------------


near_line = st.builds(
    lambda a, b, c, e, s: ((a, b), (a + s, b + s * 3), (a + 2 * s, b + 6 * s + e)),
    st.fractions(min_value=-(2**100), max_value=2**100, max_denominator=2**60),
    st.fractions(min_value=-(2**100), max_value=2**100, max_denominator=2**60),
    st.fractions(min_value=-1000, max_value=1000, max_denominator=2**40),
    st.sampled_from([Fraction(0), Fraction(1, 2**100), Fraction(-1, 2**80), Fraction(1, 3)]),
    st.fractions(min_value=Fraction(1, 2**30), max_value=2**60, max_denominator=2**30))


def _f(q) -> float:
    return q.numerator / q.denominator


@given(near_line)
@example(((Fraction(2**127 - 1), Fraction(1, 3)), (Fraction(-(2**127) + 1, 7), Fraction(5)),
          (Fraction(1, 2**127), Fraction(2**126, 3))))
def test_bound_orientation(tri):
    (ax, ay), (bx, by), (cx, cy) = tri
    exact = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    fx = [_f(v) for v in (ax, ay, bx, by, cx, cy)]
    det = (fx[2] - fx[0]) * (fx[5] - fx[1]) - (fx[3] - fx[1]) * (fx[4] - fx[0])
    m = max(abs(v) for v in (ax, ay, bx, by, cx, cy))
    assert abs(Fraction(det) - exact) <= 49 * U * m * m  # Lemma 1
    sign = int(floats.orientation_filter(*fx)[0])
    assert sign == 0 or sign == (exact > 0) - (exact < 0)


@given(near_line, st.tuples(st.integers(-(2**60), 2**60), st.integers(1, 2**40)))
def test_bound_ray_side_and_projection(tri, dq):
    (ox, oy), (vx, vy), _ = tri
    dx, dy = Fraction(dq[0], dq[1]), Fraction(dq[1], 3)
    f = [_f(v) for v in (ox, oy, vx, vy, dx, dy)]
    side = f[4] * (f[3] - f[1]) - f[5] * (f[2] - f[0])
    proj = f[4] * (f[2] - f[0]) + f[5] * (f[3] - f[1])
    bound = 21 * U * max(abs(dx), abs(dy)) * max(abs(v) for v in (ox, oy, vx, vy))
    assert abs(Fraction(side) - (dx * (vy - oy) - dy * (vx - ox))) <= bound  # Lemma 2
    assert abs(Fraction(proj) - (dx * (vx - ox) + dy * (vy - oy))) <= bound


def test_conversion_is_correctly_rounded():
    # the two neighbours of a half-way point, and the half-way point itself (ties to even)
    for q in (Q(2**54 + 3, 4), Q(2**54 + 1, 4), Q(2**54 + 2, 4), Q(1, 3), Q(-(2**127) + 1, 3)):
        f = floats.to_float(q)
        err = abs(Fraction(f) - Fraction(int(q.numerator), int(q.denominator)))
        for g in (np.nextafter(f, np.inf), np.nextafter(f, -np.inf)):
            assert err <= abs(Fraction(float(g)) - Fraction(int(q.numerator),
                                                           int(q.denominator)))


def test_an_underflowed_coordinate_is_outside_the_range():
    # 2^-1100 rounds to 0.0: the filters must not treat it as the exact 0 of Lemma 1
    tiny = Q(1, 2**1100)
    assert floats.float_array([Q(1), tiny]) is None
    assert filters.point_floats((tiny, Q(1))) is None
    assert filters.point_floats((Q(0), Q(1))) == (0.0, 1.0)


# -- the ray tree of exactstreet.geometry.rayshoot against the exact scan
# ---------------------------------


def _agree_tree(P, o, d) -> None:
    from exactstreet.geometry.rayshoot import ray_first_hit_tree

    try:
        want = P.ray_first_hit(o, d)
    except ValueError as exc:
        with pytest.raises(ValueError) as got:
            ray_first_hit_tree(P, o, d)
        assert str(got.value) == str(exc)
        return
    assert ray_first_hit_tree(P, o, d) == want


#: Both trees of rayshoot: the oriented boxes (the default, with the entry key of Lemma T4 and
#: without it, ``rayshoot.ENTRY_KEY``) and the baseline axis-box tree; the parameter is the pair
#: ``(rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY)`` for the test (set by the fixture, which gives
#: the test ``ORIENTED_TREE``).
TREES = pytest.mark.parametrize("oriented", [(True, True), (True, False), (False, False)],
                                ids=["oriented-entry", "oriented", "axis-boxes"], indirect=True)


_FIXED = [HealthCheck.function_scoped_fixture]  # the fixture below is the same for every example


@pytest.fixture
def oriented(request):
    # set once around the whole test, the same for all of a hypothesis test's examples
    old = rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY
    rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY = request.param
    yield request.param[0]
    rayshoot.ORIENTED_TREE, rayshoot.ENTRY_KEY = old


@TREES
@settings(max_examples=n_examples(40), suppress_health_check=_FIXED)
@given(pts=star_polygons(max_size=40))
def test_alternatives_tree_rays_on_stars(oriented, pts):
    P = Polygon.from_points(pts)
    for o, d in _rays_for(P):
        _agree_tree(P, o, d)
    for w in P.vertices:  # from the interior point 0 through each vertex (grazing or not)
        _agree_tree(P, (Q(0), Q(0)), w)
        _agree_tree(P, (Q(0), Q(0)), (w[0] + 1, w[1]))


@TREES
@settings(max_examples=n_examples(20, full=40), suppress_health_check=_FIXED)
@given(pts=degenerate_polygons(max_size=30), i=st.integers(-3, 3), j=st.integers(-3, 3))
def test_alternatives_tree_rays_on_degenerate_polygons(oriented, pts, i, j):
    """Collinear runs, huge and tiny scales (outside range (R): the scan's fallback)."""
    P = Polygon.from_points(pts)
    for o, d in _rays_for(P):
        _agree_tree(P, o, d)
    c = pts[0]
    _agree_tree(P, c, (Q(i), Q(j)) if (i, j) != (0, 0) else (Q(1), Q(0)))
    _agree_tree(P, (c[0] * 1000 + 7, c[1] * 1000 + 7), (Q(1), Q(1)))


def _spiky_star(n, seed, side=60, den=1):
    """The star of benchmarks/bench_visibility.py, small: ``n`` points of a square's perimeter
    (distinct directions), each scaled by a radius 45..100 (``/ den``): long oblique spikes
    side by side, the family whose axis boxes every ray crosses."""
    import random

    from exactstreet.streets.builders import square_star

    return [(Q(x, den), Q(y, den)) for x, y in square_star(n, random.Random(seed), side)]


@TREES
@settings(max_examples=n_examples(5, full=12), deadline=None, suppress_health_check=_FIXED)
@given(n=st.integers(70, 240), seed=st.integers(0, 2**16), den=st.sampled_from([1, 3]))
def test_alternatives_tree_rays_on_star_spikes(oriented, n, seed, den):
    """Star spikes (the issue-18 family), integer and non-dyadic: the street rays of every
    reflex vertex, rays along every edge, from the centre through every vertex (an exact zero
    side at each) and just beside it, all exactly the scan's answer."""
    P = Polygon.from_points(_spiky_star(n, seed, den=den))
    for o, d in _rays_for(P):
        _agree_tree(P, o, d)
    for w in P.vertices:
        _agree_tree(P, (Q(0), Q(0)), w)
        _agree_tree(P, (Q(0), Q(0)), (w[0] * 1000 + 1, w[1] * 1000))
    if oriented:  # the oriented boxes were certified and answered the shots themselves
        tree = rayshoot.ray_tree(P)
        assert isinstance(tree, rayshoot.OrientedTree)
        assert tree.oriented == len(tree.kids)
        assert tree.answered > tree.gave_up


def _exact_orient(a, b, c):
    ax, ay, bx, by, cx, cy = (Fraction(v) for v in (*a, *b, *c))
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@settings(max_examples=n_examples(30), deadline=None)
@given(pts=st.one_of(degenerate_polygons(max_size=30), star_polygons(max_size=40)))
def test_oriented_boxes_contain_their_vertices(pts):
    """Lemma T2's premise, checked in exact arithmetic: every node's quadrilateral is convex
    and counter-clockwise (or its axis box) and holds the doubles of all its edges' endpoints
    (strictly inside when certified, inside the closed box otherwise); its magnitude ``bm``
    bounds its corners and vertices; every edge is in exactly one leaf."""
    _check_oriented_boxes(Polygon.from_points(pts))


@pytest.mark.parametrize("den", [1, 3])
def test_oriented_boxes_contain_their_vertices_on_spikes_and_combs(den):
    _check_oriented_boxes(Polygon.from_points(_spiky_star(150, 7, den=den)))
    _check_oriented_boxes(Polygon.from_points(_comb_teeth(30, den)))


def _check_oriented_boxes(P):
    arr = filters.polygon_arrays(P)
    if arr is None:
        return
    tree = rayshoot.OrientedTree(P, arr)
    n = P.n
    leaves = sorted(e for lf in tree.leaf if lf is not None for e in lf)
    assert leaves == list(range(n))

    def edges(i):
        if tree.kids[i] is None:
            return tree.leaf[i]
        a, b = tree.kids[i]
        return edges(a) + edges(b)

    for i in range(len(tree.kids)):
        qs = [(tree.cx[c][i], tree.cy[c][i]) for c in range(4)]
        es = edges(i)
        vs = {v for e in es for v in (e, (e + 1) % n)}
        m = max(max(abs(x), abs(y)) for x, y in qs)
        assert tree.bm[i] >= max(m, max(arr.mv[v] for v in vs))
        turns = [_exact_orient(qs[c], qs[(c + 1) % 4], qs[(c + 2) % 4]) for c in range(4)]
        axis = qs[0][1] == qs[1][1] and qs[1][0] == qs[2][0] and qs[2][1] == qs[3][1] and (
            qs[3][0] == qs[0][0])
        for v in vs:
            p = (arr.xs[v], arr.ys[v])
            sides = [_exact_orient(qs[c], qs[(c + 1) % 4], p) for c in range(4)]
            if all(t > 0 for t in turns) and not axis:
                assert all(t > 0 for t in sides), (i, v)
            else:  # the axis box of the doubles
                assert axis and qs[0][0] <= p[0] <= qs[1][0] and qs[0][1] <= p[1] <= qs[2][1]


def _comb_teeth(teeth, den=1):
    pts = [(Q(0), Q(0)), (Q(4 * teeth), Q(0))]
    for i in reversed(range(teeth)):
        pts += [(Q(4 * i + 3), Q(1)), (Q(4 * i + 3), Q(10)), (Q(4 * i + 1), Q(10)),
                (Q(4 * i + 1), Q(1))]
    return [(x / den, y / den) for x, y in pts]


@TREES
@pytest.mark.parametrize("den", [1, 3])
def test_tree_rays_along_collinear_runs_and_through_vertices(oriented, den):
    """A comb whose tooth corners all lie on the line y = 1 (every street ray of a corner runs
    through all later corners), integer and non-dyadic (exact sides), with enough vertices
    that the tree has many levels."""
    P = Polygon.from_points(_comb_teeth(60, den))
    from exactstreet.geometry.rayshoot import TREE_STATS, ray_tree

    tree = ray_tree(P)
    assert tree is not None and len(tree.kids) > 15
    assert isinstance(tree, rayshoot.OrientedTree) == oriented
    TREE_STATS.reset()
    for o, d in _rays_for(P):
        _agree_tree(P, o, d)
    assert TREE_STATS.answered > 0


@TREES
def test_tree_gives_up_to_the_scan_with_the_same_answer(oriented, monkeypatch):
    """With no leaf budget every shot is handed to the scan; once the shots have cost more
    leaves than MEAN_LEAVES on average (here: any), after 32 shots the polygon skips the
    tree; the answers stay those of the exact scan throughout."""
    from exactstreet.geometry import rayshoot

    P = Polygon.from_points(_comb_teeth(40))
    monkeypatch.setattr(rayshoot, "LEAF_BUDGET", 0)
    monkeypatch.setattr(rayshoot, "MEAN_LEAVES", 0)
    rayshoot.TREE_STATS.reset()
    rays = _rays_for(P)
    assert len(rays) > 64
    for o, d in rays:
        _agree_tree(P, o, d)
    assert rayshoot.TREE_STATS.answered == 0
    assert rayshoot.ray_tree(P).gave_up == 32  # then it stopped trying


@TREES
@settings(max_examples=n_examples(30), suppress_health_check=_FIXED)
@given(pts=degenerate_polygons(max_size=30))
def test_alternatives_ray_hits_iter(oriented, pts):
    """rayshoot.ray_hits_iter through the tree (threshold forced down) lists exactly the hits
    of the reference Polygon.ray_hits: collinear runs, rays through vertices, crossings."""
    P = Polygon.from_points(pts)
    old = rayshoot.RAY_TREE_THRESHOLD
    rayshoot.RAY_TREE_THRESHOLD = 3
    try:
        for o, d in _rays_for(P) + [((Q(0), Q(0)), w) for w in P.vertices[:8]]:
            if d[0] == 0 and d[1] == 0:
                continue
            assert list(rayshoot.ray_hits_iter(P, o, d)) == P.ray_hits(o, d)
    finally:
        rayshoot.RAY_TREE_THRESHOLD = old


@TREES
def test_ray_hits_iter_along_a_grazing_comb(oriented):
    P = Polygon.from_points(_comb_teeth(40, 3))
    V = P.vertices
    for k in range(0, P.n, 3):
        v, w = V[k], V[(k + 1) % P.n]
        d = (v[0] - w[0], v[1] - w[1])
        assert list(rayshoot.ray_hits_iter(P, v, d)) == P.ray_hits(v, d)


# -- rays from or along points with algebraic coordinates (filters.ray_first_hit_ball) ----------


def _real_point(P: Polygon):
    """A point with algebraic coordinates near vertex 0: the centroid of three vertices moved
    by irrational fractions of the polygon's scale (inside or not: both answers are compared,
    a missing hit raises alike)."""
    from exactstreet.numbers.algebraic import sqrt

    a, b, c = P.vertices[0], P.vertices[1], P.vertices[2]
    s = max(abs(a[0] - b[0]), abs(a[1] - b[1]), abs(a[0] - c[0]), abs(a[1] - c[1]))
    return ((a[0] + b[0] + c[0]) / 3 + s * sqrt(2) / 97,
            (a[1] + b[1] + c[1]) / 3 + s * sqrt(3) / 89)


def _real_rays_for(P: Polygon):
    """Rays with algebraic coordinates: from the algebraic point ``p`` towards every vertex
    (through it: an exact zero side, the degenerate case) and along the street rays'
    directions; from every vertex away from ``p`` (a window's cut, as ground truth shoots
    it)."""
    p = _real_point(P)
    rays = []
    for w in P.vertices:
        d = (w[0] - p[0], w[1] - p[1])
        rays += [(p, d), (w, d)]
    rays += [(p, d) for _, d in _rays_for(P)[::3]]
    return rays


def _agree_ball(P, o, d) -> None:
    try:
        want = P.ray_first_hit(o, d)
    except ValueError as exc:
        with pytest.raises(ValueError) as got:
            filters.ray_first_hit_ball(P, o, d)
        assert str(got.value) == str(exc)
        return
    got = filters.ray_first_hit_ball(P, o, d)
    assert (got.vertex, got.edge) == (want.vertex, want.edge)
    assert got.point[0] == want.point[0] and got.point[1] == want.point[1]
    assert got.param == want.param


@settings(max_examples=n_examples(10))
@given(star_polygons(max_size=16))
def test_alternatives_ball_rays_on_stars(pts):
    P = Polygon.from_points(pts)
    before = floats.STATS.reference_fallbacks
    for o, d in _real_rays_for(P):
        if d[0] == 0 and d[1] == 0:
            continue
        _agree_ball(P, o, d)
    assert floats.STATS.reference_fallbacks == before  # the balls answered, not the reference


@settings(max_examples=n_examples(10))
@given(degenerate_polygons(max_size=14))
def test_alternatives_ball_rays_on_degenerate_polygons(pts):
    """Collinear runs, huge and tiny scales (outside range (R): the reference's answer)."""
    P = Polygon.from_points(pts)
    for o, d in _real_rays_for(P):
        if d[0] == 0 and d[1] == 0:
            continue
        _agree_ball(P, o, d)


@pytest.mark.parametrize("den", [1, 3])
def test_alternatives_ball_rays_along_collinear_runs(den):
    """A comb whose tooth corners lie on y = 1, shot from an algebraic point on that line's
    neighbourhood and from each corner away from it (through runs of grazed corners)."""
    from exactstreet.numbers.algebraic import sqrt

    P = Polygon.from_points(_comb_teeth(12, den))
    p = (Q(1, 2) / den + sqrt(2) / 1000, Q(1) / den)  # on the corners' line, algebraic x
    for w in P.vertices:
        d = (w[0] - p[0], w[1] - p[1])
        _agree_ball(P, p, d)
        _agree_ball(P, w, d)
    for d in ((Q(1), Q(0)), (sqrt(2), Q(0)), (Q(1), sqrt(2) / 1000)):
        _agree_ball(P, p, d)


def test_ball_rays_are_what_the_tree_answers_for_algebraic_rays():
    """ray_first_hit_tree (and so the window cuts of ground truth) hands an algebraic ray to
    the ball path, not to the O(n) exact scan."""
    from exactstreet.numbers.algebraic import sqrt

    P = Polygon.from_points(_comb_teeth(30))
    p = (Q(2) + sqrt(2) / 10, Q(5))
    before = floats.STATS.reference_fallbacks
    shots = 0
    for w in P.vertices[::5]:
        d = (w[0] - p[0], w[1] - p[1])
        try:
            want = P.ray_first_hit(w, d)
        except ValueError:
            with pytest.raises(ValueError):
                rayshoot.ray_first_hit_tree(P, w, d)
            continue
        assert rayshoot.ray_first_hit_tree(P, w, d) == want
        shots += 1
    assert shots > 5 and floats.STATS.reference_fallbacks == before
