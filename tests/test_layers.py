"""The architecture of docs/design.md §5, enforced: the folders of ``exactstreet/`` are its layers.

* a module may import only modules of its own or a lower layer (:data:`LAYERS`, by top-level
  folder or module), and no import cycle exists between modules at all, counting imports inside
  functions (a cycle within one layer is still a cycle);
* no private name (``_x``) is imported from another module;
* policies see only the sensor (``robot.sensor``) and import nothing dynamically (no
  ``importlib``, no ``__import__``): what a policy can reach is what its import lines say;
* no production module imports ``exactstreet.testing`` or hypothesis (the test extra), nor
  anything of ``tests/`` (the references of ``tests/reference/``);
* alternatives follow one convention (docs/testing.md): ``name`` in the package,
  ``name_reference`` in ``tests/reference/``, reached from a test ``test_alternatives_*``;
* the certificate checker (the package ``exactstreet/checker/``) imports only the standard
  library and itself;
* the map names every module and only modules that exist, so it cannot silently fall behind;
* an ``Observation`` (``robot.sensor``) holds no coordinate: its fields' type annotations,
  walked recursively, admit no number type but integers in the label fields (:data:`LABEL_FIELDS`).

Each rule is also run on a throwaway package that breaks it, so that it is seen to fail.
"""

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "exactstreet"

#: layer of each top-level module or sub-package of exactstreet, lowest first
LAYERS = {
    "__init__": 0,  # exactstreet/__init__.py holds only the version
    "errors": 0,
    "paper": 0,  # the paper's constants: the standard library only
    "checker": 0,  # the independent checker: the standard library only
    "files": 1,
    "numbers": 1,
    "geometry": 2,
    "streets": 3,
    "robot": 4,
    "policies": 5,
    "claims": 6,
    "expectation": 7,
    "registry": 8, "certificates": 8, "report": 8,
    "search": 9, "testing": 9,
    "cli": 10,
}

#: what a policy may import from the package
POLICY_SEES = ("exactstreet.robot.sensor", "exactstreet.policies", "exactstreet.errors",
               "exactstreet.paper")

#: the shape the layers must keep (issue 19)
MIN_SUBPACKAGES, MAX_TOP_MODULES, MAX_MODULE_LINES = 6, 8, 1500


