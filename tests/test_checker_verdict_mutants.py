"""Tests that kill the checker mutants of mutmut's fourth run (docs/certificates.md, "Mutation
testing"): the verdict paths (``check``, ``walk_verdict``, ``build_path``, ...), then the
numbers and the geometry the verdicts rest on.

Like tests/test_checker_mutants.py, each test names the mutants it kills and asserts the exact
verdict, failing step or value.  Where no committed certificate reaches a boundary (a ratio of
exactly 9, a ratio the checker cannot compare with ``1 + 3/ln 2``), the lengths the walk
rebuilds are replaced, in the checker's walk module only, by chosen exact values: the
comparison that turns them into a verdict is then tested alone, on a real certificate.
"""

import copy
import json
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from test_checker_mutants import eps0_draw

from exactstreet import checker
from exactstreet.checker import walk as cwalk

CERTS = Path(__file__).parents[1] / "proofs" / "certificates"


def _load(name):
    return checker.loads((CERTS / f"{name}.cert.json").read_text())


@pytest.fixture(scope="module")
def tfunnel():
    """det-ratio-9 on t-funnel-small (refuted: ratio 20.79)."""
    c = _load("det-ratio-9-t-funnel-small")
    assert checker.check(c).valid
    return c


def _with_lengths(monkeypatch, L, S):
    """The walk's rebuilt length ``L`` and its shortest length ``S`` replaced by ``L`` and
    ``S``; the certificate's stated lengths, ratio and figures (which describe the real walk)
    are then not compared (``check_within``, ``decimal_close``).  Only walk_verdict's own sum
    (``L``) is replaced: the stage derivation sums parts of the path with the same function
    (under mutmut the caller is ``x_walk_verdict__mutmut_<n>``, hence the substring)."""
    real_sum = cwalk.exact_sum

    def exact_sum(xs):
        return L if "walk_verdict" in sys._getframe(1).f_code.co_name else real_sum(xs)

    monkeypatch.setattr(cwalk, "exact_sum", exact_sum)
    monkeypatch.setattr(cwalk, "check_shortest", lambda *a: S)
    monkeypatch.setattr(cwalk, "check_within", lambda *a: None)
    monkeypatch.setattr(cwalk, "decimal_close", lambda *a: None)


# -- check: every step of the certificate's frame, named exactly -----------------------------------

def _claim(c):
    return c["claims"][0]


def _rename(c, claim, status=None):
    _claim(c)["claim"] = _claim(c)["verdict"]["claim"] = claim
    if status is not None:
        _claim(c)["verdict"]["status"] = status


