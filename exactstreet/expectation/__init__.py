"""The certified expected ratio of the randomized strategy: an enclosure ``[lo, hi]`` of
``E[path length] / shortest path`` over ``eps ~ U[0, 1)`` and the coin ``X``, fresh per funnel.

Based on: Tabatabaei and Ghodsi, section 3.2 (the randomized strategy) and its second theorem
(expected ratio at most ``1 + 3/ln 2``, the Kao-Reif-Tate ratio ``1 + (1 + r)/ln r`` at
``r = 2``); docs/design.md sections 2.8, 2.10, 2.11; claim ``rand-ratio-5.33``.  The argument, with
every bound proved, is in ``docs/expect.md``; in short:

* **Change of variable.**  The walk depends on ``eps`` only through the step factor
  ``m = 2^eps``, whose law on ``[1, 2)`` has density ``1/(m ln 2)``.  So
  ``E[R] = sum over coins (1/2 each) of integral of R(m, X) dm/(m ln 2)``, nested per funnel.
  ``m`` enters the geometry algebraically (a stage is ``a_i * u * m`` long).
* **Parametric walk.**  A *box* fixes the coins of the first ``j`` funnels and an interval for
  each ``m_k``.  The walk runs once for the whole box: ``m_k`` is an
  :func:`~exactstreet.numbers.algebraic.param` leaf, every sign the world takes is decided over the box
  (constant sign by a ball, or identically zero by an exact grid test), else
  :class:`~exactstreet.numbers.algebraic.SplitNeeded` and the box is halved.  The policy is the
  paper's, unchanged: it gets a schedule of placeholder ``eps`` values that the world of this
  module (:class:`_ParamWorld`) recognises and turns into the step factor ``m_k``.  A walk that
  needs a funnel beyond the box's ``j`` makes ``2 x 2^initial`` child boxes.
* **Integration.**  On a decided box the ratio ``R(m)`` is one algebraic function; its
  integral against the density is enclosed by a Taylor expansion at the box's centre (arb
  series) with a Lagrange remainder bounded over the whole box.
* **Transitions.**  A box whose undecided sign (the pivot) is proved to change exactly once
  (monotone or rational rule of :mod:`~exactstreet.numbers.algebraic`) is cut at the pivot's root
  ``m*`` (isolated to ``2^-200``, exact when the cleared numerator has degree <= 2): each side
  is a box with a :class:`Cut`, walked with the pivot's sign and every later sign proved on
  the side (``algebraic._decide_side``); tried at a few widths and at ``fork_width``
  (docs/expect.md section 5).
* **Forks.**  A box narrower than ``fork_width`` whose sign stays undecided is not split
  further: every sign outcome is run (a fork), and the box's contribution is bounded by the
  smallest and largest ratio ball of its branches times its probability.  The first fork on an
  expression proved not identically zero skips the outcome ``0`` (its zeros are finitely many:
  probability 0).  Forked boxes are refined (halved) until the enclosure is narrower than
  ``tol``.

Complexity: one exact walk per box and per fork branch; the number of boxes grows with the
number of funnels (``2 x 2^initial`` per funnel level) and with the number of combinatorial
transitions (``O(log(1/tol))`` boxes each).  Degenerate cases: a street whose walk starts no
funnel is one box, its exact ratio (no randomness is consulted: proved by the walk itself);
a walk that is lost, undecided or longer than ``max_moves`` makes its box *undecided* and the
enclosure's upper end infinite (reported, never guessed).
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any, Literal

import flint

from ..claims import (
    RANDOMIZED_BOUND_TEXT,
    Decision,
    Verdict,
    WalkParams,
    register,
    walk_for,
)
from ..errors import InputError, UndecidedError
from ..files import strict_json_loads
from ..geometry.shortest_path import shortest_path, shortest_path_length
from ..numbers.algebraic import (
    ForkNeeded,
    PieceContext,
    Side,
    SideUndecided,
    SplitNeeded,
    clear_zero_cache,
    depends_on_parameters,
    exact_root,
    is_real,
    param,
    parameters,
    sign_if_constant,
    substitute,
    taylor,
    to_decimal,
)
from ..numbers.rational import Q
from ..policies import FunnelStrategy
from ..policies.strategy import LostTarget
from ..robot.sensor import MoveToward
from ..robot.world import World
from ..streets.street import Street, decide_street

__all__ = [
    "Box",
    "Cut",
    "Expectation",
    "MonteCarlo",
    "Piece",
    "compare_enclosure",
    "decimal_down",
    "decimal_up",
    "expected_ratio",
    "line_search_ratio",
    "monte_carlo",
    "rand_ratio_decider",
]

#: Working precision (bits) of the integration balls.
PREC = 128
#: Taylor terms per box (the remainder is the term of this order, bounded over the box).
ORDER = 10
#: Default width of the enclosure.
DEFAULT_TOL = Q(1, 10**6)
#: Boxes at most this wide are forked rather than split when a sign stays undecided.
FORK_WIDTH = Q(1, 1 << 30)
#: Denominator of the placeholder eps values the policy is given (funnel k gets (k+1)/2^80).
_PLACEHOLDER = 1 << 80


# -- boxes -------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Cut:
    """One side of a transition of coordinate ``k`` (docs/expect.md section 5): the pivot (a
    sign strictly monotone over ``[lo_k, hi_k]`` with opposite signs at the ends, so with one
    simple root ``m*``, ``alpha <= m* <= beta``); the box stands for ``m_k in [lo_k, m*)``
    (``s = -1``) or ``(m*, hi_k]`` (``s = 1``), where the pivot has the sign ``pivot_sign``
    (decided exactly at a point of the side: ``s`` for an increasing pivot, ``-s`` for a
    decreasing one).  ``mu``: ``m*`` as an exact constant
    (:func:`~exactstreet.numbers.algebraic.exact_root`) or ``None``."""

    k: int
    s: int
    alpha: Any
    beta: Any
    mu: Any = None
    pivot: str = ""
    pivot_sign: int = 0

    def zone(self, lo: Any, hi: Any) -> tuple[Any, Any]:
        """The rational part of the side (``[lo, alpha]`` or ``[beta, hi]``)."""
        return (lo, self.alpha) if self.s < 0 else (self.beta, hi)

    def to_json(self) -> dict[str, Any]:
        return {"k": self.k, "side": self.s, "isolation": [_qs(self.alpha), _qs(self.beta)],
                "exact": None if self.mu is None else str(self.mu), "pivot": self.pivot,
                "pivot_sign": self.pivot_sign}

    @classmethod
    def from_json(cls, obj: Any, *, where: str = "cut") -> Cut:
        """The cut of :meth:`to_json`, plus ``"mu"``: the exact root as a checkpoint stores it
        (an expression DAG, rebuilt exactly; it must lie in the isolation ``[alpha, beta]``).
        Without ``"mu"`` (or ``null``) the cut has ``mu = None``: a one-sided walk then decides
        its signs from the isolation and the pivot alone (the side rule's other routes) —
        weaker, equally sound, and the box means the same: ``m_k`` on side ``s`` of the
        pivot's only root in ``[alpha, beta]``.  InputError naming the key if malformed."""
        k = _field(obj, "k", where, int)
        s = _field(obj, "side", where, int)
        iso = _field(obj, "isolation", where, list)
        if k < 0 or s not in (-1, 1) or len(iso) != 2:
            raise InputError(f"{where}: bad k, side or isolation", field="cut")
        alpha, beta = (_q_field(v, "isolation", where) for v in iso)
        if alpha > beta:
            raise InputError(f"{where}: isolation is not an interval", field="isolation")
        pivot = obj.get("pivot", "")
        # required: before session 6 the pivot was given the side's own sign, which is wrong for
        # a decreasing pivot, so a journal without this key is not reused
        ps = _field(obj, "pivot_sign", where, int)
        if ps not in (-1, 1):
            raise InputError(f"{where}: pivot_sign must be -1 or 1", field="pivot_sign")
        mu = None
        if obj.get("mu") is not None:
            mu = _real_from_json(obj["mu"], f"{where}.mu")
            if not (alpha <= mu <= beta):
                raise InputError(f"{where}: mu is not in its isolation", field="mu")
        return cls(k, s, alpha, beta, mu, pivot if isinstance(pivot, str) else "", ps)


@dataclass(frozen=True)
class Box:
    """Coins ``X_1..X_j`` and intervals ``[lo_k, hi_k] ⊂ [1, 2]`` of the step factors
    ``m_k = 2^eps_k`` of the first ``j`` funnels (dyadic ends); ``cut``: the box is one side
    of a transition of one coordinate (:class:`Cut`), else ``None``."""

    coins: tuple[int, ...] = ()
    lo: tuple[Any, ...] = ()
    hi: tuple[Any, ...] = ()
    cut: Cut | None = None

    @property
    def depth(self) -> int:
        return len(self.coins)

    def eps_mass(self) -> Any:
        """``prod_k log2(hi_k/lo_k)``: the box's measure in eps-space (an arb ball)."""
        out = flint.arb(1)
        for k, (a, b) in enumerate(zip(self.lo, self.hi, strict=True)):
            if self.cut is not None and self.cut.k == k:
                # one side of m*: its mass lies between those with m* at alpha and at beta
                c = self.cut
                ends = [(a, c.alpha), (a, c.beta)] if c.s < 0 else [(c.beta, b), (c.alpha, b)]
                lo_m, hi_m = ((_arb(y) / _arb(x)).log() for x, y in ends)
                out *= lo_m.union(hi_m) / flint.arb(2).log()
                continue
            out *= (_arb(b) / _arb(a)).log() / flint.arb(2).log()
        return out

    def probability(self) -> Any:
        """``2^-j * eps_mass``: the probability of the box (an arb ball)."""
        return self.eps_mass() / flint.arb(2) ** self.depth

    def widest(self, among: tuple[int, ...] | None = None) -> int:
        ks = range(self.depth) if among is None else among
        return max(ks, key=lambda k: (self.hi[k] - self.lo[k], -k))

    def halves(self, k: int) -> tuple[Box, Box]:
        mid = (self.lo[k] + self.hi[k]) / 2
        return (replace(self, hi=self.hi[:k] + (mid,) + self.hi[k + 1:]),
                replace(self, lo=self.lo[:k] + (mid,) + self.lo[k + 1:]))

    def extend(self, coin: int, lo: Any, hi: Any) -> Box:
        return Box(self.coins + (coin,), self.lo + (Q(lo),), self.hi + (Q(hi),), self.cut)

    def width(self) -> Any:
        return max((self.hi[k] - self.lo[k] for k in range(self.depth)), default=Q(0))

    def to_json(self) -> dict[str, Any]:
        out = {"coins": list(self.coins),
               "m": [[_qs(a), _qs(b)] for a, b in zip(self.lo, self.hi, strict=True)]}
        if self.cut is not None:
            out["cut"] = self.cut.to_json()
        return out

    @classmethod
    def from_json(cls, obj: Any, *, where: str = "box") -> Box:
        """The box of :meth:`to_json` (with its :class:`Cut`, :meth:`Cut.from_json`): coins 0
        or 1, exact ``m`` intervals with ``1 <= lo < hi <= 2``.  InputError naming the key."""
        coins = _field(obj, "coins", where, list)
        ms = _field(obj, "m", where, list)
        if len(coins) != len(ms) or any(c not in (0, 1) or isinstance(c, bool) for c in coins):
            raise InputError(f"{where}: coins must be 0/1, one per m interval", field="coins")
        lo, hi = [], []
        for pair in ms:
            if not isinstance(pair, list) or len(pair) != 2:
                raise InputError(f"{where}: each m must be [lo, hi]", field="m")
            a, b = (_q_field(v, "m", where) for v in pair)
            if not (1 <= a < b <= 2):
                raise InputError(f"{where}: m interval [{a}, {b}] is not inside [1, 2]",
                                 field="m")
            lo.append(a)
            hi.append(b)
        cut = None
        if obj.get("cut") is not None:
            cut = Cut.from_json(obj["cut"], where=f"{where}.cut")
            if cut.k >= len(coins) or not (lo[cut.k] <= cut.alpha and cut.beta <= hi[cut.k]):
                raise InputError(f"{where}: the cut is not inside the box", field="cut")
        return cls(tuple(int(c) for c in coins), tuple(lo), tuple(hi), cut)


@dataclass
class Piece:
    """One box of the final subdivision and its proved contribution ``[lo, hi]`` to
    ``E[R]`` (exact dyadic rationals; ``hi = None``: unbounded)."""

    box: Box
    #: ``"exact"`` (no funnel: one walk for all draws), ``"taylor"`` (decided walk, integrated),
    #: ``"transition"`` (one side of a transition box, integrated on its rational part plus
    #: its sliver, docs/expect.md section 5), ``"forked"`` (bounded over its fork branches) or
    #: ``"undecided"``.
    kind: Literal["exact", "taylor", "transition", "forked", "undecided"]
    lo: Any
    hi: Any | None
    #: Ratio range over the box (rational ends, ``None`` when unknown).
    ratio_lo: Any = None
    ratio_hi: Any = None
    #: Walk runs (fork branches) spent on this piece.
    runs: int = 1
    detail: str = ""
    #: For drawing: the box centre and the float Taylor coefficients of ``R`` in the last ``m``.
    curve: tuple[float, list[float]] | None = None
    #: The exact ratio (``kind == "exact"`` only).
    exact: Any = None

    @property
    def width(self) -> Any:
        return None if self.hi is None else self.hi - self.lo

    @classmethod
    def from_json(cls, obj: Any, *, where: str = "piece") -> Piece:
        """A piece as a checkpoint stores it (``expectation._piece_to_journal``): the box, kind,
        exact ``lo``/``hi`` and ratio range, runs, detail, the drawing curve (floats) and the
        exact ratio of a piece without funnel.  The proved figures are read back exactly, so
        the piece means what it meant.  InputError naming the key if malformed."""
        def q(key: str) -> Any:
            v = _field(obj, key, where)
            return None if v is None else _q_field(v, key, where)

        kind = _field(obj, "kind", where, str)
        if kind not in ("exact", "taylor", "transition", "forked", "undecided"):
            raise InputError(f"{where}: unknown kind {kind!r}", field="kind")
        box = Box.from_json(_field(obj, "box", where), where=f"{where}.box")
        lo = _q_field(_field(obj, "lo", where), "lo", where)
        hi = q("hi")
        if hi is not None and hi < lo:
            raise InputError(f"{where}: hi < lo", field="hi")
        curve = obj.get("curve")
        if curve is not None:
            if not (isinstance(curve, list) and len(curve) == 2 and isinstance(curve[1], list)):
                raise InputError(f"{where}: bad curve", field="curve")
            curve = (float(curve[0]), [float(c) for c in curve[1]])
        exact = obj.get("exact")
        exact = None if exact is None else _real_from_json(exact, f"{where}.exact")
        runs = _field(obj, "runs", where, int)
        detail = _field(obj, "detail", where, str)
        return cls(box, kind, lo, hi, q("ratio_lo"), q("ratio_hi"), runs, detail, curve, exact)


@dataclass
class Expectation:
    """The certified expected ratio of one street."""

    street: Street
    reading: str
    unit: Any
    tol: Any
    #: The proved enclosure of ``E[R]`` (exact rationals; ``hi = None``: unbounded).
    lo: Any
    hi: Any | None
    #: ``E[R]`` exactly, when no walk consults the randomness (a single exact piece).
    exact: Any
    pieces: list[Piece]
    shortest_length: Any
    walks: int
    seconds: float
    #: Why the enclosure is wider than ``tol`` (empty when it is not).
    undecided: str = ""
    stats: dict[str, int] = field(default_factory=dict)

    @property
    def width(self) -> Any:
        return None if self.hi is None else self.hi - self.lo

    @property
    def funnels(self) -> int:
        """The deepest funnel level of the subdivision."""
        return max((p.box.depth for p in self.pieces), default=0)

    def split_mass(self) -> Any:
        """Probability mass of the boxes that had to be split below the initial grid or forked
        (an upper bound, as an exact rational)."""
        total = flint.arb(0)
        for p in self.pieces:
            if p.kind in ("forked", "transition") or p.box.cut is not None or (
                    p.box.depth and p.box.width() < Q(1, 1 << _INITIAL_LEVEL)):
                total += p.box.probability()
        return _upper(total)

    def forked_mass(self) -> Any:
        total = flint.arb(0)
        for p in self.pieces:
            if p.kind in ("forked", "undecided"):
                total += p.box.probability()
        return _upper(total)

    def transition_mass(self) -> Any:
        """Probability (upper bound) of the one-sided boxes of transitions (section 5)."""
        total = flint.arb(0)
        for p in self.pieces:
            if p.box.cut is not None:
                total += p.box.probability()
        return _upper(total)

    def bounded_hi(self) -> Any:
        """Sum of the upper ends of the bounded pieces (the enclosure's upper end when every
        piece is bounded)."""
        return sum((p.hi for p in self.pieces if p.hi is not None), Q(0))

    def unbounded_mass(self) -> Any:
        """Probability (upper bound) of the boxes with no proved upper bound."""
        total = flint.arb(0)
        for p in self.pieces:
            if p.hi is None:
                total += p.box.probability()
        return _upper(total)

    def verdict(self) -> Verdict:
        return _verdict(self)

    def subdivision_json(self) -> dict[str, Any]:
        """The subdivision as exact JSON (for a certificate): each box's coins and ``m``
        intervals, its kind and its proved contribution ``[lo, hi]`` (exact rationals,
        ``hi`` ``null`` when unbounded); the enclosure is the sum of the contributions and the
        boxes tile the probability space (each funnel level splits ``[1, 2]`` into intervals
        for both coins).  A checker re-verifies a box by re-running its walk over the box and
        re-integrating (docs/expect.md)."""
        return {
            "reading": self.reading, "unit": _qs(self.unit),
            "shortest_length": to_decimal(self.shortest_length, 20),
            "enclosure": [_qs(self.lo), None if self.hi is None else _qs(self.hi)],
            "pieces": [{**p.box.to_json(), "kind": p.kind, "lo": _qs(p.lo),
                        "hi": None if p.hi is None else _qs(p.hi),
                        **({"detail": p.detail} if p.detail else {})} for p in self.pieces],
        }


_INITIAL_LEVEL = 3
#: Widths at which a box whose undecided sign is a proved transition tries its one-sided walks
#: before the fork width (each try costs up to three walks).
_EARLY_TRANSITION_WIDTHS = frozenset(Q(1, 1 << k) for k in (6, 10, 14, 18, 22, 26))


# -- numbers -----------------------------------------------------------------------------------


def _arb(q: Any) -> Any:
    q = Q(q)
    return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))


