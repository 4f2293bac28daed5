"""Claim ``memoryless``: at every observation of a walk, a fresh policy with the same
parameters, restored to the original's ``state()`` (``g_l``, ``g_r``, funnel stage and count, RNG
state), answers alike, ends in the same state and holds no other differing attribute."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactstreet.claims import WalkParams
from exactstreet.registry import decide

from ._common import budget, walk_streets

pytestmark = pytest.mark.claims

PARAMS = st.one_of(
    st.sampled_from(["oracle", "scan", "adjacent"]).map(lambda r: WalkParams(reading=r)),
    st.integers(0, 3).map(lambda s: WalkParams(strategy="randomized", seed=s)),
)


@budget(12)
@given(walk_streets(), PARAMS)
def test_memoryless(verdicts, inst, params):
    v = verdicts.record(decide(inst.street(), "memoryless", params))
    assert v.status != "refuted", v.detail


def test_the_check_catches_hidden_memory():
    """The decider's check can fail: a strategy that counts its steps outside ``state()`` is
    caught at its second observation (the twin's counter differs)."""
    from exactstreet import claims
    from exactstreet.policies import FunnelStrategy
    from exactstreet.robot.simulate import simulate

    from ._common import load_instance

    class Leaky(FunnelStrategy):
        def step(self, obs):
            self.steps_seen = getattr(self, "steps_seen", 0) + 1
            return super().step(obs)

    inst, _ = load_instance("det-ratio-9-t-funnel-small")
    rec = claims.Recorder(lambda: Leaky("oracle"), True)
    simulate(inst.street(), rec, oracle=True)
    assert rec.mismatch is not None and "steps_seen" in rec.mismatch
