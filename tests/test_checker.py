"""The independent checker: its own arithmetic and geometry, and certificates that it must reject.

Certificates are built from real walks of bundled examples; each mutation (a moved vertex, a
dropped event, an altered length or ratio, a flipped verdict, a changed claim, s or t, a wrong
version) must be rejected with a named failing step, and the unmutated certificate accepted.
Hypothesis draws further mutations of the checked numbers.
"""

import copy
import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet import checker, claims, registry, testing
from exactstreet.certificates import certificate as certificates
from exactstreet.streets import examples, formats

# -- fixtures ---------------------------------------------------------------------------------


def _street(name):
    return formats.parse_json(examples.load(name)).street()


def _cert(name, ids=("det-ratio-9", "target-behind", "terminates")):
    street = _street(name)
    p = claims.WalkParams()
    return certificates.certificate_for(street, [(c, p, registry.decide(street, c)) for c in ids])


@pytest.fixture(scope="module")
def funnel():
    return json.loads(certificates.dumps(_cert("funnel")))


@pytest.fixture(scope="module")
def narrow():
    return json.loads(certificates.dumps(_cert("narrow-funnel", ("det-ratio-9",
                                                                  "update-rules"))))


def _rejected(cert, *needles):
    r = checker.check(cert)
    assert not r.valid, "the mutated certificate was accepted"
    assert r.failing_step
    for n in needles:
        assert n in r.failing_step, r.failing_step
    return r.failing_step


# -- the unmutated certificates ---------------------------------------------------------------


def test_funnel_certificate_is_valid_and_verdicts_rederived(funnel):
    r = checker.check(funnel)
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9", "holds"), ("target-behind", "holds"),
                          ("terminates", "holds")]


@pytest.mark.parametrize("name", examples.STREETS)
def test_every_bundled_street_certifies(name):
    street = _street(name)
    d = registry.decide(street, "det-ratio-9")
    cert = json.loads(certificates.dumps(certificates.certificate_for(
        street, [("det-ratio-9", claims.WalkParams(), d)])))
    r = checker.check(cert)
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9", d.verdict.status)]


def test_update_rules_rederived_against_the_non_primitive_extremes(narrow):
    # narrow-funnel: Klein's v_r becomes an appeared (primitive) gap; the paper's g_r is not it
    r = checker.check(narrow)
    assert r.valid, r.failing_step
    assert r.verdicts == [("det-ratio-9", "holds"), ("update-rules", "holds")]


def test_refuted_update_rules_rederived():
    cert = json.loads((Path(__file__).parents[1] / "proofs" / "certificates"
                       / "update-rules-replaced-g_r.cert.json").read_text())
    r = checker.check(cert)
    assert r.valid, r.failing_step
    assert ("update-rules", "refuted") in r.verdicts
    entry = next(e for e in cert["claims"] if e["claim"] == "update-rules")
    stops = [m for m in entry["walk"]["moves"] if m.get("truth") and m["truth"]["non_primitive"]]
    assert stops, "the certificate carries the non-primitive extremes"


def test_randomized_draw_certifies():
    street = _street("funnel")
    p = claims.WalkParams(strategy="randomized", seed=3)
    w = claims.walk_for(street, p)
    v = claims.rand_ratio(w)
    cert = certificates.certificate_for(street, [("rand-ratio-5.33-draw", p,
                                                  claims.Decision(v, w))])
    r = checker.check(json.loads(certificates.dumps(cert)))
    assert r.valid, r.failing_step
    assert r.verdicts == [("rand-ratio-5.33-draw", v.status)]


# -- named mutations -------------------------------------------------------------------------


def _walk(cert, k=0):
    return cert["claims"][k]["walk"]


def _first(cert, at):
    return next(i for i, n in enumerate(_walk(cert)["path"]) if n["at"] == at)


def _shift(text, delta):
    return str(Fraction(text) + delta).replace(" ", "")


def _mut_move_t(c):
    t = c["instance"]["t"]
    x, y = c["instance"]["vertices"][t]
    c["instance"]["vertices"][t] = [_shift(x, Fraction(1, 10)), y]


def _mut_move_shortest_vertex(c):
    v = _walk(c)["shortest"]["vertices"][1]
    x, y = c["instance"]["vertices"][v]
    c["instance"]["vertices"][v] = [x, _shift(y, Fraction(1, 1000))]


