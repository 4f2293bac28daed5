"""Claim ``lemma-angle`` (the paper's Lemma 3): the detour grows with the opening angle.

Two exact forms (exactstreet.claims):

* the monotone form, over symmetric T-funnels whose corners stay at one distance ``d`` from
  ``s`` while only the opening angle changes (``lemma_angle_family``);
* the form the proof of Theorem 4 uses, on every funnel of a walk: the robot's path in the
  funnel is at most the line search's (angle pi) for the same distance (``decide``).
"""

import pytest
from hypothesis import given

from exactstreet.claims import lemma_angle_family
from exactstreet.registry import decide

from ._common import budget, walk_streets
from .funnels import symmetric_t_funnels

pytestmark = pytest.mark.claims


@budget(10)
@given(symmetric_t_funnels())
def test_detour_monotone_in_the_angle(verdicts, family):
    v = verdicts.record(lemma_angle_family([inst.street() for inst in family]))
    assert v.status != "refuted", v.detail


@budget(15)
@given(walk_streets())
def test_detour_at_most_the_line_search(verdicts, inst):
    v = verdicts.record(decide(inst.street(), "lemma-angle"))
    assert v.status != "refuted", v.detail


def test_line_search_length_exact():
    from exactstreet.claims import line_search_length
    from exactstreet.numbers.rational import Q

    # second side at 1/2: 1 out, 1 back, 1/2 on; first side at 3: 1 + 3 + (2 + 3)
    assert line_search_length(Q(1, 2), False, 1) == Q(5, 2)
    assert line_search_length(Q(3), True, 1) == 9
    assert line_search_length(Q(1), True, 1) == 1  # reached at the end of stage 1
    assert line_search_length(Q(1, 2), False, Q(3, 2)) == Q(7, 2)  # step factor 3/2


def test_funnel_runs_of_the_t_funnel():
    """The small T-funnel has one funnel: 1 unit toward g_r, then back to g_l (its end)."""
    from exactstreet.claims import WalkParams, funnel_runs, recorded_walk
    from exactstreet.numbers.algebraic import sign

    from ._common import load_instance

    inst, _ = load_instance("det-ratio-9-t-funnel-small")
    p = WalkParams()
    walk, rec = recorded_walk(inst.street(), p)
    (run,) = funnel_runs(walk, rec, p)
    assert run.first == 0 and not run.last_side_is_first  # the last stage went toward g_l
    assert sign(run.length - 2) > 0 and sign(run.length - walk.length) <= 0
