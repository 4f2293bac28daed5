"""One store for instances (docs/testing.md, "Regression instances"): the dossier's
counterexamples in ``proofs/instances/`` (a street JSON and its verdict JSON, a certificate in
``proofs/certificates/`` where the checker can re-derive the claim), every other regression
instance — a bug's repro, a finding — in ``tests/data/regressions/``; the manifest
``tests/data/instances.json`` names, for every stored instance, the tests that load and check it.

Checked here: the manifest lists every stored instance and nothing else; each test it names
exists and reaches the instance — its module names the instance's file in code (not only in a
docstring), or globs the store the instance is in (or, for the certificate test, its
certificate, whose instance must then be the stored one); every instance loads as a street.
"""

import ast
import json
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MANIFEST = ROOT / "tests" / "data" / "instances.json"
#: store -> how its instances are found (a dossier instance comes with a verdict JSON)
STORES = ("proofs/instances", "tests/data/regressions")
CERTIFICATE_TEST = "tests/claims/test_certificates.py::test_certificate_checks"


def _stored(root=ROOT):
    """``{store: {stem: path}}`` of every stored instance."""
    return {store: {p.stem: p for p in sorted((root / store).glob("*.json"))
                    if not p.name.endswith(".verdict.json")} for store in STORES}


def _code_strings(tree):
    """The string constants of a module that are not docstrings."""
    docs = {id(n.body[0].value) for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef)) and n.body
            and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    return [n.value for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


def _why_not_reached(test_id, store, stem, root=ROOT):
    """``None`` when the test ``path::name`` exists and reaches the instance, else why not."""
    path, _, name = test_id.partition("::")
    f = root / path
    if not f.exists():
        return f"{test_id}: no such file"
    src = f.read_text()
    tree = ast.parse(src)
    if not any(isinstance(n, ast.FunctionDef) and n.name == name for n in tree.body):
        return f"{test_id}: no such test"
    strings = _code_strings(tree)
    if any(stem in s for s in strings):
        return None  # loaded by name
    folder = store.rsplit("/", 1)[-1]
    if ".glob(" in src and any(s == folder for s in strings):
        return None  # the test runs over the whole store
    if test_id == CERTIFICATE_TEST and (root / "proofs" / "certificates"
                                         / f"{stem}.cert.json").exists():
        return None  # through its certificate (same instance: checked below)
    return f"{test_id} does not load {store}/{stem}.json"


def _store_violations(root=ROOT, manifest=None):
    manifest = json.loads((root / "tests" / "data" / "instances.json").read_text()) \
        if manifest is None else manifest
    bad = []
    for store, found in _stored(root).items():
        listed = manifest.get(store, {})
        bad += [f"{store}/{s}.json is in no test's hands: list it in tests/data/instances.json"
                for s in sorted(set(found) - set(listed))]
        bad += [f"tests/data/instances.json lists {store}/{s}.json, which does not exist"
                for s in sorted(set(listed) - set(found))]
        for stem in sorted(set(found) & set(listed)):
            if not listed[stem]:
                bad.append(f"{store}/{stem}.json: no test named")
            bad += [why for t in listed[stem] if (why := _why_not_reached(t, store, stem, root))]
    return bad


def test_every_stored_instance_is_loaded_by_a_named_test():
    bad = _store_violations()
    assert not bad, "\n".join(bad)


def _point(p):
    return tuple(Fraction(str(c)) for c in p)


def test_every_stored_instance_is_a_street_and_a_dossier_one_has_its_verdict():
    from exactstreet.streets.street import decide_street
    from exactstreet.testing import instance_from_json

    for store, found in _stored().items():
        for stem, path in found.items():
            data = json.loads(path.read_text())
            street = instance_from_json(data, stem).street()
            assert decide_street(street).street, f"{store}/{stem}.json is not a street"
            if store != "proofs/instances":
                continue
            verdict = json.loads(path.with_name(f"{stem}.verdict.json").read_text())
            assert verdict["claim"] and verdict["status"], stem
            cert = ROOT / "proofs" / "certificates" / f"{stem}.cert.json"
            if cert.exists():  # the certificate test checks this very instance
                inst = json.loads(cert.read_text())["instance"]
                assert [_point(v) for v in inst["vertices"]] == \
                    [_point(v) for v in data["vertices"]], stem
                assert (inst["s"], inst["t"]) == (data["s"], data["t"]), stem


def test_the_store_check_can_fail(tmp_path):
    (tmp_path / "proofs" / "instances").mkdir(parents=True)
    (tmp_path / "tests" / "data" / "regressions").mkdir(parents=True)
    for stem in ("a", "b", "c"):
        (tmp_path / "tests" / "data" / "regressions" / f"{stem}.json").write_text("{}")
    (tmp_path / "tests" / "test_x.py").write_text(
        'def test_loads_a():\n    load("a.json")\n\n\n'
        'def test_mentions_b():\n    """Uses b.json (a docstring only)."""\n')
    manifest = {"tests/data/regressions": {
        "a": ["tests/test_x.py::test_loads_a"], "b": ["tests/test_x.py::test_mentions_b"],
        "gone": ["tests/test_x.py::test_loads_a"]}}
    bad = _store_violations(tmp_path, manifest)
    assert bad == [
        "tests/data/regressions/c.json is in no test's hands: list it in tests/data/instances.json",
        "tests/data/instances.json lists tests/data/regressions/gone.json, which does not exist",
        "tests/test_x.py::test_mentions_b does not load tests/data/regressions/b.json"], bad