def _module_name(path, root=PACKAGE):
    parts = ["exactstreet", *path.relative_to(root).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules(root=PACKAGE):
    """``{dotted name: path}`` of every module of the package under ``root``."""
    return {_module_name(p, root): p for p in sorted(root.rglob("*.py"))}


def _top(name):
    """The top-level entry of ``exactstreet.a.b`` (``"a"``), ``"__init__"`` for the package."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _imports(path, root=PACKAGE):
    """``(module, names, node)`` for every import in ``path``: the absolute module name, the
    names imported from it (empty for ``import m``) and the AST node, at any depth."""
    tree = ast.parse(path.read_text())
    name = _module_name(path, root)
    pkg = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, (), node
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[: len(pkg) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            yield mod, tuple(a.name for a in node.names), node


def _graph(root=PACKAGE):
    """Module -> the package modules it imports (``from pkg import mod`` counts as ``mod``)."""
    mods = _modules(root)
    graph = {}
    for name, path in mods.items():
        out = set()
        for mod, names, _ in _imports(path, root):
            if not mod.startswith("exactstreet"):
                continue
            subs = [f"{mod}.{n}" for n in names if f"{mod}.{n}" in mods]
            out.update(subs or ([mod] if mod in mods else []))
            if not subs and mod not in mods and names == ():
                # import a.b.c: the deepest existing module
                parts = mod.split(".")
                while parts and ".".join(parts) not in mods:
                    parts.pop()
                if parts:
                    out.add(".".join(parts))
        out.discard(name)
        graph[name] = out
    return graph


def _cycles(graph):
    """The strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, on, stack, found = {}, {}, set(), [], []
    counter = 0
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in graph:
                    continue
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        found.append(sorted(comp))
    return found


def _upward_imports(root=PACKAGE, layers=LAYERS):
    bad = []
    for name, targets in _graph(root).items():
        for tgt in sorted(targets):
            a, b = _top(name), _top(tgt)
            if a != b and layers.get(b, 99) > layers.get(a, -1):
                bad.append(f"{name} imports {tgt} (layer {layers.get(b)} above {layers.get(a)})")
    return bad


def _private_imports(root=PACKAGE):
    bad = []
    for name, path in _modules(root).items():
        for mod, names, node in _imports(path, root):
            if not mod.startswith("exactstreet") or mod == name:
                continue
            for n in names:
                if n.startswith("_") and not n.startswith("__"):
                    bad.append(f"{name} imports the private name {n} from {mod} "
                               f"(line {node.lineno})")
    return bad


def _stale_entries(root=PACKAGE, layers=LAYERS):
    return sorted(k for k in layers if k != "__init__"
                  and not (root / f"{k}.py").exists() and not (root / k / "__init__.py").exists())


def _policy_violations(root=PACKAGE):
    bad = []
    for name, path in _modules(root).items():
        if _top(name) != "policies":
            continue
        for mod, names, _ in _imports(path, root):
            if mod.startswith("exactstreet"):
                seen = [f"{mod}.{n}" if f"{mod}.{n}" in _modules(root) else mod for n in names] \
                    or [mod]
                for m in seen:
                    if not any(m == ok or m.startswith(ok + ".") for ok in POLICY_SEES):
                        bad.append(f"{name} imports {m}")
            elif mod.split(".")[0] in {"numpy", "sympy", "flint", "gmpy2"}:
                bad.append(f"{name} imports {mod}: a policy has no use for numbers")
            elif mod.split(".")[0] == "importlib" or "import_module" in names:
                bad.append(f"{name} imports {mod}: no dynamic imports in a policy")
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Name) and node.id == "__import__":
                bad.append(f"{name} calls __import__ (line {node.lineno})")
    return bad


#: top-level names under tests/ that production must not import (the references among them)
TEST_TREE = ("tests", "reference", "profiles", "conftest", "line_streets", "deep_world")


def _test_only_imports(root=PACKAGE):
    """Production modules that import hypothesis, exactstreet.testing (the test extra) or a
    module of tests/ (the references of tests/reference/ first)."""
    bad = []
    for name, path in _modules(root).items():
        if _top(name) == "testing":
            continue
        for mod, names, _ in _imports(path, root):
            hit = [m for m in [mod, *(f"{mod}.{n}" for n in names)]
                   if m == "exactstreet.testing" or m.startswith("exactstreet.testing.")]
            if mod.split(".")[0] in ("hypothesis", *TEST_TREE) or hit:
                bad.append(f"{name} imports {mod}")
    return bad


def _checker_violations(root=PACKAGE):
    stdlib = set(sys.stdlib_module_names)
    bad = []
    for name, path in _modules(root).items():
        if _top(name) != "checker":
            continue
        for mod, _, _ in _imports(path, root):
            inside = mod == "exactstreet.checker" or mod.startswith("exactstreet.checker.")
            if not inside and mod.split(".")[0] not in stdlib:
                bad.append(f"{name} imports {mod}")
    return bad


def test_every_module_has_a_layer_and_every_layer_exists():
    missing = sorted({_top(m) for m in _modules()} - set(LAYERS))
    assert not missing, f"give these modules a layer in tests/test_layers.py: {missing}"
    stale = _stale_entries()
    assert not stale, f"tests/test_layers.py names modules that do not exist: {stale}"


def test_imports_go_down_the_layers():
    bad = _upward_imports()
    assert not bad, "\n".join(bad)


def test_no_import_cycles():
    found = _cycles(_graph())
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_no_private_name_crosses_modules():
    bad = _private_imports()
    assert not bad, "\n".join(bad)