def _mut_path_approx(c):
    node = _walk(c)["path"][_first(c, "step")]
    node["approx"][0] = _shift(node["approx"][0], Fraction(1, 10**9))


def _mut_path_toward(c):
    node = _walk(c)["path"][_first(c, "step")]
    node["toward"] = (node["toward"] + 1) % len(c["instance"]["vertices"])


def _mut_step_length(c):
    # the stage's length a_i u is derived from the unit: a step of 11/10 units is not one
    c["claims"][0]["params"]["unit"] = "11/10"


def _mut_drop_crossing_event(c):
    w = _walk(c)
    i = _first(c, "cross")
    evs = w["moves"][i - 1]["events"]
    del evs[w["path"][i]["event"]]


def _mut_event_line(c):
    w = _walk(c)
    i = _first(c, "cross")
    ev = w["moves"][i - 1]["events"][w["path"][i]["event"]]
    ev["line"][1] = [_shift(ev["line"][1][0], 1), ev["line"][1][1]]


def _mut_length(c):
    w = _walk(c)
    w["length"] = [_shift(x, Fraction(1, 2**40)) for x in w["length"]]


def _mut_length_figure(c):
    f = c["claims"][0]["verdict"]["figures"]
    f["path_length"] = _shift(f["path_length"], Fraction(1, 10**6))


def _mut_shortest_length(c):
    sp = _walk(c)["shortest"]
    sp["length"] = [_shift(x, -Fraction(1, 2**40)) for x in sp["length"]]


def _mut_ratio(c):
    w = _walk(c)
    w["ratio"] = [_shift(x, Fraction(1, 2**40)) for x in w["ratio"]]


def _mut_ratio_figure(c):
    f = c["claims"][0]["verdict"]["figures"]
    f["ratio"] = "9.5"


def _mut_flip(c):
    c["claims"][0]["verdict"]["status"] = "refuted"


def _mut_undecided(c):
    c["claims"][0]["verdict"]["status"] = "undecided"


def _mut_claim_entry(c):
    c["claims"][0]["claim"] = "terminates"


def _mut_claim_both(c):
    c["claims"][0]["claim"] = c["claims"][0]["verdict"]["claim"] = "rand-ratio-5.33-draw"


def _mut_claim_unknown(c):
    c["claims"][0]["claim"] = c["claims"][0]["verdict"]["claim"] = "street-check"


def _mut_s(c):
    c["instance"]["s"] = (c["instance"]["s"] + 1) % len(c["instance"]["vertices"])


def _mut_t(c):
    c["instance"]["t"] = (c["instance"]["t"] + 1) % len(c["instance"]["vertices"])


def _mut_version(c):
    c["version"] = 2


def _mut_reached(c):
    _walk(c)["reached"] = False


def _mut_drop_path_vertex(c):
    w = _walk(c)
    del w["path"][1]
    del w["moves"][0]


def _mut_hidden_gap(c):
    # target-behind: at a stop where t is hidden, the robot's (g_l, g_r) no longer name the gap
    w = _walk(c, 1)
    m = next(m for m in w["moves"] if m["truth"] and not m["truth"]["target_visible"])
    m["g"] = [None, None]


def _mut_hiding_not_reflex(c):
    w = _walk(c, 1)
    m = next(m for m in w["moves"] if m["truth"] and not m["truth"]["target_visible"])
    m["truth"]["hiding"] = c["instance"]["s"]


def _mut_shortcut_shortest(c):
    sp = _walk(c)["shortest"]
    sp["vertices"] = [sp["vertices"][0], sp["vertices"][-1]]


