"""The candidate stream of a search: instance ``index`` of seed ``seed`` is a pure function of
``(claim, seed, index)``, so every executor and worker count sees the same candidates.

Based on: the claim ids of ``docs/claims.md`` and the strategy's parameters
(``docs/policies.md``; the unit ``u`` is part of a candidate); the line-search fact behind
the doubling strategy (Kao, Reif and Tate; Tabatabaei and Ghodsi, section 3.1): the first
stage walks ``a_1 = 1`` unit toward ``g_r`` whatever the geometry, so a funnel whose ``g_l``
hides ``t`` close to ``s`` while ``g_r`` is at least a unit away makes the ratio as large as
``(2 + d)/d`` for a shortest path of length
``d``.  The ``spike-funnel`` family builds exactly that street; the other families are generic.

Families (each valid by construction or filtered exactly; a draw that is not a street is
re-drawn, deterministically, a bounded number of times):

``spike-funnel``
    A rectangular room with ``s`` at the foot of a small spike (the reflex vertex ``l``) and
    ``t`` just behind it, and a sliver pocket behind a reflex vertex ``r`` of the right wall,
    hidden from ``s`` but seen from ``l``, so that ``(P, s, t)`` is a street with a funnel
    ``(g_l, g_r) = (l, r)`` at ``s``.  Every coordinate is exact (the sliver's far corner is the
    midpoint of two exact ray hits).
``zigzag``
    The zig-zag corridors of :func:`exactstreet.testing.zigzag_funnels`.
``star`` / ``monotone``
    The random polygons of :func:`exactstreet.testing.random_streets`, with ``(s, t)`` among the
    street pairs.

``staircase`` / ``t-tower``
    The parametric families of :mod:`.families` (the rising staircase of
    :mod:`exactstreet.streets.families`, the stacked T-junctions), drawn for the corrected claims
    (``det-ratio-9-additive``, ``det-ratio-9-min-scale``); a builder registered there by name
    is drawable here.

Guided search (:func:`climb`): from a drawn candidate, a hill-climb on the claim's margin
(:mod:`.objectives`; exact, compared by :func:`~exactstreet.numbers.algebraic.sign`, never a float)
over vertex moves, the unit and, for a parametric family, its parameters, keeping only moves
that leave a valid street.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, fields, replace
from typing import Any

from ..claims.walks import Decision, WalkParams
from ..errors import InputError
from ..geometry.polygon import Polygon
from ..numbers.rational import Q
from ..streets.builders import StreetInstance, monotone_polygon, star_polygon, thicken_monotone
from ..streets.street import Street, decide_street, street_pairs
from . import objectives as _obj
from .families import CORRECTED_WEIGHTS, FAMILIES

__all__ = ["Candidate", "OBJECTIVES", "build_street", "climb", "draw_candidate", "objective",
           "params_from_json", "params_to_json", "rng_for"]

#: Claims with a margin the guided search pushes (:mod:`.objectives`).
OBJECTIVES = tuple(_obj.OBJECTIVES)

_READINGS = ("oracle", "scan", "adjacent")
#: Units drawn (relative to streets whose features are about 1 to 20 long).  Below 1/2 the
#: walks take many short metric steps (slow, and the ratio tends to 1).
_UNITS = (Q(1, 2), Q(1), Q(2), Q(4), Q(8))


@dataclass(frozen=True)
class Candidate:
    """One instance and how the robot walks it, with the family that produced it."""

    instance: StreetInstance
    params: WalkParams
    origin: str
    #: a parametric family's parameters (:mod:`.families`), which the climb may move
    genes: tuple[tuple[str, Any], ...] = ()


def rng_for(seed: int, index: int, salt: str = "") -> random.Random:
    """The random source of candidate ``index``: ``random.Random`` seeded by a string, which
    Python hashes with SHA-512 (the same in every process and on every platform)."""
    return random.Random(f"exactstreet-search:{seed}:{index}:{salt}")


def params_to_json(p: WalkParams, /) -> dict[str, Any]:
    """``WalkParams`` as exact JSON (rationals as strings)."""
    def num(x: Any) -> Any:
        return None if x is None else str(Q(x))
    return {"strategy": p.strategy, "reading": p.reading, "unit": num(p.unit),
            "eps": num(p.eps), "first": p.first, "seed": p.seed, "max_moves": p.max_moves,
            "arrival": p.arrival}


def params_from_json(d: dict[str, Any], /) -> WalkParams:
    from ..numbers.rational import parse_rational

    return WalkParams(strategy=d["strategy"], reading=d["reading"],
                      unit=parse_rational(d["unit"], "unit"),
                      eps=None if d.get("eps") is None else parse_rational(d["eps"], "eps"),
                      first=d["first"], seed=d.get("seed"), max_moves=int(d["max_moves"]),
                      arrival=d.get("arrival", "rules"))


def build_street(inst: StreetInstance, /) -> Street | None:
    """The street of ``inst``, or ``None`` when it is no valid polygon or not a street."""
    try:
        street = inst.street()
    except InputError:
        return None
    return street if decide_street(street).street else None


# -- families --------------------------------------------------------------------------------


def _spike_funnel(rng: random.Random) -> tuple[list[Any], int, int]:
    """The room ``[-W, W'] x [0, H]`` with the spike ``t = (-2e, 0)``, ``l = (-e, h)``, ``s =
    (0, 0)`` on its floor and a sliver pocket behind ``r = (W', y_r)`` on the right wall."""
    e = Q(1, rng.choice((4, 8, 10, 16, 20, 32)))
    h = e * Q(rng.randint(1, 4), rng.randint(1, 3))
    wr = Q(rng.randint(4, 16))
    wl = Q(rng.randint(2, 12))
    height = Q(rng.randint(6, 16))
    yr = height * Q(rng.randint(1, 7), 8)
    depth = Q(rng.randint(1, 4))
    s, l, t = (Q(0), Q(0)), (-e, h), (-2 * e, Q(0))
    # the far corner of the sliver at x = wr + depth: below the ray s -> r (hidden from s),
    # above the ray l -> r (seen from l); the midpoint of the two exact hits
    x = wr + depth
    y_s = yr * x / wr
    y_l = h + (yr - h) * (x - l[0]) / (wr - l[0])
    corner = (x, (y_s + y_l) / 2)
    V = [s, (wr, Q(0)), (wr, yr), corner, (x, height), (-wl, height), (-wl, Q(0)), t, l]
    return V, 0, 7


def _zigzag(rng: random.Random) -> tuple[list[Any], int, int]:
    k = rng.randint(1, 3)
    steps = []
    for i in range(2 * k + 1):
        lo = rng.randint(0, 4)
        hi = lo + 1 + rng.randint(0, 6)
        steps.append((hi, lo) if i % 2 == 0 else (lo, hi))
    V, m = thicken_monotone(steps, rng.randint(1, 4), rng.randint(1, 4))
    return V, rng.choice((0, 2 * m + 1)), rng.choice((m + 1, m))


def _random_polygon(rng: random.Random, kind: str) -> tuple[list[Any], int, int] | None:
    if kind == "star":
        k = rng.randint(0, 8)
        dirs = [(rng.randint(-6, 6), rng.randint(-6, 6)) for _ in range(k)]
        radii = [Q(rng.randint(1, 12), rng.randint(1, 3)) for _ in range(k + 4)]
        V = star_polygon(dirs, radii)
    else:
        k = rng.randint(1, 9)
        V = monotone_polygon([1 + rng.randint(0, 3) for _ in range(k)],
                      [(rng.random() < 0.5, 1 + rng.randint(0, 8)) for _ in range(k)])
    try:
        P = Polygon.from_points(V)
    except InputError:
        return None
    pairs = street_pairs(P)
    if not pairs:
        return None
    a, b = pairs[rng.randrange(len(pairs))]
    return V, P.input_index(a), P.input_index(b)


#: family name -> relative weight, per kind of claim (guided claims favour the funnel family
#: the line-search fact points at, but keep the generic ones in the mix)
_FAMILIES_GUIDED = (("spike-funnel", 4), ("zigzag", 2), ("star", 1), ("monotone", 1))
_FAMILIES = (("zigzag", 1), ("star", 1), ("monotone", 1), ("spike-funnel", 1))


def _restart_variant(p: WalkParams) -> WalkParams:
    """The corrected claims are hunted against the restart-on-arrival behaviour (where the
    staircase makes funnels pile up).  Today that is the strategy's only behaviour; where
    :class:`WalkParams` has the ``arrival`` choice, it is named explicitly."""
    if "arrival" in {f.name for f in fields(WalkParams)}:
        return replace(p, arrival="restart")  # type: ignore[call-arg]
    return p


def _params(claim: str, rng: random.Random) -> WalkParams:
    unit = rng.choice(_UNITS)
    if claim == "det-ratio-9":
        return WalkParams(unit=max(unit, Q(1)))
    if claim in OBJECTIVES:
        return _restart_variant(WalkParams(unit=max(unit, Q(1))))
    if claim.startswith("rand-ratio"):
        return WalkParams(strategy="randomized", unit=unit, seed=rng.randint(0, 2**31))
    return WalkParams(reading=rng.choice(_READINGS), unit=unit)


def draw_candidate(claim: str, seed: int, index: int, /, *, tries: int = 8) -> Candidate | None:
    """Candidate ``index`` of the stream ``seed`` for ``claim``: a street (``None`` only when
    ``tries`` deterministic draws in a row gave none)."""
    rng = rng_for(seed, index)
    if claim == "det-ratio-9":
        families = _FAMILIES_GUIDED
    elif claim in OBJECTIVES:
        # the families with several funnels in a row (where the per-funnel term and the
        # funnel depth matter) and the funnel family, as registered (.families)
        families = tuple(sorted(CORRECTED_WEIGHTS.items()))
    else:
        families = _FAMILIES
    names = [f for f, _ in families]
    weights = [w for _, w in families]
    for _ in range(tries):
        fam = rng.choices(names, weights)[0]
        genes: tuple[tuple[str, Any], ...] = ()
        if fam in FAMILIES:
            genes = FAMILIES[fam].draw(rng)
            got: tuple[list[Any], int, int] | None = FAMILIES[fam].build(genes)
        elif fam == "spike-funnel":
            got = _spike_funnel(rng)
        elif fam == "zigzag":
            got = _zigzag(rng)
        else:
            got = _random_polygon(rng, fam)
        if got is None:
            continue
        V, s, t = got
        inst = StreetInstance(tuple((Q(x), Q(y)) for x, y in V), s, t, fam)
        if build_street(inst) is None:
            continue
        return Candidate(inst, _params(claim, rng), fam, genes)
    return None


# -- guided search -----------------------------------------------------------------------------


def objective(decision: Decision, claim: str, /, params: WalkParams | None = None) -> Any:
    """The exact margin the guided search maximises (:func:`.objectives.margin`; ``None`` when
    the walk gives none)."""
    return _obj.margin(claim, decision, params or WalkParams())


def _mutate(c: Candidate, rng: random.Random) -> Candidate:
    """One move: a vertex by a small exact step (relative to the bounding box, an integer when
    every coordinate is one, so the numbers of the walk stay small), or the unit scaled by
    3/2, 2 or 2/3 (the street's scale relative to the unit; never below 1, where walks take
    many short metric steps and get slow without making ratios large)."""
    if c.genes and c.origin in FAMILIES and rng.random() < 0.6:
        fam = FAMILIES[c.origin]
        genes = fam.mutate(c.genes, rng)
        got = fam.build(genes)
        if got is not None:
            V2, s2, t2 = got
            inst = StreetInstance(tuple((Q(x), Q(y)) for x, y in V2), s2, t2, c.origin)
            return replace(c, instance=inst, genes=genes)
    V = list(c.instance.vertices)
    if rng.random() < 0.2:
        u = max(Q(1), Q(c.params.unit) * rng.choice((Q(2), Q(3, 2), Q(2, 3))))
        return replace(c, params=replace(c.params, unit=u))
    xs = [x for x, _ in V]
    ys = [y for _, y in V]
    size = max(max(xs) - min(xs), max(ys) - min(ys))
    step = size / (2 ** rng.randint(3, 8))
    if all(Q(x).denominator == 1 and Q(y).denominator == 1 for x, y in V):
        step = max(Q(1), Q(int(step)))
    k = rng.randrange(len(V))
    dx, dy = rng.choice(((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1), (1, -1), (-1, 1)))
    V[k] = (V[k][0] + dx * step, V[k][1] + dy * step)
    return replace(c, instance=replace(c.instance, vertices=tuple(V)))


#: Proposals in a row without a gain after which a climb gives up (a plateau: a corridor whose
#: ratio no single move changes); the next candidate is a better use of the time.
PATIENCE = 3


def climb(claim: str, start: Candidate, start_decision: Decision, rng: random.Random, /, *,
          steps: int, patience: int = PATIENCE) -> tuple[Candidate, Decision, int]:
    """Hill-climb ``claim``'s margin from ``start`` for at most ``steps`` proposals; stop at the
    first refutation, or after ``patience`` proposals in a row without a gain.  Returns the
    best candidate, its decision and the decisions made.

    A proposal is kept only when it is a valid street and its margin is proved larger
    (:func:`.objectives.better`; ties are rejected, so the climb cannot cycle).  Time: at most
    ``steps`` street decisions and walks.
    """
    best, best_d = start, start_decision
    best_f = objective(best_d, claim, best.params)
    evaluations = 0
    idle = 0
    decide_it = _obj.decider(claim)
    for step in range(steps):
        if best_d.verdict.status == "refuted" or idle >= patience:
            break
        idle += 1
        if step == 0 and claim == "det-ratio-9":
            # the line-search fact: the first stage walks a full unit whatever the geometry,
            # so the ratio of a funnel shallower than the unit grows with the unit; try that
            # first (a plain random move otherwise)
            prop = replace(best, params=replace(best.params, unit=2 * Q(best.params.unit)))
        else:
            prop = _mutate(best, rng)
        street = build_street(prop.instance)
        if street is None:
            continue
        d = decide_it(street, prop.params)
        evaluations += 1
        f = objective(d, claim, prop.params)
        if d.verdict.status == "refuted" or _obj.better(f, best_f):
            best, best_d, best_f, idle = prop, d, f, 0
    return best, best_d, evaluations
