"""Certificates: the pipeline's verdicts written with the exact data an independent checker needs.

Based on: docs/design.md sections 1, 3 and 5; the format is ``docs/certificates.md`` and the JSON
Schema ``exactstreet/certificates/schemas/certificate-1.schema.json``; :mod:`exactstreet.checker`
re-derives every verdict from a certificate with its own code (standard library only).

One certificate holds one instance (the polygon's input vertices as exact strings, ``s``, ``t``,
input indices) and a list of claim entries.  A walk claim's entry carries the walk as
*constructions*, not as the pipeline's numbers: each path vertex is a polygon vertex, a metric
step of a stated exact length toward a vertex, or the crossing of the motion toward a vertex
with the rational line of a listed event.  The checker rebuilds each point from that, so a point
lies on its critical line by construction and no exact zero test is ever needed; the pipeline's
coordinates are kept only as 15-digit decimals (``approx``) that the checker compares with its
own construction.  Lengths and the ratio are stated as rational enclosures (strictly containing
the value) and as the verdict's figures.

``rand-ratio-5.33`` (the certified expectation, :mod:`exactstreet.expectation`) is certified by
its subdivision instead of one walk: every box (coins and step-factor intervals) with its
probability and proved contribution and, for a decided box, its walk re-run over the whole box
and written as constructions in the step factors ``m_k`` (a metric step's length is its funnel
stage's ``a_i u m_k``, which the checker derives itself); docs/certificates.md, "The certified
expectation".

Time: O(m) records for a walk of ``m`` moves, plus one exact line search per event stop (over
the O(n + r^2) critical and target segments); for ``rand-ratio-5.33`` one parametric walk per
decided box (and the expectation itself again when the decision does not carry it).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from ..claims.walks import Decision, WalkParams
from ..errors import InputError
from ..files import strict_json_loads
from ..geometry.kernel import orientation
from ..numbers.algebraic.real import enclosure, is_real, to_decimal
from ..numbers.rational import Q, rational_to_str
from ..robot.sensor import MoveToTarget, MoveToward
from ..robot.world import World
from ..streets.formats import input_vertices

__all__ = ["CERTIFIABLE", "CERT_VERSION", "FORMAT", "certificate_for", "dumps",
           "load_certificate", "write_certificate"]

#: Version of the certificate format written here (``docs/certificates.md``).
CERT_VERSION = 1
#: The ``format`` field of every certificate.
FORMAT = "exactstreet-certificate"
#: Claims whose entries the checker re-derives (any claim may be certified ``undecided``).
CERTIFIABLE = ("det-ratio-9", "rand-ratio-5.33-draw", "terminates", "target-behind",
               "update-rules", "identify-scan", "identify-adjacent", "rand-ratio-5.33",
               "det-ratio-9-additive")
#: The claim certified by its expectation's subdivision, not by one walk.
EXPECTATION_CLAIM = "rand-ratio-5.33"

#: Bits of the stated enclosures of lengths and ratios.
_ENCLOSURE_BITS = 64
#: Digits of the approximate coordinates and figures.
_DIGITS = 15


def _q(x: Any) -> str:
    return rational_to_str(Q(x))


def _enclosure(x: Any) -> list[str]:
    """Rationals strictly around ``x`` (so the checker's intervals always separate)."""
    lo, hi = enclosure(x, _ENCLOSURE_BITS)
    pad = Q(1, 1 << _ENCLOSURE_BITS)
    return [_q(lo - pad), _q(hi + pad)]


def effective_params(claim: str, p: WalkParams) -> WalkParams:
    """The parameters :func:`exactstreet.claims.decide` actually walks ``claim`` with (it fixes
    the strategy of ``det-ratio-9``, the reading of ``update-rules`` and ``identify-<r>``)."""
    from dataclasses import replace

    if claim == "det-ratio-9":
        return replace(p, strategy="deterministic")
    if claim in ("rand-ratio-5.33-draw", "rand-ratio-5.33"):
        return replace(p, strategy="randomized")
    if claim == "update-rules":
        return replace(p, reading="oracle")
    if claim.startswith("identify-"):
        return replace(p, reading=claim.removeprefix("identify-"))
    return p


def _params_json(p: WalkParams) -> dict[str, Any]:
    def text(v: Any) -> Any:
        if v is None or isinstance(v, (str, int)) and not isinstance(v, bool):
            return v
        return _q(v)
    return {"strategy": p.strategy, "reading": p.reading, "unit": text(p.unit),
            "eps": text(p.eps), "first": p.first, "seed": text(p.seed),
            "max_moves": p.max_moves, "arrival": p.arrival}


def _stop_node(P: Any, r: Any, lines: Sequence[Any], events: Sequence[dict[str, Any]],
               inp: Any) -> dict[str, Any]:
    """The construction of the move ``r``'s stop when it is a polygon vertex or the crossing
    of the line of one of its events; ``{}`` otherwise (a metric step, which the caller
    writes).  A line the motion runs along does not cut it: its crossing is undefined."""
    k = _vertex_of(P, r.stop)
    if k is not None:
        return {"at": "vertex", "vertex": inp(k)}
    if r.reason == "event":
        for j, line in enumerate(lines):  # the event whose line passes through the stop
            if line is not None and events[j]["at"] == "stop" and \
                    orientation(line[0], line[1], r.stop) == 0 and \
                    orientation(line[0], line[1], r.start) != 0:
                return {"at": "cross", "toward": inp(r.toward), "event": j}
    return {}


def _vertex_of(P: Any, point: Any) -> int | None:
    if any(is_real(c) for c in point):
        return None
    for k, v in enumerate(P.vertices):
        if v == (Q(point[0]), Q(point[1])):
            return k
    return None


def _same_point(a: Any, b: Any) -> bool:
    if a is b:
        return True
    return all(x is y or x == y for x, y in zip(a, b, strict=True))


def _line_through(world: World, point: Any, preferred: Sequence[tuple[Any, Any]]) \
        -> tuple[Any, Any] | None:
    """A rational segment of the world's critical or target segments through ``point``
    (exact tests of the pipeline; the checker re-derives the point on it by construction)."""
    cands = list(preferred) + [(a, b) for kind, _, a, b in world.segs if kind != "vertex"]
    for a, b in cands:
        if a != b and orientation(a, b, point) == 0:
            return a, b
    return None


#: The strategy's stage lengths ``a_i`` (units of ``u m_k``) that a certificate can name: the
#: paper's ``a_1 = 1``, ``a_2 = 3``, ``a_i = 2 a_{i-1}`` (the checker derives them itself).
_MAX_STAGE = 512


def _stage_index(length: Any) -> int | None:
    a = Q(length.numerator, length.denominator)
    if a == 1:
        return 1
    q, i = Q(3), 2
    while q <= a and i <= _MAX_STAGE:
        if q == a:
            return i
        q, i = q * 2, i + 1
    return None


def _stage_record(cmd: MoveToward, stage: dict[str, Any] | None, funnels: int, toward: Any,
                  g_before: tuple[Any, Any], i: int) -> tuple[dict[str, Any], int]:
    """The funnel stage of a stage command (a fresh stage of length ``a_i``, or a resumed
    one): its funnel (numbered in the order the funnels start), index and side (of the
    robot's ``g_before`` that the move heads for)."""
    side = "right" if toward == g_before[1] else "left" if toward == g_before[0] else None
    if side is None:
        raise InputError(f"move {i + 1}: a funnel stage toward neither g_l nor g_r",
                         field="walk")
    if cmd.resume:
        if stage is None:
            raise InputError(f"move {i + 1}: a resumed stage with no running stage",
                             field="walk")
        return {**stage, "side": side}, funnels
    idx = _stage_index(cmd.length)
    if idx is None:
        raise InputError(f"move {i + 1}: the step length {cmd.length} is not a stage length "
                         "a_i of the paper (a certificate needs the paper's stages)",
                         field="walk")
    if idx == 1:
        return {"funnel": funnels, "index": 1, "side": side}, funnels + 1
    if stage is None or stage["index"] != idx - 1:
        raise InputError(f"move {i + 1}: stage {idx} does not follow stage {idx - 1}",
                         field="walk")
    return {"funnel": stage["funnel"], "index": idx, "side": side}, funnels


def _events_json(P: Any, world: Any, r: Any, i: int, inp: Any,
                 target_segs: list[tuple[Any, Any]]) -> tuple[list[dict[str, Any]],
                                                              list[tuple[Any, Any] | None]]:
    """The events of move ``i`` (record ``r``) as certificate JSON, and the line each one lies
    on: its critical line, or for a target event off a vertex the target segment through its
    point (one of ``target_segs``), else none.  Every event is at the move's start or stop."""
    events: list[dict[str, Any]] = []
    lines: list[tuple[Any, Any] | None] = []
    for e in r.events:
        line = None
        if e.line is not None:
            line = (e.line.origin, e.line.exit.point)
        elif e.kind in ("target-seen", "target-lost") and _vertex_of(P, e.point) is None:
            line = _line_through(world, e.point, target_segs)
        lines.append(line)
        where = "stop" if _same_point(e.point, r.stop) else \
            "start" if _same_point(e.point, r.start) else None
        if where is None:
            raise InputError(f"move {i + 1}: an event at neither end of the move", field="walk")
        events.append({"kind": e.kind, "at": where,
                       "vertices": [inp(v) for v in e.vertices],
                       "line": None if line is None else
                       [[_q(line[0][0]), _q(line[0][1])], [_q(line[1][0]), _q(line[1][1])]]})
    return events, lines


def _walk_json(street: Any, params: WalkParams, walk: Any) -> dict[str, Any]:
    P = street.polygon
    inp = P.input_index
    unit = walk.unit
    if is_real(unit):
        raise InputError("a certificate needs a rational step unit", field="unit")
    world = World(street, unit=unit, record_truth=False, lazy_lines=False)
    path: list[dict[str, Any]] = [{"at": "vertex", "vertex": inp(street.s)}]
    moves: list[dict[str, Any]] = []
    #: the running funnel stage (funnel, index, side) and the number of funnels started
    stage: dict[str, Any] | None = None
    funnels = 0

    def pair(v: tuple[int | None, int | None]) -> list[int | None]:
        return [None if x is None else inp(x) for x in v]

    def truth_json(tr: Any, at_stop: bool) -> dict[str, Any] | None:
        if tr is None:
            return None
        return {"target_visible": bool(tr.target_visible),
                "hiding": None if tr.target_vertex is None else inp(tr.target_vertex),
                "extremes": pair((tr.v_l, tr.v_r)),
                # the paper's g_l, g_r: Klein's ranking over the non-primitive gaps (update-rules)
                "non_primitive": pair((tr.g_l, tr.g_r)) if tr.paper_known else None,
                "at_stop": at_stop}

    for i, step in enumerate(walk.steps):
        r = step.record
        cmd = r.command
        if isinstance(cmd, MoveToward) and (cmd.resume or cmd.length is not None):
            stage, funnels = _stage_record(cmd, stage, funnels, r.toward,
                                           step.policy_before, i)
        else:
            stage = None
        events, lines = _events_json(P, world, r, i, inp, [
            (a, b) for kind, _, a, b in world.segs if kind == "target"])
        node = _stop_node(P, r, lines, events, inp)
        if not node:
            if stage is None:
                raise InputError(f"move {i + 1}: a stop that is neither a vertex, a crossing "
                                 "of an event's line nor a funnel stage's metric step",
                                 field="walk")
            # its length a_i u m_k is derived by the checker from the stage and the params
            node = {"at": "step", "toward": inp(r.toward)}
        node["approx"] = [to_decimal(c, _DIGITS) for c in r.stop]
        path.append(node)
        at_stop = r.reason == "reached"
        moves.append({
            "command": "to-target" if isinstance(cmd, MoveToTarget) else "toward",
            "toward": None if r.toward is None else inp(r.toward),
            "reason": r.reason,
            "events": events,
            "g_before": pair(step.policy_before),
            "g": pair(step.policy_after),
            "truth": truth_json(r.truth, at_stop),
            "stage": None if stage is None else {
                "funnel": stage["funnel"], "index": stage["index"], "side": stage["side"],
                "resume": bool(cmd.resume)},  # the checker re-derives the arrival rule from it
        })
    out: dict[str, Any] = {
        "policy": walk.policy,
        "unit": _q(unit),
        "outcome": walk.outcome,
        "reached": bool(walk.reached),
        "path": path,
        "moves": moves,
        "start": {"g": pair(walk.start_policy), "truth": truth_json(walk.start_truth, True)},
        "length": _enclosure(walk.length),
    }
    if walk.reached:
        out["shortest"] = {"vertices": [inp(v) for v in walk.shortest],
                           "length": _enclosure(walk.shortest_length)}
        out["ratio"] = _enclosure(walk.ratio)
    return out


# -- the certified expectation (rand-ratio-5.33) ------------------------------------------


def _arb_ends(b: Any) -> tuple[Any, Any]:
    """Exact dyadic rationals below and above every point of the finite arb ball ``b``."""
    def dyadic(x: Any) -> Any:
        m, e = x.man_exp()
        m, e = int(m), int(e)
        return Q(m * (1 << e)) if e >= 0 else Q(m, 1 << -e)
    return dyadic(b.mid()) - dyadic(b.rad()), dyadic(b.mid()) + dyadic(b.rad())


def _expectation_for(street: Any, params: WalkParams, decision: Decision) -> Any:
    """The :class:`~exactstreet.expectation.Expectation` the verdict was read from: the
    decision's own when it carries one (``decision.expectation``), else computed again exactly
    as :func:`~exactstreet.expectation.rand_ratio_decider` does (refined until decided, down to
    ``tol = 1e-9``)."""
    from .. import expectation

    e = getattr(decision, "expectation", None)
    if e is not None and not any(p.kind == "renewal" for p in e.pieces):
        return e

    def decided(lo: Any, hi: Any) -> bool:
        return hi is None or expectation.compare_enclosure(lo, hi) != "undecided"

    return expectation.expected_ratio(street, reading=params.reading, unit=params.unit,
                                      tol=Q(1, 10**9), max_moves=params.max_moves,
                                      stop=decided, arrival=params.arrival,
                                      # the checker re-derives no renewal piece
                                      renewal=False, range_split=False)


def _box_trace(street: Any, box: Any, reading: str, unit: Any, max_moves: int,
               inp: Any, arrival: str = "rules") -> dict[str, Any]:
    """The walk of one decided box, written as constructions in the step factors ``m_k``.

    The walk is run again over the whole box exactly as the expectation runs it
    (:func:`exactstreet.expectation.walk.walk_box`: the paper's policy with placeholder ``eps`` per
    funnel, the world :class:`~exactstreet.expectation.walk.ParamWorld` that walks a stage of
    funnel ``k`` as ``a_i u m_k``), keeping each command and the policy's funnel stage.
    Raises :class:`~exactstreet.errors.InputError` when the box's walk no longer decides (the
    expectation changed under the certificate)."""
    from ..expectation.enclosures import PLACEHOLDER as placeholder
    from ..expectation.walk import ParamWorld as world_cls
    from ..numbers.algebraic.pieces import PieceContext, substitute
    from ..numbers.algebraic.real import SplitNeeded, param
    from ..policies import FunnelStrategy

    ms = [param(f"m{k + 1}", a, b) for k, (a, b) in enumerate(zip(box.lo, box.hi,
                                                                  strict=True))]
    schedule = [(Fraction(k + 1, placeholder), c) for k, c in enumerate(box.coins)]
    funnel_of = {e: k for k, (e, _) in enumerate(schedule)}
    policy = FunnelStrategy(reading, randomized=True, schedule=schedule,
                            arrival=arrival)  # type: ignore[arg-type]
    world = world_cls(street, unit=unit, oracle=reading == "oracle",
                      record_truth=reading == "oracle", lazy_lines=False)
    world.factors = {e: m for (e, _), m in zip(schedule, ms, strict=True)}
    centre = [(m, (a + b) / 2) for m, a, b in zip(ms, box.lo, box.hi, strict=True)]
    P = street.polygon
    try:
        with PieceContext(fork=False):
            steps: list[tuple[Any, Any, Any, frozenset[int]]] = []
            obs = world.observe()
            cmd = policy.start(obs)
            for _ in range(max_moves):
                stage = policy.state().funnel
                obs = world.execute(cmd)
                steps.append((cmd, stage, world.trace[-1], world.on))
                if world.at_target():
                    break
                cmd = policy.step(obs)
            else:
                raise InputError(f"a box's walk does not reach t within {max_moves} moves",
                                 field="claim")
            path: list[dict[str, Any]] = [{"at": "vertex", "vertex": inp(street.s)}]
            moves: list[dict[str, Any]] = []
            for i, (cmd, stage, r, on) in enumerate(steps):
                events, lines = _events_json(P, world, r, i, inp, [
                    (world.segs[j][2], world.segs[j][3]) for j in sorted(on)
                    if world.segs[j][0] == "target"])
                is_stage = isinstance(cmd, MoveToward) and cmd.eps in funnel_of
                node = _stop_node(P, r, lines, events, inp)
                if not node:
                    if not is_stage:
                        raise InputError(f"move {i + 1}: a stop that is neither a vertex, a "
                                         "crossing nor a funnel stage's metric step",
                                         field="walk")
                    node = {"at": "step", "toward": inp(r.toward)}
                if node["at"] != "vertex":
                    node["approx"] = [to_decimal(substitute(c, centre), _DIGITS)
                                      for c in r.stop]
                path.append(node)
                move: dict[str, Any] = {
                    "command": "to-target" if isinstance(cmd, MoveToTarget) else "toward",
                    "toward": None if r.toward is None else inp(r.toward),
                    "reason": r.reason, "events": events, "stage": None}
                if is_stage:
                    assert stage is not None
                    side = stage.first if stage.stage % 2 == 1 else (
                        "left" if stage.first == "right" else "right")
                    move["stage"] = {"funnel": funnel_of[cmd.eps], "index": int(stage.stage),
                                     "side": side, "resume": bool(cmd.resume)}
                moves.append(move)
    except SplitNeeded as exc:
        raise InputError(f"the walk of box {box.to_json()} does not decide over the box "
                         f"({exc})", field="claim") from None
    return {"reached": True, "path": path, "moves": moves}


def _expectation_json(street: Any, params: WalkParams, decision: Decision) -> dict[str, Any]:
    """The entry's ``expectation``: the subdivision (each box's coins, ``m`` intervals, kind,
    probability, proved contribution and ratio range) and, for every decided box, its walk
    as constructions in the step factors; the shortest path once (docs/certificates.md, "The
    certified expectation")."""
    import flint

    from ..expectation.enclosures import PREC
    from ..geometry.shortest_path import shortest_path

    e = _expectation_for(street, params, decision)
    if e.verdict().status != decision.verdict.status:
        raise InputError(f"the expectation computed again says {e.verdict().status}, the "
                         f"verdict {decision.verdict.status}", field="claim")
    if is_real(e.unit):
        raise InputError("a certificate needs a rational step unit", field="unit")
    P = street.polygon
    inp = P.input_index
    sp = shortest_path(P, street.s, street.t)
    pieces = []
    for p in e.pieces:
        with flint.ctx.workprec(PREC):
            plo, phi = _arb_ends(p.box.probability())
        rec: dict[str, Any] = {**p.box.to_json(), "kind": p.kind, "lo": _q(p.lo),
                               "hi": None if p.hi is None else _q(p.hi),
                               "probability": [_q(plo), _q(phi)],
                               "ratio": None if p.ratio_lo is None or p.ratio_hi is None
                               else [_q(p.ratio_lo), _q(p.ratio_hi)]}
        if p.kind in ("exact", "taylor"):
            rec["walk"] = _box_trace(street, p.box, e.reading, e.unit, params.max_moves, inp,
                                     params.arrival)
        pieces.append(rec)
    return {"reading": e.reading, "unit": _q(e.unit),
            "enclosure": [_q(e.lo), None if e.hi is None else _q(e.hi)],
            "shortest": {"vertices": [inp(v) for v in sp],
                         "length": _enclosure(e.shortest_length)},
            "pieces": pieces}


def certificate_for(street: Any, entries: Sequence[tuple[str, WalkParams, Decision]], *,
                    extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """One certificate for ``street`` and its claim entries ``(claim_id, params, decision)``.

    A claim of :data:`CERTIFIABLE` with a walk gets the walk's constructions; a decided
    ``rand-ratio-5.33`` gets its expectation's subdivision (``expectation``: the decision's
    ``expectation`` attribute when present, else computed again as its decider does); an
    ``undecided`` verdict of any claim is written without a walk (it asserts nothing to
    check).  Any other entry raises :class:`~exactstreet.errors.InputError` naming
    ``claim``: the checker could not re-derive it, and a certificate that cannot be checked is
    not issued.
    ``extra`` (JSON-ready, exact strings) is stored unchecked under ``"extra"``.
    """
    P = street.polygon
    verts = input_vertices(P)
    cert: dict[str, Any] = {
        "format": FORMAT,
        "version": CERT_VERSION,
        "instance": {"vertices": [[_q(x), _q(y)] for x, y in verts],
                     "s": P.input_index(street.s), "t": P.input_index(street.t)},
        "claims": [],
    }
    for idx, (claim, params, decision) in enumerate(entries):
        v = decision.verdict
        entry: dict[str, Any] = {
            "claim": claim,
            "params": _params_json(effective_params(claim, params)),
            "verdict": {"claim": v.claim, "status": v.status, "detail": v.detail,
                        "figures": dict(v.figures)},
        }
        if v.status == "refuted":  # informative: whose failure it is (docs/semantics.md)
            from ..claims.scope import scope_of

            ep = effective_params(claim, params)
            kind, why = scope_of(decision, street=street, reading=ep.reading,
                                 arrival=ep.arrival)
            entry["verdict"]["scope"] = {"kind": kind, "detail": why}
        if v.claim != claim:
            raise InputError(f"entries[{idx}]: the verdict is for {v.claim!r}, not {claim!r}",
                             field="claim")
        if claim == EXPECTATION_CLAIM and v.status != "undecided":
            entry["expectation"] = _expectation_json(street, effective_params(claim, params),
                                                     decision)
        elif decision.walk is not None and claim in CERTIFIABLE:
            entry["walk"] = _walk_json(street, params, decision.walk)
        elif v.status != "undecided":
            raise InputError(f"entries[{idx}]: claim {claim!r} with a {v.status} verdict "
                             f"cannot be certified (certifiable: {', '.join(CERTIFIABLE)})",
                             field="claim")
        cert["claims"].append(entry)
    if extra is not None:
        cert["extra"] = extra
    return cert


def dumps(cert: dict[str, Any]) -> str:
    """The certificate as JSON text (indented; refuses floats: certificates are exact)."""
    def no_float(o: Any, where: str) -> None:
        if isinstance(o, float):
            raise TypeError(f"float in a certificate at {where}")
        if isinstance(o, dict):
            for k, x in o.items():
                no_float(x, f"{where}.{k}")
        elif isinstance(o, list):
            for i, x in enumerate(o):
                no_float(x, f"{where}[{i}]")
    no_float(cert, "$")
    return json.dumps(cert, indent=1) + "\n"


def write_certificate(path: str | os.PathLike[str], cert: dict[str, Any]) -> None:
    """Write ``cert`` atomically (:func:`exactstreet.files.write_atomic`)."""
    from ..files import write_atomic

    write_atomic(path, dumps(cert))


def load_certificate(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a certificate; :class:`~exactstreet.errors.InputError` naming the field when it is
    not readable JSON of this format and version (the content is *checked* by the checker)."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise InputError(f"{path}: file not found", field="file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read: {exc}", field="file") from None

    def no_float(s: str) -> Any:
        raise ValueError(f"float literal {s}: certificate numbers are exact strings")
    try:
        # a repeated key is refused (named), as in every input file: files.strict_json_loads
        cert = strict_json_loads(text, parse_float=no_float, parse_constant=no_float)
    except ValueError as exc:
        raise InputError(f"{path}: not certificate JSON: {exc}", field="file") from None
    if not isinstance(cert, dict):
        raise InputError(f"{path}: a certificate is a JSON object", field="$")
    if cert.get("format") != FORMAT:
        raise InputError(f"{path}: format: expected {FORMAT!r}", field="format")
    if cert.get("version") != CERT_VERSION:
        raise InputError(f"{path}: version: expected {CERT_VERSION}, got "
                         f"{cert.get('version')!r}", field="version")
    for key, kind in (("instance", dict), ("claims", list)):
        if not isinstance(cert.get(key), kind):
            raise InputError(f"{path}: {key}: missing or not a {kind.__name__}", field=key)
    return cert