def _qs(q: Any) -> str:
    from ..numbers.rational import rational_to_str

    return rational_to_str(Q(q))


def _dyadic(x: Any) -> Any:
    m, e = x.man_exp()
    m, e = int(m), int(e)
    return Q(m * (1 << e)) if e >= 0 else Q(m, 1 << -e)


def _lower(b: Any) -> Any:
    """An exact rational ``<=`` every point of the finite ball ``b``."""
    with flint.ctx.workprec(PREC):
        return _dyadic(b.mid()) - _dyadic(b.rad())


def _upper(b: Any) -> Any:
    with flint.ctx.workprec(PREC):
        return _dyadic(b.mid()) + _dyadic(b.rad())


def decimal_down(q: Any, digits: int = 12) -> str:
    """``q`` rounded toward ``-inf`` to ``digits`` places (a certified lower end)."""
    n = math.floor(Q(q) * 10**digits)
    return _decimal(n, digits)


def decimal_up(q: Any, digits: int = 12) -> str:
    """``q`` rounded toward ``+inf`` to ``digits`` places (a certified upper end)."""
    n = math.ceil(Q(q) * 10**digits)
    return _decimal(n, digits)


def _decimal(n: int, digits: int) -> str:
    from ..numbers.rational import rational_to_decimal

    return rational_to_decimal(Q(n, 10**digits), digits)


def _bound() -> Any:
    with flint.ctx.workprec(PREC):
        return 1 + 3 / flint.arb(2).log()


def compare_enclosure(lo: Any, hi: Any | None, /) -> Literal["holds", "refuted", "undecided"]:
    """``holds`` when ``hi < 1 + 3/ln 2``, ``refuted`` when ``lo > 1 + 3/ln 2`` (both proved
    with an arb ball of the transcendental constant, which no rational equals), else
    ``undecided``."""
    c = _bound()
    if hi is not None and (_arb(hi) < c) is True:
        return "holds"
    if (_arb(lo) > c) is True:
        return "refuted"
    return "undecided"


