"""The counterexample search: a deterministic stream, exact minimisation, canonical forms, a
checkpoint that survives kills and full disks, and worker deaths that are retried then
reported (exactstreet.search)."""

import errno
import json
import os
from dataclasses import replace

import pytest

from exactstreet.checker import check
from exactstreet.claims import WalkParams, decide
from exactstreet.rational import Q
from exactstreet.search import (
    CheckpointError,
    Disk,
    LocalExecutor,
    RunStore,
    SearchConfig,
    StoreError,
    Task,
    evaluate_batch,
    run_search,
)
from exactstreet.search.candidates import build_street, draw_candidate
from exactstreet.search.minimise import canonical_key
from exactstreet.testing import StreetInstance, instance_from_json

#: seed 0, candidate 2 of det-ratio-9 is a spike funnel that refutes the claim (found by the
#: search itself; the tests below re-decide it exactly rather than trusting this note)
CX_INDEX = 2
FAST = {"climb_steps": 3, "minimise_budget": 25}


@pytest.fixture(scope="module")
def cx_result():
    return evaluate_batch(Task("det-ratio-9", 0, (CX_INDEX,), **FAST))[0]


def test_stream_is_a_function_of_seed_and_index():
    for i in range(4):
        a, b = draw_candidate("det-ratio-9", 7, i), draw_candidate("det-ratio-9", 7, i)
        assert a == b
        assert build_street(a.instance) is not None
    assert draw_candidate("det-ratio-9", 7, 0) != draw_candidate("det-ratio-9", 8, 0)


def test_counterexample_is_minimised_exact_and_certified(cx_result):
    r = cx_result
    assert r["status"] == "refuted"
    cx = r["counterexample"]
    found = instance_from_json(cx["found"]["instance"])
    inst = instance_from_json(cx["instance"])
    assert inst.n <= found.n
    assert all(Q(x).denominator == 1 and Q(y).denominator == 1 for x, y in inst.vertices)
    # re-decided from the written JSON: still refuted, exactly
    from exactstreet.search.candidates import params_from_json

    params = params_from_json(cx["params"])
    d = decide(inst.street(), "det-ratio-9", params)
    assert d.verdict.status == "refuted"
    result = check(json.loads(json.dumps(cx["certificate"])))
    assert result.valid, result.failing_step
    assert ("det-ratio-9", "refuted") in [tuple(v) for v in result.verdicts]


def test_same_task_same_result(cx_result):
    again = evaluate_batch(Task("det-ratio-9", 0, (CX_INDEX,), **FAST))[0]
    assert again == cx_result


def test_canonical_key_ignores_presentation():
    inst = StreetInstance(((Q(0), Q(0)), (Q(10), Q(0)), (Q(10), Q(4)), (Q(-2), Q(4)),
                           (Q(-2), Q(1))), 0, 3, "t")
    p = WalkParams(unit=Q(2))
    k = canonical_key("det-ratio-9", inst, p)
    V = inst.vertices
    shifted = StreetInstance(V[2:] + V[:2], 3, 1, "t")  # rotated list, same s and t
    moved = StreetInstance(tuple((x + 5, y - 3) for x, y in V), 0, 3, "t")
    rev = StreetInstance((V[0], *V[:0:-1]), 0, 2, "t")  # clockwise input
    scaled = StreetInstance(tuple((3 * x, 3 * y) for x, y in V), 0, 3, "t")
    assert canonical_key("det-ratio-9", shifted, p) == k
    assert canonical_key("det-ratio-9", moved, p) == k
    assert canonical_key("det-ratio-9", rev, p) == k
    assert canonical_key("det-ratio-9", scaled, replace(p, unit=Q(6))) == k
    assert canonical_key("det-ratio-9", inst, replace(p, unit=Q(3))) != k


def _street_check_run(tmp_path, budget=4, **kw):
    cfg = SearchConfig("street-check", seed=1, budget=budget)
    return run_search(cfg, LocalExecutor(2), tmp_path, **kw)


