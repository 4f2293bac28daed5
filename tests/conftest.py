"""Hypothesis settings profiles (STYLE.md item 10), the slow switch and the claims verdict table.

Profiles, chosen by ``HYPOTHESIS_PROFILE`` (``docs/testing.md``):

* ``ci`` (the default): derandomized, no database, so a run is deterministic and never relies on
  ``.hypothesis/``; **no shrink phase**, so a failing property fails fast: it is reported as
  first drawn (the same example every run, with the blob to reproduce it), not after minutes of
  shrinking (hypothesis 6.177 once spent over five minutes shrinking one street).  Re-run the
  test under ``dev`` to get it shrunk.
* ``deep``: random, shrinks, and every budget is 25 times the full run's (the default
  ``max_examples`` 2500, and each test's stated count scaled by
  ``tests/profiles.py::n_examples``).  ``ci`` draws half of each stated count (50 where none is
  stated), and the stated count with ``EXACTSTREET_SLOW=1``.
* ``dev``: the ``ci`` counts, random, shrinks: for reproducing and shrinking a failure.
* ``large``: the ``ci`` settings, and the claims on streets of 200-1,000 vertices
  (``tests/claims/test_large_streets.py``, skipped otherwise; minutes).

Every explicit ``max_examples`` in the tests goes through ``tests/profiles.py`` (``n_examples(n)``
or ``budget(n)``), never a literal, so ``deep`` is deeper everywhere.

Slow checks (marker ``slow``: seconds to minutes each) run only with ``EXACTSTREET_SLOW=1``;
otherwise they are skipped, with that reason.  The same switch gives the checks that the
default run samples their full size (``tests/profiles.py``: ``SLOW``, ``full_or``,
``n_examples(n, full=m)``).  ``python3 -m pytest`` is the default run, within five minutes on
two cores; ``EXACTSTREET_SLOW=1 python3 -m pytest`` is the full one (docs/testing.md).

Verdict table: a test of the claims suite (marker ``claims``) records every verdict it checks
through the ``verdicts`` fixture (``verdicts.record(verdict)``, one call per instance and claim);
at the end of the run ``pytest_terminal_summary`` prints, per claim id, the instances checked
and how many held, were refuted, or stayed undecided; the refuted ones split by scope
(``exactstreet.claims.scope_of``: the paper, a labels-only reading, a variant such as
``arrival="restart"``, or a named degeneracy).  A refuted verdict must come with what decides
its scope (a ``Decision`` with its walk, or ``street=``/``walk=`` keywords): one that
``scope_of`` can only call ``unscoped`` fails the test that records it
(:class:`UnscopedRefutation`), so the table never has an unscoped refutation.  Undecided verdicts
are counted and printed, never dropped.  ``pytest -m claims`` runs the suite alone.

The run is parallel (pytest-xdist, ``-n auto`` in pyproject's ``addopts``): each worker keeps
its own log and hands it to the controller when it finishes (``pytest_sessionfinish``,
``pytest_testnodedown``), which prints the merged table; ``-n 0`` runs in one process.
"""

from collections import Counter, defaultdict

import pytest
from hypothesis import HealthCheck, Phase, settings
from profiles import BASE, PROFILE, SCALE, SLOW, n_examples

_QUIET = [HealthCheck.too_slow, HealthCheck.data_too_large]

settings.register_profile(
    "ci",
    max_examples=n_examples(BASE),
    derandomize=True,
    database=None,
    print_blob=True,
    deadline=None,
    # fail fast: no shrinking (nor the explain phase, which needs it) in the default run
    phases=(Phase.explicit, Phase.reuse, Phase.generate, Phase.target),
    suppress_health_check=_QUIET,
)
settings.register_profile(
    "deep",
    max_examples=BASE * SCALE["deep"],
    deadline=None,
    print_blob=True,
    suppress_health_check=_QUIET,
)
settings.register_profile("dev", max_examples=n_examples(BASE), deadline=None,
                          print_blob=True, suppress_health_check=_QUIET)
# the ci settings, plus the tests that walk streets of 200-1,000 vertices
# (tests/claims/test_large_streets.py, skipped under every other profile)
settings.register_profile("large", parent=settings.get_profile("ci"))
settings.load_profile(PROFILE)

def pytest_collection_modifyitems(config, items):
    if SLOW:
        return
    skip = pytest.mark.skip(reason="slow: EXACTSTREET_SLOW=1 runs it (docs/testing.md)")
    for item in items:
        if item.get_closest_marker("slow") is not None:
            item.add_marker(skip)