@pytest.mark.parametrize("change, step", [
    (lambda c: c.update(format="x"), "format: expected 'exactstreet-certificate'"),
    (lambda c: c.pop("format"), "format: expected 'exactstreet-certificate'"),
    (lambda c: c.update(version=2), "version: this checker reads version 1, got 2"),
    (lambda c: c.pop("instance"), "$: missing field 'instance'"),
    (lambda c: c.update(instance=[]), "$.instance: expected dict"),
    (lambda c: c["instance"].pop("vertices"), "instance: missing field 'vertices'"),
    (lambda c: c["instance"].update(vertices={}), "instance.vertices: expected list"),
    (lambda c: c["instance"]["vertices"].__setitem__(1, ["1"]),
     "instance.vertices[1]: expected a point [x, y]"),
    (lambda c: c["instance"]["vertices"].__setitem__(1, c["instance"]["vertices"][0]),
     "instance.vertices[1]: repeats vertex 0"),
    (lambda c: c["instance"].pop("s"), "instance: missing field 's'"),
    (lambda c: c["instance"].update(s=99), "instance.s: expected a vertex index in 0..8"),
    (lambda c: c["instance"].pop("t"), "instance: missing field 't'"),
    (lambda c: c["instance"].update(t=99), "instance.t: expected a vertex index in 0..8"),
    (lambda c: c["instance"].update(t=c["instance"]["s"]), "instance.t: s and t must be distinct"),
    (lambda c: c.pop("claims"), "$: missing field 'claims'"),
    (lambda c: c.update(claims={}), "$.claims: expected list"),
    (lambda c: c.update(claims=[]), "claims: no claim entries"),
    (lambda c: _claim(c).pop("claim"), "claims[0]: missing field 'claim'"),
    (lambda c: _claim(c).update(claim=3), "claims[0].claim: expected str"),
    (lambda c: _claim(c).pop("verdict"), "claims[0]: missing field 'verdict'"),
    (lambda c: _claim(c).update(verdict=[]), "claims[0].verdict: expected dict"),
    (lambda c: _claim(c)["verdict"].pop("status"), "claims[0].verdict: missing field 'status'"),
    (lambda c: _claim(c)["verdict"].update(status=1), "claims[0].verdict.status: expected str"),
    (lambda c: _claim(c)["verdict"].update(status="maybe"),
     "claims[0].verdict.status: unknown status 'maybe'"),
    (lambda c: _claim(c)["verdict"].pop("claim"), "claims[0].verdict: missing field 'claim'"),
    (lambda c: _claim(c)["verdict"].update(claim="terminates"),
     "claims[0].verdict.claim: differs from the entry's claim"),
    (lambda c: _rename(c, "foo"), "claims[0].claim: unknown claim 'foo'"),
    (lambda c: _rename(c, "lemma-angle"),
     "claims[0].claim: claim 'lemma-angle' cannot be re-derived by this checker (only an "
     "undecided verdict may name it)"),
    (lambda c: _rename(c, "lemma-angle", "undecided"),
     "claims[0].claim: claim 'lemma-angle' cannot be re-derived by this checker (only an "
     "undecided verdict may name it)"),
    (lambda c: _rename(c, "rand-ratio-5.33"),
     "claims[0].walk: rand-ratio-5.33 is certified by its expectation, not by one walk"),
    (lambda c: _claim(c).pop("params"), "claims[0]: missing field 'params'"),
    (lambda c: _claim(c).pop("walk"), "claims[0].walk: a refuted verdict needs its walk"),
    (lambda c: (_claim(c).pop("walk"), _claim(c)["verdict"].update(status="holds")),
     "claims[0].walk: a holds verdict needs its walk"),
    (lambda c: _claim(c)["verdict"].update(status="holds"),
     "claims[0].verdict.status: stated holds, re-derived refuted"),
    (lambda c: _claim(c)["verdict"].update(status="undecided"),
     "claims[0].verdict.status: stated undecided, but the certificate decides it: refuted"),
    (lambda c: _claim(c)["walk"]["path"].__setitem__(1, 5),
     "claims[0].walk.path[1]: missing field 'at'"),
])
def test_every_frame_step_is_named(tfunnel, change, step):
    c = copy.deepcopy(tfunnel)
    change(c)
    r = checker.check(c)
    assert not r.valid
    assert r.failing_step == step
    assert r.verdicts == [] and r.params == []


@pytest.mark.parametrize("cert", [[], "x", None, 3])
def test_a_certificate_is_an_object(cert):
    r = checker.check(cert)
    assert (r.valid, r.failing_step, r.verdicts) == (False, "$: a certificate is a JSON object",
                                                     [])


def test_the_entries_before_a_failing_one_are_kept(tfunnel):
    # the verdicts and reports re-derived before the failing entry come with the failure
    c = copy.deepcopy(tfunnel)
    c["claims"].append(copy.deepcopy(_claim(c)))
    r = checker.check(c)
    assert r.valid and r.verdicts == [("det-ratio-9", "refuted")] * 2
    assert len(r.params) == 2 and r.params[0] == r.params[1]
    c["claims"][1]["verdict"]["status"] = "holds"
    r = checker.check(c)
    assert r.failing_step == "claims[1].verdict.status: stated holds, re-derived refuted"
    assert r.verdicts == [("det-ratio-9", "refuted")]
    assert len(r.params) == 1 and r.params[0]["verdict"].startswith("re-derived")


def test_undecided_without_data_asserts_nothing(tfunnel):
    for claim in ("det-ratio-9", "lemma-angle"):
        c = copy.deepcopy(tfunnel)
        del _claim(c)["walk"]
        _rename(c, claim, "undecided")
        r = checker.check(c)
        assert r.valid, r.failing_step
        assert r.verdicts == [(claim, "undecided")]
        assert r.params == [{"verdict": "not re-derived: an undecided verdict without data "
                                        "asserts nothing"}]
        assert r.expectations == {}


@pytest.fixture(scope="module")
def expect_cert():
    """rand-ratio-5.33 on t-funnel-small: a certified expectation (40 boxes), refuted."""
    return _load("rand-ratio-5.33-t-funnel-small")


