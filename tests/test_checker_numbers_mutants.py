"""The checker's exact arithmetic (exactstreet/checker/numbers.py) pinned value for value, for
mutmut's fourth run (docs/certificates.md, "Mutation testing").

The verdicts rest on these functions, and most of their mutants give an interval that is
wrong, or right but wider: a wider interval is still sound but decides later, so the tests pin
the exact intervals at a given precision (computed here independently with ``math.isqrt``),
the precision at which a sign is decided, and each shortcut's exact result and type.
"""

import math
from fractions import Fraction as F

import pytest

from exactstreet.checker import numbers as N


def _grid(p):
    return F(1, 1 << p)


# -- parse_rational --------------------------------------------------------------------------------

@pytest.mark.parametrize("text, value", [
    ("3", F(3)), ("-7/2", F(-7, 2)), ("0.125", F(1, 8)), (" 5/10 ", F(1, 2)), ("+4", F(4)),
    ("9" * 4000, F(int("9" * 4000))),
])
def test_parse_rational_reads_the_format(text, value):
    assert N.parse_rational(text, "w") == value
    assert type(N.parse_rational(text, "w")) is F


@pytest.mark.parametrize("text, why", [
    (3, "expected an exact rational string"), ("", "expected an exact rational string"),
    (None, "expected an exact rational string"), ("9" * 4001, "expected an exact rational string"),
    ("1e3", "not an exact rational: '1e3'"), ("1/2/3", "not an exact rational: '1/2/3'"),
    ("1/0", "not an exact rational: '1/0'"), ("--1", "not an exact rational: '--1'"),
    ("1 /2", "not an exact rational: '1 /2'"), ("½", "not an exact rational: '½'"),
])
def test_parse_rational_names_what_is_wrong(text, why):
    with pytest.raises(N.Fail) as e:
        N.parse_rational(text, "here")
    assert str(e.value) == f"here: {why}"


# -- the shortcuts of add, sub, mul, div and the lifting of ints -----------------------------------

def test_rational_operations_stay_exact_fractions():
    for got, want in ((N.add(1, 2), F(3)), (N.sub(1, F(1, 2)), F(1, 2)),
                      (N.mul(2, F(3, 4)), F(3, 2)), (N.div(3, 4), F(3, 4)),
                      (N.div(F(1), F(-2)), F(-1, 2))):
        assert got == want and type(got) is F
    assert type(N._lift(3)) is F and N._lift(F(1, 3)) == F(1, 3)
    r = N.sqrt(F(2))
    assert N._lift(r) is r


def test_the_shortcuts_return_the_operand_itself():
    r = N.sqrt(F(2))
    assert N.add(r, 0) is r and N.add(0, r) is r and N.add(F(0), r) is r
    assert N.sub(r, 0) is r
    assert N.sub(r, r) == 0 and type(N.sub(r, r)) is F
    assert N.mul(r, 1) is r and N.mul(1, r) is r
    assert N.mul(r, 0) == 0 and N.mul(0, r) == 0 and type(N.mul(0, r)) is F
    # no shortcut: a node of the operation, with both operands
    for node, op in ((N.add(r, 1), "+"), (N.sub(r, 1), "-"), (N.sub(1, r), "-"),
                     (N.mul(r, 2), "*"), (N.div(1, r), "/"), (-r, "neg")):
        assert isinstance(node, N.Num) and node.op == op
    assert N.add(r, 1).args == (r, F(1)) and N.sub(1, r).args == (F(1), r)
    assert N.div(1, r).args == (F(1), r)
    # a division by a rational is a multiplication by its inverse
    h = N.div(r, 2)
    assert h.op == "*" and h.args == (F(1, 2), r)


def test_division_by_zero_is_refused():
    with pytest.raises(ZeroDivisionError):
        N.div(1, 0)
    with pytest.raises(ZeroDivisionError):
        N.div(N.sqrt(F(2)), F(0))


def test_num_operators_evaluate_to_their_values():
    r = N.sqrt(F(2))
    cases = [(r + 1, 1, 1), (1 + r, 1, 1), (r - 1, 1, -1), (3 - r, -1, 3), (r * 3, 3, 0),
             (3 * r, 3, 0), (r / 4, F(1, 4), 0), (-r, -1, 0)]
    for x, a, b in cases:  # x = a sqrt(2) + b
        lo, hi = N.enclosure(x, 60)
        assert hi - lo <= _grid(60)
        s_lo, s_hi = sorted(((lo - b) / a, (hi - b) / a))
        assert s_lo ** 2 <= 2 <= s_hi ** 2, (x.op, lo, hi)
    lo, hi = N.enclosure(2 / r, 60)  # = sqrt(2)
    assert lo ** 2 <= 2 <= hi ** 2 and hi - lo <= _grid(60)


