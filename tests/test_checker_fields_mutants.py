"""The checker's field readers (exactstreet/checker/fields.py) pinned message for message, for
mutmut's sixth run (docs/mutation/numbers-fields-walk.md).

Every failing step of a certificate is named by these functions: the tests give each one a
value it must accept (and return exactly) and each kind of value it must refuse, with the exact
step and message; for ``check_within`` and ``decimal_close`` the ends of the accepted range too.
"""

from fractions import Fraction as F

import pytest

from exactstreet.checker import fields as C
from exactstreet.checker import numbers as N


def _fails(f, *args):
    with pytest.raises(N.Fail) as e:
        f(*args)
    return str(e.value)


# -- get_field -------------------------------------------------------------------------------------

def test_get_field_returns_the_value():
    assert C.get_field({"a": 3, "b": None}, "a", "w") == 3
    assert C.get_field({"a": [1]}, "a", "w", list) == [1]
    assert C.get_field({"a": 0}, "a", "w", int) == 0
    assert C.get_field({"a": True}, "a", "w", bool) is True
    assert C.get_field({"a": False}, "a", "w") is False  # no kind: anything, bools too
    assert C.get_field({"a": "x"}, "a", "w", str) == "x"


@pytest.mark.parametrize("d", [{"b": 1}, {}, ["a"], "a", None, 3])
def test_get_field_names_a_missing_field(d):
    assert _fails(C.get_field, d, "a", "claims[0].walk") == "claims[0].walk: missing field 'a'"


@pytest.mark.parametrize("v, kind, name", [
    (True, int, "int"), (False, int, "int"), ("1", int, "int"), (1.0, int, "int"),
    (None, list, "list"), ({}, list, "list"), (1, bool, "bool"), ([], dict, "dict"),
    (3, str, "str"),
])
def test_get_field_names_a_wrong_kind(v, kind, name):
    assert _fails(C.get_field, {"a": v}, "a", "w.x", kind) == f"w.x.a: expected {name}"


def test_get_field_names_a_kind_without_a_name_by_itself():
    # a tuple of kinds has no __name__: the message shows the tuple
    got = _fails(C.get_field, {"a": "s"}, "a", "w", (int, list))
    assert got == f"w.a: expected {(int, list)}"


# -- point_field, index_field ----------------------------------------------------------------------

def test_point_field_reads_both_coordinates():
    p = C.point_field(["1/2", "-3"], "w")
    assert p == (F(1, 2), F(-3)) and all(type(c) is F for c in p)


@pytest.mark.parametrize("raw", ["12", ("1", "2"), {"1": 0, "2": 0}, ["1"], ["1", "2", "3"],
                                 [], None, 7])
def test_point_field_refuses_what_is_not_a_pair(raw):
    assert _fails(C.point_field, raw, "vertices[3]") == "vertices[3]: expected a point [x, y]"


def test_point_field_names_the_bad_coordinate():
    assert _fails(C.point_field, ["x", "1"], "w") == "w[0]: not an exact rational: 'x'"
    assert _fails(C.point_field, ["1", "y"], "w") == "w[1]: not an exact rational: 'y'"
    assert _fails(C.point_field, ["1", 2], "w") == "w[1]: expected an exact rational string"


@pytest.mark.parametrize("raw", [0, 1, 4])
def test_index_field_accepts_every_index(raw):
    assert C.index_field(raw, 5, "w") == raw


@pytest.mark.parametrize("raw", [5, 6, -1, True, False, "1", 1.0, None])
def test_index_field_refuses_what_is_not_an_index(raw):
    assert _fails(C.index_field, raw, 5, "s") == "s: expected a vertex index in 0..4"


# -- check_within ----------------------------------------------------------------------------------

def test_check_within_accepts_a_rational_at_either_end():
    for x in (F(1), F(3, 2), F(2)):
        assert C.check_within(x, ["1", "2"], "w", "length") is None
    assert C.check_within(F(7), ["7", "7"], "w", "length") is None  # a point enclosure


def test_check_within_accepts_an_irrational_strictly_inside():
    assert C.check_within(N.sqrt(F(2)), ["1.41", "1.42"], "w", "ratio") is None
    assert C.check_within(N.sqrt(F(2)), ["0", "2"], "w", "ratio") is None