MUTATIONS = {
    "move t": (_mut_move_t, ()),
    "move a shortest-path vertex": (_mut_move_shortest_vertex, ()),
    "move a path vertex (approx)": (_mut_path_approx, ("approx",)),
    "move a path vertex (toward)": (_mut_path_toward, ()),
    "alter a step length": (_mut_step_length, ()),
    "drop an event": (_mut_drop_crossing_event, ("event",)),
    "alter an event line": (_mut_event_line, ()),
    "alter the path length": (_mut_length, ("length",)),
    "alter the path length figure": (_mut_length_figure, ("path_length",)),
    "alter the shortest length": (_mut_shortest_length, ("shortest",)),
    "alter the ratio": (_mut_ratio, ("ratio",)),
    "alter the ratio figure": (_mut_ratio_figure, ("ratio",)),
    "flip the verdict": (_mut_flip, ("stated refuted, re-derived holds",)),
    "verdict undecided": (_mut_undecided, ("stated undecided",)),
    "change the claim id": (_mut_claim_entry, ("claim",)),
    "change claim and verdict claim": (_mut_claim_both, ("strategy",)),
    "claim the checker cannot re-derive": (_mut_claim_unknown, ("cannot be re-derived",)),
    "change s": (_mut_s, ()),
    "change t": (_mut_t, ()),
    "wrong version": (_mut_version, ("version",)),
    "reached flipped": (_mut_reached, ()),
    "drop a path vertex": (_mut_drop_path_vertex, ()),
    "robot's gaps miss the hiding gap": (_mut_hidden_gap, ("claims[1]",)),
    "hiding gap not reflex": (_mut_hiding_not_reflex, ("reflex",)),
    "shortest path through the wall": (_mut_shortcut_shortest, ("shortest",)),
}


@pytest.mark.parametrize("name", MUTATIONS)
def test_mutation_rejected(funnel, name):
    mutate, needles = MUTATIONS[name]
    c = copy.deepcopy(funnel)
    mutate(c)
    _rejected(c, *needles)


def test_mutations_leave_the_original_valid(funnel):
    assert checker.check(funnel).valid


def test_not_an_object_and_missing_fields():
    assert "format" in checker.check({"version": 1}).failing_step
    assert checker.check([]).failing_step.startswith("$")
    assert not checker.check({"format": "exactstreet-certificate", "version": 1}).valid


def test_a_non_taut_shortest_path_is_rejected(funnel):
    # a detour through a visible vertex is inside the polygon but not taut
    c = copy.deepcopy(funnel)
    sp = _walk(c)["shortest"]["vertices"]
    n = len(c["instance"]["vertices"])
    s = c["instance"]["s"]
    for extra in range(n):
        if extra in sp:
            continue
        cand = copy.deepcopy(c)
        _walk(cand)["shortest"]["vertices"] = [s, extra, *sp[1:]]
        step = checker.check(cand).failing_step
        assert step and "shortest" in step


# -- hypothesis: mutations of checked numbers -------------------------------------------------


def _checked_leaves(cert):
    """(container, key) of numbers the checker must depend on."""
    w = _walk(cert)
    out = []
    for node in w["path"]:
        if "approx" in node and node["at"] != "vertex":
            out += [(node["approx"], 0), (node["approx"], 1)]
    out.append((cert["claims"][0]["params"], "unit"))  # every metric step is a_i u m_k
    named = {n["vertex"] for n in w["path"] if n["at"] == "vertex"}
    named |= {n["toward"] for n in w["path"] if n["at"] != "vertex"}
    named |= set(w["shortest"]["vertices"])
    for v in sorted(named):
        out += [(cert["instance"]["vertices"][v], 0), (cert["instance"]["vertices"][v], 1)]
    return out


@settings(max_examples=n_examples(25))
@given(data=st.data())
def test_hypothesis_mutations_rejected(funnel, data):
    c = copy.deepcopy(funnel)
    kind = data.draw(st.sampled_from(["leaf", "enclosure", "figure"]))
    delta = data.draw(st.fractions(min_value=Fraction(-10), max_value=Fraction(10),
                                   max_denominator=10**9).filter(lambda d: abs(d) >= 1e-9))
    if kind == "leaf":
        leaves = _checked_leaves(c)
        box, key = leaves[data.draw(st.integers(0, len(leaves) - 1))]
        box[key] = _shift(box[key], delta)
    elif kind == "enclosure":
        w = _walk(c)
        which = data.draw(st.sampled_from(["length", "ratio", "shortest"]))
        holder, key = (w["shortest"], "length") if which == "shortest" else (w, which)
        holder[key] = [_shift(x, delta) for x in holder[key]]
    else:
        f = c["claims"][0]["verdict"]["figures"]
        key = data.draw(st.sampled_from(["ratio", "path_length", "shortest_length"]))
        f[key] = str(float(Fraction(f[key]) + delta))
    _rejected(c)


