"""What a worker does with a batch of candidate indices: draw, climb, decide, minimise, certify.

A task and its result are plain JSON-able data (no geometry objects cross process or machine
boundaries), and a result depends only on ``(claim, seed, index, options)``: that is what makes
the local pool, dask and ray interchangeable (:mod:`.executors`).

Based on: ``docs/claims.md`` (a verdict is holds / refuted with a certificate / undecided with
why); :func:`exactstreet.claims.decide`; :mod:`exactstreet.certificates.certificate` when present
(else the instance, parameters and exact verdict, marked ``"kind": "verdict"``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..claims.verdicts import CLAIMS
from ..claims.walks import Decision, WalkParams
from ..errors import UndecidedError
from ..numbers.algebraic.real import to_decimal
from ..registry import decide
from ..streets.builders import StreetInstance, instance_to_json
from .candidates import OBJECTIVES, build_street, climb, draw_candidate, params_to_json, rng_for
from .families import FAMILIES
from .minimise import canonical_key, minimise
from .objectives import decider, margin, promising

__all__ = ["Task", "certificate_dict", "evaluate_batch", "evaluate_index"]


@dataclass(frozen=True)
class Task:
    """A batch of consecutive indices of one search."""

    claim: str
    seed: int
    indices: tuple[int, ...]
    climb_steps: int = 24
    minimise_budget: int = 150


def _verdict_json(d: Decision) -> dict[str, Any]:
    v = d.verdict
    return {"claim": v.claim, "status": v.status, "detail": v.detail, "figures": dict(v.figures)}


def certificate_dict(street: Any, claim: str, params: WalkParams, d: Decision) -> dict[str, Any]:
    """The certificate of a refutation: :func:`exactstreet.certificates.certificate.certificate_for`
    when that module exists, else the exact verdict (re-checkable with ``exactstreet walk``).

    ``det-ratio-9-additive`` is certified as itself (the checker re-derives ``9 SP + 2uF``).
    ``det-ratio-9-min-scale`` is not one the checker knows: its certificate is the walk's
    ``det-ratio-9`` entry (refuted too, since
    either refutation makes the ratio exceed 9; the checker re-walks it and re-derives the
    path, the shortest path and the ratio), with the corrected claim's verdict under
    ``extra``, marked as not re-derived by the checker (the funnel count and depths)."""
    try:
        from ..certificates.certificate import CERTIFIABLE, certificate_for
    except ImportError:
        return {"kind": "verdict", "claim": claim, "params": params_to_json(params),
                "verdict": _verdict_json(d)}
    if claim in CLAIMS or claim in CERTIFIABLE:
        return certificate_for(street, [(claim, params, d)])
    base = decide(street, "det-ratio-9", params)
    return certificate_for(street, [("det-ratio-9", params, base)], extra={
        "corrected_claim": claim, "verdict": _verdict_json(d),
        "checked": "the checker re-derives the det-ratio-9 entry (walk, path, shortest path, "
                   "ratio); this corrected claim's own terms (the number of funnels, their "
                   "depths) are exactstreet's, not re-derived by the checker"})


def _refutes(claim: str) -> Callable[[StreetInstance, WalkParams], bool]:
    decide_it = decider(claim)

    def refutes(inst: StreetInstance, params: WalkParams) -> bool:
        street = build_street(inst)
        if street is None:
            return False
        try:
            return decide_it(street, params).verdict.status == "refuted"
        except UndecidedError:
            return False
    return refutes


def evaluate_index(task: Task, index: int, /) -> dict[str, Any]:
    """The result of one candidate (a JSON-able dict; keys in ``docs/search.md``)."""
    cand = draw_candidate(task.claim, task.seed, index)
    out: dict[str, Any] = {"index": index, "evaluations": 0}
    if cand is None:
        out.update(status="undecided", origin="none", detail="no street drawn")
        return out
    out["origin"] = cand.origin
    street = build_street(cand.instance)
    assert street is not None  # draw_candidate returns streets only
    decide_it = decider(task.claim)
    try:
        d = decide_it(street, cand.params)
        out["evaluations"] = 1
        # the corridor families climb a third as long: their walks are long (many metric
        # steps) and their ratios stay near 1; the funnel family and the parametric ones
        # (several funnels in a row) are where the margins grow
        full = cand.origin == "spike-funnel" or cand.origin in FAMILIES
        steps = task.climb_steps if full else task.climb_steps // 3
        if task.claim in OBJECTIVES and steps > 0 and promising(
                margin(task.claim, d, cand.params)):
            cand, d, n = climb(task.claim, cand, d, rng_for(task.seed, index, "climb"),
                               steps=steps)
            out["evaluations"] += n
    except UndecidedError as exc:
        out.update(status="undecided", detail=f"undecided: {exc}")
        return out
    out.update(status=d.verdict.status, detail=d.verdict.detail, figures=dict(d.verdict.figures))
    m = margin(task.claim, d, cand.params)
    if m is not None:
        # how close the best candidate of this index came (docs/search.md, "Objectives"):
        # certified decimal text, for the summary only; decisions use the exact value
        out["margin"] = [m[0], to_decimal(m[1], 9)]
    if d.verdict.status != "refuted":
        return out
    inst, params, n = minimise(cand.instance, cand.params, _refutes(task.claim),
                               budget=task.minimise_budget)
    out["evaluations"] += n
    street = build_street(inst)
    assert street is not None  # minimise keeps only refuting streets
    d = decide_it(street, params)
    assert d.verdict.status == "refuted"
    out.update(detail=d.verdict.detail, figures=dict(d.verdict.figures))
    out["counterexample"] = {
        "key": canonical_key(task.claim, inst, params),
        "instance": instance_to_json(inst),
        "params": params_to_json(params),
        "verdict": _verdict_json(d),
        "certificate": certificate_dict(street, task.claim, params, d),
        "found": {"instance": instance_to_json(cand.instance),
                  "params": params_to_json(cand.params)},
    }
    return out


def evaluate_batch(task: Task, /) -> list[dict[str, Any]]:
    """Results of every index of ``task``, in index order.  An unexpected exception in one
    candidate is that candidate's ``undecided`` result (``"error"`` set): a search reports bugs
    it runs into instead of dying on them."""
    out = []
    for i in task.indices:
        try:
            out.append(evaluate_index(task, i))
        except Exception as exc:  # a bug found by the search is a finding, kept and reported
            out.append({"index": i, "status": "undecided", "origin": "error",
                        "evaluations": 0,
                        "detail": f"internal error: {type(exc).__name__}: {exc}",
                        "error": True})
    return out
