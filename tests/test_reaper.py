"""The ray reaper remembers a marked process's descendants through their parent (ray's agents
overwrite the environment that marks them with their process title)."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from exactstreet.search import reaper

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="reads /proc")


def test_descendants_follow_parent_pids():
    # a child that starts a grandchild: both are found from the child alone
    child = subprocess.Popen([sys.executable, "-c",
                              "import subprocess, time; subprocess.Popen(['sleep', '30']); "
                              "time.sleep(30)"])
    try:
        deadline = time.monotonic() + 10
        found: dict[int, int] = {}
        while time.monotonic() < deadline:
            found = reaper.descendants({child.pid: reaper.process_stat(child.pid)[1]})
            if len(found) >= 2:
                break
            time.sleep(0.05)
        assert child.pid in found and len(found) == 2
        reaper.reap("no-such-token", quiet=0.2, limit=5, known=found)
        assert child.wait(5) == -9
        assert all(reaper.process_stat(p) is None for p in found)
    finally:
        child.kill()
