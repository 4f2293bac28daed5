"""The reference of ``exactstreet check --all-pairs`` (``cli/check.py``, which decides every pair
from one set of components): every ordered pair ``(s, t)`` decided on its own by
:func:`exactstreet.streets.street.decide_street`, O(n^2) decisions.  Compared by
``tests/test_cli_check.py::test_alternatives_all_pairs``.
"""

from exactstreet.geometry.polygon import Polygon
from exactstreet.streets.street import Street, decide_street


def all_pairs_reference(vertices):
    """The sorted ``(s, t)`` pairs (internal indices) for which the polygon is a street."""
    P = Polygon.from_points(vertices)
    return sorted((s, t) for s in range(P.n) for t in range(P.n)
                  if s != t and decide_street(Street.from_input(P, s, t)).street)
