"""Where the batches run: a local process pool (default), dask.distributed, or ray.

Every executor runs the same pure function, :func:`exactstreet.search.worker.evaluate_batch`,
on the same tasks, so results are equal for the same seed and budget; only the order of
completion differs, and the search loop orders results by index.

The interface is small on purpose: ``submit(task) -> handle``, ``wait(handles, timeout) ->
done handles``, ``outcome(handle) -> ("ok", results) | ("died", why) | ("error", why)``,
``reset()`` after a worker died, ``close()``.  A worker that dies (killed, ``os._exit``, out of
memory) is ``"died"``, never a silent loss: the loop retries the batch once, alone, then
reports it.

Complexity: one round trip per batch; ``wait`` polls with a timeout so the loop can react to
signals and deadlines.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as futures_wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..errors import InputError
from .worker import evaluate_batch

__all__ = ["EXECUTORS", "DaskExecutor", "LocalExecutor", "RayExecutor", "make_executor"]

EXECUTORS = ("local", "dask", "ray")

Outcome = tuple[str, Any]


def _ignore_sigint() -> None:
    # Ctrl-C goes to the whole process group; only the parent reacts (it stops the run and
    # writes the summary), the workers are ended by it
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalExecutor:
    """A ``ProcessPoolExecutor`` of ``workers`` processes (forkserver: no inherited threads)."""

    name = "local"

    def __init__(self, workers: int, fn: Callable[[Any], Any] = evaluate_batch) -> None:
        self.workers = workers
        self.fn = fn
        self._pool: ProcessPoolExecutor | None = None

    def _get(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = multiprocessing.get_context("forkserver")
            # the fork server imports the package once; each worker is then a cheap fork
            ctx.set_forkserver_preload(["exactstreet.search.worker"])
            self._pool = ProcessPoolExecutor(self.workers, mp_context=ctx,
                                             initializer=_ignore_sigint)
        return self._pool

    def submit(self, task: Any) -> Future[Any]:
        return self._get().submit(self.fn, task)

    def wait(self, handles: list[Any], timeout: float) -> list[Any]:
        done, _ = futures_wait(handles, timeout=timeout, return_when=FIRST_COMPLETED)
        return [h for h in handles if h in done]

    def outcome(self, handle: Future[Any]) -> Outcome:
        try:
            return ("ok", handle.result())
        except BrokenProcessPool as exc:
            return ("died", f"a worker process died ({exc})")
        except Exception as exc:
            return ("error", f"{type(exc).__name__}: {exc}")

    def reset(self) -> None:
        self.close(abandon=True)

    def close(self, *, abandon: bool = False) -> None:
        pool, self._pool = self._pool, None
        if pool is None:
            return
        if abandon:
            # end only our own workers, by their pids, so an interrupted run exits at once
            procs = list(getattr(pool, "_processes", {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:
                if p.is_alive():
                    p.terminate()
            for p in procs:
                p.join(5)
        else:
            pool.shutdown(wait=True)


class DaskExecutor:
    """``dask.distributed``: a client of the scheduler at ``address``, or of a new
    ``LocalCluster(n_workers=workers, processes=True)`` closed with the executor."""

    name = "dask"

    def __init__(self, workers: int, address: str | None = None,
                 fn: Callable[[Any], Any] = evaluate_batch) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError("--executor dask needs dask.distributed: pip install "
                             "'exactstreet[dist]'", field="--executor") from None
        self.workers = workers
        self.fn = fn
        self._cluster = None
        if address is None:
            self._cluster = LocalCluster(n_workers=workers, threads_per_worker=1,
                                         processes=True, dashboard_address=None)
            address = self._cluster.scheduler_address
        try:
            self._client = Client(address, timeout=30)
        except OSError as exc:
            if self._cluster is not None:
                self._cluster.close()
            raise InputError(f"--scheduler {address}: cannot connect ({exc})",
                             field="--scheduler") from None

    def submit(self, task: Any) -> Any:
        return self._client.submit(self.fn, task, pure=False)

    def wait(self, handles: list[Any], timeout: float) -> list[Any]:
        from distributed import wait
        from distributed.client import TimeoutError as DaskTimeout

        try:
            wait(handles, timeout=timeout, return_when="FIRST_COMPLETED")
        except (TimeoutError, DaskTimeout):
            pass
        return [h for h in handles if h.done()]

    def outcome(self, handle: Any) -> Outcome:
        from distributed.scheduler import KilledWorker

        try:
            return ("ok", handle.result())
        except KilledWorker as exc:
            return ("died", f"dask worker died ({exc})")
        except Exception as exc:
            return ("error", f"{type(exc).__name__}: {exc}")

    def reset(self) -> None:
        pass  # dask replaces dead workers itself

    def close(self, *, abandon: bool = False) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


class RayExecutor:
    """ray: the running instance if ``ray.is_initialized()``, else ``ray.init(address)`` or a
    local ``ray.init(num_cpus=workers)``, shut down with the executor if it started it."""

    name = "ray"

    def __init__(self, workers: int, address: str | None = None,
                 fn: Callable[[Any], Any] = evaluate_batch) -> None:
        try:
            import ray
        except ImportError:
            raise InputError("--executor ray needs ray: pip install 'exactstreet[dist]'",
                             field="--executor") from None
        self._ray = ray
        self.workers = workers
        self._owner = not ray.is_initialized()
        if self._owner:
            try:
                if address is None:
                    ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
                else:
                    ray.init(address=address, log_to_driver=False)
            except (ConnectionError, RuntimeError) as exc:
                raise InputError(f"--scheduler {address}: cannot connect to ray ({exc})",
                                 field="--scheduler") from None
        # retries are the search loop's (once, alone), so ray must not retry on its own
        self._remote = ray.remote(max_retries=0)(fn)

    def submit(self, task: Any) -> Any:
        return self._remote.remote(task)

    def wait(self, handles: list[Any], timeout: float) -> list[Any]:
        done, _ = self._ray.wait(handles, num_returns=1, timeout=timeout)
        return [h for h in handles if h in done]

    def outcome(self, handle: Any) -> Outcome:
        from ray import exceptions as rex

        try:
            return ("ok", self._ray.get(handle))
        except (rex.WorkerCrashedError, rex.NodeDiedError) as exc:
            return ("died", f"ray worker died ({type(exc).__name__})")
        except Exception as exc:
            return ("error", f"{type(exc).__name__}: {exc}")

    def reset(self) -> None:
        pass

    def close(self, *, abandon: bool = False) -> None:
        if self._owner and self._ray.is_initialized():
            self._ray.shutdown()


def make_executor(name: str, workers: int, scheduler: str | None = None) -> Any:
    """The executor named ``name`` (``--executor``) with ``workers`` workers."""
    if name == "local":
        if scheduler is not None:
            raise InputError("--scheduler is for --executor dask or ray", field="--scheduler")
        return LocalExecutor(workers)
    if name == "dask":
        return DaskExecutor(workers, scheduler)
    if name == "ray":
        return RayExecutor(workers, scheduler)
    raise InputError(f"unknown executor {name!r}; known: {', '.join(EXECUTORS)}",
                     field="--executor")
