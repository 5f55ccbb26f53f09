"""The package's imports point one way: core <- {tasks, perception} <- skills <- trees <-
{run, datasets} <- bench <- cli. Walked with ``ast`` over every module, imports inside
functions included, so a lazy import cannot hide an upward dependency or a cycle."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "acfbt"
CORE_MODULES = {"errors", "seeds", "provenance", "threads", "clock"}
"""Top-level modules of the core layer (besides ``acfbt/core/``)."""
RANK = {
    "core": 0, "tasks": 1, "perception": 1, "skills": 2, "trees": 3, "run": 4, "datasets": 4,
    "bench": 5, "cli": 6,
}  # fmt: skip


def _name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_name(p): p for p in PACKAGE.rglob("*.py")}


def layer(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1 or parts[1] in CORE_MODULES or parts[1] == "core":
        return "core"
    return "cli" if parts[1] == "__main__" else parts[1]


def imports(module: str) -> set[str]:
    """The modules of acfbt and the top-level packages ``module`` imports."""
    out = set()
    for node in ast.walk(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
    return {n for n in out if n in MODULES or not n.startswith("acfbt")}


def graph() -> dict[str, set[str]]:
    return {m: {n for n in imports(m) if n in MODULES and n != m} for m in MODULES}


def test_every_module_has_a_layer():
    assert {layer(m) for m in MODULES} <= set(RANK)


def test_imports_point_downward_only():
    bad = []
    for module, targets in graph().items():
        for target in targets:
            a, b = layer(module), layer(target)
            if a != b and RANK[b] >= RANK[a]:
                bad.append(f"{module} ({a}) imports {target} ({b})")
    assert not bad, "\n".join(sorted(bad))


def test_no_import_cycles():
    edges = graph()
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    assert not cycles, cycles


def test_core_imports_nothing_heavier_than_numpy():
    allowed = set(sys.stdlib_module_names) | {"numpy"}
    for module in MODULES:
        if layer(module) != "core":
            continue
        for name in imports(module):
            top = name.split(".")[0]
            assert top in allowed or layer(name) == "core", f"{module} imports {name}"


def test_the_checker_sees_an_upward_import(tmp_path, monkeypatch):
    """The rule can fail: a perception module that imports tasks is reported."""
    fake = tmp_path / "probe.py"
    fake.write_text("def f():\n    from acfbt.tasks.registry import make_env\n")
    monkeypatch.setitem(MODULES, "acfbt.perception.probe", fake)
    try:
        test_imports_point_downward_only()
    except AssertionError as exc:
        assert "acfbt.perception.probe (perception) imports acfbt.tasks.registry" in str(exc)
    else:
        raise AssertionError("an upward import went unnoticed")
