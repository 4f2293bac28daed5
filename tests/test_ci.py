"""The CI lock (``.ci/constraints.txt``) and ``.ci/run``: the lock pins, exactly, every package
the test extra needs, and the runner uses it and fails a run that checked nothing
(docs/testing.md).  Static checks: the suite itself must pass without the lock."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([A-Za-z0-9.+!_-]+)$")


def _name(req: str) -> str:
    # PEP 503 normalisation of a requirement's project name (extras and versions dropped)
    bare = re.split(r"[\[<>=!~; ]", req, maxsplit=1)[0]
    return re.sub(r"[-_.]+", "-", bare).lower()


def _lock() -> dict[str, str]:
    pins = {}
    for k, line in enumerate((ROOT / ".ci" / "constraints.txt").read_text().splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        m = PIN.match(line)
        assert m, f".ci/constraints.txt line {k} is not 'name==version': {line!r}"
        assert _name(m[1]) not in pins, f".ci/constraints.txt line {k}: {m[1]} pinned twice"
        pins[_name(m[1])] = m[2]
    return pins


def test_lock_pins_every_requirement_of_the_test_extra():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    needed = {_name(r) for r in project["dependencies"] + project["optional-dependencies"]["test"]}
    pins = _lock()
    assert not needed - set(pins), f"not in .ci/constraints.txt: {sorted(needed - set(pins))}"
    assert "exactstreet" not in pins  # the package itself is installed from the checkout


def test_ci_run_installs_from_the_lock_and_fails_on_no_tests():
    run = (ROOT / ".ci" / "run").read_text()
    assert "pip install -q -c .ci/constraints.txt -e '.[test]'" in run
    assert "python3 -m pytest" in run
    # pytest's 5 ("no tests collected") must leave .ci/run non-zero
    assert re.search(r'status=\$\?', run) and re.search(r'exit "\$status"', run)
    assert "set -euo pipefail" in run
