"""Long runs of ``expected_ratio`` (docs/expect.md section 9): checkpoint and resume, the time
limit, parallel boxes, and the journal's exact round trip of boxes, cuts and pieces.

Fast: ``t-funnel`` (16 boxes after the sweep, under 2 s per run) at a tolerance that makes the
refinement phase run (9 refinements at ``tol = 1e-11``, ``max_pieces = 40``).
"""

import json
import time
from fractions import Fraction

import pytest

from exactstreet.errors import InputError
from exactstreet.expectation import Box, Cut, Piece, expected_ratio
from exactstreet.expectation.boxes import curve_points
from exactstreet.expectation.enclosures import real_to_json
from exactstreet.expectation.runs import _box_to_journal, _piece_to_journal
from exactstreet.numbers.algebraic import exact_root, param, sqrt
from exactstreet.numbers.rational import Q
from exactstreet.streets import examples
from exactstreet.streets.formats import parse_json

TOL = Fraction(1, 10**11)
OPTS = {"tol": TOL, "max_pieces": 40}


def _street(name):
    return parse_json(examples.load(name)).street()


@pytest.fixture(scope="module")
def tfunnel():
    return _street("t-funnel")


@pytest.fixture(scope="module")
def full(tfunnel):
    e = expected_ratio(tfunnel, **OPTS)
    # the run must exercise the sweep and the refinement phase, or the tests below prove little
    assert e.stats["refinements"] > 0 and e.walks > 20
    return e


def _pieces(e):
    return [json.dumps(_piece_to_journal(p), sort_keys=True) for p in e.pieces]


def _interrupt_after(k):
    def hook(evaluated, pieces):
        if evaluated == k:
            raise KeyboardInterrupt
    return hook


@pytest.mark.parametrize("k", [5, 20])  # in the sweep (17 boxes), inside a refinement
def test_interrupt_then_resume_gives_the_same_pieces(tmp_path, tfunnel, full, k):
    cp = tmp_path / "run.json"
    with pytest.raises(KeyboardInterrupt, match="checkpoint"):
        expected_ratio(tfunnel, **OPTS, checkpoint=cp, progress=_interrupt_after(k))
    # nothing half-written: the checkpoint under its final name, no temporary file
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]
    saved = json.loads(cp.read_text())
    assert saved["stats"]["walks"] >= k and saved["pending"]
    assert (saved["refining"] is None) == (k < 17)  # a refinement in progress is kept as such
    e = expected_ratio(tfunnel, **OPTS, checkpoint=cp)
    assert (e.lo, e.hi) == (full.lo, full.hi)
    assert _pieces(e) == _pieces(full)
    assert e.walks < full.walks and e.stats["resumed_pieces"] > 0
    # the same work in all: the resumed run walks exactly what the interrupted one had not
    assert e.stats["earlier_walks"] + e.walks == full.walks
    # the drawing data survives the journal (floats, drawing only)
    assert curve_points(e) == curve_points(full)
    # a finished checkpoint: nothing left to walk
    again = expected_ratio(tfunnel, **OPTS, checkpoint=cp)
    assert again.walks == 0 and (again.lo, again.hi) == (full.lo, full.hi)
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]


def test_checkpoint_of_another_street_or_options_is_refused(tmp_path, tfunnel):
    cp = tmp_path / "run.json"
    expected_ratio(tfunnel, tol=Fraction(1, 100), checkpoint=cp)
    before = cp.read_text()
    for street, opts, field in ((_street("lopsided-funnel"), {}, "street"),
                                (tfunnel, {"unit": 2}, "unit"),
                                (tfunnel, {"max_moves": 300}, "max_moves"),
                                (tfunnel, {"fork_width": Q(1, 1 << 20)}, "fork_width"),
                                (tfunnel, {"reading": "scan"}, "reading")):
        with pytest.raises(InputError) as info:
            expected_ratio(street, tol=Fraction(1, 100), checkpoint=cp, **opts)
        assert info.value.field == field and field.split("_")[0] in str(info.value)
    assert cp.read_text() == before  # a foreign checkpoint is never overwritten
    # tol is not part of the identity: a narrower tol resumes and refines further
    e = expected_ratio(tfunnel, tol=Fraction(1, 10**9), checkpoint=cp)
    assert e.stats["resumed_pieces"] == 16 and e.hi - e.lo <= Fraction(1, 10**9)