# -- the parametric walk -----------------------------------------------------------------------


class _ParamWorld(World):
    """The world with the step factor of funnel ``k`` replaced by the parameter ``m_k``: a stage
    command carrying the placeholder ``eps`` of funnel ``k`` walks ``length * unit * m_k``."""

    factors: dict[Fraction, Any]
    #: Readings and truths taken at a point moved to its box centre (a count for reports).
    centred: int = 0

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
                  for m in self.factors.values()]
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
    from ..numbers.algebraic import _decide_side

    try:
        return _decide_side(x, side, pivot, _CELL_FORM_DEGREE)
    except (SideUndecided, UndecidedError):
        return 0


class _NeedFunnel(Exception):  # noqa: N818 - a request to the subdivision loop
    pass


class _Inconsistent(Exception):  # noqa: N818 - a fork branch no draw follows (premise P)
    pass


@dataclass
class _Run:
    outcome: Literal["reached", "undecided"]
    ratio: Any = None
    params: tuple[Any, ...] = ()
    detail: str = ""


def _walk_box(street: Street, box: Box, reading: str, unit: Any, sp: Any, max_moves: int,
              extra: tuple[tuple[int, Any], ...] = (), *, arrival: str = "rules") -> _Run:
    """One walk over the whole box (``extra``: further funnels as full-range parameters, used
    by fork branches).  Raises SplitNeeded / ForkNeeded / _NeedFunnel."""
    ms: list[Any] = [param(f"m{k + 1}", a, b)
                     for k, (a, b) in enumerate(zip(box.lo, box.hi, strict=True))]
    coins = list(box.coins)
    for coin, m in extra:
        coins.append(coin)
        ms.append(m)
    zones: dict[int, tuple[Any, Any]] = {}
    if box.cut is not None:
        # a one-sided walk: the pivot takes the side's sign, later signs of the cut factor
        # alone go to the side rule (algebraic._decide_side)
        c = box.cut
        ctx = PieceContext._active
        if ctx is None:
            raise RuntimeError("a one-sided walk needs an active PieceContext")
        ctx.side = Side(ms[c.k], c.s, c.alpha, c.beta, c.mu)
        # a forked one-sided walk (_forked on a side) appends its branch's choices
        if c.pivot_sign not in (-1, 1):
            raise RuntimeError("a cut without the pivot's sign on its side")
        ctx.fork, ctx.choices = True, (c.pivot_sign,) + (ctx.choices if ctx.side_fork else ())
        zones[ms[c.k]._q.ident] = c.zone(box.lo[c.k], box.hi[c.k])
    schedule = [(Fraction(k + 1, _PLACEHOLDER), coins[k]) for k in range(len(coins))]
    policy = FunnelStrategy(reading, randomized=True, schedule=schedule,
                            arrival=arrival)  # type: ignore[arg-type]
    world = _ParamWorld(street, unit=unit, oracle=reading == "oracle",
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
            return _Run("undecided", detail=f"t not reached within {max_moves} moves")
    except InputError as exc:
        if exc.field == "schedule":
            raise _NeedFunnel() from None
        raise
    except LostTarget as exc:
        return _Run("undecided", detail=f"the robot is lost: {exc}")
    except UndecidedError as exc:
        return _Run("undecided", detail=f"undecided predicate: {exc}")
    odd = world.unexplained()
    if odd:
        ctx = PieceContext._active
        if ctx is not None and ctx.forked and (ctx.side is None or ctx.used > 1):
            raise _Inconsistent(f"a change no critical line explains ({odd[0].kind})")
        return _Run("undecided", detail=f"a change no critical line explains ({odd[0].kind})")
    return _Run("reached", world.path_length() / sp, tuple(ms))


# -- integration -------------------------------------------------------------------------------


def _ratio_range(ratio: Any, ms: tuple[Any, ...], cut: Cut | None = None) -> Any:
    """A ball enclosing the ratio over the whole box; with ``cut``, over its side with the
    sliver (``J``: the cut factor ranges over ``[lo, beta]`` or ``[alpha, hi]`` only, where the
    one-sided walk's nodes are defined)."""
    if not is_real(ratio) or not ms:
        return _arb(ratio) if not is_real(ratio) else _exact_ball(ratio)
    p = ms[-1]
    info = p._q
    if cut is None:
        return taylor(ratio, p, (info.lo, info.hi), 1, prec=PREC).coeffs()[0]
    q = ms[cut.k]._q
    j0, j1 = (q.lo, cut.beta) if cut.s < 0 else (cut.alpha, q.hi)
    from ..numbers.algebraic import _series

    with flint.ctx.workprec(PREC):
        ball_j = _arb(j0).union(_arb(j1))
        if p is ms[cut.k]:
            return _series(ratio, {}, p, ball_j, 1, PREC).coeffs()[0]
        return _series(ratio, {q.ident: ball_j}, p, _arb(info.lo).union(_arb(info.hi)), 1,
                       PREC).coeffs()[0]


def _rational_if_exact(x: Any) -> Any:
    """``x`` as a rational when it equals the simplest rational near it (decided exactly: a
    ratio of sums of square roots is often exactly 1), else ``x`` unchanged."""
    if not is_real(x):
        return x
    from ..numbers.algebraic import enclosure, sign

    lo, hi = enclosure(x, 64)
    mid = Fraction((lo + hi) / 2)
    cand = mid.limit_denominator(1 << 20)
    q = Q(cand.numerator, cand.denominator)
    try:
        return q if sign(x - q) == 0 else x
    except UndecidedError:
        return x


def _exact_ball(x: Any) -> Any:
    from ..numbers.algebraic import enclosure

    lo, hi = enclosure(x, PREC - 8)
    return _arb(lo).union(_arb(hi))


def _integrate(ratio: Any, box: Box, ms: tuple[Any, ...]) -> tuple[Any, tuple[float, list[float]]]:
    """A ball enclosing ``2^-j * integral over the box of R(m) prod dm_k/(m_k ln 2)``.

    Taylor in the last factor ``m_j`` (the inner integral, docs/expect.md): with
    ``F(m) = R(m)/m_j``, ``c`` the centre and ``h`` the half width,
    ``integral F = sum_{k < n, k even} F_k(c) 2h^{k+1}/(k+1) + E``,
    ``|E| <= sup|F_n| 2h^{n+1}/(n+1)``,
    ``F_n`` enclosed over the whole interval (Lagrange).  The outer factors ``m_1..m_{j-1}``
    range over their intervals inside the coefficients' balls; their density integrates
    exactly to ``log2(hi/lo)`` each."""
    j = box.depth
    p = ms[-1]
    a, b = box.lo[-1], box.hi[-1]
    c = (a + b) / 2
    f = ratio / p if is_real(ratio) else Q(ratio) / p
    with flint.ctx.workprec(PREC):
        h = _arb((b - a) / 2)
        # the leading term F_0(c) 2h apart: a later funnel's box integrates it in the next
        # outer factor too (_outer_leading_term)
        first, rest = _taylor_integral(f, p, a, b)
        if not (first.is_finite() and rest.is_finite()):
            return flint.arb.nan(), (0.0, [])
        total = first + rest
        cut = box.cut if box.cut is not None and box.cut.k < j - 1 else None
        outer = Box(box.coins[:-1], box.lo[:-1], box.hi[:-1], cut)
        if j > 1:
            lead = _outer_leading_term(f, box, ms, c, h, outer)
            if lead is not None:
                total = (lead + rest * outer.probability()) / flint.arb(2).log() / 2
            else:
                total = total / flint.arb(2).log() / 2 * outer.probability()
        else:
            # the density's 1/ln 2 and the coin of the inner funnel
            total = total / flint.arb(2).log() / 2
        # the curve for drawing: R's Taylor coefficients at c (floats: drawing only)
        rc = taylor(ratio, p, c, ORDER, prec=PREC).coeffs() if is_real(ratio) else [
            _arb(ratio)]
        curve = (float(c), [float(x.mid()) for x in rc])
    return total, curve


def _taylor_integral(f: Any, p: Any, a: Any, b: Any) -> tuple[Any, Any]:
    """``integral_a^b f dp`` as two balls, the leading term ``f(c) 2h`` and the rest: with
    ``c`` the centre and ``h`` the half width, ``sum_{k < n, k even} f_k(c) 2h^{k+1}/(k+1)``
    plus the Lagrange remainder ``[-1, 1] sup|f_n| 2h^{n+1}/(n+1)`` (``f_n`` enclosed over
    ``[a, b]``), ``n = ORDER``; other parameters range over their intervals.  Non-finite
    balls when a node is not defined over the interval."""
    c = (a + b) / 2
    h = _arb((b - a) / 2)
    at_c = taylor(f, p, c, ORDER, prec=PREC).coeffs()
    over = taylor(f, p, (a, b), ORDER + 1, prec=PREC).coeffs()
    first = at_c[0] * 2 * h if at_c else flint.arb(0)
    rest = flint.arb(0)
    for k, coef in enumerate(at_c[:ORDER]):
        if k % 2 == 0 and k > 0:
            rest += coef * 2 * h ** (k + 1) / (k + 1)
    # arb_series drops trailing exact zeros (ctx.cap was raised to the order in _series, so
    # nothing is truncated): a missing coefficient is exactly 0
    rem = over[ORDER] if len(over) > ORDER else flint.arb(0)
    if not rem.is_finite():
        return flint.arb.nan(), flint.arb.nan()
    rest += flint.arb(0, rem.abs_upper() * 2 * h ** (ORDER + 1) / (ORDER + 1))
    return first, rest


def _outer_leading_term(f: Any, box: Box, ms: tuple[Any, ...], c: Any, h: Any, outer: Box
                        ) -> Any | None:
    """``2h * integral of F(m', c) over the outer factors' law`` as a ball, Taylor-integrated in
    the next outer factor ``q = m_{j-1}`` (the others, if any, stay balls over their
    intervals): ``F(m', c)`` is the inner Taylor expansion's leading coefficient, whose ball
    over ``q``'s interval is ``O(width of q)`` wide — the reason a box of a later funnel
    narrowed only linearly in the outer widths (docs/expect.md section 4).  With
    ``G(q) = F(q, c)/q`` (``q``'s density is ``1/(q ln 2)``), ``integral G = sum_{k even}
    G_k(c_q) 2h_q^{k+1}/(k+1) + E``, ``|E| <= sup|G_n| 2h_q^{n+1}/(n+1)``; the result is that
    integral over ``ln 2``, times the coins and the other outer factors' probability, times
    ``2h``.  ``None`` (the caller keeps the plain ball) when ``q`` carries the box's cut or
    the substitution ``m_j = c`` cannot be rebuilt."""
    k1 = box.depth - 2
    if box.cut is not None and box.cut.k == k1 or not is_real(f):
        return None
    q = ms[k1]
    a1, b1 = box.lo[k1], box.hi[k1]
    try:
        g = substitute(f, [(ms[-1], c)]) / q
    except (SplitNeeded, UndecidedError, ZeroDivisionError, ValueError):
        return None
    first, rest = _taylor_integral(g, q, a1, b1)
    total = first + rest
    if not total.is_finite():
        return None
    # the outer probability without q's own mass log2(b1/a1), which the integral replaced
    mass_q = (_arb(b1) / _arb(a1)).log() / flint.arb(2).log()
    return total / flint.arb(2).log() * (outer.probability() / mass_q) * 2 * h


# -- the subdivision ---------------------------------------------------------------------------


def _evaluate(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]
              ) -> Piece | list[Any]:
    """The piece of ``box``, or what to evaluate instead: boxes (a split, the next funnel, the
    two sides of a transition) and pieces."""
    stats["walks"] += 1
    try:
        with PieceContext(fork=False) as ctx:
            run = _walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"],
                            cfg["max_moves"], arrival=cfg.get("arrival", "rules"))
        stats["zero_proofs"] += ctx.stats["zero"]
        stats["monotone"] += ctx.stats["monotone"]
        stats["side_rule"] += ctx.stats["side"]
    except (SideUndecided, _Inconsistent) as exc:
        if _side_forkable(box, cfg):
            return _forked(street, box, cfg, stats)
        return _unbounded(box, f"one-sided walk: {exc}")
    except _NeedFunnel:
        if box.depth >= cfg["max_funnels"]:
            return [_unbounded(box, f"more than {cfg['max_funnels']} funnels")]
        n = 1 << cfg["initial"]
        return [box.extend(coin, 1 + Q(i, n), 1 + Q(i + 1, n))
                for coin in (0, 1) for i in range(n)]
    except SplitNeeded as exc:
        stats["splits"] += 1
        names = {m._q.name for m in exc.params}
        among = tuple(k for k, name in enumerate(_box_params(box)) if name in names) or None
        k = box.widest(among)
        if box.cut is not None and (k == box.cut.k or box.hi[k] - box.lo[k] <= cfg["fork_width"]):
            if _side_forkable(box, cfg):
                return _forked(street, box, cfg, stats)
            return _unbounded(box, f"a sign of a one-sided box stays undecided: {exc}")
        width = box.hi[k] - box.lo[k]
        if width <= cfg["fork_width"]:
            sides = _transition(street, box, cfg, stats)
            if sides is not None:
                return sides
            if width > cfg["fork_width"] * _DEEP_SPLIT and _constant_candidate(exc.expr):
                # the sign looks constant (equal exact signs at both ends and the centre) but
                # balls overestimate it (a large value with a larger slope near a pole just
                # outside the box): halving decides it by the mean value form, a fork would not
                stats["deep_splits"] = stats.get("deep_splits", 0) + 1
                return list(box.halves(k))
            return _forked(street, box, cfg, stats)
        if exc.transition and box.cut is None and width in _EARLY_TRANSITION_WIDTHS:
            # a proved single root: the one-sided walks may already succeed on this wider box
            # (saving the bisection down to fork_width); if not, the box is halved as usual
            sides = _transition(street, box, cfg, stats)
            if sides is not None:
                return sides
        return list(box.halves(k))
    except Exception as exc:
        if box.cut is None:
            raise
        # a one-sided walk's signs are all proved, so the exact walk of a draw of the side
        # runs the same computation; an internal error here is reported, never absorbed
        return _unbounded(box, f"one-sided walk raised {type(exc).__name__}: {exc}")
    if run.outcome != "reached":
        return _unbounded(box, run.detail)
    if box.depth == 0:
        r = _rational_if_exact(run.ratio)
        if not is_real(r):
            return Piece(box, "exact", r, r, r, r, exact=r)
        ball = _exact_ball(r)
        return Piece(box, "exact", _lower(ball), _upper(ball), _lower(ball), _upper(ball),
                     exact=r)
    if box.cut is not None and box.cut.k == box.depth - 1:
        return _integrate_side(run, box)
    ball, curve = _integrate(run.ratio, box, run.params)
    rng = _ratio_range(run.ratio, run.params)
    if not ball.is_finite() and box.cut is not None:
        return _unbounded(box, "a one-sided box's integral is not finite")
    if not ball.is_finite():
        return _forked(street, box, cfg, stats) if box.width() <= cfg["fork_width"] else list(
            box.halves(box.widest()))
    return Piece(box, "taylor", _lower(ball), _upper(ball),
                 _lower(rng) if rng.is_finite() else None,
                 _upper(rng) if rng.is_finite() else None, curve=curve)


