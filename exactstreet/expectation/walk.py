"""The parametric walk: one exact walk for a whole box of draws (docs/expect.md).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Any, ClassVar, Literal

from ..errors import InputError, UndecidedError
from ..numbers.algebraic.piece_sign import range_split_budget, range_split_sign
from ..numbers.algebraic.pieces import (
    PieceContext,
    Side,
    SideUndecided,
    sign_if_constant,
    substitute,
)
from ..numbers.algebraic.real import depends_on_parameters, is_real, param, parameters
from ..policies import FunnelStrategy
from ..policies.strategy import LostTarget
from ..robot.sensor import MoveToward
from ..robot.world import World
from ..streets.street import Street
from .boxes import Box
from .enclosures import PLACEHOLDER

# -- the parametric walk -----------------------------------------------------------------------


class ParamWorld(World):
    """The world with the step factor of funnel ``k`` replaced by the parameter ``m_k``: a stage
    command carrying the placeholder ``eps`` of funnel ``k`` walks ``length * unit * m_k``."""

    factors: dict[Fraction, Any]
    #: Readings and truths taken at a point moved to its box centre (a count for reports).
    centred: int = 0
    #: Every critical line up front: a box's positions depend on the parameters, so no
    #: query has a ball and the lazy lines would build them all anyway; and the funnel
    #: entry's key (``_entry``) names the segments the robot stands on by their index in
    #: the whole list, as before.
    LAZY_LINES: ClassVar[bool] = False

    def _cell_point(self, p: Any) -> Any:
        """``p`` at the box centre when ``p(m)`` lies, for every ``m`` of the box, off every
        line through two vertices of the polygon; else ``None``.

        Then ``p(m)`` traces a continuous path inside one open cell of the arrangement of
        those lines, on which the combinatorial visibility — which vertices are seen, which
        are gaps with which labels in which angular order, whether ``t`` is seen — is constant
        (docs/expect.md, "readings"), so the reading at the centre is the reading for every
        ``m``: the walk's branches inside the sensor's sweep, which depend on where in the cell
        the point is, cannot split the box any more."""
        if not any(depends_on_parameters(c) for c in p):
            return None
        V = self.street.polygon.vertices
        px, py = p
        ctx = PieceContext._active
        side = ctx.side if ctx is not None and ctx.pivot is not None else None
        for i in range(len(V)):
            for j in range(i + 1, len(V)):
                (ax, ay), (bx, by) = V[i], V[j]
                o = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
                # a sign proved constant over the box by balls alone (no split, no fork)
                if sign_if_constant(o):
                    continue
                # the same, proved on sub-boxes of the box (docs/expect.md section 11)
                if (range_split_budget() > 0 and len(parameters(o)) >= 2
                        and range_split_sign(o, range_split_budget())):
                    continue
                # on a side of a transition the point crosses a line through two vertices
                # at m*, not on the side: the side rule proves the sign on the open side
                # (that orientation has a low degree, unlike the sweep's slope comparisons
                # at the point, which all have a pole at m*)
                if side is None or parameters(o) != (side.param,) or not _side_sign(o, side,
                                                                                     ctx.pivot):
                    return None
        # the centre of the part of the box the walk describes (a side's rational part)
        zones = getattr(self, "zones", {})
        centre = [(m, sum(zones.get(m._q.ident, (m._q.lo, m._q.hi))) / 2)
                  for m in self.factors.values() if depends_on_parameters(m)]
        self.centred += 1
        return (substitute(p[0], centre), substitute(p[1], centre))

    def _read(self, p: Any) -> Any:
        q = self._cell_point(p)
        if q is None:
            return super()._read(p)
        return replace(super()._read(q), point=p)

    def truth(self, at: Any = None) -> Any:
        q = None if at is None else self._cell_point(at)
        return super().truth(at if q is None else q)

    def execute(self, cmd: Any) -> Any:
        f = self.factors.get(cmd.eps) if isinstance(cmd, MoveToward) else None
        if f is None or cmd.resume or cmd.length is None:
            # a resumed stage walks the world's exact remainder, already in terms of m_k
            return super().execute(cmd)
        base = self.unit
        self.unit = base * f
        try:
            return super().execute(replace(cmd, eps=Fraction(0), factor=None))
        finally:
            self.unit = base


#: The form degree cap of the side rule in the reading cell test: an orientation of the point
#: with two vertices has a low degree; a larger form means an expensive proof (minutes on
#: funnel-split) for a shortcut the parametric reading can do without.
_CELL_FORM_DEGREE = 16


def _side_sign(x: Any, side: Side, pivot: Any) -> int:
    """The sign of ``x`` on the open side by the side rule, 0 when it is not proved."""
    from ..numbers.algebraic.piece_sign import decide_side

    try:
        return decide_side(x, side, pivot, _CELL_FORM_DEGREE)
    except (SideUndecided, UndecidedError):
        return 0


class NeedFunnel(Exception):  # noqa: N818 - a request to the subdivision loop
    """The walk asks for a funnel beyond the box's; ``entry``: the walk's state at that moment
    (:class:`FunnelEntry`, for the renewal of docs/expect.md section 10), or ``None``."""

    def __init__(self, entry: FunnelEntry | None = None) -> None:
        super().__init__()
        self.entry = entry


@dataclass(frozen=True)
class FunnelEntry:
    """The walk's state where it asks for the next funnel (docs/expect.md section 10).

    ``key``: an exact canonical text of everything the rest of the walk reads — the world's
    position, the segments it stands on, its sensor state and where it holds, the Gap
    Navigation Tree, the anchor of a straight run, the remaining stage length, the last
    recorded truth (the oracle reads it), the policy's whole memory
    (:meth:`~exactstreet.policies.FunnelStrategy.state`) but the count of funnels started,
    and the observation being decided on — or ``None`` when some part of it depends on a parameter
    (``why`` names the first such part).  ``prefix``: the ratio walked so far
    (path length / shortest path, a function of the box's parameters).  ``odd``: the
    prefix has a change no critical line explains."""

    key: str | None
    why: str
    prefix: Any
    #: The box's parameters (those of ``prefix``).
    params: tuple[Any, ...] = ()
    odd: str = ""


class Inconsistent(Exception):  # noqa: N818 - a fork branch no draw follows (premise P)
    pass


@dataclass
class Run:
    outcome: Literal["reached", "undecided"]
    ratio: Any = None
    params: tuple[Any, ...] = ()
    detail: str = ""


def walk_box(street: Street, box: Box, reading: str, unit: Any, sp: Any, max_moves: int,
             extra: tuple[tuple[int, Any], ...] = (), *, arrival: str = "rules") -> Run:
    """One walk over the whole box (``extra``: further funnels as full-range parameters, used
    by fork branches).  Raises SplitNeeded / ForkNeeded / NeedFunnel."""
    free: list[Any] = [param(f"m{k + 1}", a, b)
                       for k, (a, b) in enumerate(zip(box.lo, box.hi, strict=True))]
    # pinned funnels first (exact draws, docs/expect.md section 10), then the box's own
    ms: list[Any] = [m for _, m in box.pinned] + free
    coins = [c for c, _ in box.pinned] + list(box.coins)
    first = len(box.pinned)
    for coin, m in extra:
        coins.append(coin)
        ms.append(m)
    zones: dict[int, tuple[Any, Any]] = {}
    if box.cut is not None:
        # a one-sided walk: the pivot takes the side's sign, later signs of the cut factor
        # alone go to the side rule (algebraic.decide_side)
        c = box.cut
        ctx = PieceContext._active
        if ctx is None:
            raise RuntimeError("a one-sided walk needs an active PieceContext")
        ctx.side = Side(free[c.k], c.s, c.alpha, c.beta, c.mu)
        # a forked one-sided walk (_forked on a side) appends its branch's choices
        if c.pivot_sign not in (-1, 1):
            raise RuntimeError("a cut without the pivot's sign on its side")
        ctx.fork, ctx.choices = True, (c.pivot_sign,) + (ctx.choices if ctx.side_fork else ())
        zones[free[c.k]._q.ident] = c.zone(box.lo[c.k], box.hi[c.k])
    schedule = [(Fraction(k + 1, PLACEHOLDER), coins[k]) for k in range(len(coins))]
    policy = FunnelStrategy(reading, randomized=True, schedule=schedule,
                            arrival=arrival)  # type: ignore[arg-type]
    world = ParamWorld(street, unit=unit, oracle=reading == "oracle",
                        record_truth=reading == "oracle")
    world.factors = {e: m for (e, _), m in zip(schedule, ms, strict=True)}
    world.zones = zones
    try:
        obs = world.observe()
        cmd = policy.start(obs)
        for _ in range(max_moves):
            obs = world.execute(cmd)
            if world.at_target():
                break
            cmd = policy.step(obs)
        else:
            return Run("undecided", detail=f"t not reached within {max_moves} moves")
    except InputError as exc:
        if exc.field == "schedule":
            raise NeedFunnel(_entry(world, policy, obs, sp, tuple(ms[first:]))) \
                from None
        raise
    except LostTarget as exc:
        return Run("undecided", detail=f"the robot is lost: {exc}")
    except UndecidedError as exc:
        return Run("undecided", detail=f"undecided predicate: {exc}")
    odd = world.unexplained()
    if odd:
        ctx = PieceContext._active
        if ctx is not None and ctx.forked and (ctx.side is None or ctx.used > 1):
            raise Inconsistent(f"a change no critical line explains ({odd[0].kind})")
        return Run("undecided", detail=f"a change no critical line explains ({odd[0].kind})")
    return Run("reached", world.path_length() / sp, tuple(ms[first:]))


# -- the state at a funnel's entry (docs/expect.md section 10) ---------------------------------


def _entry(world: ParamWorld, policy: FunnelStrategy, obs: Any, sp: Any,
           params: tuple[Any, ...]) -> FunnelEntry:
    """The :class:`FunnelEntry` of a walk that has just asked for the next funnel (inside
    ``policy.start`` or ``policy.step`` on ``obs``)."""
    odd = world.unexplained()
    # the remaining length of the last stage is read only by a resumed stage; the next command
    # is the new funnel's first stage, a fresh length that sets it first (World.execute,
    # World._move) — unless the robot stands on that stage's gap vertex (World.
    # _arrive_in_place does not set it): then it is part of the state
    state = policy.state()
    assert world.gnt is not None
    heads = {n.vertex for h in (state.g_l, state.g_r) if h is not None
             for n in [world.gnt.by_handle(h)] if n is not None}
    standing = world._vertex_at(world.on)
    remaining = world.remaining if standing is not None and standing in heads else "unread"
    parts = {
        # the world (exactstreet.robot.world.World): what _move, execute and observe read
        "position": world.position, "on": sorted(world.on), "reading": world.reading,
        "state_point": world.state_point, "sensed": world.sensed, "gnt": world.gnt,
        "anchor": world.anchor, "anchor_vertex": world.anchor_vertex,
        "anchor_param": world.anchor_param, "remaining": remaining, "unit": world.unit,
        "truth": world.trace[-1].truth if world.trace else None,
        # the policy's whole memory (claim memoryless) and the observation it decides on
        # (the funnels started and the moves made are not state: the later funnels' draws
        # are independent of which index they have, and max_moves / max_funnels are budgets
        # of this computation, not of the walk, whose rest is the same random variable)
        "policy": (state.g_l, state.g_r, state.funnel, state.rng), "observation": obs,
    }
    out: list[str] = []
    why = ""
    for name, value in parts.items():
        try:
            out.append(f"{name}={_canonical(value)}")
        except _DependsOnParameters as exc:
            why = f"{name}{exc.args[0]}"
            break
    key = None if why else ";".join(out)
    return FunnelEntry(key, why, world.path_length() / sp, params,
                       f"a change no critical line explains ({odd[0].kind})" if odd else "")


class _DependsOnParameters(Exception):  # noqa: N818 - internal signal of _canonical
    pass


def _canonical(x: Any, seen: dict[int, int] | None = None, where: str = "") -> str:
    """An exact canonical text of ``x`` (rationals, parameter-free :class:`Real`\\ s as their
    expression DAG, ints, strings, enums, None, tuples, lists, sets, dicts, dataclasses and
    plain objects by their attributes; a shared object once, then by reference); equal texts
    mean equal values.  Raises :class:`_DependsOnParameters` (with the path) at a parameter."""
    import dataclasses
    import enum
    import json
    import numbers

    from ..numbers.algebraic.pieces import to_dag

    seen = {} if seen is None else seen
    if x is None or isinstance(x, (bool, int, str)):
        return json.dumps(x)
    if isinstance(x, enum.Enum):
        return f"{type(x).__name__}.{x.name}"
    if isinstance(x, numbers.Rational):  # Fraction, gmpy2's mpq
        return f"q{x}"
    if is_real(x):
        if depends_on_parameters(x):
            raise _DependsOnParameters(where)
        return "r" + json.dumps(to_dag(x), separators=(",", ":"))
    if isinstance(x, (tuple, list)):
        return "[" + ",".join(_canonical(v, seen, f"{where}[{i}]") for i, v in enumerate(x)) + "]"
    if isinstance(x, (set, frozenset)):
        return "{" + ",".join(sorted(_canonical(v, seen, where) for v in x)) + "}"
    if isinstance(x, dict):
        items = sorted((_canonical(k, seen, where), v) for k, v in x.items())
        return "{" + ",".join(f"{k}:{_canonical(v, seen, f'{where}[{k}]')}"
                              for k, v in items) + "}"
    if id(x) in seen:
        return f"@{seen[id(x)]}"
    seen[id(x)] = len(seen)
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        fields = [(f.name, getattr(x, f.name)) for f in dataclasses.fields(x)]
    elif hasattr(x, "__dict__"):
        fields = sorted(vars(x).items())
    else:
        raise TypeError(f"no canonical form for {type(x).__name__} at {where}")
    return type(x).__name__ + "(" + ",".join(
        f"{k}={_canonical(v, seen, f'{where}.{k}')}" for k, v in fields) + ")"