def test_policies_see_only_the_sensor():
    bad = _policy_violations()
    assert not bad, "\n".join(bad)


def test_checker_uses_only_the_standard_library():
    assert (PACKAGE / "checker" / "__init__.py").exists(), \
        "the independent checker is the package exactstreet/checker/"
    bad = _checker_violations()
    assert not bad, "the checker imports outside the standard library:\n" + "\n".join(bad)


def test_no_production_module_needs_the_test_extra():
    # hypothesis is in the test extra only: the builders the search uses are streets.builders
    bad = _test_only_imports()
    assert not bad, "\n".join(bad)


def test_the_layout_keeps_its_shape():
    subpackages = [p.parent.name for p in PACKAGE.glob("*/__init__.py")]
    top_modules = list(PACKAGE.glob("*.py"))
    assert len(subpackages) >= MIN_SUBPACKAGES, subpackages
    assert len(top_modules) <= MAX_TOP_MODULES, sorted(p.name for p in top_modules)
    long = {str(p.relative_to(PACKAGE)): n for p in PACKAGE.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES}
    assert not long, f"split these modules along their sections: {long}"


def _package(tmp_path, files):
    root = tmp_path / "exactstreet"
    for rel, text in files.items():
        f = root / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        for d in f.relative_to(root).parents:
            init = root / d / "__init__.py"
            if not init.exists():
                init.write_text("")
        f.write_text(text)
    return root


def test_the_layer_checks_can_fail(tmp_path):
    root = _package(tmp_path, {
        # an upward import, relative and absolute
        "geometry/kernel.py": "from ..streets.street import Street\n",
        "geometry/polygon.py": "import exactstreet.robot.simulate\n",
        "streets/street.py": "from ..geometry.kernel import orientation\n",
        "robot/simulate.py": "",
        # a cycle inside one layer, through an import inside a function
        "numbers/a.py": "def f():\n    from .b import g\n",
        "numbers/b.py": "from . import a\n_secret = 1\n",
        # a private name across modules
        "numbers/c.py": "from .b import _secret\n",
        # a policy reaching past the sensor, dynamically and by its import lines
        "policies/strategy.py": ("import importlib\nfrom ..robot.world import World\n"
                                 "from ..robot import sensor\n"
                                 "W = __import__('exactstreet.robot.world')\n"),
        "robot/sensor.py": "", "robot/world.py": "",
        # the checker importing the pipeline and numpy
        "checker/walk.py": "import numpy\nfrom ..numbers import a\nfrom .fields import get\n",
        "checker/fields.py": "import json\n",
        # the test extra in production
        "search/candidates.py": "from ..testing import star_polygon\n",
        "report/report.py": "import hypothesis.strategies\n",
        "report/draw.py": "from reference.components_reference import components_reference\n",
        "testing/__init__.py": "import hypothesis\n",
    })
    up = _upward_imports(root)
    assert any("exactstreet.geometry.kernel imports exactstreet.streets.street" in b for b in up)
    assert any("exactstreet.geometry.polygon imports exactstreet.robot.simulate" in b for b in up)
    cycles = _cycles(_graph(root))  # the upward kernel -> street import closes a cycle too
    assert ["exactstreet.numbers.a", "exactstreet.numbers.b"] in cycles and len(cycles) == 2
    assert [b.split(" (")[0] for b in _private_imports(root)] == [
        "exactstreet.numbers.c imports the private name _secret from exactstreet.numbers.b"]
    pol = _policy_violations(root)
    assert len(pol) == 3 and any("importlib" in b for b in pol)
    assert any("robot.world" in b for b in pol) and any("__import__" in b for b in pol)
    assert sorted(_checker_violations(root)) == [
        "exactstreet.checker.walk imports exactstreet.numbers",
        "exactstreet.checker.walk imports numpy"]
    assert len(_test_only_imports(root)) == 3
    assert _stale_entries(root, {"numbers": 1, "motion": 4, "checker": 0}) == ["motion"]


