"""The import contract of the shipped package, read from the source (every import statement, at the
top of a module or inside a function): the stages depend one way, spec <- impl <- properties <-
crosscheck; no module imports the tests; and no two modules import each other, directly or round
a longer loop (a registry loads its chapters from a module the chapters do not import)."""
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
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                m = ".".join(base + ([node.module] if node.module else []))
            else:
                m = node.module or ""
            for a in node.names:
                out.append((f"{m}.{a.name}" if f"{m}.{a.name}" in mods else m, node.lineno))
    return out


def _graph() -> dict[str, set]:
    mods = _modules()
    return {n: {m for m, _ in _imported(n, p) if m in mods and m != n} for n, p in mods.items()}


def _stage(module: str) -> str:
    return module.split(".")[1]


def test_the_stages_depend_one_way():
    wrong = []
    for n, deps in _graph().items():
        if _stage(n) not in STAGES:
            continue
        allowed = STAGES[: STAGES.index(_stage(n)) + 1]
        wrong += [f"{n} imports {d}" for d in sorted(deps) if _stage(d) in STAGES and _stage(d) not in allowed]
    assert not wrong, "\n".join(wrong)


def test_nothing_shipped_imports_the_tests():
    found = [f"{p.relative_to(ROOT)}:{line} imports {m}" for n, p in _modules().items()
             for m, line in _imported(n, p) if m == "tests" or m.startswith("tests.")]
    assert not found, "\n".join(found)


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
