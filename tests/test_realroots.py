"""Exact real-root isolation (exactstreet.numbers.realroots) against sympy's Sturm-sequence root
count, the slow and obviously correct reference, on planted rational and irrational roots, roots at
the interval's ends and repeated roots."""

import flint
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.numbers import realroots
from exactstreet.numbers.rational import Q

X = sympy.symbols("x")


def _poly(rational_roots, quadratics, repeat):
    p = flint.fmpq_poly([1])
    for r in rational_roots:
        p *= flint.fmpq_poly([flint.fmpq(-int(r.numerator), int(r.denominator)), 1]) ** repeat
    for c in quadratics:  # x^2 - c: the irrational roots +-sqrt(c), or none for c < 0
        p *= flint.fmpq_poly([-c, 0, 1])
    return p


def _sympy_count(p, lo, hi):
    coeffs = [sympy.Rational(int(c.p), int(c.q)) for c in reversed(p.coeffs())]
    return sympy.Poly(coeffs, X).count_roots(sympy.Rational(str(lo)), sympy.Rational(str(hi)))


rationals = st.builds(lambda n, d: Q(n, d), st.integers(-30, 30), st.integers(1, 6))


@settings(max_examples=n_examples(150), deadline=None)
@given(st.lists(rationals, max_size=5), st.lists(st.integers(-5, 20), max_size=3),
       st.integers(1, 3), rationals, rationals)
@example([Q(1), Q(2)], [2], 2, Q(1), Q(2))  # roots at both ends, repeated
@example([Q(0)], [], 1, Q(0), Q(0))  # a point interval on a root
def test_isolate_counts_the_distinct_roots_of_a_closed_interval(roots, quads, repeat, a, b):
    lo, hi = min(a, b), max(a, b)
    p = _poly(sorted(set(roots)), sorted(set(quads)), repeat)
    got = realroots.isolate(p, lo, hi)
    assert len(got) == _sympy_count(p, lo, hi)
    sq = realroots.square_free(p)
    for (u, v), (u2, _v2) in zip(got, got[1:], strict=False):
        assert v <= u2 and u <= v
    for u, v in got:
        assert lo <= u <= v <= hi
        if u == v:
            assert realroots.sign_at(p, u) == 0
        else:
            # one simple root inside: the square-free part changes sign, and refining keeps it
            assert realroots.sign_at(sq, u) * realroots.sign_at(sq, v) < 0
            assert _sympy_count(p, u, v) == 1
            u1, v1 = realroots.refine(sq, u, v)
            assert v1 - u1 <= (v - u) / 2 and _sympy_count(p, u1, v1) == 1


def test_sign_variations_bound_and_parity():
    # (x - 1)(x - 2)(x - 3) on (0, 4): three roots, three variations; on (1/2, 3/2): one
    p = _poly([Q(1), Q(2), Q(3)], [], 1)
    assert realroots.sign_variations(p, 0, 4) == 3
    assert realroots.sign_variations(p, Q(1, 2), Q(3, 2)) == 1
    assert realroots.sign_variations(p, 4, 5) == 0
    # x^2 + 1 has no real root; Descartes may still see 0 or 2 variations, never 1
    assert realroots.sign_variations(flint.fmpq_poly([1, 0, 1]), -1, 1) in (0, 2)
    assert realroots.isolate(flint.fmpq_poly([1, 0, 1]), -10, 10) == []


def test_close_roots_are_separated():
    # roots 1 and 1 + 2^-80: isolation must not merge them
    e = Q(1, 2**80)
    p = _poly([Q(1), 1 + e], [], 1)
    got = realroots.isolate(p, 0, 2)
    assert len(got) == 2
