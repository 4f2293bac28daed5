"""Readings: how a robot names ``g_l`` and ``g_r`` from one sensor observation.

Based on: Tabatabaei and Ghodsi, section 2.2 ("Let ``g_l`` be the most advanced non-primitive
left gap (``l``-gap) and ``g_r`` be the most advanced non-primitive right gap (``r``-gap)") and
section 3.3 ("Opening angle, the angle between ``g_r`` and ``g_l``, is always smaller than
``pi``"); docs/design.md sections 2.3, 2.8 and 3 (claims ``identify-<reading>``).

"Most advanced" is a statement about chains (closest to ``t`` along ``L`` / ``R``), but the
sensor reports labels, not chain membership, and an order, not angles.  A *reading* turns the
words into a function of the observation; each one is a separate claim ``identify-<name>``,
checked against the ground truth elsewhere, never assumed here.  The strategy calls a reading at
the start and whenever it has lost both gaps; otherwise it maintains ``g_l``/``g_r`` by the
paper's update rules (:mod:`exactstreet.policies.strategy`).

A reading is a function ``reading(obs, /, *, heading=None) -> (g_l, g_r)`` of handles (``None``
for an absent gap).  ``heading`` is the handle the robot is walking toward, the only reference
direction a robot without angles has in a cyclic order; it is ignored when it is not among the
observed gaps.  Primitive gaps are skipped by every sensor-only reading (the paper's words say
*non-primitive*).

**The linearization** (:func:`linearize`) shared by ``scan`` and ``adjacent``:

* *linear order* (robot on the boundary, e.g. at ``s``): as given.  At ``s`` the sensor scans
  counter-clockwise from the direction of ``R``'s first edge to that of ``L``'s first edge, and
  meets ``R`` from ``s`` to ``t``, then ``L`` from ``t`` back to ``s``;
* *cyclic order, heading given*: cut at the heading gap ``h``.  If ``h`` is an ``R`` gap the scan
  starts just after it (``h`` comes last); if an ``L`` gap it starts at ``h`` (``h`` comes first).
  Counter-clockwise from the heading the robot sees the mouth of the funnel, the left side back
  towards ``s``, then the right side forward, up to the heading again;
* *cyclic order, no heading*: cut at the counter-clockwise ``R -> L`` transition of the labels
  of the non-primitive gaps (the funnel's mouth, from ``g_r`` counter-clockwise to ``g_l``), if
  there is exactly one; with a single non-primitive gap, or none, any cut gives the same answer;
  otherwise there is no reference and :class:`ReadingUndefined` is raised.

The readings:

* ``oracle`` — the ground truth ``Observation.oracle``; the only reading that may look at it.
* ``scan`` — on the linearization, ``g_l`` = the **first** non-primitive ``L`` gap, ``g_r`` =
  the **last** non-primitive ``R`` gap.
* ``adjacent`` — the pair ``(g_r, g_l)`` = a non-primitive ``R`` gap immediately followed, among
  the non-primitive gaps counter-clockwise (cyclically when the order is cyclic), by a
  non-primitive ``L`` gap: the two sides of the opening angle with nothing non-primitive between.
  If exactly one such pair exists it is the answer (no reference needed); if several, the one that
  contains the heading, when exactly one does; otherwise (none, or no tie-break) ``scan``.

Time: O(k) for k gaps.  Every reading is equivariant under relabelling handles, under rotating a
cyclic order, and under mirroring (swap ``L``/``R``, reverse the order, swap ``g_l``/``g_r``);
the tests check these laws.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from ..errors import InputError
from ..robot.sensor import GapView, Observation, PolicyGaveUp

__all__ = [
    "READINGS",
    "Reading",
    "ReadingUndefined",
    "adjacent",
    "claim_id",
    "linearize",
    "oracle",
    "reading_by_name",
    "scan",
]


class ReadingUndefined(PolicyGaveUp):
    """The observation gives a reading no reference to decide (``reason`` says why)."""


class Reading(Protocol):
    """A reading: an observation (and the heading handle) to ``(g_l, g_r)``."""

    def __call__(self, obs: Observation, /, *, heading: int | None = None
                 ) -> tuple[int | None, int | None]: ...


def oracle(obs: Observation, /, *, heading: int | None = None) -> tuple[int | None, int | None]:
    """The ground-truth ``(g_l, g_r)`` carried by the observation (Klein's ``v_l``, ``v_r``).

    Raises :class:`ReadingUndefined` when the simulation did not run the oracle reading (the
    observation carries no ground truth).

    >>> from exactstreet.robot.sensor import GapView, Observation
    >>> oracle(Observation((GapView(1, "R", False),), False, (), False, oracle=(None, 1)))
    (None, 1)
    """
    if obs.oracle is None:
        raise ReadingUndefined("the oracle reading needs Observation.oracle (ground truth), "
                               "which this observation does not carry")
    return obs.oracle


def _non_primitive(gaps: tuple[GapView, ...] | list[GapView]) -> list[GapView]:
    return [g for g in gaps if not g.primitive]


def _rl_transitions(gaps: list[GapView], cyclic: bool) -> list[tuple[GapView, GapView]]:
    """The pairs ``(R gap, next gap)`` where the next gap is ``L``, among ``gaps`` in order."""
    m = len(gaps)
    last = m if cyclic and m >= 2 else m - 1
    return [(gaps[j], gaps[(j + 1) % m]) for j in range(max(last, 0))
            if gaps[j].label == "R" and gaps[(j + 1) % m].label == "L"]


def linearize(obs: Observation, /, *, heading: int | None = None) -> list[GapView]:
    """The observed gaps as a linear scan (module docstring, "The linearization").

    >>> from exactstreet.robot.sensor import GapView, Observation
    >>> g = [GapView(h, lab, False) for h, lab in [(1, "L"), (2, "R"), (3, "R"), (4, "L")]]
    >>> [v.handle for v in linearize(Observation(tuple(g), True, (), False), heading=2)]
    [3, 4, 1, 2]
    >>> [v.handle for v in linearize(Observation(tuple(g), True, (), False), heading=4)]
    [4, 1, 2, 3]
    """
    gaps = list(obs.gaps)
    if not obs.cyclic:
        return gaps
    idx = {g.handle: i for i, g in enumerate(gaps)}
    if heading is not None and heading in idx:
        i = idx[heading]
        cut = i if gaps[i].label == "L" else i + 1
        return gaps[cut:] + gaps[:cut]
    np = _non_primitive(gaps)
    if len(np) <= 1:
        return gaps
    trans = _rl_transitions(np, cyclic=True)
    if len(trans) != 1:
        labels = "".join(g.label for g in np)
        raise ReadingUndefined(
            f"cyclic order with non-primitive labels {labels!r} (cyclic) and no heading: "
            f"{len(trans)} R->L transitions, so no reference to cut the order at")
    cut = idx[trans[0][1].handle]  # start at the L gap of the mouth
    return gaps[cut:] + gaps[:cut]


def scan(obs: Observation, /, *, heading: int | None = None) -> tuple[int | None, int | None]:
    """``g_l`` = first non-primitive ``L`` gap, ``g_r`` = last non-primitive ``R`` gap of the
    linearized scan.

    Based on: the paper, section 2.2, and the scan order at ``s`` (module docstring).  A reading,
    not a theorem: labels are not chain membership (an ``R`` gap on ``L`` comes after every ``R``
    gap on ``R`` in the scan at ``s``, and would be taken for ``g_r``).

    Raises :class:`ReadingUndefined` for a cyclic order with no usable reference.

    >>> from exactstreet.robot.sensor import GapView, Observation
    >>> g = [GapView(1, "R", False), GapView(2, "R", False), GapView(3, "L", False),
    ...      GapView(4, "L", True)]
    >>> scan(Observation(tuple(g), False, (), False))  # linear, at s: R..R then L..L
    (3, 2)
    """
    np = _non_primitive(linearize(obs, heading=heading))
    gl = next((g.handle for g in np if g.label == "L"), None)
    gr = next((g.handle for g in reversed(np) if g.label == "R"), None)
    return gl, gr


def adjacent(obs: Observation, /, *, heading: int | None = None
             ) -> tuple[int | None, int | None]:
    """The ``R -> L`` adjacent pair of non-primitive gaps (the opening of the funnel).

    Based on: the paper, section 3.3 (the opening angle lies between ``g_r`` and ``g_l``; the
    robot walks within it), read as "no non-primitive gap between ``g_r`` and ``g_l``
    counter-clockwise".  One pair: the answer; several: the one holding the heading, if exactly
    one does; otherwise (none, or undecided) the ``scan`` reading.

    >>> from exactstreet.robot.sensor import GapView, Observation
    >>> g = [GapView(1, "R", False), GapView(2, "L", False), GapView(3, "R", False)]
    >>> o = Observation(tuple(g), False, (), False)  # linear: R L R
    >>> adjacent(o), scan(o)
    ((2, 1), (2, 3))
    """
    np = _non_primitive(obs.gaps)
    pairs = _rl_transitions(np, cyclic=obs.cyclic)
    if len(pairs) > 1 and heading is not None:
        pairs = [p for p in pairs if heading in (p[0].handle, p[1].handle)]
    if len(pairs) == 1:
        r, left = pairs[0]
        return left.handle, r.handle
    return scan(obs, heading=heading)


#: The readings by name; the claim of reading ``name`` is ``identify-<name>``.
READINGS: dict[str, Callable[..., tuple[int | None, int | None]]] = {
    "oracle": oracle,
    "scan": scan,
    "adjacent": adjacent,
}


def reading_by_name(name: str, /) -> Callable[..., tuple[int | None, int | None]]:
    """The reading called ``name`` (``oracle``, ``scan``, ``adjacent``)."""
    try:
        return READINGS[name]
    except KeyError:
        raise InputError(f"unknown reading {name!r}; known: {sorted(READINGS)}",
                         field="reading") from None


def claim_id(name: str, /) -> str:
    """The claim id of a reading (docs/design.md section 3): ``identify-<name>``.

    >>> claim_id("scan")
    'identify-scan'
    """
    reading_by_name(name)
    return f"identify-{name}"
