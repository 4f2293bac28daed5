"""The robot's brain: strategies that see only :mod:`exactstreet.robot.sensor` observations.

Based on: docs/design.md section 5 (a policy imports nothing but the sensor, the errors and the
paper's constants, :mod:`exactstreet.paper`; enforced by ``tests/test_layers.py``) and Tabatabaei
and Ghodsi, sections 2.2-3.2.

* :class:`FunnelStrategy` — the paper's deterministic and randomized strategies, one class;
* readings (:mod:`~exactstreet.policies.readings`) — how ``g_l``/``g_r`` are named from one
  observation: ``oracle``, ``scan``, ``adjacent`` (claims ``identify-<name>``).
"""

from .readings import (
    READINGS,
    ReadingUndefined,
    adjacent,
    claim_id,
    linearize,
    oracle,
    reading_by_name,
    scan,
)
from .strategy import FunnelStage, FunnelStrategy, LostTarget, Side, StrategyState

__all__ = [
    "READINGS",
    "FunnelStage",
    "FunnelStrategy",
    "LostTarget",
    "ReadingUndefined",
    "Side",
    "StrategyState",
    "adjacent",
    "claim_id",
    "linearize",
    "oracle",
    "reading_by_name",
    "scan",
]
