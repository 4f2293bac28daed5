"""The paper's claims (docs/design.md §3), decided on one walk: ``holds``, ``refuted`` (with the
exact figures that refute it) or ``undecided`` (with why).

Based on: Tabatabaei and Ghodsi, Theorem 1 (``target-behind``), section 2.3 (``update-rules``),
section 3.1 (``identify-<reading>``, ``terminates``, ``det-ratio-9``), Theorem 2 for a fixed
``eps`` and coin (``rand-ratio-5.33`` per draw; the expectation is a separate computation,
:mod:`exactstreet.expectation`, registered here), Lemma 3 (``lemma-angle``: per funnel against
the line search of angle pi, and :func:`lemma_angle_family` over a family), the abstract and
section 2.3 (``memoryless``: a restored twin policy at every observation).  Corrected statements
where a claim fails are in :data:`CORRECTED` (``det-ratio-9-additive``), kept apart from the
paper's ids.  Every comparison with a constant is exact (:mod:`exactstreet.numbers.algebraic`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from ..numbers.algebraic import sign, to_decimal
from ..robot.simulate import Walk

__all__ = ["CLAIMS", "CORRECTED", "Decision", "FunnelRun", "Verdict", "WalkParams",
           "check_claim_id", "decide", "det_ratio_additive", "funnel_runs", "lemma_angle",
           "lemma_angle_family", "line_search_length", "memoryless", "policy_factory",
           "recorded_walk", "register", "walk_for", "walk_verdicts"]

Status = Literal["holds", "refuted", "undecided"]


@dataclass(frozen=True)
class Verdict:
    """A claim's verdict on one instance."""

    claim: str
    status: Status
    detail: str
    figures: dict[str, str] = field(default_factory=dict)


def _undecided(claim: str, walk: Walk) -> Verdict:
    return Verdict(claim, "undecided", f"the walk ended {walk.outcome}")


def target_behind(walk: Walk) -> Verdict:
    """Theorem 1 for the robot's own g_l/g_r: at every stop where ``t`` is invisible, the gap
    hiding ``t`` is the policy's ``g_l`` or ``g_r``."""
    checked = 0
    for i, step in enumerate(walk.steps):
        tr = step.record.truth
        if tr is None or tr.target_visible:
            continue
        checked += 1
        if tr.target_vertex not in step.policy_after:
            return Verdict("target-behind", "refuted",
                           f"after move {i + 1} t hides behind the gap at vertex "
                           f"{walk.street.polygon.input_index(tr.target_vertex)} but the robot's "
                           f"(g_l, g_r) are at vertices {_inputs(walk, step.policy_after)}",
                           {"move": str(i + 1)})
    if not walk.reached and not checked:
        return _undecided("target-behind", walk)
    return Verdict("target-behind", "holds", f"{checked} stops with t hidden checked")


def update_rules(walk: Walk) -> Verdict:
    """Starting from the true ``g_l``/``g_r`` (the oracle reading at ``s``), rules 1-3 keep them
    equal to the paper's ``g_l``/``g_r`` — "the most advanced non-primitive" ``L``/``R`` gap
    (section 2.2; :attr:`~exactstreet.robot.world.StopTruth.g_l`) — at every stop where ``t`` is
    hidden.  Klein's extremes ``v_l``/``v_r`` are not the reference: an appeared (primitive) gap
    can be Klein's ``v_r`` although it hides only what the robot has seen, and the paper's rules
    rightly ignore it.  At ``s`` every gap is non-primitive, so both agree there."""
    st = walk.start_truth
    if walk.start_policy != (st.v_l, st.v_r):
        return Verdict("update-rules", "undecided",
                       "the walk did not start from the true g_l, g_r (use the oracle reading)")
    unknown = 0
    for i, step in enumerate(walk.steps):
        tr = step.record.truth
        if tr is None or tr.target_visible:
            continue
        if not tr.paper_known:
            unknown += 1
            continue
        if step.policy_after != (tr.g_l, tr.g_r):
            return Verdict("update-rules", "refuted",
                           f"after move {i + 1} the rules give (g_l, g_r) at vertices "
                           f"{_inputs(walk, step.policy_after)}, the most advanced non-primitive "
                           f"gaps are {_inputs(walk, (tr.g_l, tr.g_r))}",
                           {"move": str(i + 1)})
    if unknown:
        return Verdict("update-rules", "undecided",
                       f"at {unknown} stops a visible gap had no tree node where the truth was "
                       "taken: the non-primitive extremes are unknown there")
    return Verdict("update-rules", "holds", f"{len(walk.steps)} moves checked")


