"""The event classifier: what a change of the gap reading at one point of a straight motion is.

Based on: docs/events.md ("Classification and GNT rules", one rule per row) and docs/design.md
§2.6; Tovar, Murrieta-Cid, LaValle 2007 for the four events and the tree's rules.

The world (:mod:`exactstreet.robot.world`) finds the event points of a motion and the readings on
either side; :class:`EventClassifier` says what happened there — appearances, disappearances,
merges and splits, each explained by a critical line through the point or marked
``unexplained-…`` — and applies it to the Gap Navigation Tree.  It is the one event classifier
of exactstreet: ``World.walk_toward`` runs it, and :func:`exactstreet.robot.events.motion_events`
(``exactstreet move``) logs what it finds.  Every decision is an exact visibility or pocket test.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

from ..geometry.critical import CriticalLine
from ..geometry.kernel import Point
from ..geometry.polygon import Polygon
from ..geometry.visibility import visible_between
from ..numbers.algebraic.real import sign
from ..numbers.scalar import ScalarPoint
from ..streets.street import Street
from .gaps import GapReading
from .gnt import GapNavigationTree, GntChange
from .groundtruth import pocket_of
from .nextevent import restoring_first

__all__ = ["EventClassifier", "WorldEvent", "edge_ends", "lines_through", "on_edge_of",
           "on_segment", "vertex_at"]


@dataclass(frozen=True)
class WorldEvent:
    """One classified change, in the world's terms (vertices are internal indices)."""

    kind: str
    vertices: tuple[int, ...]
    point: ScalarPoint
    line: CriticalLine | None
    change: GntChange | None



def on_segment(m: Point, a: Point, b: Point) -> bool:
    """Whether ``m`` lies on the closed segment ``a b`` (exact signs)."""
    if a == b:
        return m == a
    c = (b[0] - a[0]) * (m[1] - a[1]) - (b[1] - a[1]) * (m[0] - a[0])
    if sign(c) != 0:
        return False
    return sign((m[0] - a[0]) * (b[0] - a[0]) + (m[1] - a[1]) * (b[1] - a[1])) >= 0 and sign(
        (m[0] - b[0]) * (a[0] - b[0]) + (m[1] - b[1]) * (a[1] - b[1])) >= 0



def lines_through(segs: Sequence[tuple[str, Any, Point, Point]],
                  on: frozenset[int]) -> list[CriticalLine]:
    """The critical lines among the segments ``on`` of ``segs`` (``World.segs``), in index
    order."""
    return [segs[i][1] for i in sorted(on) if segs[i][0] == "line"]


def vertex_at(segs: Sequence[tuple[str, Any, Point, Point]], on: frozenset[int]) -> int | None:
    """The vertex among the segments ``on`` of ``segs`` (the robot stands on it), if any."""
    for i in on:
        if segs[i][0] == "vertex":
            return segs[i][1]  # type: ignore[no-any-return]
    return None


def edge_ends(P: Polygon, w: int) -> tuple[int, int]:
    """The vertices reached from ``w`` along each of its edges, passing straight-angle
    vertices (an edge split by flat vertices is one edge for the sensor: a robot standing on
    ``w`` sees along it the gap at its far end)."""
    n = P.n
    ends = []
    for step in (1, -1):
        k = (w + step) % n
        while P.is_flat(k) and k != w:
            k = (k + step) % n
        ends.append(k)
    return ends[0], ends[1]

def on_edge_of(P: Polygon, m: Point, w: int) -> bool:
    """Whether ``m`` lies on an edge of vertex ``w`` (the robot on the boundary sees ``w``'s
    gap along that edge, the boundary part of ``w``'s critical line).  The robot is on the
    boundary only at a vertex or moving along an edge from one, so ``m`` is rational here."""
    V, n = P.vertices, P.n
    if not all(isinstance(c, type(V[0][0])) or isinstance(c, int) for c in m):
        return False
    for step in (1, -1):  # along each edge of w, through straight-angle vertices
        k = (w + step) % n
        while P.is_flat(k) and k != w:
            k = (k + step) % n
        if on_segment(m, V[w], V[k]):
            return True
    return False


