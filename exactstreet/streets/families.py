"""Pure builders of street families used to test the arrival rule (no hypothesis here).

Based on: Tabatabaei and Ghodsi, section 2.3 (rule 1: "when g_r splits into g_r and another
r-gap, g_r will be replaced by the r-gap") and section 3.1 ("the robot continues moving
towards g_r or g_l alternatively until a critical point of the funnel is achieved").  See
docs/policies.md, "Arrival".

**The staircase.**  A room whose floor, on the right of ``s``, is a *rising* staircase: tread
``k`` runs ``tread`` units to the right, then the floor rises by ``rise * shrink^-(k-1)``
(``1/2, 1/20, 1/200, ...`` by default).  The noses (the top of each rise) are reflex vertices;
seen from below-left, nose ``k + 1`` hides behind nose ``k`` (the noses lie on a concave chain,
and the line through two consecutive ones passes above every earlier point of the floor), so it
shows only when the robot stands on nose ``k``: a split of ``g_r`` into another ``R`` gap at the
reached vertex.  On the left, ``t`` hides behind a reflex corner ``A`` at the mouth of a pocket,
``pocket`` units to the left of ``A`` on the pocket's floor (the line ``t A`` is horizontal and
the robot stays below it).  The mirror (``side="left"``) reflects the street in the vertical
axis and reverses the vertex order, so the staircase is on the ``g_l`` side.

Every coordinate is an exact rational; the builders return plain data (vertices in input order,
``s``, ``t``) and :func:`staircase_street` the validated
:class:`~exactstreet.streets.street.Street`.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

from ..numbers.rational import Q

__all__ = ["Built", "STAIRCASE_FIGURE", "funnel_train", "funnel_train_street", "staircase",
           "staircase_street"]

Point = tuple[Any, Any]


@dataclass(frozen=True)
class Built:
    """A built street: vertices in input order (counter-clockwise), ``s``, ``t``, a family
    label and the parameters it was built with."""

    vertices: tuple[Point, ...]
    s: int
    t: int
    family: str
    params: tuple[tuple[str, Any], ...]

    def street(self) -> Any:
        """The validated :class:`~exactstreet.streets.street.Street` (raises if the build were
        wrong)."""
        from ..geometry.polygon import Polygon
        from .street import Street

        return Street.from_input(Polygon.from_points(self.vertices), self.s, self.t)


def _q(name: str, value: Any, *, positive: bool = True) -> Any:
    if isinstance(value, bool) or not isinstance(value, (int, Fraction)) and \
            not hasattr(value, "numerator"):
        raise ValueError(f"{name}={value!r} must be an exact rational")
    q = Q(value)
    if positive and q <= 0:
        raise ValueError(f"{name}={value!r} must be positive")
    return q


def staircase(steps: int = 4, *, tread: Any = 3, rise: Any = Fraction(1, 2), shrink: Any = 10,
              mouth: Point = (Fraction(1, 2), 1), pocket: Any = 1, height: Any = 5,
              side: Literal["right", "left"] = "right") -> Built:
    """The rising staircase with ``steps`` treads (see the module docstring).

    ``mouth`` is the reflex corner ``A = (x, y)`` that hides ``t``; it must lie above every
    nose (``y > rise * (1 + 1/shrink + ...)``) and left of the first nose (``x < tread``), so
    that the robot on the staircase never sees ``t``.  ``t = (x - pocket, y)``; the pocket runs
    up to the ceiling at ``height``.  ``shrink > 1`` makes the noses a concave chain.  O(steps).

    >>> b = staircase(2)
    >>> b.s, b.t, [tuple(map(str, v)) for v in b.vertices[:4]]
    (0, 8, [('0', '0'), ('3', '0'), ('3', '1/2'), ('6', '1/2')])
    >>> m = staircase(2, side="left")
    >>> m.s, m.t, [tuple(map(str, v)) for v in m.vertices[:3]]
    (0, 2, [('0', '0'), ('-1/2', '1'), ('1/2', '1')])
    """
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps={steps!r} must be an integer >= 1")
    tread, rise, shrink = _q("tread", tread), _q("rise", rise), _q("shrink", shrink)
    pocket, height = _q("pocket", pocket), _q("height", height)
    ax, ay = Q(mouth[0]), Q(mouth[1])
    if shrink <= 1:
        raise ValueError(f"shrink={shrink} must exceed 1 (the noses must hide each other)")
    top = sum((rise / shrink ** i for i in range(steps)), Q(0))
    if not (top < ay < height and ax < tread):
        raise ValueError(f"mouth={mouth!r} must lie above the top nose (y > {top}), below "
                         f"height={height} and left of the first nose (x < {tread})")
    V: list[Point] = [(Q(0), Q(0))]
    x, y, r = Q(0), Q(0), rise
    for _ in range(steps):
        x += tread
        V.append((x, y))
        y += r
        V.append((x, y))
        r /= shrink
    end = x + tread
    V += [(end, y), (end, height), (ax - pocket, height)]
    t = len(V)
    V += [(ax - pocket, ay), (ax, ay)]
    params = (("steps", steps), ("tread", tread), ("rise", rise), ("shrink", shrink),
              ("mouth", (ax, ay)), ("pocket", pocket), ("height", height), ("side", side))
    if side == "right":
        return Built(tuple(V), 0, t, "staircase-right", params)
    if side != "left":
        raise ValueError(f"side={side!r} must be 'right' or 'left'")
    # the mirror x -> -x reverses the orientation; reversing the order restores it, and the
    # chains swap: the staircase becomes the g_l side
    n = len(V)
    W = [(-V[(-i) % n][0], V[(-i) % n][1]) for i in range(n)]
    return Built(tuple(W), 0, (-t) % n, "staircase-left", params)


def staircase_street(steps: int = 4, **kw: Any) -> Any:
    """:func:`staircase` as a validated :class:`~exactstreet.streets.street.Street`."""
    return staircase(steps, **kw).street()


#: The instance of the arrival figures (docs/policies.md, "Arrival", and proofs/README.md):
#: four steps, the mouth at (1/2, 1), t one unit into the pocket, walked at unit 4.
STAIRCASE_FIGURE: dict[str, Any] = {"steps": 4, "mouth": (Fraction(1, 2), 1), "pocket": 1,
                                    "unit": 4}


# -- funnel trains ---------------------------------------------------------------------------
#
# ``k`` funnels in sequence, each with the target's gap a few ``eps`` away and the other gap's
# side ``width >= 2u`` deep (proofs/claims/competitive.md).  Level ``j`` (``j = 0 .. k-1``) is
# a T-funnel translated by ``j * (-4 eps, 2 eps + eps^2/10)``:
#
# * the *stem*: a thin room ``[x_j, x_j + width] x [Y_j, Y_j + eps]`` (``x_j = -4 eps j``);
# * the *bar* on top of it, ``[x_j - 4 eps, x_j + width + arm] x [Y_j + eps, Y_j + eps + H]``
#   with ``H = eps^2/10``: its left arm (``4 eps``) leads on, its right arm is a dead end;
# * the *connector* from the bar's left end up to the next stem's floor,
#   ``[x_j - 4 eps, x_j - 3 eps] x [Y_j + eps + H, Y_{j+1}]``, ``Y_{j+1} = Y_j + 2 eps + H``.
#
# The robot enters stem ``j`` at its floor's left end; the stem's top corners are ``g_l`` (about
# ``eps`` away, hiding the way on) and ``g_r`` (``width`` away, hiding the dead arm).  The bar
# is thin (``H = eps^2/10``), so the robot's first stage along a stem crosses no sight line
# into the connector above; and a sight line through a connector (``|dx/dy| <= 1`` there)
# moves at most ``eps + H < 3 eps`` sideways before the next connector, so it cannot pass both:
# every point sees at most its own level and the two next to it (the locality lemma of
# proofs/claims/competitive.md).  ``s`` is the midpoint of the first stem's floor's left
# ``eps``; ``t`` the top-left corner of the last bar.


def funnel_train(levels: int = 3, *, eps: Any = Fraction(1, 100), width: Any = 3,
                 arm: Any = Fraction(1, 2)) -> Built:
    """``levels`` T-funnels in sequence (section comment above); ``eps <= 1/20`` and
    ``width > 4 eps``.  The proof walks it with ``width = 3``, ``arm = 1/2`` at unit 1, where
    the first stage (1 unit) ends well inside each stem.  ``8 levels + 1`` vertices,
    O(levels).

    >>> b = funnel_train(1)
    >>> b.s, b.t, [tuple(map(str, v)) for v in b.vertices[:3]]
    (0, 5, [('1/200', '0'), ('3', '0'), ('3', '1/100')])
    """
    if isinstance(levels, bool) or not isinstance(levels, int) or levels < 1:
        raise ValueError(f"levels={levels!r} must be an integer >= 1")
    e, W, Ar = _q("eps", eps), _q("width", width), _q("arm", arm)
    if e > Fraction(1, 20) or W <= 4 * e:
        raise ValueError(f"need eps <= 1/20 and width > 4 eps (eps={e}, width={W})")
    sig, A, w, H, kap = e, 4 * e, e, e * e / 10, e
    P = sig + H + kap
    xs = [-j * A for j in range(levels)]
    Ys = [j * P for j in range(levels)]
    right: list[Point] = []
    for j in range(levels):
        x, Y = xs[j], Ys[j]
        if j > 0:
            right.append((x + w, Y))            # the connector's top-right corner
        right += [(x + W, Y), (x + W, Y + sig), (x + W + Ar, Y + sig), (x + W + Ar, Y + sig + H)]
        if j < levels - 1:
            right.append((x - A + w, Y + sig + H))  # the connector's bottom-right corner
    t_point = (xs[-1] - A, Ys[-1] + sig + H)
    left: list[Point] = []
    for j in range(levels - 1, -1, -1):
        # the bar's bottom-left corner, then the stem's top-left corner (reflex); the stem's
        # left wall runs on down the connector below, to the previous bar's floor
        left += [(xs[j] - A, Ys[j] + sig), (xs[j], Ys[j] + sig)]
    left.append((xs[0], Ys[0]))
    V = [(xs[0] + w / 2, Ys[0])] + right + [t_point] + left
    params = (("levels", levels), ("eps", e), ("width", W), ("arm", Ar))
    return Built(tuple(V), 0, 1 + len(right), "funnel-train", params)


def funnel_train_street(levels: int = 3, **kw: Any) -> Any:
    """:func:`funnel_train` as a validated :class:`~exactstreet.streets.street.Street`."""
    return funnel_train(levels, **kw).street()
