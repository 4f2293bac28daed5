"""The per-candidate budget and the scheduling of the search (issue 18, item 6).

A candidate that runs past ``candidate_budget`` CPU seconds is recorded ``undecided: budget``
(the budget and the candidate named), counted, kept by ``--resume`` and evaluated again by
``--resume --retry-budgeted`` with a larger budget; the results for a seed and a candidate
count do not depend on the number of workers; a budgeted candidate leaves no process and no
thread behind, and a refutation is never thrown away for time.

The slow candidate is planted: :func:`spin_on_index_1` is a test-only worker whose candidate
1 burns CPU for :data:`SPIN` seconds before its real evaluation (so without a working budget
it ends ``holds`` and the tests fail, after ``SPIN`` seconds, not never).
"""

import json
import os
import sys
import threading
import time

import pytest
from profiles import full_or

from exactstreet.cli import main
from exactstreet.search import LocalExecutor, RunStore, SearchConfig, run_search
from exactstreet.search import worker as W
from exactstreet.search.worker import CandidateBudgetExceeded, Task, evaluate_batch

SPIN = 20.0  # CPU seconds the planted slow candidate burns (far above every budget below)
BUDGET = 0.5


def _spin(seconds):
    end = time.thread_time() + seconds
    x = 0
    while time.thread_time() < end:
        x += 1
    return x


def spin_on_index_1(task):
    """A test-only worker: candidate 1 burns ``SPIN`` CPU seconds first, the rest as usual."""
    real = W._evaluate_into

    def slow(t, i, out):
        if i == 1:
            out["origin"] = "planted-spin"
            _spin(SPIN)
        return real(t, i, out)

    W._evaluate_into = slow
    try:
        return evaluate_batch(task)
    finally:
        W._evaluate_into = real


class PidsExecutor(LocalExecutor):
    """The local pool, noting its worker pids before it is shut down."""

    def __init__(self, workers, fn=evaluate_batch):
        super().__init__(workers, fn=fn)
        self.pids = set()

    def close(self, *, abandon=False):
        if self._pool is not None:
            self.pids |= set(getattr(self._pool, "_processes", {}))
        super().close(abandon=abandon)


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _journal(out):
    return [json.loads(ln) for ln in (out / "journal.jsonl").read_text().splitlines()]


def _results(out):
    st = RunStore(out)
    st.load()
    return dict(sorted(st.done.items()))


CFG = SearchConfig("street-check", seed=1, budget=4, candidate_budget=BUDGET)


def test_a_candidate_over_budget_is_recorded_undecided_budget(tmp_path):
    ex = PidsExecutor(2, fn=spin_on_index_1)
    s = run_search(CFG, ex, tmp_path)
    assert s.ending == "complete" and s.evaluated == 4
    assert s.budgeted == 1 and s.undecided >= 1
    r = _results(tmp_path)[1]
    assert r["status"] == "undecided" and r["budget"] == "0.5"
    assert r["origin"] == "planted-spin"
    assert r["detail"].startswith("undecided: budget: candidate 1 of seed 1 used more than "
                                  "0.5 s of CPU time")
    assert [1] in s.undecided_reasons.values()
    assert _journal(tmp_path)[0]["candidate_budget"] == BUDGET
    # the others are what they are without a budget
    plain = tmp_path / "plain"
    run_search(SearchConfig("street-check", seed=1, budget=4), LocalExecutor(1), plain)
    got, want = _results(tmp_path), _results(plain)
    assert {i: got[i] for i in (0, 2, 3)} == {i: want[i] for i in (0, 2, 3)}
    # no worker outlives the run
    assert ex.pids and not [p for p in ex.pids if _alive(p)]


