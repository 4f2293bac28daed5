"""The checker's certified expectation (``rand-ratio-5.33``): the tiling of the draw space, box
probabilities, each piece's walk over its box, and the enclosure of E[R] (standard library
only).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from .fields import DECIMAL_TOLERANCE, EXPECTATION_CLAIM, check_within, get_field
from .geometry import Poly, check_events
from .numbers import (
    BOX_PRECISION,
    MAX_PRECISION,
    CheckUndecided,
    Fail,
    NeedMore,
    SplitBox,
    box_cap,
    div,
    interval_over,
    ln2_enclosure,
    mul,
    parse_rational,
    round_down,
    round_up,
    sign,
    sub,
    var,
)
from .walk import (
    RANDOMIZED_BOUND_TEXT,
    RebuiltWalk,
    arrival_checks,
    build_path,
    check_arrival_param,
    check_shortest,
    exact_sum,
    stage_length,
    stage_records,
)

__all__ = [
    "box_probability",
    "ln_enclosure",
]

# -- the certified expectation (rand-ratio-5.33) --------------------------------------------

#: Halvings of a piece's box when a sign of its walk stays undecided over a sub-box.
MAX_BOX_SPLITS = 12
#: Evaluations of the ratio over sub-boxes that the verdict's refinement may spend.
REFINE_BUDGET = 4000
#: Bits of the checker's enclosures of box probabilities and of ``ln 2``.
PROB_BITS = 80
#: Precision (bits) of the ratio's interval over a sub-box.
RATIO_PRECISION = 96


def ln_enclosure(x: Fraction, bits: int) -> tuple[Fraction, Fraction]:
    """``ln x`` for a rational ``x >= 1``, in an interval of width at most ``2^-bits``:
    ``ln x = 2 sum_{i >= 0} z^(2i+1)/(2i+1)`` with ``z = (x-1)/(x+1)`` in ``[0, 1)``, the tail
    after ``N`` terms at most ``2 z^(2N+1) / ((2N+1)(1 - z^2))`` (a geometric bound).

    >>> lo, hi = ln_enclosure(Fraction(2), 40)
    >>> float(lo) <= 0.6931471805599453 <= float(hi)
    True
    """
    if x < 1:
        raise ValueError("ln_enclosure needs x >= 1")
    z = (x - 1) / (x + 1)
    z2 = z * z
    eps = Fraction(1, 1 << (bits + 2))
    s, term, i = Fraction(0), z, 0
    while True:
        s += term / (2 * i + 1)
        term *= z2
        i += 1
        tail = 2 * term / ((2 * i + 1) * (1 - z2))
        if tail <= eps:
            break
    g = bits + 8
    return round_down(2 * s, g), round_up(2 * s + tail, g)


def box_probability(coins: tuple[int, ...], box: list[tuple[Fraction, Fraction]],
                    bits: int = PROB_BITS) -> tuple[Fraction, Fraction]:
    """``P(box) = 2^-j prod_k log2(hi_k / lo_k)``: the coins are fair, and ``m = 2^eps`` with
    ``eps ~ U[0, 1)`` has ``P(a <= m <= b) = log2(b/a)``; an interval of its own."""
    l0, l1 = ln2_enclosure(bits)
    lo = hi = Fraction(1, 1 << len(coins))
    for a, b in box:
        r0, r1 = ln_enclosure(b / a, bits)
        lo, hi = lo * r0 / l1, hi * r1 / l0
    return lo, hi


def _parse_box(raw: Any, where: str) -> tuple[tuple[int, ...], list[tuple[Fraction, Fraction]]]:
    coins = get_field(raw, "coins", where, list)
    ms = get_field(raw, "m", where, list)
    if len(coins) != len(ms):
        raise Fail(where, f"{len(coins)} coins for {len(ms)} step-factor intervals")
    out: list[tuple[Fraction, Fraction]] = []
    for k, c in enumerate(coins):
        if c not in (0, 1) or isinstance(c, bool):
            raise Fail(f"{where}.coins[{k}]", "a coin is 0 or 1")
    for k, iv in enumerate(ms):
        if not isinstance(iv, list) or len(iv) != 2:
            raise Fail(f"{where}.m[{k}]", "expected [lo, hi]")
        a = parse_rational(iv[0], f"{where}.m[{k}][0]")
        b = parse_rational(iv[1], f"{where}.m[{k}][1]")
        if not 1 <= a < b <= 2:
            raise Fail(f"{where}.m[{k}]", "a step-factor interval is [lo, hi] with "
                                          "1 <= lo < hi <= 2")
        out.append((a, b))
    return tuple(coins), out


def _check_tiling(boxes: list[tuple[tuple[int, ...], list[tuple[Fraction, Fraction]]]],
                  where: str) -> None:
    """The boxes tile the probability space: coins ``x`` step factors ``[1, 2)`` per funnel,
    nested (a box of depth ``j`` is the cylinder of the draws whose first ``j`` coins and
    factors it fixes).  Proved as: pairwise disjoint interiors, and uniform measure (coin 1/2,
    ``m`` uniform on ``[1, 2]``) summing to exactly 1 — so the union misses a null set of the
    uniform measure, hence of the true law (its density ``1/(m ln 2)`` is bounded)."""
    total = Fraction(0)
    for coins, box in boxes:
        mu = Fraction(1, 1 << len(coins))
        for a, b in box:
            mu *= b - a
        total += mu
    if total != 1:
        raise Fail(where, f"the boxes do not tile the probability space: their uniform "
                          f"measure sums to {total}, not 1")
    order = sorted((k for k in range(len(boxes)) if boxes[k][0]),
                   key=lambda k: (boxes[k][0][0], boxes[k][1][0][0]))
    for x, i in enumerate(order):
        ci, bi = boxes[i]
        for j in order[x + 1:]:
            cj, bj = boxes[j]
            if cj[0] != ci[0] or bj[0][0] >= bi[0][1]:
                break
            if all(ci[k] == cj[k] and max(bi[k][0], bj[k][0]) < min(bi[k][1], bj[k][1])
                   for k in range(min(len(ci), len(cj)))):
                raise Fail(where, f"the boxes do not tile the probability space: boxes {i} "
                                  f"and {j} overlap")


def _piece_stages(moves: list[Any], coins: tuple[int, ...], where: str
                  ) -> list[tuple[int, int, int] | None]:
    """Per move: ``(funnel k, stage i, first segment of the stage)``, or ``None`` outside a
    funnel stage.  Checked against the strategy's rules (consistency of the stated facts):
    funnels start in order, each at stage 1; stage ``i + 1`` directly follows stage ``i``; a
    resumed stage continues the previous move's stage; odd stages head for the side the
    funnel's coin names (``X = 1``: ``g_r``), even stages for the other; the walk starts as
    many funnels as the box draws."""
    def first(k: int, w: str) -> tuple[str, str]:
        if not 0 <= k < len(coins):
            raise Fail(f"{w}.stage.funnel", f"funnel {k}, but the box draws {len(coins)} "
                                            "funnel(s)")
        return ("right" if coins[k] == 1 else "left"), f"coin X = {coins[k]}"

    out, funnels = stage_records(moves, first, where)
    if funnels != len(coins):
        raise Fail(f"{where}.moves", f"the walk starts {funnels} funnel(s), the box draws "
                                     f"{len(coins)}")
    return out


class _BoxMode:
    """Signs of box-dependent expressions stop at :data:`BOX_PRECISION` bits (then
    :class:`SplitBox`)."""

    def __enter__(self) -> None:
        self.saved = box_cap[0]
        box_cap[0] = BOX_PRECISION

    def __exit__(self, *exc: Any) -> None:
        box_cap[0] = self.saved


def _piece_over(P: Poly, s: int, t: int, walk: Any, stages: list[Any],
                box: list[tuple[Fraction, Fraction]], unit: Fraction, S: Any,
                where: str) -> tuple[RebuiltWalk, Any]:
    """The piece's walk rebuilt over ``box``: every path vertex an interval enclosure for all
    step factors of the box, every fact of the constructions (step shorter than the distance
    to its vertex, crossing strictly inside the motion and on its critical segment, segment
    inside the polygon, event on its line and the line critical) decided for the whole box;
    each metric step is its stage's length ``a_i u m_k`` minus the stage's earlier segments,
    and a stage move that stops early (a vertex, an event) walked less than that.  Returns
    the walk and ``R = L/S`` as an expression in the box's variables."""
    vs = [var(k, a, b) for k, (a, b) in enumerate(box)]
    moves = get_field(walk, "moves", where, list)
    if len(stages) != len(moves):  # pragma: no cover - parsed from the same list
        raise Fail(f"{where}.moves", "stage records do not match the moves")

    def left(mi: int, seg_len: list[Any]) -> Any:
        st = stages[mi]
        assert st is not None
        k, i, start = st
        return sub(mul(stage_length(i) * unit, vs[k]), exact_sum(seg_len[start:mi]))

    def step_length(i: int, node: Any, seg_len: list[Any], w: str) -> Any:
        if i - 1 >= len(stages) or stages[i - 1] is None:
            raise Fail(w, "a metric step outside a funnel stage (its move has no stage)")
        return left(i - 1, seg_len)

    W = build_path(P, s, t, walk, where, step_length, approx=False)
    check_events(P, t, W, moves, where)
    for mi, st in enumerate(stages):
        node = walk["path"][mi + 1]
        if st is not None and node.get("at") != "step":
            if sign(left(mi, W.seg_len) - W.seg_len[mi],
                    f"the stage left at {where}.path[{mi + 1}]") <= 0:
                raise Fail(f"{where}.path[{mi + 1}]", "the move walks past the end of its "
                                                      "funnel stage")
    if not W.reached:
        raise Fail(f"{where}.path", "the piece's walk does not end at t")
    return W, div(exact_sum(W.seg_len), S)