@pytest.fixture(scope="module")
def tfunnel_checkpoint(tmp_path_factory, tfunnel):
    """The text of a finished checkpoint of ``tfunnel`` at tol 1/100 (written once a module: each
    damage below is applied to a fresh copy)."""
    cp = tmp_path_factory.mktemp("checkpoint") / "run.json"
    expected_ratio(tfunnel, tol=Fraction(1, 100), checkpoint=cp)
    return cp.read_text()


@pytest.mark.parametrize("damage, field", [
    (lambda text: text[: len(text) // 2], "checkpoint"),           # cut short: not JSON
    (lambda text: "[]", "format"),
    (lambda text: _drop(text, "pieces"), "pieces"),
    (lambda text: _drop(text, "identity"), "identity"),
    (lambda text: text.replace('"lo":', '"low":', 1), "lo"),
    (lambda text: text.replace('"m":[["', '"m":[["x', 1), "m"),
    (lambda text: text.replace('"version":1', '"version":99'), "version"),
    # a repeated key: the reader must not pick one of the two values silently
    (lambda text: text.replace('"version":1', '"version":1,"version":1', 1), "checkpoint"),
])
def test_corrupt_checkpoint_is_an_input_error_naming_the_key(tmp_path, tfunnel, tfunnel_checkpoint,
                                                           damage, field):
    cp = tmp_path / "run.json"
    cp.write_text(damage(tfunnel_checkpoint))
    with pytest.raises(InputError) as info:
        expected_ratio(tfunnel, tol=Fraction(1, 100), checkpoint=cp)
    assert info.value.field == field


def _drop(text, key):
    obj = json.loads(text)
    del obj[key]
    return json.dumps(obj)


def test_time_limit_zero_is_an_honest_unbounded_enclosure(tmp_path, tfunnel, full):
    cp = tmp_path / "run.json"
    e = expected_ratio(tfunnel, **OPTS, deadline_seconds=0, checkpoint=cp)
    assert e.walks == 0 and e.hi is None and e.lo == 1 <= full.lo
    assert [p.kind for p in e.pieces] == ["undecided"]
    assert e.pieces[0].detail == "not evaluated: time limit"
    assert e.stats["time_limit"] == 1 and "time limit" in e.undecided
    v = e.verdict()
    assert v.status == "undecided" and v.figures["unbounded_mass"] == "1"
    assert "holds_unless_sup_ratio_above" in v.figures
    # the checkpoint keeps the box pending (not as an unbounded piece): a resume continues
    saved = json.loads(cp.read_text())
    assert saved["pieces"] == [] and len(saved["pending"]) == 1
    done = expected_ratio(tfunnel, **OPTS, checkpoint=cp)
    assert (done.lo, done.hi) == (full.lo, full.hi) and _pieces(done) == _pieces(full)


def test_time_limit_in_the_sweep_reports_the_unevaluated_mass(tmp_path, tfunnel, full):
    # each evaluation is made to last 0.1 s more: the 0.5 s limit falls inside the sweep
    cp = tmp_path / "run.json"
    e = expected_ratio(tfunnel, **OPTS, deadline_seconds=0.5, checkpoint=cp,
                       progress=lambda n, k: time.sleep(0.1))
    # lo: the evaluated pieces plus the unevaluated boxes' probability (R >= 1), rounded down
    assert e.hi is None and Q(99, 100) < e.lo <= full.lo
    n = e.stats["time_limit_boxes"]
    assert n > 0 and sum(p.detail == "not evaluated: time limit" for p in e.pieces) == n
    assert e.verdict().status == "undecided"
    # the pieces tile the probability space: the unevaluated ones carry what is missing
    assert len(json.loads(cp.read_text())["pending"]) >= n
    done = expected_ratio(tfunnel, **OPTS, checkpoint=cp)
    assert (done.lo, done.hi) == (full.lo, full.hi)


def test_time_limit_in_the_refinement_keeps_a_bounded_enclosure(tfunnel, full):
    # the sweep finishes, then the limit stops the refinement: the piece being refined stands
    # for its unfinished halves, so the enclosure stays bounded (and proved)
    slow = {"n": 0}

    def hook(n, k):
        slow["n"] = n
        if n >= 17:
            time.sleep(0.3)

    start = time.perf_counter()
    probe = expected_ratio(tfunnel, tol=Fraction(1, 100))  # the sweep alone, to time it
    sweep = time.perf_counter() - start
    e = expected_ratio(tfunnel, **OPTS, deadline_seconds=sweep + 0.5, progress=hook)
    if slow["n"] < 17:
        pytest.skip("the machine is too loaded for the sweep to finish within the limit")
    assert e.stats.get("time_limit") == 1 and e.hi is not None
    assert e.lo <= full.hi and full.lo <= e.hi  # both proved: they overlap
    assert probe.lo <= e.lo and e.hi <= probe.hi  # and it is at least as narrow as the sweep


def test_bad_options(tfunnel):
    with pytest.raises(InputError) as info:
        expected_ratio(tfunnel, jobs=0)
    assert info.value.field == "jobs"
    with pytest.raises(InputError) as info:
        expected_ratio(tfunnel, deadline_seconds=-1)
    assert info.value.field == "deadline_seconds"


def test_two_jobs_give_the_same_subdivision(tmp_path, tfunnel, full):
    e = expected_ratio(tfunnel, **OPTS, jobs=2)
    assert (e.lo, e.hi) == (full.lo, full.hi) and _pieces(e) == _pieces(full)
    # the counters are summed from the workers (the results used)
    assert {k: e.stats[k] for k in full.stats} == full.stats
    # interrupted with a pool: the workers end, the checkpoint is whole, a resume with one job
    # finishes the same subdivision
    cp = tmp_path / "run.json"
    with pytest.raises(KeyboardInterrupt):
        expected_ratio(tfunnel, **OPTS, jobs=2, checkpoint=cp, progress=_interrupt_after(8))
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]
    done = expected_ratio(tfunnel, **OPTS, checkpoint=cp)
    assert _pieces(done) == _pieces(full)


# -- the journal's forms -------------------------------------------------------------------


def test_cut_with_an_exact_root_round_trips_exactly():
    m = param("m", 1, 2)
    mu = exact_root(5 * m - sqrt(26), m, 1, 2)
    assert mu == sqrt(26) / 5
    alpha, beta = Q(10198, 10000), Q(10199, 10000)
    box = Box((0, 1), (Q(1), Q(3, 2)), (Q(2), Q(2)), Cut(0, -1, alpha, beta, mu, "5 m - r", -1))
    text = json.dumps(_box_to_journal(box))
    back = Box.from_json(json.loads(text))
    assert (back.coins, back.lo, back.hi) == (box.coins, box.lo, box.hi)
    c = back.cut
    assert (c.k, c.s, c.alpha, c.beta, c.pivot, c.pivot_sign) == (0, -1, alpha, beta, "5 m - r", -1)
    assert c.mu == mu  # exact equality, decided
    assert real_to_json(c.mu) == real_to_json(mu)  # and the same expression structure
    # a cut without its exact root reads back as mu = None (the side rule's other routes)
    plain = json.loads(text)
    del plain["cut"]["mu"]
    assert Box.from_json(plain).cut.mu is None
    # a root outside its isolation is refused
    bad = json.loads(text)
    bad["cut"]["isolation"] = ["1/1", "101/100"]
    with pytest.raises(InputError) as info:
        Box.from_json(bad)
    assert info.value.field == "mu"
    # a cut without the pivot's sign on its side (a journal of before session 6, when the
    # pivot was given the side's own sign: wrong for a decreasing pivot) is refused
    old = json.loads(text)
    del old["cut"]["pivot_sign"]
    with pytest.raises(InputError) as info:
        Box.from_json(old)
    assert "pivot_sign" in str(info.value)
    # a parameter expression is never stored as a constant
    assert real_to_json(5 * m - sqrt(26)) is None


def test_piece_round_trip_keeps_exact_figures():
    r = (sqrt(2) + 3) / 7
    p = Piece(Box(), "exact", Q(1, 3), Q(2, 3), Q(1, 3), Q(2, 3), 1, "d", None, r)
    back = Piece.from_json(json.loads(json.dumps(_piece_to_journal(p))))
    assert (back.lo, back.hi, back.ratio_lo, back.ratio_hi, back.kind, back.detail) == (
        p.lo, p.hi, p.ratio_lo, p.ratio_hi, "exact", "d")
    assert back.exact == r
    q = Piece(Box((1,), (Q(1),), (Q(9, 8),)), "undecided", Q(1, 16), None, detail="x")
    back = Piece.from_json(_piece_to_journal(q))
    assert back.hi is None and back.lo == Q(1, 16) and back.box == q.box
    bad = _piece_to_journal(q)
    bad["hi"] = "1/100"  # below lo
    with pytest.raises(InputError):
        Piece.from_json(bad)
