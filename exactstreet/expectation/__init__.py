"""The certified expected ratio of the randomized strategy: an enclosure ``[lo, hi]`` of
``E[path length] / shortest path`` over ``eps ~ U[0, 1)`` and the coin ``X``, fresh per funnel.

Based on: Tabatabaei and Ghodsi, section 3.2 (the randomized strategy) and its second theorem
(expected ratio at most ``1 + 3/ln 2``, the Kao-Reif-Tate ratio ``1 + (1 + r)/ln r`` at
``r = 2``); docs/design.md sections 2.8, 2.10, 2.11; claim ``rand-ratio-5.33``.  The argument, with
every bound proved, is in ``docs/expect.md``; in short:

* **Change of variable.**  The walk depends on ``eps`` only through the step factor
  ``m = 2^eps``, whose law on ``[1, 2)`` has density ``1/(m ln 2)``.  So
  ``E[R] = sum over coins (1/2 each) of integral of R(m, X) dm/(m ln 2)``, nested per funnel.
  ``m`` enters the geometry algebraically (a stage is ``a_i * u * m`` long).
* **Parametric walk.**  A *box* fixes the coins of the first ``j`` funnels and an interval for
  each ``m_k``.  The walk runs once for the whole box: ``m_k`` is an
  :func:`~exactstreet.numbers.algebraic.param` leaf, every sign the world takes is decided over the
  box (constant sign by a ball, or identically zero by an exact grid test), else
  :class:`~exactstreet.numbers.algebraic.SplitNeeded` and the box is halved.  The policy is the
  paper's, unchanged: it gets a schedule of placeholder ``eps`` values that the world of this
  module (:class:`~exactstreet.expectation.walk.ParamWorld`) recognises and turns into the step
  factor ``m_k``.  A walk that needs a funnel beyond the box's ``j`` makes ``2 x 2^initial`` child
  boxes — unless it enters that funnel in a state free of the box's parameters (the
  *renewal*, docs/expect.md section 10, :mod:`~exactstreet.expectation.renewal`): then the box
  is the integral of the ratio walked so far plus its probability times the expected rest
  from that state, computed once per state (``renewal=False``: the old subdivision).
* **Integration.**  On a decided box the ratio ``R(m)`` is one algebraic function; its
  integral against the density is enclosed by a Taylor expansion at the box's centre (arb
  series) with a Lagrange remainder bounded over the whole box.
* **Transitions.**  A box whose undecided sign (the pivot) is proved to change exactly once
  (monotone or rational rule of :mod:`~exactstreet.numbers.algebraic`) is cut at the pivot's root
  ``m*`` (isolated to ``2^-200``, exact when the cleared numerator has degree <= 2): each side
  is a box with a :class:`Cut`, walked with the pivot's sign and every later sign proved on
  the side (``algebraic.piece_sign.decide_side``); tried at a few widths and at ``fork_width``
  (docs/expect.md section 5).
* **Forks.**  A box narrower than ``fork_width`` whose sign stays undecided is not split
  further: every sign outcome is run (a fork), and the box's contribution is bounded by the
  smallest and largest ratio ball of its branches times its probability.  The first fork on an
  expression proved not identically zero skips the outcome ``0`` (its zeros are finitely many:
  probability 0).  Forked boxes are refined (halved) until the enclosure is narrower than
  ``tol``.

Complexity: one exact walk per box and per fork branch; the number of boxes grows with the
number of funnels (``2 x 2^initial`` per funnel level) and with the number of combinatorial
transitions (``O(log(1/tol))`` boxes each).  Degenerate cases: a street whose walk starts no
funnel is one box, its exact ratio (no randomness is consulted: proved by the walk itself);
a walk that is lost, undecided or longer than ``max_moves`` makes its box *undecided* and the
enclosure's upper end infinite (reported, never guessed).
"""

from __future__ import annotations

from .boxes import Box, Cut, Expectation, Piece
from .crosscheck import MonteCarlo, line_search_ratio, monte_carlo
from .enclosures import compare_enclosure, decimal_down, decimal_up
from .runs import expected_ratio
from .verdict import rand_ratio_decider

__all__ = [
    "Box",
    "Cut",
    "Expectation",
    "MonteCarlo",
    "Piece",
    "compare_enclosure",
    "decimal_down",
    "decimal_up",
    "expected_ratio",
    "line_search_ratio",
    "monte_carlo",
    "rand_ratio_decider",
]
