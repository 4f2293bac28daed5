"""Every hypothesis budget goes through ``tests/profiles.py`` (issue 16 §1): a literal
``max_examples=12`` would not scale with ``deep``: it would run the same in every profile."""

from __future__ import annotations

import re
from pathlib import Path

TESTS = Path(__file__).resolve().parent
LITERAL = re.compile(r"max_examples\s*=\s*\d")


def literal_budgets(root: Path) -> list[str]:
    return [f"{p.relative_to(root)}:{i}" for p in sorted(root.rglob("*.py"))
            if p.name not in ("profiles.py", "conftest.py", "test_budgets.py")
            for i, line in enumerate(p.read_text().splitlines(), 1) if LITERAL.search(line)]


def test_every_max_examples_goes_through_the_profile():
    assert literal_budgets(TESTS) == []


def test_a_literal_budget_is_found(tmp_path):
    (tmp_path / "test_x.py").write_text("@settings(max_examples=12)\ndef f(): pass\n")
    assert literal_budgets(tmp_path) == ["test_x.py:1"]
