"""Canonical exact text (:mod:`exactstreet.numbers.exact_text`) denotes the number the walk built.

Planted radical expressions are decided exactly (:func:`exactstreet.numbers.algebraic.decide_sign`
of the difference between the parsed text and the construction); the bundled walks' ratios, whose
difference is beyond the exact sign routes, by certified enclosures of both at 2,000 bits, and
their minimal polynomials by exact root isolation.
"""

from __future__ import annotations

import re

import flint
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.cli.common import load_input
from exactstreet.cli.walk import WalkOptions, walk_street
from exactstreet.errors import UndecidedError
from exactstreet.numbers.algebraic import decide_sign, enclosure, is_real, pow2, sqrt
from exactstreet.numbers.exact_text import (
    _factor,
    _minimal_polynomial,
    _to_tower,
    _Tower,
    canonical,
    construction_text,
)
from exactstreet.numbers.rational import Q
from exactstreet.numbers.realroots import isolate
from exactstreet.streets import examples
from exactstreet.streets.street import decide_street


def parse(text: str):
    """The value of a ``radicals`` or ``rational`` text, rebuilt with exact arithmetic."""
    body, _, defs = text.partition(" where ")
    ns = {"sqrt": sqrt, "Q": Q, "__builtins__": {}}

    def lit(t: str) -> str:  # every integer literal a rational, so '/' stays exact
        assert re.fullmatch(r"[0-9r+\-*/() sqrt]*", t), t
        return re.sub(r"\b(\d+)\b", r"Q(\1)", t)

    if defs:
        for d in re.split(r", (?=r\d+ = )", defs):
            name, expr = d.split(" = ", 1)
            ns[name] = eval(lit(expr), ns)  # noqa: S307 - our own output, checked above
    return eval(lit(body), ns)  # noqa: S307


def same_exactly(text: str, x) -> bool:
    d = parse(text) - x
    return (not is_real(d) and d == 0) or (is_real(d) and decide_sign(d).sign == 0)


def same_by_enclosure(text: str, x, bits: int = 2000) -> bool:
    a, b = enclosure(parse(text), bits)
    c, d = enclosure(x, bits)
    return a <= d and c <= b


PLANTED = [
    (sqrt(260) * (1 / sqrt(260)), "1", "rational"),
    (sqrt(8), "2*sqrt(2)", "radicals"),
    (sqrt(2) * sqrt(3), "sqrt(6)", "radicals"),
    (sqrt(260), "2*sqrt(65)", "radicals"),
    (sqrt(Q(1, 3)), "sqrt(3)/3", "radicals"),
    (sqrt(3 + 2 * sqrt(2)), "1 + sqrt(2)", "radicals"),
    (sqrt(5 + 2 * sqrt(6)), "sqrt(2) + sqrt(3)", "radicals"),
    (sqrt(2 + sqrt(3)) * sqrt(2 - sqrt(3)), "1", "rational"),
    (1 / (1 + sqrt(2)), "-1 + sqrt(2)", "radicals"),
    (1 / (sqrt(2) + sqrt(3)), "-sqrt(2) + sqrt(3)", "radicals"),
    (sqrt(1 + sqrt(2)), "sqrt(1 + sqrt(2))", "radicals"),
    ((sqrt(5) + 1) / 2 * ((sqrt(5) - 1) / 2), "1", "rational"),
]


@pytest.mark.parametrize("x, text, form", PLANTED, ids=[t for _, t, _ in PLANTED])
def test_planted_radicals_simplify_to_the_same_number(x, text, form):
    got = canonical(x)
    assert (got.text, got.form, got.note) == (text, form, None)
    assert same_exactly(got.text, x)


def test_the_minimal_polynomial_and_its_isolating_interval_are_exact():
    x = sqrt(2) + sqrt(3)
    tower = _Tower(10**9)
    poly, lo, hi = _minimal_polynomial(tower, _to_tower(x, tower), x)
    assert poly == (1, 0, -10, 0, 1)
    assert (lo, hi) == (Q(3), Q(4))  # decimal ends, the widest that isolate the root
    assert len(isolate(flint.fmpq_poly(list(reversed(poly))), lo, hi)) == 1
    assert lo < x < hi
    assert decide_sign(x**4 - 10 * x**2 + 1).sign == 0  # x is a root, decided exactly


def test_over_the_cap_the_shortest_exact_form_is_given_with_a_note():
    x = sqrt(2) + sqrt(3)
    got = canonical(x, max_chars=5)  # every form is longer than 5 characters
    assert got.form == "radicals" and got.text == "sqrt(2) + sqrt(3)"
    assert "no form within 5 characters" in got.note and "degree 4" in got.note
    x = 1 / (1 + sqrt(1 + sqrt(2)))
    got = canonical(x, max_chars=5)  # here the construction is the shortest
    assert got.form == "construction" and got.text == construction_text(x).text


def test_roots_other_than_square_roots_keep_the_construction_with_a_note():
    x = pow2(Q(1, 3)) + 1
    got = canonical(x)
    assert got.form == "construction" and got.text == construction_text(x).text
    assert "root of index 3" in got.note


def _walk(name: str, strategy: str = "deterministic"):
    inp = load_input(name, fmt=None, s=None, t=None)
    street = inp.street()
    if not decide_street(street).street:
        return None
    return walk_street(street, WalkOptions(strategy=strategy))


def test_out_of_budget_falls_back_to_the_construction_with_a_note():
    x = _walk("wide-funnel").ratio
    got = canonical(x, work=0)
    assert got.form == "construction" and "work budget" in got.note
    assert got.text == construction_text(x).text


