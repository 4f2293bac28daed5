"""The checker's walk: the path rebuilt from the stage records, the shortest path, the walk
parameters, and each walk claim's verdict re-derived (standard library only).
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from .fields import check_within, decimal_close, get_field, index_field, point_field
from .geometry import (
    Poly,
    Pt,
    check_events,
    cross_q,
    dist,
    dot_pt,
    known_on,
    orient,
    segment_inside,
)
from .numbers import (
    CheckUndecided,
    Fail,
    SplitBox,
    add,
    compare_randomized_bound,
    div,
    mul,
    parse_rational,
    power_of,
    root,
    sign,
    sub,
)

__all__ = [
    "MAX_STAGE",
    "PARAM_FIELDS",
    "Params",
    "check_params",
    "exact_sum",
    "funnel_draws",
    "seeded_draws",
    "stage_length",
    "two_to",
]

@dataclass
class RebuiltWalk:
    pts: list[Pt]
    seg_len: list[Any]
    reached: bool


def _event_line(moves: list[Any], i: int, node: Any, w: str) -> tuple[Any, Any]:
    """The rational line of the event that a crossing stop names (an event at the stop)."""
    j = get_field(node, "event", w)
    evs = get_field(moves[i - 1], "events", f"{w}: its move", list) if i - 1 < len(moves) else []
    if isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < len(evs):
        raise Fail(f"{w}.event", f"the crossing names event {j!r}, which move {i - 1} does "
                                 "not list")
    ev = evs[j]
    if not isinstance(ev, dict):
        raise Fail(f"{w}.event", "the named event is not an object")
    line = ev.get("line")
    if ev.get("at") != "stop" or not isinstance(line, list) or len(line) != 2:
        raise Fail(f"{w}.event", "the named event has no critical line at the stop")
    a = point_field(line[0], f"{w}: event line[0]")
    b = point_field(line[1], f"{w}: event line[1]")
    if a == b:
        raise Fail(f"{w}.event", "the event's line is a single point")
    return a, b


def build_path(P: Poly, s: int, t: int, walk: Any, where: str, step_length: Any,
               approx: bool = True) -> RebuiltWalk:
    """Re-construct every path vertex from its construction and check every segment.

    ``step_length(i, node, seg_len, w)`` is the length left of the metric step that ends at
    path vertex ``i``, derived from the move's funnel stage and the parameters (no length is
    stated).
    ``approx=False``: the ``approx`` coordinates are compared elsewhere (at a box centre)."""
    raw = get_field(walk, "path", where, list)
    moves = get_field(walk, "moves", where, list)
    if len(moves) != len(raw) - 1:
        raise Fail(f"{where}.moves", f"{len(moves)} moves for {len(raw) - 1} path segments")
    if not raw:
        raise Fail(f"{where}.path", "the path is empty")
    pts: list[Pt] = []
    seg_len: list[Any] = []
    n = P.n
    for i, node in enumerate(raw):
        w = f"{where}.path[{i}]"
        at = get_field(node, "at", w, str)
        if i == 0:
            if at != "vertex" or index_field(get_field(node, "vertex", w), n, f"{w}.vertex") != s:
                raise Fail(w, "the path does not start at s")
            pts.append(P.pts[s])
            continue
        prev = pts[-1]
        if at == "vertex":
            pt = P.pts[index_field(get_field(node, "vertex", w), n, f"{w}.vertex")]
        else:
            v = index_field(get_field(node, "toward", w), n, f"{w}.toward")
            V = P.pts[v]
            if prev.rational and prev.q() == V.q():
                raise Fail(w, "a move toward the vertex the robot stands on")
            lines = [k for k in prev.lines if known_on(V, k)]
            if prev.rational:
                lines.append((prev.q(), V.q()))
            full = dist(prev, V)
            try:
                if at == "step":
                    d = step_length(i, node, seg_len, w)
                    if sign(d, f"the step length at {w}") <= 0:
                        raise Fail(w, "the step length left is not positive")
                    if sign(d - full, f"the step length at {w}") >= 0:
                        raise Fail(w, "the step reaches or passes the vertex (a stop at the "
                                      "vertex is written as the vertex)")
                    f = div(d, full)
                elif at == "cross":
                    a, b = _event_line(moves, i, node, w)
                    A, B = Pt(*a), Pt(*b)
                    e = (b[0] - a[0], b[1] - a[1])
                    wx, wy = V.x - prev.x, V.y - prev.y
                    den = e[0] * wy - e[1] * wx
                    if sign(den, f"the crossing at {w}") == 0:
                        raise Fail(w, "the motion is parallel to the stated line")
                    f = div(e[0] * (a[1] - prev.y) - e[1] * (a[0] - prev.x), den)
                    if sign(f, f"the crossing at {w}") <= 0 or \
                            sign(f - 1, f"the crossing at {w}") >= 0:
                        raise Fail(w, "the crossing is not strictly between the start and "
                                      "the vertex")
                    lines.append((a, b))
                else:
                    raise Fail(f"{w}.at", f"unknown construction {at!r}")
                pt = Pt(prev.x + f * (V.x - prev.x), prev.y + f * (V.y - prev.y), lines,
                        (prev, V))
                if at == "cross":
                    tt = dot_pt(A, B, pt)
                    if sign(tt, f"the crossing at {w}") < 0 or \
                            sign(tt - dot_pt(A, B, B), f"the crossing at {w}") > 0:
                        raise Fail(w, "the crossing is not on the stated critical segment")
            except ZeroDivisionError:
                raise Fail(w, "division by zero") from None
        if approx and "approx" in node:
            ap = node["approx"]
            if not isinstance(ap, list) or len(ap) != 2:
                raise Fail(f"{w}.approx", "expected [x, y]")
            for k, c in enumerate((pt.x, pt.y)):
                decimal_close(c, ap[k], f"{w}.approx[{k}]", "coordinate")
        segment_inside(P, prev, pt, f"{w} (segment from path[{i - 1}])")
        seg_len.append(dist(prev, pt))
        pts.append(pt)
    last = pts[-1]
    reached = last.rational and last.q() == P.v[t]
    return RebuiltWalk(pts, seg_len, reached)


def exact_sum(xs: list[Any]) -> Any:
    # balanced, so intervals stay narrow
    xs = list(xs) or [Fraction(0)]
    while len(xs) > 1:
        xs = [add(xs[i], xs[i + 1]) if i + 1 < len(xs) else xs[i] for i in range(0, len(xs), 2)]
    return xs[0]


def check_shortest(P: Poly, s: int, t: int, raw: Any, where: str) -> Any:
    """The stated shortest path: polygon vertices from ``s`` to ``t``, inside, taut at every
    vertex; returns its length."""
    vs = get_field(raw, "vertices", where, list)
    idx = [index_field(v, P.n, f"{where}.vertices[{i}]") for i, v in enumerate(vs)]
    if len(idx) < 2 or idx[0] != s or idx[-1] != t:
        raise Fail(f"{where}.vertices", "the shortest path must run from s to t")
    for i in range(len(idx) - 1):
        if idx[i] == idx[i + 1]:
            raise Fail(f"{where}.vertices[{i + 1}]", "repeats the previous vertex")
        segment_inside(P, P.pts[idx[i]], P.pts[idx[i + 1]],
                       f"{where}.vertices[{i}..{i + 1}]")
    for i in range(1, len(idx) - 1):
        a, w, b = P.v[idx[i - 1]], P.v[idx[i]], P.v[idx[i + 1]]
        turn = cross_q(a, w, b)
        wa = (a[0] - w[0], a[1] - w[1])
        wb = (b[0] - w[0], b[1] - w[1])
        if turn == 0:
            if wa[0] * wb[0] + wa[1] * wb[1] < 0:
                continue  # straight through w
            raise Fail(f"{where}.vertices[{i}]", "the path turns back")
        # taut: the exterior wedge at w (between its edges) lies in the convex side of the turn
        e1, e2 = P.v[P.succ(idx[i])], P.v[P.pred(idx[i])]

        def in_wedge(x: Any, w: Any = w, wa: Any = wa, wb: Any = wb, turn: Any = turn) -> bool:
            d = (x[0] - w[0], x[1] - w[1])
            c1 = wa[0] * d[1] - wa[1] * d[0]  # cross(wa, d)
            c2 = d[0] * wb[1] - d[1] * wb[0]  # cross(d, wb)
            return (c1 >= 0 and c2 >= 0) if turn < 0 else (c1 <= 0 and c2 <= 0)

        if not (P.reflex(idx[i]) and in_wedge(e1) and in_wedge(e2)):
            raise Fail(f"{where}.vertices[{i}]",
                       f"the path is not taut at vertex {idx[i]}: it can be shortened")
    return exact_sum([dist(P.pts[idx[i]], P.pts[idx[i + 1]]) for i in range(len(idx) - 1)])


def _pair(raw: Any, n: int, where: str) -> tuple[int | None, int | None]:
    if not isinstance(raw, list) or len(raw) != 2:
        raise Fail(where, "expected [g_l, g_r]")
    return tuple(None if v is None else index_field(v, n, f"{where}[{k}]")  # type: ignore[return-value]
                 for k, v in enumerate(raw))


#: The text of the randomized bound in verdict figures (``paper.RANDOMIZED_BOUND_TEXT``).
RANDOMIZED_BOUND_TEXT = "1 + 3/ln 2 (= 5.32808...)"
#: The bound of ``det-ratio-9``: this checker's own copy of ``paper.DETERMINISTIC_BOUND``
#: (it shares no code with the pipeline; tests/test_paper.py checks that the two agree).
DETERMINISTIC_BOUND = 9


#: The walk parameters a certificate may state (``params``), all of them.  Each is either
#: re-derived by the checker or reported as consistency only (:func:`param_report`); any other
#: key is refused, so no parameter a verdict depends on can pass unseen.
PARAM_FIELDS = ("strategy", "reading", "unit", "eps", "first", "seed", "max_moves", "arrival")
#: Readings the pipeline knows (``identify-<reading>``).
READINGS = ("oracle", "scan", "adjacent")
#: The strategy's rule at a reached gap vertex (``params.arrival``; docs/policies.md).
ARRIVALS = ("rules", "restart")
#: Bits of the grid of a seeded step factor ``1 + k/2^b`` (the strategy's ``eps_bits``).
SEED_FACTOR_BITS = 64


@dataclass
class Params:
    """The parsed walk parameters of a claim entry (:func:`check_params`)."""

    strategy: str
    reading: str
    unit: Fraction
    eps: Fraction | None
    first: str
    seed: Any
    max_moves: int
    arrival: str | None


def check_params(claim: str, params: Any, where: str) -> Params:
    """Parse and check the walk parameters of an entry.  Every key must be one of
    :data:`PARAM_FIELDS` (another is refused, naming it: the checker would not know whether the
    verdict depends on it); the claims fix some of them (docs/claims.md, docs/certificates.md
    "Walk parameters"): the ratio claims the strategy, ``update-rules`` the oracle reading,
    ``identify-<r>`` the reading ``r``."""
    if not isinstance(params, dict):
        raise Fail(where, "expected an object")
    for key in params:
        if key not in PARAM_FIELDS:
            raise Fail(f"{where}.{key}", f"unknown walk parameter {key!r} (this checker knows "
                                         f"{', '.join(PARAM_FIELDS)}): it cannot tell whether "
                                         "the verdict depends on it")
    need = {"det-ratio-9": ("strategy", "deterministic"),
            "det-ratio-9-additive": ("strategy", "deterministic"),
            "rand-ratio-5.33-draw": ("strategy", "randomized"),
            "rand-ratio-5.33": ("strategy", "randomized"),
            "update-rules": ("reading", "oracle")}.get(claim)
    if claim.startswith("identify-"):
        need = ("reading", claim.removeprefix("identify-"))
    if need and params.get(need[0]) != need[1]:
        raise Fail(f"{where}.{need[0]}", f"{claim} is about the {need[1]} {need[0]}, the "
                                         f"certificate says {params.get(need[0])!r}")

    def one_of(key: str, allowed: tuple[str, ...], default: Any = None) -> Any:
        v = params.get(key, default)
        if v not in allowed:
            raise Fail(f"{where}.{key}", f"expected one of {', '.join(allowed)}, got {v!r}")
        return v

    strategy = one_of("strategy", ("deterministic", "randomized"))
    reading = one_of("reading", READINGS)
    first = one_of("first", ("left", "right"), "right")
    raw_unit = params.get("unit", 1)
    if isinstance(raw_unit, bool) or not isinstance(raw_unit, (int, str)):
        raise Fail(f"{where}.unit", "expected an exact rational")
    unit = parse_rational(str(raw_unit), f"{where}.unit")
    if unit <= 0:
        raise Fail(f"{where}.unit", "the step unit must be positive")
    eps = params.get("eps")
    if eps is not None:
        if isinstance(eps, bool) or not isinstance(eps, (int, str)):
            raise Fail(f"{where}.eps", "expected an exact rational or null")
        eps = parse_rational(str(eps), f"{where}.eps")
        if not 0 <= eps < 1:
            raise Fail(f"{where}.eps", f"eps lies in [0, 1), got {eps}")
    seed = params.get("seed")
    if isinstance(seed, bool) or not (seed is None or isinstance(seed, (int, str))):
        raise Fail(f"{where}.seed", "expected an integer, a string or null")
    mm = params.get("max_moves", 200)
    if isinstance(mm, bool) or not isinstance(mm, int) or mm < 1:
        raise Fail(f"{where}.max_moves", "expected a positive integer")
    arrival = params.get("arrival")
    if arrival is not None:
        one_of("arrival", ARRIVALS)
    return Params(strategy, reading, unit, eps, first, seed, mm, arrival)


def seeded_draws(seed: Any, n: int) -> list[tuple[Fraction, int]]:
    """The first ``n`` funnels' draws ``(2^eps, X)`` of the seeded randomized strategy, replayed
    with the standard library's Mersenne Twister: per funnel, a step factor on the grid
    ``1 + k/2^b`` kept with probability ``ceil(2^b/m)/2^b`` (the law of ``2^eps``, ``eps ~
    U[0, 1)``, restricted to the grid by rejection), then the coin ``X`` — the documented draw
    of the strategy (docs/certificates.md, "Walk parameters"), written again here."""
    rng = random.Random(0 if seed is None else seed)
    b = SEED_FACTOR_BITS
    out = []
    for _ in range(n):
        while True:
            k = rng.getrandbits(b)
            j = rng.getrandbits(b)
            if j * ((1 << b) + k) < 1 << (2 * b):
                m = Fraction((1 << b) + k, 1 << b)
                break
        out.append((m, rng.getrandbits(1)))
    return out


def two_to(eps: Fraction) -> Any:
    """``2^eps`` for a rational ``eps = a/b``: ``2^q root(2, b)^r`` with ``a = q b + r``."""
    q, r = divmod(eps.numerator, eps.denominator)
    return mul(Fraction(2) ** q, power_of(root(Fraction(2), eps.denominator), r))


def funnel_draws(p: Params, n: int) -> tuple[list[Any], list[str], str]:
    """Per funnel ``k < n``: the step factor ``m_k`` and the side of its odd stages, derived
    from the parameters alone (deterministic: ``1`` and ``first``; randomized with ``eps``:
    ``2^eps`` and ``first``; seeded: the replayed draw), and how they were derived."""
    if p.strategy == "deterministic":
        return [Fraction(1)] * n, [p.first] * n, "params.first"
    if p.eps is not None:
        return [two_to(p.eps)] * n, [p.first] * n, "params.first"
    draws = seeded_draws(p.seed, n)
    return ([m for m, _ in draws], ["right" if x == 1 else "left" for _, x in draws],
            "the seed's coin")


def _walk_stages(P: Poly, walk: Any, p: Params, where: str) -> tuple[list[Any], Any, int]:
    """The walk's funnel stages (:func:`stage_records`, with the sides of the parameters' draws)
    and the length left of a stage at a move, ``a_i u m_k`` minus the stage's earlier
    segments: every metric step is derived from the parameters, none is stated.  Also checks
    the decisions that the stated stop facts determine: a stage move heads for the robot's
    stated gap of its side (``g_before``), a stop at a metric step is a ``length`` stop and
    vice versa, and the walk has at most ``max_moves`` moves."""
    moves = get_field(walk, "moves", where, list)
    path = get_field(walk, "path", where, list)
    if len(moves) > p.max_moves:
        raise Fail(f"{where}.moves", f"{len(moves)} moves, but params.max_moves is "
                                     f"{p.max_moves}")
    for mi, m in enumerate(moves):
        if not isinstance(m, dict) or "stage" not in m:
            raise Fail(f"{where}.moves[{mi}].stage", "missing (this checker derives every "
                                                     "metric step from its funnel stage)")
    draws: list[tuple[Any, str]] = []

    def draw(k: int) -> tuple[Any, str]:
        while len(draws) <= k:
            ms, sides, _ = funnel_draws(p, k + 1)
            draws[:] = list(zip(ms, sides, strict=True))
        return draws[k]

    def first(k: int, w: str) -> tuple[str, str]:
        if k >= MAX_STAGE:
            raise Fail(f"{w}.stage.funnel", f"funnels are 0..{MAX_STAGE - 1}, got {k}")
        return draw(k)[1], funnel_draws(p, 0)[2]

    stages, funnels = stage_records(moves, first, where)
    for mi, (m, st) in enumerate(zip(moves, stages, strict=True)):
        w = f"{where}.moves[{mi}]"
        node = path[mi + 1] if mi + 1 < len(path) else None
        at = node.get("at") if isinstance(node, dict) else None
        reason = m.get("reason")
        # a stage may end exactly at a polygon vertex (written as the vertex), so only the
        # metric step itself is bound to its reason
        if (at == "step" and reason != "length") or (reason == "length" and at == "cross"):
            raise Fail(f"{w}.reason", f"a move that stops at a metric step is a 'length' "
                                      f"stop, and a 'length' stop is no crossing; stated "
                                      f"{reason!r} at a {at!r} stop")
        if st is None:
            continue
        side = m["stage"]["side"]
        g = _pair(get_field(m, "g_before", w), P.n, f"{w}.g_before")
        want = g[1] if side == "right" else g[0]
        got = get_field(m, "toward", w)
        if want is None or got != want:
            raise Fail(f"{w}.toward", f"a stage toward the {side} heads for the robot's "
                                      f"g_{side[0]} = {want!r} (g_before), not {got!r}")
    unit = p.unit

    def left(mi: int, seg_len: list[Any]) -> Any:
        st = stages[mi]
        assert st is not None
        k, i, start = st
        return sub(mul(stage_length(i) * unit, draw(k)[0]), exact_sum(seg_len[start:mi]))

    return stages, left, funnels




def check_arrival_param(claim: str, params: Any, where: str) -> str | None:
    """``params.arrival`` of a claim that walks: ``"rules"`` or ``"restart"``, never omitted
    (the two walk differently wherever the robot reaches a gap's vertex)."""
    if claim == "street-check" or not isinstance(params, dict):
        return None
    a = params.get("arrival")
    if a not in ARRIVALS:
        raise Fail(f"{where}.arrival", f"expected one of {', '.join(ARRIVALS)}, got {a!r}")
    return str(a)


def _label_seen(P: Poly, p: Pt, b: int) -> str | None:
    """The label of the gap at vertex ``b`` seen from ``p``: the side of the ray ``p -> b``
    on which ``b``'s boundary goes on (its pocket's side), ``None`` when undecided here."""
    for nb in (P.succ(b), P.pred(b)):
        try:
            o = orient(p, P.pts[b], P.pts[nb], "a gap's side")
        except (SplitBox, CheckUndecided):
            return None
        if o:
            return "L" if o > 0 else "R"
    return None


def arrival_checks(P: Poly, pts: list[Pt], moves: list[Any], arrival: str,
                   resumed: list[bool | None], where: str) -> None:
    """The strategy's behaviour at a reached vertex, re-derived from the stated stop facts.

    At a stop where a funnel stage (``resumed[i]`` not ``None``) reached the vertex ``v`` it
    walked toward, the gaps split off ``v`` there are its pocket's.  With ``arrival="rules"``
    (the paper) a split of ``v`` into a gap of ``v``'s own label hands on ``v``'s role (rule 1)
    and the stage goes on: when every split there is of that kind and nothing else happens at
    the stop, a next stage move must resume the stage; a split into the other label (rule 2)
    or none (rule 3) ends the funnel: the next move does not resume.  With ``"restart"`` a new
    funnel starts: the next move never resumes.  Labels are the checker's own (the side of the
    sight line on which the boundary goes on); an undecided label leaves the stop unchecked."""
    for i, m in enumerate(moves[:-1]):
        if resumed[i] is None or not isinstance(m, dict) or m.get("reason") != "reached":
            continue
        v = m.get("toward")
        nxt = resumed[i + 1]
        if not isinstance(v, int) or nxt is None:
            continue
        w = f"{where}.moves[{i + 1}]"
        if arrival == "restart":
            if nxt:
                raise Fail(w, "arrival=restart starts a new funnel at the reached vertex "
                              f"{v}, but this move resumes the stage")
            continue
        evs = [e for e in m.get("events", []) if isinstance(e, dict) and e.get("at") == "stop"]
        kids = [e["vertices"][1] for e in evs if e.get("kind") == "split"
                and isinstance(e.get("vertices"), list) and len(e["vertices"]) == 2
                and e["vertices"][0] == v]
        others = [e for e in evs if e.get("kind") not in ("split", "reached")
                  or (e.get("kind") == "split" and e.get("vertices", [None])[0] != v)]
        own = _label_seen(P, pts[i], v)
        labels = [_label_seen(P, pts[i + 1], b) for b in kids if isinstance(b, int)]
        if own is None or None in labels or len(labels) != len(kids):
            continue
        rule1 = bool(kids) and all(lb == own for lb in labels)
        if rule1 and not others and not nxt:
            raise Fail(w, f"arrival=rules: at the reached vertex {v} every gap split off it "
                          f"has its label {own} (rule 1), so the stage goes on, but this "
                          "move starts a new one")
        if not rule1 and nxt:
            raise Fail(w, f"arrival=rules: at the reached vertex {v} the funnel ends (rule "
                          f"{'2' if kids else '3'}), but this move resumes the stage")


def walk_verdict(claim: str, P: Poly, s: int, t: int, walk: Any, where: str,
                 verdict: Any, p: Params | None = None) -> str:
    if p is None:  # pragma: no cover - check() always passes the parsed parameters
        raise Fail(where, "no walk parameters")
    stages, left, _ = _walk_stages(P, walk, p, where)

    def step_length(i: int, node: Any, seg_len: list[Any], w: str) -> Any:
        if stages[i - 1] is None:
            raise Fail(w, "a metric step outside a funnel stage (its move has no stage)")
        return left(i - 1, seg_len)

    W = build_path(P, s, t, walk, where, step_length)
    check_events(P, t, W, walk["moves"], where)
    for mi, st in enumerate(stages):
        if st is not None and walk["path"][mi + 1].get("at") != "step":
            # a stop at a vertex or an event may coincide with the stage's end, not pass it
            if sign(left(mi, W.seg_len) - W.seg_len[mi],
                    f"the stage left at {where}.path[{mi + 1}]") < 0:
                raise Fail(f"{where}.path[{mi + 1}]", "the move walks past the end of its "
                                                      "funnel stage")
    resumed = [m["stage"].get("resume") if isinstance(m, dict) and isinstance(
        m.get("stage"), dict) and isinstance(m["stage"].get("resume"), bool) else None
        for m in walk["moves"]]
    if p.arrival is not None:
        arrival_checks(P, W.pts, walk["moves"], p.arrival, resumed, where)
    if p.reading == "oracle":
        start = get_field(walk, "start", where, dict)
        tr = start.get("truth")
        if isinstance(tr, dict) and tr.get("target_visible") is False:
            g = _pair(get_field(start, "g", f"{where}.start"), P.n, f"{where}.start.g")
            ext = _pair(get_field(tr, "extremes", f"{where}.start.truth"), P.n,
                        f"{where}.start.truth.extremes")
            if g != ext:
                raise Fail(f"{where}.start.g", f"the oracle reading names Klein's extremes "
                                               f"{list(ext)} at s, the certificate {list(g)}")
    stated_reached = get_field(walk, "reached", where, bool)
    if stated_reached and not W.reached:
        raise Fail(f"{where}.reached", "stated true, but the path does not end at t")
    if W.reached and not stated_reached:
        # the pipeline withheld judgement (e.g. a change no critical line explains): the walk
        # is then treated as not reached, and its claims re-derive as undecided
        W.reached = False
    L = exact_sum(W.seg_len)
    check_within(L, get_field(walk, "length", where), f"{where}.length", "path length")
    figures = verdict.get("figures", {}) if isinstance(verdict, dict) else {}
    # the verdict is the claim's (claims[i].verdict), beside its walk (claims[i].walk)
    at = f"{where.removesuffix('.walk')}.verdict.figures"
    if not isinstance(figures, dict):
        raise Fail(at, "expected an object")
    bound = {"det-ratio-9": str(DETERMINISTIC_BOUND),
             "rand-ratio-5.33-draw": RANDOMIZED_BOUND_TEXT}.get(claim)
    if claim == "det-ratio-9-additive":
        return _additive_verdict(P, s, t, walk, W, L, stages, p, figures, where)
    if "bound" in figures and figures["bound"] != bound:
        raise Fail(f"{at}.bound",
                   f"the bound of {claim} is {bound!r}, not {figures['bound']!r}")
    if claim in ("terminates",):
        return "holds" if W.reached else "undecided"
    if claim in ("det-ratio-9", "rand-ratio-5.33-draw"):
        if not W.reached:
            return "undecided"
        S = check_shortest(P, s, t, get_field(walk, "shortest", where), f"{where}.shortest")
        check_within(S, get_field(walk["shortest"], "length", f"{where}.shortest"),
                     f"{where}.shortest.length", "shortest path length")
        ratio = div(L, S)
        check_within(ratio, get_field(walk, "ratio", where), f"{where}.ratio", "ratio")
        for key, val in (("ratio", ratio), ("path_length", L), ("shortest_length", S)):
            if key in figures:
                decimal_close(val, figures[key], f"{at}.{key}", key)
        if claim == "det-ratio-9":
            return "holds" if sign(L - DETERMINISTIC_BOUND * S, "ratio - 9") <= 0 else "refuted"
        return "holds" if compare_randomized_bound(ratio, "the ratio") < 0 else "refuted"
    return _behaviour_verdict(claim, P, t, walk, W, where)


def _additive_verdict(P: Poly, s: int, t: int, walk: Any, W: RebuiltWalk, L: Any,
                      stages: list[Any], p: Params, figures: dict[str, Any], where: str) -> str:
    """``det-ratio-9-additive``: ``L <= 9 S + 2 u F`` (Theorem D of
    proofs/claims/det-ratio-9.md), ``F`` the number of funnels the stage records number (funnel
    ``k`` is the ``k``-th started, in order: :func:`stage_records` checks it), ``u`` the
    parameters' unit.  ``F`` rests on the stated decisions like the rest of the walk (when a
    funnel starts is the strategy's decision, checked for consistency with the rebuilt path and
    its events); ``L``, ``S`` and the comparison are the checker's own."""
    if not W.reached:
        return "undecided"
    at = f"{where.removesuffix('.walk')}.verdict.figures"  # the claim's verdict, beside its walk
    S = check_shortest(P, s, t, get_field(walk, "shortest", where), f"{where}.shortest")
    check_within(S, get_field(walk["shortest"], "length", f"{where}.shortest"),
                 f"{where}.shortest.length", "shortest path length")
    F = len({st[0] for st in stages if st is not None})  # (funnel, stage, first move)
    if "funnels" in figures and figures["funnels"] != str(F):
        raise Fail(f"{at}.funnels",
                   f"the stage records number {F} funnels, the verdict says {figures['funnels']!r}")
    bound = DETERMINISTIC_BOUND * S + 2 * p.unit * F
    for key, val in (("path_length", L), ("shortest_length", S), ("bound", bound)):
        if key in figures:
            decimal_close(val, figures[key], f"{at}.{key}", key)
    return "holds" if sign(L - bound, "path - (9 SP + 2uF)") <= 0 else "refuted"


def _behaviour_verdict(claim: str, P: Poly, t: int, walk: Any, W: RebuiltWalk, where: str) -> str:
    """Strategy-behaviour claims, re-derived from the stated stop facts; the facts that the
    checker can recompute (t's visibility at a stop, the named gaps being visible reflex
    vertices) are recomputed, the rest is consistency-checked (see docs/certificates.md)."""
    n = P.n
    moves = get_field(walk, "moves", where, list)
    start = get_field(walk, "start", where, dict)
    facts: list[tuple[Any, Any]] = []
    for i, m in enumerate([start, *moves]):
        w = f"{where}.start" if i == 0 else f"{where}.moves[{i - 1}]"
        after = _pair(get_field(m, "g", w), n, f"{w}.g")
        truth = get_field(m, "truth", w)
        if truth is None:
            facts.append((after, None))
            continue
        tv = get_field(truth, "target_visible", f"{w}.truth", bool)
        hv = truth.get("hiding")
        hv = None if hv is None else index_field(hv, n, f"{w}.truth.hiding")
        ext = _pair(get_field(truth, "extremes", f"{w}.truth"), n, f"{w}.truth.extremes")
        npr = truth.get("non_primitive")
        npr = None if npr is None else _pair(npr, n, f"{w}.truth.non_primitive")
        if tv and hv is not None:
            raise Fail(f"{w}.truth", "t is visible but a gap is said to hide it")
        if not tv and hv is None:
            raise Fail(f"{w}.truth", "t is hidden but no gap is said to hide it")
        for v in (hv, *ext, *(npr or ())):
            if v is not None and not P.reflex(v):
                raise Fail(f"{w}.truth", f"vertex {v} is not reflex: it cannot be a gap")
        at_stop = truth.get("at_stop", False)
        if at_stop is True:
            pt = W.pts[i]
            T = P.pts[t]
            visible = True
            try:
                segment_inside(P, pt, T, f"{w}.truth (sight line to t)")
            except Fail:
                visible = False
            if visible != tv:
                raise Fail(f"{w}.truth.target_visible",
                           f"stated {tv}, recomputed {visible} from the stop point")
            if hv is not None and not (pt.rational and pt.q() == P.v[hv]):
                segment_inside(P, pt, P.pts[hv], f"{w}.truth (sight line to the hiding gap)")
        facts.append((after, (tv, hv, ext, npr)))
    if claim == "target-behind":
        checked = 0
        for after, tr in facts[1:]:
            if tr is None or tr[0]:
                continue
            checked += 1
            if tr[1] not in after:
                return "refuted"
        return "holds" if (W.reached or checked) else "undecided"
    if claim == "update-rules":
        s_after, s_tr = facts[0]
        if s_tr is None or s_after != s_tr[2]:
            return "undecided"
        unknown = False
        for after, tr in facts[1:]:
            if tr is None or tr[0]:
                continue
            if tr[3] is None:  # the non-primitive extremes were not known at that stop
                unknown = True
                continue
            if after != tr[3]:
                return "refuted"
        return "undecided" if unknown else "holds"
    # identify-<reading>: at s the reading names v_l, v_r
    s_after, s_tr = facts[0]
    if s_tr is None:
        raise Fail(f"{where}.start.truth", "the truth at s is needed")
    if s_tr[0]:
        return "holds"
    return "holds" if s_after == s_tr[2] else "refuted"


#: Funnel stages the checker accepts (``a_i`` grows like ``2^i``: far beyond any walk).
MAX_STAGE = 512
def stage_length(i: int) -> Fraction:
    """The paper's stage length ``a_i`` in units of ``u``: ``a_1 = 1``, ``a_2 = 3``,
    ``a_i = 2 a_{i-1}`` (Tabatabaei and Ghodsi, section 3).

    >>> [int(stage_length(i)) for i in range(1, 6)]
    [1, 3, 6, 12, 24]
    """
    return Fraction(1) if i == 1 else Fraction(3 << (i - 2))


def stage_records(moves: list[Any], first: Any, where: str
                  ) -> tuple[list[tuple[int, int, int] | None], int]:
    """The stage records of ``moves`` checked against the strategy's rules (see
    :func:`_piece_stages`); ``first(k, where)`` is the side of funnel ``k``'s odd stages and
    what names it.  Returns the per-move stages and the number of funnels started."""
    out: list[tuple[int, int, int] | None] = []
    funnels = 0
    prev: tuple[int, int, int] | None = None
    for mi, m in enumerate(moves):
        w = f"{where}.moves[{mi}]"
        st = m.get("stage") if isinstance(m, dict) else None
        if st is None:
            out.append(None)
            prev = None
            continue
        k = get_field(st, "funnel", f"{w}.stage", int)
        i = get_field(st, "index", f"{w}.stage", int)
        side = get_field(st, "side", f"{w}.stage", str)
        resume = get_field(st, "resume", f"{w}.stage", bool)
        if k < 0:
            raise Fail(f"{w}.stage.funnel", f"funnels are numbered from 0, got {k}")
        if not 1 <= i <= MAX_STAGE:
            raise Fail(f"{w}.stage.index", f"stages are 1..{MAX_STAGE}, got {i}")
        if resume:
            if prev is None or prev[:2] != (k, i):
                raise Fail(f"{w}.stage", "a resumed stage must continue the previous move's "
                                         "stage")
            start = prev[2]
        elif i == 1:
            if k != funnels:
                raise Fail(f"{w}.stage.funnel", f"funnel {k} starts after {funnels} "
                                                "funnel(s): funnels start in order")
            funnels += 1
            start = mi
        else:
            if prev is None or prev[:2] != (k, i - 1):
                raise Fail(f"{w}.stage.index", f"stage {i} of funnel {k} must directly "
                                               f"follow its stage {i - 1}")
            start = mi
        side0, why = first(k, w)
        want = side0 if i % 2 == 1 else ("left" if side0 == "right" else "right")
        if side != want:
            raise Fail(f"{w}.stage.side", f"stage {i} of funnel {k} heads {side!r}, but {why} "
                                          f"puts its odd stages on the {side0} (this stage: "
                                          f"{want})")
        prev = (k, i, start)
        out.append(prev)
    return out, funnels