# -- the checker's own arithmetic and geometry --------------------------------------------------


def test_interval_square_roots_decide_signs():
    r2 = checker.sqrt(Fraction(2))
    assert checker.sign(r2 - Fraction(141421, 100000)) == 1
    assert checker.sign(r2 - Fraction(141422, 100000)) == -1
    assert checker.sqrt(Fraction(9, 4)) == Fraction(3, 2)
    assert checker.sign(checker.sqrt(Fraction(3)) + r2 - checker.sqrt(Fraction(10))) == -1
    lo, hi = checker.enclosure(checker.root(Fraction(2), 3), 80)
    assert lo ** 3 <= 2 <= hi ** 3 and hi - lo <= Fraction(1, 2**80)
    lo, hi = checker.enclosure(checker.root(Fraction(2), 1 << 64), 100)
    assert lo <= 1 + Fraction(1, 2**64) and hi >= 1  # 2^(2^-64) by 64 square roots


def test_a_true_zero_is_undecided_not_guessed():
    r2 = checker.sqrt(Fraction(2))
    with pytest.raises(checker.CheckUndecided):
        checker.sign(r2 * r2 - 2)


def test_ln2_enclosure_is_rigorous():
    import math

    for bits in (8, 30, 64):
        lo, hi = checker.ln2_enclosure(bits)
        assert lo < Fraction(math.log(2)) < hi or abs(float(lo) - math.log(2)) < 1e-15
        assert hi - lo <= Fraction(1, 2**bits)
    lo, hi = checker.ln2_enclosure(200)
    assert Fraction(6931471805599453094, 10**19) < hi
    assert lo < Fraction(6931471805599453095, 10**19)
    assert checker.compare_randomized_bound(Fraction(5328, 1000), "x") == -1
    assert checker.compare_randomized_bound(Fraction(5329, 1000), "x") == 1


@pytest.mark.parametrize("verts, ok", [
    ([(0, 0), (2, 0), (2, 2), (0, 2)], True),
    ([(0, 0), (2, 2), (2, 0), (0, 2)], False),            # bow tie
    ([(0, 0), (2, 0), (4, 0)], False),                     # zero area
    ([(0, 0), (2, 0), (2, 2), (0, 0)], False),             # repeated vertex
    ([(0, 0), (4, 0), (4, 2), (2, 0), (0, 2)], False),    # touches an edge
    ([(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)], True),     # collinear vertex kept
])
def test_simplicity(verts, ok):
    vs = [(Fraction(x), Fraction(y)) for x, y in verts]
    if ok:
        checker.check_simple(vs, "v")
    else:
        with pytest.raises(checker.Fail):
            checker.check_simple(vs, "v")


def test_segment_inside_on_a_notch():
    # a U: the segment across the notch leaves the polygon, one along the wall grazes it
    P = checker.Poly([(Fraction(x), Fraction(y)) for x, y in
                      [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]])
    inside = [((0, 0), (3, 0)), ((0, 3), (1, 1)), ((1, 1), (2, 1)), ((0, 1), (3, 1)),
              ((1, 3), (1, 1))]
    outside = [((0, 3), (3, 3)), ((1, 3), (2, 3)), ((0, 2), (3, 2)), ((1, 1), (2, 3))]
    for a, b in inside:
        checker.segment_inside(P, checker.Pt(*map(Fraction, a)),
                               checker.Pt(*map(Fraction, b)), "s")
    for a, b in outside:
        with pytest.raises(checker.Fail):
            checker.segment_inside(P, checker.Pt(*map(Fraction, a)),
                                   checker.Pt(*map(Fraction, b)), "s")


def test_loads_refuses_floats():
    with pytest.raises(ValueError):
        checker.loads('{"version": 1.0}')


