"""The funnel strategy of Tabatabaei and Ghodsi, deterministic and randomized, one implementation.

Based on: Tabatabaei and Ghodsi, section 2.3 (the update rules 1-3 and "by moving towards
``g_r`` and ``g_l``, these gaps never merge with other gaps"), section 3.1 (the deterministic
strategy: ``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}``, odd stages toward ``g_r``, even toward
``g_l``) and section 3.2 (the randomized one: per funnel ``eps ~ U[0, 1)`` scales the step to
``2^eps`` and a fair coin ``X`` picks the first direction); docs/design.md §2.5, 2.7, 2.8 and
claims ``terminates``, ``memoryless``, ``update-rules``; the gap handles of
:mod:`exactstreet.robot.gnt` (a merge makes a new handle; a split of a merged node restores its
children; any other split keeps the splitting gap's handle for the near part and gives the gap
behind a new one).

**Behaviour**, at every observation, after applying the update rules to its events:

1. ``t`` visible: :class:`~exactstreet.robot.sensor.MoveToTarget`.
2. Neither ``g_l`` nor ``g_r`` known (the start, or both lost): identify them with the reading
   (:mod:`exactstreet.policies.readings`); none found: :class:`LostTarget`.
3. One of them, or both collinear (one group of ``Observation.collinear``): walk toward it (the
   nearer of the two when collinear) until an event, ``MoveToward(h, None)``; no funnel.
4. Both, not collinear — a funnel.  A *fresh* funnel (none running, or the running one ended by
   rule 2) draws its ``eps`` and first side and starts stage 1.  Stage ``i`` walks ``a_i`` units
   (scaled by ``2^eps``) toward the gap of its side, odd stages on the first side, even stages on
   the other.  A stage cut short by an event (``stop == "event"``) continues toward the *current*
   gap of its side with ``resume=True`` (the world keeps the exact remainder); a stage walked out
   (``stop == "length"``) is followed by stage ``i + 1``.

**Update rules** (the events of the last move, in order):

* rule 1 — ``g_r`` splits into itself and another ``R`` gap: ``g_r`` becomes that gap (``L``
  symmetric); the funnel goes on;
* rule 2 — ``g_r`` splits into itself and an ``L`` gap: that gap becomes ``g_l``, ``g_r`` stays
  (the near part), the funnel ends (a critical point), and a fresh one starts if the situation is
  still a funnel (``L`` symmetric);
* rule 3 — ``g_l`` or ``g_r`` disappears, or is no longer observed (its vertex was reached): it is
  gone; the funnel ends (the other is walked toward).
* arrival (``arrival="rules"``, the default) — at the reached vertex of the gap walked toward the
  world reports the gaps of its pocket as splits of it; they go through rules 1-2 like any split
  and the reached gap is gone (rule 3) unless rule 1 handed its role on; then the stage goes on
  with the rest of its length (``resume=True``), as after an event: arrival is no critical
  point.  Several children of one label (rule 1 for the reached gap's own label, rule 2 for
  the other): the reading chooses among them (outside the paper's words; logged; read one
  split at a time, the last rule-2 split would win, even a primitive gap).
  ``arrival="restart"`` (a variant): the reached gap's role is named again with the reading,
  and so is the other role, but only with one of the opened gaps; a new funnel starts.
* several splits of one gap at one point (the robot passes through its vertex) — each is read
  against the roles held before the point's events: after rule 1 replaced ``g_l`` by one child,
  a second split of the old ``g_l`` into an ``R`` gap still sets ``g_r`` (rule 2).

"Itself" of a split is the handle that stays (``(m,) -> (m, b)``) or, for a split restoring a
merged node's children, the near child, which :mod:`exactstreet.robot.gnt` lists first.  The label
of the other gap is read from the observation.  Outside the paper (each case appended to ``log``):

* the other gap of a split is no longer observed (split and gone at one point): the near part
  keeps the role, the other gap is ignored;
* ``g_l``/``g_r`` merges (the paper: never): the merged handle takes its role and the funnel goes
  on; if ``g_l`` and ``g_r`` merge with each other, the merged gap takes the role its label names
  and the other role is lost (both, when its label is unknown);
* ``g_l``/``g_r`` absent from the observation with no disappearance and no arrival: gone.

**Memoryless**: everything the decisions read is :meth:`FunnelStrategy.state` (``g_l``,
``g_r``, the running funnel's stage, ``eps`` and first side, the number of funnels started, and
the RNG state), plus the constructor's parameters; ``log`` is written, never read.
"""