# -- roots -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("n", [0, 1, 2, 3, 7, 8, 9, 15, 16, 17, 26, 27, 28, 80, 81, 255, 256,
                               10**20, 10**20 + 1, 3**40 - 1, 3**40, 2**64 - 1, 2**64])
@pytest.mark.parametrize("k", [2, 3, 4, 5, 7, 64])
def test_iroot_is_the_integer_floor_of_the_root(n, k):
    r = N._iroot(n, k)
    assert r ** k <= n < (r + 1) ** k


def test_exact_roots_are_rationals():
    assert N.root(F(27, 8), 3) == F(3, 2) and type(N.root(F(27, 8), 3)) is F
    assert N.root(F(16, 81), 4) == F(2, 3)
    assert N.root(F(0), 5) == 0 and type(N.root(F(0), 5)) is F
    assert N.sqrt(F(9, 4)) == F(3, 2)
    for a, k in ((F(2), 2), (F(9, 2), 2), (F(2, 9), 2), (F(16, 3), 4)):
        x = N.root(a, k)
        assert isinstance(x, N.Num) and x.op == "root" and x.k == k and x.args == (a,)


def test_roots_of_negatives_are_refused():
    with pytest.raises(ValueError, match="^root of a negative number$"):
        N.root(F(-1), 3)
    with pytest.raises(ValueError, match="^root of a negative number$"):
        N.root(N.sub(N.sqrt(F(2)), 2), 2)
    x = N.root(N.sub(2, N.sqrt(F(2))), 2)  # a positive node: a root node
    assert isinstance(x, N.Num) and x.op == "root"


def test_root_intervals_at_a_precision():
    # floor and floor + 1 of the scaled root: the narrowest grid interval
    for a, k, p in ((F(2), 2, 64), (F(3), 3, 40), (F(5, 7), 5, 30), (F(10**6 + 1), 3, 20)):
        scale = 1 << (p * k)
        lo_i = N._iroot(math.floor(a * scale), k)
        assert N._root_iv(a, a, k, p) == (F(lo_i, 1 << p), F(lo_i + 1, 1 << p))
    assert N._interval(N.sqrt(F(2)), 64) == (F(math.isqrt(2 << 128), 1 << 64),
                                              F(math.isqrt(2 << 128) + 1, 1 << 64))
    # an interval radicand: floor of its lower end's root, floor + 1 of its upper end's
    assert N._root_iv(F(2), F(3), 2, 10) == (F(math.isqrt(2 << 20), 1024),
                                              F(math.isqrt(3 << 20) + 1, 1024))


def test_root_intervals_of_powers_of_two_and_odd_negative_parts():
    lo, hi = N._root_iv(F(16), F(16), 4, 20)
    assert lo <= 2 <= hi and hi - lo <= F(2, 1 << 20) and lo > 2 - F(1, 1 << 19)
    lo, hi = N._root_iv(F(2), F(2), 8, 30)
    assert lo ** 8 <= 2 <= hi ** 8 and hi - lo <= F(2, 1 << 30)
    # even root of an interval reaching below 0: the radicand is known >= 0
    assert N._root_iv(F(-1, 100), F(4), 2, 10) == (F(0), F(2049, 1024))
    with pytest.raises(ValueError, match="^root of a negative interval$"):
        N._root_iv(F(-2), F(-1), 2, 10)
    # a negative interval has no root, odd or not (radicands are decided >= 0 when built)
    with pytest.raises(ValueError, match="^root of a negative interval$"):
        N._root_iv(F(-27), F(-8), 3, 10)
    # odd root of an interval around 0
    lo, hi = N._root_iv(F(-8), F(27), 3, 10)
    assert (lo, hi) == (F(-2049, 1024), F(3073, 1024))
    assert N._root_iv(F(-1, 2), F(0), 3, 10) == (F(-N._iroot(1 << 29, 3) - 1, 1024), F(1, 1024))
    with pytest.raises(N.CheckUndecided) as e:
        N._root_iv(F(2), F(2), N.MAX_ROOT_INDEX + 1, 10)
    assert str(e.value) == f"root index {N.MAX_ROOT_INDEX + 1} is too large for this checker"
    lo, hi = N._root_iv(F(2), F(2), N.MAX_ROOT_INDEX - 1, 10)  # the largest allowed: computed
    assert lo <= 1 + F(1, 4000) and hi >= 1


