"""Run mutmut's generated checker mutants against a chosen, small test subset, one forked child
per mutant (docs/certificates.md, "Mutation testing", fourth run).

mutmut 3.10 runs, for each mutant, every test its stats run saw reach the function; for the
checker that is nearly the whole checker suite, and on a loaded 2-core machine a surviving
mutant cost two to three minutes.  This runner uses what mutmut generated (``mutants/``, after a
``mutmut run`` has created it) and mutmut's own mutant switch
(``mutmut.mutation.trampoline.set_mutant_under_test``), with a test subset named in
``MUT_TESTS``: the parent runs the subset once with no mutant (it must pass), then forks a
child per mutant that switches the mutant on and runs ``pytest -x -q`` on the subset.  Exit 1
is killed, 0 survived, a child past the wall limit is killed and recorded as a timeout.

Usage, from ``mutants/``::

    MUT_TESTS="tests/a.py tests/b.py" nice -n 19 python ../.ci/mutant_runner.py OUT.jsonl \\
        LIMIT_S 'exactstreet.checker.walk.x_build_path__*' ...

One JSON line per mutant is appended to OUT.jsonl (``mutant``, ``result``, ``s``); mutants
already in it are skipped, so a stopped run resumes.  Patterns run in the order given.
"""

import contextlib
import fnmatch
import io
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.getcwd())

import pytest  # noqa: E402
from mutmut.mutation.trampoline import set_mutant_under_test  # noqa: E402

MODULES = ("certificate", "walk", "numbers", "geometry", "fields", "expectation")


def main() -> None:
    out, limit, patterns = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    args = ["-x", "-q", "-n", "0", "-p", "no:cacheprovider", "-p", "no:randomly",
            *os.environ.get("MUT_ARGS", "").split(), *os.environ["MUT_TESTS"].split()]
    names = []
    for mod in MODULES:
        src = open(f"exactstreet/checker/{mod}.py", encoding="utf-8").read()
        names += [f"exactstreet.checker.{mod}.{m[1]}"
                  for m in re.finditer(r"^\s*def (x\S*?__mutmut_\d+)\(", src, re.M)]
    done = set()
    if os.path.exists(out):
        with open(out, encoding="utf-8") as fh:
            done = {json.loads(line)["mutant"] for line in fh}
    todo = [n for p in patterns for n in names if fnmatch.fnmatchcase(n, p) and n not in done]
    todo = list(dict.fromkeys(todo))
    print(len(todo), "mutants to run", flush=True)
    set_mutant_under_test("")
    with contextlib.redirect_stdout(io.StringIO()) as buf:
        code = pytest.main(args)
    if code != 0:
        print(buf.getvalue()[-3000:])
        sys.exit("the test subset fails with no mutant")
    with open(out, "a", encoding="utf-8") as fh:
        for name in todo:
            t0 = time.time()
            pid = os.fork()
            if pid == 0:
                null = os.open(os.devnull, os.O_WRONLY)
                os.dup2(null, 1)
                os.dup2(null, 2)
                set_mutant_under_test(name)
                try:
                    os._exit(int(pytest.main(args)))
                except BaseException:
                    os._exit(99)
            while True:
                got, status = os.waitpid(pid, os.WNOHANG)
                if got:
                    c = os.waitstatus_to_exitcode(status)
                    result = {0: "survived", 1: "killed"}.get(c, f"error{c}")
                    break
                if time.time() - t0 > limit:
                    os.kill(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
                    result = "timeout"
                    break
                time.sleep(0.05)
            fh.write(json.dumps({"mutant": name, "result": result,
                                 "s": round(time.time() - t0, 2)}) + "\n")
            fh.flush()
            print(result, name, round(time.time() - t0, 1), flush=True)


if __name__ == "__main__":
    main()