# -- the wall: an Observation holds no coordinate ----------------------------------------------

#: The fields of the sensor's dataclasses whose integers are *labels* (opaque gap handles:
#: ``handle``, ``before``, ``after``, ``collinear``, ``oracle``) or *ordinals* (``point_index``:
#: which of a move's event points, counted from 0).  An integer anywhere else could carry a
#: coordinate or a distance, so it is refused; so is every other number type (``float``,
#: ``Fraction``, the kernel's ``Q``, ``Real``, ``Scalar``, a ``Point``), ``Any`` (a ``Point`` is
#: ``tuple[Any, Any]``) and any class this walk does not know.  What is allowed: ``bool``,
#: ``str``, ``None``, a ``Literal`` of strings, an enum whose values are strings, and tuples,
#: unions and dataclasses of these, walked recursively.
LABEL_FIELDS = frozenset({"handle", "before", "after", "collinear", "oracle", "point_index"})


def _coordinates(cls, label_fields=LABEL_FIELDS):
    """What in the dataclass ``cls`` (and the dataclasses its fields hold, recursively) could
    hold a coordinate: ``["where: type", ...]``, empty when nothing can."""
    import dataclasses
    import enum
    import types
    import typing

    bad, seen = [], set()

    def walk(tp, where, label):
        origin = typing.get_origin(tp)
        if tp is type(None) or tp is bool or tp is str or tp is Ellipsis:
            return
        if origin is typing.Literal:
            bad.extend(f"{where}: Literal[{a!r}]" for a in typing.get_args(tp)
                       if not isinstance(a, (str, bool)) and a is not None)
            return
        if origin in (typing.Union, types.UnionType, tuple):
            for a in typing.get_args(tp):
                walk(a, where, label)
            return
        if tp is int:
            if not label:
                bad.append(f"{where}: int (not a label field: {sorted(label_fields)})")
            return
        if isinstance(tp, type) and issubclass(tp, enum.Enum):
            bad.extend(f"{where}: {tp.__name__}.{m.name} = {m.value!r}" for m in tp
                       if not isinstance(m.value, str))
            return
        if isinstance(tp, type) and dataclasses.is_dataclass(tp):
            if tp not in seen:
                seen.add(tp)
                hints = typing.get_type_hints(tp)
                for f in dataclasses.fields(tp):
                    walk(hints[f.name], f"{tp.__name__}.{f.name}", f.name in label_fields)
            return
        bad.append(f"{where}: {tp!r}")

    walk(cls, cls.__name__, False)
    return bad


def test_an_observation_holds_no_coordinate():
    from exactstreet.robot.sensor import Observation

    bad = _coordinates(Observation)
    assert not bad, "the sensor reports something that can hold a coordinate:\n" + "\n".join(bad)


def test_the_coordinate_check_can_fail():
    from dataclasses import dataclass
    from fractions import Fraction
    from typing import Any

    from exactstreet.numbers.scalar import Scalar

    @dataclass(frozen=True)
    class Seen:
        handle: int  # a label: allowed
        position: tuple[Any, Any]  # a kernel Point
        depth: Fraction | None
        rank: int  # an int outside the label fields

    @dataclass(frozen=True)
    class Obs:
        gaps: tuple[Seen, ...]
        where: Scalar
        ok: bool = True

    bad = _coordinates(Obs)
    assert {b.split(":")[0] for b in bad} == {"Seen.position", "Seen.depth", "Seen.rank",
                                               "Obs.where"}, bad
    assert any("Real" in b for b in bad) and any("Fraction" in b for b in bad), bad


# -- alternatives: name in the package, name_reference in tests/reference/ ---------------------

TESTS = Path(__file__).resolve().parent


