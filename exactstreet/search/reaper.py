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
  ``psutil`` when it is installed, else nothing is done), then it exits.

Run as ``python -m exactstreet.search.reaper TOKEN``; it imports only the standard library.
"""

from __future__ import annotations

import os
import signal
import sys
import time

__all__ = ["MARK", "marked_pids", "main"]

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


def reap(token: str, rounds: int = 20) -> None:
    """``SIGKILL`` the marked processes until none is left (a dying raylet may still start
    one), at most ``rounds`` times 50 ms apart."""
    for _ in range(rounds):
        pids = marked_pids(token)
        if not pids:
            return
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
    try:
        while sys.stdin.buffer.read(4096):
            pass
    except OSError:
        pass
    reap(args[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