def test_rounding_to_the_grid():
    assert N.round_down(F(1, 3), 4) == F(5, 16) and N.round_up(F(1, 3), 4) == F(6, 16)
    assert N.round_down(F(-1, 3), 4) == F(-6, 16) and N.round_up(F(-1, 3), 4) == F(-5, 16)
    assert N.round_down(F(3, 8), 3) == N.round_up(F(3, 8), 3) == F(3, 8)


# -- intervals of nodes ----------------------------------------------------------------------------

def test_op_intervals_are_exact_on_the_operands():
    r = N.sqrt(F(2))
    iv = [(F(1), F(2)), (F(-3), F(5))]
    assert N._op_interval(N.Num("+", (r, r)), iv, 10) == (F(-2), F(7))
    assert N._op_interval(N.Num("-", (r, r)), iv, 10) == (F(-4), F(5))
    assert N._op_interval(N.Num("neg", (r,)), iv, 10) == (F(-2), F(-1))
    assert N._op_interval(N.Num("*", (r, r)), iv, 10) == (F(-6), F(10))
    assert N._op_interval(N.Num("/", (r, r)), [(F(1), F(2)), (F(4), F(8))], 10) == \
        (F(1, 8), F(1, 2))
    assert N._op_interval(N.Num("/", (r, r)), [(F(-1), F(2)), (F(-8), F(-4))], 10) == \
        (F(-1, 2), F(1, 4))
    for den in ((F(-1), F(1)), (F(0), F(1)), (F(-1), F(0))):
        with pytest.raises(N.NeedMore):
            N._op_interval(N.Num("/", (r, r)), [(F(1), F(2)), den], 10)
    assert N._op_interval(N.Num("root", (F(2),), 2), [(F(2), F(2))], 10) == \
        N._root_iv(F(2), F(2), 2, 10)


def test_node_intervals_are_cached_per_precision():
    r = N.sqrt(F(2))
    x = N.add(N.mul(r, 3), 1)
    lo, hi = N._interval(x, 40)
    assert (x.prec, r.prec) == (40, 40) and (x.lo, x.hi) == (lo, hi)
    assert ((lo - 1) / 3) ** 2 <= 2 <= ((hi - 1) / 3) ** 2
    assert hi - lo <= F(8, 1 << 40)
    # a lower precision asked later: the cached (narrower) one is returned as it is
    assert N._interval(x, 20) == (lo, hi) and x.prec == 40
    lo2, hi2 = N._interval(x, 80)
    assert x.prec == 80 and lo <= lo2 <= hi2 <= hi and hi2 - lo2 <= F(8, 1 << 80)
    assert N._interval(F(5, 3), 10) == (F(5, 3), F(5, 3))


def test_signs_are_decided_at_the_first_sufficient_precision():
    r = N.sqrt(F(2))
    assert N.sign(F(-3)) == -1 and N.sign(F(0)) == 0 and N.sign(F(1, 9)) == 1
    x = N.sub(r, F(141421, 100000))
    assert N.sign(x) == 1 and x.prec == N.START_PRECISION == 64
    y = N.sub(r, F(141422, 100000))
    assert N.sign(y) == -1 and y.prec == 64
    # 2^-100 from sqrt(2): undecided at 64 bits, decided at 128
    lo, _ = N._interval(N.sqrt(F(2)), 200)
    z = N.sub(N.sqrt(F(2)), lo - F(1, 1 << 100))
    assert N.sign(z) == 1 and z.prec == 128
    w = N.sub(N.sqrt(F(2)), lo + F(1, 1 << 100) + F(1, 1 << 150))
    assert N.sign(w) == -1 and w.prec == 128
    with pytest.raises(N.CheckUndecided) as e:
        N.sign(N.sub(N.mul(r, r), 2), "the square")
    assert str(e.value) == "could not decide the square within 4096 bits"
    with pytest.raises(N.CheckUndecided) as e:
        N.sign(N.sub(N.mul(r, r), 2))
    assert str(e.value) == "could not decide a sign within 4096 bits"