from __future__ import annotations

import numbers
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

from ..errors import ExactStreetError, InputError
from ..paper import STAGE_A1, STAGE_A2, STAGE_RATIO
from ..robot.sensor import (
    Command,
    EventKind,
    EventView,
    MoveToTarget,
    MoveToward,
    Observation,
    PolicyGaveUp,
)
from .readings import reading_by_name

__all__ = ["ARRIVALS", "Arrival", "FunnelStage", "FunnelStrategy", "LostTarget", "Side",
           "StrategyState"]

Side = Literal["right", "left"]
#: What the strategy does where it reaches the vertex of the gap it walks toward:
#: ``"rules"`` (the paper: the splits reported there go through rules 1-3 and the stage goes
#: on) or ``"restart"`` (a variant: the roles are named again by the reading, a new funnel).
Arrival = Literal["rules", "restart"]
ARRIVALS: tuple[str, ...] = ("rules", "restart")


class LostTarget(PolicyGaveUp):
    """The target is invisible and the strategy has no gap to walk toward (``reason``)."""


@dataclass(frozen=True)
class FunnelStage:
    """The running funnel: the current stage ``i >= 1``, its ``eps`` and the first side."""

    stage: int
    #: ``None`` when the step factor ``2^eps`` was drawn directly (``factor``).
    eps: Fraction | None
    first: Side
    #: The step factor ``2^eps`` as an exact rational, when drawn (seeded runs); else ``None``.
    factor: Fraction | None = None


@dataclass(frozen=True)
class StrategyState:
    """Everything the strategy remembers between two observations (claim ``memoryless``)."""

    g_l: int | None
    g_r: int | None
    #: ``None`` when the last command was not a funnel stage.
    funnel: FunnelStage | None
    #: How many funnels were started (indexes an explicit ``schedule``).
    funnels: int
    #: ``random.Random.getstate()`` of the policy's generator (``None`` when it has none).
    rng: tuple[Any, ...] | None


def _other(side: Side) -> Side:
    return "left" if side == "right" else "right"


def _exact(name: str, value: object, *, positive: bool = True) -> Fraction:
    if isinstance(value, bool) or not isinstance(value, numbers.Rational):
        raise InputError(f"{name} must be an exact rational (int or Fraction), not "
                         f"{type(value).__name__} {value!r}", field=name)
    q = Fraction(value.numerator, value.denominator)
    if positive and q <= 0:
        raise InputError(f"{name} must be positive, got {q}", field=name)
    return q


def _epsilon(name: str, value: object) -> Fraction:
    q = _exact(name, value, positive=False)
    if not 0 <= q < 1:
        raise InputError(f"{name} must lie in [0, 1), got {q}", field=name)
    return q


def _side(name: str, value: Any) -> Side:
    if value not in ("right", "left"):
        raise InputError(f"{name} must be 'right' or 'left', got {value!r}", field=name)
    return value


