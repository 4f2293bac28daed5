"""Shortest paths: the funnel algorithm against a slow, obviously correct reference (visibility
graph + Dijkstra with exact comparisons of sums of square roots), and hand-checked cases."""

from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.shortest_path import (
    canonical_path,
    shortest_path,
    shortest_path_length,
    triangulate,
)
from exactstreet.numbers.algebraic import sqrt
from exactstreet.testing import degenerate_streets, streets

ZIGZAG = [(0, 0), (4, 0), (4, 2), (6, 2), (6, 0), (12, 0), (12, 6), (8, 6), (8, 4), (2, 4),
          (2, 6), (0, 6)]


def _reference_path(P, s, t):
    """Dijkstra over the exact visibility graph of the vertices (O(n^3) visibility tests)."""
    V, n = P.vertices, P.n
    sees = [[a != b and P.contains_segment(V[a], V[b]) for b in range(n)] for a in range(n)]
    dist = {s: 0}
    prev = {}
    done = set()
    while True:
        cand = [k for k in dist if k not in done]
        u = cand[0]
        for k in cand[1:]:
            if dist[k] < dist[u]:
                u = k
        if u == t:
            break
        done.add(u)
        for w in range(n):
            if sees[u][w] and w not in done:
                d = dist[u] + sqrt((V[w][0] - V[u][0]) ** 2 + (V[w][1] - V[u][1]) ** 2)
                if w not in dist or d < dist[w]:
                    dist[w], prev[w] = d, u
    chain = [t]
    while chain[-1] != s:
        chain.append(prev[chain[-1]])
    return canonical_path(V, chain[::-1]), dist[t]


def test_hand_checked_zigzag():
    P = Polygon.from_points(ZIGZAG)
    # straight from (0,0) to (12,6): the line grazes both teeth at (4,2) and (8,4)
    assert shortest_path(P, 0, 6) == [0, 6]
    # (0,6) to (12,0): under the upper tooth's corner (2,4), then straight
    assert shortest_path(P, 11, 5) == [11, 9, 5]
    assert shortest_path_length(P, [11, 9, 5]) == sqrt(8) + sqrt(116)
    # (0,0) to (12,0): over the lower tooth, along its top edge
    assert shortest_path(P, 0, 5) == [0, 2, 3, 5]
    assert shortest_path(P, 5, 11) == [5, 9, 11]


def _check_triangulation(P, tris):
    area2 = sum((P.vertices[(k + 1) % P.n][1] + P.vertices[k][1])
                * (P.vertices[(k + 1) % P.n][0] - P.vertices[k][0]) for k in range(P.n))
    total = 0
    for a, b, c in tris:
        (ax, ay), (bx, by), (cx, cy) = P.vertices[a], P.vertices[b], P.vertices[c]
        tri2 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        assert tri2 > 0
        total += tri2
    assert total == -area2  # the triangles tile the polygon: their areas add up exactly
    assert len(tris) == P.n - 2


@settings(max_examples=n_examples(25))
@given(st.one_of(streets(), degenerate_streets()), st.data())
def test_alternatives_funnel_vs_dijkstra(inst, data):
    street = inst.street()
    P = street.polygon
    if P.n > 24:
        return
    _check_triangulation(P, triangulate(P))
    s = data.draw(st.integers(0, P.n - 1))
    t = data.draw(st.integers(0, P.n - 1).filter(lambda k: k != s))
    fast = shortest_path(P, s, t)
    slow, length = _reference_path(P, s, t)
    assert fast == slow
    assert shortest_path_length(P, fast) == length
    # reversal law: the path back is the same chain reversed
    assert shortest_path(P, t, s) == fast[::-1]