def identify(walk: Walk, reading: str) -> Verdict:
    """At ``s`` the reading names Klein's ``v_l``/``v_r``."""
    st = walk.start_truth
    claim = f"identify-{reading}"
    if st.target_visible:
        return Verdict(claim, "holds", "t is visible from s: nothing to identify")
    if walk.start_policy == (st.v_l, st.v_r):
        return Verdict(claim, "holds", "the reading names v_l, v_r at s")
    return Verdict(claim, "refuted", f"at s the reading gives {_inputs(walk, walk.start_policy)}"
                   f", Klein's (v_l, v_r) are {_inputs(walk, (st.v_l, st.v_r))}")


def terminates(walk: Walk) -> Verdict:
    if walk.reached:
        return Verdict("terminates", "holds", f"t reached after {len(walk.steps)} moves")
    return _undecided("terminates", walk)


def ratio_at_most(walk: Walk, claim: str, bound: Any, bound_text: str) -> Verdict:
    if not walk.reached:
        return _undecided(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": bound_text,
               "path_length": to_decimal(walk.length, 15),
               "shortest_length": to_decimal(walk.shortest_length, 15)}
    if sign(walk.ratio - bound) <= 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} <= {bound_text}", figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {bound_text}", figures)


def _inputs(walk: Walk, pair: tuple[int | None, int | None]) -> tuple[int | None, ...]:
    P = walk.street.polygon
    return tuple(None if v is None else P.input_index(v) for v in pair)


def compare_with_randomized_bound(x: Any, /) -> int:
    """Exact sign of ``x - (1 + 3/ln 2)`` for an algebraic ``x``.

    ``1 + 3/ln 2`` is transcendental (``ln 2`` is, by Lindemann), so it never equals an algebraic
    number and rising-precision balls always separate them: the loop terminates, and each answer
    is proved by disjoint enclosures (``arb`` for the constant, :func:`~exactstreet.numbers.algebraic.
    enclosure` for ``x``).
    """
    import flint

    from ..numbers.algebraic import enclosure

    def ball(q: Any) -> Any:  # an exact rational as an arb (exact when it is dyadic)
        return flint.arb(flint.fmpq(int(q.numerator), int(q.denominator)))

    prec = 64
    while True:
        lo, hi = enclosure(x, prec)
        old = flint.ctx.prec
        flint.ctx.prec = prec + 16
        try:
            c = 1 + 3 / flint.arb(2).log()
            c_lo = flint.arb(c.mid()) - c.rad()
            c_hi = flint.arb(c.mid()) + c.rad()
            # the enclosure's ends, rounded outward by arb's own rounding of the rationals
            if (ball(hi) < c_lo) is True:
                return -1
            if (ball(lo) > c_hi) is True:
                return 1
        finally:
            flint.ctx.prec = old
        prec *= 2


#: The paper's "5.33": Kao, Reif and Tate's ratio ``1 + (1 + r)/ln r`` at ``r = 2``.
RANDOMIZED_BOUND_TEXT = "1 + 3/ln 2 (= 5.32808...)"


