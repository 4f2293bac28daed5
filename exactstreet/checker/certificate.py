"""Check a certificate: every entry's verdict re-derived, every walk parameter reported as
re-derived, consistency only or not used (standard library only).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from .expectation import expectation_verdict
from .fields import (
    EXPECTATION_CLAIM,
    KNOWN_CLAIMS,
    WALK_CLAIMS,
    get_field,
    index_field,
    point_field,
)
from .geometry import Poly, check_simple
from .numbers import CheckUndecided, Fail
from .walk import Params, check_arrival_param, check_params, walk_verdict

__all__ = [
    "CheckResult",
    "FORMAT",
    "VERSION",
    "check",
    "check_file",
    "loads",
    "param_report",
]

#: The certificate format this checker reads.
FORMAT = "exactstreet-certificate"
VERSION = 1

@dataclass
class CheckResult:
    """The outcome of a check: ``valid``; the first failing step (``None`` when valid); the
    verdict of each claim entry as re-derived by the checker."""

    valid: bool
    failing_step: str | None = None
    verdicts: list[tuple[str, str]] = field(default_factory=list)
    #: Per ``rand-ratio-5.33`` entry (by index): the checker's own enclosure ``(lo', hi')`` of
    #: ``E[R]`` (``hi' = None``: no upper end) and the number of sub-boxes it used.
    expectations: dict[int, tuple[Fraction, Fraction | None, int]] = field(
        default_factory=dict)
    #: Per checked entry (in order): what the verdict rests on, ``{"verdict": ..., "s": ...,
    #: "unit": ...}`` — each value starts with ``re-derived``, ``consistency only`` or ``not
    #: used`` and says why (:func:`param_report`).
    params: list[dict[str, str]] = field(default_factory=list)


REDERIVED = "re-derived"
CONSISTENCY = "consistency only"
UNUSED = "not used"


def param_report(claim: str, p: Params, data: Any, expect: bool) -> dict[str, str]:
    """What the checked verdict of ``claim`` rests on: per walk parameter (and ``s``, ``t``,
    the verdict and the strategy's decisions) whether the checker re-derived it, checked only
    its consistency with the certificate's stated facts, or the verdict does not depend on it
    (docs/certificates.md, "Walk parameters").  Every key of :data:`PARAM_FIELDS` is present."""
    r: dict[str, str] = {}
    fixed = {"det-ratio-9": "strategy", "det-ratio-9-additive": "strategy",
             "rand-ratio-5.33-draw": "strategy",
             "rand-ratio-5.33": "strategy", "update-rules": "reading"}.get(claim)
    if claim.startswith("identify-"):
        fixed = "reading"
    sensor = ("the checker has no gap sensor: the robot's g_l, g_r under this reading are "
              "taken from the certificate")
    if expect:
        r["verdict"] = f"{REDERIVED}: E[R] enclosed over the checked boxes of every draw"
        r["strategy"] = f"{REDERIVED}: the claim is about the randomized strategy"
        r["unit"] = (f"{REDERIVED}: every metric step of every box's walk is a_i u m_k, "
                     "derived by the checker")
        for k in ("eps", "first", "seed"):
            r[k] = f"{UNUSED}: E[R] is over all draws (coins and step factors: the boxes)"
        r["max_moves"] = f"{UNUSED}: every box's walk is checked to reach t, in any number of moves"
    else:
        r["verdict"] = f"{REDERIVED}: from the rebuilt walk and the stated stop facts"
        staged = any(isinstance(m, dict) and m.get("stage") is not None
                     for m in data.get("moves", []))
        how = "every metric step is a_i u m_k, derived by the checker"
        none = f"{UNUSED}: the walk has no funnel stage"
        if p.strategy == "deterministic":
            r["strategy"] = f"{REDERIVED}: step factor m_k = 1 in every funnel"
            r["eps"] = f"{UNUSED}: the deterministic strategy does not draw"
            r["seed"] = r["eps"]
            r["first"] = (f"{REDERIVED}: odd stages head for the {p.first}" if staged
                          else none)
        elif p.eps is not None:
            r["strategy"] = f"{REDERIVED}: step factor m_k = 2^eps in every funnel"
            r["eps"] = f"{REDERIVED}: m_k = 2^{p.eps}" if staged else none
            r["first"] = (f"{REDERIVED}: odd stages head for the {p.first}" if staged
                          else none)
            r["seed"] = f"{UNUSED}: eps is given"
        else:
            r["strategy"] = f"{REDERIVED}: every funnel draws (m_k, X_k) from the seed"
            r["seed"] = (f"{REDERIVED}: the checker replays the draws of "
                         f"random.Random({0 if p.seed is None else p.seed!r})" if staged
                         else none)
            r["eps"] = f"{UNUSED}: the seed draws the step factors"
            r["first"] = f"{UNUSED}: the seed's coin X_k names the side"
        r["unit"] = f"{REDERIVED}: {how}" if staged else none
        n = len(data.get("moves", []))
        r["max_moves"] = f"{REDERIVED}: the walk has {n} <= {p.max_moves} moves"
    if fixed == "strategy":
        r["strategy"] = f"{REDERIVED}: {claim} is about the {p.strategy} strategy"
    # the claim may fix the reading's name (checked), never what the reading answers
    r["reading"] = (f"{CONSISTENCY}: " + (f"{claim} is about the {p.reading} reading (checked); "
                                          if fixed == "reading" else "") + sensor
                    + (" (at s they are checked against the stated extremes)"
                       if p.reading == "oracle" and not expect else ""))
    r["arrival"] = (f"{REDERIVED}: at every stop where a funnel stage reaches its gap's vertex, "
                    "whether the next move resumes the stage follows from the checker's own "
                    "labels of the gaps there (rules 1-3; a stop whose labels it cannot decide is "
                    "left unchecked)" if p.arrival == "rules" else
                    f"{REDERIVED}: no move after a reached gap vertex resumes its stage "
                    "(the restart variant)" if p.arrival == "restart" else
                    f"{UNUSED}: the claim does not walk")
    r["s"] = f"{REDERIVED}: the path and the shortest path start at s"
    r["t"] = f"{REDERIVED}: a reached walk ends at t; the shortest path ends at t"
    r["decisions"] = (f"{CONSISTENCY}: when funnels start and end, which gaps the robot holds, "
                      "and that the listed events are all the events along the path, are taken "
                      "from the certificate (its stage records are checked against the "
                      "strategy's rules)")
    if claim == "det-ratio-9-additive":
        r["funnels"] = (f"{CONSISTENCY}: F, the funnels of 9 SP + 2uF, is counted from the stage "
                        "records (when a funnel starts is the strategy's decision, as above); the "
                        "path, the shortest path, u and the comparison are re-derived")
    return r


def check(cert: Any) -> CheckResult:
    """Check a certificate (the parsed JSON object).  Never raises on bad input: a malformed
    field is the failing step."""
    verdicts: list[tuple[str, str]] = []
    expectations: dict[int, Any] = {}
    reports: list[dict[str, str]] = []
    try:
        if not isinstance(cert, dict):
            raise Fail("$", "a certificate is a JSON object")
        if cert.get("format") != FORMAT:
            raise Fail("format", f"expected {FORMAT!r}")
        if cert.get("version") != VERSION:
            raise Fail("version", f"this checker reads version {VERSION}, got "
                                  f"{cert.get('version')!r}")
        inst = get_field(cert, "instance", "$", dict)
        raw_v = get_field(inst, "vertices", "instance", list)
        verts = [point_field(p, f"instance.vertices[{i}]") for i, p in enumerate(raw_v)]
        check_simple(verts, "instance.vertices")
        P = Poly(verts)
        s = index_field(get_field(inst, "s", "instance"), P.n, "instance.s")
        t = index_field(get_field(inst, "t", "instance"), P.n, "instance.t")
        if s == t:
            raise Fail("instance.t", "s and t must be distinct")
        entries = get_field(cert, "claims", "$", list)
        if not entries:
            raise Fail("claims", "no claim entries")
        for i, e in enumerate(entries):
            where = f"claims[{i}]"
            claim = get_field(e, "claim", where, str)
            verdict = get_field(e, "verdict", where, dict)
            status = get_field(verdict, "status", f"{where}.verdict", str)
            if status not in ("holds", "refuted", "undecided"):
                raise Fail(f"{where}.verdict.status", f"unknown status {status!r}")
            if get_field(verdict, "claim", f"{where}.verdict") != claim:
                raise Fail(f"{where}.verdict.claim", "differs from the entry's claim")
            if claim not in KNOWN_CLAIMS:
                raise Fail(f"{where}.claim", f"unknown claim {claim!r}")
            expect = claim == EXPECTATION_CLAIM
            if claim not in WALK_CLAIMS and not expect and (status != "undecided"
                                                            or "walk" in e):
                raise Fail(f"{where}.claim", f"claim {claim!r} cannot be re-derived by this "
                                             "checker (only an undecided verdict may name it)")
            if expect and "walk" in e:
                raise Fail(f"{where}.walk", f"{claim} is certified by its expectation, not "
                                            "by one walk")
            prm = check_params(claim, get_field(e, "params", where), f"{where}.params")
            prm.arrival = check_arrival_param(claim, e["params"], f"{where}.params")
            data = e.get("expectation") if expect else e.get("walk")
            if data is None:
                if status != "undecided":
                    need = "expectation" if expect else "walk"
                    raise Fail(f"{where}.{need}", f"a {status} verdict needs its {need}")
                verdicts.append((claim, "undecided"))
                reports.append({"verdict": "not re-derived: an undecided verdict without "
                                           "data asserts nothing"})
                continue
            try:
                if expect:
                    found: list[Any] = []
                    got = expectation_verdict(P, s, t, e, where, verdict, found)
                    expectations[i] = found[0]
                else:
                    got = walk_verdict(claim, P, s, t, data, f"{where}.walk", verdict, prm)
            except CheckUndecided as exc:
                raise Fail(where, str(exc)) from None
            if got != status and status != "undecided":
                raise Fail(f"{where}.verdict.status",
                           f"stated {status}, re-derived {got}")
            if status == "undecided" and got != "undecided":
                raise Fail(f"{where}.verdict.status",
                           f"stated undecided, but the certificate decides it: {got}")
            verdicts.append((claim, got))
            reports.append(param_report(claim, prm, data, expect))
    except Fail as exc:
        return CheckResult(False, str(exc), verdicts, expectations, reports)
    except RecursionError:  # pragma: no cover - evaluation is iterative
        return CheckResult(False, "$: the certificate is too deeply nested", verdicts)
    except (TypeError, AttributeError, KeyError, IndexError, ValueError,
            ZeroDivisionError) as exc:
        # malformed data that no named step caught: still never accepted, never a crash
        return CheckResult(False, f"$: malformed certificate ({type(exc).__name__}: {exc})",
                           verdicts)
    return CheckResult(True, None, verdicts, expectations, reports)


def check_file(path: Any) -> CheckResult:
    """Read and check a certificate file.  Raises ``OSError`` or ``ValueError`` (bad JSON) when
    the file cannot be read; everything after parsing is a :class:`CheckResult`."""
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    return check(loads(text))


def loads(text: str) -> Any:
    """Parse certificate JSON text; a float literal is refused (certificates are exact), and so
    is an object that repeats a key (JSON readers disagree on which one wins, so the pipeline
    and this checker could read two different certificates from one file)."""
    def no_float(s: str) -> Any:
        raise ValueError(f"float literal {s} in a certificate (exact numbers are strings)")

    def no_repeat(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in items:
            if key in out:
                raise ValueError(f"the key {key!r} appears twice in one object of the "
                                 "certificate (give it once)")
            out[key] = value
        return out
    return json.loads(text, parse_float=no_float, parse_constant=no_float,
                      object_pairs_hook=no_repeat)
