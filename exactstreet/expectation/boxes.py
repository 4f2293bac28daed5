"""Boxes of the draw space (eps per funnel, coin per funnel), the pieces of the subdivision, the
certified :class:`Expectation` with its verdict, and its curve for drawing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import flint

from ..claims.verdicts import RANDOMIZED_BOUND_TEXT, Verdict
from ..errors import InputError
from ..numbers.algebraic.real import to_decimal
from ..numbers.rational import Q
from ..streets.street import Street
from .enclosures import (
    PREC,
    ball_lower,
    ball_upper,
    compare_enclosure,
    decimal_down,
    decimal_up,
    json_field,
    q_field,
    q_text,
    randomized_bound_ball,
    real_from_json,
    to_arb,
)

__all__ = [
    "Box",
    "Cut",
    "Expectation",
    "Piece",
    "refinable",
]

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
        return {"k": self.k, "side": self.s, "isolation": [q_text(self.alpha), q_text(self.beta)],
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
        k = json_field(obj, "k", where, int)
        s = json_field(obj, "side", where, int)
        iso = json_field(obj, "isolation", where, list)
        if k < 0 or s not in (-1, 1) or len(iso) != 2:
            raise InputError(f"{where}: bad k, side or isolation", field="cut")
        alpha, beta = (q_field(v, "isolation", where) for v in iso)
        if alpha > beta:
            raise InputError(f"{where}: isolation is not an interval", field="isolation")
        pivot = obj.get("pivot", "")
        # required: before session 6 the pivot was given the side's own sign, which is wrong for
        # a decreasing pivot, so a journal without this key is not reused
        ps = json_field(obj, "pivot_sign", where, int)
        if ps not in (-1, 1):
            raise InputError(f"{where}: pivot_sign must be -1 or 1", field="pivot_sign")
        mu = None
        if obj.get("mu") is not None:
            mu = real_from_json(obj["mu"], f"{where}.mu")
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
    #: Funnels drawn before the box's own, each fixed to one exact draw ``(coin, m)``: the
    #: box is a box of the conditional law given them (the renewal's sub-expectation,
    #: docs/expect.md section 10); they carry no probability and no parameter.
    pinned: tuple[tuple[int, Any], ...] = ()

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
                lo_m, hi_m = ((to_arb(y) / to_arb(x)).log() for x, y in ends)
                out *= lo_m.union(hi_m) / flint.arb(2).log()
                continue
            out *= (to_arb(b) / to_arb(a)).log() / flint.arb(2).log()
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
        return Box(self.coins + (coin,), self.lo + (Q(lo),), self.hi + (Q(hi),), self.cut,
                   self.pinned)

    def width(self) -> Any:
        return max((self.hi[k] - self.lo[k] for k in range(self.depth)), default=Q(0))

    def to_json(self) -> dict[str, Any]:
        out = {"coins": list(self.coins),
               "m": [[q_text(a), q_text(b)] for a, b in zip(self.lo, self.hi, strict=True)]}
        if self.cut is not None:
            out["cut"] = self.cut.to_json()
        if self.pinned:
            out["pinned"] = [[c, q_text(m)] for c, m in self.pinned]
        return out

    @classmethod
    def from_json(cls, obj: Any, *, where: str = "box") -> Box:
        """The box of :meth:`to_json` (with its :class:`Cut`, :meth:`Cut.from_json`): coins 0
        or 1, exact ``m`` intervals with ``1 <= lo < hi <= 2``.  InputError naming the key."""
        coins = json_field(obj, "coins", where, list)
        ms = json_field(obj, "m", where, list)
        if len(coins) != len(ms) or any(c not in (0, 1) or isinstance(c, bool) for c in coins):
            raise InputError(f"{where}: coins must be 0/1, one per m interval", field="coins")
        lo, hi = [], []
        for pair in ms:
            if not isinstance(pair, list) or len(pair) != 2:
                raise InputError(f"{where}: each m must be [lo, hi]", field="m")
            a, b = (q_field(v, "m", where) for v in pair)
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
        pinned = []
        for pair in obj.get("pinned", []) if isinstance(obj.get("pinned", []), list) else [None]:
            if not (isinstance(pair, list) and len(pair) == 2 and pair[0] in (0, 1)
                    and not isinstance(pair[0], bool)):
                raise InputError(f"{where}: each pinned draw must be [coin, m]", field="pinned")
            m = q_field(pair[1], "pinned", where)
            if not (1 <= m <= 2):
                raise InputError(f"{where}: pinned m {m} is not inside [1, 2]", field="pinned")
            pinned.append((int(pair[0]), m))
        return cls(tuple(int(c) for c in coins), tuple(lo), tuple(hi), cut, tuple(pinned))


@dataclass
class Piece:
    """One box of the final subdivision and its proved contribution ``[lo, hi]`` to
    ``E[R]`` (exact dyadic rationals; ``hi = None``: unbounded)."""

    box: Box
    #: ``"exact"`` (no funnel: one walk for all draws), ``"taylor"`` (decided walk, integrated),
    #: ``"transition"`` (one side of a transition box, integrated on its rational part plus
    #: its sliver, docs/expect.md section 5), ``"forked"`` (bounded over its fork branches) or
    #: ``"undecided"``.
    #: ``"renewal"``: a box whose walk enters the next funnel in a state free of its
    #: parameters: the integral of the ratio walked so far plus the box's probability times
    #: the state's expected rest (docs/expect.md section 10).
    kind: Literal["exact", "taylor", "transition", "forked", "undecided", "renewal"]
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
        """A piece as a checkpoint stores it (``expectation.runs._piece_to_journal``): the box,
        kind, exact ``lo``/``hi`` and ratio range, runs, detail, the drawing curve (floats) and the
        exact ratio of a piece without funnel.  The proved figures are read back exactly, so
        the piece means what it meant.  InputError naming the key if malformed."""
        def q(key: str) -> Any:
            v = json_field(obj, key, where)
            return None if v is None else q_field(v, key, where)

        kind = json_field(obj, "kind", where, str)
        if kind not in ("exact", "taylor", "transition", "forked", "undecided", "renewal"):
            raise InputError(f"{where}: unknown kind {kind!r}", field="kind")
        box = Box.from_json(json_field(obj, "box", where), where=f"{where}.box")
        lo = q_field(json_field(obj, "lo", where), "lo", where)
        hi = q("hi")
        if hi is not None and hi < lo:
            raise InputError(f"{where}: hi < lo", field="hi")
        curve = obj.get("curve")
        if curve is not None:
            if not (isinstance(curve, list) and len(curve) == 2 and isinstance(curve[1], list)):
                raise InputError(f"{where}: bad curve", field="curve")
            curve = (float(curve[0]), [float(c) for c in curve[1]])
        exact = obj.get("exact")
        exact = None if exact is None else real_from_json(exact, f"{where}.exact")
        runs = json_field(obj, "runs", where, int)
        detail = json_field(obj, "detail", where, str)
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
                    p.box.depth and p.box.width() < Q(1, 1 << INITIAL_LEVEL)):
                total += p.box.probability()
        return ball_upper(total)

    def forked_mass(self) -> Any:
        total = flint.arb(0)
        for p in self.pieces:
            if p.kind in ("forked", "undecided"):
                total += p.box.probability()
        return ball_upper(total)

    def transition_mass(self) -> Any:
        """Probability (upper bound) of the one-sided boxes of transitions (section 5)."""
        total = flint.arb(0)
        for p in self.pieces:
            if p.box.cut is not None:
                total += p.box.probability()
        return ball_upper(total)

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
        return ball_upper(total)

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
            "reading": self.reading, "unit": q_text(self.unit),
            "shortest_length": to_decimal(self.shortest_length, 20),
            "enclosure": [q_text(self.lo), None if self.hi is None else q_text(self.hi)],
            "pieces": [{**p.box.to_json(), "kind": p.kind, "lo": q_text(p.lo),
                        "hi": None if p.hi is None else q_text(p.hi),
                        **({"detail": p.detail} if p.detail else {})} for p in self.pieces],
        }


def refinable(p: Piece) -> bool:
    """Whether halving ``p``'s box can narrow it: a box of some funnel, wider than ``2^-60``,
    not a one-sided box whose widest factor is its cut factor (never halved)."""
    b = p.box
    return not (b.depth == 0 or b.width() <= Q(1, 1 << 60) or (
        b.cut is not None and b.widest() == b.cut.k))


INITIAL_LEVEL = 3
#: Widths at which a box whose undecided sign is a proved transition tries its one-sided walks
#: before the fork width (each try costs up to three walks).
EARLY_TRANSITION_WIDTHS = frozenset(Q(1, 1 << k) for k in (6, 10, 14, 18, 22, 26))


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
            room = (randomized_bound_ball() - to_arb(e.bounded_hi())) / to_arb(mass)
        figures["unbounded_mass"] = decimal_up(mass, 15)
        figures["bounded_part_hi"] = decimal_up(e.bounded_hi(), 15)
        if room > 0:
            figures["holds_unless_sup_ratio_above"] = decimal_down(ball_lower(room), 3)
        detail = (f"E[ratio] >= {figures['enclosure_lo']}; no proved upper end ({e.undecided})"
                  + (f"; it is below {RANDOMIZED_BOUND_TEXT} unless the ratio exceeds "
                     f"{figures['holds_unless_sup_ratio_above']} there"
                     if "holds_unless_sup_ratio_above" in figures else ""))
    else:
        detail = f"E[ratio] in {enc} straddles {RANDOMIZED_BOUND_TEXT}" + (
            f" ({e.undecided})" if e.undecided else "")
    return Verdict(claim, status, detail, figures)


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
