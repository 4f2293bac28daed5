"""The architecture of docs/design.md §5, enforced: a module may import only modules of its own
or a lower layer; policies see only the sensor; the certificate checker only the standard
library.  A new module must be given a layer here, so the map cannot silently fall behind."""

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "exactstreet"

#: layer of each top-level module or sub-package of exactstreet, lowest first
LAYERS = {
    "__version__": 0,  # exactstreet/__init__.py holds only the version
    "errors": 0, "files": 0, "rational": 0, "realroots": 0, "algebraic": 0, "examples": 0,
    "exact_text": 0,
    "kernel": 1,
    "polygon": 2, "filters": 2, "rayshoot": 2, "triangulation": 2,
    "street": 3, "street_reference": 3, "visibility": 3, "gaps": 3, "critical": 3,
    "shortest_path": 3, "formats": 3, "groundtruth": 3, "builders": 3, "families": 3,
    "motion": 4, "events": 4, "gnt": 4, "world": 4,
    "sensor": 0, "policies": 5,
    "simulate": 6,
    "claims": 7, "expectation": 7,
    "certificates": 8, "checker": 8, "perturb": 8,
    "search": 9, "report": 9, "testing": 9, "cli": 9, "draw": 9,
}


def _modules(root=PACKAGE):
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        if rel.name == "__init__.py" and len(rel.parts) == 1:
            continue
        yield rel.parts[0].removesuffix(".py"), path


def _imports(path, root=PACKAGE):
    """The absolute module name of every import in ``path``."""
    tree = ast.parse(path.read_text())
    pkg_parts = ["exactstreet", *path.relative_to(root).parent.parts]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg_parts[: len(pkg_parts) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
                if node.module is None:
                    for alias in node.names:
                        yield f"{mod}.{alias.name}"
                    continue
                yield mod
            else:
                yield node.module or ""


def _target(name):
    parts = name.split(".")
    return parts[1] if parts[0] == "exactstreet" and len(parts) > 1 else None


def test_every_module_has_a_layer():
    missing = sorted({top for top, _ in _modules()} - set(LAYERS))
    assert not missing, f"give these modules a layer in tests/test_layers.py: {missing}"


def _upward_imports(root=PACKAGE):
    bad = []
    for top, path in _modules(root):
        for name in _imports(path, root):
            tgt = _target(name)
            if tgt is None or tgt == top:
                continue
            if LAYERS.get(tgt, 99) > LAYERS.get(top, -1):
                bad.append(f"{path.relative_to(root)} imports {name} (layer {LAYERS.get(tgt)}"
                           f" above {LAYERS.get(top)})")
    return bad


def test_imports_go_down_the_layers():
    bad = _upward_imports()
    assert not bad, "\n".join(bad)


def test_policies_see_only_the_sensor():
    allowed = {"sensor", "policies", "errors"}
    bad = []
    for top, path in _modules():
        if top != "policies":
            continue
        for name in _imports(path):
            tgt = _target(name)
            if tgt is not None and tgt not in allowed:
                bad.append(f"{path.name} imports {name}")
            if tgt is None and name.split(".")[0] in {"numpy", "sympy", "flint", "gmpy2"}:
                bad.append(f"{path.name} imports {name}: a policy has no use for numbers")
    assert not bad, "\n".join(bad)


def test_checker_uses_only_the_standard_library():
    path = PACKAGE / "checker.py"
    assert path.exists(), "the independent checker is exactstreet/checker/__init__.py"
    stdlib = set(sys.stdlib_module_names)
    bad = [n for n in _imports(path) if n.split(".")[0] not in stdlib]
    assert not bad, f"checker.py imports outside the standard library: {bad}"


def test_the_layer_check_can_fail(tmp_path):
    # an upward import, relative and absolute, in a throwaway package must be caught
    (tmp_path / "kernel.py").write_text("from .street import Street\n")
    (tmp_path / "polygon.py").write_text("import exactstreet.robot.simulate\n")
    (tmp_path / "street.py").write_text("from .kernel import orientation\n")
    bad = _upward_imports(tmp_path)
    assert len(bad) == 2 and "kernel.py imports exactstreet.streets.street" in bad[0]


def _test_only_imports(root=PACKAGE):
    """Production modules that import hypothesis or exactstreet.testing (the test extra)."""
    bad = []
    for top, path in _modules(root):
        if top == "testing":
            continue
        for name in _imports(path, root):
            if name.split(".")[0] == "hypothesis" or _target(name) == "testing":
                bad.append(f"{path.relative_to(root)} imports {name}")
    return bad


def test_no_production_module_needs_the_test_extra(tmp_path):
    # hypothesis is in the test extra only: the builders the search uses are exactstreet.streets.builders
    bad = _test_only_imports()
    assert not bad, "\n".join(bad)
    (tmp_path / "search").mkdir()
    (tmp_path / "search" / "candidates.py").write_text("from ..testing import star_polygon\n")
    (tmp_path / "report.py").write_text("import hypothesis.strategies\n")
    assert len(_test_only_imports(tmp_path)) == 2