def rand_ratio(walk: Walk) -> Verdict:
    """One draw of the randomized strategy against ``1 + 3/ln 2``.  A single draw says nothing
    about the expectation; the claim ``rand-ratio-5.33`` proper needs the certified expectation."""
    claim = "rand-ratio-5.33-draw"
    if not walk.reached:
        return _undecided(claim, walk)
    figures = {"ratio": to_decimal(walk.ratio, 15), "bound": RANDOMIZED_BOUND_TEXT}
    if compare_with_randomized_bound(walk.ratio) < 0:
        return Verdict(claim, "holds", f"ratio {figures['ratio']} < {RANDOMIZED_BOUND_TEXT}",
                       figures)
    return Verdict(claim, "refuted", f"ratio {figures['ratio']} > {RANDOMIZED_BOUND_TEXT}",
                   figures)


def walk_verdicts(walk: Walk, *, reading: str, randomized: bool) -> list[Verdict]:
    """The per-walk claims of docs/design.md section 3 for this walk."""
    out = [target_behind(walk), terminates(walk)]
    out.append(update_rules(walk) if reading == "oracle" else identify(walk, reading))
    out.append(rand_ratio(walk) if randomized else ratio_at_most(walk, "det-ratio-9", 9, "9"))
    return out


# -- one entry point per claim id (docs/design.md §3) ----------------------------------------


@dataclass(frozen=True)
class WalkParams:
    """How the robot walks for a claim: strategy, reading and the strategy's parameters.

    ``eps``/``first`` fix the randomized strategy's draw for every funnel; ``seed`` draws it
    (:class:`~exactstreet.policies.FunnelStrategy`).  The defaults are the paper's."""

    strategy: Literal["deterministic", "randomized"] = "deterministic"
    reading: str = "oracle"
    unit: Any = 1
    eps: Any = None
    first: Literal["left", "right"] = "right"
    seed: Any = None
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


#: Claim ids of docs/design.md section 3 that :func:`decide` knows, with the paper's words.
CLAIMS: dict[str, str] = {
    "street-check": "the street decision agrees with an independent method",
    "target-behind": "while t is invisible it lies in the pocket of the robot's g_l or g_r "
                     "(Theorem 1)",
    "update-rules": "starting from the true g_l, g_r, rules 1-3 applied to sensor events keep "
                    "them true",
    "identify-scan": "the reading 'scan' of the most advanced non-primitive gap equals the "
                     "ground truth",
    "identify-adjacent": "the reading 'adjacent' of the most advanced non-primitive gap equals "
                         "the ground truth",
    "terminates": "the strategy reaches t after finitely many moves",
    "det-ratio-9": "deterministic path <= 9 x shortest path",
    "rand-ratio-5.33": "expected randomized path <= (1 + 3/ln 2) x shortest path",
    "lemma-angle": "in a funnel, the detour grows with the opening angle",
    "memoryless": "the strategy's state is g_l, g_r and counters only",
}

#: Extra deciders registered by other modules (``register``): claim id -> function.
_DECIDERS: dict[str, Any] = {}


def register(claim: str, decider: Any, /) -> None:
    """Let ``decider(street, params) -> Decision`` decide ``claim`` (a module above the
    simulator, e.g. the certified expectation, wires itself in here)."""
    if claim not in CLAIMS:
        raise KeyError(claim)
    _DECIDERS[claim] = decider


def check_claim_id(claim: str, /) -> str:
    """``claim`` if :func:`decide` knows it, else an ``InputError`` listing the known ids."""
    from ..errors import InputError

    if claim not in CLAIMS:
        raise InputError(f"unknown claim {claim!r}; known: {', '.join(CLAIMS)}", field="claim")
    return claim


def policy_factory(params: WalkParams, /) -> Any:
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


def walk_for(street: Any, params: WalkParams, /) -> Walk:
    """Simulate the walk ``params`` describe (the oracle reading gets the ground truth)."""
    return recorded_walk(street, params)[0]


class _Recorder:
    """A policy wrapper that records ``(command, state after it)`` for every command and, with
    ``twin=True``, checks claim ``memoryless`` at every observation: a *fresh* policy with the
    same parameters, restored to the original's ``state()``, must answer the observation with
    the same command (or the same exception) and end in the same state."""

    def __init__(self, factory: Any, twin: bool) -> None:
        self.factory = factory
        self.policy = factory()
        self.name = self.policy.name
        self.twin = twin
        self.records: list[tuple[Any, Any]] = []
        self.checked = 0
        self.mismatch: str | None = None

    def state(self) -> Any:
        return self.policy.state()

    def start(self, obs: Any) -> Any:
        cmd = self.policy.start(obs)
        self.records.append((cmd, self.policy.state()))
        return cmd

    def step(self, obs: Any) -> Any:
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


