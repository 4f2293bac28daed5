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
import os
import signal
import subprocess
import sys
import threading
import uuid
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as futures_wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.connection import Connection
from typing import Any

from ..errors import InputError
from .worker import evaluate_batch

__all__ = ["EXECUTORS", "DaskExecutor", "LocalExecutor", "RayExecutor", "die_with_parent",
           "make_executor", "set_parent_death_signal"]

EXECUTORS = ("local", "dask", "ray")

Outcome = tuple[str, Any]

#: the exit status of a worker that ended itself because the search process died
EXIT_PARENT_DIED = 70


PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def set_parent_death_signal(sig: int = signal.SIGKILL) -> bool:
    """Linux: have the kernel send ``sig`` to this process when its parent dies (``prctl
    PR_SET_PDEATHSIG``).  Returns False where that is not available."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(alive: Connection) -> None:
    # the search process holds the only write end of this pipe: end of file means it died,
    # however (kill -9 included), and whether or not it has been reaped yet
    try:
        while True:
            alive.recv_bytes()
    except (EOFError, OSError):
        pass
    os._exit(EXIT_PARENT_DIED)


def die_with_parent(alive: Connection | None) -> None:
    """The initializer of every local worker.

    * Ctrl-C goes to the whole process group; only the search process reacts (it stops the run
      and writes the summary), the workers are ended by it: they ignore SIGINT.
    * The workers must not outlive the search process (a ``kill -9`` of it left them, the fork
      server and the resource tracker running for minutes: the workers hold the fork server's
      and the tracker's pipes open, and wait forever for tasks).  A forkserver worker's parent
      is the fork server, not the search process, so ``PR_SET_PDEATHSIG`` alone would only
      tie it to the fork server; the tie to the search process is a daemon thread reading a
      pipe whose write end only the search process holds (portable; immediate at its death,
      unlike polling a pid, which a zombie parent still answers).  Once the workers are gone
      the fork server and the tracker see end of file on their pipes and exit by themselves.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    set_parent_death_signal()
    if alive is not None:
        threading.Thread(target=_watch_parent, args=(alive,), daemon=True,
                         name="exactstreet-parent-watch").start()


class LocalExecutor:
    """A ``ProcessPoolExecutor`` of ``workers`` processes (forkserver: no inherited threads)."""

    name = "local"

    def __init__(self, workers: int, fn: Callable[[Any], Any] = evaluate_batch) -> None:
        self.workers = workers
        self.fn = fn
        self._pool: ProcessPoolExecutor | None = None
        self._alive: Connection | None = None  # the write end the workers watch

    def _get(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = multiprocessing.get_context("forkserver")
            # the fork server imports the package once; each worker is then a cheap fork
            ctx.set_forkserver_preload(["exactstreet.search.worker"])
            # os.pipe is not inheritable and the fork server is exec'd, so the write end stays
            # in this process alone; each worker gets a copy of the read end when it starts
            watch, self._alive = ctx.Pipe(duplex=False)
            self._pool = ProcessPoolExecutor(self.workers, mp_context=ctx,
                                             initializer=die_with_parent, initargs=(watch,))
        return self._pool

    def submit(self, task: Any) -> Future[Any]:
        try:
            return self._get().submit(self.fn, task)
        except BrokenProcessPool as exc:
            # a worker died after the loop's last wait and before this submit (the loop hands
            # out work as workers free up): the task is reported died, like those in flight,
            # and the loop retries it alone on a new pool
            died: Future[Any] = Future()
            died.set_exception(exc)
            return died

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
        alive, self._alive = self._alive, None
        if pool is None:
            return
        try:
            self._shutdown(pool, abandon)
        finally:
            if alive is not None:
                alive.close()  # any worker still there ends itself

    @staticmethod
    def _shutdown(pool: ProcessPoolExecutor, abandon: bool) -> None:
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
        self._reaper: subprocess.Popen[bytes] | None = None
        if self._owner:
            try:
                if address is None:
                    self._init_local(workers)
                else:
                    ray.init(address=address, log_to_driver=False)
            except (ConnectionError, RuntimeError) as exc:
                self._end_reaper()
                raise InputError(f"--scheduler {address}: cannot connect to ray ({exc})",
                                 field="--scheduler") from None
        # retries are the search loop's (once, alone), so ray must not retry on its own
        self._remote = ray.remote(max_retries=0)(fn)

    def _init_local(self, workers: int) -> None:
        """A local ray whose every process ends with this one (:mod:`.reaper`)."""
        from . import reaper

        token = uuid.uuid4().hex
        env = {k: v for k, v in os.environ.items() if k != reaper.MARK}
        self._reaper = subprocess.Popen([sys.executable, "-I", reaper.__file__, token],
                                        stdin=subprocess.PIPE, env=env,
                                        start_new_session=True)
        old = os.environ.get(reaper.MARK)
        os.environ[reaper.MARK] = token  # inherited by every process ray starts
        try:
            self._ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        finally:
            if old is None:
                del os.environ[reaper.MARK]
            else:
                os.environ[reaper.MARK] = old

    def _end_reaper(self) -> None:
        proc, self._reaper = self._reaper, None
        if proc is not None and proc.stdin is not None:
            proc.stdin.close()  # what our death would do: it ends what is left, then itself
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()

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
        try:
            if self._owner and self._ray.is_initialized():
                self._ray.shutdown()
        finally:
            self._end_reaper()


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
