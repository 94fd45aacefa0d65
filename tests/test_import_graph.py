"""The import graph (docs/architecture.md, "Packages and their arrows"): every import of
``panto_doe`` (module- or function-level) follows an allowed arrow, neither the packages nor
the files import each other in a cycle (deferred and type-only imports count), and a
function-level import says why it is deferred."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

SOURCE = Path(__file__).parents[1] / "src" / "panto_doe"
#: Modules directly under panto_doe/ (errors, io, resources, …): shared by every package,
#: importing none of them.
SHARED = "shared"
#: The arrows allowed: package → packages it may import (besides itself and the shared
#: modules). The model and the generic DOE package stand alone; the study drives both and
#: hands its results to the report; the discrepancy workflow uses the model (and the DOE
#: package) and hands its page to the report's skeleton; the report renders what it is
#: handed (DOE plots); the CLI calls them all.
ALLOWED = {
    SHARED: set(),
    "doe": set(),
    "model": set(),
    "study": {"doe", "model", "report"},
    "discrepancy": {"doe", "model", "report"},
    "report": {"doe"},
    "cli": {"doe", "model", "study", "report", "discrepancy"},
}
#: A function-level import carries this word in a comment on its line or in the comment
#: above its block of imports.
DEFER_MARK = "deferred"
#: Function-level imports left without a reason: none (the list may only shrink).
PENDING_DEFERRED: set[tuple[str, str]] = set()


def _package(path: Path) -> str:
    parts = path.relative_to(SOURCE).parts
    if len(parts) > 1:
        return parts[0]
    return "cli" if path.stem == "cli" else SHARED


def _target(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "panto_doe" or len(parts) == 1:
        return None
    return parts[1] if (SOURCE / parts[1]).is_dir() else ("cli" if parts[1] == "cli" else SHARED)


def _imports(tree: ast.Module) -> Iterator[tuple[ast.stmt, str, bool]]:
    """(node, imported module, inside a function) for every panto_doe import."""
    functions = [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)]
    nested = {id(child) for f in functions for child in ast.walk(f) if child is not f}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            continue
        for name in names:
            if name.startswith("panto_doe"):
                yield node, name, id(node) in nested


def _block_text(lines: list[str], node: ast.stmt) -> str:
    """The import's own lines and the import and comment lines right above it."""
    first = node.lineno - 1
    while first > 0 and lines[first - 1].strip().startswith(("#", "from ", "import ")):
        first -= 1
    return " ".join(lines[first : node.end_lineno])


def _scan() -> tuple[dict[str, set[str]], list[str], list[tuple[str, str]]]:
    """The package graph, the imports off the allowed arrows, the unmarked deferred ones
    as (file, module)."""
    graph: dict[str, set[str]] = {p: set() for p in ALLOWED}
    upward: list[str] = []
    unmarked: list[tuple[str, str]] = []
    for path in sorted(SOURCE.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        lines = source.splitlines()
        package = _package(path)
        for node, module, deferred in _imports(ast.parse(source)):
            where = f"{path.relative_to(SOURCE.parent)}:{node.lineno} imports {module}"
            target = _target(module)
            if target is not None and target != package:
                graph[package].add(target)
                if target not in ALLOWED[package] and target != SHARED:
                    upward.append(where)
            if deferred and DEFER_MARK not in _block_text(lines, node):
                unmarked.append((str(path.relative_to(SOURCE.parent)), module))
    return graph, upward, unmarked


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` as a path, or None (depth-first search)."""
    state: dict[str, str] = {}

    def visit(node: str, trail: list[str]) -> list[str] | None:
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return [*trail[trail.index(nxt) :], nxt] if nxt in trail else [node, nxt]
            if nxt not in state and (found := visit(nxt, [*trail, nxt])):
                return found
        state[node] = "done"
        return None

    for start in sorted(graph):
        if start not in state and (found := visit(start, [start])):
            return found
    return None


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SOURCE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _file_graph() -> dict[str, set[str]]:
    """Module → the panto_doe modules it imports anywhere in the file (module level, in a
    function, under ``TYPE_CHECKING``); ``from package import name`` counts as an import of
    the module ``package.name`` when there is one, else of the package."""
    paths = {_module_name(p): p for p in sorted(SOURCE.rglob("*.py"))}
    graph: dict[str, set[str]] = {name: set() for name in paths}
    for name, path in paths.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [f"{node.module}.{alias.name}" for alias in node.names]
                targets = [t if t in paths else node.module for t in targets]
            elif isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                continue
            graph[name] |= {t for t in targets if t in paths and t != name}
    return graph


def _strongly_connected(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The components of more than one node (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[frozenset[str]] = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        while work:
            node, edges = work[-1]
            nxt = next(edges, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                elif nxt in stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                members = stack[stack.index(node) :]
                del stack[stack.index(node) :]
                if len(members) > 1:
                    found.append(frozenset(members))
    return found


@pytest.fixture(scope="module")
def scan() -> tuple[dict[str, set[str]], list[str], list[tuple[str, str]]]:
    return _scan()


def test_every_import_follows_an_allowed_arrow(scan) -> None:
    assert scan[1] == []


def test_the_package_graph_has_no_cycle(scan) -> None:
    assert _cycle(scan[0]) is None


def test_function_level_imports_say_why_they_are_deferred(scan) -> None:
    unmarked = set(scan[2])
    assert sorted(unmarked - PENDING_DEFERRED) == []
    assert sorted(PENDING_DEFERRED - unmarked) == []  # resolved: remove it from the list


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_file_imports_another_in_a_cycle() -> None:
    assert sorted(map(sorted, _strongly_connected(_file_graph()))) == []


def test_the_component_finder_finds_a_file_cycle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"e"}}
    assert _strongly_connected(graph) == [frozenset({"a", "b", "c"})]
    assert _strongly_connected({"a": {"b"}, "b": set()}) == []
