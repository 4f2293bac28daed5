"""Bundled example streets (and three non-streets), as exactstreet JSON files.

Each file ``<name>.json`` holds ``vertices``, ``s``, ``t`` (integer coordinates), a ``name``
and a ``description`` saying what the example shows and, for the event examples, where along
the natural walk the event happens.  :data:`STREETS` and :data:`NON_STREETS` record the verdict
each one is built to have; ``tests/test_examples.py`` checks it with
:func:`exactstreet.streets.street.decide_street`.

This module imports nothing from exactstreet (layer 0): it only finds the files.

>>> "funnel" in names()
True
>>> load("funnel").startswith("{")
True
"""

from __future__ import annotations

from importlib import resources
from importlib.abc import Traversable

__all__ = ["DEFAULT", "NON_STREETS", "STREETS", "load", "names", "path"]

#: The example ``exactstreet`` runs on when given no arguments.
DEFAULT = "t-funnel"

#: Examples built to be streets.
STREETS = (
    "straight-corridor", "l-turn", "u-turn", "funnel", "zigzag", "spiral", "notch",
    "appearance", "disappearance", "merge", "split", "degenerate-collinear",
    "wide-funnel", "narrow-funnel", "funnel-split", "lopsided-funnel", "t-funnel",
)

#: Examples built to be valid simple polygons that are not streets for their ``s``, ``t``.
NON_STREETS = ("l-pocket", "spiral-wrong-st", "comb-pocket")


def _files() -> Traversable:
    return resources.files(__name__)


def names() -> list[str]:
    """Names of the bundled examples, sorted."""
    return sorted(f.name.removesuffix(".json") for f in _files().iterdir()
                  if f.name.endswith(".json"))


def path(name: str) -> Traversable:
    """The resource of example ``name``; raises ``KeyError`` when there is none."""
    if name not in names():
        raise KeyError(name)
    return _files() / f"{name}.json"


def load(name: str) -> str:
    """The JSON text of example ``name``; raises ``KeyError`` when there is none."""
    return path(name).read_text(encoding="utf-8")
