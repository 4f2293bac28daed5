"""The renewal of the expectation at a funnel's entry (docs/expect.md section 10) against the
old subdivision (``renewal=False``, the reference), on a box of ``t_tower(2)`` whose walk
enters the second T-junction at its vertex, on whole streets, and against exact walks.
"""

from __future__ import annotations

import flint
import pytest
from line_streets import t_tower

from exactstreet.expectation import expected_ratio, monte_carlo
from exactstreet.expectation.boxes import Box
from exactstreet.expectation.enclosures import to_arb
from exactstreet.expectation.integration import exact_ball
from exactstreet.expectation.renewal import subdivide
from exactstreet.expectation.subdivision import evaluate_box, unbounded_piece
from exactstreet.expectation.walk import NeedFunnel, walk_box
from exactstreet.geometry.shortest_path import shortest_path, shortest_path_length
from exactstreet.numbers.algebraic.pieces import PieceContext
from exactstreet.numbers.rational import Q
from exactstreet.streets import examples
from exactstreet.streets.formats import parse_json

#: A box of t_tower(2) (coin 0, m_1 near 29/16) whose walk asks for the second funnel standing
#: on the second junction's vertex (-7, 10): a state free of m_1.
_BOX = Box((0,), (Q(29, 16),), (Q(29, 16) + Q(1, 64),))
#: The rest's tolerance (a conditional expectation) and the box's (its contribution, about
#: 0.007: P(box) ~ 0.0062 times E[R | box] ~ 1.1).
_TOL = Q(1, 50)
_BOX_TOL = Q(1, 2000)


def _cfg(street, renewal):
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    cfg = {"reading": "oracle", "unit": 1, "sp": sp, "max_moves": 200, "max_funnels": 3,
           "initial": 1, "fork_width": Q(1, 1 << 30), "max_fork_runs": 128,
           "arrival": "rules", "renewal": renewal, "renewal_tol": _TOL,
           "renewal_max_pieces": 400, "memo": {}, "deadline": None}
    stats = {k: 0 for k in ("walks", "splits", "zero_proofs", "refinements", "inconsistent",
                            "monotone", "side_rule", "transitions")}
    return cfg, stats


@pytest.fixture(scope="module")
def tower_box():
    street = t_tower(2)
    out = {}
    for renewal in (True, False):
        cfg, stats = _cfg(street, renewal)
        lo, hi, _, n = subdivide(street, _BOX, cfg, stats, _BOX_TOL, evaluate_box,
                                  unbounded_piece)
        out[renewal] = (lo, hi, n, stats)
    return street, out


def test_the_box_enters_the_next_funnel_in_a_parameter_free_state():
    street = t_tower(2)
    cfg, _ = _cfg(street, True)
    with pytest.raises(NeedFunnel) as got, PieceContext(fork=False):
        walk_box(street, _BOX, "oracle", 1, cfg["sp"], 200)
    entry = got.value.entry
    assert entry.key is not None and not entry.odd
    assert entry.key.startswith("position=[q-7,q10]")
    # an exact draw of the box (its representative) enters in the same state
    with pytest.raises(NeedFunnel) as rep, PieceContext(fork=False):
        walk_box(street, Box(pinned=((0, Q(29, 16) + Q(1, 128)),)), "oracle", 1, cfg["sp"],
                 200)
    assert rep.value.entry.key == entry.key


@pytest.mark.slow  # minutes: the reference subdivides the later funnel in 4 child boxes
def test_renewal_and_reference_enclosures_of_a_box_overlap(tower_box):
    _, out = tower_box
    (lo_n, hi_n, _, st_new), (lo_o, hi_o, _, st_old) = out[True], out[False]
    assert hi_n is not None and hi_o is not None
    assert lo_n <= hi_o and lo_o <= hi_n
    # the renewal integrated the rest once: one sub-expectation, pieces reused
    assert st_new["sub_expectations"] == 1 and st_new.get("renewals", 0) >= 1
    assert "renewals" not in st_old


