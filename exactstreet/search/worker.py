"""What a worker does with a batch of candidate indices: draw, climb, decide, minimise, certify.

A task and its result are plain JSON-able data (no geometry objects cross process or machine
boundaries), and a result depends only on ``(claim, seed, index, options)``: that is what makes
the local pool, dask and ray interchangeable (:mod:`.executors`).

Based on: ``docs/claims.md`` (a verdict is holds / refuted with a certificate / undecided with
why); :func:`exactstreet.claims.decide`; :mod:`exactstreet.certificates` when present (else the
instance, parameters and exact verdict, marked ``"kind": "verdict"``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..claims import Decision, WalkParams, decide
from ..errors import UndecidedError
from ..testing import StreetInstance, instance_to_json
from .candidates import OBJECTIVES, build_street, climb, draw_candidate, params_to_json, rng_for
from .minimise import canonical_key, minimise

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
    """The certificate of a refutation: :func:`exactstreet.certificates.certificate_for` when
    that module exists, else the exact verdict (re-checkable with ``exactstreet walk``)."""
    try:
        from ..certificates import certificate_for
    except ImportError:
        return {"kind": "verdict", "claim": claim, "params": params_to_json(params),
                "verdict": _verdict_json(d)}
    return certificate_for(street, [(claim, params, d)])


def _refutes(claim: str) -> Callable[[StreetInstance, WalkParams], bool]:
    def refutes(inst: StreetInstance, params: WalkParams) -> bool:
        street = build_street(inst)
        if street is None:
            return False
        try:
            return decide(street, claim, params).verdict.status == "refuted"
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
    try:
        d = decide(street, task.claim, cand.params)
        out["evaluations"] = 1
        # the corridor families climb a third as long: their walks are long (many metric
        # steps) and their ratios stay near 1, the funnel family is where the ratio grows
        steps = task.climb_steps if cand.origin == "spike-funnel" else task.climb_steps // 3
        if task.claim in OBJECTIVES and steps > 0:
            cand, d, n = climb(task.claim, cand, d, rng_for(task.seed, index, "climb"),
                               steps=steps)
            out["evaluations"] += n
    except UndecidedError as exc:
        out.update(status="undecided", detail=f"undecided: {exc}")
        return out
    out.update(status=d.verdict.status, detail=d.verdict.detail, figures=dict(d.verdict.figures))
    if d.verdict.status != "refuted":
        return out
    inst, params, n = minimise(cand.instance, cand.params, _refutes(task.claim),
                               budget=task.minimise_budget)
    out["evaluations"] += n
    street = build_street(inst)
    assert street is not None  # minimise keeps only refuting streets
    d = decide(street, task.claim, params)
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
