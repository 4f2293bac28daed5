"""Gap Navigation Tree bookkeeping: stable gap handles, primitive flags, merges remembered.

Based on: B. Tovar, R. Murrieta-Cid, S. M. LaValle, "Distance-optimal navigation in an unknown
environment without sensing distances", IEEE T-RO 23(3), 2007, section III (the GNT update
rules) and docs/design.md section 2.5:

* every gap seen at the start is **non-primitive** (what hides behind it was never seen);
* an **appeared** gap is **primitive** (it hides what the robot saw a moment ago);
* a **disappeared** gap is removed;
* a **merge** of two gaps makes one new node whose children are the two; it is primitive only
  when both children are;
* a **split** of a node that came from a merge restores its children (the same handles, the same
  flags), when they are the two gaps now seen; any other split keeps the splitting gap's handle
  for the gap at the same vertex and gives the gap appearing behind it a new handle, with the
  parent's flag (a part of an unseen region is unseen; a part of a seen one was seen).

The tree knows vertices only as opaque identities of gaps (the world's ground truth maps them);
it holds no coordinate.  Handles are positive integers handed out in increasing order.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

__all__ = ["GapNavigationTree", "GapNode", "GntChange"]


@dataclass
class GapNode:
    """One gap as the tree tracks it (mutable only inside the tree)."""

    handle: int
    vertex: int
    label: str
    primitive: bool
    children: tuple[GapNode, ...] = field(default_factory=tuple)


@dataclass(frozen=True)
class GntChange:
    """What one event did to the handles: ``before -> after`` (see sensor.EventView)."""

    kind: str
    before: tuple[int, ...]
    after: tuple[int, ...]


class GapNavigationTree:
    """The robot's record of its gaps.  Build it from the gaps at the start."""

    def __init__(self, start: Iterable[tuple[int, str]]) -> None:
        self._next = 1
        self.nodes: dict[int, GapNode] = {}  # by vertex of the gap
        for vertex, label in start:
            self.nodes[vertex] = self._new(vertex, label, primitive=False)

    def _new(self, vertex: int, label: str, *, primitive: bool,
             children: tuple[GapNode, ...] = ()) -> GapNode:
        node = GapNode(self._next, vertex, label, primitive, children)
        self._next += 1
        return node

    def by_handle(self, handle: int) -> GapNode | None:
        for node in self.nodes.values():
            if node.handle == handle:
                return node
        return None

    # -- the update rules ---------------------------------------------------------------------

    def appear(self, vertex: int, label: str) -> GntChange:
        if vertex in self.nodes:
            raise AssertionError(f"appearance of a gap at vertex {vertex}, already tracked")
        node = self.nodes[vertex] = self._new(vertex, label, primitive=True)
        return GntChange("appearance", (), (node.handle,))

    def disappear(self, vertex: int, kind: str = "disappearance") -> GntChange:
        node = self._pop(vertex, kind)
        return GntChange(kind, (node.handle,), ())

    def merge(self, survivor: int, absorbed: int) -> GntChange:
        """``absorbed``'s gap hides behind ``survivor``'s (same angle, then gone)."""
        a, b = self._pop(survivor, "merge"), self._pop(absorbed, "merge")
        node = self._new(survivor, a.label, primitive=a.primitive and b.primitive,
                         children=(a, b))
        self.nodes[survivor] = node
        return GntChange("merge", (a.handle, b.handle), (node.handle,))

    def split(self, splitting: int, appearing: int, label: str) -> GntChange:
        """``splitting``'s gap splits: a gap at ``appearing`` (label ``label``) shows behind."""
        parent = self._pop(splitting, "split")
        if appearing in self.nodes:
            raise AssertionError(f"split shows vertex {appearing}, already tracked")
        kids = parent.children
        if len(kids) == 2 and {k.vertex for k in kids} == {splitting, appearing}:
            near, far = (kids if kids[0].vertex == splitting else kids[::-1])
        else:
            near = GapNode(parent.handle, splitting, parent.label, parent.primitive)
            far = self._new(appearing, label, primitive=parent.primitive)
        self.nodes[splitting], self.nodes[appearing] = near, far
        return GntChange("split", (parent.handle,), (near.handle, far.handle))

    def _pop(self, vertex: int, kind: str) -> GapNode:
        try:
            return self.nodes.pop(vertex)
        except KeyError:
            raise AssertionError(f"{kind} of a gap at vertex {vertex}, which is not tracked"
                                 ) from None

    # -- views ----------------------------------------------------------------------------------

    def ordered(self, vertices: Sequence[int]) -> list[GapNode]:
        """The nodes of the gaps at ``vertices`` (a sensor reading's order).  Every gap seen must
        be tracked and every tracked gap seen: a mismatch is a broken invariant, reported."""
        if set(vertices) != set(self.nodes):
            raise AssertionError(f"the tree tracks {sorted(self.nodes)} but the sensor sees "
                                 f"{sorted(vertices)}")
        return [self.nodes[v] for v in vertices]
