"""CGAL Visibility_2's simple-polygon test cases, read at test time (never copied: GPL-3.0).

The data live in ``<shared>/peers/cgal_visibility_data/converted/cgal_visibility_cases.json``,
``<shared>`` being ``$EXACTSTREET_SHARED`` or the ``shared`` directory beside the repository.
Compared: the regularized cycle modulo collinear vertices and rotation (CGAL keeps polygon
vertices lying on straight stretches of the region's boundary; exactstreet drops them), and
the non-regularized output (region boundary plus needles) as a point set, modulo splitting
collinear segments.
"""

import json
import os
from pathlib import Path

import pytest

from exactstreet.geometry.polygon import Polygon
from exactstreet.geometry.visibility import visibility_polygon
from exactstreet.numbers.rational import parse_rational

_SHARED = Path(os.environ.get("EXACTSTREET_SHARED",
                              Path(__file__).resolve().parents[2] / "shared"))
_DATA = _SHARED / "peers" / "cgal_visibility_data" / "converted" / "cgal_visibility_cases.json"


def _cases():
    if not _DATA.is_file():
        return [pytest.param(None, marks=pytest.mark.skip(
            reason=f"CGAL Visibility_2 data not found at {_DATA} (set EXACTSTREET_SHARED)"))]
    return [pytest.param(c, id=c["name"]) for c in json.loads(_DATA.read_text())]


def _pt(xy):
    return (parse_rational(xy[0]), parse_rational(xy[1]))


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _without_collinear(cycle):
    k = len(cycle)
    keep = [cycle[i] for i in range(k) if _cross(cycle[i - 1], cycle[i], cycle[(i + 1) % k])]
    s = keep.index(min(keep))
    return keep[s:] + keep[:s]


def _merged(segments):
    """Canonical form of a union of segments: per supporting line, maximal merged intervals."""
    lines = {}
    for a, b in segments:
        a, b = min(a, b), max(a, b)
        dx, dy = b[0] - a[0], b[1] - a[1]
        # the line's key: its primitive direction (made unique) and its offset
        if dx < 0 or (dx == 0 and dy < 0):
            dx, dy = -dx, -dy
        scale = abs(dx) if dx else abs(dy)
        d = (dx / scale, dy / scale)
        off = d[0] * a[1] - d[1] * a[0]
        lines.setdefault((d, off), []).append((a, b))
    out = set()
    for key, segs in lines.items():
        segs.sort()
        cur_a, cur_b = segs[0]
        for a, b in segs[1:]:
            if a <= cur_b:
                cur_b = max(cur_b, b)
            else:
                out.add((key, cur_a, cur_b))
                cur_a, cur_b = a, b
        out.add((key, cur_a, cur_b))
    return out


@pytest.mark.parametrize("case", _cases())
def test_cgal_case(case):
    P = Polygon.from_points([_pt(p) for p in case["polygon"]])
    q = _pt(case["query"])
    V = visibility_polygon(P, q, needles=True)
    assert V.location.name.lower() == {"interior": "interior", "edge": "boundary",
                                       "vertex": "boundary"}[case["query_location"]]
    expected = _without_collinear([_pt(p) for p in case["expected_regularized"]])
    assert list(V.boundary) == expected
    got = _merged(V.segments())
    want = _merged([(_pt(s[:2]), _pt(s[2:])) for s in case["expected_nonregularized_segments"]])
    assert got == want
