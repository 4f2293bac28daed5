"""Ending the processes a search started for a local ray instance when the search process dies.

``ray.init()`` without an address starts a GCS server, a raylet, agents and workers.  The GCS
server and the raylet share the fate of the process that started them, but after a ``kill -9``
of the search process the dashboard and runtime-env agents stayed alive for over a minute
(they poll their raylet, then try to report to the dead GCS).  So the ray executor starts
this small watcher first, in its own session:

* every process ray starts inherits the environment variable :data:`MARK` (set to a fresh
  random token just for ``ray.init``), whoever adopts it later;
* the watcher blocks reading its standard input, a pipe whose write end only the search
  process holds; end of file (the search process died, or closed the executor) makes it send
  ``SIGKILL`` to every process carrying the token (found through ``/proc``; elsewhere through
  ``psutil`` when it is installed, else nothing is done), then it exits;
* ray's agents overwrite their environment with their process title, so while it waits the
  watcher also remembers, every half second, the marked processes' descendants (by parent
  pid and start time, through ``/proc``) and kills those too.

Run as ``python -m exactstreet.search.reaper TOKEN``; it imports only the standard library.
"""

from __future__ import annotations

import os
import select
import signal
import sys
import time

__all__ = ["MARK", "descendants", "marked_pids", "main", "process_stat", "reap"]

#: the environment variable that tags the processes of one search's ray instance
MARK = "EXACTSTREET_SEARCH_RAY"


def marked_pids(token: str) -> list[int]:
    """The live processes (other than this one) whose environment has ``MARK=token``."""
    want = f"{MARK}={token}".encode()
    me = os.getpid()
    found = []
    if os.path.isdir("/proc/self"):
        for d in os.listdir("/proc"):
            if not d.isdigit() or int(d) == me:
                continue
            try:
                with open(f"/proc/{d}/environ", "rb") as fh:
                    if want in fh.read().split(b"\0"):
                        found.append(int(d))
            except OSError:  # gone, or not ours
                continue
        return found
    try:
        import psutil
    except ImportError:
        return found
    for p in psutil.process_iter():
        try:
            if p.pid != me and p.environ().get(MARK) == token:
                found.append(p.pid)
        except (psutil.Error, OSError):
            continue
    return found


def process_stat(pid: int) -> tuple[int, int] | None:
    """``(parent pid, start time)`` of ``pid`` from ``/proc/<pid>/stat``; ``None`` if it is
    gone or a zombie (dead already, waiting for its parent to reap it)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            fields = fh.read().rsplit(b")", 1)[1].split()
        if fields[0] == b"Z":
            return None
        return int(fields[1]), int(fields[19])
    except (OSError, IndexError, ValueError):
        return None


def descendants(known: dict[int, int]) -> dict[int, int]:
    """``known`` (pid -> start time) with every live process whose parent is in it, to a fixed
    point.  Ray's agents overwrite their environment with their process title (setproctitle
    reuses that memory), so after a while :func:`marked_pids` no longer finds them: the reaper
    remembers them through their parent, the raylet, while it is alive."""
    if not os.path.isdir("/proc/self"):
        return known
    out = dict(known)
    grew = True
    while grew:
        grew = False
        for d in os.listdir("/proc"):
            if not d.isdigit() or int(d) in out:
                continue
            st = process_stat(int(d))
            if st is not None and st[0] in out:
                out[int(d)] = st[1]
                grew = True
    return out


def reap(token: str, quiet: float = 2.0, limit: float = 60.0,
         known: dict[int, int] | None = None) -> None:
    """``SIGKILL`` the marked processes, again and again 50 ms apart, until none has been seen
    for ``quiet`` seconds (a dying raylet may still start an agent: on a loaded machine one was
    seen start more than a second after the search died), or ``limit`` seconds have passed.
    ``known`` (pid -> start time, from :func:`descendants`) are killed too while they live."""
    start = last_seen = time.monotonic()
    while True:
        now = time.monotonic()
        if now - last_seen >= quiet or now - start >= limit:
            return
        pids = set(marked_pids(token))
        for pid, start_time in (known or {}).items():
            st = process_stat(pid)
            if st is not None and st[1] == start_time:  # the same process, not a reused pid
                pids.add(pid)
        if pids:
            last_seen = now
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        time.sleep(0.05)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1 or not args[0]:
        print("usage: python -m exactstreet.search.reaper TOKEN", file=sys.stderr)
        return 2
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is for the search process
    known: dict[int, int] = {}
    try:
        while True:
            # every half second, remember the marked processes and their descendants
            ready, _, _ = select.select([sys.stdin.buffer], [], [], 0.5)
            if ready and not os.read(sys.stdin.buffer.fileno(), 4096):
                break
            marked = {p: st[1] for p in marked_pids(args[0])
                      if (st := process_stat(p)) is not None}
            known = descendants({**known, **marked})
    except OSError:
        pass
    reap(args[0], known=known)
    return 0


if __name__ == "__main__":
    sys.exit(main())