@pytest.mark.slow  # shares the fixture above
def test_renewal_box_contains_exact_walks(tower_box):
    """E[R | box] lies between the smallest and largest exact ratio of walks of draws of the
    box, later funnels drawn on a grid: a renewal that forgot to subtract the prefix (counting
    it twice) is far above every walk."""
    street, out = tower_box
    lo_n, hi_n, _, _ = out[True]
    cfg, _ = _cfg(street, False)
    ratios = []
    for m1 in (Q(29, 16) + Q(1, 256), Q(29, 16) + Q(3, 256)):
        for c2 in (0, 1):
            for m2 in (Q(9, 8), Q(3, 2), Q(15, 8)):
                box = Box(pinned=((0, m1), (c2, m2)))
                with PieceContext(fork=False):
                    try:
                        run = walk_box(street, box, "oracle", 1, cfg["sp"], 200)
                    except NeedFunnel:
                        continue
                ratios.append(run.ratio)
    assert ratios
    with flint.ctx.workprec(128):
        p = _BOX.probability()
        r_lo = min(exact_ball(r).lower() for r in ratios)
        r_hi = max(exact_ball(r).upper() for r in ratios)
        # the contribution is P(box) * E[R | box]; a coarse band around the walks' range
        assert to_arb(lo_n) <= p * r_hi * to_arb(Q(11, 10))
        assert to_arb(hi_n) >= p * r_lo * to_arb(Q(9, 10))


def _enclosure(street, renewal, **kw):
    e = expected_ratio(street, tol=Q(1, 10), renewal=renewal, **kw)
    return e


def test_renewal_changes_nothing_where_no_funnel_is_entered_in_a_fixed_state():
    """t-funnel (one funnel, no later one): the renewal never applies, the enclosure is the
    reference's exactly."""
    street = parse_json(examples.load("t-funnel")).street()
    new, old = _enclosure(street, True), _enclosure(street, False)
    assert (new.lo, new.hi) == (old.lo, old.hi)
    assert "renewals" not in new.stats


@pytest.mark.slow
@pytest.mark.parametrize("name", ["funnel", "lopsided-funnel", "narrow-funnel"])
def test_bundled_funnels_reference_and_renewal_agree(name):
    street = parse_json(examples.load(name)).street()
    new, old = _enclosure(street, True), _enclosure(street, False)
    assert (new.lo, new.hi) == (old.lo, old.hi)


@pytest.mark.slow
def test_t_tower_2_renewal_overlaps_the_reference_and_contains_monte_carlo():
    """Both stopped at a time limit (the reference is far from done): their enclosures (proved
    either way) meet, and the renewal's contains the Monte Carlo interval's reach; its lower
    end is the reference's or above (it evaluates more of the probability)."""
    street = t_tower(2)
    new = _enclosure(street, True, deadline_seconds=240)
    old = _enclosure(street, False, deadline_seconds=240)
    assert new.stats.get("renewals", 0) > 0
    assert (old.hi is None or new.lo <= old.hi) and (new.hi is None or old.lo <= new.hi)
    mc = monte_carlo(street, samples=48)
    assert new.lo <= mc.hi and (new.hi is None or mc.lo <= new.hi)
    assert old.lo <= mc.hi


def test_a_renewal_piece_and_a_pinned_box_survive_the_journal():
    """A checkpoint keeps renewal pieces (their exact ends) and pinned boxes; the memo of rests
    is not journalled (a resumed run computes a rest again)."""
    from exactstreet.errors import InputError
    from exactstreet.expectation.boxes import Piece
    from exactstreet.expectation.runs import _box_to_journal, _piece_to_journal

    box = Box((1,), (Q(3, 2),), (Q(13, 8),), pinned=((0, Q(29, 16)),))
    assert Box.from_json(_box_to_journal(box)) == box
    p = Piece(box, "renewal", Q(1, 3), Q(1, 2), Q(1), Q(2), detail="prefix taylor + P * rest")
    back = Piece.from_json(_piece_to_journal(p))
    assert (back.kind, back.lo, back.hi, back.box) == ("renewal", p.lo, p.hi, box)
    bad = _box_to_journal(box)
    bad["pinned"] = [[0, "3"]]
    with pytest.raises(InputError, match="pinned"):
        Box.from_json(bad)
