"""Ordering the event candidates of a motion without zero tests of equal-by-construction values.

Based on: issue 18 items 3-4 (a zig-zag street of 98 vertices spent 94 % of its walk in exact
zero tests while sorting the candidates of :meth:`exactstreet.world.World._candidates`; every
one of them was a zero *by construction*), docs/scale.md §4.

A motion ``m(lam) = o + lam (v - o)`` (``o`` may be algebraic, ``v`` is a rational vertex) meets
the segments of the world at parameters ``lam``.  Two candidates have equal parameters exactly
when the motion meets their segments at one point.  Some of these equalities are known from
rational data alone, with no test of the algebraic ``lam``:

**Lemma E1 (crossing classes).**  Let a segment ``S`` (its supporting line ``L``, a rational
line) be met by the motion at a parameter ``lam`` (an exact test already made: the crossing
lies in ``S``) and let the motion not run along ``L``.  Then the motion line meets ``L`` in
exactly one point ``X = m(lam)``, and:

1. if ``v`` lies on ``L`` (a rational test), ``X = v`` and ``lam = 1``; this holds too for
   the one kind of found segment the motion runs along (not through the start, so met only
   where it ends at ``v``, at ``lam = 1``), which is why ``v`` is tried first;
2. else, if a rational point ``P`` the motion was shown (exactly) to pass through at
   ``lam_P`` lies on ``L``, ``X = P`` and ``lam = lam_P`` (``L`` is not the motion's line: that
   line holds ``v``);
3. two segments met by the motion on one supporting line (equal primitive integer
   equations) are met at one point, so at one ``lam``.

*Proof.* Two distinct non-parallel lines meet in one point; ``v``, ``P`` and ``X`` are points
of both the motion line and ``L``.  ∎

So the candidates fall into *classes* of proven-equal parameters: the class of the point ``v``
(value exactly ``1``), of a vertex ``P`` on the motion line (the value of its candidate), or of
a supporting line (the value of its first candidate).  Members of one class are never compared;
classes are compared through one value each (certified float intervals first, the exact sign of
the difference where they overlap, as before).  Two classes can still have equal values (a
coincidence the lemma does not see): the exact comparison then groups them, as the old pairwise
order did.  Segments the robot stands on (``on``: the stretches it runs along) get no class.

The groups, their order and their representatives (the first found of each group: its ``lam``
object, whose expression the walk goes on with) are those of :func:`group_reference`, the old
algorithm kept as the reference: both orders are the unique stable order of one exact total
preorder, so they agree (``tests/test_nextevent.py`` compares them on generated and degenerate
streets, the bundled examples and the benchmark families).

Time: O(k) rational tests for the classes, O(c log c) comparisons of the ``c`` class values.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any

from ..geometry.filters import real_interval
from ..numbers.algebraic.real import is_real, sign
from ..numbers.rational import Q

Q1 = Q(1)

__all__ = ["RATIONAL_SORT", "USE_REFERENCE", "ends_at_vertex", "group_candidates",
           "group_rational", "group_reference", "line_key",
           "restoring_first", "restoring_first_reference"]

#: Tests and benchmarks set this to run :func:`group_reference` in place of
#: :func:`group_candidates` (the old path, kept as the reference).
USE_REFERENCE = False
#: With every parameter rational, sort by the rationals themselves (:func:`group_rational`)
#: instead of :func:`group_reference`'s intervals and comparison function (``False``: the
#: reference; a comb of 300 vertices spent half its walk there, 2,800 candidates a move).
RATIONAL_SORT = True


@functools.lru_cache(maxsize=1 << 16)
def line_key(a: Any, b: Any) -> tuple[int, int, int]:
    """The supporting line of the rational points ``a != b`` as primitive integers
    ``(A, B, C)``, ``A x + B y = C``, with ``(A, B)``'s first non-zero entry positive: equal
    keys are equal lines."""
    A = -(b[1] - a[1])
    B = b[0] - a[0]
    C = B * a[1] + A * a[0]
    den = math.lcm(*(int(getattr(q, "denominator", 1)) for q in (A, B, C)))
    ia, ib, ic = (int(q * den) for q in (A, B, C))
    g = math.gcd(ia, ib, ic)
    if ia < 0 or (ia == 0 and ib < 0):
        g = -g
    return ia // g, ib // g, ic // g


def _on_line(key: tuple[int, int, int], p: Any) -> bool:
    A, B, C = key
    return A * p[0] + B * p[1] == C


def _cmp_values(a: tuple[Any, Any], b: tuple[Any, Any]) -> int:
    # the old comparison: certified float intervals, else the exact sign of the difference
    if a[0] is b[0]:
        return 0
    ia, ib = a[1], b[1]
    if ia is not None and ib is not None:
        if ia[1] < ib[0]:
            return -1
        if ib[1] < ia[0]:
            return 1
    return sign(a[0] - b[0])


def group_reference(found: Sequence[tuple[Any, int]], lo: Any, max_param: Any
                    ) -> list[tuple[Any, frozenset[int]]]:
    """The old algorithm (verbatim from ``World._candidates``): keep ``lo < lam <= max_param``,
    sort stably by ``lam`` and group equal parameters; every comparison of overlapping
    intervals is an exact sign, zero tests of equal-by-construction values among them."""
    box = {}
    for key, x in (("lo", lo), ("hi", max_param)):
        box[key] = real_interval(x)
    cmp = _cmp_values
    kept: list[tuple[tuple[Any, Any], int]] = []
    for lam, i in found:
        iv = real_interval(lam)
        if cmp((lam, iv), (lo, box["lo"])) <= 0 or cmp((lam, iv), (max_param, box["hi"])) > 0:
            continue
        kept.append(((lam, iv), i))
    kept.sort(key=functools.cmp_to_key(lambda a, b: cmp(a[0], b[0])))
    groups: list[tuple[Any, set[int]]] = []
    last: tuple[Any, Any] | None = None
    for li, i in kept:
        if last is not None and cmp(last, li) == 0:
            groups[-1][1].add(i)
        else:
            groups.append((li[0], {i}))
            last = li
    return [(lam, frozenset(ix)) for lam, ix in groups]


def group_rational(found: Sequence[tuple[Any, int]], lo: Any, max_param: Any
                   ) -> list[tuple[Any, frozenset[int]]]:
    """:func:`group_reference` when ``lo``, ``max_param`` and every ``lam`` are rationals:
    the same filter, the same stable sort (by the exact order of the rationals, which is the
    order :func:`group_reference`'s intervals and exact signs decide) and the same groups,
    each represented by its first found ``lam``.  Time: one native sort, no interval."""
    kept = [(lam, i) for lam, i in found if lo < lam <= max_param]
    kept.sort(key=lambda x: x[0])  # stable: equal parameters keep the order found
    groups: list[tuple[Any, set[int]]] = []
    for lam, i in kept:
        if groups and groups[-1][0] == lam:
            groups[-1][1].add(i)
        else:
            groups.append((lam, {i}))
    return [(lam, frozenset(ix)) for lam, ix in groups]


def group_candidates(found: Sequence[tuple[Any, int]], lo: Any, max_param: Any,
                     segs: Sequence[tuple[str, Any, Any, Any]], v: Any,
                     on: frozenset[int]) -> list[tuple[Any, frozenset[int]]]:
    """What :func:`group_reference` returns, with the candidates of one crossing class
    (Lemma E1) never compared: ``found`` are ``(lam, index into segs)`` in the order found,
    ``v`` the motion's rational target point, ``on`` the segments through the start.  With
    every parameter rational (a motion from a rational point) it is :func:`group_reference`
    itself: no comparison is a zero test of an expression there."""
    if USE_REFERENCE or not (is_real(lo) or is_real(max_param) or any(
            is_real(lam) for lam, _ in found)):
        # rational parameters: every comparison is a cheap exact one (no zero test of an
        # expression), and the classes would only cost their rational tests
        if RATIONAL_SORT and not USE_REFERENCE:
            return group_rational(found, lo, max_param)
        return group_reference(found, lo, max_param)

    # 1. classes: a key per candidate (None: a class of its own)
    points: dict[Any, int] = {}  # rational point on the motion -> its class
    value: list[Any] = []  # class -> (value, interval)
    keys: dict[Any, int] = {}
    cls: list[int] = []
    members: list[list[int]] = []  # class -> positions in found
    v_point = (v[0], v[1])

    def new_class(key: Any, val: Any) -> int:
        c = len(value)
        value.append(val)
        members.append([])
        if key is not None:
            keys[key] = c
        return c

    # the points first (v, and vertices shown on the motion line): lines through them join
    # their class whatever the order found
    for lam, i in found:
        kind, _, a, _ = segs[i]
        if kind == "vertex" and i not in on:
            p = (a[0], a[1])
            if p not in points:
                points[p] = new_class(("pt", p), Q(1) if p == v_point else lam)
    if v_point not in points:
        points[v_point] = new_class(("pt", v_point), Q(1))
    points_v_first = [(v_point, points[v_point])] + [
        (p, pc) for p, pc in points.items() if p != v_point]
    for pos, (lam, i) in enumerate(found):
        kind, _, a, b = segs[i]
        c = None
        if i in on:
            pass  # a stretch end: no class (rare: exact comparisons)
        elif kind == "vertex":
            c = points[(a[0], a[1])]
        elif a != b:
            lk = line_key(a, b)
            c = keys.get(("line", lk))
            if c is None:
                # v first: a found segment on the motion's own line (it ends at v, the start
                # is not on it) holds v and every point of the motion, and is met at v
                for p, pc in points_v_first:
                    if _on_line(lk, p):
                        c = pc
                        break
                if c is None:
                    c = new_class(("line", lk), lam)
                else:
                    keys[("line", lk)] = c
        if c is None:
            c = new_class(None, lam)
        cls.append(c)
        members[c].append(pos)
    # 2. keep lo < value <= max_param, one test per class
    box_lo, box_hi = (lo, real_interval(lo)), (max_param, real_interval(max_param))
    live: list[tuple[tuple[Any, Any], int]] = []
    for c, val in enumerate(value):
        if not members[c]:
            continue
        li = (val, real_interval(val))
        if _cmp_values(li, box_lo) <= 0 or _cmp_values(li, box_hi) > 0:
            continue
        live.append((li, c))
    # 3. sort the classes (stably: any order of equal ones merges into one group)
    live.sort(key=functools.cmp_to_key(lambda x, y: _cmp_values(x[0], y[0])))
    groups: list[list[int]] = []  # found positions of each group
    last: tuple[Any, Any] | None = None
    for li, c in live:
        if last is not None and _cmp_values(last, li) == 0:
            groups[-1].extend(members[c])
        else:
            groups.append(list(members[c]))
            last = li
    out = []
    for g in groups:
        first = min(g)  # the representative: the first found of the group, as the old sort
        out.append((found[first][0], frozenset(found[p][1] for p in g)))
    return out


def ends_at_vertex(group: tuple[Any, frozenset[int]], max_param: Any, vertex: int,
                   segs: Sequence[tuple[str, Any, Any, Any]]) -> bool:
    """Whether the candidate group ``(lam, indices)`` is met where a motion toward ``vertex``
    with ``max_param`` the rational 1 ends, known from provenance: the group holds
    ``vertex``'s own segment, met at ``lam = 1`` exactly.  Its representative ``lam`` may be
    another member's expression equal to 1 (a line through the vertex found first), whose
    comparison with ``max_param`` was a formal zero test (21 of 28 s of a zig-zag walk of 50
    vertices).  ``False`` proves nothing (the caller compares exactly)."""
    if type(max_param) is not type(Q1) or max_param != 1:
        return False
    return any(segs[i][0] == "vertex" and segs[i][1] == vertex for i in group[1])


def restoring_first(lines: Sequence[Any], pair: Any, partner: Any) -> Any:
    """The order in which ``World._classify`` takes the critical lines through an event point:
    repeatedly the first pending line (in ``lines`` order) that *restores* — a pair line
    ``(a, b)`` whose gap ``a`` is the merge of ``a`` and ``b`` — else the first pending one.

    ``pair(c)``: ``(a, b)`` for a pair line, ``None`` otherwise; ``partner(x)``: the ``b`` with
    node ``x``'s children exactly ``{x, b}``, else ``None``, read from the tree *now*.  The
    caller applies its tree operations between the yields; they touch only the nodes of the
    yielded line's ``a`` and ``b`` (appear, merge, split of that pair), so only those two
    vertices are looked at again.  Pending lines are indexed by pair, so each step is O(1)
    amortized instead of the scan ``next(c for c in pending if restores(c))`` (O(k) per step,
    O(k^2) for the k lines through one point: 68 M calls on a comb of 1,000 vertices).  The
    scan is kept as :func:`restoring_first_reference`; ``tests/test_nextevent.py`` compares
    both on random trees changed between the steps."""
    import heapq

    if USE_REFERENCE:
        yield from restoring_first_reference(lines, pair, partner)
        return
    k = len(lines)
    pending = [True] * k
    by_pair: dict[Any, list[int]] = {}
    pairs = [pair(c) for c in lines]
    for pos, pr in enumerate(pairs):
        if pr is not None:
            by_pair.setdefault(pr, []).append(pos)
    heads = dict.fromkeys(by_pair, 0)  # first index of each list that may still be pending
    ready: list[int] = []  # positions that restored when last looked at (checked on pop)

    def look(x: Any) -> None:
        b = partner(x)
        if b is None:
            return
        lst = by_pair.get((x, b))
        if lst is None:
            return
        h = heads[(x, b)]
        while h < len(lst) and not pending[lst[h]]:
            h += 1
        heads[(x, b)] = h
        if h < len(lst):
            heapq.heappush(ready, lst[h])

    for x in {pr[0] for pr in pairs if pr is not None}:
        look(x)
    first = 0
    for _ in range(k):
        pos = None
        while ready:
            q = heapq.heappop(ready)
            pr = pairs[q]
            if pending[q] and partner(pr[0]) == pr[1]:
                pos = q
                break
        if pos is None:
            while not pending[first]:
                first += 1
            pos = first
        pending[pos] = False
        yield lines[pos]
        pr = pairs[pos]
        if pr is not None:
            for x in pr:
                look(x)


def restoring_first_reference(lines: Sequence[Any], pair: Any, partner: Any) -> Any:
    """The old scan of ``World._classify`` (the reference of :func:`restoring_first`)."""
    def restores(c: Any) -> bool:
        pr = pair(c)
        return pr is not None and partner(pr[0]) == pr[1]

    pending = list(lines)
    while pending:
        c = next((c for c in pending if restores(c)), pending[0])
        pending.remove(c)
        yield c