def check_alone(tmp_path, cert):
    """The checker package alone on ``cert``, in a fresh interpreter (``python -I``), loaded
    from its folder under another name (so no ``exactstreet`` package is imported around it):
    the printed ``valid verdicts imported`` line, where ``imported`` lists the modules of the
    rest of the package or of gmpy2/flint/numpy/sympy that got loaded (must be none)."""
    path = tmp_path / "c.json"
    path.write_text(json.dumps(cert))
    init = Path(checker.__file__)
    code = (
        "import sys, importlib.util\n"
        f"spec = importlib.util.spec_from_file_location('chk', {str(init)!r}, "
        f"submodule_search_locations=[{str(init.parent)!r}])\n"
        "m = importlib.util.module_from_spec(spec); sys.modules['chk'] = m\n"
        "spec.loader.exec_module(m)\n"
        f"r = m.check_file({str(path)!r})\n"
        "bad = [k for k in sys.modules if k.split('.')[0] in "
        "('exactstreet', 'gmpy2', 'flint', 'numpy', 'sympy')]\n"
        "print(r.valid, r.verdicts, bad)\n")
    return subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip()


def test_checker_runs_without_the_rest_of_the_package(tmp_path, funnel):
    # the checker alone, in a fresh interpreter: no other exactstreet module, no gmpy2/flint
    out = check_alone(tmp_path, funnel)
    assert out.startswith("True [") and out.endswith("] []")


def _leaf_paths(o, path=()):
    if isinstance(o, dict):
        for k, v in o.items():
            yield from _leaf_paths(v, (*path, k))
    elif isinstance(o, list):
        for i, v in enumerate(o):
            yield from _leaf_paths(v, (*path, i))
    yield path


_JUNK = st.one_of(st.none(), st.booleans(), st.integers(-3, 30), st.text(max_size=4),
                  st.just([]), st.just({}), st.just(["q", "1"]), st.just("1/0"))


@settings(max_examples=n_examples(40))
@given(data=st.data())
def test_structural_junk_never_crashes_and_is_never_accepted_silently(data):
    c = json.loads(certificates.dumps(_small_cert()))
    paths = [p for p in _leaf_paths(c) if p]
    path = data.draw(st.sampled_from(paths))
    holder = c
    for k in path[:-1]:
        holder = holder[k]
    junk = data.draw(_JUNK)
    deleted = data.draw(st.booleans()) and isinstance(holder, dict)
    if deleted:
        del holder[path[-1]]
        changed = True
    else:
        changed = holder[path[-1]] != junk
        holder[path[-1]] = junk
    r = checker.check(c)  # never raises
    assert isinstance(r, checker.CheckResult)
    if r.valid:
        assert changed is False or _informational(path, deleted), path


def _informational(path, deleted):
    """Fields the checker does not depend on, or (``deleted``) checks only when present
    (documented in docs/certificates.md)."""
    if deleted and {"figures", "approx"} & set(path):
        return True
    inform = {"detail", "policy", "outcome", "g_before", "command", "extra", "approx",
              "unit", "seed", "max_moves", "first", "eps", "toward"}
    return bool(inform & {k for k in path if isinstance(k, str)}) or \
        path[:3] == ("claims", 0, "params") or "moves" in path or "start" in path


_SMALL = []


def _small_cert():
    if not _SMALL:
        _SMALL.append(_cert("l-turn", ("det-ratio-9",)))
    return _SMALL[0]


# -- no false rejections: certificates of generated streets check -----------------------------


@settings(max_examples=n_examples(8))
@given(inst=st.one_of(testing.zigzag_funnels(max_teeth=3), testing.corridors(max_turns=4),
                      testing.degenerate_streets()))
def test_generated_streets_certify(inst):
    street = inst.street()
    p = claims.WalkParams()
    entries = [(c, p, registry.decide(street, c)) for c in ("det-ratio-9", "target-behind")]
    r = checker.check(json.loads(certificates.dumps(certificates.certificate_for(street,
                                                                                 entries))))
    assert r.valid, r.failing_step
    assert [s for _, s in r.verdicts] == [d.verdict.status for _, _, d in entries]


# -- a consistent but non-shortest "shortest path" --------------------------------------------


def _detour_certificate(cert, via):
    """``cert`` with its shortest path replaced by ``s -> via -> t`` — a path in P, with a
    correct length enclosure of THAT path, the ratio, figures and verdict all recomputed for it
    — so that only the tautness proof can tell that it is not the shortest path."""
    P = checker.Poly([tuple(Fraction(x) for x in v) for v in cert["instance"]["vertices"]])
    s, t = cert["instance"]["s"], cert["instance"]["t"]
    checker.segment_inside(P, P.pts[s], P.pts[via], "s-via")  # raises when not in P
    checker.segment_inside(P, P.pts[via], P.pts[t], "via-t")
    return _consistent_shortest(cert, [s, via, t])


