"""Check every committed refutation again from perturbed instances (``exactstreet.claims.perturb``):
``s`` and its two neighbours moved by ``10^-3`` and ``10^-6`` in eight directions, exactly.
Writes ``proofs/perturbations.json`` (every row) and ``proofs/perturbations.md`` (the summary
table).  Run from the project root: ``python3 -m proofs.make_perturbations [NAME ...]``
(``--fast``: only ``10^-3`` moves of ``s`` itself, for the expectation, which takes seconds to
minutes per instance; ``--train``: the funnel train of ``competitive-9`` with every vertex
moved, :func:`train_growth`, about a minute; ``--jitter``: also every vertex of the named
instances moved at once, 32 patterns, role ``every``; ``--as=KEY``: store the named instance's
result under ``KEY``, e.g. a run with an older ``exactstreet/policies/strategy.py``).
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from fractions import Fraction
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
INSTANCES = ROOT / "proofs" / "instances"
OUT_JSON = ROOT / "proofs" / "perturbations.json"
OUT_MD = ROOT / "proofs" / "perturbations.md"


#: ``--jitter``: every vertex moved at once (``exactstreet.claims.perturb.jitter``), these patterns.
JITTER_PATTERNS: tuple[tuple[int, int], ...] = tuple(
    (a, b) for a in (1, 3, 5, 7) for b in range(8))


def jitter_rows(inst: dict[str, Any], decide_one: Any) -> list[dict[str, Any]]:
    """The instance with every vertex moved by ``delta * d_i`` (32 patterns, ``delta`` in
    ``MAGNITUDES``), decided again; rows as :func:`run`'s, role ``every``."""
    from exactstreet.claims import degeneracies, scope_of
    from exactstreet.claims.perturb import MAGNITUDES, jitter
    from exactstreet.geometry.polygon import Polygon
    from exactstreet.streets.street import Street, decide_street

    rows = []
    for m in MAGNITUDES:
        for pat in JITTER_PATTERNS:
            row = {"vertex": -1, "role": "every", "magnitude": str(m), "direction": list(pat)}
            S = Street.from_input(Polygon.from_points(jitter(inst["vertices"], m, pat)),
                                  inst["s"], inst["t"])
            if not decide_street(S).street:
                rows.append({**row, "status": "skipped", "scope": "", "degeneracies": [],
                             "detail": "not a street for (s, t)"})
                continue
            d = decide_one(S)
            kind, why = scope_of(d, street=S)
            rows.append({**row, "status": d.verdict.status, "scope": kind,
                         "degeneracies": degeneracies(S, d.walk),
                         "detail": f"{d.verdict.detail}; scope: {why}"[:300]})
    return rows


def run(name: str, fast: bool, every: bool = False) -> dict[str, Any]:
    from exactstreet.claims.perturb import DIRECTIONS, MAGNITUDES, survival
    from exactstreet.registry import decide
    from proofs.make_certificates import _params

    inst = json.loads((INSTANCES / f"{name}.json").read_text())
    rec = json.loads((INSTANCES / f"{name}.verdict.json").read_text())
    params = _params(rec["params"])
    kw: dict[str, Any] = {}
    if fast:
        kw = {"magnitudes": MAGNITUDES[:1], "directions": DIRECTIONS}
    rows = survival(inst["vertices"], inst["s"], inst["t"],
                    lambda S: decide(S, rec["claim"], params), **kw)
    if fast:
        rows = [r for r in rows if r.role == "s"]
    out = [{"vertex": r.vertex, "role": r.role, "magnitude": str(r.magnitude),
            "direction": list(r.direction), "status": r.status, "scope": r.scope,
            "degeneracies": list(r.degeneracies), "detail": r.detail[:300]} for r in rows]
    if every:
        out += jitter_rows(inst, lambda S: decide(S, rec["claim"], params))
    return {"name": name, "claim": rec["claim"], "status": rec["status"], "rows": out}


#: The funnel train's perturbations (``competitive-9``, proofs/claims/competitive.md): every
#: vertex moved at once (``exactstreet.claims.perturb.jitter``), 32 patterns ``(a, b)``, two sizes.
TRAIN_PATTERNS: tuple[tuple[int, int], ...] = tuple((a, b) for a in (1, 3, 5, 7) for b in range(8))
TRAIN_MAGNITUDES: tuple[str, ...] = ("1/1000000", "1/100000000")
#: What one more level must add to ``path - 9 SP`` for the growth to count as surviving (the
#: unperturbed train adds ``ell - 9 sigma_SP = 1.558770...`` at ``eps = 1/100``).
TRAIN_MIN_GAIN = "3/2"