def test_run_and_resume_skip_done(tmp_path):
    s = _street_check_run(tmp_path, budget=3)
    assert (s.evaluated, s.ending) == (3, "complete")
    assert s.holds + s.refuted + s.undecided == 3
    s2 = _street_check_run(tmp_path, budget=5, resume=True)
    assert s2.evaluated == 5
    lines = (tmp_path / "journal.jsonl").read_text().splitlines()
    done = [i for ln in lines[1:] for i in json.loads(ln)["indices"]]
    assert sorted(done) == [0, 1, 2, 3, 4]  # 0-2 were not evaluated twice
    with pytest.raises(Exception, match="already ran here"):
        _street_check_run(tmp_path)


def test_resume_with_other_seed_is_refused(tmp_path):
    _street_check_run(tmp_path, budget=1)
    cfg = SearchConfig("street-check", seed=2, budget=2)
    with pytest.raises(CheckpointError.__mro__[1], match="seed"):
        run_search(cfg, LocalExecutor(1), tmp_path, resume=True)


def test_truncated_last_line_is_tolerated_and_reported(tmp_path):
    _street_check_run(tmp_path, budget=2)
    j = tmp_path / "journal.jsonl"
    j.write_text(j.read_text() + '{"type": "batch", "indi')  # a kill in mid-write
    st = RunStore(tmp_path)
    st.load()
    assert sorted(st.done) == [0, 1]
    assert st.truncated and "line 4" in st.truncated
    s = _street_check_run(tmp_path, budget=3, resume=True)
    assert s.evaluated == 3 and any("cut short" in n for n in s.notes)


def test_corrupt_journal_names_file_and_line(tmp_path):
    _street_check_run(tmp_path, budget=2)
    j = tmp_path / "journal.jsonl"
    lines = j.read_text().splitlines()
    lines[1] = "garbage"
    j.write_text("\n".join(lines) + "\n")
    with pytest.raises(CheckpointError, match=r"journal.jsonl: line 2 is not JSON"):
        RunStore(tmp_path).load()


class _FullDisk(Disk):
    """Accepts ``ok`` writes of counterexample files, then fails as a full disk would."""

    def __init__(self, ok: int) -> None:
        self.ok = ok

    def write_atomic(self, path, text):
        if self.ok <= 0:
            raise OSError(errno.ENOSPC, "No space left on device")
        self.ok -= 1
        super().write_atomic(path, text)


def test_full_disk_is_a_clear_error_and_keeps_what_was_written(tmp_path, cx_result):
    st = RunStore(tmp_path, disk=_FullDisk(ok=2))
    st.create({"claim": "det-ratio-9", "seed": 0})
    st.record([CX_INDEX], [cx_result])  # instance + certificate: the two writes allowed
    kept = sorted(os.listdir(tmp_path / "counterexamples"))
    other = json.loads(json.dumps(cx_result))
    other["index"] = 9
    other["counterexample"]["key"] = "f" * 64
    with pytest.raises(StoreError, match="disk is full"):
        st.record([9], [other])
    assert sorted(os.listdir(tmp_path / "counterexamples")) == kept  # nothing half-written
    again = RunStore(tmp_path)
    again.load()
    assert list(again.done) == [CX_INDEX] and len(again.kept) == 1


def test_full_disk_ends_the_run_incomplete(tmp_path):
    class NoJournal(Disk):
        calls = 0

        def append_line(self, path, line):
            NoJournal.calls += 1
            if NoJournal.calls > 2:  # the header and one batch get through
                raise OSError(errno.ENOSPC, "No space left on device")
            super().append_line(path, line)

    s = run_search(SearchConfig("street-check", seed=1, budget=6), LocalExecutor(1), tmp_path,
                   store=RunStore(tmp_path, disk=NoJournal()))
    assert s.ending == "incomplete" and "ENOSPC" in s.error
    assert s.evaluated == 1