def test_a_divisor_holding_zero_needs_more_bits():
    # 1 / (sqrt(2) - 1.41421356237) : the divisor's 64-bit interval is far from 0, but at a
    # coarse grid it is not; sign() raises the precision instead of failing
    r = N.sqrt(F(2))
    d = N.sub(r, F(141421356237, 10**11))
    q = N.div(1, d)
    assert N.sign(q) == 1
    lo, hi = N.enclosure(q, 10)
    assert hi - lo <= F(1, 1024) and lo > 0


def test_enclosures_have_the_asked_width():
    r = N.sqrt(F(2))
    for bits in (1, 10, 64, 300):
        lo, hi = N.enclosure(r, bits)
        assert lo ** 2 <= 2 <= hi ** 2 and 0 < hi - lo <= _grid(bits)
    assert N.enclosure(F(1, 3), 50) == (F(1, 3), F(1, 3))
    # the first grid tried is bits + 16 (at least 64)
    x = N.add(r, 1)
    N.enclosure(x, 100)
    assert x.prec == 116
    y = N.add(N.sqrt(F(3)), 1)
    N.enclosure(y, 10)
    assert y.prec == 64


def test_ln2_enclosures_are_tight():
    ref = F(693147180559945309417232121458176568075500134360255254120680, 10**60)
    eps = F(1, 10**59)
    for bits in (1, 8, 64, 100, 180):
        lo, hi = N.ln2_enclosure(bits)
        assert lo <= ref + eps and hi >= ref - eps
        assert 0 < hi - lo <= _grid(bits)
    lo, hi = N.ln2_enclosure(64)
    assert lo >= ref - _grid(64) and hi <= ref + _grid(64)


# -- step factors over a box -----------------------------------------------------------------------

def test_a_variable_stands_for_its_box():
    assert N.var(0, F(3, 2), F(3, 2)) == F(3, 2) and type(N.var(0, F(3, 2), F(3, 2))) is F
    m = N.var(2, F(1), F(2))
    assert (m.op, m.k, m.lo, m.hi, m.dep) == ("var", 2, F(1), F(2), True)
    x = N.mul(m, m)
    assert x.dep and not N.sqrt(F(2)).dep and N.add(N.sqrt(F(2)), m).dep
    assert N.interval_over(x, {2: (F(1), F(3, 2))}, 20) == (F(1), F(9, 4))
    assert N.interval_over(x, {}, 20) == (F(1), F(4))  # the variable's own box
    assert N.interval_over(F(7), {}, 20) == (F(7), F(7))
    # a node that does not depend on the box uses (and keeps) its cached interval
    r = N.sqrt(F(2))
    N._interval(r, 30)
    y = N.add(m, r)
    lo, hi = N.interval_over(y, {2: (F(1), F(1))}, 30)
    assert (lo - 1, hi - 1) == (r.lo, r.hi) and r.prec == 30
    with pytest.raises(N.NeedMore):
        N.interval_over(N.Num("/", (F(1), N.sub(m, 1))), {2: (F(1), F(2))}, 20)


def test_power_of_multiplies_exactly():
    assert N.power_of(F(3, 2), 5) == F(243, 32) and N.power_of(F(7), 0) == 1
    assert N.power_of(F(2), 1) == 2 and N.power_of(F(-1, 2), 3) == F(-1, 8)
    assert N.power_of(F(5), 12) == 5 ** 12
    lo, hi = N.enclosure(N.power_of(N.sqrt(F(2)), 7), 40)  # 8 sqrt(2)
    assert (lo / 8) ** 2 <= 2 <= (hi / 8) ** 2


def test_fail_says_where_and_why():
    assert str(N.Fail("a.b", "why")) == "a.b: why"


# -- sixth run (docs/mutation/numbers-fields-walk.md): the fifth run's open survivors ------------

def test_division_by_one_and_the_zero_divisor_message():
    # b == 1 is an ordinary divisor (only b == 0 is refused), and the refusal says why
    r = N.sqrt(F(2))
    assert N.div(F(5, 3), 1) == F(5, 3) and type(N.div(F(5, 3), F(1))) is F
    assert N.div(r, F(1)) is r
    for a in (F(1), r):
        with pytest.raises(ZeroDivisionError) as e:
            N.div(a, F(0))
        assert str(e.value) == "division by zero"