@pytest.mark.parametrize("x, enc", [
    (F(3), ["1", "2"]), (F(1, 2), ["1", "2"]), (N.sqrt(F(2)), ["1.42", "2"]),
    (N.sqrt(F(2)), ["0", "1.4"]), (N.sqrt(F(2)), ["-2", "-1"]),
])
def test_check_within_refuses_a_value_outside(x, enc):
    assert _fails(C.check_within, x, enc, "claims[0].walk.ratio", "ratio") == \
        "claims[0].walk.ratio: the recomputed ratio is not in the stated enclosure"


@pytest.mark.parametrize("enc", [("1", "2"), "12", ["1"], ["1", "2", "3"], None, {"lo": "1"}])
def test_check_within_refuses_what_is_not_an_enclosure(enc):
    assert _fails(C.check_within, F(1), enc, "w.length", "length") == \
        "w.length: expected an enclosure [lo, hi]"


def test_check_within_names_a_bad_end_and_an_empty_enclosure():
    assert _fails(C.check_within, F(1), ["x", "2"], "w", "l") == "w[0]: not an exact rational: 'x'"
    assert _fails(C.check_within, F(1), ["0", "y"], "w", "l") == "w[1]: not an exact rational: 'y'"
    assert _fails(C.check_within, F(1), ["2", "1"], "w", "l") == "w: the enclosure is empty"


def test_check_within_an_undecided_end_names_what():
    # sqrt(2)^2 as an expression is 2, which no interval separates from an end at 2
    x = N.mul(N.sqrt(F(2)), N.sqrt(F(2)))
    for enc in (["2", "3"], ["1", "2"]):
        with pytest.raises(N.CheckUndecided) as e:
            C.check_within(x, enc, "w", "the square")
        assert str(e.value) == "could not decide the square within 4096 bits"


# -- decimal_close ---------------------------------------------------------------------------------

def test_decimal_close_accepts_up_to_the_tolerance():
    tol = C.DECIMAL_TOLERANCE
    assert tol == F(1, 10**12)
    for x in (F(0), tol, -tol, F(1, 3) - F(1, 10**15)):
        assert C.decimal_close(x, "0" if abs(x) <= tol else "0.333333333333333", "w", "v") is None
    assert C.decimal_close(N.sqrt(F(2)), "1.41421356237310", "w", "ratio") is None


@pytest.mark.parametrize("x, text", [
    (F(1, 3), "0.3334"), (F(1, 3), "0.3332"), (F(1, 10**12) + F(1, 10**30), "0"),
    (-F(1, 10**12) - F(1, 10**30), "0"), (N.sqrt(F(2)), "1.4142135623"),
    (N.sqrt(F(2)), "1.4142135624"),
])
def test_decimal_close_refuses_a_figure_too_far(x, text):
    assert _fails(C.decimal_close, x, text, "claims[1].verdict.figures.ratio", "ratio") == \
        f"claims[1].verdict.figures.ratio: the stated ratio {text} disagrees with the " \
        "recomputed value"


def test_decimal_close_names_a_bad_decimal():
    assert _fails(C.decimal_close, F(1), "1e0", "w.approx[0]", "coordinate") == \
        "w.approx[0]: not an exact rational: '1e0'"
    assert _fails(C.decimal_close, F(1), 1.0, "w", "coordinate") == \
        "w: expected an exact rational string"


def test_decimal_close_uses_a_44_bit_enclosure():
    # an expression whose 64-bit interval is wider than 2^-45 (not than 2^-44): the figure is
    # judged on that interval, not on a narrower one at 128 bits
    def make():
        return N.mul(F((1 << 19) + 1), N.sqrt(F(2)))
    lo, hi = N._interval(make(), 64)
    assert F(1, 1 << 45) < hi - lo <= F(1, 1 << 44)
    _, hi2 = N._interval(make(), 128)
    d = (hi + hi2) / 2 - C.DECIMAL_TOLERANCE  # hi2 <= d + tol < hi
    text = f"{d.numerator}/{d.denominator}"
    assert _fails(C.decimal_close, make(), text, "w", "v") == \
        f"w: the stated v {text} disagrees with the recomputed value"