def crash_on_index_1(task):
    """A test-only worker: candidate 1 kills its process, the others are evaluated."""
    if 1 in task.indices:
        os._exit(3)
    return evaluate_batch(task)


def test_worker_death_is_retried_alone_then_reported(tmp_path):
    cfg = SearchConfig("street-check", seed=1, budget=4)
    s = run_search(cfg, LocalExecutor(2, fn=crash_on_index_1), tmp_path)
    assert s.ending == "incomplete"
    assert s.failed == 1 and s.evaluated == 3
    st = RunStore(tmp_path)
    st.load()
    assert sorted(st.done) == [0, 2, 3] and list(st.failed) == [1]
    assert "died" in st.failed[1] and "twice" in st.failed[1]
    # resume with a healthy worker completes the run
    s2 = run_search(cfg, LocalExecutor(2), tmp_path, resume=True)
    assert s2.ending == "complete" and s2.evaluated == 4 and s2.failed == 0


class InlineExecutor:
    """Runs each batch at once in this process (the loop's executor interface, no pool): for
    the checkpoint tests, whose subject is the journal, not the workers."""

    name = "inline"
    workers = 1

    def __init__(self):
        self.results = {}

    def submit(self, task):
        h = len(self.results)
        self.results[h] = evaluate_batch(task)
        return h

    def wait(self, handles, timeout):
        return list(handles)

    def outcome(self, handle):
        return ("ok", self.results.pop(handle))

    def reset(self):
        pass

    def close(self, *, abandon=False):
        pass


def _journal_rows(out):
    return [json.loads(ln) for ln in (out / "journal.jsonl").read_text().splitlines()]


def _cut_last_line(journal, keep_fraction=0.5):
    """What a kill in the middle of ``write`` leaves: the last line loses its second half and
    its newline."""
    raw = journal.read_bytes()
    start = raw.rfind(b"\n", 0, len(raw) - 1) + 1
    journal.write_bytes(raw[:start + int((len(raw) - 1 - start) * keep_fraction)])


def test_cut_journal_resumes_any_number_of_times(tmp_path):
    def run(budget, resume):
        return run_search(SearchConfig("street-check", seed=1, budget=budget), InlineExecutor(),
                          tmp_path, resume=resume)

    j = tmp_path / "journal.jsonl"
    run(2, False)
    for budget in (3, 4, 5):
        cut = len(j.read_text().splitlines())
        _cut_last_line(j, keep_fraction=0.5 if budget == 3 else 0.9)  # killed mid-line
        s = run(budget, True)
        assert s.ending == "complete" and s.evaluated == budget
        assert any(f"line {cut} was cut short" in n and "partial record" in n
                   and "dropped" in n for n in s.notes)
        rows = _journal_rows(tmp_path)  # every line is JSON: nothing appended onto a tail
        done = sorted(i for r in rows[1:] for i in r["indices"])
        assert done == list(range(budget))  # the cut candidate was run again, once
    s = run(5, True)  # a clean journal: nothing to repair, nothing to run
    assert s.evaluated == 5 and not s.notes and len(_journal_rows(tmp_path)) == 6


def test_cut_journal_is_not_appended_to_before_repair(tmp_path):
    run_search(SearchConfig("street-check", seed=1, budget=2), InlineExecutor(), tmp_path)
    j = tmp_path / "journal.jsonl"
    _cut_last_line(j)
    before = j.read_bytes()
    st = RunStore(tmp_path)
    st.load()
    with pytest.raises(StoreError, match="partial line"):
        st.record_failed([7], "test")
    assert j.read_bytes() == before  # load and the refused append wrote nothing
    assert st.repair() and not j.read_bytes().endswith(b"}") and j.read_bytes() in before
    st.record_failed([7], "test")
    assert _journal_rows(tmp_path)[-1]["type"] == "failed"