def test_the_expectation_entry_is_rederived(expect_cert):
    # the expectation branch of check(): its data, its verdict and the enclosure it reports
    # (check 187, 189, 203-220: the data, arguments or the reported enclosure changed)
    r = checker.check(copy.deepcopy(expect_cert))
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33", "refuted")]
    lo, hi, boxes = r.expectations[0]
    assert set(r.expectations) == {0} and boxes == 40
    assert Fraction(5328, 1000) < lo < hi < Fraction(16)  # the bound 1 + 3/ln 2 = 5.328...: refuted
    assert r.params[0]["verdict"] == ("re-derived: E[R] enclosed over the checked boxes of "
                                      "every draw")
    c = copy.deepcopy(expect_cert)
    _claim(c)["verdict"]["status"] = "holds"
    assert checker.check(c).failing_step == ("claims[0].verdict.status: stated holds, "
                                             "re-derived refuted")
    del _claim(c)["expectation"]
    assert checker.check(c).failing_step == ("claims[0].expectation: a holds verdict needs "
                                             "its expectation")


def test_a_later_failure_keeps_the_expectation_found(expect_cert, tfunnel):
    # check 270: the failure's result carries the enclosures of the entries before it
    c = copy.deepcopy(expect_cert)
    bad = copy.deepcopy(_claim(tfunnel))
    bad["verdict"]["status"] = "holds"
    c["claims"].append(bad)
    r = checker.check(c)
    assert r.failing_step == "claims[1].verdict.status: stated holds, re-derived refuted"
    assert r.verdicts == [("rand-ratio-5.33", "refuted")] and set(r.expectations) == {0}
    assert r.expectations[0][2] == 40 and len(r.params) == 1


def test_a_too_deeply_nested_value_is_a_failing_step(tfunnel):
    # a value whose text (repr) in a message nests deeper than Python's recursion limit: the
    # failure is named, not a crash (check 279-285, the RecursionError branch)
    deep = []
    for _ in range(100_000):
        deep = [deep]
    c = copy.deepcopy(tfunnel)
    c["version"] = deep
    r = checker.check(c)
    assert (r.valid, r.failing_step, r.verdicts) == (
        False, "$: the certificate is too deeply nested", [])
    # in a later entry (its stated bound, named in its message): the verdicts before it are
    # kept (check 284)
    c = copy.deepcopy(tfunnel)
    c["claims"].append(copy.deepcopy(_claim(c)))
    c["claims"][1]["verdict"]["figures"]["bound"] = deep
    r = checker.check(c)
    assert (r.valid, r.failing_step, r.verdicts) == (
        False, "$: the certificate is too deeply nested", [("det-ratio-9", "refuted")])


def test_an_entry_after_an_undecided_one_without_data_is_checked(tfunnel):
    # check 202 (`break` for `continue`): the later entries are still re-derived
    c = copy.deepcopy(tfunnel)
    first = copy.deepcopy(_claim(c))
    del first["walk"]
    first["verdict"]["status"] = "undecided"
    c["claims"].insert(0, first)
    r = checker.check(c)
    assert r.valid and r.verdicts == [("det-ratio-9", "undecided"), ("det-ratio-9", "refuted")]
    c["claims"][1]["verdict"]["status"] = "holds"
    assert checker.check(c).failing_step == ("claims[1].verdict.status: stated holds, "
                                             "re-derived refuted")


def test_malformed_data_no_step_caught_is_refused(tfunnel, monkeypatch):
    # an exception of a malformed value that no named step catches is a failing step, never
    # a crash (each exception type of the list: a mutant dropping one lets it escape); the
    # verdicts before it are kept (check 286-293)
    real = cwalk.check_events
    c = copy.deepcopy(tfunnel)
    c["claims"].append(copy.deepcopy(_claim(c)))
    for exc in (TypeError, AttributeError, KeyError, IndexError, ValueError,
                ZeroDivisionError):
        calls = []

        def boom(*a, exc=exc, calls=calls):
            calls.append(1)
            if len(calls) == 2:
                raise exc("x")
            return real(*a)
        monkeypatch.setattr(cwalk, "check_events", boom)
        r = checker.check(copy.deepcopy(c))
        assert r.valid is False
        assert r.failing_step == f"$: malformed certificate ({exc.__name__}: {exc('x')})"
        assert r.verdicts == [("det-ratio-9", "refuted")]