def test_a_consistent_non_shortest_path_is_rejected_by_tautness():
    # t-funnel-small refutes det-ratio-9 (ratio 20.8); a detour through vertex 2 is a path in P
    # long enough that the forged ratio is below 9: everything but the tautness is consistent
    cert = json.loads((Path(__file__).parents[1] / "proofs" / "certificates"
                       / "det-ratio-9-t-funnel-small.cert.json").read_text())
    assert checker.check(cert).verdicts == [("det-ratio-9", "refuted")]
    forged = _detour_certificate(cert, 2)
    assert forged["claims"][0]["verdict"]["status"] == "holds"
    step = _rejected(forged, "claims[0].walk.shortest.vertices[1]", "not taut")
    assert "vertex 2" in step


@pytest.fixture(scope="module")
def flat():
    # a corridor whose bottom edge has a flat vertex (1) between s = 0 and t = 2
    street = formats.parse_json(json.dumps({"vertices": [[0, 0], [4, 0], [8, 0], [8, 2], [0, 2]],
                                            "s": 0, "t": 2})).street()
    p = claims.WalkParams()
    return json.loads(certificates.dumps(certificates.certificate_for(
        street, [("det-ratio-9", p, registry.decide(street, "det-ratio-9", p))])))


def test_a_shortest_path_straight_through_a_flat_vertex_is_taut(flat):
    assert _walk(flat)["shortest"]["vertices"] == [0, 2]
    r = checker.check(flat)  # a shortest path of two vertices (s sees t)
    assert r.valid, r.failing_step
    c = copy.deepcopy(flat)
    _walk(c)["shortest"]["vertices"] = [0, 1, 2]  # the same segment, the same length
    r = checker.check(c)
    assert r.valid, r.failing_step


def test_a_shortest_path_that_turns_back_or_repeats_is_rejected(flat):
    c = copy.deepcopy(flat)
    _walk(c)["shortest"]["vertices"] = [0, 2, 1, 2]
    assert _rejected(c) == "claims[0].walk.shortest.vertices[1]: the path turns back"
    c = copy.deepcopy(flat)
    _walk(c)["shortest"]["vertices"] = [0, 1, 1, 2]
    assert _rejected(c) == "claims[0].walk.shortest.vertices[2]: repeats the previous vertex"
    for bad in ([0], [1, 2], [0, 1], [2, 0]):
        c = copy.deepcopy(flat)
        _walk(c)["shortest"]["vertices"] = bad
        assert _rejected(c) == ("claims[0].walk.shortest.vertices: the shortest path must run "
                                "from s to t")


def test_a_missing_shortest_path_is_named(funnel):
    for key in ("vertices", "length"):
        c = copy.deepcopy(funnel)
        del _walk(c)["shortest"][key]
        _rejected(c, "claims[0].walk.shortest", key)
    for bad in ("0, 5", {"0": 5}):
        c = copy.deepcopy(funnel)
        _walk(c)["shortest"]["vertices"] = bad
        assert _rejected(c) == "claims[0].walk.shortest.vertices: expected list"
    c = copy.deepcopy(funnel)
    _walk(c)["shortest"]["vertices"][1] = "x"
    _rejected(c, "claims[0].walk.shortest.vertices[1]")


def _consistent_shortest(cert, vertices):
    """``cert`` with the shortest path ``vertices`` and its own length, ratio, figures and
    verdict recomputed for it (no check that it lies in P)."""
    c = copy.deepcopy(cert)
    P = checker.Poly([tuple(Fraction(x) for x in v) for v in c["instance"]["vertices"]])
    S = checker.exact_sum([checker.dist(P.pts[a], P.pts[b])
                           for a, b in zip(vertices, vertices[1:], strict=False)])
    s_lo, s_hi = checker.enclosure(S, 80)
    pad = Fraction(1, 1 << 80)
    entry = c["claims"][0]
    w = entry["walk"]
    l_lo, l_hi = (Fraction(x) for x in w["length"])
    r_lo, r_hi = l_lo / (s_hi + pad), l_hi / (s_lo - pad)
    w["shortest"] = {"vertices": list(vertices), "length": [str(s_lo - pad), str(s_hi + pad)]}
    w["ratio"] = [str(r_lo), str(r_hi)]
    f = entry["verdict"]["figures"]
    f["shortest_length"] = f"{float((s_lo + s_hi) / 2):.15g}"
    f["ratio"] = f"{float((r_lo + r_hi) / 2):.15g}"
    assert l_hi < 9 * (s_lo - pad) or l_lo > 9 * (s_hi + pad)
    entry["verdict"]["status"] = "holds" if l_hi < 9 * (s_lo - pad) else "refuted"
    return c


