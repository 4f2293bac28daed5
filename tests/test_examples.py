"""The bundled examples: well formed, and each has the verdict it was built to have."""

import json
import re

import pytest

from exactstreet.streets import examples
from exactstreet.streets.formats import parse_json
from exactstreet.streets.street import decide_street


def test_catalogue():
    names = examples.names()
    assert len(names) >= 13
    assert set(names) == set(examples.STREETS) | set(examples.NON_STREETS)
    assert not set(examples.STREETS) & set(examples.NON_STREETS)
    assert examples.DEFAULT in examples.STREETS
    for required in ("straight-corridor", "l-turn", "u-turn", "funnel", "zigzag", "spiral",
                     "notch", "appearance", "disappearance", "merge", "split"):
        assert required in examples.STREETS
    assert len(examples.NON_STREETS) >= 3
    with pytest.raises(KeyError):
        examples.load("no-such-example")


@pytest.mark.parametrize("name", examples.names())
def test_well_formed(name):
    data = json.loads(examples.load(name))
    assert data["name"] == name
    assert isinstance(data["description"], str) and len(data["description"]) > 40
    # integers, or exact rational strings where the street must be small against the unit
    assert all(type(c) is int or (type(c) is str and re.fullmatch(r"-?\d+/\d+", c))
               for v in data["vertices"] for c in v), "exact coordinates"
    assert isinstance(data["s"], int) and isinstance(data["t"], int)


@pytest.mark.parametrize("name", examples.names())
def test_verdict(name):
    inp = parse_json(examples.load(name), source=f"example {name}")
    decision = decide_street(inp.street())
    assert decision.street is (name in examples.STREETS), decision.reason
    assert (decision.witness is None) is decision.street


@pytest.mark.parametrize("name", examples.names())
def test_alternatives_street_on_examples(name):
    reference = pytest.importorskip("exactstreet.streets.street_by_visibility")
    inp = parse_json(examples.load(name))
    assert reference.decide_street_by_visibility(inp.street()).street is (
        name in examples.STREETS)


def test_degenerate_example_is_degenerate():
    inp = parse_json(examples.load("degenerate-collinear"))
    P = inp.polygon
    assert P.input_orientation.name == "CLOCKWISE"
    assert any(P.is_flat(k) for k in range(P.n))
    assert P.is_flat(P.internal_index(inp.s))