# -- _behaviour_verdict: the stop facts, each malformation named at its exact step ---------------

@pytest.fixture(scope="module")
def behind():
    """target-behind on a staircase (reading scan, refuted after move 1): a truth at s and at
    every move, at_stop at s and at the last move."""
    c = _load("target-behind-staircase")
    assert checker.check(c).verdicts == [("target-behind", "refuted")]
    return c


def _node(c, at):
    w = c["claims"][0]["walk"]
    return w["start"] if at == "start" else w["moves"][at]


_W = "claims[0].walk"


@pytest.mark.parametrize("at, name", [("start", "start"), (1, "moves[1]")])
@pytest.mark.parametrize("change, step", [
    (lambda m: m.pop("g"), "{w}: missing field 'g'"),
    (lambda m: m.update(g="x"), "{w}.g: expected [g_l, g_r]"),
    (lambda m: m.update(g=[None, 99]), "{w}.g[1]: expected a vertex index in 0..11"),
    (lambda m: m.pop("truth"), "{w}: missing field 'truth'"),
    (lambda m: m["truth"].pop("target_visible"), "{w}.truth: missing field 'target_visible'"),
    (lambda m: m["truth"].update(target_visible=1), "{w}.truth.target_visible: expected bool"),
    (lambda m: m["truth"].update(hiding=99),
     "{w}.truth.hiding: expected a vertex index in 0..11"),
    (lambda m: m["truth"].pop("extremes"), "{w}.truth: missing field 'extremes'"),
    (lambda m: m["truth"].update(extremes=[99, None]),
     "{w}.truth.extremes[0]: expected a vertex index in 0..11"),
    (lambda m: m["truth"].update(non_primitive=[99, None]),
     "{w}.truth.non_primitive[0]: expected a vertex index in 0..11"),
    (lambda m: m["truth"].update(extremes=[0, None]),
     "{w}.truth: vertex 0 is not reflex: it cannot be a gap"),
    (lambda m: m["truth"].update(non_primitive=[None, 0]),
     "{w}.truth: vertex 0 is not reflex: it cannot be a gap"),
])
def test_stop_facts_are_named_at_their_step(behind, at, name, change, step):
    # the step of each fact, at s and at a later move (the index of moves[i - 1]: mutants of
    # `w`, of each field's step and of the kind checked)
    c = copy.deepcopy(behind)
    change(_node(c, at))
    r = checker.check(c)
    assert r.failing_step == step.format(w=f"{_W}.{name}")


@pytest.mark.parametrize("at, change, step", [
    ("start", {"hiding": 0}, f"{_W}.start.truth: vertex 0 is not reflex: it cannot be a gap"),
    (0, {"target_visible": True},
     f"{_W}.moves[0].truth: t is visible but a gap is said to hide it"),
    (2, {"target_visible": False},
     f"{_W}.moves[2].truth: t is hidden but no gap is said to hide it"),
    # at a stop the checker recomputes t's visibility (s: hidden; the last stop: t itself)
    ("start", {"target_visible": True, "hiding": None},
     f"{_W}.start.truth.target_visible: stated True, recomputed False from the stop point"),
    (4, {"target_visible": False, "hiding": 4},
     f"{_W}.moves[4].truth.target_visible: stated False, recomputed True from the stop point"),
])
def test_stop_facts_contradicting_themselves_or_the_geometry(behind, at, change, step):
    c = copy.deepcopy(behind)
    _node(c, at)["truth"].update(change)
    assert checker.check(c).failing_step == step


@pytest.mark.parametrize("value, step", [
    (None, f"{_W}: missing field 'start'"),
    ([], f"{_W}.start: expected dict"),
])
def test_the_start_facts_are_needed(behind, value, step):
    # the reading scan needs no start for the path, but the behaviour claims read it
    # (_behaviour_verdict 14, 15, 18, 19: its step or kind)
    c = copy.deepcopy(behind)
    if value is None:
        del c["claims"][0]["walk"]["start"]
    else:
        c["claims"][0]["walk"]["start"] = value
    assert checker.check(c).failing_step == step