def test_a_consistent_shortest_path_through_a_wall_is_rejected():
    # t-funnel-small: s sees t only around vertex 7; the straight segment s-t, with its own
    # correct length, leaves P (no bend, so no tautness test can catch it)
    cert = json.loads((Path(__file__).parents[1] / "proofs" / "certificates"
                       / "det-ratio-9-t-funnel-small.cert.json").read_text())
    s, t = cert["instance"]["s"], cert["instance"]["t"]
    forged = _consistent_shortest(cert, [s, t])
    step = _rejected(forged, "claims[0].walk.shortest.vertices[0..1]")
    assert "segment" in step or "outside" in step or "cross" in step, step


@pytest.mark.parametrize("verts, s, flat_v, t", [
    ([[0, 0], [4, 4], [8, 8], [8, 10], [0, 2]], 0, 1, 2),    # a diagonal flat vertex
    ([[0, 0], [2, 0], [2, 8], [0, 8], [0, 4]], 3, 4, 0),     # a vertical one
    # a small one: the dot product of a turn back is below 1 (it is its sign that counts)
    ([["0", "0"], ["1/4", "0"], ["1/2", "0"], ["1/2", "1/2"], ["0", "1/2"]], 0, 1, 2),
])
def test_straight_through_a_flat_vertex_in_any_direction(verts, s, flat_v, t):
    street = formats.parse_json(json.dumps({"vertices": verts, "s": s, "t": t})).street()
    p = claims.WalkParams()
    c = json.loads(certificates.dumps(certificates.certificate_for(
        street, [("det-ratio-9", p, registry.decide(street, "det-ratio-9", p))])))
    _walk(c)["shortest"]["vertices"] = [s, flat_v, t]
    r = checker.check(c)
    assert r.valid, r.failing_step
    _walk(c)["shortest"]["vertices"] = [s, t, flat_v, t]
    assert _rejected(c).endswith("the path turns back")


def test_a_bend_after_a_straight_vertex_is_still_checked():
    # the corridor: s = 0 sees t = 3 directly; the forged path runs straight through the flat
    # vertex 1 and then bends at the convex corner 2 — not taut there
    street = formats.parse_json(json.dumps({"vertices": [[0, 0], [4, 0], [8, 0], [8, 2], [0, 2]],
                                            "s": 0, "t": 3})).street()
    p = claims.WalkParams()
    cert = json.loads(certificates.dumps(certificates.certificate_for(
        street, [("det-ratio-9", p, registry.decide(street, "det-ratio-9", p))])))
    assert checker.check(cert).valid
    forged = _consistent_shortest(cert, [0, 1, 2, 3])
    assert _rejected(forged) == ("claims[0].walk.shortest.vertices[2]: the path is not taut at "
                                 "vertex 2: it can be shortened")


def test_a_consistent_non_shortest_path_is_rejected_in_the_mirror_too():
    # the same forgery on t-funnel-small reflected in the y axis: every turn changes its sense,
    # so both branches of the tautness test are exercised
    inst = json.loads((Path(__file__).parents[1] / "proofs" / "instances"
                       / "det-ratio-9-t-funnel-small.json").read_text())
    inst["vertices"] = [[_shift("0", -Fraction(str(x))), y] for x, y in inst["vertices"]]
    street = formats.parse_json(json.dumps({k: inst[k] for k in ("vertices", "s", "t")})).street()
    p = claims.WalkParams()
    cert = json.loads(certificates.dumps(certificates.certificate_for(
        street, [("det-ratio-9", p, registry.decide(street, "det-ratio-9", p))])))
    assert checker.check(cert).valid  # (the mirrored walk holds: its first side is the other)
    forged = _detour_certificate(cert, 2)
    _rejected(forged, "claims[0].walk.shortest.vertices[1]", "not taut at vertex 2")