def train_growth(pattern: tuple[int, int], magnitude: str, levels: int = 4,
                 eps: str = "1/100") -> dict[str, Any]:
    """Walk ``funnel_train(k, eps)`` for ``k = 1 .. levels``, every vertex moved by
    ``jitter(magnitude, pattern)``, by the paper's rules (oracle, unit 1).  ``status``:
    ``refuted`` (the non-competitiveness survives: each perturbed train is a street, reached,
    one funnel per level, and one more level adds more than ``TRAIN_MIN_GAIN`` to
    ``path - 9 SP``, an exact sign test), ``holds`` (some increment does not), ``skipped``
    (some perturbed train is not a street); with the scope of the top train's refutation
    (``exactstreet.claims.scope_of``) and every train's degeneracies.  One walk per level."""
    from exactstreet.claims import Verdict, WalkParams, degeneracies, recorded_walk, scope_of
    from exactstreet.claims.perturb import jitter
    from exactstreet.geometry.polygon import Polygon
    from exactstreet.numbers.algebraic import sign, to_decimal
    from exactstreet.numbers.rational import Q
    from exactstreet.streets.families import funnel_train
    from exactstreet.streets.street import Street, decide_street

    m, e, floor = Q(magnitude), Q(eps), Q(TRAIN_MIN_GAIN)
    row: dict[str, Any] = {"pattern": list(pattern), "magnitude": magnitude, "levels": levels,
                           "eps": eps}
    gaps, degen, funnels, walk = [], [], [], None
    for k in range(1, levels + 1):
        b = funnel_train(k, eps=e)
        S = Street.from_input(Polygon.from_points(jitter(b.vertices, m, pattern)), b.s, b.t)
        if not decide_street(S).street:
            return {**row, "status": "skipped", "detail": f"the {k}-level train is not a street"}
        walk, rec = recorded_walk(S, WalkParams())
        if not walk.reached:
            return {**row, "status": "undecided", "detail": f"{k} levels: {walk.outcome}"}
        gaps.append(walk.length - 9 * walk.shortest_length)
        funnels.append(rec.policy.state().funnels)
        degen += [f"{k} levels: {d}" for d in degeneracies(S, walk)]
    incs = [b - a for a, b in zip(gaps, gaps[1:], strict=False)]
    grows = all(sign(i - floor) > 0 for i in incs) and funnels == list(range(1, levels + 1))
    status = "refuted" if grows else "holds"
    kind, why = scope_of(Verdict("competitive-9", status, "", {}), walk=walk)
    return {**row, "status": status, "scope": kind, "degeneracies": degen,
            "funnels": funnels, "path_minus_9sp": [to_decimal(g, 9) for g in gaps],
            "increments": [to_decimal(i, 9) for i in incs],
            "detail": f"increments of path - 9 SP {[to_decimal(i, 6) for i in incs]}; "
                      f"scope: {why}"}


def train_summary(rows: list[dict[str, Any]]) -> list[str]:
    out = []
    for mag in TRAIN_MAGNITUDES:
        rs = [r for r in rows if r["magnitude"] == mag]
        if not rs:
            continue
        c = Counter(r["status"] for r in rs)
        ref = [r for r in rs if r["status"] == "refuted"]
        gen = sum(1 for r in ref if not r["degeneracies"])
        incs = [i for r in ref for i in r["increments"]]
        scopes = Counter(r["scope"] for r in ref)
        span = (f"{min(incs, key=Fraction)} … {max(incs, key=Fraction)}" if incs else "—")
        out.append(f"| `funnel_train(1..{rs[0]['levels']}, eps={rs[0]['eps']})` | competitive-9 "
                   f"| every vertex | {mag} | {c['refuted']}/{len(rs)} | {c['holds']} | "
                   f"{c['undecided']} | {c['skipped']} | {gen} | "
                   f"{', '.join(f'{k} {v}' for k, v in sorted(scopes.items())) or '—'} | "
                   f"{span} |")
    return out


def train_rows() -> list[dict[str, Any]]:
    rows = []
    for mag in TRAIN_MAGNITUDES:
        for pat in TRAIN_PATTERNS:
            rows.append(train_growth(pat, mag))
            print(rows[-1]["pattern"], mag, rows[-1]["status"], rows[-1].get("increments"),
                  flush=True)
    return rows