def _piece_leaves(P: Poly, s: int, t: int, walk: Any, stages: list[Any],
                  box: list[tuple[Fraction, Fraction]], unit: Fraction, S: Any, where: str,
                  depth: int = 0) -> list[tuple[list[tuple[Fraction, Fraction]], RebuiltWalk, Any]]:
    """:func:`_piece_over` on ``box``, halving it (widest factor first) where a sign stays
    undecided over it; the facts then hold on every half, hence on the box."""
    try:
        W, R = _piece_over(P, s, t, walk, stages, box, unit, S, where)
        return [(box, W, R)]
    except SplitBox as exc:
        if depth >= MAX_BOX_SPLITS:
            raise Fail(where, f"{exc}: undecided over sub-boxes {MAX_BOX_SPLITS} halvings "
                              "deep") from None
        lo_half, hi_half = _halves(box)
        return (_piece_leaves(P, s, t, walk, stages, lo_half, unit, S, where, depth + 1)
                + _piece_leaves(P, s, t, walk, stages, hi_half, unit, S, where, depth + 1))


def _halves(box: list[tuple[Fraction, Fraction]]
            ) -> tuple[list[tuple[Fraction, Fraction]], list[tuple[Fraction, Fraction]]]:
    k = max(range(len(box)), key=lambda j: (box[j][1] - box[j][0], -j))
    a, b = box[k]
    mid = (a + b) / 2
    return box[:k] + [(a, mid)] + box[k + 1:], box[:k] + [(mid, b)] + box[k + 1:]