def recorded_walk(street: Any, params: WalkParams, /, *, twin: bool = False
                  ) -> tuple[Walk, _Recorder]:
    """:func:`walk_for` that also returns the recorder (commands and states per move; the
    ``memoryless`` check when ``twin``)."""
    from ..robot.simulate import simulate

    rec = _Recorder(policy_factory(params), twin)
    walk = simulate(street, rec, unit=params.unit, max_moves=params.max_moves,  # type: ignore[arg-type]
                    oracle=params.reading == "oracle")
    return walk, rec


def _street_check(street: Any, params: WalkParams) -> Decision:
    from ..streets.street import decide_street
    from ..streets.street_reference import decide_street_by_visibility

    a, b = decide_street(street), decide_street_by_visibility(street)
    figures = {"components": str(a.street).lower(), "visibility": str(b.street).lower()}
    if a.street == b.street:
        return Decision(Verdict("street-check", "holds",
                                f"both methods say {'street' if a.street else 'not a street'}",
                                figures))
    return Decision(Verdict("street-check", "refuted",
                            f"components: {a.reason}; direct visibility: {b.reason}", figures))


def decide(street: Any, claim: str, params: WalkParams | None = None, /) -> Decision:
    """Decide ``claim`` (an id of :data:`CLAIMS`) on ``street`` walked as ``params`` say.

    Walk claims on a polygon that is not a street are ``undecided`` (the paper's claims are
    about streets only).  ``det-ratio-9`` always walks the deterministic strategy and
    ``update-rules`` the oracle reading, whatever ``params`` say of those two fields."""
    from dataclasses import replace

    from ..streets.street import decide_street

    check_claim_id(claim)
    p = params or WalkParams()
    if claim == "street-check":
        return _street_check(street, p)
    if claim == "rand-ratio-5.33" and claim not in _DECIDERS:
        try:  # the certified expectation registers its decider on import
            from .. import expectation  # noqa: F401
        except ImportError:
            pass
    if claim in _DECIDERS:
        return _DECIDERS[claim](street, p)
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    if claim == "det-ratio-9":
        p = replace(p, strategy="deterministic")
    if claim == "update-rules":
        p = replace(p, reading="oracle")
    if claim.startswith("identify-"):
        p = replace(p, reading=claim.removeprefix("identify-"))
    if claim in ("rand-ratio-5.33", "lemma-angle", "memoryless"):
        return Decision(Verdict(claim, "undecided",
                                f"claim {claim} is not decided on a single walk yet"))
    walk = walk_for(street, p)
    by_id = {
        "target-behind": target_behind,
        "update-rules": update_rules,
        "terminates": terminates,
        "det-ratio-9": lambda w: ratio_at_most(w, "det-ratio-9", 9, "9"),
    }
    if claim.startswith("identify-"):
        return Decision(identify(walk, p.reading), walk)
    return Decision(by_id[claim](walk), walk)


# -- memoryless (paper abstract and section 2.3: "without memorizing any portion of the scene") --


