"""The exact world loop: a policy walks a street through the sensor; the trace keeps everything.

Based on: docs/design.md sections 2.7-2.10.  The policy sees only :mod:`exactstreet.robot.sensor`
observations; the loop translates its commands into exact moves of :class:`~exactstreet.robot.world.
World` and records, at every stop, the policy's ``g_l``/``g_r`` (as gap vertices) beside the
ground truth (the gap hiding ``t``, Klein's ``v_l``, ``v_r``).  A walk that does not reach ``t``
within ``max_moves`` ends ``undecided`` with that reason rather than hanging; an exact predicate
that cannot be decided within the budget of :mod:`exactstreet.numbers.algebraic` ends it
``undecided`` too, with the expression that could not be decided.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import UndecidedError
from ..geometry.shortest_path import shortest_path, shortest_path_length
from ..numbers.scalar import Scalar, ScalarPoint
from ..streets.street import Street
from .sensor import Policy, PolicyGaveUp
from .world import MoveRecord, StopTruth, World

__all__ = ["Step", "Walk", "simulate"]


@dataclass(frozen=True)
class Step:
    """One move with the policy's view of ``g_l``/``g_r`` (vertices) when it gave the command,
    and after the move."""

    record: MoveRecord
    policy_before: tuple[int | None, int | None]
    policy_after: tuple[int | None, int | None]


@dataclass(frozen=True)
class Walk:
    """The trace of a walk and its exact figures."""

    street: Street
    policy: str
    unit: Scalar
    steps: tuple[Step, ...]
    start_truth: StopTruth
    start_policy: tuple[int | None, int | None]
    path: tuple[ScalarPoint, ...]
    length: Scalar
    shortest: tuple[int, ...]
    shortest_length: Scalar
    #: ``length / shortest_length`` when the walk reached ``t``, else ``None``.
    ratio: Scalar | None
    reached: bool
    #: ``"reached"``, ``"max-moves"``, ``"undecided: ..."`` or ``"lost: ..."``.
    outcome: str


def _view(world: World, policy: Policy) -> tuple[int | None, int | None]:
    """The policy's current ``(g_l, g_r)`` as gap vertices (``None`` when unknown)."""
    assert world.gnt is not None
    st = policy.state()
    out = []
    for h in (st.g_l, st.g_r):
        node = None if h is None else world.gnt.by_handle(h)
        out.append(None if node is None else node.vertex)
    return (out[0], out[1])


def simulate(street: Street, policy: Policy, *, unit: Scalar = 1, max_moves: int = 200,
             oracle: bool = False) -> Walk:
    """Walk ``policy`` from ``s`` until it stands on ``t`` or ``max_moves`` moves are made.

    Time: each move costs O(c) exact readings for ``c`` critical lines crossed, each O(n log n)
    predicates (more at algebraic positions).  ``oracle=True`` hands the ground-truth extremes
    to the policy (only the ``oracle`` reading may use them).
    """
    world = World(street, unit=unit, oracle=oracle)
    steps: list[Step] = []
    outcome = "max-moves"
    start_truth = world.truth()
    start_policy: tuple[int | None, int | None] = (None, None)
    try:
        obs = world.observe()
        cmd = policy.start(obs)
        start_policy = _view(world, policy)
        for _ in range(max_moves):
            before = _view(world, policy)
            obs = world.execute(cmd)
            if world.at_target():
                steps.append(Step(world.trace[-1], before, before))
                outcome = "reached"
                break
            cmd = policy.step(obs)
            steps.append(Step(world.trace[-1], before, _view(world, policy)))
    except UndecidedError as exc:
        outcome = f"undecided: {exc}"
    except PolicyGaveUp as exc:  # a policy that gives up is a finding about the policy
        outcome = f"lost: {exc}"
    odd = world.unexplained()
    if odd and not outcome.startswith("undecided"):
        e = odd[0]
        outcome = (f"undecided: the world met a change no critical line explains ({e.kind} of "
                   f"vertex {street.polygon.input_index(e.vertices[0])} at {e.point})")
    P = street.polygon
    sp = shortest_path(P, street.s, street.t)
    sp_len = shortest_path_length(P, sp)
    length = world.path_length()
    reached = outcome == "reached" and not odd
    return Walk(street, policy.name, unit, tuple(steps),
                start_truth, start_policy, tuple(world.path), length, tuple(sp), sp_len,
                length / sp_len if reached else None, reached, outcome)