#: Boxes are halved below ``fork_width`` down to ``fork_width * _DEEP_SPLIT`` when the undecided
#: sign looks constant (:func:`_constant_candidate`).
_DEEP_SPLIT = Q(1, 1 << 12)


def _constant_candidate(g: Any) -> bool:
    """Whether ``g``, a function of one parameter, has the same non-zero exact sign at both ends
    and the centre of its interval: a heuristic for *where to split* only (every sign used is
    still proved on the smaller boxes)."""
    from ..numbers.algebraic import _exact_sign_at

    ps = parameters(g)
    if len(ps) != 1:
        return False
    info = ps[0]._q
    signs = {_exact_sign_at(g, ps[0], v) for v in (info.lo, (info.lo + info.hi) / 2, info.hi)}
    return len(signs) == 1 and signs != {0} and signs != {None}


def _integrate_side(run: _Run, box: Box) -> Piece:
    """One side of a transition in the innermost factor: the Taylor integral over the side's
    rational part (``[lo, alpha]`` or ``[beta, hi]``) plus the sliver between it and ``m*``,
    whose contribution lies in ``[0, P(alpha <= m <= beta) * sup R]``, ``R`` bounded by its ball
    over the side and the sliver (docs/expect.md section 5)."""
    c = box.cut
    assert c is not None
    a, b = box.lo[-1], box.hi[-1]
    z0, z1 = c.zone(a, b)
    m = run.params[-1]
    plain = Box(box.coins, box.lo[:-1] + (z0,), box.hi[:-1] + (z1,))
    with flint.ctx.workprec(PREC):
        if z1 > z0:
            ball, curve = _integrate(run.ratio, plain, run.params)
        else:
            ball, curve = flint.arb(0), (0.0, [])
        j0, j1 = (a, c.beta) if c.s < 0 else (c.alpha, b)
        rng = (taylor(run.ratio, m, (j0, j1), 1, prec=PREC).coeffs()[0]
               if is_real(run.ratio) else _arb(run.ratio))
        sliver = Box(box.coins, box.lo[:-1] + (c.alpha,), box.hi[:-1] + (c.beta,)).probability()
        if not (ball.is_finite() and rng.is_finite() and sliver.is_finite()):
            return _unbounded(box, "a one-sided box's integral or ratio ball is not finite")
        lo = _lower(ball)
        hi = _upper(ball) + _upper(_arb(_upper(rng)) * _arb(_upper(sliver)))
    return Piece(box, "transition", lo, hi, _lower(rng), _upper(rng), curve=curve,
                 detail=f"side {c.s:+d} of the root of {c.pivot}")


def _isolate(g: Any, p: Any, a: Any, b: Any, bits: int = 200) -> tuple[Any, Any]:
    """Rationals ``alpha <= m* <= beta`` around the only root ``m*`` of ``g`` in ``[a, b]``
    (``g`` proved strictly monotone there with opposite end signs), ``beta - alpha <= 2^-bits``
    when the iteration converges.  Interval Newton: for the root ``r`` and any ``c``,
    ``g(c) = g'(xi)(c - r)``, so ``r in c - g(c)/g'([lo, hi])``; intersected with the current
    interval it stays an enclosure; a step that does not halve the width bisects instead
    (on the exact sign at the midpoint)."""
    from ..numbers.algebraic import _exact_sign_at, _slope_over

    lo, hi = Q(a), Q(b)
    s_lo = _exact_sign_at(g, p, lo)
    prec = bits + 64
    for _ in range(60):
        if hi - lo <= Q(1, 1 << bits):
            break
        width = hi - lo
        c = (lo + hi) / 2
        with flint.ctx.workprec(prec):
            d = _slope_over(g, p, lo, hi, prec)
            gc = taylor(g, p, c, 1, prec=prec).coeffs()
            gc = gc[0] if gc else flint.arb(0)
            if d is not None and (d > 0 or d < 0) and gc.is_finite():
                step = _arb(c) - gc / d
                if step.is_finite():
                    n_lo, n_hi = max(lo, _lower(step)), min(hi, _upper(step))
                    if n_lo <= n_hi and n_hi - n_lo <= width / 2:
                        lo, hi = n_lo, n_hi
                        continue
        sc = _exact_sign_at(g, p, c)
        if sc is None:
            break
        if sc == 0:
            return c, c
        lo, hi = (c, hi) if sc == s_lo else (lo, c)
    return lo, hi


