"""The three executors give the same results for the same seed and budget: a real local dask
cluster (2 worker processes) and a local ray instance (2 CPUs), each started once."""

import json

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