#: claim id -> Counter of statuses, filled by the ``verdicts`` fixture during the run.
VERDICTS: dict[str, Counter] = defaultdict(Counter)
#: claim id -> one undecided reason (the first met), printed under the table.
UNDECIDED_WHY: dict[str, str] = {}
#: claim id -> Counter of the scopes of its refutations (exactstreet.claims.scope_of): a
#: refutation of the paper is counted apart from a reading's, a variant's or a degeneracy's.
REFUTED_SCOPES: dict[str, Counter] = defaultdict(Counter)
#: claim id -> the first refutation's scope detail per kind other than "paper".
SCOPE_WHY: dict[tuple[str, str], str] = {}


class UnscopedRefutation(AssertionError):
    """A refuted verdict was recorded with nothing to decide its scope from (issue 17: every
    refutation says whether it is the paper's, a reading's, a variant's or a degeneracy's)."""


class VerdictLog:
    """What a claims test hands to the table: ``record(verdict)`` with an
    :class:`exactstreet.claims.Verdict` (or a ``Decision``, whose walk gives a refutation its
    scope; ``scope`` keywords go to ``exactstreet.claims.scope_of``); returns the verdict.
    A refutation whose scope comes out ``unscoped`` raises :class:`UnscopedRefutation` before
    anything is counted."""

    def record(self, verdict, /, **scope):
        v = getattr(verdict, "verdict", verdict)
        if v.status not in ("holds", "refuted", "undecided"):
            raise ValueError(f"unknown verdict status {v.status!r}")
        if v.status == "refuted":
            from exactstreet.claims.scope import scope_of

            kind, why = scope_of(verdict, **scope)
            if kind not in ("paper", "reading", "variant", "degeneracy"):
                raise UnscopedRefutation(
                    f"refuted {v.claim!r} has no scope ({kind}: {why}); record it with its walk "
                    "(a Decision, or walk=) or street=, reading=, arrival= "
                    "(docs/semantics.md section 8)")
            REFUTED_SCOPES[v.claim][kind] += 1
            if kind != "paper":
                SCOPE_WHY.setdefault((v.claim, kind), why)
        VERDICTS[v.claim][v.status] += 1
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
             "degeneracy)", "undecided")]
    for claim in sorted(VERDICTS):
        c = VERDICTS[claim]
        sc = REFUTED_SCOPES[claim]
        rows.append((claim, str(sum(c.values())), str(c["holds"]), str(c["refuted"]),
                     str(sc["paper"]), str(sc["reading"]), str(sc["variant"]),
                     str(sc["degeneracy"]), str(c["undecided"])))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = ["  ".join(cell.ljust(w) if i == 0 else cell.rjust(w)
                     for i, (cell, w) in enumerate(zip(row, widths, strict=True)))
           for row in rows]
    out.insert(1, "  ".join("-" * w for w in widths))
    return out


def verdict_state() -> dict:
    """The verdict log as plain data (a pytest-xdist worker sends it to the controller)."""
    return {"verdicts": {c: dict(n) for c, n in VERDICTS.items()},
            "undecided_why": dict(UNDECIDED_WHY),
            "refuted_scopes": {c: dict(n) for c, n in REFUTED_SCOPES.items()},
            "scope_why": [[c, k, w] for (c, k), w in SCOPE_WHY.items()]}


def merge_verdict_state(state: dict) -> None:
    """Add a worker's :func:`verdict_state` to this process's log: counts add up, and the
    first reason met per claim (per claim and scope) is kept, in the order workers finish."""
    for claim, counts in state["verdicts"].items():
        VERDICTS[claim].update(counts)
    for claim, why in state["undecided_why"].items():
        UNDECIDED_WHY.setdefault(claim, why)
    for claim, counts in state["refuted_scopes"].items():
        REFUTED_SCOPES[claim].update(counts)
    for claim, kind, why in state["scope_why"]:
        SCOPE_WHY.setdefault((claim, kind), why)


def pytest_sessionfinish(session, exitstatus):
    # a pytest-xdist worker: the table is printed by the controller, which has no verdicts of
    # its own; hand this worker's to it (workeroutput goes back through execnet as plain data)
    output = getattr(session.config, "workeroutput", None)
    if output is not None:
        output["exactstreet_verdicts"] = verdict_state()


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    # pytest-xdist's controller, once per worker that finished: merge what it recorded
    state = getattr(node, "workeroutput", {}).get("exactstreet_verdicts")
    if state is not None:
        merge_verdict_state(state)


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if not VERDICTS:
        return
    tr = terminalreporter
    tr.section("claims verdict table")
    tr.write_line(f"hypothesis profile: {PROFILE}")
    for line in verdict_table():
        tr.write_line(line)
    for claim, why in sorted(UNDECIDED_WHY.items()):
        tr.write_line(f"undecided {claim}: {why[:200]}")
    for (claim, kind), why in sorted(SCOPE_WHY.items()):
        tr.write_line(f"refuted {claim} ({kind}): {why[:200]}")