def _env(box: list[tuple[Fraction, Fraction]]) -> dict[int, tuple[Fraction, Fraction]]:
    return dict(enumerate(box))


def _range_over(x: Any, box: list[tuple[Fraction, Fraction]], what: str
                ) -> tuple[Fraction, Fraction]:
    p = RATIO_PRECISION
    while p <= MAX_PRECISION:
        try:
            return interval_over(x, _env(box), p)
        except NeedMore:
            p *= 2
    raise CheckUndecided(f"no interval of {what} over the box")


def _close_at(x: Any, centre: list[tuple[Fraction, Fraction]], text: Any, where: str,
              what: str) -> None:
    """A stated decimal (``approx``) within :data:`DECIMAL_TOLERANCE` of ``x`` at the box
    centre (an interval of width ``< 2^-44`` there)."""
    d = parse_rational(text, where)
    p = 64
    while p <= MAX_PRECISION:
        try:
            lo, hi = interval_over(x, _env(centre), p)
        except NeedMore:
            p *= 2
            continue
        if hi - lo <= Fraction(1, 1 << 44):
            if not (d - DECIMAL_TOLERANCE <= lo and hi <= d + DECIMAL_TOLERANCE):
                raise Fail(where, f"the stated {what} {text} disagrees with the construction "
                                  "at the box centre")
            return
        p *= 2
    raise CheckUndecided(f"no enclosure of the {what} at {where}")