def _transition(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]
                ) -> list[Any] | None:
    """The two one-sided boxes of a transition box, or ``None`` (then the box is forked).

    The first undecided sign of the box's walk (the *pivot* ``g``) must be a function of one
    factor ``m_k`` that the monotone rule proves strictly monotone over ``[lo_k, hi_k]`` with
    opposite exact signs at the ends: ``g`` has exactly one root ``m*`` there, and every draw
    with ``m_k != m*`` (almost every draw) lies on one side.  Each side's walk takes the
    pivot's sign and decides the later signs of ``m_k`` alone by the side rule
    (:func:`~exactstreet.numbers.algebraic._decide_side`); both must succeed, else ``None``."""
    from ..numbers.algebraic import (
        _exact_sign_at,
        _monotone_sign,
        _rational_numerator,
        _rational_sign,
    )

    if box.cut is not None or box.depth == 0:
        return None
    stats["walks"] += 1
    try:
        with PieceContext(fork=True):
            _walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"], cfg["max_moves"],
                      arrival=cfg.get("arrival", "rules"))
        return None
    except ForkNeeded as exc:
        g = exc.expr
    except Exception:  # noqa: BLE001 - no pivot: the fork handles (or reports) the box
        return None
    ps = parameters(g)
    if len(ps) != 1:
        return None
    # the root is that of g itself (strictly monotone) or of its cleared numerator N (g = N/D,
    # D != 0 on the box: the rational rule of algebraic)
    if _monotone_sign(g) == (None,):
        root_of = g
    elif _rational_sign(g) == (None,):
        nd = _rational_numerator(g)
        assert nd is not None
        root_of = nd[0]
    else:
        return None
    names = _box_params(box)
    k = names.index(ps[0]._q.name)
    a, b = box.lo[k], box.hi[k]
    alpha, beta = _isolate(root_of, ps[0], a, b)
    mu = exact_root(root_of, ps[0], a, b)
    # the pivot's sign on each side, exactly at a rational point of it: -1 on the left for an
    # increasing pivot, +1 for a decreasing one (g = N/D changes sign only at N's root inside)
    left = _exact_sign_at(g, ps[0], (a + alpha) / 2)
    right = _exact_sign_at(g, ps[0], (beta + b) / 2)
    if left is None or right is None or left * right != -1:
        return None
    out: list[Any] = []
    for s in (-1, 1):
        side = replace(box, cut=Cut(k, s, alpha, beta, mu, g.summary(60),
                                    left if s < 0 else right))
        try:
            got = _evaluate(street, side, cfg, stats)
        except Exception:  # noqa: BLE001 - a side that fails is not used: the box is forked
            return None
        items = [got] if isinstance(got, Piece) else got
        if any(isinstance(i, Piece) and i.hi is None for i in items):
            return None
        out.extend(items)
    stats["transitions"] += 1
    return out


def _box_params(box: Box) -> list[Any]:
    # parameters are fresh per run; SplitNeeded names them by name m1, m2, ...
    return [f"m{k + 1}" for k in range(box.depth)]


def _unbounded(box: Box, why: str) -> Piece:
    with flint.ctx.workprec(PREC):
        lo = _lower(box.probability())  # R >= 1: the walk is a path from s to t
    return Piece(box, "undecided", max(lo, Q(0)), None, detail=why)


def _side_forkable(box: Box, cfg: dict[str, Any]) -> bool:
    """Whether a one-sided box whose walk failed is forked on the signs its side rule cannot
    prove (a *forked side*): only at ``fork_width`` in the cut factor, where halving has
    stopped; a wider side is given up so that its transition box is halved instead."""
    c = box.cut
    return c is not None and box.hi[c.k] - box.lo[c.k] <= cfg["fork_width"]


def _forked(street: Street, box: Box, cfg: dict[str, Any], stats: dict[str, int]) -> Piece:
    """Bound the box over every sign outcome of its undecided predicates (docs/expect.md,
    "forks"): each branch is one walk with the parameters over the whole box; the branches a
    draw of the box can take are among them, so the ratio lies in the hull of their balls.

    A one-sided box (``box.cut``) is a *forked side*: the pivot keeps its side's sign and every
    sign the side rule proves stays proved; only the others fork, and the ratio balls are taken
    over the side with its sliver (the nodes of the branch are defined there, not beyond m*)."""
    stack: list[tuple[tuple[int, ...], tuple[tuple[int, Any], ...]]] = [((), ())]
    lo_r: Any = None
    hi_r: Any = None
    runs = 0
    while stack:
        choices, extra = stack.pop()
        runs += 1
        stats["walks"] += 1
        if runs > cfg["max_fork_runs"]:
            return _unbounded(box, f"more than {cfg['max_fork_runs']} fork branches")
        try:
            with PieceContext(fork=True, choices=choices, side_fork=box.cut is not None):
                run = _walk_box(street, box, cfg["reading"], cfg["unit"], cfg["sp"],
                                cfg["max_moves"], extra, arrival=cfg.get("arrival", "rules"))
        except ForkNeeded as exc:
            stack.extend((choices + (o,), extra) for o in exc.outcomes)
            continue
        except _NeedFunnel:
            if box.depth + len(extra) >= cfg["max_funnels"]:
                return _unbounded(box, f"more than {cfg['max_funnels']} funnels")
            # a later funnel inside a fork: its factor ranges over all of [1, 2), either coin
            stack.extend((choices, extra + ((coin, param(f"m{box.depth + len(extra) + 1}",
                                                          1, 2)),)) for coin in (0, 1))
            continue
        except (UndecidedError, LostTarget):
            raise
        except Exception:  # noqa: BLE001 - see below
            # the branch's signs are inconsistent (no draw follows it): a draw whose true signs
            # are the branch's choices runs the very same computation as the exact walk, which
            # raises no internal error (docs/expect.md, "forks": the premise is stated there)
            stats["inconsistent"] += 1
            continue
        if run.outcome != "reached":
            return _unbounded(box, run.detail)
        rng = _ratio_range(run.ratio, run.params, box.cut)
        if not rng.is_finite():
            return _unbounded(box, "a fork branch's ratio ball is not finite")
        lo_r = rng if lo_r is None else lo_r.union(rng)
        hi_r = lo_r
    if lo_r is None:
        return _unbounded(box, "every fork branch was inconsistent (the premise of the forks "
                               "fails: see docs/expect.md)")
    with flint.ctx.workprec(PREC):
        prob = box.probability()
        lo = _lower(_arb(_lower(lo_r)) * prob)
        hi = _upper(_arb(_upper(hi_r)) * prob)
    return Piece(box, "forked", lo, hi, _lower(lo_r), _upper(hi_r), runs=runs)


# -- long runs: the journal, the time limit, parallel boxes (docs/expect.md section 9) ---------

#: ``"format"`` of a checkpoint file and its version.
_JOURNAL_FORMAT = "exactstreet-expect-checkpoint"
_JOURNAL_VERSION = 1
#: What a checkpoint must match to be resumed: the street and every option that changes a
#: box's result (``tol`` and ``max_pieces`` only say when to stop refining: not included).
_IDENTITY = ("street", "reading", "unit", "initial", "fork_width", "max_fork_runs",
             "max_funnels", "max_moves", "arrival")
#: A checkpoint is rewritten after this many seconds or box evaluations, whichever comes first.
_CHECKPOINT_SECONDS = 10.0
_CHECKPOINT_BOXES = 25
_STATS = ("walks", "splits", "zero_proofs", "refinements", "inconsistent", "monotone",
          "side_rule", "transitions")


def _street_hash(street: Street) -> str:
    """SHA-256 of the street's exact JSON (internal counter-clockwise vertices, ``s``, ``t``):
    the walks depend on exactly these."""
    import hashlib
    import json

    text = json.dumps({"vertices": [[_qs(x), _qs(y)] for x, y in street.polygon.vertices],
                       "s": street.s, "t": street.t}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _field(obj: Any, key: str, where: str, types: Any = None) -> Any:
    """``obj[key]``, or an InputError naming the key (a corrupt or foreign journal)."""
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"{where}: missing key {key!r}", field=key)
    value = obj[key]
    if types is not None and (not isinstance(value, types)
                              or isinstance(value, bool) and types is int):
        raise InputError(f"{where}: {key!r} has the wrong type ({type(value).__name__})",
                         field=key)
    return value


def _q_field(text: Any, key: str, where: str) -> Any:
    if not isinstance(text, str):
        raise InputError(f"{where}: {key!r} must be an exact rational string", field=key)
    try:
        return Q(text)
    except (ValueError, ZeroDivisionError):
        raise InputError(f"{where}: {key!r} is not an exact rational: {text[:40]!r}",
                         field=key) from None


# Exact constants (a cut's root ``mu``, the exact ratio of a piece without funnel) in a file:
# the expression DAG, children before parents, rebuilt with the public operations of
# :mod:`~exactstreet.numbers.algebraic`.  Arithmetic is exact, so the rebuilt number *is* the stored
# one; the operators keep the argument order when a rational leaf is wrapped as ``Real(q)``, so
# an expression built by those operators (``exact_root``, a walk's path length) comes back with
# the same structure; a radical's radicand and a divisor are decided again on rebuilding.
_REAL_OPS = ("q", "+", "-", "*", "/", "neg", "root")


def _real_to_json(x: Any) -> dict[str, Any] | None:
    """``{"q": "p/q"}`` for a rational, ``{"nodes": [...]}`` for a constant :class:`Real`
    (:func:`~exactstreet.numbers.algebraic.to_dag`), ``None`` for an expression of a parameter (never
    stored)."""
    from ..numbers.algebraic import to_dag

    if not is_real(x):
        return {"q": _qs(x)}
    nodes = to_dag(x)
    return None if nodes is None else {"nodes": nodes}


def _real_from_json(obj: Any, where: str) -> Any:
    """The exact constant of :func:`_real_to_json` (InputError for a malformed one)."""
    from ..numbers.algebraic import Real, root

    if isinstance(obj, dict) and "q" in obj:
        return _q_field(obj["q"], "q", where)
    nodes = _field(obj, "nodes", where, list)
    vals: list[Any] = []
    try:
        for spec in nodes:
            if not isinstance(spec, list) or not spec or spec[0] not in _REAL_OPS:
                raise InputError(f"{where}: bad expression node {str(spec)[:40]}", field="nodes")
            op, args = spec[0], spec[1:]
            if op == "q":
                vals.append(Real(_q_field(args[0] if args else None, "q", where)))
                continue
            idx = args[1:] if op == "root" else args
            if len(idx) != (1 if op in ("neg", "root") else 2) or not all(
                    isinstance(i, int) and 0 <= i < len(vals) for i in idx):
                raise InputError(f"{where}: bad expression node {str(spec)[:40]}", field="nodes")
            a = vals[idx[0]]
            if op == "neg":
                vals.append(-a)
            elif op == "root":
                vals.append(root(a, args[0]))
            else:
                b = vals[idx[1]]
                vals.append(a + b if op == "+" else a - b if op == "-" else a * b if op == "*"
                            else a / b)
    except (ValueError, ZeroDivisionError, TypeError, IndexError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{where}: the stored expression cannot be rebuilt ({exc})",
                         field="nodes") from None
    if not vals:
        raise InputError(f"{where}: empty expression", field="nodes")
    out = vals[-1]
    return out._q if type(out) is Real and out.is_rational() else out


