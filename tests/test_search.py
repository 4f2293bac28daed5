"""The counterexample search: a deterministic stream, exact minimisation, canonical forms, a
checkpoint that survives kills and full disks, and worker deaths that are retried then
reported (exactstreet.search)."""

import errno
import json
import os
import shutil
from dataclasses import replace

import pytest
from profiles import full_or

from exactstreet.checker import check
from exactstreet.claims import WalkParams
from exactstreet.errors import InputError
from exactstreet.numbers.rational import Q
from exactstreet.registry import decide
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


def test_a_repeated_key_in_a_journal_line_is_refused_naming_it(tmp_path):
    _street_check_run(tmp_path, budget=2)
    j = tmp_path / "journal.jsonl"
    lines = j.read_text().splitlines()
    # a lax reader keeps the last "indices" ([0], matching the results) without a word
    lines[1] = '{"indices": [7], ' + lines[1][1:]
    j.write_text("\n".join(lines) + "\n")
    with pytest.raises(CheckpointError, match=r"journal.jsonl: line 2: indices: the key "
                                              r"'indices' appears twice"):
        RunStore(tmp_path).load()


def test_the_run_directory_is_made_one_level_and_its_parent_must_exist(tmp_path):
    with pytest.raises(InputError, match=r"--out .*missing/o: the directory .*missing does "
                                         r"not exist"):
        _street_check_run(tmp_path / "missing" / "o", budget=1)
    assert not (tmp_path / "missing").exists()  # nothing grown
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match=r"--out .*f: is not a directory"):
        _street_check_run(tmp_path / "f", budget=1)
    s = _street_check_run(tmp_path / "o", budget=1)
    assert s.evaluated == 1 and (tmp_path / "o" / "counterexamples").is_dir()


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_files_are_written_with_the_umask(tmp_path, cx_result, umask):
    old = os.umask(umask)
    try:
        st = RunStore(tmp_path / "o")
        st.create({"claim": "det-ratio-9", "seed": 0})
        written = st.record([CX_INDEX], [cx_result])
    finally:
        os.umask(old)
    cx = tmp_path / "o" / "counterexamples"
    assert len(written) == 1 and len(list(cx.iterdir())) == 2
    for p in [tmp_path / "o" / "journal.jsonl", *cx.iterdir()]:
        assert os.stat(p).st_mode & 0o777 == 0o666 & ~umask, p
    for d in (tmp_path / "o", cx):
        assert os.stat(d).st_mode & 0o777 == 0o777 & ~umask, d
    assert not [p for p in cx.iterdir() if p.name.endswith(".tmp")]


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


def test_a_task_submitted_to_a_broken_pool_is_reported_died():
    # the race the scheduling loop can meet: a worker dies, then the next task is submitted
    # before the loop has seen the death; submit must not raise (CI saw BrokenProcessPool)
    ex = LocalExecutor(1, fn=crash_on_index_1)
    try:
        first = ex.submit(Task("street-check", 1, (1,)))
        ex.wait([first], 60)
        assert ex.outcome(first)[0] == "died"
        later = ex.submit(Task("street-check", 1, (2,)))
        assert ex.outcome(later)[0] == "died"
    finally:
        ex.close(abandon=True)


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


_CX_CFG = SearchConfig("det-ratio-9", seed=0, budget=CX_INDEX + 1, **FAST)


@pytest.fixture(scope="module")
def finished_cx_run(tmp_path_factory):
    """A finished search that wrote one counterexample (run once a module; each test damages a
    copy of its directory)."""
    out = tmp_path_factory.mktemp("cx-run")
    s = run_search(_CX_CFG, InlineExecutor(), out)
    assert s.written == 1 and s.refuted >= 1
    return out


@pytest.mark.parametrize("damage", ["delete instance", "delete certificate", "garble instance",
                                    "repeat a key in the certificate"])
def test_missing_counterexample_file_is_withdrawn_and_written_again(tmp_path, finished_cx_run,
                                                                    damage):
    cfg = _CX_CFG
    tmp_path = tmp_path / "run"
    shutil.copytree(finished_cx_run, tmp_path)
    cx = tmp_path / "counterexamples"
    files = {p.name: p.read_bytes() for p in cx.iterdir()}
    inst = next(n for n in files if not n.endswith(".cert.json"))
    victim = cx / (inst if "certificate" not in damage else inst[:-5] + ".cert.json")
    if damage.startswith("delete"):
        victim.unlink()
    elif damage.startswith("repeat"):
        # valid JSON to a lax reader, which would keep the second value without a word
        victim.write_text('{"format": "not-a-certificate",' + victim.read_text()[1:])
    else:
        victim.write_text('{"vertices": [')
    st = RunStore(tmp_path)
    st.load()
    assert len(st.kept) == 1  # load only finds the fault; repair withdraws the candidate
    notes = st.repair()
    assert len(notes) == 1 and victim.name in notes[0] and f"candidate {CX_INDEX}" in notes[0]
    if damage.startswith("repeat"):
        assert "the key 'format' appears twice" in notes[0], notes[0]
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