def test_forms_are_remembered_by_identity_and_limits():
    x = _walk("wide-funnel").ratio
    starved = canonical(x, work=0)
    full = canonical(x)
    assert starved.form == "construction" and full.form == "radicals"  # not the starved one
    assert canonical(x) is full and canonical(x, work=0) is starved
    y = _walk("wide-funnel").ratio  # the same number built again: a new object, the same form
    assert y is not x and canonical(y) == full


def test_the_budget_is_counted_not_timed(monkeypatch):
    # the form of a number must not depend on the machine: no clock is read
    import time

    x = _walk("funnel").ratio  # the walk may time itself; the canonical form must not

    def no_clock():
        raise AssertionError("canonical read a clock")

    for name in ("process_time", "perf_counter", "time", "monotonic"):
        monkeypatch.setattr(time, name, no_clock)
    assert canonical(x, work=10**6).form == "radicals"


@pytest.mark.parametrize("name", examples.STREETS)
def test_bundled_ratios_have_a_short_canonical_form_denoting_the_same_number(name):
    walk = _walk(name)
    if walk is None or walk.ratio is None:
        pytest.skip("not a street, or t not reached")
    x = walk.ratio
    got = canonical(x, work=10**8)
    assert got.form in ("rational", "radicals") and got.note is None, got.note
    assert len(got.text) <= len(construction_text(x).text)
    assert same_by_enclosure(got.text, x)


def test_wide_funnel_ratio_is_short_and_its_polynomial_is_exact():
    x = _walk("wide-funnel").ratio
    built = construction_text(x)
    got = canonical(x, work=10**8)
    assert len(built.text) > 40_000 and len(got.text) < 2_000  # 48,806 -> 1,424 today
    assert "sqrt(260) * (1 / sqrt(260))" in built.text and "sqrt(260)" not in got.text
    # the minimal polynomial of the same number: x in its interval, which holds one root only
    tower = _Tower(10**9)
    poly, lo, hi = _minimal_polynomial(tower, _to_tower(x, tower), x)
    assert len(poly) - 1 == 64 and lo < x < hi
    assert len(isolate(flint.fmpq_poly(list(reversed(poly))), lo, hi)) == 1
    assert flint.fmpz_poly(list(reversed(poly))).factor()[1][0][1] == 1  # irreducible: one factor
    assert len(flint.fmpz_poly(list(reversed(poly))).factor()[1]) == 1


# small random towers: sums and products of square roots of small rationals, nested once
_q = st.fractions(min_value=1, max_value=30, max_denominator=4).map(Q)


@st.composite
def _expressions(draw):
    leaves = [sqrt(draw(_q)) for _ in range(draw(st.integers(1, 3)))]
    x = draw(_q)
    for leaf in leaves:
        op = draw(st.sampled_from("+-*/n"))
        if op == "+":
            x = x + leaf
        elif op == "-":
            x = x - leaf
        elif op == "*":
            x = x * leaf
        elif op == "/":
            x = x / leaf
        else:
            x = sqrt(x * x + leaf)  # a nested radical over a positive radicand
    return x


@given(_expressions())
def test_random_small_towers_simplify_to_the_same_number(x):
    got = canonical(x, work=10**8)
    assert got.form in ("rational", "radicals")
    assert same_by_enclosure(got.text, x, 500)
    if len(got.text) < 60:
        try:
            assert same_exactly(got.text, x)
        except UndecidedError:  # beyond the exact sign routes: the enclosure above stands
            pass


def test_no_polynomial_past_degree_64_keeps_the_radical_form_with_a_note():
    x = sum((sqrt(p) for p in (2, 3, 5, 7, 11, 13, 17)), Q(0))  # degree 2^7 = 128
    got = canonical(x, max_chars=5)
    assert got.form == "radicals"
    assert got.text == "sqrt(2) + sqrt(3) + sqrt(5) + sqrt(7) + sqrt(11) + sqrt(13) + sqrt(17)"
    assert "degree would pass 64" in got.note


# -- the factoring of radicands --------------------------------------------------------------------


def _factor_by_trial_division(n: int) -> list[tuple[int, int]]:
    """The reference: trial division by 2 and the odd numbers while ``p^2 <= n`` and
    ``p < 10^5``, the cofactor kept whole (split as a square when it is one)."""
    from math import isqrt

    out = []
    p = 2
    while p * p <= n and p < 100_000:
        if n % p == 0:
            e = 0
            while n % p == 0:
                n //= p
                e += 1
            out.append((p, e))
        p += 1 if p == 2 else 2
    if n > 1:
        r = isqrt(n)
        out.append((r, 2) if r * r == n else (n, 1))
    return out


_EDGE_PRIMES = [2, 3, 5, 99_989, 99_991, 100_003, 100_019, 2**61 - 1]


@given(st.lists(st.sampled_from(_EDGE_PRIMES) | st.integers(2, 400), max_size=6),
       st.integers(0, 2**80))
@settings(max_examples=n_examples(40))
def test_alternatives_factor_by_gcd_with_the_primorial(primes, extra):
    # products of primes on both sides of the 10^5 bound, their squares, 2^64 denominators
    for n in (1, extra + 1, 2**64 * (extra + 1)):
        for k in primes:
            n *= k
        assert _factor(n) == _factor_by_trial_division(n), n
    for q in (100_003, 2**61 - 1):
        assert _factor(q * q * 12) == _factor_by_trial_division(q * q * 12) == [
            (2, 2), (3, 1), (q, 2)]