def test_an_interval_at_the_coarsest_grid_is_computed():
    # a fresh node has no interval yet at any precision p >= 1
    assert N._interval(N.sqrt(F(2)), 1) == (F(1), F(3, 2))
    assert N._interval(N.add(N.sqrt(F(2)), 1), 1) == (F(2), F(5, 2))


def test_even_root_intervals_whose_radicand_interval_reaches_below_zero():
    # an upper end of 0 or below 1 is no negative interval: the lower end is raised to 0
    assert N._root_iv(F(-1), F(0), 2, 10) == (F(0), F(1, 1024))
    assert N._root_iv(F(-1), F(1, 2), 2, 10) == (F(0), F(math.isqrt(1 << 19) + 1, 1024))
    # by two square roots at 14 bits: [0, 2^-14], then [0, 129/2^14], rounded out to 2^-10
    assert N._root_iv(F(-1), F(0), 4, 10) == (F(0), F(9, 1024))


def test_power_of_two_roots_use_four_guard_bits():
    # the fourth root of 5 (1.4953...) at grid 1/4, by two square roots at grid 2^-6 each,
    # rounded out: [5/4, 7/4] (with five guard bits it would be [5/4, 6/4])
    assert N._root_iv(F(5), F(5), 4, 2) == (F(5, 4), F(7, 4))
    assert N._root_iv(F(57), F(57), 4, 2) == (F(10, 4), F(12, 4))


def test_an_unknown_operation_is_named():
    with pytest.raises(ValueError) as e:
        N._op_interval(N.Num("?", ()), [], 10)
    assert str(e.value) == "?"


def _near_sqrt2(delta_bits, above=False):
    """A fresh ``sqrt(2) - c`` with ``c`` within about ``2^-delta_bits`` below (or above)
    ``sqrt(2)``: its sign is decided at the first precision past ``delta_bits``."""
    lo, _ = N._interval(N.sqrt(F(2)), 2 * delta_bits + 64)
    c = lo + F(1, 1 << delta_bits) if above else lo - F(1, 1 << delta_bits)
    return N.sub(N.sqrt(F(2)), c)


def test_a_sign_first_decided_at_the_last_precision():
    z = _near_sqrt2(4000)
    assert N.sign(z) == 1 and z.prec == N.MAX_PRECISION == 4096


def test_a_divisor_interval_holding_zero_raises_the_precision():
    # a quotient node built without div()'s check: at 64 bits its divisor's interval holds 0
    for above, want in ((False, 1), (True, -1)):
        q = N.Num("/", (F(1), _near_sqrt2(100, above)))
        assert N.sign(q, "the quotient") == want and q.prec == 128


def test_an_exact_zero_interval_is_no_sign():
    z = N.Num("*", (F(0), N.sqrt(F(2))))  # the interval [0, 0] at every precision
    with pytest.raises(N.CheckUndecided) as e:
        N.sign(z, "zero")
    assert str(e.value) == "could not decide zero within 4096 bits"
    assert N._interval(z, 64) == (F(0), F(0))


def _in_box_mode(f):
    saved = N.box_cap[0]
    N.box_cap[0] = N.BOX_PRECISION
    try:
        return f()
    finally:
        N.box_cap[0] = saved


def test_box_signs_stop_at_the_box_precision():
    m = N.var(0, F(1), F(2))
    x = N.sub(m, F(3, 2))  # changes sign in the box
    with pytest.raises(N.SplitBox) as e:
        _in_box_mode(lambda: N.sign(x, "the box sign"))
    assert str(e.value) == "the box sign" and x.prec == N.BOX_PRECISION == 256
    # a box-dependent sign first decided at 256 bits is decided, one past 256 splits
    tiny = N.var(1, F(0), F(1, 1 << 400))
    y = N.add(_near_sqrt2(200), tiny)
    assert _in_box_mode(lambda: N.sign(y)) == 1 and y.prec == 256
    y2 = N.add(_near_sqrt2(300), tiny)
    with pytest.raises(N.SplitBox):
        _in_box_mode(lambda: N.sign(y2))
    # in box mode a sign that does not depend on the box still rises to 4096 bits
    z = _near_sqrt2(1000)
    assert _in_box_mode(lambda: N.sign(z)) == 1 and z.prec == 1024
    # out of box mode a box-dependent sign rises like any other
    w = N.add(_near_sqrt2(300), tiny)
    assert N.sign(w) == 1 and w.prec == 512