def memoryless(street: Any, params: WalkParams, /) -> Decision:
    """Claim ``memoryless`` on the walk ``params`` describe.

    Checked at every observation of the walk: a fresh policy built with the same parameters and
    ``restore``-d to the original's ``state()`` (``g_l``, ``g_r``, the running funnel's stage,
    ``eps`` and side, the funnel count and the RNG state — nothing else) answers with the same
    command, or raises the same exception, ends in the same state, and holds no instance
    attribute that differs from the original's (the write-only diagnostic ``log`` aside).  So
    every decision is a function of the observation and that state.  Time: twice the walk's
    policy work.  A walk that ends early is checked on the observations it had.
    """
    from ..streets.street import decide_street

    claim = "memoryless"
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, params, twin=True)
    figures = {"observations": str(rec.checked), "outcome": walk.outcome}
    if rec.mismatch is not None:
        return Decision(Verdict(claim, "refuted", rec.mismatch, figures), walk)
    if rec.checked == 0 and not walk.reached:
        return Decision(Verdict(claim, "undecided", f"no observation checked; the walk ended "
                                f"{walk.outcome}", figures), walk)
    return Decision(Verdict(claim, "holds", f"{rec.checked} observations answered alike by a "
                            "restored twin", figures), walk)


# -- funnels of a recorded walk --------------------------------------------------------------


@dataclass(frozen=True)
class FunnelRun:
    """One funnel of a walk: the moves ``first..last`` (indices into ``walk.steps``) made while
    it ran, where it started and where it ended (the critical point, or ``t``), the path walked
    in it, the side of its last stage and its step factor (``u`` times ``2^eps``)."""

    index: int
    first: int
    last: int
    start: Any
    end: Any
    length: Any
    last_side_is_first: bool
    factor: Any


def funnel_runs(walk: Walk, rec: _Recorder, params: WalkParams, /) -> list[FunnelRun]:
    """The funnels of a recorded walk, from the policy's states (which move ran in which
    funnel, and at which stage).  Time O(moves)."""
    from ..numbers.algebraic import pow2

    runs: list[FunnelRun] = []
    cur: list[int] = []
    key = None

    def close() -> None:
        if not cur:
            return
        i0, i1 = cur[0], cur[-1]
        f = rec.records[i0][1].funnel
        last = rec.records[i1][1].funnel
        if f.factor is not None:
            factor = params.unit * f.factor
        else:
            factor = params.unit * pow2(f.eps) if f.eps else params.unit
        length = sum((walk.steps[i].record.length for i in cur), 0)
        runs.append(FunnelRun(len(runs), i0, i1, walk.steps[i0].record.start,
                              walk.steps[i1].record.stop, length, last.stage % 2 == 1, factor))
        cur.clear()

    for i in range(len(walk.steps)):
        st = rec.records[i][1] if i < len(rec.records) else None
        f = None if st is None else st.funnel
        k = None if f is None else st.funnels
        if f is None or k != key:
            close()
        if f is not None:
            cur.append(i)
        key = k
    close()
    return runs


def line_search_length(x: Any, on_first_side: bool, factor: Any, /, *, a1: Any = 1,
                       a2: Any = 3, ratio: Any = 2) -> Any:
    """Length of the paper's zig-zag on a line (opening angle pi) until it reaches the point at
    distance ``x > 0`` on the first side (``on_first_side``) or the other one: stage ``i`` walks
    ``factor * a_i`` (``a_1``, ``a_2``, ``a_i = ratio * a_{i-1}``), odd stages toward the first
    side.  Exact (:func:`~exactstreet.numbers.algebraic.sign`).  Based on: Baeza-Yates, Culberson and
    Rawlins' doubling walk, as the proof of the paper's Theorem 2 uses it."""
    pos, walked, i = 0, 0, 1
    target = x if on_first_side else -x
    while True:
        step = factor * (a1 if i == 1 else a2 * ratio ** (i - 2))
        d = 1 if i % 2 == 1 else -1
        ahead = d * (target - pos)
        if sign(ahead) >= 0 and sign(ahead - step) <= 0:
            return walked + ahead
        walked, pos, i = walked + step, pos + d * step, i + 1


def _distance(p: Any, q: Any) -> Any:
    from ..numbers.algebraic import sqrt

    return sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2)


# -- lemma-angle (paper Lemma 3 and its use in the proof of Theorem 4) -------------------------