# -- the corrected claims: objectives, families, guided search ------------------------------

from exactstreet.numbers.algebraic import sign  # noqa: E402
from exactstreet.search.candidates import climb, rng_for  # noqa: E402
from exactstreet.search.families import FAMILIES, t_tower_vertices  # noqa: E402
from exactstreet.search.objectives import (  # noqa: E402
    OBJECTIVES,
    SEARCH_CLAIMS,
    better,
    check_search_claim,
)
from exactstreet.search.worker import certificate_dict  # noqa: E402

CORRECTED = ("det-ratio-9-additive", "det-ratio-9-min-scale")


def _t_funnel(a, b=10, h="1/100", arm_l=1, arm_r=1, H=1):
    """The claims suite's T-funnel (tests/claims/funnels.py): t behind the near corner at
    distance about ``a`` on the left, the far corner ``b`` away.  ``_t_funnel("1/20",
    arm_l="1/20")`` is the committed det-ratio-9 counterexample
    (proofs/instances/det-ratio-9-t-funnel-small.json)."""
    a, b, h, al, ar, H = (Q(v) for v in (a, b, h, arm_l, arm_r, H))
    V = ((Q(0), -h), (b, -h), (b, Q(0)), (b + ar, Q(0)), (b + ar, H), (-a - al, H),
         (-a - al, Q(0)), (-a, Q(0)), (-a, -h))
    return StreetInstance(V, 0, 6, "t-funnel").street()


def test_the_corrected_claims_are_search_claims():
    for c in CORRECTED:
        assert c in SEARCH_CLAIMS and check_search_claim(c) == c
    with pytest.raises(CheckpointError.__mro__[1], match="unknown claim.*det-ratio-9-additive"):
        check_search_claim("det-ratio-9-addditive")


def test_min_scale_is_vacuous_on_a_second_stage_funnel_below_a_quarter_unit():
    # the committed det-ratio-9 counterexample's shape: the funnel ends in its second stage
    # having come only 1/20 toward t (M < u/4), exempt from Corollary D', so the ratio 20.8
    # says nothing against the minimum-scale form
    small = _t_funnel("1/20", arm_l="1/20")
    p = WalkParams()
    d = OBJECTIVES["det-ratio-9-min-scale"].decide(small, p)
    assert decide(small, "det-ratio-9", p).verdict.status == "refuted"
    assert d.verdict.status == "holds" and d.verdict.figures["applies"] == "no", d.verdict.detail
    m = OBJECTIVES["det-ratio-9-min-scale"].margin(d, p)
    assert m[0] == 0 and sign(m[1]) < 0  # 4M/u - 1 < 0
    assert d.verdict.figures["exempt"] == "1: second-stage-shallow"
    # the corner a unit away: M = 1 >= u/4, the statement applies, the ratio is compared
    # with 9
    deep = _t_funnel(1)
    d = OBJECTIVES["det-ratio-9-min-scale"].decide(deep, p)
    assert d.verdict.figures["applies"] == "yes" and d.verdict.status == "holds"
    assert OBJECTIVES["det-ratio-9-min-scale"].margin(d, p)[0] == 1
    assert better(OBJECTIVES["det-ratio-9-min-scale"].margin(d, p), m)


def test_margins_agree_with_the_verdicts():
    """A positive margin exactly when the decider refutes (for the claims with a margin)."""
    p = WalkParams()
    street = _t_funnel("1/20", arm_l="1/20")
    for claim, obj in OBJECTIVES.items():
        d = obj.decide(street, p)
        m = obj.margin(d, p)
        assert (m[0] == 1 and sign(m[1]) > 0) == (d.verdict.status == "refuted"), claim
    for i in range(4):
        for claim in CORRECTED:
            c = draw_candidate(claim, 3, i)
            d = OBJECTIVES[claim].decide(build_street(c.instance), c.params)
            m = OBJECTIVES[claim].margin(d, c.params)
            assert m is not None
            assert (m[0] == 1 and sign(m[1]) > 0) == (d.verdict.status == "refuted")


def test_the_additive_margin_is_the_additive_bound():
    street = _t_funnel("1/20", arm_l="1/20")
    p = WalkParams(unit=Q(2))
    d = OBJECTIVES["det-ratio-9-additive"].decide(street, p)
    w, F = d.walk, int(d.verdict.figures["funnels"])
    m = OBJECTIVES["det-ratio-9-additive"].margin(d, p)
    # margin = (path - 2uF) / shortest - 9, so margin * shortest = path - (9 shortest + 2uF)
    assert sign(m[1] * w.shortest_length - (w.length - 9 * w.shortest_length - 4 * F)) == 0


