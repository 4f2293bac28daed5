"""The filtered fast paths of moves and Real readings give the exact path's answers.

``filters.FAST_PATHS`` switches off :func:`~exactstreet.geometry.filters.segments_maybe_meeting`,
:func:`~exactstreet.geometry.filters.locate_ball`, :func:`~exactstreet.geometry.filters.point_sides`
and
:func:`~exactstreet.geometry.filters.real_interval`; with it off every decision is the exact one.
Walks, locations and visibility at rational, Real and degenerate points must agree.
"""

from __future__ import annotations

import pytest

from exactstreet.geometry import filters
from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.visibility import _locate, is_visible
from exactstreet.numbers.algebraic import point_toward, sqrt, to_decimal
from exactstreet.numbers.rational import Q
from exactstreet.robot.world import World
from exactstreet.testing import comb_street, zigzag_street

L_SHAPE = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]


def _both(f):
    try:
        filters.FAST_PATHS = False
        slow = f()
    finally:
        filters.FAST_PATHS = True
    return f(), slow


def _trace(inst, moves):
    S = inst.street()
    P = S.polygon
    world = World(S, record_truth=False)
    out = []
    for i in range(moves):
        ks = [k for k in P.reflex_vertices() + [S.t]
              if P.vertices[k] != world.position and is_visible(P, world.position, P.vertices[k])]
        if not ks:
            break
        k = max(ks, key=lambda k: (k - S.s) % P.n if k != S.t else P.n)
        for r in world.walk_toward(k, None if i % 2 else Q(3, 2)):
            out.append((r.toward, r.reason, tuple(to_decimal(c, 25) for c in r.stop),
                        tuple((e.kind, e.vertices) for e in r.events)))
        out.append((tuple((g.vertex, g.label.value, g.ray) for g in world.reading.gaps),
                    world.on, world.gnt.ordered([g.vertex for g in world.reading.gaps])))
        if world.at_target():
            break
    return out


@pytest.mark.parametrize("inst", [zigzag_street(3), comb_street(2)], ids=["zigzag", "comb"])
def test_alternatives_fast_paths_on_walks(inst):
    fast, slow = _both(lambda: _trace(inst, 4))
    assert fast == slow and fast


def test_alternatives_fast_paths_at_degenerate_points():
    P = Polygon.from_points(L_SHAPE)
    r2 = sqrt(2)
    pts = [(Q(x, 2), Q(y, 2)) for x in range(0, 9) for y in range(0, 9)]
    pts += [(Q(1) + r2 / 2, Q(1)), (r2, r2), (r2 * 2, Q(2)), (Q(2), r2 + 2),
            point_toward((0, 0), (4, 2), 3), point_toward((4, 0), (2, 2), sqrt(8))]
    for p in pts:
        def loc(p=p):
            try:
                return _locate(P, p, "p")
            except Exception as e:  # noqa: BLE001 - the same error both ways
                return type(e).__name__
        fast, slow = _both(loc)
        assert fast == slow, p
        if isinstance(fast, tuple):
            for v in P.vertices:
                a, b = _both(lambda p=p, v=v: is_visible(P, p, v))
                assert a == b, (p, v)


@pytest.mark.parametrize("inst", [zigzag_street(3), comb_street(2)], ids=["zigzag", "comb"])
def test_alternatives_segments_through_a_rational_point(inst):
    """World._segs_through_rational (float boxes, then exact) against the exact scan of every
    segment, at every vertex, at the ends and midpoints of every segment (points where many
    critical lines meet: the degenerate case) and at points just off them."""
    world = World(inst.street(), record_truth=False, lazy_lines=False)  # every line, a list
    pts = list(world.street.polygon.vertices)
    for _, _, a, b in world.segs[::2]:
        mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        pts += [a, b, mid, (mid[0] + Q(1, 10**9), mid[1])]
    hits = 0
    for q in pts:
        want = world._segs_through_reference(q)
        assert world._segs_through_rational(q) == want
        hits += len(want)
    assert hits > len(pts)  # the points do lie on segments, most on several