def summary(res: dict[str, Any]) -> list[str]:
    out = []
    for role in ("s", "s-1", "s+1", "every"):
        for mag in ("1/1000", "1/1000000"):
            rows = [r for r in res["rows"] if r["role"] == role and r["magnitude"] == mag]
            if not rows:
                continue
            c = Counter(r["status"] for r in rows)
            gen = sum(1 for r in rows if r["status"] == "refuted" and not r["degeneracies"])
            scopes = Counter(r["scope"] for r in rows if r["status"] == "refuted")
            out.append(f"| `{res['name']}` | {res['claim']} | {role} | {mag} | "
                       f"{c['refuted']}/{len(rows)} | {c['holds']} | {c['undecided']} | "
                       f"{c['skipped']} | {gen} | "
                       f"{', '.join(f'{k} {v}' for k, v in sorted(scopes.items())) or '—'} |")
    return out


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    fast_names = {"rand-ratio-5.33-t-funnel-small"}
    names = [a for a in argv if not a.startswith("--")] or sorted(
        p.name.removesuffix(".verdict.json") for p in INSTANCES.glob("*.verdict.json")
        if json.loads(p.read_text())["status"] == "refuted")
    old = json.loads(OUT_JSON.read_text()) if OUT_JSON.exists() else {}
    if "--train" in argv:
        old["competitive-9-funnel-train"] = {"claim": "competitive-9", "rows": train_rows()}
        names = [a for a in argv if not a.startswith("--")]
    # --as=KEY stores the result under KEY (e.g. a run on an older strategy, named so)
    key = next((a.removeprefix("--as=") for a in argv if a.startswith("--as=")), None)
    for name in names:
        res = run(name, "--fast" in argv or name in fast_names, "--jitter" in argv)
        if key is not None:
            res["name"] = key
        old[key or name] = res
        print("\n".join(summary(res)), flush=True)
    from exactstreet.cli.common import write_atomic

    write_atomic(OUT_JSON, json.dumps(old, indent=1) + "\n")
    lines = ["# Refutations from perturbed instances", "",
             "Generated by `python3 -m proofs.make_perturbations` (`exactstreet.claims.perturb`): "
             "`s` and its two neighbours moved one at a time by exact offsets `δ·d`, `δ ∈ {10^-3, "
             "10^-6}`, `d` one of the 8 directions `(±1, 0), (0, ±1), (±1, ±1)`; same claim, "
             "same walk parameters; moved `every` (`--jitter`): every vertex at once, "
             "`exactstreet.claims.perturb.jitter`, 32 patterns. Columns: refuted / perturbations "
             "tried, then holds, "
             "undecided, skipped (not simple or not a street), refuted on a perturbed "
             "instance in *general position* (docs/semantics.md), and the scopes of the "
             "refuted verdicts. Every row: `proofs/perturbations.json`.", "",
             "| instance | claim | moved | δ | refuted | holds | undecided | skipped | "
             "refuted in general position | scopes |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name in sorted(old):
        if name != "competitive-9-funnel-train":
            lines += summary(old[name])
    train = old.get("competitive-9-funnel-train")
    if train:
        lines += ["", "## The funnel train (`competitive-9`): every vertex moved", "",
                  "`python3 -m proofs.make_perturbations --train`: `funnel_train(k, eps=1/100)` "
                  "for `k = 1 … 4`, every vertex moved at once by `δ·d_i` "
                  "(`exactstreet.claims.perturb.jitter`, `d_i` = direction `(a·i + b) mod 8`, 32 "
                  "patterns `(a, b)`), walked by the paper's rules (oracle, unit 1). Moving `s` "
                  "and its neighbours alone would leave every level above the first in its "
                  "special position. *Refuted* (the growth survives): every perturbed train a "
                  "street, one funnel per level, and each level adds more than "
                  f"{TRAIN_MIN_GAIN} to `path − 9·SP` (exact); the last column is the range "
                  "of those increments (unperturbed: `ℓ − 9σ` of claims/competitive.md); "
                  "skipped: a perturbed train that is not a street (a thin dead arm tilted "
                  "so that a stretch of its wall sees no point of the other chain).", "",
                  "| family | claim | moved | δ | refuted | holds | undecided | skipped | "
                  "refuted in general position | scopes | increments |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        lines += train_summary(train["rows"])
    write_atomic(OUT_MD, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
