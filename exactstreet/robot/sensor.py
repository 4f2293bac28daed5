"""The robot's side of the sensor: observations and commands, with no coordinates in them.

Based on: docs/design.md sections 2.3, 2.5, 2.7 and 5; the sensing model of Tabatabaei and Ghodsi,
section 2.1 (gaps labelled ``L``/``R`` in angular order, the target flag, motion toward a gap),
and the Gap Navigation Tree of Tovar, Murrieta-Cid and LaValle (stable gap handles, primitive
flags).

This module is the only one a policy may import (enforced by ``tests/test_layers.py``).  It
holds no number but integers and rationals chosen by the policy itself (how far to walk, in
units of the step ``u``); nothing in it reveals a position, a distance or an angle.

The world translates: a gap handle is an opaque integer that stays the same while the gap exists
(across events, as the Gap Navigation Tree rules say), the gap order is the sensor's angular
order (cyclic in the interior, linear on the boundary), and a command names a handle.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from fractions import Fraction
from typing import Literal, Protocol

from ..errors import ExactStreetError

__all__ = [
    "Command",
    "EventKind",
    "EventView",
    "GapView",
    "MoveToTarget",
    "MoveToward",
    "Observation",
    "Policy",
    "PolicyGaveUp",
    "PolicyState",
]


class EventKind(StrEnum):
    """The four critical events of a gap sensor (the paper, section 2.1)."""

    APPEAR = "appearance"
    DISAPPEAR = "disappearance"
    MERGE = "merge"
    SPLIT = "split"


@dataclass(frozen=True)
class GapView:
    """One gap as the robot perceives it."""

    handle: int
    label: Literal["L", "R"]
    #: ``True`` when the gap appeared during the walk (its pocket was already seen).
    primitive: bool


@dataclass(frozen=True)
class EventView:
    """One critical event met during the last move.

    ``before``: the handles that took part before the event; ``after``: the handles after it.
    Appearance: ``() -> (new,)``; disappearance: ``(old,) -> ()``; merge: ``(a, b) -> (m,)``;
    split: ``(m,) -> (a, b)``.  Events met at one point share ``point_index``.
    """

    kind: EventKind
    before: tuple[int, ...]
    after: tuple[int, ...]
    point_index: int


@dataclass(frozen=True)
class Observation:
    """What the sensor reports after a move (or at the start)."""

    #: The gaps in the sensor's angular order (counter-clockwise).
    gaps: tuple[GapView, ...]
    #: Whether the order is cyclic (robot in the interior) or linear (robot on the boundary).
    cyclic: bool
    #: Groups of handles seen at one angle (the robot is on their common line), nearest first.
    collinear: tuple[tuple[int, ...], ...]
    target_visible: bool
    #: Events met during the move that led here, in order.
    events: tuple[EventView, ...] = ()
    #: Why the last move stopped: ``"start"``, ``"length"`` (the commanded length is walked),
    #: ``"event"`` (a critical event or the sighting of the target), ``"reached"`` (the gap's
    #: vertex or the target).  How far the robot got is not told: it measures no distance.
    stop: Literal["start", "length", "event", "reached"] = "start"
    #: Ground truth ``(g_l, g_r)`` handles — the gaps whose pockets are Klein's ``v_l``, ``v_r``
    #: — given **only** when the simulation runs the ``oracle`` reading; ``None`` otherwise.  A
    #: sensor-only reading must not look at it (its claim would not be sensor-only).
    oracle: tuple[int | None, int | None] | None = None

    def by_handle(self, handle: int) -> GapView | None:
        for g in self.gaps:
            if g.handle == handle:
                return g
        return None


@dataclass(frozen=True)
class MoveToward:
    """Walk toward the vertex of gap ``handle``.

    ``length``: how far, in units of ``u`` scaled by ``2^eps`` (``None``: until the vertex is
    reached or an event stops the move).  ``resume=True``: walk what is left of the previous
    move's length, now toward ``handle`` — the robot counts its own steps, so it can finish a
    stage that an event interrupted, without knowing any distance itself (the world keeps the
    exact remainder).
    """

    handle: int
    length: Fraction | None
    #: ``None`` when ``factor`` gives ``2^eps`` directly.
    eps: Fraction | None = Fraction(0)
    resume: bool = False
    #: The step factor ``2^eps`` as an exact rational (a drawn step); overrides ``eps``.
    factor: Fraction | None = None


@dataclass(frozen=True)
class MoveToTarget:
    """Walk straight to the target (it is visible)."""


Command = MoveToward | MoveToTarget


class PolicyGaveUp(ExactStreetError):
    """The policy has no command to give (``str(exc)`` says why): a finding about the policy,
    which the simulator records as the walk's outcome ``lost: ...``, not a failure of the run.

    Raised by :meth:`Policy.start` or :meth:`Policy.step`; the strategy's ``LostTarget`` (no gap
    to walk toward) and the readings' ``ReadingUndefined`` (no reference in a cyclic order) are
    its kinds.
    """


class PolicyState(Protocol):
    """What the verifier reads of a policy's memory: the gaps it holds as ``g_l``, ``g_r``
    (handles, ``None`` when it holds none), to compare with the ground truth."""

    @property
    def g_l(self) -> int | None: ...

    @property
    def g_r(self) -> int | None: ...


class Policy(Protocol):
    """A strategy: it sees observations and answers commands; it holds only its own state.

    ``start`` and ``step`` raise :class:`PolicyGaveUp` when the policy has no command to give.
    """

    name: str

    def start(self, obs: Observation) -> Command: ...

    def step(self, obs: Observation) -> Command: ...

    def state(self) -> PolicyState:
        """The policy's memory after its last answer (read by the simulator, never by the
        world: the robot's commands depend on it only through ``start``/``step``)."""
        ...