def test_interval_over_a_sub_box_ignores_the_whole_box_cache():
    m = N.var(2, F(1), F(2))
    x = N.mul(m, m)
    assert N._interval(x, 20) == (F(1), F(4))  # cached, over the whole box
    assert N.interval_over(x, {2: (F(1), F(3, 2))}, 20) == (F(1), F(9, 4))
    assert (x.lo, x.hi, x.prec) == (F(1), F(4), 20)


def test_interval_over_uses_a_cache_at_exactly_its_precision():
    r = N.sqrt(F(2))
    n = N.mul(r, r)
    N._interval(n, 30)
    cached = (n.lo, n.hi)
    N._interval(r, 200)  # the operand gets narrower later; n's own cache is still at 30 bits
    m = N.var(3, F(0), F(1))
    assert N.interval_over(N.add(n, m), {3: (F(0), F(0))}, 30) == cached
    # and a fresh evaluation of n at 30 bits would be narrower: the cache is what was used
    assert N.interval_over(N.Num("*", (r, r)), {}, 30) != cached


def test_interval_over_a_fresh_root():
    x = N.sqrt(F(3))
    assert N.interval_over(x, {}, 20) == N._root_iv(F(3), F(3), 2, 20)
    assert x.prec == 0  # left alone
    m = N.var(4, F(1), F(4))
    assert N.interval_over(N.sqrt(m), {4: (F(4), F(4))}, 10) == N._root_iv(F(4), F(4), 2, 10)


def test_an_enclosure_of_exactly_the_asked_width_is_taken():
    # 2^16 sqrt(2) at 64 bits: width exactly 2^-48 (the first grid tried for 48 bits)
    x = N.mul(F(1 << 16), N.sqrt(F(2)))
    lo, hi = N.enclosure(x, 48)
    assert hi - lo == F(1, 1 << 48) and x.prec == 64
    # 2^17 sqrt(2): width 2^-47 at 64 bits, too wide: the next grid
    y = N.mul(F(1 << 17), N.sqrt(F(2)))
    lo, hi = N.enclosure(y, 48)
    assert hi - lo <= F(1, 1 << 48) and y.prec == 128


def test_an_enclosure_whose_divisor_holds_zero_raises_the_precision():
    d = _near_sqrt2(100)
    with pytest.raises(N.NeedMore):
        N._interval(N.Num("/", (F(1), _near_sqrt2(100))), 64)
    q = N.Num("/", (F(1), d))  # about 2^100: its interval at 128 bits is still wide
    lo, hi = N.enclosure(q, 10)
    assert 0 < hi - lo <= F(1, 1 << 10) and q.prec == 256 and lo > 2 ** 99


def test_enclosures_go_up_to_four_times_the_sign_precision():
    # 2^20 sqrt(2) to 8176 bits: 8192 is not enough, 16384 = 4 MAX_PRECISION is
    x = N.mul(F(1 << 20), N.sqrt(F(2)))
    lo, hi = N.enclosure(x, 8176)
    assert hi - lo <= F(1, 1 << 8176) and x.prec == 4 * N.MAX_PRECISION
    # 2^6000 sqrt(2) to 4984 bits: 5000 and 10000 are not enough, 20000 is past the limit
    y = N.mul(F(1 << 6000), N.sqrt(F(2)))
    with pytest.raises(N.CheckUndecided) as e:
        N.enclosure(y, 4984)
    assert str(e.value) == "no enclosure of width 2^-4984" and y.prec == 10000


def test_ln2_enclosures_are_the_documented_partial_sums():
    # [S_N, S_N + 1/((N+1) 2^N)], S_N = sum_{k=1}^{N} 1/(k 2^k)
    assert N.ln2_enclosure(1) == (F(1, 2), F(1, 2) + F(1, 4))
    assert N.ln2_enclosure(2) == (F(5, 8), F(5, 8) + F(1, 12))
    assert N.ln2_enclosure(3) == (F(2, 3), F(2, 3) + F(1, 32))
    s = sum(F(1, k << k) for k in range(1, 65))
    assert N.ln2_enclosure(64) == (s, s + F(1, 65 << 64))


def test_odd_root_of_an_interval_inside_minus_one_to_one():
    # both ends below 1 in size: the negative part is not re-entered as an interval of its own
    scale = 1 << 30
    assert N._root_iv(F(-1, 2), F(1, 2), 3, 10) == (
        F(-N._iroot(scale // 2, 3) - 1, 1024), F(N._iroot(scale // 2, 3) + 1, 1024))
