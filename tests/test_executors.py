"""The three executors give the same results for the same seed and budget: a real local dask
cluster (2 worker processes) and a local ray instance (2 CPUs), each started once; and a
``kill -9`` of the search leaves no process behind."""

import json
import os
import signal
import subprocess
import sys
import time
import uuid

import pytest

from exactstreet.search import DaskExecutor, LocalExecutor, RayExecutor, SearchConfig, run_search

CFG = SearchConfig("det-ratio-9", seed=0, budget=3, climb_steps=3, minimise_budget=20)


def _results(out):
    lines = (out / "journal.jsonl").read_text().splitlines()
    rows = [r for ln in lines[1:] for r in json.loads(ln)["results"]]
    return sorted(rows, key=lambda r: r["index"])


def _files(out):
    return {p.name: p.read_text() for p in sorted((out / "counterexamples").iterdir())}


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    s = run_search(CFG, LocalExecutor(2), out)
    assert s.ending == "complete" and s.evaluated == 3
    return out


@pytest.fixture(scope="module")
def dask_address():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def ray_instance():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_local_found_a_counterexample(local):
    assert any(r["status"] == "refuted" for r in _results(local))
    assert _files(local)


def test_dask_equals_local(local, dask_address, tmp_path):
    s = run_search(CFG, DaskExecutor(2, dask_address), tmp_path)
    assert s.ending == "complete"
    assert _results(tmp_path) == _results(local)
    assert _files(tmp_path) == _files(local)


@pytest.mark.slow  # starting ray costs ~20 s of two cores; dask covers the distributed path
def test_ray_equals_local(local, ray_instance, tmp_path):
    s = run_search(CFG, RayExecutor(2), tmp_path)
    assert s.ending == "complete"
    assert _results(tmp_path) == _results(local)
    assert _files(tmp_path) == _files(local)


def _marked(mark):
    """The live processes whose environment carries ``mark`` (a search process and everything
    it started, however deep and whoever adopted it since; a zombie has no environment)."""
    found = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/environ", "rb") as fh:
                env = fh.read().split(b"\0")
        except OSError:
            continue
        if f"EXACTSTREET_KILL_TEST={mark}".encode() in env:
            found.append(int(d))
    return found


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="finds the children through /proc")
@pytest.mark.parametrize("executor", [
    "local", "dask",
    # starting ray costs ~18 s of two cores; the same clean-up path is checked with dask
    pytest.param("ray", marks=pytest.mark.slow)])
def test_kill_9_of_the_search_leaves_no_process(tmp_path, executor):
    if executor != "local":
        pytest.importorskip({"dask": "distributed", "ray": "ray"}[executor])
    mark = uuid.uuid4().hex
    journal = tmp_path / "o" / "journal.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-c", "import sys; from exactstreet.cli import main; sys.exit(main())",
         "search", "--claim", "det-ratio-9", "--time", "300", "--workers", "2",
         "--executor", executor, "--out", str(tmp_path / "o")],
        env={**os.environ, "EXACTSTREET_KILL_TEST": mark},
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # running: the first results are on disk (the workers exist), and for the local pool
        # the search process, the resource tracker, the fork server and two workers are there
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None and not (
                journal.exists() and len(journal.read_text().splitlines()) >= 2
                and (executor != "local" or len(_marked(mark)) >= 5)):
            time.sleep(0.1)
        before = _marked(mark)
        assert proc.poll() is None and len(before) >= 3, f"the search did not start: {before}"
        proc.kill()
        proc.wait(10)
        deadline = time.monotonic() + 10
        while _marked(mark) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = _marked(mark)
        assert not left, (f"alive 10 s after kill -9 of the search ({len(before)} processes "
                          f"before): {[open(f'/proc/{p}/cmdline').read()[:80] for p in left]}")
    finally:
        proc.kill()
        for pid in _marked(mark):  # never leave them behind, even when the test fails
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="finds the worker through /proc")
def test_a_worker_ends_itself_when_the_search_process_dies():
    # the mechanism alone, in this process's own pool: closing the write end is what the
    # search process's death does
    ex = LocalExecutor(1, fn=time.sleep)
    fut = ex.submit(60)
    pids = list(ex._pool._processes)
    assert len(pids) == 1 and not fut.done()
    ex._alive.close()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _is_alive(pids[0]):
        time.sleep(0.05)
    assert not _is_alive(pids[0])
    ex.close(abandon=True)


def _is_alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False