def lemma_angle(street: Any, params: WalkParams, /) -> Decision:
    """Claim ``lemma-angle`` in the form the proof of the paper's Theorem 4 uses it: *the
    opening angle never exceeds pi, so the detour is at most the one at angle pi*.

    Checked on every funnel of the walk: the path the robot walks while the funnel runs is at
    most :func:`line_search_length` of the same zig-zag on a line (angle pi) for a target at the
    straight distance from the funnel's start to where it ends, on the side of its last stage.
    The monotone form (detour non-decreasing in the angle, over a family of streets) is
    :func:`lemma_angle_family`.  A walk without a funnel holds vacuously (said so)."""
    from ..streets.street import decide_street

    claim = "lemma-angle"
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, params)
    if not walk.reached:
        return Decision(Verdict(claim, "undecided", f"the walk ended {walk.outcome}"), walk)
    runs = funnel_runs(walk, rec, params)
    p = rec.policy
    for r in runs:
        x = _distance(r.start, r.end)
        line = line_search_length(x, r.last_side_is_first, r.factor, a1=p.a1, a2=p.a2,
                                  ratio=p.ratio)
        if sign(r.length - line) > 0:
            return Decision(Verdict(claim, "refuted",
                                    f"funnel {r.index + 1} (moves {r.first + 1}-{r.last + 1}): "
                                    f"the robot walks {to_decimal(r.length, 12)} where the line "
                                    f"search (angle pi) walks {to_decimal(line, 12)} for the "
                                    f"same distance {to_decimal(x, 12)}",
                                    {"funnel": str(r.index + 1),
                                     "path_in_funnel": to_decimal(r.length, 15),
                                     "line_search": to_decimal(line, 15),
                                     "distance": to_decimal(x, 15)}), walk)
    return Decision(Verdict(claim, "holds", f"{len(runs)} funnels, each within the line "
                            "search's path for its distance" if runs else
                            "no funnel on this walk (holds vacuously)",
                            {"funnels": str(len(runs))}), walk)


def opening_angle_cos(street: Any, gl: int, gr: int, at: Any, /) -> Any:
    """``cos`` of the opening angle at point ``at`` between the vertices ``gl`` and ``gr``
    (internal indices), exact (a quotient of square roots)."""
    V = street.polygon.vertices
    u = (V[gl][0] - at[0], V[gl][1] - at[1])
    w = (V[gr][0] - at[0], V[gr][1] - at[1])
    return (u[0] * w[0] + u[1] * w[1]) / (_distance(at, V[gl]) * _distance(at, V[gr]))


def lemma_angle_family(members: Any, params: WalkParams | None = None, /) -> Verdict:
    """Lemma 3 as a monotonicity over a family: ``members`` are streets that differ (by the
    caller's construction) only in the opening angle at ``s``; sorted by that angle, exactly
    (via its cosine at ``s`` between the robot's first ``g_l``, ``g_r``), the detours
    ``path - shortest`` must be non-decreasing.  Exact comparisons throughout; ``undecided`` if a
    walk does not reach ``t`` or ``s`` is not in a funnel."""
    import functools

    p = params or WalkParams()
    claim = "lemma-angle"
    rows = []
    for street in members:
        walk = walk_for(street, p)
        gl, gr = walk.start_policy
        if not walk.reached or gl is None or gr is None:
            return Verdict(claim, "undecided", f"a member's walk ended {walk.outcome} or s is "
                           "not in a funnel")
        at = street.polygon.vertices[street.s]
        rows.append((opening_angle_cos(street, gl, gr, at), walk.length - walk.shortest_length))
    # larger angle = smaller cosine
    rows.sort(key=functools.cmp_to_key(lambda a, b: -sign(a[0] - b[0])))
    for (c0, d0), (c1, d1) in zip(rows, rows[1:], strict=False):
        if sign(c0 - c1) != 0 and sign(d1 - d0) < 0:
            return Verdict(claim, "refuted",
                           f"opening angle arccos({to_decimal(c1, 8)}) > arccos("
                           f"{to_decimal(c0, 8)}) but the detour drops from "
                           f"{to_decimal(d0, 12)} to {to_decimal(d1, 12)}",
                           {"cos_small_angle": to_decimal(c0, 15),
                            "cos_large_angle": to_decimal(c1, 15),
                            "detour_small_angle": to_decimal(d0, 15),
                            "detour_large_angle": to_decimal(d1, 15)})
    return Verdict(claim, "holds", f"detour non-decreasing in the opening angle over "
                   f"{len(rows)} members", {"members": str(len(rows))})


