"""Brute-force references for :mod:`exactstreet.geometry.visibility` and
:mod:`exactstreet.robot.gaps`, and the private polygon generators of their tests.

Reference methods (all exact, none shares code with the sweep):

* point location: on-edge test, else the crossing number with the half-open rule;
* segment in polygon: split the segment at every boundary contact (every edge it crosses or
  touches, every vertex on it); each open piece between consecutive contacts meets no boundary,
  so it is wholly inside or wholly outside and its midpoint decides;
* exit of a ray: the same pieces along the ray, the first one whose midpoint is outside;
* the front edge of a sector: the nearest edge crossed by a rational ray strictly inside it;
* gaps: the definition, vertex by vertex (reflex, seen, ray continues past it, side of its edges).

Costs are O(n^3) and worse: small polygons only.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cmp_to_key

from hypothesis import strategies as st

from exactstreet.errors import InvalidPolygonError
from exactstreet.geometry.polygon import Polygon

F = Fraction


def _f(x) -> Fraction:
    """An exact ``Fraction`` with ``int`` parts (``Fraction(mpq)`` would keep ``mpz`` parts, which
    gmpy2 then refuses to compare with)."""
    return Fraction(int(x.numerator), int(x.denominator))


def _fp(p):
    return (_f(p[0]), _f(p[1]))


def _cr(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _on_seg(p, a, b):
    return (_cr(a, b, p) == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))


def _edges(pts):
    n = len(pts)
    return [(pts[k], pts[(k + 1) % n]) for k in range(n)]


def locate_reference(pts, p) -> str:
    """``"boundary"``, ``"interior"`` or ``"exterior"`` of point ``p`` for the vertex cycle
    ``pts`` (any orientation)."""
    pts = [_fp(v) for v in pts]
    p = _fp(p)
    inside = False
    for a, b in _edges(pts):
        if _on_seg(p, a, b):
            return "boundary"
        if (a[1] > p[1]) != (b[1] > p[1]):
            # x of the edge at height p.y, compared exactly with p.x
            x = a[0] + F(p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > p[0]:
                inside = not inside
    return "interior" if inside else "exterior"


def _contacts_on_line(pts, o, d):
    """Every parameter ``t`` where the line ``o + t*d`` meets the boundary at a single point of
    an edge (edge crossings and vertices), sorted; collinear edges give their endpoints."""
    ts = set()
    for v in pts:
        if _cr(o, (o[0] + d[0], o[1] + d[1]), v) == 0:
            ts.add(F((v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2))
    for a, b in _edges(pts):
        ex, ey = b[0] - a[0], b[1] - a[1]
        den = d[0] * ey - d[1] * ex
        if den == 0:
            continue
        t = F((a[0] - o[0]) * ey - (a[1] - o[1]) * ex) / den
        mu = F((a[0] - o[0]) * d[1] - (a[1] - o[1]) * d[0]) / den
        if 0 <= mu <= 1:
            ts.add(t)
    return sorted(ts)


def _at(o, d, t):
    return (o[0] + t * d[0], o[1] + t * d[1])


def segment_in_polygon_reference(pts, p, q) -> bool:
    """Whether the closed segment ``pq`` lies in the closed polygon ``pts``."""
    pts, p, q = [_fp(v) for v in pts], _fp(p), _fp(q)
    if locate_reference(pts, p) == "exterior" or locate_reference(pts, q) == "exterior":
        return False
    if p == q:
        return True
    d = (q[0] - p[0], q[1] - p[1])
    ts = [t for t in _contacts_on_line(pts, p, d) if 0 < t < 1]
    cuts = [F(0), *ts, F(1)]
    return all(locate_reference(pts, _at(p, d, (t0 + t1) / 2)) != "exterior"
               for t0, t1 in zip(cuts, cuts[1:], strict=False))


def exit_reference(pts, o, d):
    """Parameter of the point where the ray ``o + t*d`` (``o`` in the closed polygon) leaves
    the closed polygon; 0 when the ray starts outside."""
    pts, o, d = [_fp(v) for v in pts], _fp(o), _fp(d)
    ts = [t for t in _contacts_on_line(pts, o, d) if t > 0]
    cuts = [F(0), *ts]
    for k, t0 in enumerate(cuts):
        t1 = cuts[k + 1] if k + 1 < len(cuts) else t0 + 1
        if locate_reference(pts, _at(o, d, (t0 + t1) / 2)) == "exterior":
            return t0
    raise AssertionError("unbounded polygon?")


def _ccw_from(r):
    def half(d):
        c = r[0] * d[1] - r[1] * d[0]
        return 0 if c > 0 or (c == 0 and r[0] * d[0] + r[1] * d[1] > 0) else 1

    def cmp(a, b):
        ha, hb = half(a), half(b)
        if ha != hb:
            return ha - hb
        c = a[0] * b[1] - a[1] * b[0]
        return -1 if c > 0 else (1 if c < 0 else 0)

    return cmp


def _strictly_between(u, v):
    c = u[0] * v[1] - u[1] * v[0]
    if c > 0:
        return (u[0] + v[0], u[1] + v[1])
    if c < 0:
        return (-u[0] - v[0], -u[1] - v[1])
    return (-u[1], u[0])


def _front_edge(pts, q, w):
    """(t, edge) of the nearest edge crossed by the ray ``q + t*w`` (no vertex on it)."""
    best = None
    for k, (a, b) in enumerate(_edges(pts)):
        ex, ey = b[0] - a[0], b[1] - a[1]
        den = w[0] * ey - w[1] * ex
        if den == 0:
            continue
        t = F((a[0] - q[0]) * ey - (a[1] - q[1]) * ex) / den
        mu = F((a[0] - q[0]) * w[1] - (a[1] - q[1]) * w[0]) / den
        if t > 0 and 0 <= mu <= 1 and (best is None or t < best[0]):
            best = (t, k)
    assert best is not None
    return best[1]


def _line_on_ray(pts, k, q, d):
    a, b = _edges(pts)[k]
    ex, ey = b[0] - a[0], b[1] - a[1]
    t = F((a[0] - q[0]) * ey - (a[1] - q[1]) * ex) / (d[0] * ey - d[1] * ex)
    return _at(q, d, t)


def critical_rays_reference(pts, q):
    """Records ``(direction, vertices, before, after, exit)`` of every critical direction, in
    the order of :func:`exactstreet.geometry.visibility.visibility_polygon` (interior:
    counter-clockwise from the positive x-axis; boundary: counter-clockwise across the cone at
    ``q``)."""
    q = _fp(q)
    pts = [_fp(v) for v in pts]
    dirs = [((v[0] - q[0], v[1] - q[1]), i) for i, v in enumerate(pts) if v != q]
    cmp = _ccw_from((1, 0))
    dirs.sort(key=cmp_to_key(lambda a, b: cmp(a[0], b[0])
                             or ((a[0][0] ** 2 + a[0][1] ** 2) > (b[0][0] ** 2 + b[0][1] ** 2))
                             - ((a[0][0] ** 2 + a[0][1] ** 2) < (b[0][0] ** 2 + b[0][1] ** 2))))
    groups = []
    for d, i in dirs:
        if groups and cmp(groups[-1][0], d) == 0:
            groups[-1][1].append(i)
        else:
            groups.append((d, [i]))
    boundary = locate_reference(pts, q) == "boundary"
    if boundary:
        groups = [g for g in groups if exit_reference(pts, q, g[0]) > 0]
        m = len(groups)
        outside = [s for s in range(m)
                   if exit_reference(pts, q,
                                     _strictly_between(groups[s][0], groups[(s + 1) % m][0]))
                   == 0]
        assert len(outside) == 1, outside
        s0 = (outside[0] + 1) % m
        groups = groups[s0:] + groups[:s0]
    m = len(groups)
    sectors = m - 1 if boundary else m
    front = [_front_edge(pts, q, _strictly_between(groups[s][0], groups[(s + 1) % m][0]))
             for s in range(sectors)]
    out = []
    for i, (d, vs) in enumerate(groups):
        before = None if boundary and i == 0 else _line_on_ray(pts, front[i - 1], q, d)
        after = None if boundary and i == m - 1 else _line_on_ray(pts, front[i], q, d)
        ex = _at(q, d, exit_reference(pts, q, d))
        out.append((d, tuple(vs), before, after, ex))
    return out


def _clean_cycle(points):
    cyc = []
    for p in points:
        if not cyc or cyc[-1] != p:
            cyc.append(p)
    while len(cyc) > 1 and cyc[0] == cyc[-1]:
        cyc.pop()
    k = len(cyc)
    keep = [cyc[i] for i in range(k) if _cr(cyc[i - 1], cyc[i], cyc[(i + 1) % k]) != 0]
    s = keep.index(min(keep))
    return tuple(keep[s:] + keep[:s])


def region_reference(pts, q):
    """``(cycle, needles)``: the regularized region with no collinear vertices, from its
    lexicographically smallest point, and the needles, from the rays of
    :func:`critical_rays_reference`."""
    q = _fp(q)
    rays = critical_rays_reference(pts, q)
    boundary = locate_reference([_fp(v) for v in pts], q) == "boundary"
    seq = [q] if boundary else []
    needles = []
    for d, _, before, after, ex in rays:
        lims = [p for p in (before, after) if p is not None]
        seq.extend(lims)

        def t(p, d=d):
            return (p[0] - q[0]) * d[0] + (p[1] - q[1]) * d[1]

        far = max(lims, key=t)
        if t(ex) > t(far):
            needles.append((far, ex))
    return _clean_cycle(seq), needles


def gaps_reference(pts, p):
    """Gaps from the definition: ``[(vertex, label, exit)]`` for each reflex vertex ``v != p``
    seen from ``p`` such that the ray from ``p`` continues past ``v`` inside the polygon, the
    label being the side of ``v``'s edges.  In the sensor's order (angular, then distance)."""
    p = _fp(p)
    pts = [_fp(v) for v in pts]
    n = len(pts)
    found = []
    for i, v in enumerate(pts):
        if v == p or _cr(pts[i - 1], v, pts[(i + 1) % n]) >= 0:
            continue  # not a reflex vertex of the counter-clockwise polygon
        if not segment_in_polygon_reference(pts, p, v):
            continue
        d = (v[0] - p[0], v[1] - p[1])
        te = exit_reference(pts, p, d)
        if te <= 1:
            continue  # the ray stops at v
        sides = {(_cr(p, v, w) > 0) - (_cr(p, v, w) < 0) for w in (pts[i - 1], pts[(i + 1) % n])}
        sides.discard(0)
        assert len(sides) == 1, (i, sides)
        found.append((i, "L" if sides == {1} else "R", _at(p, d, te)))
    # sensor order: by the order of critical directions, then by distance
    order = {}
    for r, (_, vs, *_rest) in enumerate(critical_rays_reference(pts, p)):
        for k, v in enumerate(vs):
            order[v] = (r, k)
    found.sort(key=lambda g: order[g[0]])
    return found


def region_contains_reference(cycle, needles, x) -> bool:
    """Whether ``x`` lies in the closed region bounded by ``cycle`` or on one of ``needles``."""
    return locate_reference(cycle, x) != "exterior" or any(_on_seg(x, a, b) for a, b in needles)


# -- private generators of the tests ---------------------------------------------------------


def _polygon_or_none(pts):
    try:
        return Polygon.from_points(pts)
    except InvalidPolygonError:
        return None


@st.composite
def star_polygons(draw, max_dirs: int = 12):
    """Star-shaped polygons around the origin with small integer coordinates (so that many
    vertices are collinear with each other and with lattice query points)."""
    prim = sorted({(x, y) for x in range(-4, 5) for y in range(-4, 5)
                   if (x, y) != (0, 0) and _gcd(x, y) == 1}, key=cmp_to_key(_ccw_from((1, 0))))
    idx = draw(st.lists(st.integers(0, len(prim) - 1), min_size=3, max_size=max_dirs,
                        unique=True))
    dirs = [prim[i] for i in sorted(idx)]
    k = len(dirs)
    for i in range(k):
        u, v = dirs[i], dirs[(i + 1) % k]
        if u[0] * v[1] - u[1] * v[0] <= 0:
            return draw(st.nothing())  # an angular gap of pi or more: origin not inside
    rs = draw(st.lists(st.integers(1, 3), min_size=k, max_size=k))
    P = _polygon_or_none([(r * x, r * y) for r, (x, y) in zip(rs, dirs, strict=True)])
    return P if P is not None else draw(st.nothing())


def _gcd(a, b):
    import math

    return math.gcd(a, b)


@st.composite
def zigzag_polygons(draw):
    """x-monotone corridors: a lower chain and the same chain lifted by the width."""
    k = draw(st.integers(2, 8))
    xs = [0]
    for _ in range(k):
        xs.append(xs[-1] + draw(st.integers(1, 3)))
    ys = draw(st.lists(st.integers(0, 5), min_size=k + 1, max_size=k + 1))
    w = draw(st.integers(1, 3))
    lower = [(x, y) for x, y in zip(xs, ys, strict=True)]
    upper = [(x, y + w) for x, y in reversed(lower)]
    P = _polygon_or_none(lower + upper)
    return P if P is not None else draw(st.nothing())


@st.composite
def comb_polygons(draw):
    """A base bar with rectangular teeth of width 1 upwards, gaps of width 1 or 2."""
    t = draw(st.integers(1, 5))
    h = draw(st.integers(1, 2))
    xs = [0]
    for _ in range(t - 1):
        xs.append(xs[-1] + 1 + draw(st.integers(1, 2)))
    heights = draw(st.lists(st.integers(1, 5), min_size=t, max_size=t))
    width = xs[-1] + 1
    pts = [(0, 0), (width, 0)]
    for x, hh in reversed(list(zip(xs, heights, strict=True))):
        pts += [(x + 1, h), (x + 1, h + hh), (x, h + hh), (x, h)]
    # drop exact repeats (a tooth flush with the bar's end)
    clean = []
    for p in pts:
        if p not in clean:
            clean.append(p)
    P = _polygon_or_none(clean)
    return P if P is not None else draw(st.nothing())


def spiral_points(turns: int, spacing: int = 2):
    """A rectilinear spiral corridor of width 1 (coordinates in halves)."""
    path = [(0, 0)]
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    length = spacing
    for i in range(4 * turns):
        dx, dy = dirs[i % 4]
        x, y = path[-1]
        path.append((x + dx * length, y + dy * length))
        if i % 2 == 1:
            length += spacing
    half = F(1, 2)

    def normal(a, b):
        dx, dy = b[0] - a[0], b[1] - a[1]
        s = abs(dx) + abs(dy)
        return (F(-dy, s), F(dx, s))

    left, right = [], []
    for j, c in enumerate(path):
        ns = []
        if j > 0:
            ns.append(normal(path[j - 1], c))
        if j + 1 < len(path):
            ns.append(normal(c, path[j + 1]))
        ox = sum(nn[0] for nn in ns) * half
        oy = sum(nn[1] for nn in ns) * half
        if len(ns) == 1:
            ox, oy = ns[0][0] * half, ns[0][1] * half
        left.append((c[0] + ox, c[1] + oy))
        right.append((c[0] - ox, c[1] - oy))
    return right + left[::-1]


@st.composite
def spike_polygons(draw):
    """A corridor ``[0, W] x [0, 4]`` with triangular spikes rising from the floor and hanging
    from the ceiling, tips at integer heights: many tips on one line (bitangents, needles)."""
    k = draw(st.integers(2, 6))
    kinds = draw(st.lists(st.sampled_from(["up", "down", "none"]), min_size=k, max_size=k))
    hs = draw(st.lists(st.integers(1, 3), min_size=k, max_size=k))
    half = F(1, 2)
    width = k + 1
    floor, ceiling = [(0, 0)], []
    for x, kind, h in zip(range(1, k + 1), kinds, hs, strict=True):
        if kind == "up":
            floor += [(x - half, 0), (x, h), (x + half, 0)]
        elif kind == "down":
            ceiling += [(x - half, 4), (x, 4 - h), (x + half, 4)]
    P = _polygon_or_none(floor + [(width, 0), (width, 4)] + ceiling[::-1] + [(0, 4)])
    return P if P is not None else draw(st.nothing())


@st.composite
def spiral_polygons(draw):
    P = _polygon_or_none(spiral_points(draw(st.integers(1, 2))))
    assert P is not None
    return P


@st.composite
def sheared(draw, polygons):
    """A polygon under a random rational shear ``(x, y) -> (x + s*y, y)`` (keeps simplicity,
    orientation and every collinearity; makes coordinates non-integral)."""
    P = draw(polygons)
    s = draw(st.sampled_from([F(0), F(1, 2), F(-1, 3), F(2, 7)]))
    if s == 0:
        return P
    return Polygon.from_points([(x + s * y, y) for x, y in P.vertices])


def any_polygon():
    return sheared(st.one_of(star_polygons(), zigzag_polygons(), comb_polygons(),
                             spiral_polygons(), spike_polygons()))


@st.composite
def query_points(draw, P, kinds=("vertex", "edge", "interior", "collinear", "inflection",
                                 "bitangent")):
    """A point of the closed polygon ``P``, aimed at a degeneracy chosen by ``kind``."""
    pts = [_fp(v) for v in P.vertices]
    n = len(pts)
    # interior-aimed kinds twice: boundary points are easy to hit, interior ones less so
    kind = draw(st.sampled_from([k for k in kinds for _ in range(1 if k in ("vertex", "edge")
                                                                  else 2)]))
    fr = st.sampled_from([F(1, 2), F(1, 3), F(2, 3), F(1, 4), F(3, 2), F(2), F(-1, 2),
                          F(5, 4), F(1, 7)])
    if kind == "vertex":
        return pts[draw(st.integers(0, n - 1))]
    if kind == "edge":
        k = draw(st.integers(0, n - 1))
        t = draw(st.sampled_from([F(1, 2), F(1, 3), F(3, 4)]))
        a, b = pts[k], pts[(k + 1) % n]
        return _at(a, (b[0] - a[0], b[1] - a[1]), t)
    reflex = [i for i in range(n) if _cr(pts[i - 1], pts[i], pts[(i + 1) % n]) < 0]
    if kind == "interior":
        xs = [x for x, _ in pts]
        ys = [y for _, y in pts]
        den = draw(st.sampled_from([1, 2, 3]))
        x = F(draw(st.integers(int(min(xs) * den) - 1, int(max(xs) * den) + 1)), den)
        y = F(draw(st.integers(int(min(ys) * den) - 1, int(max(ys) * den) + 1)), den)
        q = (x, y)
    elif kind == "collinear":
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        if i == j:
            return draw(st.nothing())
        a, b = pts[i], pts[j]
        q = _at(a, (b[0] - a[0], b[1] - a[1]), draw(fr))
    elif kind == "inflection":
        if not reflex:
            return draw(st.nothing())
        v = draw(st.sampled_from(reflex))
        w = pts[(v + draw(st.sampled_from([-1, 1]))) % n]
        a = pts[v]
        q = _at(a, (a[0] - w[0], a[1] - w[1]), abs(draw(fr)))
    else:  # bitangent: on the line through two reflex vertices
        if len(reflex) < 2:
            return draw(st.nothing())
        u, w = draw(st.sampled_from(reflex)), draw(st.sampled_from(reflex))
        if u == w:
            return draw(st.nothing())
        a, b = pts[u], pts[w]
        q = _at(a, (a[0] - b[0], a[1] - b[1]), draw(fr))
    if locate_reference(pts, q) == "exterior":
        return draw(st.nothing())
    return q


def visibility_polygon_reference(P, q, needles=True):
    """Today's rotational sweep over every edge and vertex (no triangulation, no expansion):
    the reference of ``tests/test_visibility.py::test_alternatives_expansion``."""
    from exactstreet.geometry import visibility as vis

    qp = vis.exact_point(q, "q")
    location, feat = vis._locate(P, qp, "q")
    rays = vis._sweep(P, qp, feat)
    return vis.VisibilityRegion(qp, location, vis._cycle(qp, feat is None, rays),
                                tuple(vis._windows(P, qp, rays)), tuple(rays),
                                tuple(vis._needles(qp, rays)) if needles else None)
