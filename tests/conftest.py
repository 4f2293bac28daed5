"""Hypothesis settings profiles (STYLE.md item 10) and the claims verdict table.

Profiles: ``ci`` (default: fast, derandomized, no database, so CI is deterministic and never
relies on ``.hypothesis/``) and ``deep`` (long runs), chosen by ``HYPOTHESIS_PROFILE``.

Verdict table: a test of the claims suite (marker ``claims``) records every verdict it checks
through the ``verdicts`` fixture (``verdicts.record(verdict)``, one call per instance and claim);
at the end of the run ``pytest_terminal_summary`` prints, per claim id, the instances checked
and how many held, were refuted, or stayed undecided; the refuted ones split by scope
(``exactstreet.claims.scope_of``: the paper, a labels-only reading, a variant such as
``arrival="restart"``, a named degeneracy, or unscoped).  Undecided verdicts are counted and
printed, never dropped.  ``pytest -m claims`` runs the suite alone.
"""

import os
from collections import Counter, defaultdict

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    print_blob=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile(
    "deep",
    max_examples=2000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

#: claim id -> Counter of statuses, filled by the ``verdicts`` fixture during the run.
VERDICTS: dict[str, Counter] = defaultdict(Counter)
#: claim id -> one undecided reason (the first met), printed under the table.
UNDECIDED_WHY: dict[str, str] = {}
#: claim id -> Counter of the scopes of its refutations (exactstreet.claims.scope_of): a
#: refutation of the paper is counted apart from a reading's, a variant's or a degeneracy's.
REFUTED_SCOPES: dict[str, Counter] = defaultdict(Counter)
#: claim id -> the first refutation's scope detail per kind other than "paper".
SCOPE_WHY: dict[tuple[str, str], str] = {}


class VerdictLog:
    """What a claims test hands to the table: ``record(verdict)`` with an
    :class:`exactstreet.claims.Verdict` (or a ``Decision``, whose walk gives a refutation its
    scope; ``scope`` keywords go to ``exactstreet.claims.scope_of``); returns the verdict."""

    def record(self, verdict, /, **scope):
        v = getattr(verdict, "verdict", verdict)
        if v.status not in ("holds", "refuted", "undecided"):
            raise ValueError(f"unknown verdict status {v.status!r}")
        VERDICTS[v.claim][v.status] += 1
        if v.status == "refuted":
            from exactstreet.claims import scope_of

            kind, why = scope_of(verdict, **scope)
            REFUTED_SCOPES[v.claim][kind] += 1
            if kind != "paper":
                SCOPE_WHY.setdefault((v.claim, kind), why)
        if v.status == "undecided":
            UNDECIDED_WHY.setdefault(v.claim, v.detail)
        return v


@pytest.fixture(scope="session")
def verdicts():
    # session scope: the log is stateless (it writes to VERDICTS), so hypothesis may reuse it
    # across the inputs of one test
    return VerdictLog()


def verdict_table() -> list[str]:
    """The table's lines (claim, instances, holds, refuted with its scopes, undecided)."""
    rows = [("claim", "instances", "holds", "refuted", "(paper", "reading", "variant",
             "degeneracy", "unscoped)", "undecided")]
    for claim in sorted(VERDICTS):
        c = VERDICTS[claim]
        sc = REFUTED_SCOPES[claim]
        rows.append((claim, str(sum(c.values())), str(c["holds"]), str(c["refuted"]),
                     str(sc["paper"]), str(sc["reading"]), str(sc["variant"]),
                     str(sc["degeneracy"]), str(sc["unscoped"]), str(c["undecided"])))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = ["  ".join(cell.ljust(w) if i == 0 else cell.rjust(w)
                     for i, (cell, w) in enumerate(zip(row, widths, strict=True)))
           for row in rows]
    out.insert(1, "  ".join("-" * w for w in widths))
    return out


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if not VERDICTS:
        return
    tr = terminalreporter
    tr.section("claims verdict table")
    tr.write_line(f"hypothesis profile: {os.environ.get('HYPOTHESIS_PROFILE', 'ci')}")
    for line in verdict_table():
        tr.write_line(line)
    for claim, why in sorted(UNDECIDED_WHY.items()):
        tr.write_line(f"undecided {claim}: {why[:200]}")
    for (claim, kind), why in sorted(SCOPE_WHY.items()):
        tr.write_line(f"refuted {claim} ({kind}): {why[:200]}")
