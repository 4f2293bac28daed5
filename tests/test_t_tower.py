"""The benchmark's multi-funnel family (tests/line_streets.t_tower): every T-junction is a
funnel the walk meets, so the expectation's funnel depth grows with k (unlike funnel_chain,
which meets none).  Checked with the ordinary simulator: a schedule of (eps, X) shorter than
the number of funnels met raises, one long enough walks to t."""

from fractions import Fraction

import pytest
from line_streets import t_tower

from exactstreet.errors import InputError
from exactstreet.policies import FunnelStrategy
from exactstreet.robot.simulate import simulate


def _walk(street, schedule):
    return simulate(street, FunnelStrategy("oracle", randomized=True, schedule=schedule),
                    oracle=True)


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("coin", [0, 1])
def test_each_junction_is_a_funnel_the_walk_meets(k, coin):
    street = t_tower(k)
    draw = (Fraction(1, 3), coin)
    with pytest.raises(InputError, match=rf"funnel {k - 1} needs schedule\[{k - 1}\]"):
        _walk(street, [draw] * (k - 1))  # fewer draws than junctions: the k-th funnel is met
    walk = _walk(street, [draw] * (2 * k))
    assert walk.reached and walk.ratio > 1
