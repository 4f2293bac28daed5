#!/usr/bin/env python3
"""The deep run of the world's state machine (issue 4): ``tests/test_world.py::WalkMachine``
for N examples, in parallel processes, *recording* every invariant violation instead of stopping
at the first, so a long run reports how often each check fails and keeps every failing walk.

Usage: python3 tests/deep_world.py N OUT_DIR [--jobs J]

Each process writes ``OUT_DIR/stats-K.json`` (the machine's ``STATS`` counters, rewritten
atomically every 30 s and at the end) and appends one JSON line per violation to
``OUT_DIR/violations-K.jsonl`` (the street's exact vertices, s, t, the commands walked, the
invariant and its message), so an interrupted run loses nothing it found.  A walk with a
violation is checked no further (its later state would only repeat it).  ``summarise`` adds
the files up.  Not collected by pytest (no ``test_`` prefix): it runs the same invariants as
the suite, with hypothesis's generation phase only (no shrinking: a recorded walk is replayed
by hand) and random seeds.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import sys
import threading
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

INVARIANTS = ("tree_matches_a_fresh_reading", "every_change_is_explained",
              "events_match_their_lines", "primitive_flags_mean_seen_pockets")


def _instance(world) -> dict:  # type: ignore[no-untyped-def]
    street = world.street
    return {"vertices": [[str(x), str(y)] for x, y in street.polygon.vertices],
            "s": street.s, "t": street.t,
            "commands": [repr(r.command) for r in world.trace]}


def _machine(out: str, k: int):  # type: ignore[no-untyped-def]
    import test_world as W
    from hypothesis.stateful import invariant

    def guarded(name):  # type: ignore[no-untyped-def]
        inner = getattr(W.WalkMachine, name)

        @invariant()
        def check(self):  # type: ignore[no-untyped-def]
            try:
                inner(self)
            except Exception as e:  # noqa: BLE001 - every failure is recorded, none hidden
                W.STATS[f"violation:{name}"] += 1
                rec = {"invariant": name, "error": type(e).__name__,
                       "message": str(e)[:2000], **_instance(self.world)}
                with open(os.path.join(out, f"violations-{k}.jsonl"), "a") as f:
                    f.write(json.dumps(rec) + "\n")
                    f.flush()
                    os.fsync(f.fileno())
                self.skip = True
        check.__name__ = name
        return check

    move = W.WalkMachine.move

    def recorded_move(self, pick, length):  # type: ignore[no-untyped-def]
        try:
            move(self, pick, length)
        except Exception as e:  # noqa: BLE001 - a crash of the world is a finding too
            W.STATS["violation:move-raised"] += 1
            rec = {"invariant": "move", "error": type(e).__name__,
                   "message": "".join(traceback.format_exception_only(type(e), e))[-2000:],
                   **_instance(self.world)}
            with open(os.path.join(out, f"violations-{k}.jsonl"), "a") as f:
                f.write(json.dumps(rec) + "\n")
            self.skip = self.done = True

    from hypothesis import strategies as st
    from hypothesis.stateful import rule

    body = {name: guarded(name) for name in INVARIANTS}
    body["move"] = rule(pick=st.integers(0, 50),
                        length=st.sampled_from([None, 1, 2, 3, __import__("fractions").Fraction(
                            1, 2)]))(recorded_move)
    return W, type("DeepWalkMachine", (W.WalkMachine,), body)


def _dump(W, path: str, t0: float, final: bool, err: str | None = None) -> None:  # type: ignore[no-untyped-def]
    d = dict(W.STATS)
    d["seconds"] = round(time.time() - t0)
    d["final"] = final
    if err:
        d["error"] = err
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(d, f, indent=1, sort_keys=True)
    os.replace(tmp, path)


def run(n: int, out: str, k: int) -> None:
    from hypothesis import Phase, settings
    from hypothesis.stateful import run_state_machine_as_test

    W, machine = _machine(out, k)
    path = os.path.join(out, f"stats-{k}.json")
    t0 = time.time()

    def loop() -> None:
        while True:
            time.sleep(30)
            _dump(W, path, t0, False)

    threading.Thread(target=loop, daemon=True).start()
    try:
        run_state_machine_as_test(machine, settings=settings(
            max_examples=n, stateful_step_count=8, deadline=None, phases=[Phase.generate],
            database=None, derandomize=False))
        _dump(W, path, t0, True)
    except BaseException as e:  # noqa: BLE001 - the end of the run is recorded either way
        _dump(W, path, t0, True, "".join(traceback.format_exception_only(type(e), e))[-3000:])
        raise


def summarise(out: str) -> dict:
    total: dict = {}
    for name in sorted(os.listdir(out)):
        if name.startswith("stats-") and name.endswith(".json"):
            with open(os.path.join(out, name)) as f:
                for key, v in json.load(f).items():
                    if isinstance(v, bool) or not isinstance(v, int | float):
                        continue
                    total[key] = max(total.get(key, 0), v) if key == "seconds" else (
                        total.get(key, 0) + v)
    return total


def main(argv: list[str]) -> int:
    n, out = int(argv[0]), argv[1]
    jobs = int(argv[argv.index("--jobs") + 1]) if "--jobs" in argv else 1
    os.makedirs(out, exist_ok=True)
    per = -(-n // jobs)
    procs = [multiprocessing.Process(target=run, args=(per, out, k)) for k in range(jobs)]
    for p in procs:
        p.start()
    for p in procs:
        p.join()
    print(json.dumps(summarise(out), indent=1, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