def test_optional_stop_facts_may_be_left_out(behind):
    # non_primitive null (not known) and at_stop absent (not a stop) are allowed; target-behind
    # does not read non_primitive, and with no stop no visibility is recomputed: the verdict
    # stands (_behaviour_verdict 89: a null non_primitive read as a pair; 125: a missing
    # at_stop read as a stop, where the stated visibility is not the recomputed one)
    c = copy.deepcopy(behind)
    w = c["claims"][0]["walk"]
    for m in (w["start"], *w["moves"]):
        m["truth"]["non_primitive"] = None
        del m["truth"]["at_stop"]
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("target-behind", "refuted")]


def test_a_truth_without_at_stop_is_not_recomputed_at_the_stop_point(behind):
    # without at_stop the truth was taken in the open piece after an event stop (where t may
    # have just disappeared), so the stop point's own visibility is not compared with it: a
    # hidden t stated after move 2's stop stands (_behaviour_verdict 125: a missing at_stop
    # read as true refuses it, t being visible from the stop point)
    c = copy.deepcopy(behind)
    tr = c["claims"][0]["walk"]["moves"][2]["truth"]
    del tr["at_stop"]
    tr.update(target_visible=False, hiding=4)
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("target-behind", "refuted")]
    tr["at_stop"] = True
    assert checker.check(c).failing_step == (
        f"{_W}.moves[2].truth.target_visible: stated False, recomputed True from the stop point")


def test_the_hiding_gap_must_be_seen_from_the_stop():
    # at s of target-behind-arrival-two-l-children vertex 4 is reflex but not visible: named
    # as the gap hiding t there it is refused, at the sight line's step
    # (_behaviour_verdict 149-151: the check skipped; 155: its step dropped)
    c = _load("target-behind-arrival-two-l-children")
    c["claims"][0]["walk"]["start"]["truth"]["hiding"] = 4
    assert checker.check(c).failing_step == (
        "claims[0].walk.start.truth (sight line to the hiding gap): the segment crosses edge "
        "(2, 3): it leaves the polygon")


def test_target_behind_reads_every_stop(behind):
    # a stop where t is visible is passed over, not the end of the reading: the refuting
    # stop after it still refutes (_behaviour_verdict 168: `break` for `continue`)
    c = copy.deepcopy(behind)
    w = c["claims"][0]["walk"]
    w["moves"][1]["truth"] = copy.deepcopy(w["moves"][0]["truth"])  # t hidden behind 4
    w["moves"][0]["truth"].update(target_visible=True, hiding=None)
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("target-behind", "refuted")]


def test_target_behind_holds_when_the_robot_holds_the_hiding_gap(behind):
    # move 0's hiding gap stated as 8, which the robot holds after it (g = [None, 8]): the
    # claim holds; compared is the hiding gap, not Klein's extremes (_behaviour_verdict 172)
    c = copy.deepcopy(behind)
    c["claims"][0]["walk"]["moves"][0]["truth"]["hiding"] = 8
    c["claims"][0]["verdict"]["status"] = "holds"
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("target-behind", "holds")]


def test_target_behind_with_nothing_checked_is_undecided(behind):
    # not reached, and no stop with t hidden: nothing was checked (_behaviour_verdict 163)
    c = copy.deepcopy(behind)
    w = c["claims"][0]["walk"]
    w["reached"] = False
    for m in (w["start"], *w["moves"]):
        m["truth"] = None
    c["claims"][0]["verdict"]["status"] = "undecided"
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("target-behind", "undecided")]


def test_a_null_truth_asserts_nothing(behind):
    # a stop without its truth is skipped, not refused (the later facts still decide)
    for at in ("start", 1):
        c = copy.deepcopy(behind)
        _node(c, at)["truth"] = None
        r = checker.check(c)
        assert r.valid, r.failing_step
        assert r.verdicts == [("target-behind", "refuted")]
    # the refuting stop's facts dropped: nothing refutes, the walk reaches t
    c = copy.deepcopy(behind)
    _node(c, 0)["truth"] = None
    assert checker.check(c).failing_step == ("claims[0].verdict.status: stated refuted, "
                                             "re-derived holds")


# -- check_file: the file is UTF-8 whatever the locale -------------------------------------------

