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


def test_the_slow_switch_gives_the_full_sizes(monkeypatch):
    # one switch: EXACTSTREET_SLOW=1 gives every sampled check its full size (docs/testing.md)
    import profiles

    monkeypatch.setattr(profiles, "SLOW", False)
    assert profiles.full_or((1, 3), (1, 2, 3)) == (1, 3)
    assert profiles.n_examples(5, full=12) == 5 * profiles.SCALE[profiles.PROFILE]
    monkeypatch.setattr(profiles, "SLOW", True)
    assert profiles.full_or((1, 3), (1, 2, 3)) == (1, 2, 3)
    assert profiles.n_examples(5, full=12) == 12 * profiles.SCALE[profiles.PROFILE]
    assert profiles.n_examples(5) == 5 * profiles.SCALE[profiles.PROFILE]  # the stated count
    monkeypatch.setattr(profiles, "SLOW", False)
    monkeypatch.setattr(profiles, "PROFILE", "ci")
    assert profiles.n_examples(5) == 3  # the default run draws half of it, rounded up
    monkeypatch.setattr(profiles, "PROFILE", "deep")
    assert profiles.n_examples(5) == 125  # deep is 25 times the full run, switch or not
    assert profiles.n_examples(2, full=5) == 125  # a stated default share included


def test_the_switch_is_exactly_one(tmp_path):
    # "1" turns it on; unset, empty or "0" leave the default run (a truthy "0" once ran the
    # minutes-long funnel enclosures in a run that asked for none)
    import os
    import subprocess
    import sys

    code = "import profiles; print(profiles.SLOW)"
    for value, want in ((None, "False"), ("", "False"), ("0", "False"), ("1", "True")):
        env = {k: v for k, v in os.environ.items() if k != "EXACTSTREET_SLOW"}
        if value is not None:
            env["EXACTSTREET_SLOW"] = value
        out = subprocess.run([sys.executable, "-c", code], cwd=TESTS, env=env,
                             capture_output=True, text=True, check=True).stdout.strip()
        assert out == want, (value, out)


def readers_of_the_switch(root: Path) -> list[str]:
    """The test files that read EXACTSTREET_SLOW themselves instead of ``profiles.SLOW``."""
    reads = re.compile(r"environ(\.get)?\W+EXACTSTREET_SLOW")
    return [f"{p.relative_to(root)}:{i}" for p in sorted(root.rglob("*.py"))
            if p.name not in ("profiles.py", "test_budgets.py")
            for i, line in enumerate(p.read_text().splitlines(), 1) if reads.search(line)]


def test_only_profiles_reads_the_slow_switch(tmp_path):
    # one reading of the variable: three files once read it each in its own way (one as
    # truthy), so EXACTSTREET_SLOW=0 ran minutes of enclosures
    assert readers_of_the_switch(TESTS) == []
    (tmp_path / "test_x.py").write_text('import os\nSLOW = os.environ.get("EXACTSTREET_SLOW")\n')
    assert readers_of_the_switch(tmp_path) == ["test_x.py:2"]
