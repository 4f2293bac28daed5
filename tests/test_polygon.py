"""Polygon validation (errors name the element at fault), orientation, point location, rays."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.errors import InvalidPolygonError
from exactstreet.geometry.kernel import Orientation
from exactstreet.geometry.polygon import Location, Polygon
from exactstreet.geometry.simplicity import find_simplicity_violation
from exactstreet.numbers.rational import Q

SQUARE = [(0, 0), (4, 0), (4, 4), (0, 4)]
# a corridor with a rectangular notch in its bottom wall, and a collinear vertex at (8, 0)
NOTCH = [(0, 0), (3, 0), (3, -2), (5, -2), (5, 0), (8, 0), (10, 0), (10, 3), (0, 3)]


@pytest.mark.parametrize(
    ("points", "fragment", "vertices", "edges"),
    [
        ([(0, 0), (1, 1)], "at least 3 vertices, got 2", (), ()),
        ([(0, 0), (1, 0), (1, 1), (1, 0)], "vertex 3 repeats vertex 1", (1, 3), ()),
        ([(0, 0), (1, 1), (2, 2)], "zero area", (0, 1, 2), ()),
        ([(0, 0), (2, 2), (2, 0), (0, 2)], "edges 0 and 2 cross at (1, 1)", (), (0, 2)),
        ([(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)], "vertex 3 (2, 0) touches edge 0", (), (0, 2)),
        ([(0, 0), (4, 0), (2, 0), (2, 3)], "vertex 1 (4, 0) is a spike", (), (0, 1)),
        # edges 0 and 3 overlap; the first violation met is vertex 3 touching edge 0
        ([(0, 0), (6, 0), (6, 4), (4, 0), (2, 0), (0, 4)], "vertex 3 (4, 0) touches edge 0",
         (), (0, 2)),
    ],
)
def test_rejections_name_the_element(points, fragment, vertices, edges):
    with pytest.raises(InvalidPolygonError) as info:
        Polygon.from_points([(Q(x), Q(y)) for x, y in points])
    assert fragment in str(info.value)
    assert info.value.vertices == vertices
    assert info.value.edges == edges


def test_orientation_normalised_and_indices_preserved():
    cw = list(reversed(SQUARE))  # (0,4),(4,4),(4,0),(0,0): clockwise
    P = Polygon.from_points(cw)
    assert P.input_orientation == Orientation.CLOCKWISE
    for k in range(P.n):
        assert P.vertices[k] == cw[P.input_index(k)]
        assert P.internal_index(P.input_index(k)) == k
        a, b = P.edge(k)
        i = P.input_edge(k)
        assert {a, b} == {cw[i], cw[(i + 1) % 4]}


def test_collinear_vertices_accepted_and_classified():
    P = Polygon.from_points(NOTCH)
    assert P.is_flat(5) and not P.is_reflex(5)
    assert P.reflex_vertices() == [1, 4]


def _locate_oracle(P, p):
    """Slow oracle: boundary by exact incidence, inside by counting crossings of a ray whose
    direction avoids every vertex (chosen exactly among rational slopes)."""
    if P.boundary_feature(p) is not None:
        return Location.BOUNDARY
    for slope in range(1, 200):
        d = (Q(1), Q(1, slope) + Q(1, 997))
        if all((v[0] - p[0]) * d[1] != (v[1] - p[1]) * d[0] for v in P.vertices):
            break
    crossings = sum(1 for h in P.ray_hits(p, d) if h.edge is not None)
    return Location.INTERIOR if crossings % 2 else Location.EXTERIOR


@given(st.integers(-2, 22), st.integers(-6, 8), st.integers(1, 2))
def test_alternatives_locate(x2, y2, den):
    P = Polygon.from_points(NOTCH)
    p = (Q(x2, 2 * den), Q(y2, den))
    assert P.locate(p) == _locate_oracle(P, p)


def test_ray_exit_passes_grazes_and_stops_at_exits():
    P = Polygon.from_points(NOTCH)
    # along the wall line y = 0 from (1, 0): runs over the notch mouth, grazing (3,0) and (5,0)
    h = P.ray_exit((Q(1), Q(0)), (Q(1), Q(0)))
    assert h.point == (10, 0) and h.vertex == 6
    assert P.ray_first_hit((Q(1), Q(0)), (Q(1), Q(0))).vertex == 1
    # from inside the notch straight up: leaves through the top wall
    h = P.ray_exit((Q(4), Q(-1)), (Q(0), Q(1)))
    assert h.point == (4, 3) and h.edge == 7
    # backward extension of the notch's left wall through the reflex vertex (3, 0)
    h = P.ray_exit(P.vertices[1], (Q(0), Q(2)))
    assert h.point == (3, 3)
    with pytest.raises(ValueError, match="starts out of the polygon"):
        P.ray_exit((Q(1), Q(0)), (Q(0), Q(-1)))
    with pytest.raises(ValueError, match="outside"):
        P.ray_exit((Q(20), Q(0)), (Q(1), Q(0)))


def test_reference_simplicity_on_valid_polygon():
    assert find_simplicity_violation(Polygon.from_points(NOTCH).vertices) is None
