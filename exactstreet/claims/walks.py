"""How a claim walks: the walk parameters, the decision record, and the recorded walk (with the
restored twin of claim ``memoryless``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

from ..numbers.scalar import Rational, Scalar
from ..policies import FunnelStrategy, StrategyState
from ..robot.sensor import Command, Observation
from ..robot.simulate import Walk
from ..streets.street import Street
from .verdicts import Verdict

__all__ = [
    "Decision",
    "WalkParams",
    "policy_factory",
    "recorded_walk",
    "walk_for",
]

# -- one entry point per claim id (docs/design.md §3) ----------------------------------------


@dataclass(frozen=True)
class WalkParams:
    """How the robot walks for a claim: strategy, reading and the strategy's parameters.

    ``eps``/``first`` fix the randomized strategy's draw for every funnel; ``seed`` draws it
    (:class:`~exactstreet.policies.FunnelStrategy`).  The defaults are the paper's."""

    strategy: Literal["deterministic", "randomized"] = "deterministic"
    reading: str = "oracle"
    unit: Scalar = 1
    eps: Rational | None = None
    first: Literal["left", "right"] = "right"
    seed: int | None = None
    max_moves: int = 200
    #: The strategy's rule where it reaches the vertex of the gap it walks toward: ``"rules"``
    #: (the paper's rules 1-3, the stage goes on) or the variant ``"restart"`` (docs/policies.md).
    arrival: Literal["rules", "restart"] = "rules"


@dataclass(frozen=True)
class Decision:
    """A claim's verdict on one instance, with the walk it was read from (``None`` when the
    claim is not about a walk)."""

    verdict: Verdict
    walk: Walk | None = None
    #: the :class:`exactstreet.expectation.Expectation` a ``rand-ratio-5.33`` verdict was read
    #: from (its subdivision is what the certificate carries); ``None`` for walk claims
    expectation: Any = None


def policy_factory(params: WalkParams, /) -> Callable[[], FunnelStrategy]:
    """A function building fresh :class:`~exactstreet.policies.FunnelStrategy` policies with the
    parameters ``params`` describe (every call gives an equal, independent policy)."""
    from ..policies import FunnelStrategy

    randomized = params.strategy == "randomized"
    kw: dict[str, Any] = {}
    if randomized:
        if params.eps is not None:
            kw = {"eps": params.eps, "first": params.first}
        else:
            kw = {"seed": 0 if params.seed is None else params.seed}
    else:
        kw = {"first": params.first}
    return lambda: FunnelStrategy(params.reading, randomized=randomized, arrival=params.arrival,
                                  **kw)


def walk_for(street: Street, params: WalkParams, /) -> Walk:
    """Simulate the walk ``params`` describe (the oracle reading gets the ground truth)."""
    return recorded_walk(street, params)[0]


class Recorder:
    """A policy wrapper that records ``(command, state after it)`` for every command and, with
    ``twin=True``, checks claim ``memoryless`` at every observation: a *fresh* policy with the
    same parameters, restored to the original's ``state()``, must answer the observation with
    the same command (or the same exception) and end in the same state."""

    def __init__(self, factory: Callable[[], FunnelStrategy], twin: bool) -> None:
        self.factory = factory
        self.policy = factory()
        self.name = self.policy.name
        self.twin = twin
        self.records: list[tuple[Command, StrategyState]] = []
        self.checked = 0
        self.mismatch: str | None = None

    def state(self) -> StrategyState:
        return self.policy.state()

    def start(self, obs: Observation) -> Command:
        cmd = self.policy.start(obs)
        self.records.append((cmd, self.policy.state()))
        return cmd

    def step(self, obs: Observation) -> Command:
        if not self.twin:
            cmd = self.policy.step(obs)
            self.records.append((cmd, self.policy.state()))
            return cmd
        before = self.policy.state()
        fresh = self.factory()
        fresh.restore(before)
        try:
            twin_cmd, twin_exc = fresh.step(obs), None
        except Exception as exc:  # compared with the original's behaviour below
            twin_cmd, twin_exc = None, exc
        self.checked += 1
        try:
            cmd = self.policy.step(obs)
        except Exception as exc:
            if self.mismatch is None and type(exc) is not type(twin_exc):
                other = (f"answered {twin_cmd!r}" if twin_exc is None
                         else f"raised {type(twin_exc).__name__}")
                self.mismatch = (f"observation {self.checked}: the policy raised "
                                 f"{type(exc).__name__}, the restored twin {other}")
            raise
        if self.mismatch is None:
            if twin_exc is not None or twin_cmd != cmd:
                other = repr(twin_cmd) if twin_exc is None else repr(twin_exc)
                self.mismatch = (f"observation {self.checked}: the policy answered {cmd!r}, the "
                                 f"restored twin {other}")
            elif fresh.state() != self.policy.state():
                self.mismatch = (f"observation {self.checked}: same command, but the states "
                                 f"differ afterwards: {self.policy.state()} vs {fresh.state()}")
            else:
                hidden = _hidden_memory(self.policy, fresh)
                if hidden:
                    self.mismatch = (f"observation {self.checked}: attributes {hidden} differ "
                                     "between the policy and its restored twin (memory "
                                     "outside state())")
        self.records.append((cmd, self.policy.state()))
        return cmd


def _hidden_memory(a: Any, b: Any) -> list[str]:
    """Instance attributes of ``a`` and ``b`` that differ, ignoring the write-only ``log`` and
    comparing random generators by their state."""
    import random

    out = []
    for k in sorted(set(vars(a)) | set(vars(b))):
        if k == "log":
            continue
        x, y = vars(a).get(k), vars(b).get(k)
        if isinstance(x, random.Random) and isinstance(y, random.Random):
            if x.getstate() != y.getstate():
                out.append(k)
        elif x != y:
            out.append(k)
    return out


def recorded_walk(street: Street, params: WalkParams, /, *, twin: bool = False
                  ) -> tuple[Walk, Recorder]:
    """:func:`walk_for` that also returns the recorder (commands and states per move; the
    ``memoryless`` check when ``twin``)."""
    from ..robot.simulate import simulate

    rec = Recorder(policy_factory(params), twin)
    walk = simulate(street, rec, unit=params.unit, max_moves=params.max_moves,  # type: ignore[arg-type]
                    oracle=params.reading == "oracle")
    return walk, rec
