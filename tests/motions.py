"""Motion drivers shared by the engine comparisons (tests/test_world.py, tests/test_lazy_events.py):
not a strategy's walk, but motion primitives chosen to stop inside pieces and turn on lines."""

from __future__ import annotations

from exactstreet.geometry.visibility import is_visible
from exactstreet.numbers.rational import Q


def turning_target(w, i: int) -> int | None:
    """The vertex move ``i`` heads for: of the reflex vertices and ``t`` the robot sees (not
    the one it stands on), ordered along the boundary from ``s`` with ``t`` last, the farthest
    for three moves, then the one before it for three; ``None`` when none is seen."""
    S = w.street
    P = S.polygon
    ks = [k for k in P.reflex_vertices() + [S.t] if P.vertices[k] != w.position
          and is_visible(P, w.position, P.vertices[k])]
    if not ks:
        return None
    ks.sort(key=lambda k: (k - S.s) % P.n if k != S.t else P.n)
    return ks[-1 - (i // 3) % min(2, len(ks))]


def turning_length(i: int):
    """Move ``i``'s length: two short steps, then a longer one."""
    return Q(1, 2) if i % 3 else Q(5, 4)