def test_resume_keeps_budgeted_candidates_and_retry_evaluates_them_again(tmp_path):
    run_search(CFG, LocalExecutor(2, fn=spin_on_index_1), tmp_path)
    lines = len(_journal(tmp_path))
    # a plain resume keeps it: nothing to do
    s = run_search(CFG, LocalExecutor(1, fn=spin_on_index_1), tmp_path, resume=True)
    assert s.evaluated == 4 and s.budgeted == 1 and len(_journal(tmp_path)) == lines
    # a retry under a budget that is not larger keeps it too, and says so
    s = run_search(CFG, LocalExecutor(1, fn=spin_on_index_1), tmp_path, resume=True,
                   retry_budgeted=True)
    assert s.budgeted == 1 and any("kept" in n for n in s.notes)
    assert len(_journal(tmp_path)) == lines
    # a larger budget: withdrawn (a void line) and evaluated again, now decided
    bigger = SearchConfig("street-check", seed=1, budget=4, candidate_budget=SPIN * 10)
    s = run_search(bigger, LocalExecutor(1), tmp_path, resume=True, retry_budgeted=True)
    assert s.ending == "complete" and s.evaluated == 4 and s.budgeted == 0
    assert any("evaluated again (candidates 1)" in n for n in s.notes)
    kinds = [e["type"] for e in _journal(tmp_path)]
    assert kinds.count("void") == 1
    r = _results(tmp_path)[1]  # the journal still loads: no duplicate
    assert r["status"] in ("holds", "refuted") and "budget" not in r


def test_the_results_do_not_depend_on_the_number_of_workers(tmp_path):
    cfg = SearchConfig("det-ratio-9", seed=0, budget=5, climb_steps=3, minimise_budget=20,
                       candidate_budget=1.5)
    got = {}
    for k in full_or((1, 3), (1, 2, 3)):  # ~1.5 s of spinning each
        run_search(cfg, LocalExecutor(k, fn=spin_on_index_1), tmp_path / str(k))
        got[k] = (_results(tmp_path / str(k)),
                  {p.name: p.read_text()
                   for p in sorted((tmp_path / str(k) / "counterexamples").iterdir())})
    assert got[1][0][1]["budget"] == "1.5"  # the planted one, budgeted with any worker count
    assert all(g == got[1] for g in got.values())
    assert sorted(got[1][0]) == list(range(5))


def test_dask_applies_the_budget_as_the_local_pool_does(tmp_path):
    distributed = pytest.importorskip("distributed")
    from exactstreet.search import DaskExecutor

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        s = run_search(CFG, DaskExecutor(2, cluster.scheduler_address, fn=spin_on_index_1),
                       tmp_path / "dask")
    assert s.ending == "complete" and s.budgeted == 1
    run_search(CFG, LocalExecutor(2, fn=spin_on_index_1), tmp_path / "local")
    got = _results(tmp_path / "dask")
    assert W.is_budgeted(got[1]) and got == _results(tmp_path / "local")


def test_the_watchdog_never_leaks_its_exception(monkeypatch):
    # tiny budgets that fire at every moment of the evaluation and of leaving it: the
    # exception surfaces inside the guarded block or not at all
    # (a short switch interval lets the watchdog thread run at many more points)
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    fired = 0
    try:
        for k in range(200):
            try:
                with W._Watchdog(1e-3 * (k % 7 + 1)):
                    _spin(1e-3 * (k % 11))
            except CandidateBudgetExceeded:
                fired += 1
            _spin(5e-3)  # an exception withdrawn too late would surface here: the test fails
    finally:
        sys.setswitchinterval(old)
    assert 0 < fired < 200
    assert not [t for t in threading.enumerate() if t.name == "exactstreet-candidate-budget"]


def test_a_refutation_is_kept_however_long_minimising_takes(monkeypatch):
    real = W.minimise

    def slow_minimise(*a, **kw):
        _spin(1.0)  # past the budget below: the watchdog must be disarmed by now
        return real(*a, **kw)

    monkeypatch.setattr(W, "minimise", slow_minimise)
    # candidate 2 of det-ratio-9 seed 0 is a refuted spike funnel (tests/test_search.py)
    task = Task("det-ratio-9", 0, (2,), climb_steps=0, minimise_budget=5, candidate_budget=0.6)
    (r,) = evaluate_batch(task)
    assert r["status"] == "refuted" and "counterexample" in r