@dataclass
class EventClassifier:
    """One change of the gaps at the point ``m`` being classified (:meth:`run`, called by
    :meth:`~exactstreet.robot.world.World.walk_toward` through ``World._classify``): the
    readings on either side, the lines through ``m``, and the events found so far.

    ``street``: the street walked; ``segs``: the world's segments (``World.segs``), of which
    ``on`` are those through ``m``; ``gnt``: the tree, changed in place by the rules.

    ``gone`` / ``new``: the gap vertices that vanished / showed up and that no rule has
    explained yet; every rule takes out the ones it explains.  The rules are the methods listed
    in :attr:`RULES`, in that order (docs/events.md, "Classification and GNT rules"; the
    numbered items are that page's "Decision: the primitive flag")."""

    street: Street
    segs: Sequence[tuple[str, Any, Point, Point]]
    gnt: GapNavigationTree
    before: GapReading
    after: GapReading
    m: Point
    on: frozenset[int]
    before_at: Point
    after_at: Point
    touched: tuple[int, ...]
    out: list[WorldEvent] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.P = self.street.polygon
        self.bv = {g.vertex: g for g in self.before.gaps}
        self.av = {g.vertex: g for g in self.after.gaps}
        self.gone = [w for w in self.bv if w not in self.av]
        self.new = [w for w in self.av if w not in self.bv]
        self.lines = lines_through(self.segs, self.on)
        self.at = vertex_at(self.segs, self.on)  # the vertex the robot stands on, if any

    # -- exact tests and the lines' pairs -------------------------------------------------------

    def hidden_at(self, q: Point, b: int) -> bool:
        return not visible_between(self.P, q, self.P.vertices[b])

    def held(self, q: Point, gaps: dict[int, Any], a: int, b: int) -> bool:
        """Whether the pocket of gap ``a`` at ``q`` (a sample of a piece) holds vertex ``b``:
        the gap that splits off ``b`` is the one whose pocket held it (and ``b`` merges into the
        one whose pocket holds it after).  Several pair lines ``(a, b)`` sharing ``b`` pass
        through ``m`` when reflex vertices are collinear (``a1, a2, b`` on one line, the robot on
        it or standing on ``a1``); only the holder's line explains the change (item 6).
        O(n log n)."""
        return pocket_of(self.P, q, gaps[a]).hides_vertex(b, self.P.n)

    def pair_of(self, c: CriticalLine) -> tuple[int, int]:
        """The pair a line explains: a bitangent's two vertices; for an inflection ray of ``a``
        along its edge, ``a`` and the edge's far end, passing straight-angle vertices (an edge
        split by flat vertices is one edge for the sensor, :func:`edge_ends`; item 7)."""
        P = self.P
        a, nb = c.vertices
        if c.kind != "inflection":
            return a, nb
        step = 1 if nb == (a + 1) % P.n else -1
        k = nb
        while P.is_flat(k) and k != a:
            k = (k + step) % P.n
        return a, k

    def pair_line(self, c: CriticalLine) -> bool:
        """A bitangent complement, or an inflection ray extending an edge between two reflex
        vertices: on it the far one is seen along the edge behind the near one, so crossing it
        is a merge or split of that pair (a degenerate bitangent; item 2)."""
        return c.kind == "bitangent" or self.P.is_reflex(self.pair_of(c)[1])

    def edge_on(self, b: int) -> bool:
        """``m`` lies on ``b``'s own inflection ray, along ``b``'s edge ``(b, k)``, ``k`` convex:
        just past the line ``b``'s pocket is the wedge between that edge and the sight line,
        swept (seen) as the robot crosses; in the limit it is empty.  So ``b`` appears
        (primitive) even when the line is also a pair line ``(a, b)`` with ``b`` hidden behind
        ``a`` before: nothing of ``a``'s unseen pocket goes with it (item 9).  (With ``k``
        reflex the pocket goes on past ``k``.)"""
        return any(c2.kind == "inflection" and c2.vertices[0] == b
                   and not self.P.is_reflex(self.pair_of(c2)[1]) for c2 in self.lines)

    def inflection_of(self, w: int) -> CriticalLine | None:
        """The inflection ray of ``w`` through ``m``, if any."""
        return next((c for c in self.lines if c.kind == "inflection" and c.vertices[0] == w),
                    None)

    def restores(self, c: CriticalLine) -> bool:
        """Whether a split along ``c`` restores the children remembered by a merge."""
        if not self.pair_line(c):
            return False
        a, b = self.pair_of(c)
        node = self.gnt.nodes.get(a)
        return node is not None and {k.vertex for k in node.children} == {a, b}

    def partner(self, x: int) -> int | None:
        """The ``b`` such that a split along a pair line ``(x, b)`` restores the children
        remembered by a merge (node ``x``'s children are exactly ``{x, b}``), else ``None``:
        :meth:`restores` as :func:`~exactstreet.robot.nextevent.restoring_first` asks it."""
        node = self.gnt.nodes.get(x)
        kids = set() if node is None else {k.vertex for k in node.children}
        return next(iter(kids - {x})) if len(kids) == 2 and x in kids else None

    # -- the rules, in the order of RULES -------------------------------------------------------

    def ends_in_place(self) -> None:
        """Rows "label of ``w`` flips" and "stop on the inflection ray of a shown gap ``w``"
        (items 3 and 5): a gap present on both sides ends here and starts again.

        A label flips only where the robot passes through ``w``'s vertex (the only place both
        its inflection rays meet), where the vertex is no gap of itself: the old gap
        disappears and a new one appears on the other side, primitive, since what it hides was
        seen a moment ago.  A *touch* — the robot stops on the inflection ray of a shown
        non-primitive ``w``, whose pocket is empty there (seen edge-on) — is the limit of
        passing the ray and coming back: ``w`` disappears and reappears primitive.  Either way,
        what comes out from behind ``w`` was in the old gap's pocket, so it splits off the old
        node (and keeps its flag) before that one goes; the reappearance is left to
        :meth:`appearances`."""
        bv, av = self.bv, self.av
        for w in [w for w in bv if w in av and (bv[w].label != av[w].label or (
                w in self.touched and not self.gnt.nodes[w].primitive))]:
            for c in self.lines:
                if c.vertices[0] == w and self.pair_line(c):
                    self.split_along(c)
            c = self.inflection_of(w)
            kind = "disappearance" if (c is not None or self.at == w) else \
                "unexplained-disappearance"
            self.out.append(WorldEvent(kind, (w,), self.m, c, self.gnt.disappear(w)))
            self.new.append(w)

    def leaves_vertex(self) -> None:
        """Row "robot leaves vertex ``w``" (item 1): the vertex it stood on becomes a gap behind
        it, primitive (what it hides was seen from the vertex a moment ago).  A neighbour seen
        along ``w``'s edges — through straight-angle vertices — while the robot stood on ``w``
        and hidden now merges into ``w``, and carries its flag: what it hid is still unseen."""
        for w in [w for w in self.new if w == self.at]:
            self.new.remove(w)
            self.out.append(WorldEvent("appearance", (w,), self.m, None,
                                       self.gnt.appear(w, self.av[w].label.value)))
            for b in [b for b in self.gone if b in edge_ends(self.P, w)
                      and self.hidden_at(self.after_at, b)]:
                self.gone.remove(b)
                self.out.append(WorldEvent("merge", (w, b), self.m, None, self.gnt.merge(w, b)))

    def along_pair_lines(self) -> None:
        """Rows "``w`` vanishes, ``a`` present", "``w`` appears, ``a`` present" and "``w``
        vanishes as ``a`` appears" on a pair line through ``m`` (:meth:`pair_line`), one line
        at a time: :meth:`appears_along_its_edge`, then :meth:`merge_along`, else
        :meth:`split_along`.

        Several splits off one gap at one point undo its merges last-in first-out (item 8): the
        split that restores the node's remembered children (:meth:`restores`) goes first, so
        the next one finds its own merge (in index order the inner split would come first and
        restore nothing)."""
        # the order of the scan next(c for c in pending if restores(c)), indexed by pair
        # (robot/nextevent.restoring_first: O(1) amortized a step instead of O(k))
        for c in restoring_first(self.lines,
                                 lambda c: self.pair_of(c) if self.pair_line(c) else None,
                                 self.partner):
            if not self.pair_line(c):
                continue
            self.appears_along_its_edge(c)
            if not self.merge_along(c):
                # when the robot stands on a itself (it has reached a: a is gone too), the
                # region behind b is part of a's pocket, so b inherits a's flag through the
                # split before a is removed as reached
                self.split_along(c)

    def appears_along_its_edge(self, c: CriticalLine) -> None:
        """Row "``w`` vanishes as ``a`` appears" (items 2, 7): the ray along the edge
        ``(w, a)`` of two reflex vertices — across flat vertices — crossed where ``w`` goes
        behind ``a`` as ``a``'s gap appears.  An appearance of ``a`` here, and
        :meth:`merge_along` then merges ``w`` into it, so the merged gap keeps ``w``'s flag (its
        pocket is ``w``'s and the sliver just seen) and a split back restores ``w``."""
        a, b = self.pair_of(c)
        if c.kind == "inflection" and a in self.new and b in self.gone:
            self.new.remove(a)
            self.out.append(WorldEvent("appearance", (a,), self.m, c,
                                       self.gnt.appear(a, self.av[a].label.value)))

    def merge_along(self, c: CriticalLine) -> bool:
        """Row "``w`` vanishes, ``a`` present" (items 4, 6): ``merge (a, w)`` along the pair
        line ``c``, when ``w`` is hidden after, in ``a``'s pocket — a degenerate bitangent (an
        edge along the line) whose ``w`` is seen after is no merge, it disappears at its
        inflection ray.  Decided by one exact visibility test and one pocket test at the sample
        point after.  ``True`` when it merged."""
        a, b = self.pair_of(c)
        if a in self.gnt.nodes and a in self.av and b in self.gone and self.hidden_at(
                self.after_at, b) and self.held(self.after_at, self.av, a, b):
            self.gone.remove(b)
            self.out.append(WorldEvent("merge", (a, b), self.m, c, self.gnt.merge(a, b)))
            return True
        return False

    def split_along(self, c: CriticalLine) -> bool:
        """Row "``w`` appears, ``a`` present" (items 4, 6, 9): ``split (a, w)`` along the pair
        line ``c``, when ``w`` was hidden before, in ``a``'s pocket (a gap seen before is no
        split, it appears at its inflection ray), its pocket is not empty (``w`` is not
        *touched*: a split's part of an unseen pocket would be empty) and ``w`` is not shown
        edge-on along its own edge (:meth:`edge_on`).  ``w`` gets ``a``'s flag, or the children
        of a merge are restored.  ``True`` when it split."""
        a, b = self.pair_of(c)
        if not (a in self.bv and b in self.new and b not in self.touched
                and self.hidden_at(self.before_at, b)
                and self.held(self.before_at, self.bv, a, b)) or (
                    c.kind == "bitangent" and self.edge_on(b)):
            return False
        self.new.remove(b)
        self.out.append(WorldEvent("split", (a, b), self.m, c,
                                   self.gnt.split(a, b, self.av[b].label.value)))
        return True

    def stands_on_tracked_vertex(self) -> None:
        """Row "robot stands on a tracked ``w``", first part (item 1): the gaps now shown at
        ``w``'s neighbours — seen along its edges, through straight-angle vertices — were part
        of its pocket, so they split off it (and take its flag)."""
        for w in [w for w in self.bv if w == self.at and w in self.gnt.nodes]:
            for b in [b for b in self.new if b in edge_ends(self.P, w)
                      and b not in self.touched and self.hidden_at(self.before_at, b)]:
                self.new.remove(b)
                self.out.append(WorldEvent("split", (w, b), self.m, None,
                                           self.gnt.split(w, b, self.av[b].label.value)))

    def reaches_vertex(self) -> None:
        """Row "robot stands on a tracked ``w``", second part: the gap of the vertex the robot
        stands on is gone, ``reached``."""
        for w in [w for w in self.gone if w == self.at]:
            self.gone.remove(w)
            self.out.append(WorldEvent("reached", (w,), self.m, None,
                                       self.gnt.disappear(w, "reached")))

    def disappearances(self) -> None:
        """Rows "``w`` vanishes / appears" (the vanishing, at ``w``'s inflection ray or with the
        robot on ``w``'s edge: the boundary part of the same line) and "nothing explains it":
        what is left of the vanished gaps disappears; with no such line through ``m`` the event
        is ``unexplained-…`` — the tree follows the sensor and every claim of the walk becomes
        undecided (never guessed)."""
        for w in self.gone:
            c = self.inflection_of(w)
            kind = "disappearance"
            if c is None and not on_edge_of(self.P, self.m, w):
                kind = "unexplained-disappearance"
            self.out.append(WorldEvent(kind, (w,), self.m, c, self.gnt.disappear(w)))

    def appearances(self) -> None:
        """Rows "``w`` vanishes / appears" (the appearance, primitive; also a *touched* new gap
        and the reappearance after :meth:`ends_in_place`) and "nothing explains it", as
        :meth:`disappearances`."""
        for w in self.new:
            c = self.inflection_of(w)
            kind = "appearance"
            if c is None and not on_edge_of(self.P, self.m, w):
                kind = "unexplained-appearance"
            self.out.append(WorldEvent(kind, (w,), self.m, c,
                                       self.gnt.appear(w, self.av[w].label.value)))

    def target_flag(self) -> None:
        """Row "target flag": ``target-seen`` / ``target-lost`` (no tree change)."""
        if bool(self.before.target_visible) != bool(self.after.target_visible):
            kind = "target-seen" if self.after.target_visible else "target-lost"
            self.out.append(WorldEvent(kind, (self.street.t,), self.m, None, None))

    #: The rules in the order they apply: the special cases first, each taking the gaps it
    #: explains, then the inflection rays for the rest (``along_pair_lines`` runs
    #: ``appears_along_its_edge``, ``merge_along`` and ``split_along`` per line).
    RULES: ClassVar[tuple[Callable[[EventClassifier], None], ...]] = (
        ends_in_place, leaves_vertex, along_pair_lines, stands_on_tracked_vertex,
        reaches_vertex, disappearances, appearances, target_flag)

    def run(self) -> list[WorldEvent]:
        """Apply :attr:`RULES` in order; the events found (the tree is updated)."""
        for rule in self.RULES:
            rule(self)
        return self.out