def test_check_file_reads_utf8_under_an_ascii_locale(behind, tmp_path):
    # a certificate with non-ASCII text, checked in an interpreter whose locale encoding is
    # ASCII (C locale, no UTF-8 mode): open() without encoding="utf-8" cannot read it
    # (check_file 2, 4)
    import os
    import subprocess
    import sys

    c = copy.deepcopy(behind)
    c["claims"][0]["verdict"]["detail"] += " (g_r \u2192 8)"
    f = tmp_path / "c.json"
    f.write_text(json.dumps(c, ensure_ascii=False), encoding="utf-8")
    env = dict(os.environ, LC_ALL="C", PYTHONUTF8="0", PYTHONCOERCECLOCALE="0")
    code = ("import sys; from exactstreet.checker import check_file; "
            "r = check_file(sys.argv[1]); print(r.valid, r.verdicts)")
    out = subprocess.run([sys.executable, "-c", code, str(f)], env=env, capture_output=True,
                         text=True, encoding="utf-8", timeout=60)
    assert out.returncode == 0, out.stderr[-300:]
    assert out.stdout.strip() == "True [('target-behind', 'refuted')]"


# -- walk_verdict: the comparisons with 9 and with 1 + 3/ln 2 ----------------------------------


def test_a_ratio_of_exactly_9_holds(tfunnel, monkeypatch):
    # det-ratio-9 says L <= 9 S: equality holds (walk_verdict 275: `< 0` refutes it)
    _with_lengths(monkeypatch, Fraction(9), Fraction(1))
    c = copy.deepcopy(tfunnel)
    c["claims"][0]["verdict"]["status"] = "holds"
    r = checker.check(c)
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9", "holds")]
    # just above 9 is refuted (the comparison is with 9, not with something larger)
    _with_lengths(monkeypatch, Fraction(9) + Fraction(1, 1 << 80), Fraction(1))
    r = checker.check(c)
    assert r.failing_step == "claims[0].verdict.status: stated holds, re-derived refuted"


def test_an_undecidable_ratio_minus_9_is_named(tfunnel, monkeypatch):
    # L = sqrt(162) = 9 sqrt(2), S = sqrt(2): L - 9 S is 0, but as two different expressions no
    # interval excludes 0, and the sign is undecided; its message names the quantity
    # (walk_verdict 270, 272: the name dropped or replaced)
    _with_lengths(monkeypatch, checker.sqrt(Fraction(162)), checker.sqrt(Fraction(2)))
    r = checker.check(tfunnel)
    assert not r.valid
    assert r.failing_step == "claims[0]: could not decide ratio - 9 within 4096 bits"


def test_an_incomparable_ratio_is_named(tfunnel, monkeypatch):
    # a draw whose ratio is the lower end of the checker's 4096-bit enclosure of 1 + 3/ln 2:
    # compare_randomized_bound cannot decide it, and says which quantity (walk_verdict 280)
    l0, l1 = checker.ln2_enclosure(4096)
    _with_lengths(monkeypatch, 1 + 3 / l1, Fraction(1))
    c, _ = eps0_draw(tfunnel)
    r = checker.check(c)
    assert r.failing_step == "claims[0]: could not compare the ratio with 1 + 3/ln 2"


# -- _behaviour_verdict: update-rules and identify-<reading>, each branch --------------------------

@pytest.fixture(scope="module")
def update():
    """update-rules (oracle): refuted at move 2, whose g [0, None] is not the non-primitive
    extremes [0, 5]; the start's g is Klein's extremes [0, 5]."""
    c = _load("update-rules-replaced-g_r")
    assert checker.check(c).verdicts == [("update-rules", "refuted")]
    return c


def _truths(c):
    w = c["claims"][0]["walk"]
    return [w["start"]["truth"]] + [m["truth"] for m in w["moves"]]


def _verdict(c, status):
    c["claims"][0]["verdict"]["status"] = status
    r = checker.check(c)
    assert r.valid, r.failing_step
    return r.verdicts[0][1]


def test_update_rules_holds_when_every_hidden_stop_agrees(update):
    # move 2's non-primitive extremes stated as its g: nothing refutes (196, 197: the
    # comparison; 198, 199: the final answer)
    c = copy.deepcopy(update)
    _truths(c)[3]["non_primitive"] = [0, None]
    assert _verdict(c, "holds") == "holds"
    # a stop where t is visible is not compared, whatever its stated extremes (189: the
    # hiding gap read in place of the visibility)
    _truths(c)[4]["non_primitive"] = [0, 5]
    assert _verdict(c, "holds") == "holds"


