"""exactstreet.claims.perturb: exact moves of s and its neighbours, and the verdict there with its
scope (issue 17; proofs/perturbations.md)."""

from __future__ import annotations

import json
from pathlib import Path

from exactstreet.claims import WalkParams
from exactstreet.claims.perturb import DIRECTIONS, MAGNITUDES, perturbations, survival
from exactstreet.numbers.rational import Q
from exactstreet.registry import decide

INSTANCES = Path(__file__).resolve().parents[1] / "proofs" / "instances"


def _load(name):
    return json.loads((INSTANCES / f"{name}.json").read_text())


def test_perturbations_move_one_vertex_exactly():
    inst = _load("identify-scan-staircase")
    rows = list(perturbations(inst["vertices"], inst["s"]))
    assert len(rows) == 3 * len(MAGNITUDES) * len(DIRECTIONS) == 48
    base = [(Q(x), Q(y)) for x, y in inst["vertices"]]
    for k, _role, m, d, W in rows:
        moved = [i for i in range(len(W)) if W[i] != base[i]]
        assert moved == [k] and W[k] == (base[k][0] + m * d[0], base[k][1] + m * d[1])
    assert {r[1] for r in rows} == {"s", "s-1", "s+1"}


def test_the_readings_fail_only_on_the_line_through_s():
    # s = (-1, -1) lies on the bitangent line through the L gaps (-2, 0), (-3, 1) (direction
    # (-1, 1)); moved along it the reading still fails, moved across it the reading is right
    inst = _load("identify-scan-staircase")
    p = WalkParams(reading="scan")
    out = survival(inst["vertices"], inst["s"], inst["t"],
                   lambda S: decide(S, "identify-scan", p),
                   magnitudes=(Q(1, 1000),), directions=((1, -1), (1, 1)))
    by = {(o.role, o.direction): o for o in out}
    assert by[("s", (1, -1))].status == "refuted" and by[("s", (1, -1))].scope == "reading"
    assert by[("s", (1, -1))].degeneracies  # still on the line: degenerate
    assert by[("s", (1, 1))].status == "holds"


def test_det_ratio_9_survives_in_general_position():
    inst = _load("det-ratio-9-t-funnel-small")
    out = survival(inst["vertices"], inst["s"], inst["t"],
                   lambda S: decide(S, "det-ratio-9", WalkParams()),
                   magnitudes=(Q(1, 10**6),), directions=((1, 1),))
    assert [o.status for o in out] == ["refuted"] * 3
    assert all(o.scope == "paper" and not o.degeneracies for o in out)


def test_jitter_moves_every_vertex_and_breaks_the_lattice_collinearities():
    # the arrival regression (proofs/instances/target-behind-arrival-two-l-children) has six
    # collinear vertex triples; each of the 64 every-vertex moves of make_perturbations --jitter
    # leaves none (so its before-the-fix refutation there was not theirs)
    from itertools import combinations

    from exactstreet.claims.perturb import jitter
    from proofs.make_perturbations import JITTER_PATTERNS

    inst = _load("target-behind-arrival-two-l-children")

    def triples(W):
        return [(i, j, k) for i, j, k in combinations(range(len(W)), 3)
                if (W[j][0] - W[i][0]) * (W[k][1] - W[i][1])
                == (W[j][1] - W[i][1]) * (W[k][0] - W[i][0])]

    base = [(Q(x), Q(y)) for x, y in inst["vertices"]]
    assert len(triples(base)) == 6
    assert len(JITTER_PATTERNS) * len(MAGNITUDES) == 64
    for m in MAGNITUDES:
        for pat in JITTER_PATTERNS:
            W = jitter(inst["vertices"], m, pat)
            assert all(W[i] != base[i] for i in range(len(W)))
            assert triples(W) == [], (m, pat)