def _alternatives_violations(tests=TESTS, package=PACKAGE):
    """Where the convention of docs/testing.md is broken: a module of ``tests/reference/`` not
    named ``*_reference.py`` or defining no ``*_reference`` function; a ``*_reference``
    function no ``test_alternatives_*`` reaches (directly, through a helper or fixture of its
    test module, or through another reference); a package module named ``*_reference``."""
    bad, refs, calls = [], {}, {}

    def names(node):
        return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)} | {
            n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}

    for p in sorted((tests / "reference").glob("*.py")):
        if p.name == "__init__.py":
            continue
        defs = [n for n in ast.parse(p.read_text()).body if isinstance(n, ast.FunctionDef)]
        mine = [n for n in defs if n.name.endswith("_reference")]
        if not p.stem.endswith("_reference") or not mine:
            bad.append(f"tests/reference/{p.name}: a reference module is <name>_reference.py "
                       "and defines <name>_reference")
        for n in mine:
            refs[n.name] = p.name
        for n in defs:
            calls[n.name] = names(n)
    reached = set()
    for p in sorted(tests.glob("test_*.py")):
        funcs = {n.name: n for n in ast.parse(p.read_text()).body
                 if isinstance(n, ast.FunctionDef)}
        for name, fn in funcs.items():
            if not name.startswith("test_alternatives_"):
                continue
            todo, seen = [fn], set()
            while todo:  # the test, the module's helpers and fixtures it names
                f = todo.pop()
                seen.add(f.name)
                found = names(f) | {a.arg for a in f.args.args}
                reached |= found
                todo += [funcs[x] for x in found if x in funcs and x not in seen]
    todo = [r for r in refs if r in reached]
    while todo:  # references used by reached references
        for x in calls.get(todo.pop(), ()):
            if x in refs and x not in reached:
                reached.add(x)
                todo.append(x)
    bad += [f"{r} (tests/reference/{refs[r]}) is compared by no test_alternatives_* test"
            for r in sorted(set(refs) - reached)]
    bad += [f"{p.relative_to(package)}: the suffix _reference is for tests/reference/"
            for p in sorted(package.rglob("*_reference.py"))]
    return bad


def test_alternatives_follow_one_convention():
    bad = _alternatives_violations()
    assert not bad, "\n".join(bad)


def test_the_alternatives_check_can_fail(tmp_path):
    tests = tmp_path / "tests"
    (tests / "reference").mkdir(parents=True)
    (tests / "reference" / "__init__.py").write_text("")
    (tests / "reference" / "a_ref.py").write_text("def a_ref(x):\n    return x\n")
    (tests / "reference" / "b_reference.py").write_text(
        "def b_reference(x):\n    return c_reference(x)\n\n\n"
        "def c_reference(x):\n    return x\n\n\ndef d_reference(x):\n    return x\n")
    (tests / "test_b.py").write_text(
        "def helper():\n    return b_reference(1)\n\n\n"
        "def test_alternatives_b():\n    assert helper()\n\n\n"
        "def test_d():\n    assert d_reference(1)\n")
    package = _package(tmp_path, {"streets/street_reference.py": ""})
    bad = _alternatives_violations(tests, package)
    assert len(bad) == 3, bad
    assert bad[0].startswith("tests/reference/a_ref.py")
    assert bad[1].startswith("d_reference") and "streets/street_reference.py" in bad[2]


def test_the_architecture_page_names_every_module():
    """docs/architecture.md lists every module of the package (one line each) and no other."""
    import re

    page = (PACKAGE.parent / "docs" / "architecture.md").read_text()
    tree = page.split("## The tree")[1].split("\n## ")[0]
    listed = set(re.findall(r"^- `([\w/]+\.py)` — ", tree, re.M))
    listed |= {f"{m}.py" for m in re.findall(r"^\*\*`(\w+)\.py`\*\*", tree, re.M)}
    actual = {p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")}
    assert not actual - listed, f"docs/architecture.md misses {sorted(actual - listed)}"
    assert not listed - actual, f"docs/architecture.md names gone modules {sorted(listed - actual)}"