def test_resume_with_other_settings_leaves_a_cut_journal_alone(tmp_path):
    run_search(SearchConfig("street-check", seed=1, budget=2), InlineExecutor(), tmp_path)
    j = tmp_path / "journal.jsonl"
    _cut_last_line(j)
    before = j.read_bytes()
    with pytest.raises(CheckpointError.__mro__[1], match="seed"):
        run_search(SearchConfig("street-check", seed=2, budget=2), InlineExecutor(), tmp_path,
                   resume=True)
    assert j.read_bytes() == before


@pytest.mark.parametrize("where", ["another line", "same line"])
def test_candidate_recorded_twice_is_refused_naming_both_lines(tmp_path, where):
    run_search(SearchConfig("street-check", seed=1, budget=3), InlineExecutor(), tmp_path)
    j = tmp_path / "journal.jsonl"
    lines = j.read_text().splitlines()
    if where == "another line":
        lines.append(lines[1])  # candidate 0's batch line, repeated at the end
        match = r"journal.jsonl: line 5 records candidate 0 again \(first on line 2\)"
    else:
        row = json.loads(lines[2])
        row["indices"] *= 2
        row["results"] *= 2
        lines[2] = json.dumps(row)
        match = r"journal.jsonl: line 3 records candidate 1 twice"
    j.write_text("\n".join(lines) + "\n")
    with pytest.raises(CheckpointError, match=match):
        RunStore(tmp_path).load()
    with pytest.raises(CheckpointError, match=match):
        run_search(SearchConfig("street-check", seed=1, budget=4), InlineExecutor(), tmp_path,
                   resume=True)
    assert len(j.read_text().splitlines()) == len(lines)  # refused: nothing appended


def test_results_not_matching_their_indices_are_refused(tmp_path):
    run_search(SearchConfig("street-check", seed=1, budget=2), InlineExecutor(), tmp_path)
    j = tmp_path / "journal.jsonl"
    lines = j.read_text().splitlines()
    row = json.loads(lines[2])
    row["indices"] = [5]
    lines[2] = json.dumps(row)
    j.write_text("\n".join(lines) + "\n")
    with pytest.raises(CheckpointError, match=r"line 3: malformed batch entry.*line names \[5\]"):
        RunStore(tmp_path).load()


@pytest.mark.parametrize("damage", ["delete instance", "delete certificate", "garble instance"])
def test_missing_counterexample_file_is_withdrawn_and_written_again(tmp_path, damage):
    cfg = SearchConfig("det-ratio-9", seed=0, budget=CX_INDEX + 1, **FAST)
    s = run_search(cfg, InlineExecutor(), tmp_path)
    assert s.written == 1 and s.refuted >= 1
    cx = tmp_path / "counterexamples"
    files = {p.name: p.read_bytes() for p in cx.iterdir()}
    inst = next(n for n in files if not n.endswith(".cert.json"))
    victim = cx / (inst if damage != "delete certificate" else inst[:-5] + ".cert.json")
    if damage.startswith("delete"):
        victim.unlink()
    else:
        victim.write_text('{"vertices": [')
    st = RunStore(tmp_path)
    st.load()
    assert len(st.kept) == 1  # load only finds the fault; repair withdraws the candidate
    notes = st.repair()
    assert len(notes) == 1 and victim.name in notes[0] and f"candidate {CX_INDEX}" in notes[0]
    assert not st.kept and CX_INDEX not in st.done
    # the summary does not count the lost file before it is written again; the resume does
    # write it again, the same bytes (a result is a function of seed and index)
    s2 = run_search(cfg, InlineExecutor(), tmp_path, resume=True)
    assert s2.written == 1 and s2.evaluated == CX_INDEX + 1
    assert {p.name: p.read_bytes() for p in cx.iterdir()} == files
    rows = _journal_rows(tmp_path)
    assert [r["type"] for r in rows].count("void") == 1
    again = RunStore(tmp_path)
    again.load()
    assert again.repair() == [] and len(again.kept) == 1 and CX_INDEX in again.done