# -- corrected statements (not the paper's; checked as their own properties) -------------------

#: Statements exactstreet checks where a claim of the paper fails (see proofs/README.md).
CORRECTED: dict[str, str] = {
    "det-ratio-9-additive": "deterministic path <= 9 x shortest path + 2u x (number of funnels)",
}


def det_ratio_additive(street: Any, params: WalkParams | None = None, /) -> Decision:
    """``det-ratio-9-additive``: path <= 9 * shortest + 2 * u * F (F = funnels started).

    Why 2u: on a line, the zig-zag 1, 3, 6, 12, ... (units u) reaching a point at distance
    ``x < u`` behind its first move walks ``2u + x <= 9x + 2u``, and ``2u - 8x -> 2u`` as
    ``x -> 0``, so no smaller additive constant per funnel works; for ``x >= u`` the path is
    below ``9x`` (proofs/derivations/line_search.py).  That this carries over to streets, one
    term per funnel, is *tested, not proved*."""
    from dataclasses import replace

    from ..streets.street import decide_street

    claim = "det-ratio-9-additive"
    p = replace(params or WalkParams(), strategy="deterministic")
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, p)
    if not walk.reached:
        return Decision(_undecided(claim, walk), walk)
    F = rec.policy.state().funnels
    bound = 9 * walk.shortest_length + 2 * p.unit * F
    figures = {"path_length": to_decimal(walk.length, 15),
               "shortest_length": to_decimal(walk.shortest_length, 15),
               "funnels": str(F), "unit": str(p.unit), "bound": to_decimal(bound, 15)}
    if sign(walk.length - bound) <= 0:
        return Decision(Verdict(claim, "holds", f"path {figures['path_length']} <= 9 x "
                                f"{figures['shortest_length']} + 2u x {F}", figures), walk)
    return Decision(Verdict(claim, "refuted", f"path {figures['path_length']} > 9 x "
                            f"{figures['shortest_length']} + 2u x {F}", figures), walk)


register("memoryless", memoryless)
register("lemma-angle", lemma_angle)


# -- scope: is a verdict about the paper, or about a reading, a variant, a degeneracy? ----------
# (issue 17; docs/semantics.md, "General position and the scope of a verdict")

#: The scope kinds, in the order a verdict's scope is decided (``unscoped``: a verdict with no
#: instance to decide it from, such as a family's).
SCOPES = ("variant", "reading", "degeneracy", "paper", "unscoped")