class FunnelStrategy:
    """The paper's strategy: walk toward the one known gap, zig-zag with growing steps in a funnel.

    Based on: Tabatabaei and Ghodsi, sections 2.3, 3.1, 3.2 (module docstring).

    Parameters (the paper's values are the defaults):

    * ``reading`` — ``"scan"``, ``"adjacent"``, ``"oracle"`` or a callable
      ``(obs, *, heading) -> (g_l, g_r)``; used at the start and when both gaps are lost;
    * ``a1``, ``a2``, ``ratio`` — stage lengths ``a_1``, ``a_2``, ``a_i = ratio * a_{i-1}``
      (``i >= 3``), exact positive rationals, in units of ``u`` (times ``2^eps``);
    * ``first`` — the side of the odd stages (deterministic, or randomized with a fixed ``eps``);
    * ``arrival`` — ``"rules"`` (the paper's rules 1-3 at a reached gap vertex, the stage goes
      on) or the variant ``"restart"`` (a new funnel there); docs/policies.md, "Arrival";
    * ``randomized`` — per funnel a pair ``(eps, X)``, ``X = 1``: odd stages toward ``g_r``
      (the paper's "If X is 1/0 ... towards g_r/g_l"), from exactly one source:
      ``schedule`` (a sequence of ``(eps, X)``, the ``k``-th funnel uses entry ``k``; a funnel
      beyond its end raises :class:`~exactstreet.errors.InputError`), or ``eps``
      (every funnel uses ``eps`` and ``first``), or ``seed`` (default): a ``random.Random(seed)``
      held by the policy draws the step factor ``2^eps`` itself (``FunnelStage.factor``, an
      exact rational on the grid ``1 + k/2^eps_bits`` with the law of ``2^eps``, see
      :meth:`_draw_factor`) — then ``X = getrandbits(1)``.

    Time: O(k + e) per observation (k gaps, e events).  Degenerate cases: module docstring.

    >>> from exactstreet.robot.sensor import GapView, Observation
    >>> s = Observation((GapView(1, "R", False), GapView(2, "L", False)), False, (), False)
    >>> p = FunnelStrategy()
    >>> p.start(s)
    MoveToward(handle=1, length=Fraction(1, 1), eps=Fraction(0, 1), resume=False, factor=None)
    >>> p.step(Observation(s.gaps, False, (), False, stop="length")).length
    Fraction(3, 1)
    """

    def __init__(
        self,
        reading: str | Callable[..., tuple[int | None, int | None]] = "scan",
        *,
        a1: int | Fraction = STAGE_A1,
        a2: int | Fraction = STAGE_A2,
        ratio: int | Fraction = STAGE_RATIO,
        first: Side = "right",
        randomized: bool = False,
        seed: int | None = None,
        eps: int | Fraction | None = None,
        schedule: Sequence[tuple[int | Fraction, int]] | None = None,
        eps_bits: int = 64,
        arrival: Arrival = "rules",
    ) -> None:
        if arrival not in ARRIVALS:
            raise InputError(f"arrival must be one of {', '.join(ARRIVALS)}, got {arrival!r}",
                             field="arrival")
        self.arrival: Arrival = arrival
        if isinstance(reading, str):
            self._reading = reading_by_name(reading)
            reading_name = reading
        elif callable(reading):
            self._reading = reading
            reading_name = getattr(reading, "__name__", "custom")
        else:
            raise InputError(f"reading must be a name or a callable, not {reading!r}",
                             field="reading")
        self.a1 = _exact("a1", a1)
        self.a2 = _exact("a2", a2)
        self.ratio = _exact("ratio", ratio)
        self.first = _side("first", first)
        self.randomized = bool(randomized)
        if isinstance(eps_bits, bool) or not isinstance(eps_bits, int) or eps_bits < 1:
            raise InputError(f"eps_bits must be a positive int, got {eps_bits!r}",
                             field="eps_bits")
        self.eps_bits = eps_bits
        self.eps: Fraction | None = None
        self.schedule: tuple[tuple[Fraction, int], ...] | None = None
        rng: random.Random | None = None
        if not self.randomized:
            for name, v in (("seed", seed), ("eps", eps), ("schedule", schedule)):
                if v is not None:
                    raise InputError(f"{name} is for the randomized strategy "
                                     "(pass randomized=True)", field=name)
        else:
            given = [n for n, v in (("seed", seed), ("eps", eps), ("schedule", schedule))
                     if v is not None]
            if len(given) > 1:
                raise InputError(f"give one source of (eps, X), not {' and '.join(given)}",
                                 field=given[1])
            if schedule is not None:
                entries = []
                for k, entry in enumerate(schedule):
                    try:
                        e, x = entry
                    except (TypeError, ValueError):
                        raise InputError(f"schedule[{k}] must be a pair (eps, X), got "
                                         f"{entry!r}", field=f"schedule[{k}]") from None
                    if isinstance(x, bool) or x not in (0, 1):
                        raise InputError(f"schedule[{k}]: X must be 0 or 1, got {x!r}",
                                         field=f"schedule[{k}][1]")
                    entries.append((_epsilon(f"schedule[{k}][0]", e), int(x)))
                self.schedule = tuple(entries)
            elif eps is not None:
                self.eps = _epsilon("eps", eps)
            else:
                rng = random.Random(seed)
        self.name = f"funnel-{'rand' if self.randomized else 'det'}/{reading_name}" + (
            "/restart" if arrival == "restart" else "")
        self._rng = rng
        #: Diagnostics (decisions outside the paper), appended, never read by the strategy.
        self.log: list[str] = []
        self._gl: int | None = None
        self._gr: int | None = None
        self._funnel: FunnelStage | None = None
        self._funnels = 0

    # -- state (claim memoryless) ----------------------------------------------------------

    def state(self) -> StrategyState:
        """The whole memory of the strategy (claim ``memoryless``)."""
        return StrategyState(self._gl, self._gr, self._funnel, self._funnels,
                             None if self._rng is None else self._rng.getstate())

    def restore(self, state: StrategyState, /) -> None:
        """Set the memory to ``state`` (a policy built with the same parameters then answers
        exactly as the one ``state`` came from)."""
        self._gl, self._gr, self._funnel, self._funnels = (
            state.g_l, state.g_r, state.funnel, state.funnels)
        if self._rng is not None and state.rng is not None:
            self._rng.setstate(state.rng)

    def stage_length(self, i: int, /) -> Fraction:
        """``a_i``: ``a_1``, ``a_2``, then ``ratio * a_{i-1}`` (units of ``u·2^eps``).

        >>> [int(FunnelStrategy().stage_length(i)) for i in range(1, 6)]
        [1, 3, 6, 12, 24]
        """
        if i < 1:
            raise InputError(f"stages start at 1, got {i}", field="i")
        if i == 1:
            return self.a1
        return self.a2 * self.ratio ** (i - 2)

    # -- the Policy protocol ---------------------------------------------------------------

    def start(self, obs: Observation) -> Command:
        """The first command, at ``s``: identify ``g_l``/``g_r`` with the reading."""
        self._gl = self._gr = None
        self._funnel = None
        self._funnels = 0
        return self._decide(obs, broken=False)

    def step(self, obs: Observation) -> Command:
        """The next command after a move: update ``g_l``/``g_r`` by the events, then decide."""
        broken = self._update(obs)
        return self._decide(obs, broken=broken)

    # -- update rules (paper section 2.3) ---------------------------------------------------

    def _label(self, obs: Observation, h: int) -> str | None:
        g = obs.by_handle(h)
        return None if g is None else g.label

    def _update(self, obs: Observation) -> bool:
        """Apply rules 1-3 to the events of ``obs``; ``True`` when rule 2 ended the funnel."""
        broken = False
        gone_by_event: set[int] = set()
        # Arrival at a gap's vertex (stop "reached"): the gap's pocket opens and every gap that
        # shows behind it comes as a split of the reached gap, all at one point.
        arrival = {ev.before[0] for ev in obs.events
                   if obs.stop == "reached" and ev.kind == EventKind.SPLIT
                   and len(ev.before) == 1 and obs.by_handle(ev.before[0]) is None}
        if self.arrival == "restart":
            return self._update_restart(obs, arrival)
        held = {"_gl": self._gl, "_gr": self._gr}
        # the paper's rules at arrival (section 2.3; "the split and disappearance events may
        # occur concurrently"): every split of the reached gap goes through rule 1 or 2, read
        # against the roles held before the point's events; the reached gap itself is gone
        # (rule 3) unless rule 1 handed its role on.  Several children of the reached gap's own
        # label: rule 1 names one gap, the reading chooses which (see _arrival_choice).
        for ev in obs.events:
            if ev.kind == EventKind.SPLIT:
                broken |= self._split(obs, ev, held)
            elif ev.kind == EventKind.DISAPPEAR:
                for h in ev.before:
                    gone_by_event.add(h)
                    if h == self._gl:
                        self._gl = None
                    if h == self._gr:
                        self._gr = None
            elif ev.kind == EventKind.MERGE:
                self._merge(obs, ev)
            # an appearance makes a primitive gap: never g_l or g_r
        self._arrival_choice(obs, arrival, held)
        self._drop_unobserved(obs, gone_by_event)
        return broken

    def _arrival_choice(self, obs: Observation, arrival: set[int],
                        held: dict[str, int | None]) -> None:
        """Several gaps of one label split off a reached tracked gap at once: rule 1 ("g_r
        will be replaced by the r-gap", children of its own label) or rule 2 (children of the
        other label, which name the other role) names one gap, and which one is outside the
        paper's words; read one split at a time, the world's order would decide (the last
        rule-2 split would win, a primitive gap as readily as the one hiding ``t``).  The
        reading, restricted to those children, chooses (the oracle: the paper's definition,
        the most advanced non-primitive gap, section 2.2); when it names none of them the
        rules' result stays, and either way it is logged."""
        for role, own in (("_gl", "L"), ("_gr", "R")):
            m = held[role]
            if m is None or m not in arrival:
                continue
            for label in (own, "R" if own == "L" else "L"):
                target = role if label == own else ("_gr" if role == "_gl" else "_gl")
                kids = [h for ev in obs.events
                        if ev.kind == EventKind.SPLIT and ev.before == (m,)
                        for h in ev.after if h != m and self._label(obs, h) == label]
                if len(kids) < 2:
                    continue
                try:
                    gl, gr = self._reading(obs, heading=None)
                except ExactStreetError:
                    gl = gr = None
                pick = gl if target == "_gl" else gr
                if pick in kids and getattr(self, target) in kids:
                    setattr(self, target, pick)
                which = "its label" if label == own else f"the other label {label}"
                self.log.append(f"arrival at {role[1:]} = {m}: {len(kids)} children of {which} "
                                f"{kids}; {target[1:]} = {getattr(self, target)}")

    def _drop_unobserved(self, obs: Observation, gone_by_event: set[int]) -> None:
        for role in ("_gl", "_gr"):
            h = getattr(self, role)
            if h is not None and obs.by_handle(h) is None:
                if h not in gone_by_event and obs.stop != "reached":
                    self.log.append(f"{role[1:]} = {h} is no longer observed, with no "
                                    "disappearance event: taken as gone")
                setattr(self, role, None)

    def _update_restart(self, obs: Observation, arrival: set[int]) -> bool:
        """The variant ``arrival="restart"``: the reached gap is taken as gone (rule 3) and its
        role is named again with the reading; the other role is named again too, but only
        with one of the opened gaps (they split off a tracked gap, so rules 1-2 hand each the
        role of its label); a new funnel starts (docs/policies.md, "Arrival")."""
        broken = False
        gone_by_event: set[int] = set()
        lost_roles = [r for r in ("_gl", "_gr") if getattr(self, r) in arrival]
        # the gaps shown behind the reached one are splits of a tracked gap, so rules 1-2 hand
        # each the role of its label (rule 2: an R gap split off g_l is set as g_r, even when
        # g_r is held); the other role is therefore named again too, but only with one of them
        opened = {h for ev in obs.events if ev.kind == EventKind.SPLIT and ev.before
                  and ev.before[0] in arrival for h in ev.after}
        held = {"_gl": self._gl, "_gr": self._gr}
        for ev in obs.events:
            if ev.kind == EventKind.SPLIT and ev.before and ev.before[0] in arrival:
                continue
            if ev.kind == EventKind.SPLIT:
                broken |= self._split(obs, ev, held)
            elif ev.kind == EventKind.DISAPPEAR:
                for h in ev.before:
                    gone_by_event.add(h)
                    if h == self._gl:
                        self._gl = None
                    if h == self._gr:
                        self._gr = None
            elif ev.kind == EventKind.MERGE:
                self._merge(obs, ev)
            # an appearance makes a primitive gap: never g_l or g_r
        self._drop_unobserved(obs, gone_by_event)
        if lost_roles and not obs.target_visible:
            gl, gr = self._reading(obs, heading=None)
            for role, value in (("_gl", gl), ("_gr", gr)):
                if value in (self._gl, self._gr):
                    continue
                if role in lost_roles or value in opened:
                    setattr(self, role, value)
            broken = True
        return broken

    def _split(self, obs: Observation, ev: EventView,
               held: dict[str, int | None] | None = None) -> bool:
        """One split (rules 1, 2).  ``held``: the roles as they were before this observation's
        events, so that a second split of a gap at the same point still counts after the first
        one replaced it by rule 1 (the paper: events at one point may occur concurrently)."""
        if len(ev.before) != 1 or len(ev.after) != 2:
            raise InputError(f"a split must be (m,) -> (a, b), got {ev.before} -> {ev.after}",
                             field="events")
        (m,) = ev.before
        replaced = False
        if m == self._gr:
            role, other = "_gr", "_gl"
        elif m == self._gl:
            role, other = "_gl", "_gr"
        elif held is not None and m in (held["_gl"], held["_gr"]):
            # m held a role at this point and an earlier split here replaced it (rule 1)
            role, other = ("_gr", "_gl") if m == held["_gr"] else ("_gl", "_gr")
            replaced = True
        else:
            return False
        if m in ev.after:
            near, far = m, ev.after[1] if ev.after[0] == m else ev.after[0]
        else:  # a merged node restores its children, the near one first (exactstreet.robot.gnt)
            near, far = ev.after
        own = "R" if role == "_gr" else "L"
        far_label = self._label(obs, far)
        if far_label is None:
            self.log.append(f"split of {role[1:]} = {m} into {near}, {far}: {far} is no longer "
                            f"observed; {near} keeps the role")
            if not replaced:
                setattr(self, role, near)
            return False
        if far_label == own:  # rule 1
            if replaced:
                self.log.append(f"{m} split twice at one point into gaps of its own label; "
                                f"{role[1:]} stays {getattr(self, role)}")
                return False
            setattr(self, role, far)
            return False
        if not replaced:
            setattr(self, role, near)  # rule 2: a critical point, the funnel ends
        setattr(self, other, far)
        return True

    def _merge(self, obs: Observation, ev: EventView) -> None:
        roles = [r for r in ("_gl", "_gr") if getattr(self, r) in ev.before]
        if not roles:
            return
        if len(ev.after) != 1:
            raise InputError(f"a merge must be (a, b) -> (m,), got {ev.before} -> {ev.after}",
                             field="events")
        (m,) = ev.after
        if not obs.target_visible:  # on the way to a visible target a merge is harmless
            self.log.append(f"{' and '.join(r[1:] for r in roles)} merged into {m} "
                            "(the paper: never)")
        if len(roles) == 1:
            setattr(self, roles[0], m)
            return
        label = self._label(obs, m)
        self._gl = m if label == "L" else None
        self._gr = m if label == "R" else None

    # -- decisions (paper section 3.1, 3.2) -------------------------------------------------

    def _identify(self, obs: Observation) -> None:
        gl, gr = self._reading(obs, heading=None)
        self._gl, self._gr = gl, gr
        if self._funnels or obs.stop != "start":
            self.log.append(f"both gaps lost: the reading gives g_l = {gl}, g_r = {gr}")

    def _fresh(self) -> FunnelStage:
        k = self._funnels
        self._funnels += 1
        if not self.randomized:
            return FunnelStage(1, Fraction(0), self.first)
        if self.schedule is not None:
            if k >= len(self.schedule):
                raise InputError(f"funnel {k} needs schedule[{k}], the schedule has "
                                 f"{len(self.schedule)} entries", field="schedule")
            e, x = self.schedule[k]
            return FunnelStage(1, e, "right" if x == 1 else "left")
        if self.eps is not None:
            return FunnelStage(1, self.eps, self.first)
        assert self._rng is not None
        m = self._draw_factor()
        x = self._rng.getrandbits(1)
        return FunnelStage(1, None, "right" if x == 1 else "left", m)

    def _draw_factor(self) -> Fraction:
        """``2^eps`` for ``eps ~ U[0, 1)``: the law of density ``1/(m ln 2)`` on ``[1, 2)``,
        restricted to the grid ``1 + k/2^b`` (``b = eps_bits``) by rejection — a grid point
        ``m`` is kept with probability ``ceil(2^b/m)/2^b``, which is ``1/m`` up to ``2^-b``.

        The factor, not ``eps``, is what the walk uses; drawn this way it is rational, so the
        positions stay in the square-root field of the street (a rational ``eps = k/2^64``
        would make ``2^eps`` an algebraic number of degree ``2^64``, beyond any exact zero
        test).  An explicit ``eps`` or ``schedule`` still walks the exact ``2^eps``."""
        assert self._rng is not None
        b = self.eps_bits
        while True:
            k = self._rng.getrandbits(b)
            j = self._rng.getrandbits(b)
            if j * ((1 << b) + k) < 1 << (2 * b):  # j/2^b < 1/m
                return Fraction((1 << b) + k, 1 << b)

    def _stage_command(self, f: FunnelStage, *, resume: bool) -> MoveToward:
        side = f.first if f.stage % 2 == 1 else _other(f.first)
        h = self._gr if side == "right" else self._gl
        assert h is not None
        if resume:
            return MoveToward(h, None, f.eps, resume=True, factor=f.factor)
        return MoveToward(h, self.stage_length(f.stage), f.eps, factor=f.factor)

    def _decide(self, obs: Observation, *, broken: bool) -> Command:
        running = None if broken else self._funnel
        self._funnel = None
        if obs.target_visible:
            return MoveToTarget()
        if self._gl is None and self._gr is None:
            self._identify(obs)
            running = None
        gl, gr = self._gl, self._gr
        if gl is None and gr is None:
            raise LostTarget("the target is invisible and no non-primitive gap is identified "
                             f"(gaps seen: {[(g.handle, g.label, g.primitive) for g in obs.gaps]})")
        if gl is not None and gr is not None:
            group = next((grp for grp in obs.collinear if gl in grp and gr in grp), None)
            if group is None:  # a funnel
                if running is None:
                    self._funnel = self._fresh()
                    return self._stage_command(self._funnel, resume=False)
                if obs.stop == "event" or (obs.stop == "reached" and self.arrival == "rules"):
                    # rules 1-3 kept the funnel at an event or at the reached vertex: the
                    # stage goes on with what is left of its length (section 3.1: "until a
                    # critical point of the funnel is achieved")
                    self._funnel = running
                    return self._stage_command(running, resume=True)
                if obs.stop != "length":
                    self.log.append(f"stop {obs.stop!r} in a funnel with both gaps observed: "
                                    "taken as the end of the stage")
                self._funnel = FunnelStage(running.stage + 1, running.eps, running.first,
                                           running.factor)
                return self._stage_command(self._funnel, resume=False)
            target = next(h for h in group if h in (gl, gr))  # the nearer of the two
        else:
            target = gl if gl is not None else gr
        assert target is not None
        return MoveToward(target, None)
