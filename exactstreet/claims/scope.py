"""The scope of a verdict: is it about the paper, or about a reading, a variant, a degeneracy?
"""

from __future__ import annotations

from typing import Any

from ..numbers.algebraic.real import is_real
from ..robot.simulate import Walk
from ..streets.street import Street

# -- scope: is a verdict about the paper, or about a reading, a variant, a degeneracy? ----------
# (issue 17; docs/semantics.md, "General position and the scope of a verdict")

#: The scope kinds, in the order a verdict's scope is decided (``unscoped``: a verdict with no
#: instance to decide it from, such as a family's).
SCOPES = ("variant", "reading", "degeneracy", "paper", "unscoped")


def degeneracies(street: Street, walk: Walk | None = None, /) -> list[str]:
    """The departures from general position of ``street`` (and, when given, of ``walk``) that
    the paper's model does not include (docs/semantics.md), each named; ``[]``: general.

    * **G1** the start ``s`` (a vertex) lies on no critical segment but its own: no inflection
      ray of another vertex, no bitangent complement of a pair without ``s``, no target line
      (the ray beyond a reflex vertex away from ``t``) — each as the segment from its origin
      to where it leaves the polygon.  There the robot would start on a line where the gaps
      change (two gaps on one ray, a gap seen edge-on).  Collinearities elsewhere matter only
      where the walk meets them, which G2 decides.
    * **G2** at every point of the walk that is not a polygon vertex, the events lie on one
      critical segment, except one split and one disappearance at one point, which the paper
      includes ("the split and disappearance events may occur concurrently", section 2.3).  At
      a reached vertex all of its lines meet: inherent to the motion, not a degeneracy.

    Flat (straight-angle) vertices are no degeneracy: the sensor sees one edge, and ``s`` may
    be any boundary point in the paper.  Exact (rational tests).  Time O(L) for ``L``
    critical segments, plus the walk's events."""
    from ..geometry.critical import critical_lines
    from ..geometry.kernel import on_segment
    from ..robot.world import World

    P = street.polygon
    V = P.vertices
    inp = P.input_index
    out: list[str] = []
    segs: list[tuple[str, tuple[int, ...], Any, Any]] = []
    for c in critical_lines(P):
        segs.append((c.kind, tuple(c.vertices), c.origin, c.exit.point))
    world = World(street, record_truth=False)
    for a, b in world.target_lines:
        w = next(i for i in range(P.n) if V[i] == a)
        segs.append(("target", (w, street.t), a, b))
    for kind, own, a, b in segs:
        for k in (street.s,):
            if k in own or not on_segment(V[k], a, b):
                continue
            what = {"inflection": f"the inflection ray of {inp(own[0])}",
                    "bitangent": f"the bitangent line ({inp(own[0])}, {inp(own[1])})",
                    "target": f"the target line beyond {inp(own[0])}"}[kind]
            out.append(f"s ({inp(k)}) lies on {what}")
    if walk is not None:
        for i, step in enumerate(walk.steps):
            r = step.record
            for where, pt in (("start", r.start), ("stop", r.stop)):
                evs = [e for e in r.events if e.point is pt or e.point == pt]
                if not evs or (not any(is_real(c) for c in pt)
                               and any(V[k] == (pt[0], pt[1]) for k in range(P.n))):
                    continue
                lines = {id(e.line) for e in evs if e.line is not None}
                if any(e.kind in ("target-seen", "target-lost") for e in evs):
                    lines.add(-1)
                kinds = sorted(e.kind for e in evs)
                if len(lines) >= 2 and kinds != ["disappearance", "split"]:
                    out.append(f"move {i + 1}: {len(evs)} events ({', '.join(kinds)}) on "
                               f"{len(lines)} critical segments at one point ({where})")
    return list(dict.fromkeys(out))


def scope_of(verdict: Any, /, *, street: Any = None, walk: Walk | None = None,
             reading: str | None = None, arrival: str | None = None) -> tuple[str, str]:
    """``(kind, detail)``: what a verdict speaks about (:data:`SCOPES`).

    ``variant`` — walked with a rule that is not the paper's (``arrival="restart"``);
    ``reading`` — the robot named ``g_l``/``g_r`` with a labels-only reading of exactstreet's
    (``scan``, ``adjacent``; the paper defines them as the most advanced non-primitive gaps,
    the ``oracle``), or the claim is about such a reading (``identify-*``);
    ``degeneracy`` — the instance or walk departs from general position in a way the paper's
    model does not include (:func:`degeneracies`, named in ``detail``);
    ``paper`` — none of these: a refutation of this scope refutes the paper.
    ``reading``/``arrival`` default to what ``walk.policy`` names; ``verdict`` may be a
    :class:`Verdict` or a :class:`Decision` (its walk is used)."""
    walk = walk if walk is not None else getattr(verdict, "walk", None)
    v = getattr(verdict, "verdict", verdict)
    if walk is not None:
        parts = walk.policy.split("/")
        reading = reading or (parts[1] if len(parts) > 1 else None)
        arrival = arrival or ("restart" if parts[-1] == "restart" else "rules")
        street = street if street is not None else walk.street
    exp = getattr(verdict, "expectation", None)
    if exp is not None:
        reading = reading or exp.reading
        street = street if street is not None else exp.street
    degen = [] if street is None else degeneracies(street, walk)
    extra = f"; also: {'; '.join(degen)}" if degen else ""
    if arrival == "restart":
        return "variant", "arrival=restart (not the paper's rule at a reached vertex)" + extra
    if v.claim.startswith("identify-") or (reading is not None and reading != "oracle"):
        r = v.claim.removeprefix("identify-") if v.claim.startswith("identify-") else reading
        return "reading", f"the labels-only reading {r!r}" + extra
    if degen:
        return "degeneracy", "; ".join(degen)
    if street is None:
        return "unscoped", "no instance or walk to decide the scope from (a family verdict)"
    return "paper", "general position, the paper's rules and g_l, g_r"
