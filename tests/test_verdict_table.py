"""The claims verdict table (tests/conftest.py) never counts a refutation without a scope:
``verdicts.record`` of a refuted verdict that ``exactstreet.claims.scope_of`` can only call
``unscoped`` (no street, no walk) fails the test that records it (issue 17)."""

from __future__ import annotations

import pytest
from conftest import REFUTED_SCOPES, VERDICTS, UnscopedRefutation, VerdictLog, verdict_table

from exactstreet.claims import Verdict
from exactstreet.streets.families import funnel_train

CLAIM = "test-verdict-table-only"


def _forget():
    VERDICTS.pop(CLAIM, None)
    REFUTED_SCOPES.pop(CLAIM, None)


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