def test_update_rules_refutes_at_the_first_hidden_stop(update):
    # move 0 disagrees (its non-primitive extremes [0, 3], its g [0, 5]), move 2 fixed: the
    # reading starts at move 0 (186: facts[2:])
    c = copy.deepcopy(update)
    _truths(c)[1]["non_primitive"] = [0, 3]
    _truths(c)[3]["non_primitive"] = [0, None]
    assert _verdict(c, "refuted") == "refuted"


@pytest.mark.parametrize("at, change", [
    (1, {"target_visible": True, "hiding": None}),  # a visible stop is passed over (187-190)
    (1, None),                                       # so is a stop without its truth
    (1, {"non_primitive": None}),                   # an unknown one too (191-195)
])
def test_update_rules_reads_past_a_skipped_stop(update, at, change):
    c = copy.deepcopy(update)
    w = c["claims"][0]["walk"]
    node = w["moves"][at - 1]
    if change is None:
        node["truth"] = None
    else:
        node["truth"].update(change)
    assert _verdict(c, "refuted") == "refuted"


def test_update_rules_is_undecided_without_a_sound_start_or_known_extremes(update):
    # the start's g is not Klein's extremes (180-183): with t hidden at s the oracle reading
    # is refused before (walk_verdict), so the truth says t visible, taken off the stop point
    c = copy.deepcopy(update)
    _truths(c)[0].update(target_visible=True, hiding=None, extremes=[0, 3], at_stop=False)
    assert _verdict(c, "undecided") == "undecided"
    c = copy.deepcopy(update)
    _truths(c)[0]["non_primitive"] = [0, 3]      # the start compares with Klein's, not these
    assert _verdict(c, "refuted") == "refuted"
    c = copy.deepcopy(update)
    c["claims"][0]["walk"]["start"]["truth"] = None  # no truth at s (178-181)
    assert _verdict(c, "undecided") == "undecided"
    c = copy.deepcopy(update)                    # an unknown stop, nothing refuting (184-185)
    _truths(c)[3]["non_primitive"] = None
    assert _verdict(c, "undecided") == "undecided"
    _truths(c)[3]["non_primitive"] = [0, None]
    assert _verdict(c, "holds") == "holds"


@pytest.mark.parametrize("name", ["identify-scan-staircase", "identify-adjacent-staircase"])
def test_identify_compares_the_start_with_kleins_extremes(name):
    # at s the reading names (2, 8), Klein's extremes are (4, 8): refuted; stated (2, 8):
    # holds (207-211); no truth at s: the failing step (200-206)
    c = _load(name)
    claim = c["claims"][0]["claim"]
    assert _verdict(copy.deepcopy(c), "refuted") == "refuted"
    d = copy.deepcopy(c)
    d["claims"][0]["walk"]["start"]["truth"].update(extremes=[2, 8])  # not the non-primitive
    assert _verdict(d, "holds") == "holds"
    d = copy.deepcopy(c)
    d["claims"][0]["walk"]["start"]["truth"] = None
    assert checker.check(d).failing_step == f"{_W}.start.truth: the truth at s is needed"
    assert claim.startswith("identify-")



def test_an_undecided_sight_line_to_t_names_its_stop(behind, monkeypatch):
    # The sight line from a stop to t is checked by segment_inside, which names an undecided
    # sign by the step it is given.  No committed stop has a sight line that no interval
    # decides (that needs a stop within 2^-4096 of a line through t and a vertex), so a
    # stand-in makes exactly the stop-truth calls undecided, in numbers.sign's words; the
    # path's segments (whose steps never name a truth) go to the real code.  The fourth run's
    # open _behaviour_verdict 135 (the step dropped: `segment_inside(P, pt, T, None)`).
    real = cwalk.segment_inside

    def undecided_stop_truths(P, p, q, where):
        if where is None or ".truth" in where:
            raise checker.numbers.CheckUndecided(
                f"could not decide a sign on {where} within {checker.numbers.MAX_PRECISION} bits")
        return real(P, p, q, where)

    monkeypatch.setattr(cwalk, "segment_inside", undecided_stop_truths)
    r = checker.check(copy.deepcopy(behind))
    assert r.failing_step == (
        "claims[0]: could not decide a sign on claims[0].walk.start.truth (sight line to t) "
        f"within {checker.numbers.MAX_PRECISION} bits")