def _box_to_journal(box: Box) -> dict[str, Any]:
    """:meth:`Box.to_json` plus, for a cut with an exact root, ``cut.mu`` (exact form)."""
    out = box.to_json()
    if box.cut is not None and box.cut.mu is not None:
        out["cut"]["mu"] = _real_to_json(box.cut.mu)
    return out


def _piece_to_journal(p: Piece) -> dict[str, Any]:
    """A piece as :meth:`Piece.from_json` reads it (exact rationals as strings; the curve's
    floats are for drawing only)."""
    def q(v: Any) -> str | None:
        return None if v is None else _qs(v)

    return {"box": _box_to_journal(p.box), "kind": p.kind, "lo": _qs(p.lo), "hi": q(p.hi),
            "ratio_lo": q(p.ratio_lo), "ratio_hi": q(p.ratio_hi), "runs": int(p.runs),
            "detail": p.detail,
            "curve": None if p.curve is None else [float(p.curve[0]),
                                                  [float(c) for c in p.curve[1]]],
            "exact": None if p.exact is None else _real_to_json(p.exact)}


def _item_to_journal(item: Any) -> dict[str, Any]:
    return {"piece": _piece_to_journal(item)} if isinstance(item, Piece) else {
        "box": _box_to_journal(item)}


def _item_from_journal(obj: Any, where: str) -> Any:
    if isinstance(obj, dict) and "piece" in obj:
        return Piece.from_json(obj["piece"], where=where)
    return Box.from_json(_field(obj, "box", where), where=where)


def _box_key(box: Box) -> str:
    import json

    return json.dumps(_box_to_journal(box), sort_keys=True, separators=(",", ":"))


def _new_stats() -> dict[str, int]:
    return dict.fromkeys(_STATS, 0)


class _Interrupts:
    """Ctrl-C (SIGINT) raises ``KeyboardInterrupt`` at once inside a box evaluation (nothing of
    the loop's state has changed yet) and is deferred to the next safe point otherwise, so the
    state a checkpoint is written from is always consistent.  Installed on the main thread only
    (signals reach no other)."""

    def __init__(self) -> None:
        self.evaluating = False
        self.pending = False
        self._old: Any = None

    def __enter__(self) -> _Interrupts:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.evaluating:
            raise KeyboardInterrupt
        self.pending = True

    def check(self) -> None:
        if self.pending:
            self.pending = False
            raise KeyboardInterrupt

    def __exit__(self, *exc: Any) -> None:
        import signal

        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)


#: A worker process's street and configuration (set by :func:`_worker_init`).
_WORKER: dict[str, Any] = {}


