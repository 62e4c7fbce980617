"""The import contract of the shipped package, read from the source (every import statement, at the
top of a module or inside a function): the stages depend one way, spec <- impl <- properties <-
crosscheck; no module imports the tests; no two modules import each other, directly or round a
longer loop (a registry loads its chapters from a module the chapters do not import); and no module
uses another module's private names."""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGES = ("spec", "impl", "properties", "crosscheck")  # each may import only the ones before it


def _modules() -> dict[str, Path]:
    out = {}
    for stage in (*STAGES, "vectors"):
        for p in (ROOT / stage).rglob("*.py"):
            if "node_modules" in p.parts:
                continue
            parts = list(p.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out["cgconform." + ".".join(parts)] = p
    return out


def _source(node: ast.ImportFrom, package: str) -> str:
    """The module a `from ... import` reads from, relative imports resolved against ``package``."""
    if not node.level:
        return node.module or ""
    base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imported(name: str, path: Path) -> list[tuple[str, int]]:
    """(module imported, line) for every import in the file: `from m import x` counts as m.x where
    that is a module, else as m; relative imports resolved."""
    mods = _modules()
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            m = _source(node, package)
            for a in node.names:
                out.append((f"{m}.{a.name}" if f"{m}.{a.name}" in mods else m, node.lineno))
    return out


def _graph() -> dict[str, set]:
    mods = _modules()
    return {n: {m for m, _ in _imported(n, p) if m in mods and m != n} for n, p in mods.items()}


def _stage(module: str) -> str:
    return module.split(".")[1]


def _upward(graph: dict[str, set]) -> list[str]:
    """Imports of a later stage by an earlier one (spec importing impl, properties importing crosscheck)."""
    wrong = []
    for n, deps in graph.items():
        if _stage(n) not in STAGES:
            continue
        allowed = STAGES[: STAGES.index(_stage(n)) + 1]
        wrong += [f"{n} imports {d}" for d in sorted(deps) if _stage(d) in STAGES and _stage(d) not in allowed]
    return wrong


def _of_tests(imports: list[tuple[str, int]]) -> list[str]:
    return [f"{line}: {m}" for m, line in imports if m == "tests" or m.startswith("tests.")]


def test_the_stages_depend_one_way():
    wrong = _upward(_graph())
    assert not wrong, "\n".join(wrong)


def test_nothing_shipped_imports_the_tests():
    found = [f"{p.relative_to(ROOT)}:{hit}" for n, p in _modules().items() for hit in _of_tests(_imported(n, p))]
    assert not found, "\n".join(found)


def test_the_direction_and_tests_checks_can_fail(tmp_path):
    """An earlier stage importing a later one is found, the other way is not; an import of the tests
    (plain or from a submodule) is found, one of a module merely named like them is not."""
    g = {"cgconform.spec.a": {"cgconform.impl.b"}, "cgconform.crosscheck.c": {"cgconform.spec.a"},
         "cgconform.impl.b": set()}
    assert _upward(g) == ["cgconform.spec.a imports cgconform.impl.b"]
    probe = tmp_path / "probe.py"
    probe.write_text("import tests\nfrom tests.planted import x\nimport testsuite\n")
    assert _of_tests(_imported("cgconform.spec.probe", probe)) == ["1: tests", "2: tests.planted"]


def _cycles(graph: dict[str, set]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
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
                    out.append(sorted(comp))
    return out


def test_the_cycle_finder_finds_a_cycle():
    """The check below can fail: a loop of three and a pair are found, a chain is not."""
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"e"}, "e": {"d"}, "f": {"a"}, "g": set()}
    assert sorted(_cycles(g)) == [["a", "b", "c"], ["d", "e"]]


def test_no_import_cycles():
    found = _cycles(_graph())
    assert not found, "\n".join(" <-> ".join(c) for c in found)


def _private_uses(name: str, path: Path, mods: dict) -> list[str]:
    """Uses in ``path`` of another module's private name (one leading underscore): `from m import _x`,
    or `alias._x` where alias is a module of the package."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text())
    aliases, out = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            m = _source(node, package)
            for a in node.names:
                if f"{m}.{a.name}" in mods:
                    aliases[a.asname or a.name] = f"{m}.{a.name}"
                elif a.name.startswith("_") and not a.name.startswith("__"):
                    out.append(f"{path.name}:{node.lineno} from {m} import {a.name}")
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name in mods and a.asname:
                    aliases[a.asname] = a.name
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                and node.attr.startswith("_") and not node.attr.startswith("__")):
            out.append(f"{path.name}:{node.lineno} {node.value.id}.{node.attr}")
    return out


def test_no_module_uses_another_modules_private_names():
    """What several modules share is public (impl's kernels, the spec's oracles, the laws' bound
    arithmetic); a name with a leading underscore is its module's own."""
    mods = _modules()
    found = [u for n, p in mods.items() for u in _private_uses(n, p, mods)]
    assert not found, "\n".join(found)


def test_the_private_name_check_can_fail(tmp_path):
    mods = {"cgconform.spec.exact": None, "cgconform.spec.probe": None}
    probe = tmp_path / "probe.py"
    probe.write_text("from .exact import _hidden, public\nfrom . import exact as X\n\nX._other(public)\nX.fine()\n")
    assert _private_uses("cgconform.spec.probe", probe, mods) == ["probe.py:1 from cgconform.spec.exact import _hidden",
                                                                  "probe.py:4 X._other"]