def degeneracies(street: Any, walk: Walk | None = None, /) -> list[str]:
    """The departures from general position of ``street`` (and, when given, of ``walk``) that
    the paper's model does not include (docs/semantics.md), each named; ``[]``: general.

    * **G1** the start ``s`` (a vertex) lies on no critical segment but its own: no inflection
      ray of another vertex, no bitangent complement of a pair without ``s``, no target line
      (the ray beyond a reflex vertex away from ``t``) — each as the segment from its origin
      to where it leaves the polygon.  There the robot would start on a line where the gaps
      change (two gaps on one ray, a gap seen edge-on).  Collinearities elsewhere matter only
      where the walk meets them, which G2 decides.
    * **G2** at every point of the walk that is not a polygon vertex, the events lie on one
      critical segment, except one split and one disappearance at one point, which the paper
      includes ("the split and disappearance events may occur concurrently", section 2.3).  At
      a reached vertex all of its lines meet: inherent to the motion, not a degeneracy.

    Flat (straight-angle) vertices are no degeneracy: the sensor sees one edge, and ``s`` may
    be any boundary point in the paper.  Exact (rational tests).  Time O(L) for ``L``
    critical segments, plus the walk's events."""
    from ..geometry.critical import critical_lines
    from ..robot.world import World, _on_segment

    P = street.polygon
    V = P.vertices
    inp = P.input_index
    out: list[str] = []
    segs: list[tuple[str, tuple[int, ...], Any, Any]] = []
    for c in critical_lines(P):
        segs.append((c.kind, tuple(c.vertices), c.origin, c.exit.point))
    world = World(street, record_truth=False)
    for a, b in world.target_lines:
        w = next(i for i in range(P.n) if V[i] == a)
        segs.append(("target", (w, street.t), a, b))
    for kind, own, a, b in segs:
        for k in (street.s,):
            if k in own or not _on_segment(V[k], a, b):
                continue
            what = {"inflection": f"the inflection ray of {inp(own[0])}",
                    "bitangent": f"the bitangent line ({inp(own[0])}, {inp(own[1])})",
                    "target": f"the target line beyond {inp(own[0])}"}[kind]
            out.append(f"s ({inp(k)}) lies on {what}")
    if walk is not None:
        for i, step in enumerate(walk.steps):
            r = step.record
            for where, pt in (("start", r.start), ("stop", r.stop)):
                evs = [e for e in r.events if e.point is pt or e.point == pt]
                if not evs or (not any(hasattr(c, "summary") for c in pt)
                               and any(V[k] == (pt[0], pt[1]) for k in range(P.n))):
                    continue
                lines = {id(e.line) for e in evs if e.line is not None}
                if any(e.kind in ("target-seen", "target-lost") for e in evs):
                    lines.add(-1)
                kinds = sorted(e.kind for e in evs)
                if len(lines) >= 2 and kinds != ["disappearance", "split"]:
                    out.append(f"move {i + 1}: {len(evs)} events ({', '.join(kinds)}) on "
                               f"{len(lines)} critical segments at one point ({where})")
    return list(dict.fromkeys(out))


def scope_of(verdict: Any, /, *, street: Any = None, walk: Walk | None = None,
             reading: str | None = None, arrival: str | None = None) -> tuple[str, str]:
    """``(kind, detail)``: what a verdict speaks about (:data:`SCOPES`).

    ``variant`` — walked with a rule that is not the paper's (``arrival="restart"``);
    ``reading`` — the robot named ``g_l``/``g_r`` with a labels-only reading of exactstreet's
    (``scan``, ``adjacent``; the paper defines them as the most advanced non-primitive gaps,
    the ``oracle``), or the claim is about such a reading (``identify-*``);
    ``degeneracy`` — the instance or walk departs from general position in a way the paper's
    model does not include (:func:`degeneracies`, named in ``detail``);
    ``paper`` — none of these: a refutation of this scope refutes the paper.
    ``reading``/``arrival`` default to what ``walk.policy`` names; ``verdict`` may be a
    :class:`Verdict` or a :class:`Decision` (its walk is used)."""
    walk = walk if walk is not None else getattr(verdict, "walk", None)
    v = getattr(verdict, "verdict", verdict)
    if walk is not None:
        parts = walk.policy.split("/")
        reading = reading or (parts[1] if len(parts) > 1 else None)
        arrival = arrival or ("restart" if parts[-1] == "restart" else "rules")
        street = street if street is not None else walk.street
    exp = getattr(verdict, "expectation", None)
    if exp is not None:
        reading = reading or exp.reading
        street = street if street is not None else exp.street
    degen = [] if street is None else degeneracies(street, walk)
    extra = f"; also: {'; '.join(degen)}" if degen else ""
    if arrival == "restart":
        return "variant", "arrival=restart (not the paper's rule at a reached vertex)" + extra
    if v.claim.startswith("identify-") or (reading is not None and reading != "oracle"):
        r = v.claim.removeprefix("identify-") if v.claim.startswith("identify-") else reading
        return "reading", f"the labels-only reading {r!r}" + extra
    if degen:
        return "degeneracy", "; ".join(degen)
    if street is None:
        return "unscoped", "no instance or walk to decide the scope from (a family verdict)"
    return "paper", "general position, the paper's rules and g_l, g_r"
