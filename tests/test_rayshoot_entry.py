"""The oriented tree's entry key (Lemma T4, ``docs/scale.md`` §1d) against the reference
traversal (``rayshoot.ENTRY_KEY = False``: Lemmas T2 and T3 only) and against the exact scan.

Two kinds of check:

* the answers: every shot through the tree with the entry key returns exactly the reference
  traversal's :class:`Hit` and the scan's (the leaf budget lifted, so that the tree answers every
  shot itself instead of handing crowded ones to the scan, which would hide a wrong bound);
* the lemma itself, node by node in exact rational arithmetic: a node the bound skips holds no
  point of the open ray at or before the limit, and the key of a node it keeps is at most the
  exact projection of every point of the ray in the node's edges.
"""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import full_or, n_examples
from test_filters import _comb_teeth, _rays_for, _spiky_star, degenerate_polygons, star_polygons

from exactstreet.geometry import filters, rayshoot
from exactstreet.geometry.floats import to_float
from exactstreet.geometry.polygon import Polygon
from exactstreet.numbers.rational import Q


@pytest.fixture
def unbudgeted(monkeypatch):
    """Every shot answered by the tree (no leaf budget, no switch to the scan)."""
    monkeypatch.setattr(rayshoot, "LEAF_BUDGET", 10**9)
    monkeypatch.setattr(rayshoot, "MEAN_LEAVES", 10**9)
    monkeypatch.setattr(rayshoot, "ORIENTED_TREE", True)
    old = rayshoot.ENTRY_KEY
    yield
    rayshoot.ENTRY_KEY = old


def _shoot(P, o, d, entry):
    rayshoot.ENTRY_KEY = entry
    try:
        return rayshoot.ray_first_hit_tree(P, o, d, adaptive=False)
    except ValueError as exc:
        return ("ValueError", str(exc))


def _agree(P, rays):
    """New and old traversal give the same exact answer, and it is the scan's."""
    rayshoot.TREE_STATS.reset()
    for o, d in rays:
        if d[0] == 0 and d[1] == 0:
            continue
        new, old = _shoot(P, o, d, True), _shoot(P, o, d, False)
        assert new == old, (o, d)
        try:
            want = P.ray_first_hit(o, d)
        except ValueError as exc:
            want = ("ValueError", str(exc))
        assert new == want, (o, d)
    assert rayshoot.TREE_STATS.gave_up == 0


def _more_rays(P):
    """Rays from the centre through every vertex (an exact zero side at each) and just beside
    it, and axis-parallel rays from every vertex (the star's crowded case)."""
    rays = []
    for w in P.vertices:
        rays += [((Q(0), Q(0)), w), ((Q(0), Q(0)), (w[0] * 1000 + 1, w[1] * 1000))]
        rays += [(w, (Q(1), Q(0))), (w, (Q(0), Q(-1)))]
    return rays


_FIXED = [HealthCheck.function_scoped_fixture]


@settings(max_examples=n_examples(3, full=12), deadline=None, suppress_health_check=_FIXED)
@given(n=st.integers(70, 240), seed=st.integers(0, 2**16), den=st.sampled_from([1, 3]))
def test_alternatives_entry_key_on_star_spikes(unbudgeted, n, seed, den):
    P = Polygon.from_points(_spiky_star(n, seed, den=den))
    rays = _rays_for(P) + _more_rays(P)
    _agree(P, rays if n_examples(1, full=2) > 1 else rays[::2])


@settings(max_examples=n_examples(30), suppress_health_check=_FIXED)
@given(pts=st.one_of(degenerate_polygons(max_size=30), star_polygons(max_size=40)),
       i=st.integers(-3, 3), j=st.integers(-3, 3))
def test_alternatives_entry_key_on_generated_and_degenerate_polygons(unbudgeted, pts, i, j):
    """Collinear runs, rays along edges and through vertices, huge and tiny scales (outside
    range (R) both go to the scan's fallback)."""
    P = Polygon.from_points(pts)
    c = pts[0]
    extra = [(c, (Q(i), Q(j))), ((c[0] * 1000 + 7, c[1] * 1000 + 7), (Q(1), Q(1)))]
    _agree(P, _rays_for(P) + _more_rays(P)[:40] + extra)


@pytest.mark.parametrize("den", [1, 3])
def test_alternatives_entry_key_along_a_grazing_comb(unbudgeted, den):
    """Every street ray of a tooth corner runs along y = 1 through every later corner."""
    P = Polygon.from_points(_comb_teeth(60, den))
    _agree(P, _rays_for(P))


# -- Lemma T4 node by node, in exact arithmetic --------------------------------------------


def _edge_low(o, d, p, q):
    """The infimum of the projection ``d . (x - o)`` over the points ``x`` of the closed
    segment ``pq`` on the open ray from ``o`` along ``d``, or ``None`` when there is none."""
    def cross(u):
        return d[0] * (u[1] - o[1]) - d[1] * (u[0] - o[0])

    def dot(u):
        return d[0] * (u[0] - o[0]) + d[1] * (u[1] - o[1])

    cp, cq = cross(p), cross(q)
    if (cp > 0 and cq > 0) or (cp < 0 and cq < 0):
        return None
    if cp == 0 and cq == 0:
        tp, tq = dot(p), dot(q)
        return None if max(tp, tq) <= 0 else max(Fraction(0), min(tp, tq))
    s = cp / (cp - cq)
    x = (p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]))
    t = dot(x)
    return t if t > 0 else None


