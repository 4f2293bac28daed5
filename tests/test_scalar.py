"""The number type of the seams: ``Scalar`` (a rational or a ``Real``) with one predicate,
``is_real``, instead of duck-typed tests (issue 19)."""

import ast
import doctest
from fractions import Fraction
from pathlib import Path

import exactstreet.numbers.scalar as scalar_mod
from exactstreet.numbers.algebraic import Real, pow2, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.numbers.scalar import Rational, Scalar, is_real

PACKAGE = Path(__file__).resolve().parents[1] / "exactstreet"


def test_scalars_are_rationals_or_reals_and_is_real_tells_them_apart():
    rationals = [0, -3, Fraction(7, 3), Q(1, 3), sqrt(Q(9, 4))]
    # is_real is about the representation: a Real may have a rational value (sqrt(8)/sqrt(2))
    reals = [sqrt(2), pow2(Q(1, 3)), Real(Q(1, 2)), sqrt(2) + 1, sqrt(8) / sqrt(2)]
    for x in rationals:
        assert isinstance(x, Rational) and isinstance(x, Scalar) and not is_real(x), x
    for x in reals:
        assert isinstance(x, Scalar) and not isinstance(x, Rational) and is_real(x), x
    assert not isinstance(0.5, Scalar)  # a float is no exact number


def _duck_type_tests(root=PACKAGE):
    """``hasattr(x, "summary" | "sign")`` used as a number type test, and exceptions told
    apart by their class name, in the package's source."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id == "hasattr" and len(node.args) == 2
                    and isinstance(node.args[1], ast.Constant)
                    and node.args[1].value in ("summary", "sign")):
                bad.append(f"{path.relative_to(root)}:{node.lineno} hasattr(..., "
                           f"{node.args[1].value!r})")
            if (isinstance(node, ast.Compare) and isinstance(node.left, ast.Attribute)
                    and node.left.attr == "__name__"
                    and isinstance(node.left.value, ast.Call)
                    and getattr(node.left.value.func, "id", None) == "type"):
                bad.append(f"{path.relative_to(root)}:{node.lineno} type(...).__name__ compared")
    return bad


def test_no_duck_typed_number_or_exception_tests(tmp_path):
    bad = _duck_type_tests()
    assert not bad, "use is_real / the exception's type:\n" + "\n".join(bad)
    (tmp_path / "world.py").write_text('def f(x):\n    return hasattr(x, "summary")\n')
    (tmp_path / "simulate.py").write_text(
        'try:\n    pass\nexcept Exception as exc:\n'
        '    if type(exc).__name__ in ("LostTarget",):\n        pass\n')
    assert len(_duck_type_tests(tmp_path)) == 2


def test_doctests():
    assert doctest.testmod(scalar_mod).failed == 0
