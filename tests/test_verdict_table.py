"""The claims verdict table (tests/conftest.py) never counts a refutation without a scope:
``verdicts.record`` of a refuted verdict that ``exactstreet.claims.scope_of`` can only call
``unscoped`` (no street, no walk) fails the test that records it (issue 17)."""

from __future__ import annotations

import pytest
from conftest import (
    REFUTED_SCOPES,
    UNDECIDED_WHY,
    VERDICTS,
    UnscopedRefutation,
    VerdictLog,
    merge_verdict_state,
    verdict_state,
    verdict_table,
)

from exactstreet.claims import Verdict
from exactstreet.streets.families import funnel_train

CLAIM = "test-verdict-table-only"


def _forget():
    VERDICTS.pop(CLAIM, None)
    REFUTED_SCOPES.pop(CLAIM, None)
    UNDECIDED_WHY.pop(CLAIM, None)


def test_an_unscoped_refutation_is_refused():
    try:
        with pytest.raises(UnscopedRefutation, match="no scope"):
            VerdictLog().record(Verdict(CLAIM, "refuted", "a family verdict", {}))
        assert CLAIM not in VERDICTS  # nothing counted
    finally:
        _forget()


def test_a_scoped_refutation_is_counted_with_its_scope():
    street = funnel_train(1).street()
    try:
        VerdictLog().record(Verdict(CLAIM, "refuted", "x", {}), street=street,
                            reading="oracle", arrival="restart")
        assert VERDICTS[CLAIM]["refuted"] == 1 and REFUTED_SCOPES[CLAIM]["variant"] == 1
        assert "unscoped" not in verdict_table()[0]
    finally:
        _forget()


def test_holds_and_undecided_need_no_scope():
    try:
        VerdictLog().record(Verdict(CLAIM, "holds", "x", {}))
        VerdictLog().record(Verdict(CLAIM, "undecided", "x", {}))
        assert VERDICTS[CLAIM]["holds"] == 1 and VERDICTS[CLAIM]["undecided"] == 1
    finally:
        _forget()


def test_a_workers_verdicts_are_merged_once_each():
    try:
        VerdictLog().record(Verdict(CLAIM, "holds", "x", {}))
        VerdictLog().record(Verdict(CLAIM, "undecided", "first reason", {}))
        state = verdict_state()
        merge_verdict_state(state)  # as if a second worker had recorded the same
        assert VERDICTS[CLAIM] == {"holds": 2, "undecided": 2}
        assert UNDECIDED_WHY[CLAIM] == "first reason"
    finally:
        _forget()


def test_the_table_is_printed_under_pytest_xdist(tmp_path):
    # the default run is parallel (pyproject's addopts: -n auto): the controller records no
    # verdict itself, so without the workers' hand-over the table would be silently missing
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-n", "1", "-p", "no:cacheprovider",
         "tests/claims/test_line_search.py::test_krt_at_2_and_minimum"],
        cwd=root, capture_output=True, text=True, timeout=300,
        env={**os.environ, "HYPOTHESIS_PROFILE": "ci"})
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    rows = [line.split() for line in proc.stdout.splitlines()]
    assert ["line-krt", "1", "1", "0", "0", "0", "0", "0", "0"] in rows, proc.stdout[-2000:]