def _check_lemma(P, rays):
    arr = filters.polygon_arrays(P)
    if arr is None:
        return 0
    tree = rayshoot.OrientedTree(P, arr)
    V = [(Fraction(x), Fraction(y)) for x, y in P.vertices]
    n = P.n

    kids = tree.kids
    order = []  # the nodes, each after its children
    stack = [0]
    while stack:
        i = stack.pop()
        order.append(i)
        if kids[i] is not None:
            stack += kids[i]
    order.reverse()
    checked = 0
    for o, d in rays:
        of, df = filters.point_floats(o), filters.point_floats(d)
        if of is None or df is None or (d[0] == 0 and d[1] == 0):
            continue
        oq, dq = (Fraction(o[0]), Fraction(o[1])), (Fraction(d[0]), Fraction(d[1]))
        edge = [_edge_low(oq, dq, V[e], V[(e + 1) % n]) for e in range(n)]
        lows: list = [None] * len(kids)
        for i in order:  # the least over the node's edges
            ts = [edge[e] for e in tree.leaf[i]] if kids[i] is None else [
                lows[c] for c in kids[i]]
            ts = [t for t in ts if t is not None]
            lows[i] = min(ts) if ts else None
        first = [t for t in lows if t is not None and t > 0]
        limits = [math.inf]
        if first:  # the first hit's projection, rounded up as the search does, and above
            t_star = min(first)
            f = to_float(Q(t_star.numerator, t_star.denominator))
            limits += [math.nextafter(f, math.inf), 2.0 * f]
        D = max(abs(df[0]), abs(df[1]))
        mo = max(abs(of[0]), abs(of[1]))
        bound = tree._bounder_entry(of[0], of[1], df[0], df[1], D, mo)
        for limit in limits:
            for i, low in enumerate(lows):
                key = bound(i, limit)
                checked += 1
                if key is None:  # skipped: nothing of the ray in it at or before the limit
                    assert low is None or Fraction(limit) < low, (o, d, i, limit)
                elif low is not None:
                    assert Fraction(key) <= low, (o, d, i, key, low)
    return checked


@pytest.mark.parametrize("den", [1, 3])
def test_entry_key_bounds_every_node_on_spikes_and_combs(den):
    P = Polygon.from_points(_spiky_star(full_or(70, 120), 11, den=den))
    rays = _rays_for(P) + _more_rays(P)
    assert _check_lemma(P, rays[::full_or(8, 2)]) > 1000
    C = Polygon.from_points(_comb_teeth(full_or(12, 24), den))
    assert _check_lemma(C, (_rays_for(C) + _more_rays(C)[:40])[::full_or(3, 1)]) > 1000


@settings(max_examples=n_examples(20), deadline=None)
@given(pts=st.one_of(degenerate_polygons(max_size=24), star_polygons(max_size=30)))
def test_entry_key_bounds_every_node_on_generated_polygons(pts):
    P = Polygon.from_points(pts)
    _check_lemma(P, _rays_for(P)[:30] + _more_rays(P)[:24])


# -- street decisions: identical with and without the entry key --------------------------------


def _streets():
    """The bundled examples, the builders' and families' streets, and the benchmark's star."""
    import random

    from exactstreet.streets import builders, examples, families
    from exactstreet.streets.builders import square_star
    from exactstreet.streets.formats import parse_json
    from exactstreet.streets.street import Street

    out = [(name, lambda name=name: parse_json(examples.load(name)).street())
           for name in examples.names()]
    for k in (3, 12, 40):
        out += [(f"zigzag {k}", builders.zigzag_street(k).street),
                (f"spiral {k}", builders.spiral_street(k).street),
                (f"comb {k}", builders.comb_street(k).street)]
    out += [("staircase 12", families.staircase(12).street),
            ("funnel train 4", families.funnel_train(4).street)]
    for n, seed in ((100, 1), (300, 2), (301, 3)):
        pts = square_star(n, random.Random(seed), 60)
        out.append((f"star {n}", lambda pts=pts, n=n: Street.from_input(
            Polygon.from_points(pts), 0, n // 2)))
    return out


def test_alternatives_entry_key_street_decisions(unbudgeted, monkeypatch):
    """Every street of the suite's families and examples decided through the tree (its
    threshold forced down to 3 vertices) with and without the entry key: the same components
    (hits, trails, exits) and the same decision, reason and witness."""
    from exactstreet.streets import street as street_mod

    monkeypatch.setattr(street_mod, "FAST_RAYS_THRESHOLD", 3)
    seen = set()
    for name, make in _streets():
        got = []
        for entry in (True, False):
            rayshoot.ENTRY_KEY = entry
            S = make()  # a fresh polygon: its own tree
            got.append((street_mod.components(S.polygon), street_mod.decide_street(S)))
        assert got[0] == got[1], name
        seen.add(got[0][1].street)
    assert seen == {True, False}
