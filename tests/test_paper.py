"""The paper's constants have one home (exactstreet.paper), which the independent checker's own
copy agrees with, and which the paper's derivations pin down (issue 19).

Loosening the bound ``9`` to ``11`` in ``exactstreet/paper.py`` fails
``test_the_checker_agrees_with_the_paper_module`` and
``test_the_deterministic_bound_is_the_doubling_factor_of_the_stages``."""

import ast
import doctest
import sys
from fractions import Fraction
from pathlib import Path

import flint

from exactstreet import checker, paper
from exactstreet.claims import compare_with_randomized_bound, line_search_length
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy


def test_the_checker_agrees_with_the_paper_module():
    """The checker shares no code with the pipeline: its copies of the constants must be the
    pipeline's (the bound texts it requires in certificates, the bound it compares a ratio
    with, the stage lengths it derives metric steps from, the randomized bound's value)."""
    assert checker.DETERMINISTIC_BOUND == paper.DETERMINISTIC_BOUND
    assert str(checker.DETERMINISTIC_BOUND) == paper.DETERMINISTIC_BOUND_TEXT
    assert checker.RANDOMIZED_BOUND_TEXT == paper.RANDOMIZED_BOUND_TEXT
    assert [checker.stage_length(i) for i in range(1, 65)] == [
        paper.stage_length(i) for i in range(1, 65)]
    # the randomized bound: the checker's own ln 2 series against paper.randomized_bound
    l0, l1 = checker.ln2_enclosure(80)
    c_lo, c_hi = 1 + 3 / l1, 1 + 3 / l0
    with flint.ctx.workprec(80):
        ball = paper.randomized_bound(flint.arb)
        mine = flint.arb(flint.fmpq(c_lo.numerator, c_lo.denominator)).union(
            flint.arb(flint.fmpq(c_hi.numerator, c_hi.denominator)))
        assert ball.overlaps(mine)
    for x in (Q(5), Q(5328, 1000), Q(53281, 10000), Q(9)):
        assert checker.compare_randomized_bound(Fraction(x.numerator, x.denominator), "x") \
            == compare_with_randomized_bound(x)


def test_the_deterministic_bound_is_the_doubling_factor_of_the_stages():
    """Section 3.2: on a line (opening angle pi) the stages ``a_i`` are the doubling walk of
    Baeza-Yates et al., "a competitive factor of 9".  The zig-zag is worst for a target just
    past a turning point (the paper's stages turn at ``±2^(i-1)``, there the ratio is
    ``9 - 2^(2-i)``), so the supremum of its ratio over targets at least a unit away is the
    paper's bound, not more and not less: a loosened (or tightened) bound fails here, and so
    does another growth ratio (the first stages change the lower-order term only; the
    checker's copy pins them)."""
    ratios, pos = [], 0
    for i in range(1, 40):
        pos += (1 if i % 2 else -1) * paper.stage_length(i)  # the i-th turning point
        for x in (abs(pos), abs(pos) + Q(1, 2**60)):
            if x >= 1:
                ratios.append(line_search_length(x, pos > 0, 1) / x)
    top = max(ratios)
    assert top <= paper.DETERMINISTIC_BOUND
    assert top > paper.DETERMINISTIC_BOUND - Q(1, 2**30)


def test_the_randomized_bound_is_the_papers_figure():
    """Section 3.2: Kao, Reif and Tate's ``1 + (1 + r)/ln r`` at the stages' ``r = 2`` is the
    paper's "5.33", and the text written in verdicts states it."""
    assert paper.STAGE_RATIO == FunnelStrategy().ratio
    with flint.ctx.workprec(64):
        ball = paper.randomized_bound(flint.arb)
        assert (ball > flint.arb("5.325")) is True and (ball < flint.arb("5.335")) is True
        # the text's digits are the value's, truncated: 5.32808 <= value < 5.32809
        assert (ball > flint.arb("5.32808")) is True and (ball < flint.arb("5.32809")) is True
    r = paper.STAGE_RATIO
    assert paper.RANDOMIZED_BOUND_TEXT.startswith(f"1 + {1 + r}/ln {r} (= 5.32808")


def test_the_strategy_defaults_are_the_papers_stages():
    p = FunnelStrategy()
    assert (p.a1, p.a2, p.ratio) == (paper.STAGE_A1, paper.STAGE_A2, paper.STAGE_RATIO)
    assert [p.stage_length(i) for i in range(1, 30)] == [paper.stage_length(i)
                                                         for i in range(1, 30)]


def test_the_paper_module_is_standard_library_only():
    # a policy may import it (tests/test_layers.py), and a policy has no use for numbers
    tree = ast.parse(Path(paper.__file__).read_text())
    names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert {m.split(".")[0] for m in names} <= set(sys.stdlib_module_names) | {"__future__"}


def test_doctests():
    assert doctest.testmod(paper).failed == 0