def _meets(lo: Fraction, hi: Fraction | None, lo2: Fraction, hi2: Fraction | None) -> bool:
    return (hi is None or lo2 <= hi) and (hi2 is None or lo <= hi2)


def _show(x: Fraction | None) -> str:
    return "inf" if x is None else f"{float(x):.12g}"


def expectation_verdict(P: Poly, s: int, t: int, entry: Any, where: str,
                        verdict: Any, out: list[Any] | None = None) -> str:
    """Claim ``rand-ratio-5.33`` from its certified expectation (docs/certificates.md,
    "The certified expectation"): the tiling, each box's probability, each piece's walk
    rebuilt over its box, the checker's own enclosure ``[lo', hi']`` of ``E[R]`` (refined over
    sub-boxes until it decides, within :data:`REFINE_BUDGET`) and the verdict against its own
    enclosure of ``1 + 3/ln 2``."""
    ex = get_field(entry, "expectation", where, dict)
    w0 = f"{where}.expectation"
    arrival = check_arrival_param(EXPECTATION_CLAIM, get_field(entry, "params", where, dict),
                                  f"{where}.params") or "rules"
    unit = parse_rational(get_field(ex, "unit", w0), f"{w0}.unit")
    if unit <= 0:
        raise Fail(f"{w0}.unit", "the step unit must be positive")
    pu = get_field(entry, "params", where, dict).get("unit")
    if pu is not None and (parse_rational(str(pu), f"{where}.params.unit") != unit):
        raise Fail(f"{w0}.unit", f"differs from params.unit {pu!r}")
    raw = get_field(ex, "pieces", w0, list)
    if not raw:
        raise Fail(f"{w0}.pieces", "no pieces")
    # 1. the tiling and the stated sums (exact)
    boxes = [_parse_box(p, f"{w0}.pieces[{k}]") for k, p in enumerate(raw)]
    _check_tiling(boxes, f"{w0}.pieces")
    stated: list[tuple[Fraction, Fraction | None]] = []
    for k, p in enumerate(raw):
        w = f"{w0}.pieces[{k}]"
        lo = parse_rational(get_field(p, "lo", w), f"{w}.lo")
        hi_raw = get_field(p, "hi", w)
        hi = None if hi_raw is None else parse_rational(hi_raw, f"{w}.hi")
        if lo < 0 or (hi is not None and hi < lo):
            raise Fail(w, "the stated contribution [lo, hi] is not an interval of [0, inf)")
        stated.append((lo, hi))
    enc = get_field(ex, "enclosure", w0, list)
    if len(enc) != 2:
        raise Fail(f"{w0}.enclosure", "expected [lo, hi]")
    e_lo = parse_rational(enc[0], f"{w0}.enclosure[0]")
    e_hi = None if enc[1] is None else parse_rational(enc[1], f"{w0}.enclosure[1]")
    sum_lo = sum((a for a, _ in stated), Fraction(0))
    sum_hi = None if any(b is None for _, b in stated) else sum(
        (b for _, b in stated if b is not None), Fraction(0))
    if e_lo != sum_lo or e_hi != sum_hi:
        raise Fail(f"{w0}.enclosure", "is not the sum of the pieces' stated contributions")
    # 2. probabilities (the checker's own logarithms)
    probs = []
    for k, (coins, box) in enumerate(boxes):
        w = f"{w0}.pieces[{k}]"
        pr = box_probability(coins, box)
        st = get_field(raw[k], "probability", w, list)
        if len(st) != 2:
            raise Fail(f"{w}.probability", "expected [lo, hi]")
        s0 = parse_rational(st[0], f"{w}.probability[0]")
        s1 = parse_rational(st[1], f"{w}.probability[1]")
        if not (s0 <= pr[1] and pr[0] <= s1):
            raise Fail(f"{w}.probability", f"the stated probability [{_show(s0)}, "
                                           f"{_show(s1)}] disagrees with the checker's "
                                           f"[{_show(pr[0])}, {_show(pr[1])}]")
        probs.append(pr)
    # the shortest path, once for every piece
    S = check_shortest(P, s, t, get_field(ex, "shortest", w0), f"{w0}.shortest")
    check_within(S, get_field(ex["shortest"], "length", f"{w0}.shortest"), f"{w0}.shortest.length",
                 "shortest path length")
    # 3. every piece's walk over its box; the ratio's range over its (sub-)boxes
    #: leaves: (piece, sub-box, R, [P lo, P hi], [R lo, R hi])
    leaves: list[tuple[int, list[tuple[Fraction, Fraction]], Any, tuple[Fraction, Fraction],
                       tuple[Fraction, Fraction]]] = []
    open_mass: dict[int, Fraction] = {}
    for k, p in enumerate(raw):
        w = f"{w0}.pieces[{k}]"
        coins, box = boxes[k]
        kind = get_field(p, "kind", w, str)
        if kind not in ("exact", "taylor", "forked", "undecided"):
            raise Fail(f"{w}.kind", f"unknown kind {kind!r}")
        if (kind == "exact" and coins) or (kind in ("taylor", "forked") and not coins):
            raise Fail(f"{w}.kind", "an exact piece is the one box of a walk with no funnel, "
                                    "a taylor or forked piece draws a funnel")
        walk = p.get("walk")
        if kind in ("forked", "undecided"):
            if walk is not None:
                raise Fail(f"{w}.walk", f"a {kind} piece has no single walk")
            # R >= 1 on any box: the robot's path runs from s to t, at least the shortest path
            open_mass[k] = probs[k][0]
            continue
        if not isinstance(walk, dict):
            raise Fail(f"{w}.walk", f"a {kind} piece needs its walk")
        wk = f"{w}.walk"
        moves = get_field(walk, "moves", wk, list)
        stages = _piece_stages(moves, coins, wk)
        with _BoxMode():
            try:
                got = _piece_leaves(P, s, t, walk, stages, box, unit, S, wk)
            except ZeroDivisionError:
                raise Fail(wk, "division by zero") from None
            resumed = [None if st is None else bool(m["stage"]["resume"])
                       for st, m in zip(stages, moves, strict=True)]
            arrival_checks(P, got[0][1].pts, moves, arrival, resumed, wk)
        centre = [((a + b) / 2, (a + b) / 2) for a, b in box]
        home = next(lf for lf in got
                    if all(a <= c[0] <= b for (a, b), c in zip(lf[0], centre, strict=True)))
        for i, node in enumerate(walk["path"]):
            if isinstance(node, dict) and "approx" in node:
                ap = node["approx"]
                if not isinstance(ap, list) or len(ap) != 2:
                    raise Fail(f"{wk}.path[{i}].approx", "expected [x, y]")
                pt = home[1].pts[i]
                for c, val in enumerate((pt.x, pt.y)):
                    _close_at(val, centre, ap[c], f"{wk}.path[{i}].approx[{c}]", "coordinate")
        for sub_box, _W, R in got:
            pr = probs[k] if len(got) == 1 else box_probability(coins, sub_box)
            leaves.append((k, sub_box, R, pr, _range_over(R, sub_box, "the ratio")))
        ratio = p.get("ratio")
        if ratio is not None:
            r_lo = min(lf[4][0] for lf in leaves if lf[0] == k)
            r_hi = max(lf[4][1] for lf in leaves if lf[0] == k)
            if not (isinstance(ratio, list) and len(ratio) == 2):
                raise Fail(f"{w}.ratio", "expected [lo, hi]")
            a = parse_rational(ratio[0], f"{w}.ratio[0]")
            b = parse_rational(ratio[1], f"{w}.ratio[1]")
            if not (a <= r_hi and r_lo <= b):
                raise Fail(f"{w}.ratio", f"the stated ratio range [{_show(a)}, {_show(b)}] "
                                         f"misses the checker's [{_show(r_lo)}, "
                                         f"{_show(r_hi)}]")
    # 4. the enclosure of E[R], refined where it is widest until the verdict is decided
    l0, l1 = ln2_enclosure(PROB_BITS)
    c_lo, c_hi = 1 + 3 / l1, 1 + 3 / l0

    def contrib(leaf: Any) -> tuple[Fraction, Fraction]:
        (p0, p1), (r0, r1) = leaf[3], leaf[4]
        return p0 * max(r0, Fraction(1)), p1 * r1

    parts = [contrib(lf) for lf in leaves]
    budget = REFINE_BUDGET

    def ends() -> tuple[Fraction, Fraction | None]:
        lo = sum((a for a, _ in parts), Fraction(0)) + sum(open_mass.values(), Fraction(0))
        hi = None if open_mass else sum((b for _, b in parts), Fraction(0))
        return lo, hi

    lo_, hi_ = ends()
    while not (lo_ > c_hi or (hi_ is not None and hi_ < c_lo)) and budget > 0:
        cands = [i for i, lf in enumerate(leaves) if lf[1] and parts[i][1] > parts[i][0]]
        if not cands:
            break
        i = max(cands, key=lambda j: parts[j][1] - parts[j][0])
        k, box, R, _pr, _rr = leaves[i]
        coins = boxes[k][0]
        halves = _halves(box)
        new = [(k, h, R, box_probability(coins, h), _range_over(R, h, "the ratio"))
               for h in halves]
        budget -= 2
        leaves[i] = new[0]
        parts[i] = contrib(new[0])
        leaves.append(new[1])
        parts.append(contrib(new[1]))
        lo_, hi_ = ends()
    # 5. consistency: each stated contribution, and the stated enclosure, meet the checker's
    for k in range(len(raw)):
        if k in open_mass:
            mine: tuple[Fraction, Fraction | None] = (open_mass[k], None)
        else:
            mine = (sum((parts[i][0] for i, lf in enumerate(leaves) if lf[0] == k), Fraction(0)),
                    sum((parts[i][1] for i, lf in enumerate(leaves) if lf[0] == k), Fraction(0)))
        if not _meets(*stated[k], *mine):
            raise Fail(f"{w0}.pieces[{k}].lo", f"the stated contribution [{_show(stated[k][0])}, "
                                              f"{_show(stated[k][1])}] does not meet the "
                                              f"checker's [{_show(mine[0])}, "
                                              f"{_show(mine[1])}]")
    if not _meets(e_lo, e_hi, lo_, hi_):
        raise Fail(f"{w0}.enclosure", f"the stated enclosure [{_show(e_lo)}, {_show(e_hi)}] "
                                      f"does not meet the checker's [{_show(lo_)}, "
                                      f"{_show(hi_)}]")
    figures = verdict.get("figures", {}) if isinstance(verdict, dict) else {}
    if not isinstance(figures, dict):
        raise Fail(f"{where}.verdict.figures", "expected an object")
    if "bound" in figures and figures["bound"] != RANDOMIZED_BOUND_TEXT:
        raise Fail(f"{where}.verdict.figures.bound",
                   f"the bound of rand-ratio-5.33 is {RANDOMIZED_BOUND_TEXT!r}")
    if "pieces" in figures and figures["pieces"] != str(len(raw)):
        raise Fail(f"{where}.verdict.figures.pieces", f"the certificate has {len(raw)} pieces")
    for key, end, down in (("enclosure_lo", e_lo, True), ("enclosure_hi", e_hi, False)):
        if key not in figures:
            continue
        if end is None:
            if figures[key] != "inf":
                raise Fail(f"{where}.verdict.figures.{key}", "the enclosure has no upper end")
            continue
        d = parse_rational(figures[key], f"{where}.verdict.figures.{key}")
        if (d > end if down else d < end) or abs(d - end) > DECIMAL_TOLERANCE:
            raise Fail(f"{where}.verdict.figures.{key}", f"the stated {key} {figures[key]} "
                                                         "is not the enclosure's end rounded "
                                                         "outward")
    if out is not None:
        out.append((lo_, hi_, len(leaves)))
    if lo_ > c_hi:
        return "refuted"
    if hi_ is not None and hi_ < c_lo:
        return "holds"
    status = verdict.get("status") if isinstance(verdict, dict) else None
    if status in ("holds", "refuted"):
        raise Fail(f"{where}.verdict.status",
                   f"stated {status}, but the checker's enclosure [{_show(lo_)}, "
                   f"{_show(hi_)}] of E[R] does not decide it against 1 + 3/ln 2 (cannot "
                   "confirm)")
    return "undecided"
