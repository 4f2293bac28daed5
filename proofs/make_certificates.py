"""(Re)create ``proofs/certificates/<claim>-<name>.cert.json`` from the committed instances.

For every ``proofs/instances/<name>.json`` with its ``<name>.verdict.json`` (claim and walk
parameters), decide the claim again with :func:`exactstreet.claims.decide` and, when
:mod:`exactstreet.certificates.certificate` is importable and the claim is certifiable there, write
the certificate with ``certificate_for(street, [(claim, params, decision)])`` and
``write_certificate``.  ``rand-ratio-5.33`` (the certified expectation) is certified by its
subdivision: every box with its probability, its proved contribution and its walk as
constructions in the step factors, which the checker re-verifies over the whole box
(docs/certificates.md, "The certified expectation").  A claim the checker cannot re-derive is
reported and skipped.  A verdict that no longer matches the committed one stops the script
with exit 1 (the dossier would be stale).

Run from the project root: ``python3 -m proofs.make_certificates``.  Check the results with
the independent checker: ``exactstreet verify proofs/certificates/<name>.cert.json``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
INSTANCES = ROOT / "proofs" / "instances"
CERTS = ROOT / "proofs" / "certificates"


def _params(d: dict[str, Any]) -> Any:
    from exactstreet.claims import WalkParams
    from exactstreet.numbers.rational import Q

    kw: dict[str, Any] = {}
    for k, v in d.items():
        if v is None:
            continue
        kw[k] = Q(v) if k in ("unit", "eps") and isinstance(v, str) else v
    return WalkParams(**kw)


def main() -> int:
    from exactstreet.claims import CORRECTED, det_ratio_additive
    from exactstreet.registry import decide
    from exactstreet.streets.builders import instance_from_json

    try:
        from exactstreet.certificates import certificate as certificates
    except ImportError:
        print("exactstreet.certificates.certificate is not importable: no certificate written")
        return 0
    CERTS.mkdir(parents=True, exist_ok=True)
    stale = 0
    for vpath in sorted(INSTANCES.glob("*.verdict.json")):
        name = vpath.name.removesuffix(".verdict.json")
        rec = json.loads(vpath.read_text())
        inst = instance_from_json(json.loads((INSTANCES / f"{name}.json").read_text()), name)
        street = inst.street()
        claim, params = rec["claim"], _params(rec["params"])
        if claim in CORRECTED:  # decided by its own decider, certified by its det-ratio-9 walk
            decision = det_ratio_additive(street, params)
        else:
            decision = decide(street, claim, params)
        if decision.verdict.status != rec["status"]:
            print(f"{name}: {claim} is now {decision.verdict.status}, the dossier says "
                  f"{rec['status']}: stale")
            stale += 1
            continue
        if claim not in certificates.CERTIFIABLE:
            print(f"{name}: {claim} {decision.verdict.status} ({decision.verdict.detail}); not "
                  "certifiable by the checker, verdict JSON only")
            continue
        cert = certificates.certificate_for(street, [(claim, params, decision)])
        out = CERTS / f"{claim}-{name.removeprefix(claim + '-')}.cert.json"
        certificates.write_certificate(out, cert)
        print(f"wrote {out.relative_to(ROOT)}: {claim} {decision.verdict.status}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
