"""Claim ``lemma-angle`` (paper Lemma 3 and its use in the proof of Theorem 4).
"""

from __future__ import annotations

from typing import Any

from ..numbers.algebraic.real import sign, to_decimal
from ..numbers.scalar import Scalar, ScalarPoint
from ..streets.street import Street
from .funnels import funnel_runs, line_search_length, point_distance
from .verdicts import Verdict
from .walks import Decision, WalkParams, recorded_walk, walk_for

__all__ = [
    "lemma_angle",
    "lemma_angle_family",
]

# -- lemma-angle (paper Lemma 3 and its use in the proof of Theorem 4) -------------------------


def lemma_angle(street: Street, params: WalkParams, /) -> Decision:
    """Claim ``lemma-angle`` in the form the proof of the paper's Theorem 4 uses it: *the
    opening angle never exceeds pi, so the detour is at most the one at angle pi*.

    Checked on every funnel of the walk: the path the robot walks while the funnel runs is at
    most :func:`line_search_length` of the same zig-zag on a line (angle pi) for a target at the
    straight distance from the funnel's start to where it ends, on the side of its last stage.
    The monotone form (detour non-decreasing in the angle, over a family of streets) is
    :func:`lemma_angle_family`.  A walk without a funnel holds vacuously (said so)."""
    from ..streets.street import decide_street

    claim = "lemma-angle"
    if not decide_street(street).street:
        return Decision(Verdict(claim, "undecided", "the polygon is not a street for (s, t)"))
    walk, rec = recorded_walk(street, params)
    if not walk.reached:
        return Decision(Verdict(claim, "undecided", f"the walk ended {walk.outcome}"), walk)
    runs = funnel_runs(walk, rec, params)
    p = rec.policy
    for r in runs:
        x = point_distance(r.start, r.end)
        line = line_search_length(x, r.last_side_is_first, r.factor, a1=p.a1, a2=p.a2,
                                  ratio=p.ratio)
        if sign(r.length - line) > 0:
            return Decision(Verdict(claim, "refuted",
                                    f"funnel {r.index + 1} (moves {r.first + 1}-{r.last + 1}): "
                                    f"the robot walks {to_decimal(r.length, 12)} where the line "
                                    f"search (angle pi) walks {to_decimal(line, 12)} for the "
                                    f"same distance {to_decimal(x, 12)}",
                                    {"funnel": str(r.index + 1),
                                     "path_in_funnel": to_decimal(r.length, 15),
                                     "line_search": to_decimal(line, 15),
                                     "distance": to_decimal(x, 15)}), walk)
    return Decision(Verdict(claim, "holds", f"{len(runs)} funnels, each within the line "
                            "search's path for its distance" if runs else
                            "no funnel on this walk (holds vacuously)",
                            {"funnels": str(len(runs))}), walk)


def opening_angle_cos(street: Street, gl: int, gr: int, at: ScalarPoint, /) -> Scalar:
    """``cos`` of the opening angle at point ``at`` between the vertices ``gl`` and ``gr``
    (internal indices), exact (a quotient of square roots)."""
    V = street.polygon.vertices
    u = (V[gl][0] - at[0], V[gl][1] - at[1])
    w = (V[gr][0] - at[0], V[gr][1] - at[1])
    return (u[0] * w[0] + u[1] * w[1]) / (point_distance(at, V[gl]) * point_distance(at, V[gr]))


def lemma_angle_family(members: Any, params: WalkParams | None = None, /) -> Verdict:
    """Lemma 3 as a monotonicity over a family: ``members`` are streets that differ (by the
    caller's construction) only in the opening angle at ``s``; sorted by that angle, exactly
    (via its cosine at ``s`` between the robot's first ``g_l``, ``g_r``), the detours
    ``path - shortest`` must be non-decreasing.  Exact comparisons throughout; ``undecided`` if a
    walk does not reach ``t`` or ``s`` is not in a funnel."""
    import functools

    p = params or WalkParams()
    claim = "lemma-angle"
    rows = []
    for street in members:
        walk = walk_for(street, p)
        gl, gr = walk.start_policy
        if not walk.reached or gl is None or gr is None:
            return Verdict(claim, "undecided", f"a member's walk ended {walk.outcome} or s is "
                           "not in a funnel")
        at = street.polygon.vertices[street.s]
        rows.append((opening_angle_cos(street, gl, gr, at), walk.length - walk.shortest_length))
    # larger angle = smaller cosine
    rows.sort(key=functools.cmp_to_key(lambda a, b: -sign(a[0] - b[0])))
    for (c0, d0), (c1, d1) in zip(rows, rows[1:], strict=False):
        if sign(c0 - c1) != 0 and sign(d1 - d0) < 0:
            return Verdict(claim, "refuted",
                           f"opening angle arccos({to_decimal(c1, 8)}) > arccos("
                           f"{to_decimal(c0, 8)}) but the detour drops from "
                           f"{to_decimal(d0, 12)} to {to_decimal(d1, 12)}",
                           {"cos_small_angle": to_decimal(c0, 15),
                            "cos_large_angle": to_decimal(c1, 15),
                            "detour_small_angle": to_decimal(d0, 15),
                            "detour_large_angle": to_decimal(d1, 15)})
    return Verdict(claim, "holds", f"detour non-decreasing in the opening angle over "
                   f"{len(rows)} members", {"members": str(len(rows))})
