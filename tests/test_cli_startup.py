"""Start-up: a command imports what it needs when it runs (issue 16).

``exactstreet --version`` and ``check`` on a small street must not load the heavy packages
(hypothesis is a test tool; dask and ray serve ``search``; sympy the algebraic numbers of the
walk; python-flint the algebraic numbers' balls, which a check on rational input never needs;
matplotlib the plots).  Checked from ``sys.modules`` in a fresh interpreter, never by a
timing (``benchmarks/bench_startup.py`` carries the figures).
"""

import json
import subprocess
import sys

import pytest

HEAVY = ("hypothesis", "dask", "ray", "sympy", "matplotlib", "flint")

_PROBE = """
import json, sys
from exactstreet.cli import main
code = main(sys.argv[1:])
heavy = [m for m in {heavy!r} if m in sys.modules]
print(json.dumps({{"code": code, "heavy": heavy}}), file=sys.stderr)
"""


def _loaded(*argv, heavy=HEAVY):
    proc = subprocess.run([sys.executable, "-c", _PROBE.format(heavy=heavy), *argv],
                          capture_output=True, text=True, check=False, timeout=120)
    last = proc.stderr.strip().splitlines()[-1]
    return json.loads(last)


@pytest.mark.parametrize("argv", [("--version",), ("check", "funnel"),
                                  ("check", "l-turn", "--json")])
def test_light_commands_load_no_heavy_package(argv):
    got = _loaded(*argv)
    assert got["code"] == 0
    assert got["heavy"] == [], f"exactstreet {' '.join(argv)} imported {got['heavy']}"


def test_the_probe_sees_a_heavy_import():
    # the same probe must see what a command does load (the walk: numpy for its certified
    # filters, flint for the balls of its algebraic positions), or the test above is blind
    got = _loaded("walk", "l-turn", heavy=(*HEAVY, "numpy"))
    assert got["code"] == 0 and sorted(got["heavy"]) == ["flint", "numpy"]


def test_help_still_lists_every_command(capsys):
    from exactstreet.cli import COMMANDS, main

    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in COMMANDS)