def test_corrected_claims_draw_the_staircase_and_tower_families():
    origins = {draw_candidate("det-ratio-9-additive", 0, i).origin for i in range(40)}
    assert {"staircase", "t-tower"} <= origins
    for i in range(12):
        c = draw_candidate("det-ratio-9-min-scale", 5, i)
        assert build_street(c.instance) is not None
        assert (c.origin in FAMILIES) == bool(c.genes)
        assert c == draw_candidate("det-ratio-9-min-scale", 5, i)
    # det-ratio-9's stream is the one it always was (no parametric family in it)
    assert all(not draw_candidate("det-ratio-9", 0, i).genes for i in range(10))


def test_tower_family_builds_the_benchmark_towers():
    V, s, t = t_tower_vertices(2, stem=8, arm=8)
    inst = StreetInstance(tuple(V), s, t, "t-tower")
    assert build_street(inst) is not None and V[s] == (0, 0)
    assert FAMILIES["t-tower"].build((("k", 2), ("stem", Q(8)), ("arm", Q(8)))) == (V, s, t)


def test_the_climb_never_lowers_the_margin_and_moves_the_genes():
    claim = "det-ratio-9-additive"
    c = next(draw_candidate(claim, 0, i) for i in range(40)
             if draw_candidate(claim, 0, i).origin == "staircase")
    decide_it = OBJECTIVES[claim].decide
    d0 = decide_it(build_street(c.instance), c.params)
    best, d1, n = climb(claim, c, d0, rng_for(0, 0, "climb"),
                        steps=full_or(3, 6))  # ~1.4 s a step
    assert n >= 1
    m0, m1 = (OBJECTIVES[claim].margin(x, y.params) for x, y in ((d0, c), (d1, best)))
    assert not better(m0, m1)  # the best is never worse than the start
    if best != c:
        assert better(m1, m0) and best.genes  # a move is kept only when strictly better


def test_certificate_of_a_corrected_claim_is_the_checked_det_ratio_9_walk(cx_result):
    inst = instance_from_json(cx_result["counterexample"]["instance"])
    from exactstreet.search.candidates import params_from_json

    params = params_from_json(cx_result["counterexample"]["params"])
    street = inst.street()
    d = OBJECTIVES["det-ratio-9-min-scale"].decide(street, params)
    cert = certificate_dict(street, "det-ratio-9-min-scale", params, d)
    result = check(json.loads(json.dumps(cert)))
    assert result.valid, result.failing_step
    assert ("det-ratio-9", "refuted") in [tuple(v) for v in result.verdicts]
    assert cert["extra"]["corrected_claim"] == "det-ratio-9-min-scale"
    assert "not re-derived by the checker" in cert["extra"]["checked"]


def test_the_climb_starts_only_from_a_promising_candidate():
    from exactstreet.search.objectives import CLIMB_FROM, margin, promising

    assert promising((1, Q(-6))) and not promising((1, Q(-7))) and not promising(None)
    assert promising((0, Q(-1, 2))) and not promising((0, Q(-3, 4)))
    seen = set()
    for i in range(17):  # det-ratio-9, seed 0: corridors (ratio near 1); 16 a spike funnel at 8.5
        c = draw_candidate("det-ratio-9", 0, i)
        d = decide(build_street(c.instance), "det-ratio-9", c.params)
        m = margin("det-ratio-9", d, c.params)
        if d.verdict.status == "refuted" or m is None:
            continue
        r = evaluate_batch(Task("det-ratio-9", 0, (i,), climb_steps=3, minimise_budget=5))[0]
        climbed = r["evaluations"] > 1
        assert climbed == (sign(m[1] - CLIMB_FROM[1]) >= 0), (i, r["figures"])
        seen.add(climbed)
    assert seen == {True, False}  # both cases met


def test_the_restart_staircase_family_holds_the_dossiers_counterexample():
    """proofs/claims/det-ratio-9.md, "The restart variant": the family the corrected claims'
    stream draws builds the committed counterexample from its genes, and candidate 14 of seed 0
    (a draw of that family at unit 1, the first refutation the measured runs found) refutes
    the additive form under restart."""
    from pathlib import Path

    from exactstreet.search.families import CORRECTED_WEIGHTS

    assert CORRECTED_WEIGHTS["restart-staircase"] > 0
    genes = (("steps", 6), ("tread", Q(3)), ("rise", Q(1, 2)), ("shrink", Q(10)),
             ("mouth_x", Q(-4)), ("mouth_y", Q(2)), ("low", True), ("pocket", Q(1)),
             ("height", Q(5)), ("side", "right"))
    V, s, t = FAMILIES["restart-staircase"].build(genes)
    root = Path(__file__).resolve().parents[1] / "proofs" / "instances"
    committed = instance_from_json(json.loads(
        (root / "det-ratio-9-additive-staircase-restart.json").read_text()))
    assert tuple(V) == committed.vertices and (s, t) == (committed.s, committed.t)
    c = draw_candidate("det-ratio-9-additive", 0, 14)
    assert c.origin == "restart-staircase" and c.params.arrival == "restart"
    d = OBJECTIVES["det-ratio-9-additive"].decide(build_street(c.instance), c.params)
    assert d.verdict.status == "refuted", d.verdict.detail
