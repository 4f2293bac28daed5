"""The reference of :func:`exactstreet.geometry.critical.critical_lines`, built on the gap sensor
and sharing no code with :mod:`exactstreet.geometry.critical`; compared by
``tests/test_critical.py::test_alternatives_critical_lines_*``.


* **end / exit** of a ray: every boundary contact of the line (edge crossings, vertices; an edge
  along the line gives its endpoints), the first positive one is ``end``; the exit is where the
  first piece between contacts whose midpoint is outside begins (``tests/reference``).
* **inflection rays**: for each reflex vertex ``r`` (exact orientation of its corner) and each
  neighbour ``q``, the ray beyond ``r`` away from ``q``; at the midpoint of ``r`` and ``end`` the
  sensor must see ``r`` as a gap (docs/design.md §2.3: on an inflection ray the gap still
  exists, seen along its edge).
* **bitangent complements**: for every ordered pair ``(u, w)`` of reflex vertices not joined by
  an edge (an edge split by straight-angle vertices is one edge: the region, the sensor and so
  the events are the same without those vertices, and the pair's complements are that edge's
  inflection rays, listed once, as inflection rays; see ``docs/semantics.md`` section 4), the
  ray beyond ``u`` away from ``w``, when it starts into the polygon; it is a
  complement iff at the midpoint ``x`` of ``u`` and ``end`` the sensor sees ``u`` *and* ``w`` as
  gaps on one ray (``x``, ``u``, ``w`` collinear: ``u`` tangent, ``w`` tangent, ``uw`` inside).
  ``same-side`` iff their labels agree; ``degenerate`` iff a neighbour of ``u`` or ``w`` lies on
  the line.
"""

from exactstreet.numbers.rational import Q
from exactstreet.robot.gaps import sense_gaps
from reference.visibility_reference import _contacts_on_line, _fp, exit_reference


def _q(p):
    return (Q(p[0].numerator, p[0].denominator), Q(p[1].numerator, p[1].denominator))


def _ray_ends_ref(pts, o, d):
    """(end, exit) points of the ray ``o + lam d``, ``lam > 0``, by the contact method."""
    o, d = _fp(o), _fp(d)
    out = exit_reference(pts, o, d)
    if out == 0:
        return None, None, out  # starts outside (and may never meet the boundary again)
    first = min(t for t in _contacts_on_line(pts, o, d) if t > 0)
    return (_q((o[0] + first * d[0], o[1] + first * d[1])),
            _q((o[0] + out * d[0], o[1] + out * d[1])), out)


def _mid(a, b):
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def _reflex_ref(V):
    n = len(V)
    out = []
    for k in range(n):
        a, b, c = _fp(V[k - 1]), _fp(V[k]), _fp(V[(k + 1) % n])
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
            out.append(k)  # a clockwise turn of a counter-clockwise boundary
    return out


def _joined_by_an_edge_ref(V, u, w):
    """Whether one boundary chain from ``u`` to ``w`` has only straight-angle vertices inside
    (exact orientation of each inner corner), i.e. ``u w`` is one edge of the region."""
    n = len(V)
    for step in (1, -1):
        k = (u + step) % n
        while k != w:
            a, b, c = _fp(V[k - 1]), _fp(V[k]), _fp(V[(k + 1) % n])
            if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) != 0:
                break
            k = (k + step) % n
        if k == w:
            return True
    return False


def critical_lines_reference(P):
    """The reference set of critical rays, as comparable tuples (internal indices)."""
    V, n = P.vertices, P.n
    pts = [_fp(v) for v in V]
    reflex = _reflex_ref(V)
    out = set()
    for r in reflex:
        for q in ((r + 1) % n, (r - 1) % n):
            d = (V[r][0] - V[q][0], V[r][1] - V[q][1])
            end, exit_, _ = _ray_ends_ref(pts, V[r], d)
            gaps = {g.vertex for g in sense_gaps(P, _mid(V[r], end)).gaps}
            assert r in gaps, f"reflex {r} is no gap on its own inflection ray"
            out.add(("inflection", (r, q), V[r], d, end, exit_, None, False))
    for u in reflex:
        for w in reflex:
            if u == w or _joined_by_an_edge_ref(V, u, w):
                continue
            d = (V[u][0] - V[w][0], V[u][1] - V[w][1])
            end, exit_, out_param = _ray_ends_ref(pts, V[u], d)
            if out_param == 0:
                continue  # the ray beyond u starts outside: u's corner is not tangent
            gaps = {g.vertex: g for g in sense_gaps(P, _mid(V[u], end)).gaps}
            gu, gw = gaps.get(u), gaps.get(w)
            if gu is None or gw is None or gu.ray != gw.ray:
                continue
            kind = "same-side" if gu.label == gw.label else "separating"
            line = [V[u], V[w]]
            degenerate = any(
                (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) == 0
                for a, b in [line] for k in (u, w) for c in (V[k - 1], V[(k + 1) % n]))
            out.add(("bitangent", (u, w), V[u], d, end, exit_, kind, degenerate))
    return out