def test_a_budgeted_candidate_leaves_the_next_one_of_its_batch_alone(monkeypatch):
    real = W._evaluate_into

    def slow(t, i, out):
        if i == 1:
            _spin(SPIN)
        return real(t, i, out)

    monkeypatch.setattr(W, "_evaluate_into", slow)
    task = Task("street-check", 1, (1, 2), candidate_budget=0.3)
    r1, r2 = evaluate_batch(task)
    assert W.is_budgeted(r1) and not W.is_budgeted(r2)
    monkeypatch.setattr(W, "_evaluate_into", real)
    assert r2 == evaluate_batch(Task("street-check", 1, (2,)))[0]


@pytest.mark.parametrize("argv, needle", [
    (["--candidate-budget", "0"], "--candidate-budget"),
    (["--candidate-budget", "-1"], "--candidate-budget"),
    (["--candidate-budget", "soon"], "--candidate-budget"),
    (["--retry-budgeted"], "--retry-budgeted goes with --resume"),
])
def test_bad_budget_options_are_usage_errors(tmp_path, capsys, argv, needle):
    rc = main(["search", "--claim", "street-check", "--budget", "1",
               "--out", str(tmp_path / "o"), *argv])
    assert rc == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_cli_reports_budgeted_candidates(tmp_path, capsys):
    out = str(tmp_path / "o")
    rc = main(["search", "--claim", "street-check", "--seed", "1", "--budget", "2",
               "--candidate-budget", "none", "--out", out, "--json"])
    assert rc in (0, 1, 3)
    assert json.loads(capsys.readouterr().out)["budgeted"] == 0
    assert _journal(tmp_path / "o")[0]["candidate_budget"] is None
    assert os.path.exists(out)


def test_cli_counts_budgeted_candidates_and_retries_them(tmp_path, capsys, monkeypatch):
    import exactstreet.cli.search as cli_search

    monkeypatch.setattr(cli_search, "make_executor",
                        lambda name, k, sched: LocalExecutor(k, fn=spin_on_index_1))
    out = str(tmp_path / "o")
    argv = ["search", "--claim", "street-check", "--seed", "1", "--budget", "2", "--out", out]
    assert main([*argv, "--candidate-budget", "0.3"]) == 3  # undecided (exit table)
    cap = capsys.readouterr()
    assert "1 candidate undecided: budget" in cap.out
    assert ("exactstreet: undecided: candidate 1: undecided: budget: candidate 1 of seed 1"
            in cap.err)
    monkeypatch.setattr(cli_search, "make_executor", lambda name, k, sched: LocalExecutor(k))
    assert main([*argv, "--resume", "--retry-budgeted", "--candidate-budget", "none",
                 "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["budgeted"] == 0 and got["evaluated"] == 2
    assert any("evaluated again (candidates 1)" in n for n in got["notes"])


@pytest.mark.slow  # starting ray costs ~20 s of two cores; dask covers the distributed path
def test_ray_applies_the_budget_as_the_local_pool_does(tmp_path):
    ray = pytest.importorskip("ray")
    from exactstreet.search import RayExecutor

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONPATH": os.pathsep.join(sys.path)}})
    try:
        s = run_search(CFG, RayExecutor(2, fn=spin_on_index_1), tmp_path / "ray")
    finally:
        ray.shutdown()
    assert s.ending == "complete" and s.budgeted == 1
    run_search(CFG, LocalExecutor(2, fn=spin_on_index_1), tmp_path / "local")
    got = _results(tmp_path / "ray")
    assert W.is_budgeted(got[1]) and got == _results(tmp_path / "local")
