"""(Re)create the committed counterexamples of ``proofs/instances/``: each instance in the
exactstreet file format (:func:`exactstreet.streets.builders.instance_to_json`) and a verdict JSON
(the claim, the parameters of the walk, the verdict exactstreet gives, with exact figures).

Run from the project root: ``python3 -m proofs.make_instances``.  The instances are built by
the T-funnel family (``tests/claims/funnels.py``) or, for shrunk hypothesis counterexamples,
read back from the instance files themselves (their verdicts are recomputed).
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
INSTANCES = ROOT / "proofs" / "instances"


def _params_json(params: Any) -> dict[str, Any]:
    return {k: (None if v is None else str(v)) if not isinstance(v, int) else v
            for k, v in asdict(params).items()}


def write(name: str, inst: Any, claim: str, params: Any, verdict: Any, note: str,
          decision: Any = None) -> None:
    from exactstreet.claims.scope import scope_of
    from exactstreet.cli.common import write_atomic  # nothing half-written on disk
    from exactstreet.streets.builders import instance_to_json

    INSTANCES.mkdir(parents=True, exist_ok=True)
    data = instance_to_json(inst)
    write_atomic(INSTANCES / f"{name}.json", json.dumps(data, indent=1) + "\n")
    out = {"claim": claim, "params": _params_json(params), "status": verdict.status,
           "detail": verdict.detail, "figures": verdict.figures, "family": inst.family,
           "note": note}
    # the scope (docs/semantics.md): paper, reading, variant or degeneracy, named
    kind, why = scope_of(decision if decision is not None else verdict, street=inst.street(),
                         reading=params.reading, arrival=params.arrival)
    out["scope"] = {"kind": kind, "detail": why}
    write_atomic(INSTANCES / f"{name}.verdict.json", json.dumps(out, indent=1) + "\n")


def t_funnel_small() -> None:
    sys.path.insert(0, str(ROOT))
    from exactstreet.claims import WalkParams
    from exactstreet.numbers.rational import Q
    from exactstreet.registry import decide
    from tests.claims.funnels import t_funnel

    inst = t_funnel(Q(1, 20), 10, Q(1, 100), Q(1, 20), 1, 1)
    p = WalkParams()
    d = decide(inst.street(), "det-ratio-9", p)
    write("det-ratio-9-t-funnel-small", inst, "det-ratio-9", p, d.verdict,
          "T-funnel with the near corner 1/20 from s, the far one 10 away, unit 1: the first "
          "stage walks the full unit the wrong way (the line-search ratio is unbounded below "
          "the unit)", d)


#: Shrunk by ``hypothesis.find`` from the claims suite's streets (deep run): a regular
#: staircase, s = (-1, -1) on one line with the reflex vertices (-2, 0) and (-3, 1).
STAIRCASE = {"vertices": [[-1, -1], [-2, -1], [-2, 0], [-3, 0], [-3, 1], [-4, 1], [-2, 3],
                          [-1, 3], [-1, 2], [0, 2], [0, 1], [1, 1]], "s": 0, "t": 5}


def identify_staircase() -> None:
    from exactstreet.claims import WalkParams
    from exactstreet.registry import decide
    from exactstreet.streets.builders import instance_from_json

    inst = instance_from_json(STAIRCASE, "degenerate-staircase")
    note = ("two L gaps on one ray from s (a collinear group): the sensor-only readings name the "
            "nearer, Klein's v_l is the farther")
    for claim, p in (("identify-scan", WalkParams(reading="scan")),
                     ("identify-adjacent", WalkParams(reading="adjacent")),
                     ("target-behind", WalkParams(reading="scan"))):
        d = decide(inst.street(), claim, p)
        write(f"{claim}-staircase", inst, claim, p, d.verdict, note, d)


#: Found by the walk triage over generated streets (tests/data/regressions/, oracle reading): rule 1
#: replaces g_r by the R gap split off it; that gap then disappears, and the old g_r is again
#: the most advanced non-primitive R gap, but no rule gives it back.
REPLACED = {"vertices": [["5/2", "-8"], ["-17/2", "-16"], ["7/3", "-1/6"], ["7/2", "-3"],
                         ["7", "-5/2"], ["9/2", "-16/3"], ["11/2", "-15/2"]], "s": 6, "t": 1}


def update_rules_replaced() -> None:
    from exactstreet.claims import WalkParams
    from exactstreet.registry import decide
    from exactstreet.streets.builders import instance_from_json

    inst = instance_from_json(REPLACED, "replaced-g_r")
    p = WalkParams(reading="oracle")
    d = decide(inst.street(), "update-rules", p)
    v = d.verdict
    write("update-rules-replaced-g_r", inst, "update-rules", p, v,
          "rule 1 replaced g_r (input vertex 5) by the R gap split off it, which then "
          "disappeared; vertex 5 is again the most advanced non-primitive R gap, but rules 1-3 "
          "give no g_r (t stays behind g_l: target-behind holds). A mismatch of the paper's "
          "rules (section 2.3) with its own definition (section 2.2), not a failure of "
          "Theorem 1", d)


def rand_small() -> None:
    sys.path.insert(0, str(ROOT))
    from exactstreet.claims import WalkParams
    from exactstreet.numbers.rational import Q
    from exactstreet.registry import decide
    from tests.claims.funnels import t_funnel

    inst = t_funnel(Q(1, 20), 10, Q(1, 100), Q(1, 20), 1, 1)
    p = WalkParams(strategy="randomized")
    d = decide(inst.street(), "rand-ratio-5.33", p)
    write("rand-ratio-5.33-t-funnel-small", inst, "rand-ratio-5.33", p, d.verdict,
          "the certified expectation (exactstreet.expectation) on the det-ratio-9 T-funnel; an "
          "independent lower bound E >= u/L = 9.90... is in proofs/claims/rand-ratio-5.33.md",
          d)


def staircase_arrival() -> None:
    """The arrival rule (docs/policies.md): on the rising staircase the paper's rule 1 keeps
    one funnel (det-ratio-9 holds, ratio 4.009), restart-on-arrival starts one per nose and
    refutes it (ratio 11.59): a refutation of the variant, not of the paper."""
    from exactstreet.claims import WalkParams
    from exactstreet.registry import decide
    from exactstreet.streets.builders import StreetInstance
    from exactstreet.streets.families import STAIRCASE_FIGURE, staircase

    fig = STAIRCASE_FIGURE
    b = staircase(fig["steps"], mouth=fig["mouth"], pocket=fig["pocket"])
    inst = StreetInstance(b.vertices, b.s, b.t, b.family)
    for arrival in ("rules", "restart"):
        p = WalkParams(reading="scan", unit=fig["unit"], arrival=arrival)
        d = decide(inst.street(), "det-ratio-9", p)
        write(f"det-ratio-9-staircase-{arrival}", inst, "det-ratio-9", p, d.verdict,
              "rising staircase, rises 1/2, 1/20, 1/200, 1/2000, treads 3, t one unit into the "
              f"pocket left of (1/2, 1), unit 4, arrival={arrival}: each next nose shows only "
              "as a split of g_r at the reached nose", d)


#: The restart variant's counterexample to the corrected Theorem D (proofs/claims/det-ratio-9.md,
#: "The restart variant"): the staircase of exactstreet.streets.families with the mouth far
#: left and just above the top nose, walked at unit 1, so that every funnel reaches the next
#: nose in its third stage (after walking 3u toward the mouth) instead of its first.
ADDITIVE_RESTART = {"steps": 6, "mouth_x": -4, "unit": 1}


def additive_staircase() -> None:
    """``det-ratio-9-additive`` on :data:`ADDITIVE_RESTART` under both arrival rules: refuted
    under restart (6 funnels, path 77.0 > 9 SP + 2uF = 57.3), holds under the paper's rules (one
    funnel, path 19.0)."""
    from fractions import Fraction

    from exactstreet.claims import WalkParams, det_ratio_additive
    from exactstreet.streets.builders import StreetInstance
    from exactstreet.streets.families import staircase

    fig = ADDITIVE_RESTART
    rise, shrink, steps = Fraction(1, 2), 10, fig["steps"]
    top = sum(rise / shrink ** i for i in range(steps))
    clearance = rise / shrink ** (steps - 1) / 100
    b = staircase(steps, mouth=(fig["mouth_x"], top + clearance), shrink=shrink)
    inst = StreetInstance(b.vertices, b.s, b.t, b.family)
    for arrival in ("restart", "rules"):
        p = WalkParams(unit=fig["unit"], arrival=arrival)
        d = det_ratio_additive(inst.street(), p)
        write(f"det-ratio-9-additive-staircase-{arrival}", inst, "det-ratio-9-additive", p,
              d.verdict, f"rising staircase, {steps} steps, rises 1/2, 1/20, ..., treads 3, the "
              f"mouth at (-4, top + last rise/100), t one unit into the pocket, unit 1, "
              f"arrival={arrival}: under restart every funnel walks 1u toward the next nose, "
              "3u toward the mouth and on to the nose (arrival in stage 3, a restart there), "
              "so D rises by a tread per funnel; under the rules the splits at the noses keep "
              "one funnel", d)


#: Reported as a refutation of target-behind with the oracle reading (issue 17 review): a
#: regular staircase rising to the left, s = (1, 1) next to the reflex vertex 2 = (0, 1).  The
#: first move reaches vertex 2 (g_r; no g_l at s), whose pocket opens into one R gap (4) and two
#: L gaps, 10 (primitive) and 8 (hiding t): rule 2 names one g_l and the paper does not say
#: which.  exactstreet read the splits one at a time, so the last (10) won and t was lost behind
#: 8 (a bug of exactstreet's, fixed: the reading chooses among the children of one label, for
#: rule 2 as for rule 1).  In general position; a regression instance.
ARRIVAL_TWO_L = {"vertices": [["-1", "-1"], ["1", "1"], ["0", "1"], ["0", "4"], ["-1", "4"],
                              ["-1", "7"], ["-2", "7"], ["-4", "5"], ["-3", "5"], ["-3", "2"],
                              ["-2", "2"], ["-2", "-1"]], "s": 1, "t": 7}


def arrival_two_l_children() -> None:
    from exactstreet.claims import WalkParams, decide
    from exactstreet.streets.builders import instance_from_json

    inst = instance_from_json(ARRIVAL_TWO_L, "arrival-two-l-children")
    p = WalkParams(reading="oracle")
    d = decide(inst.street(), "target-behind", p)
    write("target-behind-arrival-two-l-children", inst, "target-behind", p, d.verdict,
          "regression (was refuted by a bug of exactstreet's): at the reached g_r = 2 the "
          "pocket opens into the R gap 4 and two L gaps, 10 (primitive) and 8 (hiding t); rule "
          "2 names one g_l, the paper's words do not say which; the splits read one at a time "
          "gave the last, 10, and t hid behind 8 after move 1. Now the reading (the oracle: "
          "the most advanced non-primitive L gap) chooses among the children of one label: "
          "g_l = 8, target-behind and update-rules hold; in general position (G1, G2)", d)


def recompute(name: str, claim: str, params: Any, note: str) -> None:
    from exactstreet.registry import decide
    from exactstreet.streets.builders import instance_from_json

    inst = instance_from_json(json.loads((INSTANCES / f"{name}.json").read_text()), name)
    v = decide(inst.street(), claim, params).verdict
    write(name, inst, claim, params, v, note)


def main() -> None:
    t_funnel_small()
    rand_small()
    identify_staircase()
    update_rules_replaced()
    staircase_arrival()
    arrival_two_l_children()
    additive_staircase()
    print(f"wrote {sorted(p.name for p in INSTANCES.glob('*.json'))}")


if __name__ == "__main__":
    main()