def _worker_init(street: Street, cfg: dict[str, Any]) -> None:
    """Set up a worker of the box pool: Ctrl-C is the parent's to handle (it ends its workers
    by their process ids), the shortest path is recomputed here (an exact constant is not sent
    across the process boundary)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    _WORKER.update(street=street, cfg={**cfg, "sp": sp})


def _worker_evaluate(box_json: dict[str, Any]) -> tuple[Any, dict[str, int]]:
    """:func:`_evaluate` of one box in a worker; what crosses back is the journal's JSON form
    (exact rationals as strings, exact constants as expression DAGs) and the counters."""
    stats = _new_stats()
    out = _evaluate(_WORKER["street"], Box.from_json(box_json), _WORKER["cfg"], stats)
    if isinstance(out, Piece):
        return ("piece", _piece_to_journal(out)), stats
    return ("list", [_item_to_journal(i) for i in out]), stats


class _Boxes:
    """Evaluates boxes for the loop of :func:`expected_ratio`: the box on top of the stack, here
    (``jobs == 1``); or, with a process pool of ``jobs`` workers, every box of the stack as a
    worker is free (top first), and, when workers are left over, the halves of the widest
    refinable pieces ahead of need (speculation).  A result replaces its box *in place* on the
    stack, and pieces leave the stack from the top only, so the pieces come out in the order of
    ``jobs = 1`` whatever the order the workers finish in; a speculative result is used when
    the loop creates the same box, else dropped (its walks counted as ``speculative_walks``)."""

    def __init__(self, street: Street, cfg: dict[str, Any], stats: dict[str, int],
                 jobs: int) -> None:
        self.street, self.cfg, self.stats, self.jobs = street, cfg, stats, jobs
        self.pool: Any = None
        #: boxes of the stack being evaluated: id(box) -> (box, future)
        self.mine: dict[int, tuple[Box, Any]] = {}
        #: speculative evaluations: box key -> future
        self.ahead: dict[str, Any] = {}

    def _submit(self, box: Box) -> Any:
        if self.pool is None:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
            cfg = {k: v for k, v in self.cfg.items() if k != "sp"}
            self.pool = ProcessPoolExecutor(self.jobs, mp_context=ctx, initializer=_worker_init,
                                            initargs=(self.street, cfg))
        return self.pool.submit(_worker_evaluate, _box_to_journal(box))

    def next(self, todo: list[Any], spare: Any) -> list[tuple[Box, Any]]:
        """At least one ``(box, result)`` for boxes of ``todo`` (``_evaluate``'s result: a piece
        or a list of boxes and pieces); ``spare(n)``: boxes worth starting ahead of need."""
        if self.jobs == 1:
            return [(todo[-1], _evaluate(self.street, todo[-1], self.cfg, self.stats))]
        from concurrent.futures import FIRST_COMPLETED, wait

        running = sum(1 for f in [*(f for _, f in self.mine.values()), *self.ahead.values()]
                      if not f.done())
        for b in reversed(todo):
            if not isinstance(b, Box) or id(b) in self.mine:
                continue
            fut = self.ahead.pop(_box_key(b), None)
            if fut is None:
                if running >= self.jobs and self.mine:
                    break
                fut = self._submit(b)
                running += 1
            self.mine[id(b)] = (b, fut)
        if running < self.jobs:
            for b in spare(self.jobs - running):
                k = _box_key(b)
                if k not in self.ahead and running < self.jobs:
                    self.ahead[k] = self._submit(b)
                    running += 1
        wait([f for _, f in self.mine.values()], return_when=FIRST_COMPLETED)
        out = []
        for k, (b, f) in list(self.mine.items()):
            if f.done():
                del self.mine[k]
                out.append((b, self._result(f)))
        return out

    def _result(self, fut: Any) -> Piece | list[Any]:
        (tag, got), counts = fut.result()
        for name, v in counts.items():
            self.stats[name] = self.stats.get(name, 0) + v
        where = "a worker's result"
        if tag == "piece":
            return Piece.from_json(got, where=where)
        return [_item_from_journal(i, where) for i in got]

    def close(self) -> None:
        """Drop the results not used (counting their walks) and end the workers: by their
        process ids when some are still busy (an interrupted or finished run exits at once)."""
        pool, self.pool = self.pool, None
        if pool is None:
            return
        futs = [*(f for _, f in self.mine.values()), *self.ahead.values()]
        self.mine.clear()
        self.ahead.clear()
        for fut in futs:
            if fut.done() and not fut.cancelled() and fut.exception() is None:
                self.stats["speculative_walks"] = (self.stats.get("speculative_walks", 0)
                                                   + fut.result()[1]["walks"])
        busy = any(not f.done() for f in futs)
        procs = list((getattr(pool, "_processes", None) or {}).values()) if busy else []
        pool.shutdown(wait=not busy, cancel_futures=True)
        for proc in procs:
            if proc.is_alive():
                proc.terminate()
        for proc in procs:
            proc.join(5)


class _Subdivision:
    """The state of the loop of :func:`expected_ratio`, which is what a checkpoint holds: the
    finished pieces (``alive``, in creation order), the stack of items still to evaluate
    (``todo``: boxes and pieces of the current expansion: the initial sweep, or the halves of
    the piece being refined, ``parent``), and the heap of refinable pieces by width."""

    def __init__(self) -> None:
        self.pieces: list[Piece] = []
        self.alive: set[int] = set()
        self.heap: list[tuple[Any, int]] = []
        self.todo: list[Any] = [Box()]
        self.phase = "sweep"
        self.parent: int | None = None
        self.first_child = 0

    def add(self, p: Piece) -> None:
        self.pieces.append(p)
        i = len(self.pieces) - 1
        self.alive.add(i)
        if p.hi is not None and p.width > 0 and _refinable(p):
            heapq.heappush(self.heap, (-p.width, i))

    def spare(self, limit: int) -> list[Box]:
        """The halves of the next pieces the refinement would halve (for the pool to start)."""
        out: list[Box] = []
        for _, i in heapq.nsmallest(limit, self.heap):
            b = self.pieces[i].box
            out.extend(b.halves(b.widest()))
        return out[:limit]

    def alive_pieces(self) -> list[Piece]:
        return [self.pieces[k] for k in sorted(self.alive)]

    def to_json(self, identity: dict[str, Any], stats: dict[str, int]) -> dict[str, Any]:
        order = sorted(self.alive)
        refining = None
        if self.parent is not None:
            refining = {"piece": _piece_to_journal(self.pieces[self.parent]),
                        "at": sum(1 for k in order if k < self.parent),
                        "children": sum(1 for k in order if k >= self.first_child)}
        return {"format": _JOURNAL_FORMAT, "version": _JOURNAL_VERSION, "identity": identity,
                "phase": self.phase, "stats": stats,
                "pieces": [_piece_to_journal(self.pieces[k]) for k in order],
                "refining": refining,
                "pending": [_item_to_journal(i) for i in self.todo]}

    @classmethod
    def from_json(cls, obj: Any, where: str) -> _Subdivision:
        sub = cls()
        phase = _field(obj, "phase", where, str)
        if phase not in ("sweep", "refine"):
            raise InputError(f"{where}: unknown phase {phase!r}", field="phase")
        sub.phase = phase
        pieces = [Piece.from_json(p, where=f"{where}: pieces[{i}]")
                  for i, p in enumerate(_field(obj, "pieces", where, list))]
        sub.todo = [_item_from_journal(it, f"{where}: pending[{i}]")
                    for i, it in enumerate(_field(obj, "pending", where, list))]
        ref = _field(obj, "refining", where)
        at = children = None
        if ref is not None:
            at = _field(ref, "at", f"{where}: refining", int)
            children = _field(ref, "children", f"{where}: refining", int)
            if not (0 <= at <= len(pieces) and 0 <= children <= len(pieces) - at):
                raise InputError(f"{where}: refining.at/children out of range", field="refining")
        for i, p in enumerate(pieces):
            if i == at:
                sub.pieces.append(Piece.from_json(_field(ref, "piece", f"{where}: refining"),
                                                  where=f"{where}: refining"))
                sub.parent = i
            sub.add(p)
        if at is not None and at == len(pieces):
            sub.pieces.append(Piece.from_json(_field(ref, "piece", f"{where}: refining"),
                                              where=f"{where}: refining"))
            sub.parent = at
        if children is not None:
            sub.first_child = len(sub.pieces) - children
        return sub


def _refinable(p: Piece) -> bool:
    """Whether halving ``p``'s box can narrow it: a box of some funnel, wider than ``2^-60``,
    not a one-sided box whose widest factor is its cut factor (never halved)."""
    b = p.box
    return not (b.depth == 0 or b.width() <= Q(1, 1 << 60) or (
        b.cut is not None and b.widest() == b.cut.k))


def _read_journal(path: Any, identity: dict[str, Any]) -> tuple[_Subdivision, dict[str, int]]:
    """The state and counters of the checkpoint at ``path`` (InputError naming the key for a
    corrupt file, naming the option for one of another street or other options)."""
    where = str(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{where}: cannot read the checkpoint ({exc})", field="checkpoint") \
            from None
    try:
        obj = strict_json_loads(text)  # a repeated key would silently keep its last value
    except ValueError as exc:
        raise InputError(f"{where}: not a JSON checkpoint ({exc})", field="checkpoint") \
            from None
    if _field(obj, "format", where) != _JOURNAL_FORMAT:
        raise InputError(f"{where}: not an exactstreet expect checkpoint", field="format")
    if _field(obj, "version", where) != _JOURNAL_VERSION:
        raise InputError(f"{where}: checkpoint version {obj['version']!r}, expected "
                         f"{_JOURNAL_VERSION}", field="version")
    theirs = _field(obj, "identity", where, dict)
    for key in _IDENTITY:
        got = _field(theirs, key, f"{where}: identity")
        if got != identity[key]:
            what = "the street (its exact JSON's SHA-256)" if key == "street" else key
            raise InputError(f"{where}: the checkpoint is of another run: {what} is {got!r} "
                             f"there, {identity[key]!r} here; resume with the same street and "
                             f"options, or use another checkpoint file", field=key)
    stats = _field(obj, "stats", where, dict)
    if not all(isinstance(v, int) for v in stats.values()):
        raise InputError(f"{where}: 'stats' must hold integers", field="stats")
    return _Subdivision.from_json(obj, where), stats


def expected_ratio(street: Street, /, *, reading: str = "oracle", unit: Any = 1,
                   tol: Any = None, max_pieces: int = 4000, max_funnels: int = 3,
                   initial: int = _INITIAL_LEVEL, fork_width: Any = None,
                   max_fork_runs: int = 128, max_moves: int = 200,
                   stop: Any = None, checkpoint: Any = None, deadline_seconds: Any = None,
                   jobs: int = 1, progress: Any = None, arrival: str = "rules") -> Expectation:
    """The proved enclosure of ``E[R]``, ``R = path length / shortest path``, for the randomized
    strategy with ``reading`` on ``street`` (step unit ``unit``; ``arrival``: the strategy's rule
    at a reached gap vertex, docs/policies.md "Arrival").

    Boxes are refined, widest contribution first, until the enclosure is at most ``tol`` wide,
    ``max_pieces`` boxes are reached, or ``stop(lo, hi)`` (if given) returns true.  Time: one
    exact walk per box and fork branch (see the module docstring).

    Long runs (docs/expect.md section 9):

    * ``checkpoint``: a file path.  If the file exists the run resumes from it (its finished
      pieces are reused without walking again, its pending boxes evaluated); the state is
      rewritten atomically (temporary file and rename: never half-written) every few seconds
      or boxes, at the end, and when the run is interrupted: then ``KeyboardInterrupt`` is
      re-raised with a message naming the file.  A file of another street or other options
      (``reading``, ``unit``, ``initial``, ``fork_width``, ``max_fork_runs``, ``max_funnels``,
      ``max_moves``; not ``tol``, ``max_pieces``) or a corrupt one is an
      :class:`~exactstreet.errors.InputError` naming the field or key.
    * ``deadline_seconds``: when the time is up no further box is evaluated; each box not yet
      evaluated is reported as an unbounded piece (``kind == "undecided"``, ``lo`` its
      probability since ``R >= 1``, detail ``"not evaluated: time limit"``), or, in the
      refinement phase, the piece being refined stands for its unfinished halves; the
      enclosure stays proved.  ``stats["time_limit"]`` is then 1 and a checkpoint keeps those
      boxes *pending*, so a resume continues.
    * ``jobs``: with more than one, a process pool of ``jobs`` workers evaluates the boxes the
      loop will ask for next ahead of need (the next boxes on the stack; the halves of the
      widest refinable pieces).  The loop consumes the results in the order of ``jobs = 1``,
      so the subdivision, the pieces and the exact ends are those of ``jobs = 1`` and
      ``stats`` (summed from the workers) too, except ``speculative_walks`` (work started
      ahead and not used).  The one caveat: the identically-zero proofs kept by
      :mod:`~exactstreet.numbers.algebraic` are per process, and a proof found in one walk may save
      a later walk a grid test; a box whose decision depended on that could in principle
      split differently, never with a different proof status (the enclosure is proved in
      every case).  The same holds for a resumed run, which starts with an empty cache.
    * ``progress(evaluated, pieces)``: called after each box evaluation (at a point where the
      state is consistent: a ``KeyboardInterrupt`` raised there is an ordinary interrupt).

    ``stats`` counts this call's work; ``stats["resumed_pieces"]`` and
    ``stats["earlier_walks"]`` what a checkpoint brought.

    Raises :class:`~exactstreet.errors.InputError` when ``street`` is not a street for its
    ``s``, ``t`` (the paper's claims are about streets only), ``tol`` is not positive,
    ``deadline_seconds`` is negative or ``jobs`` below 1.
    """
    tol = DEFAULT_TOL if tol is None else Q(tol) if not isinstance(tol, str) else Q(Fraction(tol))
    fork_width = FORK_WIDTH if fork_width is None else fork_width
    if tol <= 0:
        raise InputError(f"tol must be positive, got {tol}", field="tol")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"jobs must be an integer >= 1, got {jobs!r}", field="jobs")
    if deadline_seconds is not None and not (float(deadline_seconds) >= 0):
        raise InputError(f"deadline_seconds must be >= 0, got {deadline_seconds!r}",
                         field="deadline_seconds")
    if not decide_street(street).street:
        raise InputError("the polygon is not a street for its s, t: the expected ratio is "
                         "about streets only", field="street")
    t0 = time.perf_counter()
    deadline = None if deadline_seconds is None else t0 + float(deadline_seconds)
    clear_zero_cache()  # memory only: the proofs it keeps hold for any street
    P = street.polygon
    sp = shortest_path_length(P, shortest_path(P, street.s, street.t))
    cfg = {"reading": reading, "unit": unit, "sp": sp, "max_moves": max_moves,
           "max_funnels": max_funnels, "initial": initial, "fork_width": Q(fork_width),
           "max_fork_runs": max_fork_runs, "arrival": arrival}
    stats = _new_stats()
    identity = {"street": _street_hash(street), "reading": str(reading), "unit": _qs(unit),
                "initial": int(initial), "fork_width": _qs(fork_width),
                "max_fork_runs": int(max_fork_runs), "max_funnels": int(max_funnels),
                "max_moves": int(max_moves), "arrival": str(arrival)}
    earlier = _new_stats()
    sub = _Subdivision()
    if checkpoint is not None:
        import os

        if os.path.exists(checkpoint):
            sub, earlier = _read_journal(checkpoint, identity)
            stats["resumed_pieces"] = len(sub.alive)
            stats["earlier_walks"] = int(earlier.get("walks", 0))

    def journal() -> None:
        if checkpoint is None:
            return
        import json

        from ..files import write_atomic

        total = dict(earlier)
        for k, v in stats.items():
            if k not in ("resumed_pieces", "earlier_walks"):
                total[k] = total.get(k, 0) + int(v)
        write_atomic(checkpoint, json.dumps(sub.to_json(identity, total),
                                            separators=(",", ":")) + "\n")

    def bounded_width() -> Any:
        return sum((sub.pieces[k].hi - sub.pieces[k].lo for k in sub.alive
                    if sub.pieces[k].hi is not None), Q(0))

    def ends() -> tuple[Any, Any | None]:
        lo = sum((sub.pieces[k].lo for k in sub.alive), Q(0))
        if any(sub.pieces[k].hi is None for k in sub.alive):
            return lo, None
        return lo, sum((sub.pieces[k].hi for k in sub.alive), Q(0))

    boxes = _Boxes(street, cfg, stats, jobs)
    why = ""
    stopped = None
    evaluated = 0
    last_write = (time.perf_counter(), 0)

    def run(intr: _Interrupts) -> tuple[str, str | None]:
        nonlocal evaluated, last_write
        while True:
            # the current expansion: the initial sweep, or the halves of the piece refined
            while sub.todo:
                item = sub.todo[-1]
                if isinstance(item, Piece):
                    sub.todo.pop()
                    sub.add(item)
                    continue
                if deadline is not None and time.perf_counter() >= deadline:
                    return "", "time limit"
                intr.evaluating = True
                try:
                    done = boxes.next(sub.todo, sub.spare)
                finally:
                    intr.evaluating = False
                # a box is replaced by its result (in place: the order of the pieces is that
                # of one job) only now: an interrupt inside an evaluation leaves it pending
                for box, out in done:
                    j = next(j for j in range(len(sub.todo) - 1, -1, -1) if sub.todo[j] is box)
                    sub.todo[j:j + 1] = [out] if isinstance(out, Piece) else out[::-1]
                    evaluated += 1
                    if progress is not None:
                        progress(evaluated, len(sub.alive))
                intr.check()
                now = time.perf_counter()
                if (now - last_write[0] >= _CHECKPOINT_SECONDS
                        or evaluated - last_write[1] >= _CHECKPOINT_BOXES):
                    journal()
                    last_write = (now, evaluated)
            sub.phase, sub.parent = "refine", None
            # refinement: halve the bounded piece of widest contribution until the bounded part
            # of the enclosure is narrow enough (unbounded boxes cannot be narrowed: reported)
            if bounded_width() <= tol or (stop and stop(*ends())):
                return "", None
            if not sub.heap or len(sub.alive) >= max_pieces:
                return (f"stopped at {len(sub.alive)} pieces (max_pieces {max_pieces})"
                        if sub.heap else "no piece can be refined further"), None
            if deadline is not None and time.perf_counter() >= deadline:
                return "", "time limit"
            _, i = heapq.heappop(sub.heap)
            p = sub.pieces[i]
            sub.alive.discard(i)
            sub.parent, sub.first_child = i, len(sub.pieces)
            sub.todo = list(p.box.halves(p.box.widest()))
            stats["refinements"] += 1
            intr.check()

    try:
        with _Interrupts() as intr:
            why, stopped = run(intr)
        journal()
    except KeyboardInterrupt:
        journal()
        where = ("" if checkpoint is None else
                 f"; {len(sub.alive)} pieces and "
                 f"{sum(isinstance(b, Box) for b in sub.todo)} pending boxes are in the "
                 f"checkpoint {checkpoint}")
        raise KeyboardInterrupt(f"interrupted after {evaluated} box evaluations{where}") \
            from None
    except BaseException:
        journal()  # what was found so far is kept; the error itself is the caller's
        raise
    finally:
        boxes.close()
    final = sub.alive_pieces()
    if stopped == "time limit":
        stats["time_limit"] = 1
        if sub.parent is not None and sub.todo:
            # the piece being refined stands for its unfinished halves (still proved)
            keep = {k for k in sub.alive if k < sub.first_child} | {sub.parent}
            final = [sub.pieces[k] for k in sorted(keep)]
        else:
            for item in reversed(sub.todo):
                if isinstance(item, Piece):
                    final.append(item)
                else:
                    final.append(_unbounded(item, "not evaluated: time limit"))
                    stats["time_limit_boxes"] = stats.get("time_limit_boxes", 0) + 1
    lo = sum((p.lo for p in final), Q(0))
    hi = None if any(p.hi is None for p in final) else sum((p.hi for p in final), Q(0))
    unbounded = [p for p in final if p.hi is None]
    if unbounded:
        mass = _upper(sum((p.box.probability() for p in unbounded), flint.arb(0)))
        why = (f"{len(unbounded)} box(es) of total probability <= {decimal_up(mass, 12)}"
               f" are not bounded above: {unbounded[0].detail}")
    elif hi - lo > tol and not why and not stopped:
        why = "stopped early"
    if stopped == "time limit":
        why = f"stopped at the time limit ({float(deadline_seconds):g} s)" + (
            f"; {why}" if why else "")
    exact = final[0].exact if len(final) == 1 and final[0].kind == "exact" else None
    return Expectation(street, reading, Q(unit), tol, lo, hi, exact, final, sp,
                       stats["walks"], time.perf_counter() - t0, why, stats)


# -- verdict -----------------------------------------------------------------------------------


def _verdict(e: Expectation) -> Verdict:
    claim = "rand-ratio-5.33"
    status = compare_enclosure(e.lo, e.hi)
    figures = {"enclosure_lo": decimal_down(e.lo, 15),
               "enclosure_hi": "inf" if e.hi is None else decimal_up(e.hi, 15),
               "pieces": str(len(e.pieces)), "bound": RANDOMIZED_BOUND_TEXT,
               "funnels": str(e.funnels)}
    if e.exact is not None:
        figures["exact"] = to_decimal(e.exact, 15)
    enc = f"[{figures['enclosure_lo']}, {figures['enclosure_hi']}]"
    if status == "holds":
        detail = f"E[ratio] in {enc} < {RANDOMIZED_BOUND_TEXT}"
    elif status == "refuted":
        detail = f"E[ratio] in {enc} > {RANDOMIZED_BOUND_TEXT}"
    elif e.hi is None:
        # what is proved: E <= bounded_hi + mass * S, S the unknown sup of the ratio on the
        # unbounded boxes; so the claim holds unless S exceeds this threshold
        mass = e.unbounded_mass()
        with flint.ctx.workprec(PREC):
            room = (_bound() - _arb(e.bounded_hi())) / _arb(mass)
        figures["unbounded_mass"] = decimal_up(mass, 15)
        figures["bounded_part_hi"] = decimal_up(e.bounded_hi(), 15)
        if room > 0:
            figures["holds_unless_sup_ratio_above"] = decimal_down(_lower(room), 3)
        detail = (f"E[ratio] >= {figures['enclosure_lo']}; no proved upper end ({e.undecided})"
                  + (f"; it is below {RANDOMIZED_BOUND_TEXT} unless the ratio exceeds "
                     f"{figures['holds_unless_sup_ratio_above']} there"
                     if "holds_unless_sup_ratio_above" in figures else ""))
    else:
        detail = f"E[ratio] in {enc} straddles {RANDOMIZED_BOUND_TEXT}" + (
            f" ({e.undecided})" if e.undecided else "")
    return Verdict(claim, status, detail, figures)


def rand_ratio_decider(street: Street, params: WalkParams, /) -> Decision:
    """Claim ``rand-ratio-5.33`` from the enclosure: refine only until it is decided (the
    enclosure's ends on one side of ``1 + 3/ln 2``), down to ``tol = 1e-9``; a box with no
    proved upper end stops the refinement (``undecided``, with the proved conditional bound).
    Time: the initial subdivision always runs (one exact walk per box: minutes on ``funnel``,
    one walk on a street without funnel)."""
    if not decide_street(street).street:
        return Decision(Verdict("rand-ratio-5.33", "undecided",
                                "the polygon is not a street for (s, t)"))

    def decided(lo: Any, hi: Any) -> bool:
        # an unbounded box cannot be narrowed by refining the others: stop there too
        return hi is None or compare_enclosure(lo, hi) != "undecided"

    e = expected_ratio(street, reading=params.reading, unit=params.unit, tol=Q(1, 10**9),
                       max_moves=params.max_moves, stop=decided, arrival=params.arrival)
    return Decision(e.verdict(), expectation=e)


register("rand-ratio-5.33", rand_ratio_decider)


# -- cross-checks ------------------------------------------------------------------------------


@dataclass(frozen=True)
class MonteCarlo:
    """A Monte Carlo estimate of ``E[R]`` (a cross-check, never the answer): the sample mean and
    a two-sided CLT interval at confidence ``1 - alpha`` (``z`` standard deviations), all exact
    rationals but the interval's half width, rounded up to a rational."""

    samples: int
    mean: Any
    lo: Any
    hi: Any
    z: Any
    failed: int

    def overlaps(self, lo: Any, hi: Any | None) -> bool:
        return self.lo <= (hi if hi is not None else self.hi) and lo <= self.hi


def monte_carlo(street: Street, /, *, samples: int = 64, seed: int = 0, reading: str = "oracle",
                unit: Any = 1, z: Any = None, max_moves: int = 200,
                arrival: str = "rules") -> MonteCarlo:
    """Walk ``samples`` independent draws of the policy's own seeded law (``FunnelStrategy``
    with seeds ``seed, seed+1, ...``: factor ``2^eps`` and coin per funnel) with the ordinary
    simulator and return the mean with a CLT interval (``z = 3.29``: 99.9 %).  Each ratio is
    exact; the mean uses 2^-60-enclosures of them (that error is added to the interval)."""
    from ..numbers.algebraic import enclosure

    if samples < 2:
        raise InputError("samples must be at least 2", field="samples")
    vals: list[Any] = []
    failed = 0
    for k in range(samples):
        w = walk_for(street, WalkParams(strategy="randomized", reading=reading, unit=unit,
                                        seed=seed + k, max_moves=max_moves,
                                        arrival=arrival))  # type: ignore[arg-type]
        if not w.reached:
            failed += 1
            continue
        lo, hi = enclosure(w.ratio, 60)
        vals.append((lo + hi) / 2)
    if len(vals) < 2:
        raise UndecidedError(f"only {len(vals)} of {samples} Monte Carlo walks reached t")
    n = len(vals)
    mean = sum(vals, Q(0)) / n
    var = sum(((v - mean) ** 2 for v in vals), Q(0)) / (n - 1)
    z = Q(329, 100) if z is None else Q(z)
    half = _sqrt_up(var / n) * z + Q(1, 1 << 59)
    return MonteCarlo(n, mean, mean - half, mean + half, z, failed)


def _sqrt_up(q: Any) -> Any:
    """A rational ``>= sqrt(q)`` within ``2^-40`` relative."""
    q = Q(q)
    if q <= 0:
        return Q(0)
    scale = 1 << 80
    return Q(math.isqrt(int(q * scale * scale)) + 1, scale)


def line_search_ratio(r: Any = 2, /) -> Any:
    """Kao, Reif and Tate's randomized ratio for search on a line, ``1 + (1 + r)/ln r``, as an
    arb ball (``r = 2``: the paper's ``5.33``)."""
    with flint.ctx.workprec(PREC):
        rr = _arb(r)
        return 1 + (1 + rr) / rr.log()


# -- drawing data ------------------------------------------------------------------------------


def curve_points(e: Expectation, /, per_piece: int = 6) -> dict[int, list[tuple[float, float]]]:
    """For drawing only (floats): ``(eps, ratio)`` points of the first funnel's pieces, per
    coin ``X_1``; later funnels (if any) at their pieces' centres."""
    out: dict[int, list[tuple[float, float]]] = {0: [], 1: []}
    for p in e.pieces:
        if p.box.depth == 0:
            if p.exact is not None or p.ratio_lo is not None:
                v = float(p.ratio_lo)
                for x in (0, 1):
                    out[x] += [(0.0, v), (1.0, v)]
            continue
        a, b = float(p.box.lo[0]), float(p.box.hi[0])
        coin = p.box.coins[0]
        if p.curve is not None and p.box.depth == 1 and p.curve[1]:
            c, coeffs = p.curve
            for i in range(per_piece + 1):
                m = a + (b - a) * i / per_piece
                out[coin].append((math.log2(m), sum(cf * (m - c) ** k
                                                    for k, cf in enumerate(coeffs))))
        elif p.ratio_lo is not None:
            mid = (float(p.ratio_lo) + float(p.ratio_hi)) / 2
            out[coin].append((math.log2((a + b) / 2), mid))
    for x in out:
        out[x].sort()
    return out
