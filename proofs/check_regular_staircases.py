"""``target-behind`` (oracle reading, arrival by the rules) over 120 derandomized regular
staircases (``exactstreet.testing._regular_staircase``, the family of ``degenerate_streets``
where a first move reaches a reflex vertex whose pocket opens into several gaps of one label).
Prints the verdict counts, split by whether the walk is in general position
(``exactstreet.claims.degeneracies``), and the refuted details.

Run from the project root: ``python3 -m proofs.check_regular_staircases`` (about a minute).
Before the arrival fix for several rule-2 children (``exactstreet/policies/strategy.py`` of
commit ``eb39d58``): 6 of 120 refuted, all 6 in general position, each "after move 1 t hides
behind the gap at vertex 0 (or 1)"; after it: 0 of 120 (104 degenerate, 16 in general
position, all hold) (proofs/README.md).
"""

from __future__ import annotations

import sys
from collections import Counter


def main() -> int:
    from hypothesis import HealthCheck, Phase, given, settings

    from exactstreet.claims import WalkParams, decide, degeneracies
    from exactstreet.testing import _regular_staircase

    counts: Counter = Counter()
    refuted: list[str] = []

    @settings(max_examples=120, derandomize=True, deadline=None, database=None,
              phases=(Phase.generate,), suppress_health_check=list(HealthCheck))
    @given(_regular_staircase())
    def sweep(inst):
        S = inst.street()
        d = decide(S, "target-behind", WalkParams(reading="oracle"))
        general = not degeneracies(S, d.walk)
        counts[(d.verdict.status, "general position" if general else "degenerate")] += 1
        if d.verdict.status == "refuted":
            refuted.append(f"{S.polygon.n} vertices: {d.verdict.detail}")

    sweep()
    for (status, where), n in sorted(counts.items()):
        print(f"{status:9} {where:16} {n}")
    for line in refuted:
        print("refuted:", line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
