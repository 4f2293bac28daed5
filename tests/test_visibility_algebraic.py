"""The expansion at points with algebraic coordinates (``visibility._sweep_edges``) against the
sweep of every edge at the same points: the walk's own positions (after metric steps: towers
of square roots), and points put on purpose on lines through two vertices (where the robot
stops, and where the expansion's arc tests are true zeros), on generated polygons with the
expansion forced on whatever their size."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from profiles import n_examples
from reference.visibility_reference import any_polygon, spike_polygons

from exactstreet.geometry import visibility as vis_module
from exactstreet.geometry.polygon import Location
from exactstreet.numbers.algebraic import sqrt, to_decimal
from exactstreet.numbers.rational import Q

#: irrational parameters along a line through two vertices: inside the segment and beyond it
LAMBDAS = (sqrt(Q(2)) / 2, 1 - sqrt(Q(3)) / 3, 1 + sqrt(Q(2)) / 7, -sqrt(Q(5)) / 9)


class _Paths:
    """The expansion forced on for every polygon (``fast``) or the sweep of every edge at
    algebraic points (the path before; rational queries are unchanged)."""

    def __init__(self, fast: bool, polygon=None):
        self.fast, self.polygon = fast, polygon

    def __enter__(self):
        self.old = (vis_module.FAST_VISIBILITY_THRESHOLD, vis_module.ALGEBRAIC_EXPANSION)
        vis_module.FAST_VISIBILITY_THRESHOLD = 3
        vis_module.ALGEBRAIC_EXPANSION = self.fast
        vis_module._LAST[0] = None
        if self.polygon is not None:
            vis_module._QUERIED.add(self.polygon)  # past the first query: the expansion runs

    def __exit__(self, *exc):
        vis_module.FAST_VISIBILITY_THRESHOLD, vis_module.ALGEBRAIC_EXPANSION = self.old
        vis_module._LAST[0] = None


def _windows(P, q, fast: bool):
    with _Paths(fast, P):
        return vis_module.windows_at(P, q)


def _points_on_vertex_lines(P, limit: int = 10):
    V = P.vertices
    out = []
    for i in range(P.n):
        for j in range(i + 2, P.n):
            for lam in LAMBDAS:
                out.append((V[i][0] + lam * (V[j][0] - V[i][0]),
                            V[i][1] + lam * (V[j][1] - V[i][1])))
                if len(out) >= 4 * limit:
                    return out
    return out


def _interior(P, q) -> bool:
    try:
        with _Paths(False):
            return vis_module.windows_at(P, q)[1] == Location.INTERIOR
    except Exception:  # noqa: BLE001 - outside the polygon: not a query of this test
        return False


@settings(max_examples=n_examples(12, full=25), deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(any_polygon() | spike_polygons())
def test_alternatives_algebraic_expansion_on_vertex_lines(P):
    """At algebraic points on lines through two vertices (and beyond them), the windows and the
    location are those of the sweep of every edge."""
    checked = 0
    for q in _points_on_vertex_lines(P):
        if not _interior(P, q):
            continue
        assert _windows(P, q, True) == _windows(P, q, False)
        checked += 1
        if checked >= 6:
            break


def _walk(street, fast: bool, max_moves: int = 60):
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate

    with _Paths(fast, street.polygon):
        w = simulate(street, FunnelStrategy("oracle"), oracle=True, max_moves=max_moves)
    return (w.outcome, w.start_truth, [
        (s.record.reason, s.record.toward, tuple(to_decimal(c, 40) for c in s.record.stop),
         tuple((e.kind, e.vertices) for e in s.record.events), s.record.truth,
         s.policy_before, s.policy_after) for s in w.steps])


def _walk_cases():
    from exactstreet.streets import examples, formats
    from exactstreet.testing import comb_street, spiral_street, zigzag_street

    cases = [zigzag_street(3), zigzag_street(6), comb_street(2), spiral_street(5)]
    out = [c.street() for c in cases]
    for name in ("degenerate-collinear", "funnel-split", "lopsided-funnel", "wide-funnel"):
        out.append(formats.parse_json(examples.load(name)).street())
    return out


@pytest.mark.parametrize("k", range(8))
def test_alternatives_algebraic_expansion_on_walks(k):
    """The same walk (stops, events, truths, the policy's extremes) with the expansion at the
    walk's algebraic positions as with the sweep of every edge there: zig-zags (towers of
    square roots), a comb, a spiral and degenerate examples (collinear vertices, a funnel
    split)."""
    street = _walk_cases()[k]
    assert _walk(street, True) == _walk(street, False)
