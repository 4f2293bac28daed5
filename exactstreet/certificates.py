"""Certificates: the pipeline's verdicts written with the exact data an independent checker needs.

Based on: DESIGN.md sections 1, 3 and 5; the format is ``docs/certificates.md`` and the JSON
Schema ``exactstreet/schemas/certificate-1.schema.json``; :mod:`exactstreet.checker` re-derives
every verdict from a certificate with its own code (standard library only).

One certificate holds one instance (the polygon's input vertices as exact strings, ``s``, ``t``,
input indices) and a list of claim entries.  A walk claim's entry carries the walk as
*constructions*, not as the pipeline's numbers: each path vertex is a polygon vertex, a metric
step of a stated exact length toward a vertex, or the crossing of the motion toward a vertex
with the rational line of a listed event.  The checker rebuilds each point from that, so a point
lies on its critical line by construction and no exact zero test is ever needed; the pipeline's
coordinates are kept only as 15-digit decimals (``approx``) that the checker compares with its
own construction.  Lengths and the ratio are stated as rational enclosures (strictly containing
the value) and as the verdict's figures.

Time: O(m) records for a walk of ``m`` moves, plus one exact line search per event stop (over
the O(n + r^2) critical and target segments).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from typing import Any

from .algebraic import enclosure, is_real, orientation, to_decimal
from .claims import Decision, WalkParams
from .errors import InputError
from .formats import input_vertices
from .rational import Q, rational_to_str
from .sensor import MoveToTarget, MoveToward
from .world import World

__all__ = ["CERTIFIABLE", "CERT_VERSION", "FORMAT", "certificate_for", "dumps",
           "load_certificate", "write_certificate"]

#: Version of the certificate format written here (``docs/certificates.md``).
CERT_VERSION = 1
#: The ``format`` field of every certificate.
FORMAT = "exactstreet-certificate"
#: Claims whose entries the checker re-derives (any claim may be certified ``undecided``).
CERTIFIABLE = ("det-ratio-9", "rand-ratio-5.33-draw", "terminates", "target-behind",
               "update-rules", "identify-scan", "identify-adjacent")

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


class _Exprs:
    """The expression table (``docs/certificates.md``): nodes refer to earlier nodes only."""

    def __init__(self) -> None:
        self.nodes: list[list[Any]] = []

    def add(self, node: list[Any]) -> int:
        self.nodes.append(node)
        return len(self.nodes) - 1

    def rational(self, q: Any) -> int:
        return self.add(["q", _q(q)])

    def step_limit(self, unit: Any, cmd: MoveToward) -> int:
        """The world's length limit of a fresh metric move (``World.execute``):
        ``length * unit * factor``, ``length * unit`` or ``length * unit * 2^eps``."""
        assert cmd.length is not None
        base = Q(unit) * Q(cmd.length.numerator, cmd.length.denominator)
        if cmd.factor is not None:
            return self.rational(base * Q(cmd.factor.numerator, cmd.factor.denominator))
        if not cmd.eps:
            return self.rational(base)
        # 2^(a/b) = 2^q * root(2, b)^r with a = q b + r: the form pow2 builds
        a, b = int(cmd.eps.numerator), int(cmd.eps.denominator)
        q, r = divmod(a, b)
        k = self.rational(base * Q(2) ** q)
        two = self.rational(2)
        rt = self.add(["root", two, b])
        pw = self.add(["pow", rt, r])
        return self.add(["*", k, pw])


def effective_params(claim: str, p: WalkParams) -> WalkParams:
    """The parameters :func:`exactstreet.claims.decide` actually walks ``claim`` with (it fixes
    the strategy of ``det-ratio-9``, the reading of ``update-rules`` and ``identify-<r>``)."""
    from dataclasses import replace

    if claim == "det-ratio-9":
        return replace(p, strategy="deterministic")
    if claim == "rand-ratio-5.33-draw":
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
            "max_moves": p.max_moves}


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


def _walk_json(street: Any, params: WalkParams, walk: Any) -> dict[str, Any]:
    P = street.polygon
    inp = P.input_index
    unit = walk.unit
    if is_real(unit):
        raise InputError("a certificate needs a rational step unit", field="unit")
    world = World(street, unit=unit, record_truth=False)
    ex = _Exprs()
    path: list[dict[str, Any]] = [{"at": "vertex", "vertex": inp(street.s)}]
    moves: list[dict[str, Any]] = []
    #: the current length limit: its command until a step stop writes it, then its expression
    limit: Any = None
    spent: list[int] = []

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
        in_place = r.reason == "reached" and not is_real(r.length) and r.length == 0
        limited = False
        if isinstance(cmd, MoveToward) and not in_place:
            if cmd.resume:
                limited = limit is not None
            elif cmd.length is not None:
                # the expression is written only when a step stop uses it (below)
                limit, spent, limited = cmd, [], True
        events = []
        lines: list[tuple[Any, Any] | None] = []
        for e in r.events:
            line = None
            if e.line is not None:
                line = (e.line.origin, e.line.exit.point)
            elif e.kind in ("target-seen", "target-lost") and _vertex_of(P, e.point) is None:
                line = _line_through(world, e.point,
                                     [(a, b) for kind, _, a, b in world.segs if kind == "target"])
            lines.append(line)
            where = "stop" if _same_point(e.point, r.stop) else \
                "start" if _same_point(e.point, r.start) else None
            if where is None:
                raise InputError(f"move {i + 1}: an event at neither end of the move",
                                 field="walk")
            events.append({"kind": e.kind, "at": where,
                           "vertices": [inp(v) for v in e.vertices],
                           "line": None if line is None else
                           [[_q(line[0][0]), _q(line[0][1])], [_q(line[1][0]), _q(line[1][1])]]})
        k = _vertex_of(P, r.stop)
        node: dict[str, Any] = {}
        if k is not None:
            node = {"at": "vertex", "vertex": inp(k)}
        elif r.reason == "event":
            # the event whose line passes through the stop explains it
            for j, line in enumerate(lines):
                # (a line the motion runs along does not cut it: the crossing is undefined)
                if line is not None and events[j]["at"] == "stop" and \
                        orientation(line[0], line[1], r.stop) == 0 and \
                        orientation(line[0], line[1], r.start) != 0:
                    node = {"at": "cross", "toward": inp(r.toward), "event": j}
                    break
        if not node:
            if not limited or limit is None:
                raise InputError(f"move {i + 1}: a stop that is neither a vertex, a crossing "
                                 "of an event's line nor a metric step", field="walk")
            if not isinstance(limit, int):
                limit = ex.step_limit(unit, limit)
            node = {"at": "step", "toward": inp(r.toward), "limit": limit,
                    "spent": list(spent)}
        node["approx"] = [to_decimal(c, _DIGITS) for c in r.stop]
        path.append(node)
        if limited:
            spent.append(i)
        at_stop = r.reason == "reached"
        moves.append({
            "command": "to-target" if isinstance(cmd, MoveToTarget) else "toward",
            "toward": None if r.toward is None else inp(r.toward),
            "reason": r.reason,
            "events": events,
            "g_before": pair(step.policy_before),
            "g": pair(step.policy_after),
            "truth": truth_json(r.truth, at_stop),
        })
    out: dict[str, Any] = {
        "policy": walk.policy,
        "unit": _q(unit),
        "outcome": walk.outcome,
        "reached": bool(walk.reached),
        "exprs": ex.nodes,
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


def certificate_for(street: Any, entries: Sequence[tuple[str, WalkParams, Decision]], *,
                    extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """One certificate for ``street`` and its claim entries ``(claim_id, params, decision)``.

    A claim of :data:`CERTIFIABLE` with a walk gets the walk's constructions; an ``undecided``
    verdict of any claim is written without a walk (it asserts nothing to check).  Any other
    entry raises :class:`~exactstreet.errors.InputError` naming ``claim``: the checker could
    not re-derive it, and a certificate that cannot be checked is not issued.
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
        if v.claim != claim:
            raise InputError(f"entries[{idx}]: the verdict is for {v.claim!r}, not {claim!r}",
                             field="claim")
        if decision.walk is not None and claim in CERTIFIABLE:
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
    from .files import write_atomic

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
        cert = json.loads(text, parse_float=no_float, parse_constant=no_float)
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
